//! The tests' reference for the energy-optimal planner: a plain dynamic programme, written apart
//! from the planner's own (shared by the tests and the family benchmark).

use railwatt_core::planner::line::{Line, SectionGrid};
use railwatt_core::planner::optimal::StepCost;
use railwatt_core::planner::section::{DriveParams, Driver, SectionRun};
use railwatt_core::vehicle::Vehicle;

/// The reference: a plain dynamic programme over a uniform speed grid of `h` m/s (every grid speed
/// up to the all-out speed, which bounds every trajectory, and the all-out speed itself), with
/// `m + 1` evenly spaced end speeds between the service brake and full traction plus exact
/// coasting and holding as controls, the cost-to-go interpolated linearly in speed, and the time
/// price bisected in its logarithm. Slow, simple, and independent of the planner's own DP (its
/// bands, levels, stored transitions and `v^2` interpolation); it shares only the physics: the
/// planner's step rules (full traction, coasting, service brake) and the forces of a step.
/// Returns (time s, wheel traction energy J) at the scheduled time.
pub fn reference(veh: &Vehicle, k: &railwatt_core::spec::track::TrackSpec, h: f64, m: usize, step_m: f64) -> (f64, f64) {
    reference_with(veh, k, h, (m, 0), step_m, wheel(veh))
}

/// The wheel traction energy of a step (the energy of [`reference`]): the positive force of its
/// constant acceleration at its mean speed, over its length.
pub fn wheel(veh: &Vehicle) -> impl Fn(&SectionGrid, usize, f64, f64, f64, f64, (f64, f64)) -> f64 + '_ {
    move |g: &SectionGrid, kk: usize, v0: f64, v1: f64, ds: f64, dt: f64, _: (f64, f64)| -> f64 {
        let a = (v1 - v0) / dt;
        let f: f64 = veh.step_forces(a, 0.5 * (v0 + v1), g.tunnel[kk], g.gradient_permille[kk], g.radius[kk]).iter().sum();
        f.max(0.0) * ds
    }
}

/// The controls of [`reference_with`] for the pantograph objective against the pulsed costs
/// ([`pulsed`]): a hundred levels each way, since with twenty, spread over the full brake, too few
/// lie where the ED brake regenerates (a fifth of the full brake on the freight train, a fifth to
/// two fifths on the high-speed one) and the reference stayed up to 1.1 % above the planner.
pub const PULSED_CONTROLS: (usize, usize) = (12, 100);

/// The energy of a step priced as the planner prices it for `cost` when it may pulse within what
/// the train can do ([`railwatt_core::planner::optimal::StepCost::relaxed_energy`]): the relaxed
/// problem, whose optimum finer and finer alternation approaches, for [`reference_with`].
pub fn pulsed<'a>(veh: &'a Vehicle, cost: StepCost<'a>) -> impl Fn(&SectionGrid, usize, f64, f64, f64, f64, (f64, f64)) -> f64 + 'a {
    move |g: &SectionGrid, kk: usize, v0: f64, v1: f64, ds: f64, dt: f64, (lo, hi): (f64, f64)| -> f64 {
        let acc = |end: f64| (end * end - v0 * v0) / (2.0 * ds);
        cost.relaxed_energy(veh, g, kk, v0, v1, ds, dt, (acc(lo), acc(hi))).0
    }
}

/// As [`reference`], with the energy of step `kk` of the grid from `v0` to `v1` over `ds` metres in
/// `dt` seconds given by `energy` (for another objective; its last argument the least and the
/// greatest end speed the step can reach from `v0`, the service brake or coasting and full
/// traction, not capped by the all-out speed), and `levels - 1` more controls each way
/// (`controls = (m, levels)`): `i / levels` of the way from coasting to full traction and from
/// coasting to the service brake in squared speed, so at nearly even fractions of the force. An
/// objective whose cost is not linear in the force (through a chain, tabulated over fractions of
/// the effort curve) needs them: a force between two controls is then not as good as alternating
/// between them. Returns (time s, energy J).
pub fn reference_with(
    veh: &Vehicle,
    k: &railwatt_core::spec::track::TrackSpec,
    h: f64,
    controls: (usize, usize),
    step_m: f64,
    energy: impl Fn(&SectionGrid, usize, f64, f64, f64, f64, (f64, f64)) -> f64,
) -> (f64, f64) {
    let line = Line::new(k);
    let (ia, _) = line.stations[0];
    let (ib, _) = line.stations[1];
    let first = Section::new(veh, &line, 0, h, controls, step_m);
    at_time(k.scheduled_s(ia, ib), |lam| first.solve(lam, &energy))
}

