//! Driving one section (report 3, Fig. 35): accelerate, cruise, coast and brake, with the braking
//! envelope computed backwards from the stop and from every drop of the speed limit.

use super::line::SectionGrid;
use crate::numeric::{bisect, illinois};
use crate::vehicle::Vehicle;

/// Driving mode of a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Drive {
    Standstill = 0,
    Accelerate = 1,
    Cruise = 2,
    Coast = 3,
    Brake = 4,
}

impl Drive {
    pub fn name(self) -> &'static str {
        match self {
            Drive::Standstill => "standstill",
            Drive::Accelerate => "accelerate",
            Drive::Cruise => "cruise",
            Drive::Coast => "coast",
            Drive::Brake => "brake",
        }
    }
}

/// Parameters of one drive through a section.
#[derive(Debug, Clone, Copy)]
pub struct DriveParams {
    /// Desired speed as a fraction of the limit (`p_va`, eq. 59).
    pub p_va: f64,
    /// Coasting starts at `b_c` times the section length (eq. 56); `None`: no coasting.
    pub b_c: Option<f64>,
}

/// Most passes of the fixed-point iteration of a step (it converges to 1e-13 in two or three).
const MEAN_SPEED_ITERATIONS: usize = 8;

/// The dynamics the driver works with.
pub struct Driver<'a> {
    pub veh: &'a Vehicle,
    pub a_max: f64,
    /// Comfort limit of the deceleration (`a_min,pax` of eq. 58, magnitude).
    pub b: f64,
    /// While coasting, traction comes back to hold this fraction of the desired speed.
    pub remotor_fraction: f64,
    /// Traction power cap without catenary, W.
    pub p_max_unelectrified: f64,
}

/// Speeds at the grid points and the mode of each step.
#[derive(Debug, Clone, Default)]
pub struct SectionRun {
    pub v: Vec<f64>,
    pub drive: Vec<Drive>,
    /// Steps in which braking starts: the step, the position and speed where the drive meets the
    /// braking curve, and the drive before it (`drive` holds [`Drive::Brake`], the rest of the step).
    pub split: Vec<Split>,
    pub time_s: f64,
    /// First position where the train could not go on (a gradient too steep to climb).
    pub stalled_at: Option<f64>,
}

/// Where braking starts inside a step.
#[derive(Debug, Clone, Copy)]
pub struct Split {
    pub k: usize,
    pub s: f64,
    pub v: f64,
    pub before: Drive,
}

/// Time over `ds` metres from `v0` to `v1` at constant acceleration (`v^2` linear in the
/// position): the rule of every step of the grid, s.
#[inline]
pub fn step_time(ds: f64, v0: f64, v1: f64) -> f64 {
    2.0 * ds / (v0 + v1)
}

/// The constant acceleration over `ds` metres from `v0` to `v1` (`v^2` linear in the position),
/// m/s^2: the rule of every step of the grid.
#[inline]
pub fn step_acceleration(ds: f64, v0: f64, v1: f64) -> f64 {
    (v1 * v1 - v0 * v0) / (2.0 * ds)
}

