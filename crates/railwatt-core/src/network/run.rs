//! Many trains on one DC network, in step. Each train is planned on the line (once per kind and
//! direction), its trajectory sampled every `time_step_s`, and its chain stepped in time
//! ([`Runner`]). At every step each train on the line asks its pantograph power of its chain
//! with an unlimited catenary; the network is solved with those powers; a train whose
//! regeneration the network cannot take (held at the maximum voltage) solves its step again with
//! what the network takes as its receptivity, so that the rest goes to its rheostat, storage or
//! friction brakes through its own chain. Receptivity is a result.
//!
//! A train whose voltage falls below the low-voltage threshold draws less than its chain asks
//! (the load flow reduces it): it takes the step that power allows (its end speed found by
//! regula falsi between coasting and the speed it aimed at, so that its chain draws what the line
//! gave; it never brakes electrically to feed itself), and from then on drives by its plan's speed
//! along the line ([`super::drive`]), arriving late (`delayed_s`). A train whose chain asks more
//! than the line gives even when coasting (its auxiliaries at a very low voltage) books the
//! excess as `low_voltage_unserved_kwh`.

use super::drive::{set_end, Driver};
use super::flow::{Flow, Load, LoadState, Network};
use crate::error::{Error, Result, SpecIssue};
use crate::numeric::illinois;
use crate::planner::Plan;
use crate::profile::Trajectory;
use crate::results::{Columns, Summary};
use crate::simulate::{Model, Runner};
use crate::spec::case::{resolve, CaseSpec, Task};
use crate::spec::network::NetworkSpec;
use crate::spec::{ReceptivityAt, Smoothing};
use serde::{Deserialize, Serialize};

/// A network run as the front ends give it: the network, the kinds of train (cases with the
/// line as their track), and the trains.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NetworkRunSpec {
    pub network: serde_json::Value,
    pub cases: Vec<CaseSpec>,
    pub trains: Vec<TrainEntry>,
    #[serde(default = "one_second")]
    pub time_step_s: f64,
    /// Keep the time series (the network's, and each train's position, power and voltage).
    #[serde(default = "yes")]
    pub record: bool,
}

/// How often one step's network is solved again after trains re-solved their chains.
const MAX_RESOLVES: usize = 8;
/// The voltage map (recorded runs): at most this many time bins, and grid points along the line
/// at the first of these spacings (m) that needs at most `MAP_POINTS`.
const MAP_BINS: usize = 720;
const MAP_POINTS: f64 = 250.0;
const MAP_SPACINGS_M: [f64; 10] = [10.0, 20.0, 50.0, 100.0, 200.0, 250.0, 500.0, 1000.0, 2000.0, 5000.0];
/// The window of the substations' mean power, s.
const MEAN_WINDOW_S: f64 = 900.0;

fn one_second() -> f64 {
    1.0
}
fn yes() -> bool {
    true
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainEntry {
    pub id: String,
    /// Index into the run's `cases`.
    pub case: usize,
    /// The network track it runs on.
    pub track: String,
    #[serde(default)]
    pub direction: Direction,
    /// When it leaves its first station, s.
    pub departure_s: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// Toward increasing `distance_km`.
    #[default]
    Forward,
    Backward,
}

/// A kind of train planned in one direction: its model and sampled trajectory, and where on the
/// route its positions lie.
struct Prepared {
    model: Model,
    traj: Trajectory,
    /// Route km of its start, and +1 / -1 as it runs.
    start_km: f64,
    sign: f64,
    warnings: Vec<String>,
}

fn prepare(case: &CaseSpec, direction: Direction, dt: f64) -> Result<Prepared> {
    let c = resolve(case.docs(), Task::PlanAndSimulate)?;
    let run = || -> Result<Prepared> {
        let topology = c.topology.as_ref().ok_or_else(|| Error::spec("case", "topology", "no topology was chosen"))?;
        let line = c.track.as_ref().ok_or_else(|| Error::spec("case", "track", "a train on a network needs the line as its track"))?;
        let track = match direction {
            Direction::Forward => line.clone(),
            Direction::Backward => line.reversed(),
        };
        let mut warnings = c.warnings.clone();
        let mut options = c.options.clone();
        if options.receptivity_at != ReceptivityAt::Pantograph {
            warnings.push("receptivity_at: on a network the line takes back what it can at the pantograph (dc_link is not used)".into());
            options.receptivity_at = ReceptivityAt::Pantograph;
        }
        let model = Model::compile(&c.train, topology, &options)?;
        let plan: Plan = crate::plan_specs(&c.train, &track, &c.plan_options, Some((topology, &options)))?;
        let traj = Trajectory::from_spec(&plan.resampled_profile(dt), Smoothing::Off)?;
        let (first, last) = (line.rows[0].distance_km, line.rows[line.rows.len() - 1].distance_km);
        let (start_km, sign) = match direction {
            Direction::Forward => (first, 1.0),
            Direction::Backward => (last, -1.0),
        };
        Ok(Prepared { model, traj, start_km, sign, warnings })
    };
    run().map_err(|e| c.named(e))
}

/// One train of the run as it went.
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct TrainOut {
    pub id: String,
    pub train: String,
    pub track: String,
    pub direction: Direction,
    pub departure_s: f64,
    pub arrival_s: f64,
    /// What the network gave it (and took back), kWh.
    pub energy_pantograph_net_kwh: f64,
    pub energy_regenerated_kwh: f64,
    /// Regeneration the network could not take (to its rheostat, storage or friction brakes).
    pub curtailed_kwh: f64,
    pub voltage_min_v: f64,
    pub voltage_max_v: f64,
    /// Time below the network's low-voltage threshold, and what it could not draw there.
    pub low_voltage_s: f64,
    pub low_voltage_shortfall_kwh: f64,
    /// How much later than planned it arrived because low voltage slowed it, resolved to the
    /// run's step (`null`: it was not slowed; 0: by less than a step).
    pub delayed_s: Option<f64>,
    /// What its chain drew beyond what the line gave, where even coasting asked more (kWh).
    pub low_voltage_unserved_kwh: f64,
    /// The train's own summary (its chain's energies and balances).
    pub summary: Summary,
}

#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct SubstationOut {
    pub name: String,
    pub position_km: f64,
    pub in_service: bool,
    /// From the grid, net of what it fed back (after its inverter), kWh.
    pub energy_kwh: f64,
    pub energy_fed_back_kwh: f64,
    pub losses_kwh: f64,
    pub peak_power_kw: f64,
    /// The highest mean power over any 15 minutes of the run (the whole run if shorter).
    pub peak_power_15min_kw: f64,
    pub rms_current_a: f64,
    pub peak_current_a: f64,
}

