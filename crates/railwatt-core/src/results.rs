//! Results of a simulation: one column per signal (a row per time step) and a summary in kWh.

use crate::profile::SmoothingReport;
use schemars::JsonSchema;
use serde::Serialize;
use std::collections::BTreeMap;

/// Column-wise time series; every column has one value per step.
#[derive(Debug, Clone, Default)]
pub struct Columns {
    pub names: Vec<String>,
    pub data: Vec<Vec<f64>>,
}

impl Columns {
    pub fn add(&mut self, name: impl Into<String>, capacity: usize) -> usize {
        self.names.push(name.into());
        self.data.push(vec![0.0; capacity]);
        self.names.len() - 1
    }
    pub fn get(&self, name: &str) -> Option<&[f64]> {
        self.names.iter().position(|n| n == name).map(|i| self.data[i].as_slice())
    }
    pub fn len(&self) -> usize {
        self.data.first().map(|c| c.len()).unwrap_or(0)
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Totals of a run. Energies are non-negative magnitudes, except the net pantograph energy
/// (consumed minus regenerated).
#[derive(Debug, Clone, Default, Serialize, JsonSchema)]
pub struct Summary {
    /// The train's name, the topology it ran with and the season of its auxiliaries.
    pub train: String,
    pub topology: String,
    pub season: String,
    /// Time steps simulated.
    pub steps: usize,
    pub distance_km: f64,
    /// Running time, dwells included.
    pub duration_s: f64,
    /// Drawn from the catenary (positive pantograph power), fed back to it (negative), and the
    /// difference.
    pub energy_pantograph_consumed_kwh: f64,
    pub energy_pantograph_regenerated_kwh: f64,
    pub energy_pantograph_net_kwh: f64,
    /// Work of the traction force at the wheel, and of the braking force (magnitude), electrodynamic
    /// and friction together.
    pub energy_wheel_traction_kwh: f64,
    pub energy_wheel_braking_kwh: f64,
    /// Braking at the wheel by the motors (into the chain) and by the friction brakes.
    pub energy_electrodynamic_brake_kwh: f64,
    pub energy_friction_brake_kwh: f64,
    /// Burnt in the braking rheostat (regeneration the catenary and the storage could not take).
    pub energy_rheostat_kwh: f64,
    /// All auxiliary demand: base loads of the season, cooling and on-board battery supply.
    pub energy_auxiliary_kwh: f64,
    /// Its parts: the season's base load, the cooling of the chain, the on-board battery supply.
    pub energy_auxiliary_base_kwh: f64,
    pub energy_cooling_kwh: f64,
    pub energy_onboard_battery_kwh: f64,
    /// Demand that could not be served where there is no catenary (a neutral section or an
    /// unelectrified stretch), and the part of it on unelectrified stretches.
    pub energy_unserved_kwh: f64,
    pub energy_unserved_unelectrified_kwh: f64,
    /// Losses per block, by block id.
    pub losses_kwh: BTreeMap<String, f64>,
    /// All blocks' losses together.
    pub losses_total_kwh: f64,
    /// Motor + inverter losses, and what they would be with every traction group on, equally loaded.
    pub traction_losses_kwh: f64,
    pub traction_losses_all_on_kwh: f64,
    pub traction_loss_saving_kwh: f64,
    /// Net pantograph energy per km (corrected for the storage's change where there is storage).
    pub wh_per_km: f64,
    /// Net pantograph energy per tonne-km (corrected likewise).
    pub wh_per_tkm: f64,
    /// Highest drawn and highest fed-back pantograph power (magnitudes).
    pub peak_pantograph_power_kw: f64,
    pub peak_regenerated_power_kw: f64,
    /// Highest wheel force over the adhesion limit (1: at the limit).
    pub max_adhesion_utilisation: f64,
    /// |E_pantograph - (E_wheel,ED + losses + auxiliaries + rheostat - unserved)| / sum of magnitudes.
    pub energy_balance_residual: f64,
    /// |sum F_wheel ds - (dE_kin + dE_pot + E_resistance + E_curve)| / sum of magnitudes.
    pub vehicle_balance_residual: f64,
    /// Steps where the profile asks for more traction than the effort curve and adhesion allow.
    pub traction_limit_exceeded_steps: usize,
    /// The largest such excess.
    pub max_traction_excess_kn: f64,
    /// Steps where the DC link could not absorb all electrodynamic braking (friction took more).
    pub ed_brake_limited_steps: usize,
    /// Steps where the cooling loop (cooling power depends on the losses it cools) did not settle.
    pub cooling_unconverged_steps: usize,
    /// Storage: energy in and out at its terminals, the losses inside it (its converter's are in
    /// `losses_kwh`), the change of the stored energy (end less start, `None` without storage), and
    /// the net pantograph energy plus what bringing the storage back to its start state through
    /// the chain costs (see `simulate::restore`; `None` without storage or when it cannot be
    /// brought back); SoC of the first storage unit at the start, the end, and its lowest.
    pub energy_storage_charged_kwh: f64,
    pub energy_storage_discharged_kwh: f64,
    pub storage_losses_kwh: f64,
    pub energy_storage_change_kwh: Option<f64>,
    pub energy_pantograph_net_corrected_kwh: Option<f64>,
    pub soc_start: Option<f64>,
    pub soc_end: Option<f64>,
    pub soc_min: Option<f64>,
    pub storage: Vec<StorageSummary>,
    /// Where and when demand could not be served.
    pub unserved_events: Vec<UnservedEvent>,
    /// The blocks that ran beyond their efficiency map (above its last load point).
    pub overloads: Vec<Overload>,
    /// What smoothing did to a measured speed trace.
    pub smoothing: SmoothingReport,
    /// Largest gap between a profile's given positions and those integrated from its speeds.
    pub position_deviation_max_m: Option<f64>,
    /// Everything the run wants the user to know (limits reached, values assumed).
    pub warnings: Vec<String>,
    /// The chain as this run compiled it (storage branches and auxiliaries where the options put
    /// them), from the wheel side: what the energy-flow diagrams are drawn on.
    pub chain: Vec<ChainNode>,
}

/// One node of the compiled chain: its id, its kind and the node it feeds (none: the pantograph).
#[derive(Debug, Clone, Default, Serialize, JsonSchema)]
pub struct ChainNode {
    pub id: String,
    pub kind: String,
    pub feeds: Option<String>,
}

impl Summary {
    /// The values of the named fields, NaN for one that is not a number here (absent, `null`, a
    /// text or a list); booleans count as 0 and 1.
    /// The fields that [`Summary::indicators`] gives as numbers (counts and flags included; a
    /// state of charge is a number when the train has storage).
    pub fn indicator_names() -> Vec<String> {
        let v = serde_json::to_value(Summary::default()).unwrap_or_default();
        let numeric = |x: &serde_json::Value| x.is_number() || x.is_boolean() || x.is_null();
        v.as_object().map(|m| m.iter().filter(|(_, x)| numeric(x)).map(|(k, _)| k.clone()).collect()).unwrap_or_default()
    }

    pub fn indicators(&self, names: &[String]) -> Vec<f64> {
        let v = serde_json::to_value(self).unwrap_or_default();
        names
            .iter()
            .map(|n| match v.get(n) {
                Some(serde_json::Value::Number(x)) => x.as_f64().unwrap_or(f64::NAN),
                Some(serde_json::Value::Bool(b)) => *b as u8 as f64,
                _ => f64::NAN,
            })
            .collect()
    }
}

#[derive(Debug, Clone, Default, Serialize, JsonSchema)]
pub struct StorageSummary {
    pub id: String,
    pub soc_start: f64,
    pub soc_end: f64,
    /// Mean DC-side power while in use, kW: the rate at which it is brought back to its start
    /// state for `energy_pantograph_net_corrected_kwh`.
    pub mean_power_kw: f64,
}

/// A block that ran beyond its efficiency map: in how many steps, and its highest load as a
/// multiple of its rated power (per unit).
#[derive(Debug, Clone, Default, Serialize, JsonSchema)]
pub struct Overload {
    pub id: String,
    pub steps: usize,
    pub peak_load_pu: f64,
}

#[derive(Debug, Clone, Default, Serialize, JsonSchema)]
pub struct UnservedEvent {
    pub start_s: f64,
    pub end_s: f64,
    pub start_m: f64,
    pub end_m: f64,
    pub energy_kwh: f64,
}

#[derive(Debug, Clone)]
pub struct Results {
    pub columns: Columns,
    pub summary: Summary,
}