impl Driver<'_> {
    /// Largest acceleration from traction at speed `v` on step `k`.
    #[inline]
    fn accel(&self, g: &SectionGrid, k: usize, v: f64) -> f64 {
        let mut f_t = self.veh.traction_max(v);
        if !g.electrified[k] {
            // the power cap off the wire; none at all without power, at a standstill too
            f_t = if self.p_max_unelectrified <= 0.0 { 0.0 } else { f_t.min(self.p_max_unelectrified / v) };
        }
        let f = f_t - self.veh.resistance.force(v, g.tunnel[k]) - g.f_static[k];
        (f / self.veh.mass_eff).min(self.a_max)
    }

    #[inline]
    fn coast(&self, g: &SectionGrid, k: usize, v: f64) -> f64 {
        -(self.veh.resistance.force(v, g.tunnel[k]) + g.f_static[k]) / self.veh.mass_eff
    }

    /// Speed after `ds` metres from `v0` at constant acceleration `a` (0 if the train would stop).
    #[inline]
    fn advance(v0: f64, a: f64, ds: f64) -> f64 {
        (v0 * v0 + 2.0 * a * ds).max(0.0).sqrt()
    }

    /// Speed after `len` metres from `v0` at the constant acceleration that `accel` gives at the
    /// step's mean speed: the convention of the simulation (forces at the mean speed), and a
    /// second-order rule, so that running times converge with the step length. Run backwards (from
    /// the end speed, `accel` the deceleration) it gives the start speed of a braking step. Fixed-point
    /// iteration: a contraction, since the acceleration changes little over a step.
    #[inline]
    fn mean_speed_step(v0: f64, len: f64, accel: impl Fn(f64) -> f64) -> f64 {
        let end = |v1: f64| Self::advance(v0, accel(0.5 * (v0 + v1)), len);
        let mut v1 = Self::advance(v0, accel(v0), len);
        for _ in 0..MEAN_SPEED_ITERATIONS {
            let next = end(v1);
            if (next - v1).abs() <= 1e-13 * (1.0 + next) {
                return next;
            }
            v1 = next;
        }
        // no contraction (the acceleration changes steeply with the speed, near a standstill):
        // the root of v1 - end(v1), which is <= 0 at 0 and > 0 high enough (forces are bounded)
        let gap = |v: f64| v - end(v);
        let mut hi = v1.max(v0).max(1.0);
        for _ in 0..64 {
            if gap(hi) > 0.0 {
                break;
            }
            hi *= 2.0;
        }
        let (g0, ghi) = (gap(0.0), gap(hi));
        if g0 >= 0.0 || ghi <= 0.0 {
            return if g0 >= 0.0 { 0.0 } else { hi };
        }
        let tol = 1e-13 * (1.0 + hi);
        illinois(0.0, g0, hi, ghi, tol, tol, 200, |v| Ok::<_, std::convert::Infallible>(gap(v))).unwrap_or(v1)
    }

    /// Full braking at speed `v` on step `k` (a deceleration, magnitude; eqs. 57-58): the comfort
    /// limit, or less where the train's brakes, with the resistance and the gradient, cannot give it.
    #[inline]
    fn decel(&self, g: &SectionGrid, k: usize, v: f64) -> f64 {
        let f = self.veh.brake_force_max + self.veh.resistance.force(v, g.tunnel[k]) + g.f_static[k];
        (f / self.veh.mass_eff).min(self.b)
    }

    /// Speed after `len` metres of step `k` from `va` under full traction, at most `cap`.
    #[inline]
    pub fn traction_step(&self, g: &SectionGrid, k: usize, va: f64, len: f64, cap: f64) -> f64 {
        Self::mean_speed_step(va, len, |v| self.accel(g, k, v)).min(cap.max(0.0))
    }

    /// Speed after `len` metres of step `k` from `va` without traction or brakes.
    #[inline]
    pub fn coast_step(&self, g: &SectionGrid, k: usize, va: f64, len: f64) -> f64 {
        Self::mean_speed_step(va, len, |v| self.coast(g, k, v))
    }

    /// Speed after `len` metres of step `k` from `va` under full braking.
    #[inline]
    pub fn brake_step(&self, g: &SectionGrid, k: usize, va: f64, len: f64) -> f64 {
        Self::mean_speed_step(va, len, |v| -self.decel(g, k, v))
    }

    /// Whether `len` metres of step `k` from `va` to `vb` at constant acceleration are within what
    /// the train can do: that acceleration, at the mean speed, between full braking (or coasting,
    /// where that slows more) and full traction (coasting on a neutral section), as
    /// [`Self::brake_step`] and [`Self::traction_step`] count them.
    #[inline]
    pub fn can_drive(&self, g: &SectionGrid, k: usize, va: f64, vb: f64, len: f64) -> bool {
        let a = step_acceleration(len, va, vb);
        let vm = 0.5 * (va + vb);
        let coast = self.coast(g, k, vm);
        let highest = if g.neutral[k] { coast } else { self.accel(g, k, vm) };
        let eps = 1e-9 * (1.0 + a.abs());
        a >= (-self.decel(g, k, vm)).min(coast) - eps && a <= highest + eps
    }

    /// Where on the section the brakes cannot hold the train at a standstill (a descent steeper
    /// than `max_brake_force_kn` allows): the first such step, and the force it needs, N.
    pub fn brakes_fail(&self, g: &SectionGrid) -> Option<(usize, f64)> {
        (0..g.steps()).find(|&k| self.veh.brake_force_max + g.f_static[k] <= 0.0).map(|k| (k, -g.f_static[k]))
    }

    /// Largest speed at each grid point from which the train can still brake, under full braking
    /// ([`Self::brake_step`], integrated backwards), to every lower limit ahead and to a stop at
    /// the end. It does not depend on the drive's parameters: the desired speed only bounds what
    /// traction aims for.
    pub fn envelope(&self, g: &SectionGrid, out: &mut Vec<f64>) {
        let n = g.steps();
        out.clear();
        out.resize(n + 1, 0.0);
        for k in (0..n).rev() {
            let ds = g.s[k + 1] - g.s[k];
            let here = if k == 0 { g.limit[0] } else { g.limit[k].min(g.limit[k - 1]) };
            out[k] = here.min(Self::mean_speed_step(out[k + 1], ds, |v| self.decel(g, k, v)));
        }
        out[0] = 0.0;
    }

    /// The braking envelope of a section and its all-out drive (the fastest: every other drive
    /// stays at or under its speeds).
    pub fn all_out(&self, g: &SectionGrid) -> (Vec<f64>, SectionRun) {
        let mut env = Vec::new();
        self.envelope(g, &mut env);
        let mut run = SectionRun::default();
        self.run(g, DriveParams { p_va: 1.0, b_c: None }, &env, &mut run);
        (env, run)
    }

    /// Drives the section once.
    pub fn run(&self, g: &SectionGrid, p: DriveParams, vb: &[f64], out: &mut SectionRun) {
        let n = g.steps();
        out.v.clear();
        out.v.push(0.0);
        out.drive.clear();
        out.split.clear();
        out.stalled_at = None;
        let s0 = g.s[0];
        let s_c = p.b_c.map(|b| s0 + b * (g.s[n] - s0));
        // coasting from s_c on (eq. 56), whatever the speed then: the time is continuous in b_c,
        // which the bisection needs; re-motoring keeps the train from crawling
        let mut t = 0.0;
        for k in 0..n {
            let v0 = out.v[k];
            let ds = g.s[k + 1] - g.s[k];
            let target = p.p_va * g.limit[k];
            let coasting = g.neutral[k] || matches!(s_c, Some(sc) if g.s[k] >= sc);
            // traction capped at `cap` over `len` metres from `va`
            let traction = |va: f64, len: f64, cap: f64| -> (f64, Drive) {
                let v1 = self.traction_step(g, k, va, len, cap);
                if v1 >= cap {
                    (cap, if (cap - va).abs() <= 1e-9 * (1.0 + va) { Drive::Cruise } else { Drive::Accelerate })
                } else {
                    (v1, Drive::Accelerate)
                }
            };
            let coast = |va: f64, len: f64| -> (f64, Drive) {
                let v1 = self.coast_step(g, k, va, len);
                let floor = self.remotor_fraction * target;
                if v1 >= floor || g.neutral[k] {
                    (v1, Drive::Coast)
                } else {
                    // coasting would fall below the floor: traction holds it (re-motoring)
                    traction(va, len, floor)
                }
            };
            let drive = |va: f64, len: f64| -> (f64, Drive) {
                if va > target {
                    // above the desired speed (after a drop of the limit): no traction until the
                    // train is down to it
                    let v1 = self.coast_step(g, k, va, len);
                    if v1 > target {
                        (v1, Drive::Coast)
                    } else {
                        (target, Drive::Cruise)
                    }
                } else {
                    traction(va, len, target)
                }
            };
            // the first `len` metres of the step, as the drive's parameters want them
            let free = |len: f64| -> (f64, Drive) {
                let end = g.s[k] + len;
                match s_c {
                    // the coasting point inside: drive to it, coast the rest (so the time is
                    // continuous in b_c, not stepped by the grid)
                    Some(sc) if !g.neutral[k] && g.s[k] < sc && sc < end => {
                        let (vm, _) = drive(v0, sc - g.s[k]);
                        coast(vm, end - sc)
                    }
                    _ if coasting => coast(v0, len),
                    _ => drive(v0, len),
                }
            };
            let (mut v1, mut mode) = free(ds);
            // with a reduced desired speed, coasting downhill does not run past it: the brakes hold
            // it (without this a timetable with a large margin could not be kept on descents)
            if p.p_va < 1.0 && mode == Drive::Coast && !g.neutral[k] && v1 > v0 && v1 > target {
                v1 = target.max(v0);
                mode = Drive::Brake;
            }
            let mut split = None;
            if v1 > vb[k + 1] {
                // the braking envelope holds the train back: brakes, or less traction
                v1 = vb[k + 1];
                // braking starts inside the step after traction: the step is split where the
                // drive meets the braking curve, so that the traction before it is not blended
                // into the braking (a step from coasting into braking is a light braking, and
                // stays whole, as the energy-optimal mode's steps do)
                let curve = |x: f64| Self::mean_speed_step(vb[k + 1], ds - x, |v| self.decel(g, k, v));
                if v0 < curve(0.0) * (1.0 - 1e-9) && matches!(mode, Drive::Accelerate | Drive::Cruise) {
                    let x = bisect(0.0, ds, 1e-9 * ds, 80, |x| free(x).0 <= curve(x));
                    let (vx, before) = free(x);
                    if x > 0.0 && x < ds && vx > v1 && matches!(before, Drive::Accelerate | Drive::Cruise) {
                        split = Some(Split { k, s: g.s[k] + x, v: vx, before });
                    }
                }
                mode = if v1 < v0 * (1.0 - 1e-12) || mode == Drive::Coast {
                    Drive::Brake
                } else if v1 <= v0 * (1.0 + 1e-12) {
                    Drive::Cruise
                } else {
                    Drive::Accelerate
                };
            }
            if v1 <= 0.0 && v0 <= 0.0 && k + 1 < n {
                out.stalled_at = Some(g.s[k]);
                // the train cannot move on: let the rest of the section count as unreachable
                out.time_s = f64::INFINITY;
                return;
            }
            if k + 1 == n {
                v1 = 0.0;
            }
            if let Some(sp) = split {
                let x = sp.s - g.s[k];
                t += step_time(x, v0, sp.v) + step_time(ds - x, sp.v, v1);
                mode = Drive::Brake;
                out.split.push(sp);
            } else {
                t += step_time(ds, v0, v1);
            }
            out.v.push(v1);
            out.drive.push(mode);
        }
        out.time_s = t;
    }
}

#[cfg(test)]
mod tests {
    use super::Driver;

    #[test]
    fn a_constant_acceleration_step_is_exact() {
        let v1 = Driver::mean_speed_step(10.0, 5.0, |_| 0.4);
        assert_eq!(v1, (100.0f64 + 2.0 * 0.4 * 5.0).sqrt());
        assert_eq!(Driver::mean_speed_step(1.0, 5.0, |_| -1.0), 0.0);
    }

    #[test]
    fn a_steep_acceleration_is_solved_where_the_iteration_does_not_contract() {
        // a = 10 / v from a standstill over 5 m: v1^2 = 2 * 5 * 10 / (v1 / 2), v1 = 200^(1/3)
        let v1 = Driver::mean_speed_step(0.0, 5.0, |v| 10.0 / v.max(1e-300));
        assert!((v1 - 200f64.cbrt()).abs() < 1e-9, "{v1}");
        // the speed at the end meets the acceleration at the mean speed
        let a = 10.0 / (0.5 * v1);
        assert!((v1 * v1 - 2.0 * a * 5.0).abs() < 1e-9);
    }
}
