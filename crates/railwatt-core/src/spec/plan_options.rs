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
    #[serde(default)]
    pub mode: Mode,
    /// Longest step of the space grid, m.
    #[serde(default = "default_step")]
    pub max_step_m: f64,
    /// Timetable fit: achieved running time within this of the scheduled one, s.
    #[serde(default = "default_tol")]
    pub tolerance_s: f64,
    /// Comfort limits; default: the train's `vehicle.comfort`.
    #[serde(default)]
    pub max_acceleration_mps2: Option<f64>,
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

