//! A train the line slows down: once the network gives it less than its plan's step needs (below
//! the low-voltage threshold), it is behind its plan, and from then on it drives by its plan's
//! speed along the line, step by step: toward the plan's speed where it will be, within its
//! effort curve, adhesion and comfort limits, stopping at the plan's stops for the plan's dwell,
//! and arriving late. It keeps its planned driving style (it does not drive all-out to win the
//! time back). Positions are along the train's own trajectory, from its start.

use crate::profile::Trajectory;
use crate::vehicle::Vehicle;

/// Standing within this distance of a stop (m) is arriving there.
pub const AT_STOP_M: f64 = 2.0;
/// How short of a stop (m) the driver aims to stand, at most: it stops in the step that ends
/// there, and keeps the next step able to.
const STOP_AIM_M: f64 = 0.25;

/// A train driving by its plan's speed along the line.
#[derive(Debug, Clone)]
pub struct Driver {
    /// The plan's moving samples: positions (increasing) and speeds.
    xs: Vec<f64>,
    vs: Vec<f64>,
    /// The plan's stops along the way (position, dwell s), the last one the end of the run.
    stops: Vec<(f64, f64)>,
    next_stop: usize,
    dwell_left: f64,
    /// How far short of the plan's stop it stood at the last one: it follows the plan's speeds
    /// that far ahead of itself, so that it departs on the plan's departure.
    shift: f64,
    /// Done: standing at the last stop.
    pub done: bool,
}

impl Driver {
    /// From the plan's trajectory: its speeds along the line and where and how long it stands.
    /// `passed`: the position the train has reached (stops up to it are behind it).
    pub fn new(plan: &Trajectory, passed: f64) -> Driver {
        let (mut xs, mut vs) = (Vec::new(), Vec::new());
        let mut stops: Vec<(f64, f64)> = Vec::new();
        let n = plan.time_s.len();
        let mut i = 0;
        while i < n {
            let (x, v) = (plan.position_m[i], plan.speed_mps[i]);
            if v == 0.0 && i > 0 {
                // a standstill: its dwell is the time until the plan moves again
                let mut j = i;
                while j + 1 < n && plan.speed_mps[j + 1] == 0.0 {
                    j += 1;
                }
                stops.push((x, plan.time_s[j] - plan.time_s[i]));
                i = j + 1;
            } else {
                i += 1;
            }
            if xs.last().is_none_or(|&l| x > l) {
                xs.push(x);
                vs.push(v);
            } else if let Some(last) = vs.last_mut() {
                *last = last.min(v);
            }
        }
        let end = plan.position_m[n - 1];
        if stops.last().is_none_or(|s| s.0 < end - AT_STOP_M) {
            stops.push((end, 0.0));
        }
        let next_stop = stops.iter().position(|s| s.0 > passed + AT_STOP_M).unwrap_or(stops.len() - 1);
        Driver { xs, vs, stops, next_stop, dwell_left: 0.0, shift: 0.0, done: false }
    }

    /// The plan's speed at position `x` (linear between its samples, held beyond them).
    fn plan_speed(&self, x: f64) -> f64 {
        let k = self.xs.partition_point(|&p| p <= x);
        if k == 0 {
            return self.vs[0];
        }
        if k >= self.xs.len() {
            return self.vs[self.vs.len() - 1];
        }
        let (x0, x1) = (self.xs[k - 1], self.xs[k]);
        self.vs[k - 1] + (self.vs[k] - self.vs[k - 1]) * (x - x0) / (x1 - x0)
    }

    /// The speed at the end of the next step of `dt` from (`x0`, `v0`), on the attributes of the
    /// track there (`grad`, `radius`, `tunnel`), and whether the step arrives at a stop.
    #[allow(clippy::too_many_arguments)]
    pub fn next_speed(&self, veh: &Vehicle, x0: f64, v0: f64, dt: f64, grad: f64, radius: f64, tunnel: bool) -> f64 {
        if self.done || self.dwell_left > 1e-9 {
            return 0.0;
        }
        let stop = self.stops[self.next_stop].0;
        let (a_up, a_down) = veh.comfort.unwrap_or((f64::INFINITY, f64::INFINITY));
        // what the effort curve, adhesion and comfort allow (the wheel force at the step's mean speed)
        let mut hi = v0 + a_up.min(10.0) * dt;
        let excess = |v1: f64| veh.traction_max(0.5 * (v0 + v1)) - veh.wheel_force(v0, v1, dt, tunnel, grad, radius);
        if excess(hi) < 0.0 {
            hi = largest_ok(0.0, hi, excess);
        }
        let lo = (v0 - a_down.min(10.0) * dt).max(0.0);
        // the plan's speed where the step ends: the end speed v1 with v1 = plan(x0 + (v0 + v1) dt / 2),
        // within what the brakes and the traction allow (the traction first: a steep climb may not
        // let it brake as gently)
        let lo = lo.min(hi);
        // (the largest such: leaving a stop, a plan sampled at constant acceleration gives every
        // small v1 as a root)
        let gap = |v1: f64| self.plan_speed(x0 + self.shift + 0.5 * (v0 + v1) * dt) - v1 + 1e-9 * (1.0 + v1);
        let mut v1 = if gap(hi) >= 0.0 {
            hi
        } else if gap(lo) < 0.0 {
            lo
        } else {
            largest_ok(lo, hi, gap)
        };
        // the next stop: stop now where that ends at most STOP_AIM_M short of it, else keep the
        // next step able to (so that it stands just short of the stop, never past it)
        let d = stop - x0;
        if 0.5 * v0 * dt >= d - STOP_AIM_M && (v0 <= a_down * dt * (1.0 + 1e-9) || 0.5 * v0 * dt >= d) {
            // (no harder than its braking allows unless it would pass the stop)
            v1 = 0.0;
        } else {
            v1 = v1.min(((d - 0.5 * STOP_AIM_M) / dt - 0.5 * v0).max(0.0));
        }
        v1.min(veh.max_speed)
    }

