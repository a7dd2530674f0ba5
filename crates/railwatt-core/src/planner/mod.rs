//! The trajectory planner (report chapter 3, manual 4.3): from a track with its timetable and the
//! vehicle dynamics to a speed profile of constant-acceleration steps, in one of the three modes of
//! Fig. 37 (fitted section by section to the scheduled running times by regula falsi) or in the
//! energy-optimal mode ([`optimal`]).

pub mod line;
pub mod optimal;
pub mod section;

use crate::error::{Error, Issues, Result};
pub use crate::spec::plan_options::{Mode, Objective, PlanOptions};
use crate::spec::track::TrackSpec;
use crate::spec::ProfileSpec;
use crate::vehicle::Vehicle;
use line::{Line, SectionGrid};
use optimal::{PantographMap, StepCost};
use section::{Drive, DriveParams, Driver, SectionRun};
use serde::Serialize;

/// One constant-acceleration step of the planned trajectory.
#[derive(Debug, Clone, Copy)]
pub struct Step {
    pub t: f64,
    pub dt: f64,
    pub s: f64,
    pub ds: f64,
    pub v0: f64,
    pub v1: f64,
    pub drive: Drive,
    pub gradient_permille: f64,
    pub radius: f64,
    pub tunnel: bool,
    pub neutral: bool,
    pub electrified: bool,
    /// The catenary's receptivity, W (NaN: the train's).
    pub receptivity_w: f64,
}

/// The track attributes a planned step carries, as the profile columns the simulation reads back.
pub const TRACK_COLUMNS: [&str; 6] = ["gradient_permille", "curve_radius_m", "tunnel", "neutral_section", "electrified", "receptivity_kw"];

impl Step {
    pub fn acceleration(&self) -> f64 {
        (self.v1 - self.v0) / self.dt
    }

    /// The curve radius as a profile gives it (a straight track as the profiles' straight radius).
    pub fn profile_radius(&self) -> f64 {
        if self.radius.is_finite() {
            self.radius
        } else {
            crate::profile::STRAIGHT_M
        }
    }

    /// The step's values of [`TRACK_COLUMNS`] (flags as 1/0).
    pub fn track_values(&self) -> [f64; 6] {
        let flag = |b: bool| if b { 1.0 } else { 0.0 };
        [self.gradient_permille, self.profile_radius(), flag(self.tunnel), flag(self.neutral), flag(self.electrified), self.receptivity_w * 1e-3]
    }
}

/// A sample of the planned trajectory: time, position, speed, the acceleration of the step it
/// lies in, and that step (its mode and track attributes).
#[derive(Debug, Clone, Copy)]
pub struct Sample {
    pub t: f64,
    pub s: f64,
    pub v: f64,
    pub a: f64,
    pub step: Step,
}

/// A section: scheduled against achieved.
#[derive(Debug, Clone, Serialize)]
pub struct SectionResult {
    pub from: String,
    pub to: String,
    /// Where it starts and ends on the line (the track's `distance_km`).
    pub start_km: f64,
    pub end_km: f64,
    pub distance_km: f64,
    pub scheduled_s: f64,
    pub achieved_s: f64,
    /// The mode it was driven in: the requested one, or `all-out` where the timetable cannot be kept.
    pub mode: String,
    pub p_va: f64,
    /// Coasting start as a fraction of the section (`null` without coasting).
    pub b_c: Option<f64>,
    /// How much slower than scheduled even all-out, s (0 when the timetable is kept).
    pub shortfall_s: f64,
    pub all_out_s: f64,
    /// Traction energy at the wheel of the section, kWh.
    pub energy_wheel_traction_kwh: f64,
    /// Energy-optimal mode: the time price the section was planned with, kW: the energy one more
    /// second of running time would save (for the pantograph objective, net of the standstill draw
    /// that second would cost anyway; it can be negative there).
    pub time_price_kw: Option<f64>,
}

