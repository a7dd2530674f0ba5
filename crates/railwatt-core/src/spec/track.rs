//! A track with its timetable, in the column layout of the manual's Table 1: one row per point
//! along the line; a row's speed limit, curve radius, tunnel and neutral-section flags hold from its
//! distance to the next row's; heights are interpolated linearly between rows; rows with a `stop`
//! name are stations with their timetable.

use crate::error::Issues;
use schemars::JsonSchema;
use serde::{Deserialize, Deserializer, Serialize};

#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TrackSpec {
    pub name: String,
    #[serde(default)]
    pub source: String,
    pub rows: Vec<TrackRow>,
}

#[derive(Debug, Clone, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TrackRow {
    /// Station name; empty or absent for a plain track point.
    #[serde(default)]
    pub stop: Option<String>,
    pub distance_km: f64,
    pub speed_limit_kmh: f64,
    #[serde(default)]
    pub height_m: Option<f64>,
    /// Scheduled running time from the previous station.
    #[serde(default)]
    pub travel_time_s: Option<f64>,
    /// Dwell at this station.
    #[serde(default)]
    pub stopping_time_min: Option<f64>,
    #[serde(default)]
    pub arrival_s: Option<f64>,
    #[serde(default)]
    pub departure_s: Option<f64>,
    /// 10000 or more (or absent) is straight track.
    #[serde(default)]
    pub curve_radius_m: Option<f64>,
    #[serde(default, deserialize_with = "flag")]
    #[schemars(schema_with = "flag_schema")]
    pub tunnel: bool,
    #[serde(default, deserialize_with = "flag")]
    #[schemars(schema_with = "flag_schema")]
    pub neutral_section: bool,
    /// Absent or 1: under catenary; 0: no catenary (a battery train runs on its storage there).
    #[serde(default, deserialize_with = "opt_flag")]
    #[schemars(schema_with = "flag_schema")]
    pub electrified: Option<bool>,
    /// The most power the catenary takes back from this point on, kW (report Fig. 33, P_max,cat;
    /// 0: not receptive; absent: the train's `infrastructure.receptivity_kw`).
    #[serde(default)]
    pub receptivity_kw: Option<f64>,
}

/// As [`flag`]; `null` is absent (not `false`: an empty cell must not take the catenary away).
fn opt_flag<'de, D: Deserializer<'de>>(d: D) -> Result<Option<bool>, D::Error> {
    let v = serde_json::Value::deserialize(d)?;
    if v.is_null() {
        return Ok(None);
    }
    flag(v).map(Some).map_err(serde::de::Error::custom)
}

/// What [`flag`] reads.
fn flag_schema(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
    schemars::json_schema!({
        "description": "a flag: true/false, 1/0 or yes/no (empty: absent)",
        "anyOf": [
            {"type": "boolean"},
            {"type": "null"},
            {"enum": [0, 1]},
            // as `flag` reads them, in any case
            {"type": "string", "pattern": "^([Yy]([Ee][Ss])?|[Tt][Rr][Uu][Ee]|1|[Nn][Oo]?|[Ff][Aa][Ll][Ss][Ee]|0|)$"}
        ]
    })
}

/// `true`/`false`, `1`/`0` or `yes`/`no`.
fn flag<'de, D: Deserializer<'de>>(d: D) -> Result<bool, D::Error> {
    use serde::de::Error;
    let v = serde_json::Value::deserialize(d)?;
    match &v {
        serde_json::Value::Bool(b) => Ok(*b),
        serde_json::Value::Null => Ok(false),
        serde_json::Value::Number(n) if n.as_f64() == Some(0.0) => Ok(false),
        serde_json::Value::Number(n) if n.as_f64() == Some(1.0) => Ok(true),
        serde_json::Value::String(s) if matches!(s.to_lowercase().as_str(), "yes" | "y" | "true" | "1") => Ok(true),
        serde_json::Value::String(s) if matches!(s.to_lowercase().as_str(), "no" | "n" | "false" | "0" | "") => Ok(false),
        other => Err(D::Error::custom(format!("expected a flag (1/0, yes/no, true/false), found {other}"))),
    }
}

