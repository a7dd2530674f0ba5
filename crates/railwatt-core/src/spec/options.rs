//! Options of one simulation run.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum Season {
    Summer,
    Winter,
    #[default]
    #[serde(alias = "autumn_spring")]
    AutumnSpring,
}

/// Smoothing of measured speed traces (manual 4.2.3): `auto` smooths only a trace whose
/// sample-to-sample jitter shows measurement noise; `none` never; a number gives the window in s.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Default)]
#[serde(untagged)]
pub enum Smoothing {
    #[default]
    #[serde(with = "auto_tag")]
    Auto,
    #[serde(with = "none_tag")]
    Off,
    WindowS(f64),
}

impl JsonSchema for Smoothing {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "Smoothing".into()
    }
    fn json_schema(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
        schemars::json_schema!({
            "description": "Smoothing of measured speed traces: auto, none, or a moving-window width in s",
            "anyOf": [{"type": "string", "enum": ["auto", "none"]}, {"type": "number", "exclusiveMinimum": 0}]
        })
    }
}

mod auto_tag {
    use serde::{Deserialize, Deserializer, Serializer};
    pub fn serialize<S: Serializer>(s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str("auto")
    }
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<(), D::Error> {
        let s = String::deserialize(d)?;
        if s == "auto" {
            Ok(())
        } else {
            Err(serde::de::Error::custom("expected \"auto\""))
        }
    }
}
mod none_tag {
    use serde::{Deserialize, Deserializer, Serializer};
    pub fn serialize<S: Serializer>(s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str("none")
    }
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<(), D::Error> {
        let s = String::deserialize(d)?;
        if s == "none" {
            Ok(())
        } else {
            Err(serde::de::Error::custom("expected \"none\""))
        }
    }
}

/// Which storage the chain carries (manual: Topology_Specification). `auto`: whatever the train has
/// components for.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum StorageChoice {
    #[default]
    Auto,
    None,
    Battery,
    Dlc,
    Both,
}

impl StorageChoice {
    /// The storage kinds a run with this choice takes from the train (auto and both: all it has).
    pub fn kinds(self) -> &'static [crate::spec::topology::NodeKind] {
        use crate::spec::topology::NodeKind;
        match self {
            StorageChoice::Auto | StorageChoice::Both => &[NodeKind::Battery, NodeKind::Dlc],
            StorageChoice::None => &[],
            StorageChoice::Battery => &[NodeKind::Battery],
            StorageChoice::Dlc => &[NodeKind::Dlc],
        }
    }

    /// Whether a run of `train` with this choice carries storage.
    pub fn carried_by(self, train: &super::TrainSpec) -> bool {
        self.kinds().iter().any(|&kind| train.components.values().any(|c| c.kind() == kind))
    }
}

/// Where the auxiliary converters are connected (T01/T02): the DC link or the transformer.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum AuxConnection {
    /// As the topology says.
    #[default]
    Topology,
    DcLink,
    Transformer,
}

#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum StoragePriority {
    #[default]
    Dlc,
    Battery,
}

/// The DC-link control with storage (report 2.5.15) and catenary charging.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StorageControl {
    /// Charge-sustaining under the catenary: the storage spends only what it holds above its
    /// reference (the start state, or the charge target) and, looking ahead along the line, holds
    /// what the next stretch without catenary needs. Off: the split control of eqs. 44-49, which
    /// spends the storage under the catenary too.
    #[serde(default = "yes")]
    pub charge_sustaining: bool,
    /// Share of the auxiliary demand the storage covers under a catenary (0-1).
    #[serde(default = "one")]
    pub a_split: f64,
    /// Share of the traction demand the storage covers under a catenary (0-1).
    #[serde(default = "one")]
    pub t_split: f64,
    /// Which storage serves and charges first when both are fitted.
    #[serde(default)]
    pub priority: StoragePriority,
    /// The reference state of charge under the catenary: it charges from the catenary toward it
    /// (within the charging power) and spends only what lies above it (none: the start state when
    /// charge-sustaining, no reference otherwise).
    #[serde(default)]
    pub charge_target_soc: Option<f64>,
    /// Largest power drawn from the catenary to charge toward the reference, kW (DC-link side; 0:
    /// only regeneration charges).
    #[serde(default)]
    pub charge_max_power_kw: f64,
}

fn one() -> f64 {
    1.0
}

fn yes() -> bool {
    true
}

impl Default for StorageControl {
    fn default() -> Self {
        StorageControl {
            charge_sustaining: true,
            a_split: 1.0,
            t_split: 1.0,
            priority: StoragePriority::default(),
            charge_target_soc: None,
            charge_max_power_kw: 0.0,
        }
    }
}

/// Where the catenary's receptivity caps what goes back: at the pantograph, or at the DC link's
/// output as eq. (42) writes it.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, Default, PartialEq, Eq, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ReceptivityAt {
    #[default]
    Pantograph,
    DcLink,
}

#[derive(Debug, Clone, Serialize, Deserialize, Default, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SimulationOptions {
    /// Season of the auxiliary loads (heating, ventilation, air conditioning).
    #[serde(default)]
    pub season: Season,
    #[serde(default)]
    pub smoothing: Smoothing,
    /// Run the fewest traction groups that deliver the demand; all off without demand (2.5.16).
    #[serde(default)]
    pub partial_switch_off: bool,
    /// Choose the number of active groups and the split between them for the least losses.
    #[serde(default)]
    pub load_distribution: bool,
    /// Which storage the chain carries: auto (what the train has), none, battery, dlc or both.
    #[serde(default)]
    pub storage: StorageChoice,
    #[serde(default)]
    pub storage_control: StorageControl,
    #[serde(default)]
    pub auxiliary_connection: AuxConnection,
    /// Where the receptivity (the track's `receptivity_kw`, else the train's) caps the power fed
    /// back: at the pantograph, or at the DC link's output (eq. 42 as written).
    #[serde(default)]
    pub receptivity_at: ReceptivityAt,
}

impl SimulationOptions {
    pub fn validate(&self, is: &mut crate::error::Issues) {
        let c = &self.storage_control;
        is.within("storage_control.a_split", c.a_split, 0.0, 1.0);
        is.within("storage_control.t_split", c.t_split, 0.0, 1.0);
        if let Some(t) = c.charge_target_soc {
            is.within("storage_control.charge_target_soc", t, 0.0, 1.0);
        }
        is.non_negative_upto("storage_control.charge_max_power_kw", c.charge_max_power_kw, 1e5);
    }
}