#[derive(Debug, Clone)]
pub struct Plan {
    pub track: String,
    pub mode: Mode,
    pub objective: Option<Objective>,
    pub steps: Vec<Step>,
    pub sections: Vec<SectionResult>,
    pub duration_s: f64,
    pub distance_m: f64,
    pub energy_wheel_traction_j: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct PlanSummary {
    pub track: String,
    pub mode: String,
    /// Energy-optimal mode: `wheel` or `pantograph`.
    pub objective: Option<String>,
    pub duration_s: f64,
    pub distance_km: f64,
    pub energy_wheel_traction_kwh: f64,
    pub steps: usize,
    pub sections: Vec<SectionResult>,
}

/// Checks and compiles a track.
pub fn compile_track(track: &TrackSpec) -> Result<Line> {
    let mut is = Issues::new("track");
    track.validate(&mut is);
    if !is.is_empty() {
        return Err(Error::Spec(is.list));
    }
    Ok(Line::new(track))
}

/// Plans a whole track for the vehicle alone (off the wire, traction as its effort curve allows).
pub fn plan(veh: &Vehicle, track: &TrackSpec, opts: &PlanOptions) -> Result<Plan> {
    plan_with(veh, track, opts, None, None)
}

/// Plans a whole track; `pantograph`: the train's chain tabulated for the energy-optimal mode's
/// pantograph objective; `off_wire_w`: the largest traction power at the wheel where there is no
/// catenary, W, as the train's storage serves it (0 without storage; `None`: the effort curve
/// alone). The option `max_power_unelectrified_kw` overrides it.
pub fn plan_with(veh: &Vehicle, track: &TrackSpec, opts: &PlanOptions, pantograph: Option<&PantographMap>, off_wire_w: Option<f64>) -> Result<Plan> {
    let line = compile_track(track)?;
    let mut is = Issues::new("plan_options");
    opts.validate(&mut is);
    let optimal = opts.mode == Mode::EnergyOptimal;
    if optimal && opts.objective == Objective::Pantograph && pantograph.is_none() {
        is.push("objective", "the pantograph objective needs the train's traction chain (plan with a topology and simulation options)");
    }
    let (a_c, b_c) = match veh.comfort {
        Some((a, b)) => (opts.max_acceleration_mps2.unwrap_or(a), opts.max_deceleration_mps2.unwrap_or(b)),
        None => match (opts.max_acceleration_mps2, opts.max_deceleration_mps2) {
            (Some(a), Some(b)) => (a, b),
            _ => return Err(Error::spec("train", "vehicle.comfort", "the planner needs the comfort limits (max_acceleration_mps2, max_deceleration_mps2)")),
        },
    };
    is.positive_upto("max_acceleration_mps2", a_c, 5.0);
    is.positive_upto("max_deceleration_mps2", b_c, 5.0);
    if !is.is_empty() {
        return Err(Error::Spec(is.list));
    }
    let driver = Driver {
        veh,
        a_max: a_c,
        b: b_c,
        remotor_fraction: opts.remotor_fraction,
        p_max_unelectrified: opts.max_power_unelectrified_kw.map(|p| p * 1e3).or(off_wire_w).unwrap_or(f64::INFINITY),
    };
    let name = |i: usize| track.rows[i].stop.clone().unwrap_or_default();
    // every section: its grid and the all-out drive, the fastest possible
    struct Section {
        ia: usize,
        ib: usize,
        sa: f64,
        sb: f64,
        grid: SectionGrid,
        env: Vec<f64>,
        all_out: SectionRun,
        scheduled: f64,
    }
    let mut secs = Vec::with_capacity(line.stations.len().saturating_sub(1));
    for pair in line.stations.windows(2) {
        let ((ia, sa), (ib, sb)) = (pair[0], pair[1]);
        let grid = SectionGrid::new(&line, veh, sa, sb, opts.max_step_m);
        if let Some((k, need)) = driver.brakes_fail(&grid) {
            return Err(Error::spec(
                "train",
                "vehicle.max_brake_force_kn",
                format!(
                    "{:.0} kN cannot hold the train on the descent at km {:.3} (section {} -> {}): it needs more than {:.0} kN",
                    veh.brake_force_max / 1e3,
                    grid.s[k] / 1e3,
                    name(ia),
                    name(ib),
                    need / 1e3
                ),
            ));
        }
        let (env, all_out) = driver.all_out(&grid);
        if let Some(x) = all_out.stalled_at {
            let k = grid.s.partition_point(|&s| s <= x).saturating_sub(1).min(grid.steps() - 1);
            let why = if grid.electrified[k] {
                "gradient too steep for its traction"
            } else if driver.p_max_unelectrified > 0.0 {
                "no catenary here, and too little traction power off the wire (max_power_unelectrified_kw)"
            } else {
                "no catenary here and no traction without it: the train carries no storage that serves it"
            };
            return Err(Error::Simulation(format!("section {} -> {}: the train cannot move on at km {:.3} ({why})", name(ia), name(ib), x / 1e3)));
        }
        secs.push(Section { ia, ib, sa, sb, grid, env, all_out, scheduled: track.scheduled_s(ia, ib) });
    }
    let dwells: f64 = (1..line.stations.len().saturating_sub(1)).map(|w| track.rows[line.stations[w].0].dwell_s()).sum();
    let all_out_total: f64 = secs.iter().map(|x| x.all_out.time_s).sum();
    let total = match (opts.total_time_s, opts.time_margin_percent) {
        (Some(t), _) => {
            let running = t - dwells;
            if running < all_out_total - opts.tolerance_s {
                return Err(Error::spec(
                    "plan_options",
                    "total_time_s",
                    format!("{t:.1} s is less than the all-out running time {all_out_total:.1} s plus the dwells {dwells:.1} s: the run cannot be that fast"),
                ));
            }
            Some(running)
        }
        (None, Some(m)) => Some(all_out_total * (1.0 + m / 100.0)),
        (None, None) => None,
    };
    // how each section is driven: (run, mode used, drive parameters, time price)
    let mut driven: Vec<(SectionRun, Mode, DriveParams, Option<f64>)> = Vec::with_capacity(secs.len());
    let all_out_params = DriveParams { p_va: 1.0, b_c: None };
    if optimal {
        let cost = match (opts.objective, pantograph) {
            (Objective::Pantograph, Some(m)) => StepCost::Pantograph(m),
            _ => StepCost::Wheel,
        };
        // sections that all-out cannot keep to the timetable are driven all-out
        let chosen: Vec<usize> = (0..secs.len()).filter(|&i| total.is_some() || secs[i].all_out.time_s < secs[i].scheduled - opts.tolerance_s).collect();
        let cases: Vec<optimal::Case> =
            chosen.iter().map(|&i| optimal::Case { grid: &secs[i].grid, all_out: &secs[i].all_out, sa: secs[i].sa, sb: secs[i].sb }).collect();
        let targets: Vec<f64> = chosen.iter().map(|&i| secs[i].scheduled).collect();
        let res = optimal::Resolution { speed_step_mps: opts.speed_step_mps, coarse_step_m: 50.0, coarse_speed_step_mps: 0.5, band_mps: 1.0 };
        let mut sols: Vec<Option<optimal::Solution>> = (0..secs.len()).map(|_| None).collect();
        for (&i, sol) in chosen.iter().zip(optimal::plan_sections(&driver, &line, &cases, &targets, total, cost, res, opts.tolerance_s)?) {
            sols[i] = Some(sol);
        }
        for (sec, sol) in secs.iter().zip(sols) {
            match sol {
                // a section the optimum cannot keep to its time (the fastest is all-out) is driven all-out
                Some(sol) if total.is_some() || sol.run.time_s <= sec.scheduled + opts.tolerance_s.max(1.0) => {
                    driven.push((sol.run, Mode::EnergyOptimal, all_out_params, Some(cost.time_price(sol.lambda_w))))
                }
                _ => driven.push((sec.all_out.clone(), Mode::AllOut, all_out_params, None)),
            }
        }
    } else {
        for sec in &secs {
            let mut run = sec.all_out.clone();
            let (mut params, mut used) = (all_out_params, Mode::AllOut);
            if opts.mode != Mode::AllOut && sec.all_out.time_s < sec.scheduled - opts.tolerance_s {
                params = fit(&driver, &sec.grid, opts.mode, sec.scheduled, opts.tolerance_s, &sec.env, &mut run);
                used = opts.mode;
                driver.run(&sec.grid, params, &sec.env, &mut run);
            }
            driven.push((run, used, params, None));
        }
    }

    let mut steps = Vec::new();
    let mut sections = Vec::new();
    let first = &track.rows[line.stations[0].0];
    let mut t = first.departure_s.or(first.arrival_s).unwrap_or(0.0);
    for (w, (sec, (run, used, params, price))) in secs.iter().zip(&driven).enumerate() {
        let grid = &sec.grid;
        let first_step = steps.len();
        let mut splits = run.split.iter().peekable();
        for k in 0..grid.steps() {
            let mut step = |s: f64, s1: f64, v0: f64, v1: f64, drive: Drive| {
                let ds = s1 - s;
                let dt = section::step_time(ds, v0, v1);
                steps.push(Step {
                    t,
                    dt,
                    s,
                    ds,
                    v0,
                    v1,
                    drive,
                    gradient_permille: grid.gradient_permille[k],
                    radius: grid.radius[k],
                    tunnel: grid.tunnel[k],
                    neutral: grid.neutral[k],
                    electrified: grid.electrified[k],
                    receptivity_w: line.receptivity[line.segment(0.5 * (grid.s[k] + grid.s[k + 1]))],
                });
                t += dt;
            };
            match splits.next_if(|sp| sp.k == k) {
                Some(sp) => {
                    step(grid.s[k], sp.s, run.v[k], sp.v, sp.before);
                    step(sp.s, grid.s[k + 1], sp.v, run.v[k + 1], run.drive[k]);
                }
                None => step(grid.s[k], grid.s[k + 1], run.v[k], run.v[k + 1], run.drive[k]),
            }
        }
        let achieved = run.time_s;
        // in a total-time plan the section's time is what the planner gave it
        let scheduled = if total.is_some() { achieved } else { sec.scheduled };
        sections.push(SectionResult {
            from: name(sec.ia),
            to: name(sec.ib),
            start_km: sec.sa / 1e3,
            end_km: sec.sb / 1e3,
            distance_km: (sec.sb - sec.sa) / 1e3,
            scheduled_s: scheduled,
            achieved_s: achieved,
            mode: used.name().to_string(),
            p_va: params.p_va,
            b_c: params.b_c,
            shortfall_s: (achieved - scheduled).max(0.0),
            all_out_s: sec.all_out.time_s,
            energy_wheel_traction_kwh: wheel_traction_j(veh, &steps[first_step..]) / 3.6e6,
            time_price_kw: price.map(|l| l / 1e3),
        });
        // dwell at the intermediate stations
        let dwell = track.rows[sec.ib].dwell_s();
        if w + 2 < line.stations.len() && dwell > 0.0 {
            let seg = line.segment(sec.sb);
            steps.push(Step {
                t,
                dt: dwell,
                s: sec.sb,
                ds: 0.0,
                v0: 0.0,
                v1: 0.0,
                drive: Drive::Standstill,
                gradient_permille: line.gradient_permille[seg],
                radius: line.radius[seg],
                tunnel: line.tunnel[seg],
                neutral: line.neutral[seg],
                electrified: line.electrified[seg],
                receptivity_w: line.receptivity[seg],
            });
            t += dwell;
        }
    }
    let t0 = steps.first().map(|s| s.t).unwrap_or(0.0);
    Ok(Plan {
        track: track.name.clone(),
        mode: opts.mode,
        objective: optimal.then_some(opts.objective),
        duration_s: t - t0,
        distance_m: line.stations.last().map(|s| s.1).unwrap_or(0.0) - line.stations[0].1,
        energy_wheel_traction_j: wheel_traction_j(veh, &steps),
        steps,
        sections,
    })
}

/// Traction energy at the wheel of planned steps, J (as the simulation counts it).
fn wheel_traction_j(veh: &Vehicle, steps: &[Step]) -> f64 {
    let mut e = 0.0;
    for st in steps {
        if st.ds > 0.0 {
            let f: f64 = veh.step_forces(st.acceleration(), 0.5 * (st.v0 + st.v1), st.tunnel, st.gradient_permille, st.radius).iter().sum();
            e += f.max(0.0) * st.ds;
        }
    }
    e
}

/// Fits `p_va` (reduced speed) or `b_c` (coasting; speed reduced too where coasting alone cannot
/// absorb the margin) so that the section takes `scheduled` seconds. The section time falls
/// continuously as either grows.
fn fit(driver: &Driver, grid: &SectionGrid, mode: Mode, scheduled: f64, tol: f64, env: &[f64], run: &mut SectionRun) -> DriveParams {
    let time = |p: DriveParams, env: &[f64], run: &mut SectionRun| {
        driver.run(grid, p, env, run);
        run.time_s
    };
    // the parameter x in [lo, hi] at which the section takes `scheduled` (the time falls
    // continuously as x grows), by regula falsi; the result is within `tol` or, failing that, the
    // best faster one
    let solve_for_time = |lo: f64, hi: f64, make: &dyn Fn(f64) -> DriveParams, env: &[f64], run: &mut SectionRun| {
        let fa = time(make(lo), env, run) - scheduled;
        if fa.abs() <= tol {
            return make(lo);
        }
        let fb = time(make(hi), env, run) - scheduled;
        if fb.abs() <= tol || fb >= 0.0 {
            // even the fastest end is not too fast: it is the closest to the timetable
            return make(hi);
        }
        if fa <= 0.0 {
            // even the slowest end is too fast: it is the closest
            return make(lo);
        }
        let (mut best, mut kept) = (make(hi), None);
        let _ = crate::numeric::illinois(lo, fa, hi, fb, tol, 1e-9, 60, |x| {
            let p = make(x);
            let g = time(p, env, run) - scheduled;
            if g.abs() <= tol {
                kept = Some(p);
            } else if g < 0.0 {
                best = p;
            }
            Ok::<_, std::convert::Infallible>(g)
        });
        kept.unwrap_or(best)
    };
    match mode {
        Mode::ReducedSpeed | Mode::AllOut | Mode::EnergyOptimal => solve_for_time(0.02, 1.0, &|x| DriveParams { p_va: x, b_c: None }, env, run),
        Mode::Coasting => {
            let earliest = DriveParams { p_va: 1.0, b_c: Some(0.0) };
            if time(earliest, env, run) > scheduled + tol {
                solve_for_time(0.0, 1.0, &|x| DriveParams { p_va: 1.0, b_c: Some(x) }, env, run)
            } else {
                solve_for_time(0.02, 1.0, &|x| DriveParams { p_va: x, b_c: Some(0.0) }, env, run)
            }
        }
    }
}

impl Plan {
    pub fn summary(&self) -> PlanSummary {
        PlanSummary {
            track: self.track.clone(),
            mode: self.mode.name().to_string(),
            objective: self.objective.map(|o| o.name().to_string()),
            duration_s: self.duration_s,
            distance_km: self.distance_m / 1e3,
            energy_wheel_traction_kwh: self.energy_wheel_traction_j / 3.6e6,
            steps: self.steps.len(),
            sections: self.sections.clone(),
        }
    }