impl TrackRow {
    pub fn is_stop(&self) -> bool {
        self.stop.as_ref().map(|s| !s.trim().is_empty()).unwrap_or(false)
    }
    pub fn is_electrified(&self) -> bool {
        self.electrified.unwrap_or(true)
    }
    /// The dwell at this row, s: its stopping time, else its departure less its arrival.
    pub fn dwell_s(&self) -> f64 {
        match (self.stopping_time_min, self.arrival_s, self.departure_s) {
            (Some(d), _, _) => d * 60.0,
            (None, Some(a), Some(dep)) => (dep - a).max(0.0),
            _ => 0.0,
        }
    }
}

/// Tolerance on the consistency of timetable columns, s.
pub const TIME_TOLERANCE_S: f64 = 1.0;
/// The longest track, km: a longer one cannot be meant (distances given in metres, say).
pub const MAX_TRACK_KM: f64 = 20_000.0;
/// The steepest gradient the heights may give, per mille (profiles are held to the same).
pub const MAX_GRADIENT_PERMILLE: f64 = 100.0;

impl TrackSpec {
    pub fn validate(&self, is: &mut Issues) {
        let rows = &self.rows;
        if rows.len() < 2 {
            is.push("rows", format!("a track needs at least 2 rows, has {}", rows.len()));
            return;
        }
        if !rows[0].is_stop() {
            is.push("rows[0].stop", "the first row must be a station (give its name)");
        }
        let last = rows.len() - 1;
        if !rows[last].is_stop() {
            is.push(format!("rows[{last}].stop"), "the last row must be a station (give its name)");
        }
        let length_km = rows[last].distance_km - rows[0].distance_km;
        if length_km.is_finite() && length_km > MAX_TRACK_KM {
            is.push(
                format!("rows[{last}].distance_km"),
                format!("the track is {length_km:.0} km long: more than the {MAX_TRACK_KM:.0} km a track may be (distances are in km)"),
            );
        }
        let mut last_height: Option<(usize, f64, f64)> = None;
        for (i, r) in rows.iter().enumerate() {
            if let Some(h) = r.height_m.filter(|h| h.is_finite()) {
                if let Some((j, d0, h0)) = last_height {
                    let g = (h - h0) / (r.distance_km - d0);
                    if g.is_finite() && g.abs() > MAX_GRADIENT_PERMILLE {
                        is.push(
                            format!("rows[{i}].height_m"),
                            format!("{g:.0} per mille from row {j}: steeper than the {MAX_GRADIENT_PERMILLE:.0} per mille a line may be (heights in m, distances in km)"),
                        );
                    }
                }
                last_height = Some((i, r.distance_km, h));
            }
        }
        let mut prev_station: Option<usize> = None;
        for (i, r) in rows.iter().enumerate() {
            let p = format!("rows[{i}]");
            if is.finite(&format!("{p}.distance_km"), r.distance_km) && i > 0 && r.distance_km <= rows[i - 1].distance_km {
                is.push(format!("{p}.distance_km"), format!("distances must increase ({} km after {} km)", r.distance_km, rows[i - 1].distance_km));
            }
            if i < last {
                if is.finite(&format!("{p}.speed_limit_kmh"), r.speed_limit_kmh) && r.speed_limit_kmh <= 0.0 {
                    is.push(format!("{p}.speed_limit_kmh"), "a speed limit of 0 is only possible at the end of the track");
                }
                is.non_negative_upto(&format!("{p}.speed_limit_kmh"), r.speed_limit_kmh, 1000.0);
            } else {
                is.non_negative_upto(&format!("{p}.speed_limit_kmh"), r.speed_limit_kmh, 1000.0);
            }
            if let Some(h) = r.height_m {
                is.within(&format!("{p}.height_m"), h, -1000.0, 9000.0);
            }
            if let Some(c) = r.curve_radius_m {
                is.positive(&format!("{p}.curve_radius_m"), c);
            }
            if let Some(x) = r.receptivity_kw {
                is.non_negative_upto(&format!("{p}.receptivity_kw"), x, 1e6);
            }
            for (name, v) in [("travel_time_s", r.travel_time_s), ("arrival_s", r.arrival_s), ("departure_s", r.departure_s)] {
                if let Some(v) = v {
                    is.finite(&format!("{p}.{name}"), v);
                }
            }
            if let Some(d) = r.stopping_time_min {
                if is.finite(&format!("{p}.stopping_time_min"), d) && d < 0.0 {
                    is.push(format!("{p}.stopping_time_min"), format!("negative dwell ({d} min)"));
                }
            }
            if !r.is_stop() {
                continue;
            }
            if let (Some(a), Some(dep)) = (r.arrival_s, r.departure_s) {
                if dep < a {
                    is.push(format!("{p}.departure_s"), format!("departure {dep} s before arrival {a} s"));
                } else if let Some(d) = r.stopping_time_min {
                    if ((dep - a) - d * 60.0).abs() > TIME_TOLERANCE_S {
                        is.push(format!("{p}.stopping_time_min"), format!("inconsistent times: {d} min dwell but arrival {a} s and departure {dep} s"));
                    }
                }
            }
            if let Some(j) = prev_station {
                let q = &rows[j];
                let dep_prev = q.departure_s.or(q.arrival_s.map(|a| a + q.dwell_s()));
                if let (Some(a), Some(dp)) = (r.arrival_s, dep_prev) {
                    if a < dp {
                        is.push(format!("{p}.arrival_s"), format!("arrival {a} s before the departure {dp} s from {}", q.stop.clone().unwrap_or_default()));
                    }
                    if let Some(t) = r.travel_time_s {
                        if (a - dp - t).abs() > TIME_TOLERANCE_S {
                            is.push(
                                format!("{p}.travel_time_s"),
                                format!("inconsistent times: travel time {t} s but arrival {a} s - departure {dp} s = {} s", a - dp),
                            );
                        }
                    }
                }
                if r.travel_time_s.is_none() && (r.arrival_s.is_none() || dep_prev.is_none()) {
                    is.push(format!("{p}.travel_time_s"), "no scheduled running time: give travel_time_s, or arrival_s and the previous departure_s");
                }
                if let Some(t) = r.travel_time_s {
                    if t.is_finite() && t <= 0.0 {
                        is.push(format!("{p}.travel_time_s"), "the running time must be positive");
                    }
                }
            }
            prev_station = Some(i);
        }
    }