/// The network's summary (`railwatt network run --json`).
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct NetworkSummary {
    pub network: String,
    pub trains_count: usize,
    pub start_s: f64,
    pub end_s: f64,
    pub time_step_s: f64,
    pub steps: usize,
    pub network_solves: usize,
    /// Newton iterations over all the solves.
    pub newton_iterations: usize,
    /// From the grid into all substations, net of what reversible ones fed back.
    pub energy_substations_kwh: f64,
    pub energy_substations_fed_back_kwh: f64,
    pub energy_trains_pantograph_net_kwh: f64,
    pub energy_conductor_losses_kwh: f64,
    pub energy_contact_losses_kwh: f64,
    pub energy_rail_losses_kwh: f64,
    pub energy_substation_losses_kwh: f64,
    /// Fed into the line by braking trains.
    pub energy_regenerated_kwh: f64,
    /// Of that, what other trains drew in the same steps (at most their demand).
    pub energy_regenerated_used_by_trains_kwh: f64,
    /// Offered by braking trains but not taken by the line (held at the maximum voltage).
    pub energy_regeneration_curtailed_kwh: f64,
    pub energy_low_voltage_shortfall_kwh: f64,
    /// |substations - trains - conductor losses - substation losses| / throughput.
    pub network_balance_residual: f64,
    /// At the trains' pantographs and the substations' busbars.
    pub voltage_min_v: f64,
    pub voltage_max_v: f64,
    /// The network's limits: where regeneration is held, where drawing is reduced from, where it
    /// stops, and the nominal voltage.
    pub max_voltage_v: f64,
    pub low_voltage_threshold_v: f64,
    pub min_voltage_v: f64,
    pub nominal_voltage_v: f64,
    pub substations: Vec<SubstationOut>,
    pub trains: Vec<TrainOut>,
    pub warnings: Vec<String>,
}

/// A network run's results: the summary, the network's time series (one row per step, with each
/// substation's power and its mean over the last 15 minutes), the trains' (one row per train and
/// step on the line) and the voltage map (the lowest and highest voltage along each track, on a
/// grid of positions, per time bin), when recorded.
#[derive(Debug, Clone)]
pub struct NetworkResults {
    pub summary: NetworkSummary,
    pub network: Columns,
    pub trains: Columns,
    pub voltage_map: Columns,
}

/// The lowest and highest voltage along each track at grid points, over time bins of a few steps.
struct VoltageMap {
    xs: Vec<f64>,
    bin_steps: usize,
    lo: Vec<Vec<f64>>,
    hi: Vec<Vec<f64>>,
    sample: Vec<f64>,
    cols: Columns,
}

