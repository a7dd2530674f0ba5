//! A traction power network (DC): tracks with their contact-line and return-rail resistances,
//! cross-bonding points and substations. Positions are in km along the route, the same axis as the
//! track file's `distance_km`.

use crate::error::Issues;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NetworkSpec {
    #[serde(default)]
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// Where the values come from (a citation, or how synthetic values were derived).
    #[serde(default)]
    pub source: String,
    /// The electrification system: `dc` (AC systems are not modelled yet).
    pub system: System,
    pub nominal_voltage_v: f64,
    /// Highest pantograph voltage: a regenerating train feeds back no more than keeps it there.
    pub max_voltage_v: f64,
    /// Lowest pantograph voltage: a train draws nothing at or below it.
    pub min_voltage_v: f64,
    /// Below this pantograph voltage a train's drawn power is reduced linearly, to zero at
    /// `min_voltage_v` (an EN 50388-style current limitation). Absent: `min_voltage_v` plus 40 % of
    /// the span from `min_voltage_v` to `nominal_voltage_v` (600 V on a 750 V system with a 500 V
    /// minimum; a synthetic default, not a value from the standard).
    #[serde(default)]
    pub low_voltage_threshold_v: Option<f64>,
    pub tracks: Vec<NetworkTrackSpec>,
    /// Positions where the contact lines of all tracks are bonded together, and so are the rails.
    /// Substations bond them too, in service or not.
    #[serde(default)]
    pub cross_bonds_km: Vec<f64>,
    pub substations: Vec<SubstationSpec>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum System {
    Dc,
}

#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NetworkTrackSpec {
    pub name: String,
    /// The contact line (catenary or third rail, with its parallel feeders), ohm per km.
    pub contact_ohm_per_km: f64,
    /// The return rails of this track, ohm per km.
    pub rail_ohm_per_km: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum SubstationType {
    /// A diode rectifier: it feeds the line and takes nothing back.
    #[default]
    Diode,
    /// A reversible substation: it also takes regenerated power back to the grid.
    Reversible,
}

#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SubstationSpec {
    pub name: String,
    pub position_km: f64,
    pub no_load_voltage_v: f64,
    pub internal_resistance_ohm: f64,
    #[serde(default, rename = "type")]
    pub kind: SubstationType,
    /// The most power it feeds, kW: its current is limited to `max_power_kw / no_load_voltage_v`.
    #[serde(default)]
    pub max_power_kw: Option<f64>,
    #[serde(default = "in_service")]
    pub in_service: bool,
    /// A reversible substation's inverter efficiency: the share of what it takes back that reaches
    /// the grid.
    #[serde(default)]
    pub feedback_efficiency: Option<f64>,
    /// The most power a reversible substation takes back, kW (limited as a current like
    /// `max_power_kw`); absent: as much as it is given.
    #[serde(default)]
    pub max_feedback_kw: Option<f64>,
}

fn in_service() -> bool {
    true
}

/// A reversible substation's inverter efficiency when the file gives none (synthetic: a typical
/// figure for an IGBT inverter with its transformer).
pub const DEFAULT_FEEDBACK_EFFICIENCY: f64 = 0.97;

impl NetworkSpec {
    /// The low-voltage threshold in force (see the field).
    pub fn low_voltage_threshold(&self) -> f64 {
        self.low_voltage_threshold_v.unwrap_or(self.min_voltage_v + 0.4 * (self.nominal_voltage_v - self.min_voltage_v))
    }

    /// Index of the track named `name`.
    pub fn track_index(&self, name: &str) -> Option<usize> {
        self.tracks.iter().position(|t| t.name == name)
    }

    pub fn validate(&self, is: &mut Issues) {
        let (n, lo, hi) = (self.nominal_voltage_v, self.min_voltage_v, self.max_voltage_v);
        let voltages = [is.positive_upto("nominal_voltage_v", n, 1e5), is.positive_upto("min_voltage_v", lo, 1e5), is.positive_upto("max_voltage_v", hi, 1e5)];
        if voltages.iter().all(|&ok| ok) {
            if lo >= n {
                is.push("min_voltage_v", format!("{lo} V must be below the nominal voltage {n} V"));
            }
            if hi <= n {
                is.push("max_voltage_v", format!("{hi} V must be above the nominal voltage {n} V"));
            }
            if let Some(t) = self.low_voltage_threshold_v {
                if is.finite("low_voltage_threshold_v", t) && !(t > lo && t <= hi) {
                    is.push("low_voltage_threshold_v", format!("{t} V must lie above min_voltage_v ({lo} V) and not above max_voltage_v ({hi} V)"));
                }
            }
        }
        if self.tracks.is_empty() {
            is.push("tracks", "a network needs at least one track");
        }
        for (i, t) in self.tracks.iter().enumerate() {
            let p = format!("tracks[{i}]");
            if t.name.trim().is_empty() {
                is.push(format!("{p}.name"), "a track needs a name");
            } else if self.tracks[..i].iter().any(|o| o.name == t.name) {
                is.push(format!("{p}.name"), format!("the track name '{}' is used twice", t.name));
            }
            // a conductor of zero resistance would join its nodes: refused, as it is never real
            is.positive_upto(&format!("{p}.contact_ohm_per_km"), t.contact_ohm_per_km, 100.0);
            is.positive_upto(&format!("{p}.rail_ohm_per_km"), t.rail_ohm_per_km, 100.0);
        }
        for (i, &x) in self.cross_bonds_km.iter().enumerate() {
            is.within(&format!("cross_bonds_km[{i}]"), x, -1e4, 1e4);
        }
        if self.substations.is_empty() {
            is.push("substations", "a network needs at least one substation");
        } else if !self.substations.iter().any(|s| s.in_service) {
            is.push("substations", "no substation is in service: nothing feeds the line");
        }
        for (i, s) in self.substations.iter().enumerate() {
            let p = format!("substations[{i}]");
            if s.name.trim().is_empty() {
                is.push(format!("{p}.name"), "a substation needs a name");
            } else if self.substations[..i].iter().any(|o| o.name == s.name) {
                is.push(format!("{p}.name"), format!("the substation name '{}' is used twice", s.name));
            }
            is.within(&format!("{p}.position_km"), s.position_km, -1e4, 1e4);
            if is.positive_upto(&format!("{p}.no_load_voltage_v"), s.no_load_voltage_v, 1e5) && s.no_load_voltage_v > hi && voltages[2] {
                is.push(format!("{p}.no_load_voltage_v"), format!("{} V is above max_voltage_v ({hi} V)", s.no_load_voltage_v));
            }
            is.positive_upto(&format!("{p}.internal_resistance_ohm"), s.internal_resistance_ohm, 100.0);
            if let Some(m) = s.max_power_kw {
                is.positive_upto(&format!("{p}.max_power_kw"), m, 1e6);
            }
            match s.kind {
                SubstationType::Reversible => {
                    if let Some(e) = s.feedback_efficiency {
                        is.efficiency(&format!("{p}.feedback_efficiency"), e);
                    }
                    if let Some(m) = s.max_feedback_kw {
                        is.positive_upto(&format!("{p}.max_feedback_kw"), m, 1e6);
                    }
                }
                SubstationType::Diode => {
                    for (key, given) in [("feedback_efficiency", s.feedback_efficiency.is_some()), ("max_feedback_kw", s.max_feedback_kw.is_some())] {
                        if given {
                            is.push(format!("{p}.{key}"), "only a reversible substation takes power back: set type: reversible, or remove it");
                        }
                    }
                }
            }
        }
    }
}
