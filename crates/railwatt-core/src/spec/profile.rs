//! A speed profile as given: samples of time and speed, with optional track attributes per sample.
//! Between two samples the acceleration is constant; the attributes of a sample hold until the next.

use crate::error::Issues;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ProfileSpec {
    pub time_s: Vec<f64>,
    pub speed_mps: Vec<f64>,
    /// Positions are integrated from the speed; a given column only sets the start and is checked.
    #[serde(default)]
    pub position_m: Option<Vec<f64>>,
    #[serde(default)]
    pub gradient_permille: Option<Vec<f64>>,
    #[serde(default)]
    pub curve_radius_m: Option<Vec<f64>>,
    #[serde(default)]
    pub tunnel: Option<Vec<bool>>,
    #[serde(default)]
    pub neutral_section: Option<Vec<bool>>,
    /// `false` where there is no catenary (traction then needs on-board storage).
    #[serde(default)]
    pub electrified: Option<Vec<bool>>,
    /// The most power the catenary takes back, kW (NaN: the train's `infrastructure.receptivity_kw`).
    #[serde(default)]
    pub receptivity_kw: Option<Vec<f64>>,
}

impl ProfileSpec {
    pub fn len(&self) -> usize {
        self.time_s.len()
    }
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    pub fn validate(&self, is: &mut Issues) {
        const MAX_DURATION_S: f64 = 7.0 * 24.0 * 3600.0;
        let n = self.time_s.len();
        if n < 2 {
            is.push("time_s", format!("a profile needs at least 2 samples, has {n}"));
        }
        if self.speed_mps.len() != n {
            is.push("speed_mps", format!("has {} samples, time_s has {n}", self.speed_mps.len()));
        }
        let mut time_ok = true;
        for (i, t) in self.time_s.iter().enumerate() {
            if !t.is_finite() {
                is.push(format!("time_s[{i}]"), format!("{t} is not a finite number"));
                time_ok = false;
            } else if i > 0 && time_ok && *t <= self.time_s[i - 1] {
                is.push(format!("time_s[{i}]"), format!("time goes backwards or stands still ({t} s after {} s)", self.time_s[i - 1]));
                time_ok = false;
            }
        }
        if let (true, Some(first), Some(last)) = (time_ok, self.time_s.first(), self.time_s.last()) {
            if last - first > MAX_DURATION_S {
                is.push(
                    format!("time_s[{}]", n - 1),
                    format!("the profile lasts {:.0} s: longer than the {MAX_DURATION_S:.0} s (a week) a run may last", last - first),
                );
            }
        }
        for (i, v) in self.speed_mps.iter().enumerate() {
            if !v.is_finite() {
                is.push(format!("speed_mps[{i}]"), format!("{v} is not a finite number"));
            } else if *v < 0.0 {
                is.push(format!("speed_mps[{i}]"), format!("speed {v} m/s is negative"));
            } else if *v > 200.0 {
                is.push(format!("speed_mps[{i}]"), format!("speed {v} m/s ({:.0} km/h) is implausibly high", v * 3.6));
            }
        }
        let check_len = |is: &mut Issues, name: &str, len: Option<usize>| {
            if let Some(l) = len {
                if l != n {
                    is.push(name.to_string(), format!("has {l} samples, time_s has {n}"));
                }
            }
        };
        check_len(is, "position_m", self.position_m.as_ref().map(|v| v.len()));
        check_len(is, "gradient_permille", self.gradient_permille.as_ref().map(|v| v.len()));
        check_len(is, "curve_radius_m", self.curve_radius_m.as_ref().map(|v| v.len()));
        check_len(is, "tunnel", self.tunnel.as_ref().map(|v| v.len()));
        check_len(is, "neutral_section", self.neutral_section.as_ref().map(|v| v.len()));
        check_len(is, "electrified", self.electrified.as_ref().map(|v| v.len()));
        check_len(is, "receptivity_kw", self.receptivity_kw.as_ref().map(|v| v.len()));
        if let Some(p) = &self.position_m {
            for (i, x) in p.iter().enumerate() {
                if !x.is_finite() {
                    is.push(format!("position_m[{i}]"), format!("{x} is not a finite number"));
                } else if i > 0 && p[i - 1].is_finite() && *x < p[i - 1] {
                    is.push(format!("position_m[{i}]"), format!("position goes backwards ({x} m after {} m)", p[i - 1]));
                    break;
                }
            }
        }
        if let Some(g) = &self.gradient_permille {
            for (i, x) in g.iter().enumerate() {
                is.within(&format!("gradient_permille[{i}]"), *x, -100.0, 100.0);
            }
        }
        if let Some(r) = &self.curve_radius_m {
            for (i, x) in r.iter().enumerate() {
                is.positive(&format!("curve_radius_m[{i}]"), *x);
            }
        }
        if let Some(r) = &self.receptivity_kw {
            for (i, x) in r.iter().enumerate().filter(|(_, x)| !x.is_nan()) {
                is.non_negative_upto(&format!("receptivity_kw[{i}]"), *x, 1e6);
            }
        }
    }
}