impl VoltageMap {
    /// A map over `[from_m, to_m]` for `tracks` tracks and a run of `n_steps`.
    fn new(from_m: f64, to_m: f64, tracks: usize, n_steps: usize) -> VoltageMap {
        let span = (to_m - from_m).max(0.0);
        let dx = MAP_SPACINGS_M.iter().copied().find(|d| span / d <= MAP_POINTS).unwrap_or(span / MAP_POINTS).max(1.0);
        let (a, b) = ((from_m / dx).floor() as i64, (to_m / dx).ceil() as i64);
        let xs: Vec<f64> = (a..=b).map(|i| i as f64 * dx).collect();
        let mut cols = Columns::default();
        for name in ["time_s", "track", "position_km", "voltage_min_v", "voltage_max_v"] {
            cols.add(name, 0);
        }
        let n = xs.len();
        VoltageMap {
            bin_steps: n_steps.div_ceil(MAP_BINS).max(1),
            lo: vec![vec![f64::INFINITY; n]; tracks],
            hi: vec![vec![f64::NEG_INFINITY; n]; tracks],
            sample: vec![0.0; n],
            xs,
            cols,
        }
    }

    /// Takes in one step's flow; at the end of a bin (or of the run), writes the bin's rows.
    fn record(&mut self, flow: &Flow, step: usize, last: bool, bin_start_s: impl Fn(usize) -> f64) {
        for t in 0..self.lo.len() {
            flow.sample_voltage(t, &self.xs, &mut self.sample);
            for (p, &u) in self.sample.iter().enumerate() {
                self.lo[t][p] = self.lo[t][p].min(u);
                self.hi[t][p] = self.hi[t][p].max(u);
            }
        }
        if (step + 1).is_multiple_of(self.bin_steps) || last {
            let t0 = bin_start_s(step - step % self.bin_steps);
            for t in 0..self.lo.len() {
                for (p, &x) in self.xs.iter().enumerate() {
                    let row = [t0, t as f64, x / 1e3, self.lo[t][p], self.hi[t][p]];
                    for (c, v) in self.cols.data.iter_mut().zip(row) {
                        c.push(v);
                    }
                }
                self.lo[t].fill(f64::INFINITY);
                self.hi[t].fill(f64::NEG_INFINITY);
            }
        }
    }
}

/// Per-substation sums over the run.
#[derive(Default, Clone)]
struct SubAcc {
    grid_j: f64,
    abs_j: f64,
    fed_back_j: f64,
    loss_j: f64,
    i2s: f64,
    peak_w: f64,
    peak_i: f64,
    /// Grid power per step, for the 15-minute means.
    power_w: Vec<f64>,
}

#[derive(Default, Clone)]
struct TrainAcc {
    net_j: f64,
    regen_j: f64,
    curtailed_j: f64,
    v_min: f64,
    v_max: f64,
    low_s: f64,
    shortfall_j: f64,
    unserved_j: f64,
}