    /// The trajectory as a profile for the energy simulation: one sample per step boundary.
    pub fn to_profile(&self) -> ProfileSpec {
        let mut p = empty_profile(self.steps.len() + 1);
        for st in &self.steps {
            push_sample(&mut p, st.t, st.v0, st, st.s);
        }
        if let Some(last) = self.steps.last() {
            push_sample(&mut p, last.t + last.dt, last.v1, last, last.s + last.ds);
        }
        p
    }

    /// The trajectory as a profile sampled every `dt` seconds from its start (what runs in step
    /// with other trains), each sample with the track attributes of the step it starts; it ends
    /// at the first sample at or after the arrival, at the arrival's position and speed.
    pub fn resampled_profile(&self, dt: f64) -> ProfileSpec {
        let samples = self.resample(dt);
        let mut p = empty_profile(samples.len() + 1);
        for x in &samples {
            push_sample(&mut p, x.t, x.v, &x.step, x.s);
        }
        if let (Some(last), Some(end)) = (samples.last(), self.steps.last()) {
            if last.t < end.t + end.dt - 1e-9 {
                push_sample(&mut p, last.t + dt, end.v1, end, end.s + end.ds);
            }
        }
        p
    }

    /// Samples every `dt` seconds (the manual's Table 2): time, position, speed, acceleration and
    /// mode, with the track attributes of the step each sample starts (a profile that the
    /// simulation reads back).
    pub fn resample(&self, dt: f64) -> Vec<Sample> {
        let mut out = Vec::new();
        #[allow(clippy::neg_cmp_op_on_partial_ord)] // NaN too
        if self.steps.is_empty() || !(dt > 0.0) {
            return out;
        }
        let t0 = self.steps[0].t;
        let end = self.steps.last().map(|s| s.t + s.dt).unwrap_or(t0);
        let mut k = 0;
        let mut i = 0usize;
        loop {
            let t = t0 + dt * i as f64;
            if t > end + 1e-9 {
                break;
            }
            while k + 1 < self.steps.len() && self.steps[k].t + self.steps[k].dt <= t {
                k += 1;
            }
            let st = &self.steps[k];
            let tau = (t - st.t).clamp(0.0, st.dt);
            let a = st.acceleration();
            out.push(Sample { t, s: st.s + st.v0 * tau + 0.5 * a * tau * tau, v: st.v0 + a * tau, a, step: *st });
            i += 1;
        }
        out
    }
}

fn empty_profile(n: usize) -> ProfileSpec {
    fn col<T>(n: usize) -> Option<Vec<T>> {
        Some(Vec::with_capacity(n))
    }
    ProfileSpec {
        time_s: Vec::with_capacity(n),
        speed_mps: Vec::with_capacity(n),
        position_m: col(n),
        gradient_permille: col(n),
        curve_radius_m: col(n),
        tunnel: col(n),
        neutral_section: col(n),
        electrified: col(n),
        receptivity_kw: col(n),
    }
}

/// Appends a sample at time `t`, speed `v` and position `s` with the attributes of step `st`.
fn push_sample(p: &mut ProfileSpec, t: f64, v: f64, st: &Step, s: f64) {
    p.time_s.push(t);
    p.speed_mps.push(v);
    let radius = st.profile_radius();
    for (col, x) in [
        (&mut p.position_m, s),
        (&mut p.gradient_permille, st.gradient_permille),
        (&mut p.curve_radius_m, radius),
        (&mut p.receptivity_kw, st.receptivity_w * 1e-3),
    ] {
        if let Some(c) = col.as_mut() {
            c.push(x);
        }
    }
    for (col, x) in [(&mut p.tunnel, st.tunnel), (&mut p.neutral_section, st.neutral), (&mut p.electrified, st.electrified)] {
        if let Some(c) = col.as_mut() {
            c.push(x);
        }
    }
}
