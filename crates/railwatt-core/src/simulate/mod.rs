//! The backward energy simulation: a trajectory pushed from the wheel through the chain to the
//! pantograph, step by step. A pure function of (model, trajectory): each step is solved here,
//! its signals recorded (`recorder.rs`) and its energies booked (`ledger.rs`), from which the
//! summary is made.

mod ledger;
mod lookahead;
mod recorder;
pub use recorder::SIGNALS;
mod restore;

use crate::chain::{self, Chain};
use crate::error::{Error, Issues, Result};
use crate::profile::Trajectory;
use crate::results::{Results, Summary};
use crate::spec::{ProfileSpec, Season, SimulationOptions, TopologySpec, TrainSpec};
use crate::vehicle::{Vehicle, G};
use ledger::Ledger;
use lookahead::Lookahead;
use recorder::Recorder;

/// A train compiled with a topology for one season: everything the time loop needs, in SI units.
#[derive(Debug, Clone)]
pub struct Model {
    pub train_name: String,
    pub vehicle: Vehicle,
    pub chain: Chain,
    pub season: Season,
}

impl Model {
    /// Validates the train (every problem is reported) and compiles it with the topology.
    pub fn compile(train: &TrainSpec, topology: &TopologySpec, options: &SimulationOptions) -> Result<Model> {
        let mut is = Issues::new("train");
        train.validate(&mut is);
        let mut io = Issues::new("options");
        options.validate(&mut io);
        is.list.extend(io.list);
        if !is.is_empty() {
            return Err(Error::Spec(is.list));
        }
        let topology = chain::specialise(topology, train, options)?;
        let mut chain = chain::compile(train, &topology, options.season)?;
        chain.storage_control = options.storage_control.clone();
        chain.receptivity_at = options.receptivity_at;
        chain.storage_order = chain::storage_order(&chain, options.storage_control.priority);
        chain::configure_traction(&mut chain, train, options.partial_switch_off, options.load_distribution)?;
        Ok(Model { train_name: train.name.clone(), vehicle: Vehicle::from_spec(&train.vehicle), chain, season: options.season })
    }
}

/// Simulates a profile as given in a spec (checked and smoothed first).
pub fn simulate_profile(model: &Model, profile: &ProfileSpec, options: &SimulationOptions) -> Result<Results> {
    simulate_profile_recorded(model, profile, options, true)
}

/// [`simulate_profile`], with the time series recorded or not ([`simulate_recorded`]).
pub fn simulate_profile_recorded(model: &Model, profile: &ProfileSpec, options: &SimulationOptions, record: bool) -> Result<Results> {
    let traj = Trajectory::from_spec(profile, options.smoothing)?;
    simulate_recorded(model, &traj, record)
}

/// Simulates a prepared trajectory.
pub fn simulate(model: &Model, traj: &Trajectory) -> Result<Results> {
    simulate_recorded(model, traj, true)
}

/// Simulates a prepared trajectory; with `record == false` only the summary is kept (the time
/// series are not stored: for parameter studies). Each step is solved, its signals recorded
/// ([`Recorder`]) and its energies booked ([`Ledger`]); the summary is made from the ledger. A
/// charge-sustaining storage on a line with stretches without catenary first runs the trip once to
/// measure what they need ([`Lookahead`]); after the run, the storage is brought back to its start
/// state through the chain to value its change at the pantograph (`restore`).
pub fn simulate_recorded(model: &Model, traj: &Trajectory, record: bool) -> Result<Results> {
    let mut runner = Runner::new(model, traj, record)?;
    for i in 0..traj.steps() {
        let r = traj.receptivity_w[i];
        runner.solve(i, if r.is_nan() { model.chain.receptivity_w } else { r })?;
        runner.commit();
    }
    Ok(runner.finish())
}