    /// Scheduled running time of the section ending at station row `i` (after validation).
    pub fn scheduled_s(&self, prev: usize, i: usize) -> f64 {
        let r = &self.rows[i];
        if let Some(t) = r.travel_time_s {
            return t;
        }
        let q = &self.rows[prev];
        let dep = q.departure_s.or(q.arrival_s.map(|a| a + q.dwell_s())).unwrap_or(0.0);
        r.arrival_s.unwrap_or(dep) - dep
    }
}

impl TrackSpec {
    /// The same line run the other way (a validated track): distances measured from the other
    /// end, each stretch's attributes (speed limit, curve, tunnel, neutral section, catenary,
    /// receptivity) moved to the row that now starts it, heights kept at their points, and the
    /// timetable as running times between the stations and their dwells.
    pub fn reversed(&self) -> TrackSpec {
        let rows = &self.rows;
        let n = rows.len();
        let (first, last) = (rows[0].distance_km, rows[n - 1].distance_km);
        let stations: Vec<usize> = (0..n).filter(|&i| rows[i].is_stop()).collect();
        let mut out: Vec<TrackRow> = Vec::with_capacity(n);
        for j in 0..n {
            let i = n - 1 - j;
            let r = &rows[i];
            let mut row = TrackRow {
                stop: r.stop.clone(),
                distance_km: first + (last - r.distance_km),
                height_m: r.height_m,
                speed_limit_kmh: 0.0,
                ..Default::default()
            };
            if i > 0 {
                let seg = &rows[i - 1];
                row.speed_limit_kmh = seg.speed_limit_kmh;
                row.curve_radius_m = seg.curve_radius_m;
                row.tunnel = seg.tunnel;
                row.neutral_section = seg.neutral_section;
                row.electrified = seg.electrified;
                row.receptivity_kw = seg.receptivity_kw;
            }
            if r.is_stop() {
                row.stopping_time_min = Some(r.dwell_s() / 60.0);
                // the running time from the station before it, now: the one after it
                if let Some(k) = stations.iter().position(|&s| s == i).and_then(|p| stations.get(p + 1)) {
                    row.travel_time_s = Some(self.scheduled_s(i, *k));
                }
            }
            out.push(row);
        }
        TrackSpec { name: format!("{} (reversed)", self.name), source: self.source.clone(), rows: out }
    }
}