/// As [`reference_with`], for the whole run of `k` (every section) in the running time `total`
/// seconds, dwells apart: one time price for all sections, so each spends its time where it saves
/// the most. Returns (running time s, energy J) summed over the sections.
pub fn reference_total_with(
    veh: &Vehicle,
    k: &railwatt_core::spec::track::TrackSpec,
    h: f64,
    controls: (usize, usize),
    step_m: f64,
    total: f64,
    energy: impl Fn(&SectionGrid, usize, f64, f64, f64, f64, (f64, f64)) -> f64,
) -> (f64, f64) {
    let line = Line::new(k);
    let sections: Vec<Section> = (0..line.stations.len() - 1).map(|i| Section::new(veh, &line, i, h, controls, step_m)).collect();
    at_time(total, |lam| sections.iter().map(|s| s.solve(lam, &energy)).fold((0.0, 0.0), |(t, e), (ts, es)| (t + ts, e + es)))
}

/// The time price bisected in its logarithm until `solve` (time s, energy J at a price) comes
/// within 0.02 s of `target`; its last result.
fn at_time(target: f64, solve: impl Fn(f64) -> (f64, f64)) -> (f64, f64) {
    let (mut lo, mut hi) = (1e3f64.ln(), 1e9f64.ln());
    let mut out = solve(lo.exp());
    for _ in 0..60 {
        let x = 0.5 * (lo + hi);
        out = solve(x.exp());
        if (out.0 - target).abs() <= 0.02 {
            break;
        }
        if out.0 > target {
            lo = x;
        } else {
            hi = x;
        }
    }
    out
}

/// One section of the reference: its grid, driver, all-out speeds (the upper bound) and states.
struct Section<'a> {
    d: Driver<'a>,
    g: SectionGrid,
    u: Vec<f64>,
    h: f64,
    // states of point k: 0, h, 2h, ... below u[k], and u[k]
    states: Vec<Vec<f64>>,
    m: usize,
    levels: usize,
}

