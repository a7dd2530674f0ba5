//! A speed profile made ready for simulation: checked, smoothed where it is a noisy measured trace
//! (manual 4.2.3), positions integrated from the speed.

use crate::error::{Error, Issues, Result};
use crate::spec::{ProfileSpec, Smoothing};
use serde::Serialize;

/// Samples of the trajectory. Step `i` runs from sample `i` to `i + 1` at constant acceleration and
/// with the track attributes of sample `i`.
#[derive(Debug, Clone)]
pub struct Trajectory {
    pub time_s: Vec<f64>,
    pub speed_mps: Vec<f64>,
    pub position_m: Vec<f64>,
    pub gradient_permille: Vec<f64>,
    pub curve_radius_m: Vec<f64>,
    pub tunnel: Vec<bool>,
    pub neutral_section: Vec<bool>,
    pub electrified: Vec<bool>,
    /// The catenary's receptivity, W (NaN: the train's).
    pub receptivity_w: Vec<f64>,
    pub smoothing: SmoothingReport,
    /// Largest gap between a given position column and the positions integrated from the speed.
    pub position_deviation_max_m: Option<f64>,
}

/// What smoothing did to the speed trace, and what `auto` measured in it.
#[derive(Debug, Clone, Default, Serialize, PartialEq, schemars::JsonSchema)]
pub struct SmoothingReport {
    pub applied: bool,
    /// Width of the centred moving window, s (0 when not applied).
    pub window_s: f64,
    /// Robust estimate of the white measurement noise of the raw trace while moving, km/h.
    pub noise_estimate_kmh: f64,
    /// The step the raw speeds are rounded to while moving, km/h (0: not quantised).
    pub quantisation_kmh: f64,
    /// RMS and largest change of the speed by smoothing, km/h.
    pub rms_change_kmh: f64,
    pub max_change_kmh: f64,
    /// The acceleration work (the rises of kinetic energy per unit mass) of the raw trace over that
    /// of the smoothed one, less one, %: what the noise adds to it.
    pub noise_excess_percent: f64,
    /// The change of the acceleration work when the smoothed trace is smoothed once more, %: an
    /// estimate of what smoothing takes from the trace's real accelerations (negative: the energy
    /// is likely underestimated by about as much).
    pub estimated_bias_percent: f64,
}

/// `auto` smooths until the noise left in the acceleration is at most this, m/s2 (the acceleration
/// of a 1 per mille gradient, small against the running resistance of any train): with white
/// noise `s` a centred window `w` leaves `s sqrt(2) / w`, with speeds rounded to steps of `q` each
/// step spreads to `q / w`.
pub const AUTO_ACCELERATION_NOISE_MPS2: f64 = 0.01;
/// The widest window `auto` uses, s (a trace noisier than that cannot be smoothed without losing
/// its real accelerations; the report then says so).
pub const AUTO_MAX_WINDOW_S: f64 = 120.0;
/// Curve radius standing for straight track.
pub const STRAIGHT_M: f64 = 1e9;

/// Robust noise estimate from second differences of the moving samples (three in a row above
/// zero, so that standstills do not hide the noise): for white noise of deviation s the second
/// difference has deviation s * sqrt(6); the median absolute value over 0.6745 estimates it. A
/// piecewise-linear (planned) profile and a quantised cruise give 0.
pub fn noise_estimate(v: &[f64]) -> f64 {
    let mut d2: Vec<f64> = v.windows(3).filter(|w| w.iter().all(|&x| x > 0.0)).map(|w| (w[2] - 2.0 * w[1] + w[0]).abs()).collect();
    if d2.is_empty() {
        return 0.0;
    }
    let mid = d2.len() / 2;
    d2.select_nth_unstable_by(mid, |a, b| a.total_cmp(b));
    d2[mid] / 0.6745 / 6f64.sqrt()
}

/// The step the speeds are rounded to while moving (0 when they are not): the smallest change
/// between moving samples, when at least 95 % of all the changes are whole multiples of it and at
/// least a tenth of them are held steps (a change between two samples without one: the staircase
/// that rounding makes of a speed that changes slower than a step per sample). A ramp of constant
/// acceleration has equal changes too, but no held ones.
pub fn quantisation_step(v: &[f64]) -> f64 {
    let changes: Vec<f64> = v.windows(2).map(|w| if w[0] > 0.0 && w[1] > 0.0 { (w[1] - w[0]).abs() } else { f64::NAN }).collect();
    let steps: Vec<f64> = changes.iter().copied().filter(|&d| d > 1e-9).collect();
    if steps.len() < 20 {
        return 0.0;
    }
    let q = steps.iter().copied().fold(f64::INFINITY, f64::min);
    let whole = steps
        .iter()
        .filter(|&&d| {
            let k = d / q;
            k <= 1000.0 && (k - k.round()).abs() <= 1e-6 * k.max(1.0)
        })
        .count();
    let held = changes.windows(3).filter(|c| c[1] > 1e-9 && c[0] == 0.0 && c[2] == 0.0).count();
    if whole as f64 >= 0.95 * steps.len() as f64 && held as f64 >= 0.1 * steps.len() as f64 {
        q
    } else {
        0.0
    }
}