/// The time loop of one train, a step at a time, for a caller that decides each step's
/// receptivity (a network, where it emerges from the other trains): [`Runner::solve`] a step,
/// solve it again with another receptivity if need be, then [`Runner::commit`] it. A
/// charge-sustaining storage's look-ahead pass is run when the runner is made.
pub struct Runner<'a> {
    model: &'a Model,
    /// The trajectory it drives: the one it was given, or its own once a caller changes it
    /// (a train the line slows down, whose trajectory grows as it goes).
    traj: std::borrow::Cow<'a, Trajectory>,
    look: Lookahead,
    recorder: Recorder,
    ledger: Ledger,
    st: chain::State,
    adhesion_n: (f64, f64),
    pending: Option<Step>,
}

impl<'a> Runner<'a> {
    pub fn new(model: &'a Model, traj: &'a Trajectory, record: bool) -> Result<Runner<'a>> {
        let n = traj.steps();
        if n == 0 {
            return Err(Error::spec("profile", "time_s", "a profile needs at least 2 samples"));
        }
        let mut look = Lookahead::new(model, traj);
        if look.needs_measuring() {
            observe(model, traj, &mut look)?;
            look.settle(model);
        }
        let ch = &model.chain;
        let veh = &model.vehicle;
        Ok(Runner {
            model,
            traj: std::borrow::Cow::Borrowed(traj),
            look,
            recorder: Recorder::new(ch, n, record),
            ledger: Ledger::new(ch),
            st: ch.new_state(),
            // the largest traction and braking forces adhesion allows, N
            adhesion_n: (veh.adhesion_traction * veh.traction_mass * G, veh.adhesion_braking * veh.traction_mass * G),
            pending: None,
        })
    }

    /// Solves step `i` with the catenary taking back at most `receptivity_w` (W, infinite:
    /// unlimited); returns the pantograph power (W, > 0 drawn). Nothing is kept until
    /// [`Runner::commit`]; solving the same step again replaces it.
    pub fn solve(&mut self, i: usize, receptivity_w: f64) -> Result<f64> {
        self.look.set(i, &mut self.st);
        self.st.receptivity_w = receptivity_w;
        let step = solve_step(self.model, &self.traj, &mut self.st, i, self.adhesion_n)?;
        let p = step.p_pant;
        self.pending = Some(step);
        Ok(p)
    }

    /// Records and books the step last solved, and moves the storage on.
    pub fn commit(&mut self) {
        if let Some(step) = self.pending.take() {
            let ch = &self.model.chain;
            self.recorder.record(&step, &self.st, ch, &self.traj);
            self.ledger.book(&step, &self.st, ch, &self.traj);
            ch.commit_storage(&mut self.st);
        }
    }

    /// The trajectory it drives.
    pub fn trajectory(&self) -> &Trajectory {
        &self.traj
    }

    /// The trajectory to change (made its own on the first call): samples after the last step
    /// committed may be replaced or added, before they are solved. A storage's look-ahead keeps
    /// the references it measured on the trajectory first given, step by step.
    pub fn trajectory_mut(&mut self) -> &mut Trajectory {
        self.traj.to_mut()
    }

    /// The results of the steps committed (the whole trajectory's, when every step was).
    pub fn finish(self) -> Results {
        let restore_j = restore::restore_energy(self.model, &self.st, &self.ledger.storage_rates_w());
        let summary = Summary::from_ledger(self.ledger, self.model, &self.traj, &self.st, restore_j);
        Results { columns: self.recorder.into_columns(), summary }
    }
}

/// The look-ahead's first pass, which only observes: the references set, each step solved.
fn observe(model: &Model, traj: &Trajectory, look: &mut Lookahead) -> Result<()> {
    let ch = &model.chain;
    let mut st = ch.new_state();
    let veh = &model.vehicle;
    let adhesion_n = (veh.adhesion_traction * veh.traction_mass * G, veh.adhesion_braking * veh.traction_mass * G);
    for i in 0..traj.steps() {
        look.set(i, &mut st);
        let r = traj.receptivity_w[i];
        st.receptivity_w = if r.is_nan() { ch.receptivity_w } else { r };
        let step = solve_step(model, traj, &mut st, i, adhesion_n)?;
        look.observe(i, &st, model, step.dt);
        ch.commit_storage(&mut st);
    }
    Ok(())
}