impl<'a> Section<'a> {
    /// Section `i` of `line` (from its stop `i` to the next).
    fn new(veh: &'a Vehicle, line: &Line, i: usize, h: f64, (m, levels): (usize, usize), step_m: f64) -> Section<'a> {
        let (_, sa) = line.stations[i];
        let (_, sb) = line.stations[i + 1];
        let (a_max, b) = veh.comfort.unwrap();
        let d = Driver { veh, a_max, b, remotor_fraction: 0.5, p_max_unelectrified: f64::INFINITY };
        let g = SectionGrid::new(line, veh, sa, sb, step_m);
        let mut env = Vec::new();
        d.envelope(&g, &mut env);
        let mut ao = SectionRun::default();
        d.run(&g, DriveParams { p_va: 1.0, b_c: None }, &env, &mut ao);
        let u = ao.v;
        let states = u
            .iter()
            .map(|&top| {
                let mut s: Vec<f64> = (0..).map(|i| i as f64 * h).take_while(|&v| v < top - 1e-9).collect();
                s.push(top);
                s
            })
            .collect();
        Section { d, g, u, h, states, m, levels }
    }

    /// The cost-to-go `j` of a point's states `sp` at `v`, linear between them.
    fn interp(&self, j: &[f64], sp: &[f64], v: f64) -> f64 {
        if v > sp[sp.len() - 1] + 1e-9 {
            return f64::INFINITY;
        }
        if sp.len() == 1 {
            return j[0];
        }
        let i = ((v / self.h).floor() as usize).min(sp.len() - 2);
        let w = ((v - sp[i]) / (sp[i + 1] - sp[i])).clamp(0.0, 1.0);
        // on a state, its own value: an infeasible neighbour (infinite) would make it NaN, which
        // the minimum then passes over
        if w == 0.0 {
            j[i]
        } else if w == 1.0 {
            j[i + 1]
        } else {
            (1.0 - w) * j[i] + w * j[i + 1]
        }
    }

    /// The least and greatest end speeds of step `kk` from `v0`, uncapped.
    fn span(&self, kk: usize, v0: f64) -> (f64, f64) {
        let (d, g) = (&self.d, &self.g);
        let ds = g.s[kk + 1] - g.s[kk];
        let coast = d.coast_step(g, kk, v0, ds);
        let top = if g.neutral[kk] { coast } else { d.traction_step(g, kk, v0, ds, f64::INFINITY) };
        (d.brake_step(g, kk, v0, ds).min(coast), top)
    }

    /// The end speeds step `kk` may choose from `v0`.
    fn controls(&self, kk: usize, v0: f64) -> Vec<f64> {
        let (d, g, u) = (&self.d, &self.g, &self.u);
        let ds = g.s[kk + 1] - g.s[kk];
        if kk + 1 == g.steps() {
            return if d.brake_step(g, kk, v0, ds).min(d.coast_step(g, kk, v0, ds)) <= 1e-6 && v0 > 0.0 { vec![0.0] } else { vec![] };
        }
        let coast = d.coast_step(g, kk, v0, ds);
        let hi = if g.neutral[kk] { coast } else { d.traction_step(g, kk, v0, ds, u[kk + 1]) }.min(u[kk + 1]);
        let lo = d.brake_step(g, kk, v0, ds).min(coast).min(hi);
        let m = self.m;
        let mut c: Vec<f64> = (0..=m).map(|i| lo + (hi - lo) * i as f64 / m as f64).collect();
        c.extend([coast, v0].into_iter().filter(|&x| x >= lo && x <= hi));
        let levels = self.levels;
        for end in [hi, lo] {
            c.extend(
                (1..levels).map(|i| (coast * coast + (end * end - coast * coast) * i as f64 / levels as f64).max(0.0).sqrt()).filter(|&x| x >= lo && x <= hi),
            );
        }
        c.retain(|&x| x > 0.0 || v0 > 0.0);
        c
    }

    /// (time s, energy J) of the section driven at the least `energy + lam * time`.
    fn solve(&self, lam: f64, energy: &impl Fn(&SectionGrid, usize, f64, f64, f64, f64, (f64, f64)) -> f64) -> (f64, f64) {
        let (g, states) = (&self.g, &self.states);
        let n = g.steps();
        let step = |kk: usize, v0: f64, v1: f64, reach: (f64, f64)| -> (f64, f64) {
            let ds = g.s[kk + 1] - g.s[kk];
            let dt = 2.0 * ds / (v0 + v1);
            (energy(g, kk, v0, v1, ds, dt, reach), dt)
        };
        let mut j: Vec<Vec<f64>> = states.iter().map(|s| vec![f64::INFINITY; s.len()]).collect();
        j[n][0] = 0.0;
        for kk in (0..n).rev() {
            for (i, &v0) in states[kk].iter().enumerate() {
                let mut best = f64::INFINITY;
                let reach = self.span(kk, v0);
                for v1 in self.controls(kk, v0) {
                    let (e, dt) = step(kk, v0, v1, reach);
                    best = best.min(e + lam * dt + self.interp(&j[kk + 1], &states[kk + 1], v1));
                }
                j[kk][i] = best;
            }
        }
        let (mut v, mut t, mut e) = (0.0, 0.0, 0.0);
        for kk in 0..n {
            let mut best = (f64::INFINITY, 0.0, 0.0, 0.0);
            let reach = self.span(kk, v);
            for v1 in self.controls(kk, v) {
                let (ek, dt) = step(kk, v, v1, reach);
                let val = ek + lam * dt + self.interp(&j[kk + 1], &states[kk + 1], v1);
                if val < best.0 {
                    best = (val, v1, ek, dt);
                }
            }
            assert!(best.0.is_finite(), "reference stuck at step {kk}");
            v = best.1;
            e += best.2;
            t += best.3;
        }
        (t, e)
    }
}