/// The window `auto` chooses (s, 0: none) for white noise `noise` and rounding step `q` (m/s) in
/// samples `dt_s` apart: the noise left in the acceleration at most
/// [`AUTO_ACCELERATION_NOISE_MPS2`], when that needs at least two samples, at most
/// [`AUTO_MAX_WINDOW_S`].
pub fn auto_window(noise: f64, q: f64, dt_s: f64) -> f64 {
    let w = (noise * 2f64.sqrt()).max(q) / AUTO_ACCELERATION_NOISE_MPS2;
    if w < 2.0 * dt_s {
        0.0
    } else {
        w.min(AUTO_MAX_WINDOW_S)
    }
}

/// The acceleration work per unit mass: the sum of the rises of `v^2 / 2`.
fn acceleration_work(v: &[f64]) -> f64 {
    v.windows(2).map(|w| (0.5 * (w[1] * w[1] - w[0] * w[0])).max(0.0)).sum()
}

/// Centred moving average over a time window; samples at standstill stay at standstill and speeds
/// stay non-negative.
pub fn moving_average(t: &[f64], v: &[f64], window_s: f64) -> Vec<f64> {
    let n = v.len();
    let half = 0.5 * window_s;
    let mut out = vec![0.0; n];
    let (mut lo, mut hi) = (0usize, 0usize);
    let mut sum = 0.0;
    for i in 0..n {
        while hi < n && t[hi] <= t[i] + half {
            sum += v[hi];
            hi += 1;
        }
        while t[lo] < t[i] - half {
            sum -= v[lo];
            lo += 1;
        }
        out[i] = if v[i] == 0.0 { 0.0 } else { (sum / (hi - lo) as f64).max(0.0) };
    }
    out
}