/// One time step as solved: the motion (SI units), the forces at the wheel and the power the chain
/// delivered at the electrodynamic brake and drew at the pantograph.
pub(crate) struct Step {
    pub i: usize,
    pub dt: f64,
    pub v0: f64,
    pub v1: f64,
    pub vm: f64,
    pub a: f64,
    pub ds: f64,
    pub grad: f64,
    pub radius: f64,
    pub tunnel: bool,
    /// No catenary: a neutral section or a stretch without one.
    pub neutral: bool,
    pub f_in: f64,
    pub f_res: f64,
    pub f_grad: f64,
    pub f_cur: f64,
    /// The force the wheel must give, its electrodynamic and friction parts, and the limits.
    pub f_w: f64,
    pub f_ed: f64,
    pub f_fr: f64,
    pub f_tmax: f64,
    pub f_bmax: f64,
    pub p_w: f64,
    pub p_ed: f64,
    /// Whether the DC link could not take all the braking wanted (friction took the rest).
    pub ed_limited: bool,
    pub adhesion: f64,
    pub cooling_w: f64,
    pub p_pant: f64,
}

/// Solves step `i` of the trajectory through the chain.
fn solve_step(model: &Model, traj: &Trajectory, st: &mut chain::State, i: usize, adhesion_n: (f64, f64)) -> Result<Step> {
    let (veh, ch) = (&model.vehicle, &model.chain);
    let dt = traj.time_s[i + 1] - traj.time_s[i];
    let (v0, v1) = (traj.speed_mps[i], traj.speed_mps[i + 1]);
    let vm = 0.5 * (v0 + v1);
    let a = (v1 - v0) / dt;
    let (grad, radius, tunnel) = (traj.gradient_permille[i], traj.curve_radius_m[i], traj.tunnel[i]);
    let neutral = traj.neutral_section[i] || !traj.electrified[i];
    let [f_in, f_res, f_grad, f_cur] = veh.step_forces(a, vm, tunnel, grad, radius);
    let f_w = f_in + f_res + f_grad + f_cur;
    let (f_tmax, f_bmax) = (veh.traction_max(vm), veh.ed_brake_max(vm));
    let mut f_ed = if f_w >= 0.0 { f_w } else { f_w.max(-f_bmax) };
    let p_wanted = f_ed * vm;
    let Some(p_ed) = ch.solve_limited(st, p_wanted, vm * ch.speed_pu_per_mps, neutral, dt) else {
        return Err(Error::Simulation(format!("step {i} at t = {} s: the DC link cannot absorb even zero electrodynamic braking", traj.time_s[i])));
    };
    let ed_limited = p_ed != p_wanted;
    if ed_limited {
        f_ed = if vm > 0.0 { p_ed / vm } else { 0.0 };
    }
    let (g_adh_t, g_adh_b) = adhesion_n;
    let adhesion = match (f_ed >= 0.0, g_adh_t > 0.0, g_adh_b > 0.0) {
        (true, true, _) => f_ed / g_adh_t,
        (false, _, true) => -f_ed / g_adh_b,
        _ => 0.0,
    };
    Ok(Step {
        i,
        dt,
        v0,
        v1,
        vm,
        a,
        ds: vm * dt,
        grad,
        radius,
        tunnel,
        neutral,
        f_in,
        f_res,
        f_grad,
        f_cur,
        f_w,
        f_ed,
        f_fr: f_w - f_ed,
        f_tmax,
        f_bmax,
        p_w: f_w * vm,
        p_ed,
        ed_limited,
        adhesion,
        cooling_w: if ch.cooling_load.is_some() { st.cooling_w } else { 0.0 },
        p_pant: st.p_out[ch.pantograph],
    })
}
