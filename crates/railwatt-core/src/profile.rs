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
    pub smoothing: SmoothingReport,
    /// Largest gap between a given position column and the positions integrated from the speed.
    pub position_deviation_max_m: Option<f64>,
}

/// What smoothing did to the speed trace.
#[derive(Debug, Clone, Default, Serialize, PartialEq)]
pub struct SmoothingReport {
    pub applied: bool,
    /// Width of the centred moving window, s (0 when not applied).
    pub window_s: f64,
    /// Robust estimate of the measurement noise of the raw trace, km/h.
    pub noise_estimate_kmh: f64,
    /// RMS and largest change of the speed by smoothing, km/h.
    pub rms_change_kmh: f64,
    pub max_change_kmh: f64,
}

/// Noise level (m/s) above which `auto` smooths, and the window it then uses.
pub const AUTO_NOISE_THRESHOLD_MPS: f64 = 0.02;
pub const AUTO_WINDOW_S: f64 = 5.0;
/// Curve radius standing for straight track.
pub const STRAIGHT_M: f64 = 1e9;

/// Robust noise estimate from second differences: for white noise of deviation s the second
/// difference has deviation s * sqrt(6); the median absolute value over 0.6745 estimates it. A
/// piecewise-linear (planned) profile gives 0.
pub fn noise_estimate(v: &[f64]) -> f64 {
    if v.len() < 3 {
        return 0.0;
    }
    let mut d2: Vec<f64> = v.windows(3).map(|w| (w[2] - 2.0 * w[1] + w[0]).abs()).collect();
    let mid = d2.len() / 2;
    d2.select_nth_unstable_by(mid, |a, b| a.total_cmp(b));
    d2[mid] / 0.6745 / 6f64.sqrt()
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
        let window = match smoothing {
            Smoothing::Off => 0.0,
            Smoothing::WindowS(w) => w,
            Smoothing::Auto => {
                if noise > AUTO_NOISE_THRESHOLD_MPS {
                    AUTO_WINDOW_S
                } else {
                    0.0
                }
            }
        };
        let mut report = SmoothingReport { noise_estimate_kmh: noise * 3.6, ..Default::default() };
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
            smoothing: report,
            position_deviation_max_m,
        })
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