impl Trajectory {
    pub fn from_spec(p: &ProfileSpec, smoothing: Smoothing) -> Result<Trajectory> {
        let mut is = Issues::new("profile");
        p.validate(&mut is);
        if let Smoothing::WindowS(w) = smoothing {
            if !(w.is_finite() && w >= 0.0) {
                let mut o = Issues::new("options");
                o.push("smoothing", format!("window {w} s must be a non-negative number"));
                is.list.extend(o.list);
            }
        }
        if !is.is_empty() {
            return Err(Error::Spec(is.list));
        }
        let n = p.len();
        let raw = &p.speed_mps;
        let noise = noise_estimate(raw);
        let q = quantisation_step(raw);
        let window = match smoothing {
            Smoothing::Off => 0.0,
            Smoothing::WindowS(w) => w,
            Smoothing::Auto => {
                let mut dt: Vec<f64> = p.time_s.windows(2).map(|w| w[1] - w[0]).collect();
                let mid = dt.len() / 2;
                let dt_median = if dt.is_empty() { 0.0 } else { *dt.select_nth_unstable_by(mid, |a, b| a.total_cmp(b)).1 };
                auto_window(noise, q, dt_median)
            }
        };
        let mut report = SmoothingReport { noise_estimate_kmh: noise * 3.6, quantisation_kmh: q * 3.6, ..Default::default() };
        let speed = if window > 0.0 {
            let s = moving_average(&p.time_s, raw, window);
            let mut sq = 0.0;
            let mut mx: f64 = 0.0;
            for (a, b) in s.iter().zip(raw) {
                let d = (a - b).abs();
                sq += d * d;
                mx = mx.max(d);
            }
            report.applied = true;
            report.window_s = window;
            report.rms_change_kmh = (sq / n as f64).sqrt() * 3.6;
            report.max_change_kmh = mx * 3.6;
            let used = acceleration_work(&s);
            if used > 0.0 {
                report.noise_excess_percent = 100.0 * (acceleration_work(raw) / used - 1.0);
                report.estimated_bias_percent = 100.0 * (acceleration_work(&moving_average(&p.time_s, &s, window)) / used - 1.0);
            }
            s
        } else {
            raw.clone()
        };
        let x0 = p.position_m.as_ref().map(|x| x[0]).unwrap_or(0.0);
        let mut pos = Vec::with_capacity(n);
        pos.push(x0);
        for i in 1..n {
            let dt = p.time_s[i] - p.time_s[i - 1];
            pos.push(pos[i - 1] + 0.5 * (speed[i - 1] + speed[i]) * dt);
        }
        let position_deviation_max_m = p.position_m.as_ref().map(|given| given.iter().zip(&pos).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max));
        Ok(Trajectory {
            time_s: p.time_s.clone(),
            speed_mps: speed,
            position_m: pos,
            gradient_permille: p.gradient_permille.clone().unwrap_or_else(|| vec![0.0; n]),
            curve_radius_m: p.curve_radius_m.clone().unwrap_or_else(|| vec![STRAIGHT_M; n]),
            tunnel: p.tunnel.clone().unwrap_or_else(|| vec![false; n]),
            neutral_section: p.neutral_section.clone().unwrap_or_else(|| vec![false; n]),
            electrified: p.electrified.clone().unwrap_or_else(|| vec![true; n]),
            receptivity_w: p.receptivity_kw.as_ref().map(|r| r.iter().map(|x| x * 1e3).collect()).unwrap_or_else(|| vec![f64::NAN; n]),
            smoothing: report,
            position_deviation_max_m,
        })
    }

    /// Keeps the first `len` samples.
    pub fn truncate(&mut self, len: usize) {
        self.time_s.truncate(len);
        self.speed_mps.truncate(len);
        self.position_m.truncate(len);
        self.gradient_permille.truncate(len);
        self.curve_radius_m.truncate(len);
        self.tunnel.truncate(len);
        self.neutral_section.truncate(len);
        self.electrified.truncate(len);
        self.receptivity_w.truncate(len);
    }

    /// Adds a sample at time `t`, speed `v` and position `x`, with the track attributes of
    /// `from`'s sample `at`.
    pub fn push(&mut self, t: f64, v: f64, x: f64, from: &Trajectory, at: usize) {
        self.time_s.push(t);
        self.speed_mps.push(v);
        self.position_m.push(x);
        self.gradient_permille.push(from.gradient_permille[at]);
        self.curve_radius_m.push(from.curve_radius_m[at]);
        self.tunnel.push(from.tunnel[at]);
        self.neutral_section.push(from.neutral_section[at]);
        self.electrified.push(from.electrified[at]);
        self.receptivity_w.push(from.receptivity_w[at]);
    }

    pub fn steps(&self) -> usize {
        self.time_s.len().saturating_sub(1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn piecewise_linear_profile_has_no_noise() {
        let v: Vec<f64> = (0..100).map(|i| if i < 50 { i as f64 * 0.5 } else { 25.0 }).collect();
        assert_eq!(noise_estimate(&v), 0.0);
    }

    #[test]
    fn rounded_speeds_are_found_and_noise_is_measured_while_moving() {
        // a slow ramp rounded to 0.25 m/s, then 40 samples of standstill
        let ramp: Vec<f64> = (0..400).map(|i| (10.0 + 0.013 * i as f64) / 0.25).map(|x| x.round() * 0.25).collect();
        assert!((quantisation_step(&ramp) - 0.25).abs() < 1e-12);
        let smooth: Vec<f64> = (0..400).map(|i| 10.0 + 0.013 * i as f64 + 1e-4 * (i as f64).sin()).collect();
        assert_eq!(quantisation_step(&smooth), 0.0);
        // a ramp of constant acceleration and a cruise: equal changes, none held
        let trapezoid: Vec<f64> = (0..400).map(|i| 0.5 * (1 + i.min(40)) as f64).collect();
        assert_eq!(quantisation_step(&trapezoid), 0.0);
        // alternating +-0.1 m/s on a cruise: second differences 0.4, deviation 0.1 * sqrt(6) ...
        let mut v: Vec<f64> = (0..200).map(|i| 20.0 + if i % 2 == 0 { 0.1 } else { -0.1 }).collect();
        let moving = noise_estimate(&v);
        v.extend(std::iter::repeat_n(0.0, 2000));
        // ... and a long standstill does not hide it
        assert_eq!(noise_estimate(&v), moving);
        assert!((moving - 0.4 / 0.6745 / 6f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn the_window_holds_the_noise_left_in_the_acceleration() {
        // 1 km/h white noise: sqrt(2) * 0.2778 / 0.01 = 39.3 s; rounding to 2 km/h: 55.6 s
        assert!((auto_window(1.0 / 3.6, 0.0, 1.0) - 2f64.sqrt() / 3.6 / 0.01).abs() < 1e-9);
        assert!((auto_window(0.0, 2.0 / 3.6, 1.0) - 2.0 / 3.6 / 0.01).abs() < 1e-9);
        // too little noise to need two samples: none; far too much: the widest window
        assert_eq!(auto_window(0.005, 0.0, 1.0), 0.0);
        assert_eq!(auto_window(5.0, 0.0, 1.0), AUTO_MAX_WINDOW_S);
    }

    #[test]
    fn moving_average_by_hand() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0];
        let v = [1.0, 2.0, 6.0, 2.0, 1.0];
        let s = moving_average(&t, &v, 2.0);
        // window +-1 s: [1.5, 3, 10/3, 3, 1.5]
        let want = [1.5, 3.0, 10.0 / 3.0, 3.0, 1.5];
        for (a, b) in s.iter().zip(want) {
            assert!((a - b).abs() < 1e-12);
        }
    }
}
