//! The track compiled for planning: piecewise-constant segments in SI units, and the grid of one
//! station-to-station section with the train-length rule applied to the speed limits.

use crate::spec::track::TrackSpec;
use crate::vehicle::Vehicle;

/// Radius at and above which the track counts as straight (the manual's 10000).
pub const STRAIGHT_RADIUS_M: f64 = 10_000.0;

#[derive(Debug, Clone)]
pub struct Line {
    /// Start of each segment, m; segment `i` runs to `start[i + 1]` (the last ends the line).
    pub start: Vec<f64>,
    pub end: f64,
    pub limit: Vec<f64>,
    pub gradient_permille: Vec<f64>,
    pub radius: Vec<f64>,
    pub tunnel: Vec<bool>,
    pub neutral: Vec<bool>,
    pub electrified: Vec<bool>,
    /// The catenary's receptivity, W (NaN: the train's).
    pub receptivity: Vec<f64>,
    /// Station rows: (row index, position m).
    pub stations: Vec<(usize, f64)>,
}

impl Line {
    /// From a validated track.
    pub fn new(track: &TrackSpec) -> Line {
        let rows = &track.rows;
        let n = rows.len() - 1;
        let pos: Vec<f64> = rows.iter().map(|r| r.distance_km * 1e3).collect();
        let mut line = Line {
            start: pos[..n].to_vec(),
            end: pos[n],
            limit: Vec::with_capacity(n),
            gradient_permille: Vec::with_capacity(n),
            radius: Vec::with_capacity(n),
            tunnel: Vec::with_capacity(n),
            neutral: Vec::with_capacity(n),
            electrified: Vec::with_capacity(n),
            receptivity: Vec::with_capacity(n),
            stations: rows.iter().enumerate().filter(|(_, r)| r.is_stop()).map(|(i, _)| (i, pos[i])).collect(),
        };
        for i in 0..n {
            let r = &rows[i];
            line.limit.push(r.speed_limit_kmh / 3.6);
            let (h0, h1) = (r.height_m.unwrap_or(0.0), rows[i + 1].height_m.unwrap_or(0.0));
            line.gradient_permille.push((h1 - h0) / (pos[i + 1] - pos[i]) * 1e3);
            line.radius.push(r.curve_radius_m.unwrap_or(f64::INFINITY));
            line.tunnel.push(r.tunnel);
            line.neutral.push(r.neutral_section);
            line.electrified.push(r.is_electrified());
            line.receptivity.push(r.receptivity_kw.map_or(f64::NAN, |x| x * 1e3));
        }
        line
    }

    /// Index of the segment holding position `s` (the last segment for `s >= end`).
    pub fn segment(&self, s: f64) -> usize {
        self.start.partition_point(|&x| x <= s).saturating_sub(1)
    }

    /// Lowest speed limit over `[a, b]`.
    fn min_limit(&self, a: f64, b: f64) -> f64 {
        let (i, j) = (self.segment(a), self.segment(b.max(a)));
        let mut m = f64::INFINITY;
        for k in i..=j {
            // a segment that starts exactly at b does not count
            if k > i && self.start[k] >= b {
                break;
            }
            m = m.min(self.limit[k]);
        }
        m
    }
}

/// The grid of one section: points `s[0] = start .. s[n] = end`; step `k` runs from point `k` to
/// `k + 1` with constant attributes.
#[derive(Debug, Clone)]
pub struct SectionGrid {
    pub s: Vec<f64>,
    /// Speed limit of each step with the train length applied, capped at the train's top speed.
    pub limit: Vec<f64>,
    pub gradient_permille: Vec<f64>,
    pub radius: Vec<f64>,
    pub tunnel: Vec<bool>,
    pub neutral: Vec<bool>,
    pub electrified: Vec<bool>,
    /// Resistance-free forces per step that do not depend on speed: gradient + curve, N.
    pub f_static: Vec<f64>,
}

/// The shortest step of a grid, at the stop, m. Before the stop the train brakes at the service
/// brake along its braking curve, which a step of constant deceleration follows only from point to
/// point: braking that starts within a step is late (braking that starts earlier and gently is
/// slow). At the stop, where the train is slowest, a 5 m step lost about a second, enough to move
/// an energy-optimal plan by a tenth of a percent; steps halved toward the stop give the braking
/// points where it needs them, at a few points' cost.
const STOP_STEP_M: f64 = 0.01;

impl SectionGrid {
    pub fn new(line: &Line, veh: &Vehicle, a: f64, b: f64, max_step: f64) -> SectionGrid {
        // breakpoints: segment starts, and where the tail clears a lower limit
        let mut bp = vec![a, b];
        for (k, &x) in line.start.iter().enumerate() {
            if x > a && x < b {
                bp.push(x);
            }
            if k > 0 && line.limit[k] > line.limit[k - 1] {
                let y = x + veh.length;
                if y > a && y < b {
                    bp.push(y);
                }
            }
        }
        bp.sort_by(|p, q| p.total_cmp(q));
        bp.dedup_by(|p, q| (*p - *q).abs() < 1e-6);
        let mut s = vec![a];
        for w in bp.windows(2) {
            let n = ((w[1] - w[0]) / max_step).ceil().max(1.0) as usize;
            for i in 1..=n {
                s.push(if i == n { w[1] } else { w[0] + (w[1] - w[0]) * i as f64 / n as f64 });
            }
        }
        // the last step halved toward the stop, again and again down to STOP_STEP_M
        let end = s.pop().unwrap_or(b);
        let mut x = end - s.last().copied().unwrap_or(a);
        while x > 2.0 * STOP_STEP_M {
            x *= 0.5;
            s.push(end - x);
        }
        s.push(end);
        let steps = s.len() - 1;
        let mut g = SectionGrid {
            s,
            limit: Vec::with_capacity(steps),
            gradient_permille: Vec::with_capacity(steps),
            radius: Vec::with_capacity(steps),
            tunnel: Vec::with_capacity(steps),
            neutral: Vec::with_capacity(steps),
            electrified: Vec::with_capacity(steps),
            f_static: Vec::with_capacity(steps),
        };
        for k in 0..steps {
            let (x0, x1) = (g.s[k], g.s[k + 1]);
            let seg = line.segment(0.5 * (x0 + x1));
            // (a micrometre of slack keeps rounding from reaching back into the previous segment)
            let lim = line.min_limit((x0 - veh.length + 1e-6).max(line.start[0]), x1).min(veh.max_speed);
            g.limit.push(lim);
            g.gradient_permille.push(line.gradient_permille[seg]);
            let r = line.radius[seg];
            let r = if r >= STRAIGHT_RADIUS_M { f64::INFINITY } else { r };
            g.radius.push(r);
            g.tunnel.push(line.tunnel[seg]);
            g.neutral.push(line.neutral[seg]);
            g.electrified.push(line.electrified[seg]);
            g.f_static.push(veh.gradient_force(line.gradient_permille[seg]) + veh.curve_force(r));
        }
        g
    }

    pub fn steps(&self) -> usize {
        self.s.len() - 1
    }
}