/// Runs the trains on the network (see the module).
pub fn run_network(spec: &NetworkRunSpec, progress: &dyn Fn(usize, usize)) -> Result<NetworkResults> {
    let net_spec: NetworkSpec = crate::spec::from_value("network", &spec.network)?;
    let net = Network::compile(&net_spec)?;
    let dt = spec.time_step_s;
    let mut issues = Vec::new();
    if !(dt.is_finite() && dt > 0.0 && dt <= 60.0) {
        issues.push(SpecIssue::new("network run", "time_step_s", format!("{dt} s: expected a step in (0, 60] s")));
    }
    if spec.trains.is_empty() {
        issues.push(SpecIssue::new("network run", "trains", "no train runs on the network"));
    }
    let mut tracks = Vec::with_capacity(spec.trains.len());
    for (k, t) in spec.trains.iter().enumerate() {
        let p = format!("trains[{k}]");
        match net_spec.track_index(&t.track) {
            Some(i) => tracks.push(i),
            None => {
                let names: Vec<&str> = net_spec.tracks.iter().map(|t| t.name.as_str()).collect();
                issues.push(SpecIssue::new(
                    "network run",
                    format!("{p}.track"),
                    format!("no track '{}' in the network (its tracks: {})", t.track, names.join(", ")),
                ));
            }
        }
        if t.case >= spec.cases.len() {
            issues.push(SpecIssue::new("network run", format!("{p}.case"), format!("no case {} (there are {})", t.case, spec.cases.len())));
        }
        if !t.departure_s.is_finite() {
            issues.push(SpecIssue::new("network run", format!("{p}.departure_s"), "not a finite number"));
        }
        if spec.trains[..k].iter().any(|o| o.id == t.id) {
            issues.push(SpecIssue::new("network run", format!("{p}.id"), format!("the train id '{}' is used twice", t.id)));
        }
    }
    if !issues.is_empty() {
        return Err(Error::Spec(issues));
    }
    // every kind of train planned once per direction
    let mut kinds: Vec<((usize, Direction), Prepared)> = Vec::new();
    for t in &spec.trains {
        let key = (t.case, t.direction);
        if !kinds.iter().any(|(k, _)| *k == key) {
            kinds.push((key, prepare(&spec.cases[t.case], t.direction, dt)?));
        }
    }
    let kind_of: Vec<usize> = spec.trains.iter().map(|t| kinds.iter().position(|(k, _)| *k == (t.case, t.direction)).unwrap_or(0)).collect();
    // the grid: from the first departure, every dt; each departure on it
    let start = spec.trains.iter().map(|t| t.departure_s).fold(f64::INFINITY, f64::min);
    let mut first_step = Vec::with_capacity(spec.trains.len());
    for (k, t) in spec.trains.iter().enumerate() {
        let q = (t.departure_s - start) / dt;
        if (q - q.round()).abs() > 1e-6 {
            issues.push(SpecIssue::new(
                "network run",
                format!("trains[{k}].departure_s"),
                format!("{} s is not on the {dt} s grid of the run (from {start} s)", t.departure_s),
            ));
        }
        first_step.push(q.round() as usize);
    }
    if !issues.is_empty() {
        return Err(Error::Spec(issues));
    }
    let steps_of: Vec<usize> = kind_of.iter().map(|&k| kinds[k].1.traj.steps()).collect();
    // the run as planned; trains the line slows down make it longer
    let planned_steps = first_step.iter().zip(&steps_of).map(|(a, b)| a + b).max().unwrap_or(0);
    let step_limit = 4 * planned_steps + (3600.0 / dt) as usize;
    // each train's chain, set up at its departure and closed at its arrival (its summary kept)
    let mut runners: Vec<Option<Runner>> = (0..spec.trains.len()).map(|_| None).collect();
    let mut closed: Vec<Option<(usize, Summary)>> = vec![None; spec.trains.len()];

    let n_subs = net.substations.len();
    let mut subs = vec![SubAcc { power_w: Vec::with_capacity(planned_steps), ..Default::default() }; n_subs];
    let mut trains = vec![TrainAcc { v_min: f64::INFINITY, v_max: f64::NEG_INFINITY, ..Default::default() }; spec.trains.len()];
    let (mut contact_j, mut rail_j) = (0.0, 0.0);
    let (mut regen_j, mut regen_used_j) = (0.0, 0.0);
    let (mut v_min, mut v_max) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut solves, mut iterations) = (0usize, 0usize);
    let mut ncols = Columns::default();
    let mut tcols = Columns::default();
    if spec.record {
        for name in [
            "time_s",
            "trains_on_line",
            "power_substations_kw",
            "power_trains_kw",
            "losses_conductors_kw",
            "losses_substations_kw",
            "voltage_min_v",
            "voltage_max_v",
        ] {
            ncols.add(name, 0);
        }
        for s in &net.substations {
            ncols.add(format!("power_{}_kw", s.name), 0);
        }
        for name in ["time_s", "train", "position_km", "speed_kmh", "power_kw", "accepted_kw", "voltage_v", "state"] {
            tcols.add(name, 0);
        }
    }

    let mut map = spec.record.then(|| {
        // the line's extent: its substations and where the trains start and end
        let ends = kinds.iter().flat_map(|(_, p)| {
            let s = &p.traj.position_m;
            [p.start_km * 1e3, p.start_km * 1e3 + p.sign * (s[s.len() - 1] - s[0])]
        });
        let (lo, hi) = net.substations.iter().map(|s| s.x_m).chain(ends).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| (lo.min(x), hi.max(x)));
        VoltageMap::new(lo, hi, net.tracks.len(), planned_steps)
    });
    let mut active: Vec<usize> = Vec::new();
    let mut loads: Vec<Load> = Vec::new();
    let mut offered: Vec<f64> = Vec::new();
    // which trains the line held at the maximum voltage in the last step: the next step's guess
    let mut held = vec![false; spec.trains.len()];
    let mut guess: Vec<bool> = Vec::new();
    // the trains the line slowed down, driving by their plans' speeds; those at their ends
    let mut drivers: Vec<Option<Driver>> = vec![None; spec.trains.len()];
    let mut done = vec![false; spec.trains.len()];
    let mut running = spec.trains.len();
    let mut standing_s = vec![0.0; spec.trains.len()];
    let mut step = 0;
    while running > 0 {
        if step % 600 == 0 {
            progress(step, planned_steps.max(step));
        }
        if step >= step_limit {
            let late: Vec<&str> = (0..done.len()).filter(|&k| !done[k]).map(|k| spec.trains[k].id.as_str()).collect();
            return Err(Error::Simulation(format!(
                "the trains {} did not reach the ends of their runs by t = {} s",
                late.join(", "),
                start + step as f64 * dt
            )));
        }
        active.clear();
        loads.clear();
        offered.clear();
        for (k, slot) in runners.iter_mut().enumerate() {
            if step < first_step[k] || done[k] {
                continue;
            }
            let i = step - first_step[k];
            let p = &kinds[kind_of[k]].1;
            let r = match slot {
                Some(r) => r,
                None => slot.insert(Runner::new(&p.model, &p.traj, false)?),
            };
            if let Some(d) = &drivers[k] {
                d.extend(&p.model.vehicle, &p.traj, r.trajectory_mut(), i, dt);
            }
            let power = r.solve(i, f64::INFINITY)?;
            let tr = r.trajectory();
            let s_mid = 0.5 * (tr.position_m[i] + tr.position_m[i + 1]);
            active.push(k);
            offered.push(power);
            loads.push(Load { track: tracks[k], x_m: (p.start_km * 1e3) + p.sign * s_mid, power_w: power });
        }
        let t = start + step as f64 * dt;
        guess.clear();
        guess.extend(active.iter().map(|&k| held[k]));
        let mut flow: Flow = net.solve_from(&loads, &guess).map_err(|e| at_time(e, t))?;
        solves += 1;
        iterations += flow.newton_iterations;
        // a train held at the maximum voltage solves its step again with what the line takes
        // back as its receptivity; where its chain then feeds back less (its rheostat full, say),
        // the line is solved again with what it now feeds back
        for _ in 0..MAX_RESOLVES {
            let mut changed = false;
            for (j, &k) in active.iter().enumerate() {
                let lr = &flow.loads[j];
                if lr.state != LoadState::Curtailed {
                    continue;
                }
                let i = step - first_step[k];
                let Some(r) = runners[k].as_mut() else { continue };
                let p_new = r.solve(i, (-lr.accepted_w).max(0.0))?;
                if (p_new - lr.accepted_w).abs() > 1e-9 * offered[j].abs() + 1e-6 {
                    loads[j].power_w = p_new;
                    changed = true;
                }
            }
            if !changed {
                break;
            }
            guess.clear();
            guess.extend(flow.loads.iter().map(|l| l.state == LoadState::Curtailed));
            flow = net.solve_from(&loads, &guess).map_err(|e| at_time(e, t))?;
            solves += 1;
            iterations += flow.newton_iterations;
        }
        // a train the line gives less than its step needs takes the step that power allows, and
        // from then on drives by its plan
        for (j, &k) in active.iter().enumerate() {
            let lr = &flow.loads[j];
            if lr.state != LoadState::LowVoltage || lr.accepted_w >= offered[j] * (1.0 - 1e-9) {
                continue;
            }
            let i = step - first_step[k];
            let p = &kinds[kind_of[k]].1;
            let Some(r) = runners[k].as_mut() else { continue };
            if !has_traction(r, p, i) {
                // standing or coasting already: its chain asks what it asks, beyond what it was given
                trains[k].unserved_j += (offered[j] - lr.accepted_w).max(0.0) * dt;
                continue;
            }
            if drivers[k].is_none() {
                drivers[k] = Some(Driver::new(&p.traj, r.trajectory().position_m[i]));
            }
            let drawn = slow_step(r, p, i, dt, lr.accepted_w, offered[j])?;
            trains[k].unserved_j += (drawn - lr.accepted_w).max(0.0) * dt;
        }
        for (j, &k) in active.iter().enumerate() {
            let Some(r) = runners[k].as_mut() else { continue };
            r.commit();
            held[k] = flow.loads[j].state == LoadState::Curtailed;
            let i = step - first_step[k];
            let tr = r.trajectory();
            let (x1, v1) = (tr.position_m[i + 1], tr.speed_mps[i + 1]);
            match drivers[k].as_mut() {
                Some(d) => {
                    d.advance(x1, v1, dt);
                    done[k] = d.done;
                    standing_s[k] = if v1 == 0.0 && !d.dwelling() { standing_s[k] + dt } else { 0.0 };
                    if standing_s[k] > 600.0 && !d.done {
                        return Err(Error::Simulation(format!(
                            "at t = {} s: the train {} cannot move on at {:.0} m of its run: the line gives it too little",
                            start + step as f64 * dt,
                            spec.trains[k].id,
                            x1
                        )));
                    }
                }
                None => done[k] = i + 1 == steps_of[k],
            }
            if done[k] {
                running -= 1;
            }
        }
        // book the step
        let (mut drawn, mut fed) = (0.0, 0.0);
        for (j, &k) in active.iter().enumerate() {
            let lr = &flow.loads[j];
            let a = &mut trains[k];
            a.net_j += lr.accepted_w * dt;
            if lr.accepted_w < 0.0 {
                a.regen_j += -lr.accepted_w * dt;
                fed += -lr.accepted_w;
            } else {
                drawn += lr.accepted_w;
            }
            if lr.state == LoadState::Curtailed {
                a.curtailed_j += (lr.accepted_w - offered[j]) * dt;
            }
            if lr.state == LoadState::LowVoltage {
                a.low_s += dt;
                a.shortfall_j += (offered[j] - lr.accepted_w) * dt;
            }
            a.v_min = a.v_min.min(lr.voltage_v);
            a.v_max = a.v_max.max(lr.voltage_v);
            v_min = v_min.min(lr.voltage_v);
            v_max = v_max.max(lr.voltage_v);
        }
        let mut back_dc = 0.0;
        for (a, (s, r)) in subs.iter_mut().zip(net.substations.iter().zip(&flow.substations)) {
            a.grid_j += r.grid_power_w * dt;
            a.abs_j += r.grid_power_w.abs() * dt;
            a.fed_back_j += (-r.grid_power_w).max(0.0) * dt;
            a.loss_j += r.loss_w * dt;
            a.i2s += r.current_a * r.current_a * dt;
            a.peak_w = a.peak_w.max(r.grid_power_w);
            a.peak_i = a.peak_i.max(r.current_a.abs());
            a.power_w.push(r.grid_power_w);
            back_dc += (-r.power_w).max(0.0);
            if s.in_service {
                v_min = v_min.min(r.voltage_v);
                v_max = v_max.max(r.voltage_v);
            }
        }
        regen_j += fed * dt;
        regen_used_j += (fed - back_dc).max(0.0).min(drawn) * dt;
        contact_j += flow.contact_loss_w * dt;
        rail_j += flow.rail_loss_w * dt;
        if let Some(m) = map.as_mut() {
            m.record(&flow, step, running == 0, |k| start + k as f64 * dt);
        }
        if spec.record {
            let subs_w: f64 = flow.substations.iter().map(|s| s.grid_power_w).sum();
            let trains_w: f64 = flow.loads.iter().map(|l| l.accepted_w).sum();
            let sub_loss: f64 = flow.substations.iter().map(|s| s.loss_w).sum();
            let (lo, hi) = flow.loads.iter().fold((f64::NAN, f64::NAN), |(lo, hi), l| (lo.min(l.voltage_v), hi.max(l.voltage_v)));
            let row = [t, active.len() as f64, subs_w / 1e3, trains_w / 1e3, flow.conductor_loss_w() / 1e3, sub_loss / 1e3, lo, hi];
            for (c, v) in ncols.data.iter_mut().zip(row.iter().copied().chain(flow.substations.iter().map(|s| s.grid_power_w / 1e3))) {
                c.push(v);
            }
            for (j, &k) in active.iter().enumerate() {
                let lr = &flow.loads[j];
                let i = step - first_step[k];
                let state = match lr.state {
                    LoadState::Free => 0.0,
                    LoadState::Curtailed => 1.0,
                    LoadState::LowVoltage => 2.0,
                };
                let Some(r) = runners[k].as_ref() else { continue };
                let tr = r.trajectory();
                let v_kmh = 0.5 * (tr.speed_mps[i] + tr.speed_mps[i + 1]) * 3.6;
                let row = [t, k as f64, loads[j].x_m / 1e3, v_kmh, offered[j] / 1e3, lr.accepted_w / 1e3, lr.voltage_v, state];
                for (c, v) in tcols.data.iter_mut().zip(row) {
                    c.push(v);
                }
            }
        }
        for &k in &active {
            if done[k] {
                if let Some(r) = runners[k].take() {
                    let steps = r.trajectory().steps();
                    closed[k] = Some((steps, r.finish().summary));
                }
            }
        }
        step += 1;
    }
    let n_steps = step;
    progress(n_steps, n_steps);

    let window = ((MEAN_WINDOW_S / dt).round() as usize).max(1);
    let means: Vec<Vec<f64>> = subs.iter().map(|a| sliding_means(&a.power_w, window)).collect();
    if spec.record {
        for (s, m) in net.substations.iter().zip(&means) {
            let c = ncols.add(format!("power_{}_15min_kw", s.name), 0);
            ncols.data[c] = m.iter().map(|w| w / 1e3).collect();
        }
    }
    let substations_out: Vec<SubstationOut> = net
        .substations
        .iter()
        .zip(subs.iter().zip(&means))
        .map(|(s, (a, means))| SubstationOut {
            name: s.name.clone(),
            position_km: s.x_m / 1e3,
            in_service: s.in_service,
            energy_kwh: a.grid_j / 3.6e6,
            energy_fed_back_kwh: a.fed_back_j / 3.6e6,
            losses_kwh: a.loss_j / 3.6e6,
            peak_power_kw: a.peak_w / 1e3,
            peak_power_15min_kw: means.iter().copied().fold(f64::NAN, f64::max) / 1e3,
            rms_current_a: if n_steps > 0 { (a.i2s / (n_steps as f64 * dt)).sqrt() } else { 0.0 },
            peak_current_a: a.peak_i,
        })
        .collect();
    let mut warnings: Vec<String> = Vec::new();
    for (_, p) in &kinds {
        for w in &p.warnings {
            if !warnings.contains(w) {
                warnings.push(w.clone());
            }
        }
    }
    let mut trains_out = Vec::with_capacity(spec.trains.len());
    for (k, c) in closed.into_iter().enumerate() {
        let (steps, summary) = c.ok_or_else(|| Error::Simulation(format!("the train {} did not run", spec.trains[k].id)))?;
        let a = &trains[k];
        let t = &spec.trains[k];
        trains_out.push(TrainOut {
            id: t.id.clone(),
            train: summary.train.clone(),
            track: t.track.clone(),
            direction: t.direction,
            departure_s: t.departure_s,
            arrival_s: t.departure_s + steps as f64 * dt,
            energy_pantograph_net_kwh: a.net_j / 3.6e6,
            energy_regenerated_kwh: a.regen_j / 3.6e6,
            curtailed_kwh: a.curtailed_j / 3.6e6,
            voltage_min_v: a.v_min,
            voltage_max_v: a.v_max,
            low_voltage_s: a.low_s,
            low_voltage_shortfall_kwh: a.shortfall_j / 3.6e6,
            // resolved to the step: its arrival and the sampled plan's both lie on the grid, the plan's
            // rounded up from where it really stops, so one slowed by less than a step shows 0
            delayed_s: drivers[k].as_ref().map(|_| (steps as f64 - steps_of[k] as f64).max(0.0) * dt),
            low_voltage_unserved_kwh: a.unserved_j / 3.6e6,
            summary,
        });
    }
    let low: Vec<&TrainAcc> = trains.iter().filter(|a| a.low_s > 0.0).collect();
    if !low.is_empty() {
        let late: Vec<f64> = trains_out.iter().filter_map(|t| t.delayed_s).collect();
        warnings.push(format!(
            "{} of {} trains ran below the low-voltage threshold ({:.0} V), {:.0} s in all (trains[].low_voltage_s); {} of them were slowed down, arriving {:.0} s late in all (trains[].delayed_s)",
            low.len(),
            trains.len(),
            net.threshold_v,
            low.iter().map(|a| a.low_s).sum::<f64>(),
            late.len(),
            late.iter().sum::<f64>()
        ));
    }
    let unserved: f64 = trains.iter().map(|a| a.unserved_j).sum::<f64>() / 3.6e6;
    if unserved > 1e-6 {
        warnings.push(format!("trains' chains asked {unserved:.3} kWh more than the line gave even when coasting (trains[].low_voltage_unserved_kwh)"));
    }
    let grid_j: f64 = subs.iter().map(|a| a.grid_j).sum();
    let cond_j = contact_j + rail_j;
    let sub_loss_j: f64 = subs.iter().map(|a| a.loss_j).sum();
    let trains_j: f64 = trains.iter().map(|a| a.net_j).sum();
    // what passed through: the substations' energy both ways, the trains' both ways
    let throughput = subs.iter().map(|a| a.abs_j).sum::<f64>() + trains.iter().map(|a| a.net_j + 2.0 * a.regen_j).sum::<f64>() + 1.0;
    let summary = NetworkSummary {
        network: net.name.clone(),
        trains_count: spec.trains.len(),
        start_s: start,
        end_s: start + n_steps as f64 * dt,
        time_step_s: dt,
        steps: n_steps,
        network_solves: solves,
        newton_iterations: iterations,
        energy_substations_kwh: grid_j / 3.6e6,
        energy_substations_fed_back_kwh: subs.iter().map(|a| a.fed_back_j).sum::<f64>() / 3.6e6,
        energy_trains_pantograph_net_kwh: trains_j / 3.6e6,
        energy_conductor_losses_kwh: cond_j / 3.6e6,
        energy_contact_losses_kwh: contact_j / 3.6e6,
        energy_rail_losses_kwh: rail_j / 3.6e6,
        energy_substation_losses_kwh: sub_loss_j / 3.6e6,
        energy_regenerated_kwh: regen_j / 3.6e6,
        energy_regenerated_used_by_trains_kwh: regen_used_j / 3.6e6,
        energy_regeneration_curtailed_kwh: trains.iter().map(|a| a.curtailed_j).sum::<f64>() / 3.6e6,
        energy_low_voltage_shortfall_kwh: trains.iter().map(|a| a.shortfall_j).sum::<f64>() / 3.6e6,
        network_balance_residual: (grid_j - trains_j - cond_j - sub_loss_j).abs() / throughput,
        voltage_min_v: v_min,
        voltage_max_v: v_max,
        max_voltage_v: net.max_v,
        low_voltage_threshold_v: net.threshold_v,
        min_voltage_v: net.min_v,
        nominal_voltage_v: net.nominal_v,
        substations: substations_out,
        trains: trains_out,
        warnings,
    };
    let voltage_map = map.map(|m| m.cols).unwrap_or_default();
    Ok(NetworkResults { summary, network: ncols, trains: tcols, voltage_map })
}

