//! The backward energy simulation: a trajectory pushed from the wheel through the chain to the
//! pantograph, step by step. A pure function of (model, trajectory): each step is solved here,
//! its signals recorded (`recorder.rs`) and its energies booked (`ledger.rs`), from which the
//! summary is made.

mod ledger;
mod lookahead;
mod recorder;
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
    let n = traj.steps();
    if n == 0 {
        return Err(Error::spec("profile", "time_s", "a profile needs at least 2 samples"));
    }
    let mut look = Lookahead::new(model, traj);
    if look.needs_measuring() {
        run(model, traj, &mut look, None)?;
        look.settle(model);
    }
    let mut recorder = Recorder::new(&model.chain, n, record);
    let (ledger, st) = run(model, traj, &mut look, Some(&mut recorder))?;
    let restore_j = restore::restore_energy(model, &st, &ledger.storage_rates_w());
    let summary = Summary::from_ledger(ledger, model, traj, &st, restore_j);
    Ok(Results { columns: recorder.into_columns(), summary })
}

/// One pass of the time loop: the references set, each step solved, then recorded and booked;
/// without a recorder, the look-ahead's first pass, which only observes.
fn run(model: &Model, traj: &Trajectory, look: &mut Lookahead, mut recorder: Option<&mut Recorder>) -> Result<(Ledger, chain::State)> {
    let ch = &model.chain;
    let mut ledger = Ledger::new(ch);
    let mut st = ch.new_state();
    // the largest traction and braking forces adhesion allows, N
    let veh = &model.vehicle;
    let adhesion_n = (veh.adhesion_traction * veh.traction_mass * G, veh.adhesion_braking * veh.traction_mass * G);
    for i in 0..traj.steps() {
        look.set(i, &mut st);
        let r = traj.receptivity_w[i];
        st.receptivity_w = if r.is_nan() { ch.receptivity_w } else { r };
        let step = solve_step(model, traj, &mut st, i, adhesion_n)?;
        match recorder.as_deref_mut() {
            Some(r) => {
                r.record(&step, &st, ch, traj);
                ledger.book(&step, &st, ch, traj);
            }
            None => look.observe(i, &st, model, step.dt),
        }
        ch.commit_storage(&mut st);
    }
    Ok((ledger, st))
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