    /// Takes the step just driven, from `x0` to `x1`, ending at `v1`: arriving at a stop starts its
    /// dwell, a dwell runs down.
    pub fn advance(&mut self, x1: f64, v1: f64, dt: f64) {
        if self.done {
            return;
        }
        if self.dwell_left > 1e-9 {
            self.dwell_left -= dt;
            if self.dwell_left <= 1e-9 {
                self.dwell_left = 0.0;
            }
            return;
        }
        let (stop, dwell) = self.stops[self.next_stop];
        if v1 == 0.0 && (stop - x1).abs() <= AT_STOP_M {
            self.shift = stop - x1;
            if self.next_stop + 1 == self.stops.len() {
                self.done = true;
            } else {
                self.next_stop += 1;
                self.dwell_left = dwell;
            }
        }
    }

    /// Sets sample `i + 1` of the train's own trajectory `tr`: the end of the step it drives from
    /// sample `i`, on the track of the plan there.
    pub fn extend(&self, veh: &Vehicle, plan: &Trajectory, tr: &mut Trajectory, i: usize, dt: f64) {
        let (x0, v0) = (tr.position_m[i], tr.speed_mps[i]);
        let at = sample_at(plan, x0);
        let v1 = self.next_speed(veh, x0, v0, dt, plan.gradient_permille[at], plan.curve_radius_m[at], plan.tunnel[at]);
        set_end(tr, plan, i, v1, dt);
    }

    /// Whether it stands at a stop waiting for its dwell to end.
    pub fn dwelling(&self) -> bool {
        self.dwell_left > 1e-9
    }
}

/// The largest `v` in `[lo, hi]` seen with `g(v) >= 0`, where `g(lo) >= 0 > g(hi)`, by regula falsi
/// (the functions here are smooth or piecewise linear in `v`: a few evaluations).
fn largest_ok(lo: f64, hi: f64, g: impl Fn(f64) -> f64) -> f64 {
    let mut best = lo;
    let _ = crate::numeric::illinois(lo, g(lo), hi, g(hi), 0.0, 1e-10 * (1.0 + hi.abs()), 60, |v| {
        let y = g(v);
        if y >= 0.0 && v > best {
            best = v;
        }
        Ok::<f64, ()>(y)
    });
    best
}

/// The plan's track attributes at position `x`: those of its last sample at or before `x`.
fn sample_at(plan: &Trajectory, x: f64) -> usize {
    plan.position_m.partition_point(|&p| p <= x).saturating_sub(1).min(plan.position_m.len().saturating_sub(2))
}

/// Ends the trajectory `tr` with a step of `dt` from its sample `i` to the speed `v1`, at constant
/// acceleration, sample `i` taking the track attributes of the plan where it is.
pub fn set_end(tr: &mut Trajectory, plan: &Trajectory, i: usize, v1: f64, dt: f64) {
    let (t0, x0, v0) = (tr.time_s[i], tr.position_m[i], tr.speed_mps[i]);
    let at = sample_at(plan, x0);
    tr.truncate(i + 1);
    tr.gradient_permille[i] = plan.gradient_permille[at];
    tr.curve_radius_m[i] = plan.curve_radius_m[at];
    tr.tunnel[i] = plan.tunnel[at];
    tr.neutral_section[i] = plan.neutral_section[at];
    tr.electrified[i] = plan.electrified[at];
    tr.receptivity_w[i] = plan.receptivity_w[at];
    let x1 = x0 + 0.5 * (v0 + v1) * dt;
    tr.push(t0 + dt, v1, x1, plan, sample_at(plan, x1));
}