fn at_time(e: Error, t: f64) -> Error {
    match e {
        Error::Simulation(m) => Error::Simulation(format!("at t = {t} s: {m}")),
        other => other,
    }
}

/// At each value, the mean of the `window` values that end there (of all of them when there are
/// fewer); NaN where the window is not full yet. Its highest value is the substation's peak mean.
fn sliding_means(values: &[f64], window: usize) -> Vec<f64> {
    let w = window.min(values.len()).max(1);
    let mut out = vec![f64::NAN; values.len()];
    let mut sum = 0.0;
    for (i, v) in values.iter().enumerate() {
        sum += v;
        if i >= w {
            sum -= values[i - w];
        }
        if i + 1 >= w {
            out[i] = sum / w as f64;
        }
    }
    out
}

/// The wheel force of step `i` of a train's trajectory, at end speed `v1` (N).
fn wheel_force(veh: &crate::vehicle::Vehicle, tr: &Trajectory, i: usize, v1: f64) -> f64 {
    veh.wheel_force(tr.speed_mps[i], v1, tr.time_s[i + 1] - tr.time_s[i], tr.tunnel[i], tr.gradient_permille[i], tr.curve_radius_m[i])
}

/// Whether step `i` of a train's trajectory drives it (a positive wheel force): what low voltage
/// can slow down.
fn has_traction(r: &Runner, p: &Prepared, i: usize) -> bool {
    let tr = r.trajectory();
    wheel_force(&p.model.vehicle, tr, i, tr.speed_mps[i + 1]) > 0.0
}

