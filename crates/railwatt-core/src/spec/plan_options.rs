//! Options of the trajectory planner (manual 4.3): the mode, its timetable fit and the grids.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// What the energy-optimal mode minimises.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum Objective {
    /// Traction energy at the wheel; braking is free and regeneration not credited.
    #[default]
    Wheel,
    /// Net energy at the pantograph through the traction chain, auxiliaries included.
    Pantograph,
}

impl Objective {
    pub fn name(self) -> &'static str {
        match self {
            Objective::Wheel => "wheel",
            Objective::Pantograph => "pantograph",
        }
    }
}

#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum Mode {
    AllOut,
    ReducedSpeed,
    #[default]
    Coasting,
    /// The least energy for the running time (dynamic programming, [`optimal`]).
    EnergyOptimal,
}

impl Mode {
    pub fn name(self) -> &'static str {
        match self {
            Mode::AllOut => "all-out",
            Mode::ReducedSpeed => "reduced-speed",
            Mode::Coasting => "coasting",
            Mode::EnergyOptimal => "energy-optimal",
        }
    }
}

#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PlanOptions {
    /// Trajectory mode: all-out, reduced-speed, coasting or energy-optimal.
    #[serde(default)]
    pub mode: Mode,
    /// Longest step of the space grid, m.
    #[serde(default = "default_step")]
    pub max_step_m: f64,
    /// Timetable fit: achieved running time within this of the scheduled one, s.
    #[serde(default = "default_tol")]
    pub tolerance_s: f64,
    /// Comfort limit of the acceleration, m/s2; default: the train's `vehicle.comfort`.
    #[serde(default)]
    pub max_acceleration_mps2: Option<f64>,
    /// Comfort limit of the deceleration, m/s2; default: the train's `vehicle.comfort`.
    #[serde(default)]
    pub max_deceleration_mps2: Option<f64>,
    /// While coasting, traction holds this fraction of the desired speed rather than let the train
    /// crawl or stall.
    #[serde(default = "default_remotor")]
    pub remotor_fraction: f64,
    /// Largest traction power at the wheel where there is no catenary (a battery train off the
    /// wire), kW; none: the effort curve alone.
    #[serde(default)]
    pub max_power_unelectrified_kw: Option<f64>,
    /// Energy-optimal mode: what is minimised.
    #[serde(default)]
    pub objective: Objective,
    /// Energy-optimal mode: the running time of the whole run from the first departure to the last
    /// arrival, dwells included, s; the planner distributes it over the sections for the least
    /// total energy (the sections' own times are then not used).
    #[serde(default)]
    pub total_time_s: Option<f64>,
    /// Energy-optimal mode: as `total_time_s`, given as a margin on top of the all-out running
    /// time (dwells excluded), in percent.
    #[serde(default)]
    pub time_margin_percent: Option<f64>,
    /// Energy-optimal mode: spacing of the speed states of the dynamic programme, m/s.
    #[serde(default = "default_speed_step")]
    pub speed_step_mps: f64,
}

fn default_step() -> f64 {
    5.0
}
fn default_tol() -> f64 {
    0.05
}
fn default_remotor() -> f64 {
    0.5
}
fn default_speed_step() -> f64 {
    0.05
}

impl Default for PlanOptions {
    fn default() -> Self {
        PlanOptions {
            mode: Mode::default(),
            max_step_m: default_step(),
            tolerance_s: default_tol(),
            max_acceleration_mps2: None,
            max_deceleration_mps2: None,
            remotor_fraction: default_remotor(),
            max_power_unelectrified_kw: None,
            objective: Objective::default(),
            total_time_s: None,
            time_margin_percent: None,
            speed_step_mps: default_speed_step(),
        }
    }
}

impl PlanOptions {
    /// Checks every option; collects every problem.
    pub fn validate(&self, is: &mut crate::error::Issues) {
        is.positive_upto("max_step_m", self.max_step_m, 1000.0);
        is.positive_upto("tolerance_s", self.tolerance_s, 60.0);
        is.within("remotor_fraction", self.remotor_fraction, 0.0, 1.0);
        is.positive_upto("speed_step_mps", self.speed_step_mps, 2.0);
        if let Some(p) = self.max_power_unelectrified_kw {
            is.positive_upto("max_power_unelectrified_kw", p, 1e5);
        }
        let optimal = self.mode == Mode::EnergyOptimal;
        for (field, given) in [("total_time_s", self.total_time_s.is_some()), ("time_margin_percent", self.time_margin_percent.is_some())] {
            if given && !optimal {
                is.push(field, "a total running time is distributed over the sections only in energy-optimal mode");
            }
        }
        if self.total_time_s.is_some() && self.time_margin_percent.is_some() {
            is.push("time_margin_percent", "give either total_time_s or time_margin_percent, not both");
        }
        if let Some(t) = self.total_time_s {
            is.positive_upto("total_time_s", t, 1e7);
        }
        if let Some(m) = self.time_margin_percent {
            is.within("time_margin_percent", m, 0.0, 1000.0);
        }
    }
}