/// The step a train takes when the line gives it `given_w` (W) where its plan's step, which draws
/// `aimed_w`, needs more: the highest end speed, between coasting and the speed it aimed at, at
/// which its chain draws at most that. Returns what its chain then draws (more than given only
/// where even coasting asks more).
fn slow_step(r: &mut Runner, p: &Prepared, i: usize, dt: f64, given_w: f64, aimed_w: f64) -> Result<f64> {
    let tr = r.trajectory();
    let aim = tr.speed_mps[i + 1];
    // coasting: the end speed at which the wheel force is zero (no electrodynamic braking); the
    // step keeps the track attributes of sample i, which `set_end` takes from the plan there
    let wheel = |v1: f64| wheel_force(&p.model.vehicle, tr, i, v1);
    let coast = if wheel(aim) <= 0.0 {
        aim // no traction in the step to give up
    } else if wheel(0.0) >= 0.0 {
        0.0
    } else {
        crate::numeric::bisect(aim, 0.0, 1e-9, 200, |v1| wheel(v1) >= 0.0)
    };
    let draw = |r: &mut Runner, v1: f64| -> Result<f64> {
        set_end(r.trajectory_mut(), &p.traj, i, v1, dt);
        r.solve(i, f64::INFINITY)
    };
    let coasting = draw(r, coast)?;
    if coasting > given_w || coast >= aim {
        return Ok(coasting);
    }
    // the chain's power rises smoothly with the end speed: regula falsi, keeping the highest
    // speed seen that draws no more than given (within a milliwatt-scale tolerance of it, so
    // that the line's books and the train's agree)
    let tol = 1e-9 * given_w.abs() + 1e-3;
    let mut best = coast;
    let last = illinois(coast, coasting - given_w, aim, aimed_w - given_w, tol, 1e-12, 60, |v1| {
        let p = draw(r, v1)?;
        if p <= given_w + tol && v1 > best {
            best = v1;
        }
        Ok::<f64, Error>(p - given_w)
    })?;
    draw(r, if last == best { last } else { best })
}

#[cfg(test)]
mod tests {
    use super::sliding_means;

    #[test]
    fn sliding_means_are_full_windows_or_the_whole_run() {
        let m = sliding_means(&[1.0, 2.0, 3.0, 6.0], 2);
        assert!(m[0].is_nan());
        assert_eq!(&m[1..], &[1.5, 2.5, 4.5]);
        // a run shorter than the window: the mean of all of it, at its end
        let m = sliding_means(&[1.0, 2.0, 3.0, 6.0], 10);
        assert!(m[..3].iter().all(|v| v.is_nan()));
        assert_eq!(m[3], 3.0);
        assert!(sliding_means(&[], 3).is_empty());
    }
}
