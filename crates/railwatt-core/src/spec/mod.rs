//! File-shaped input structs (serde) and their validation. Units are in the key names. Nothing here
//! reads files: the front ends hand over JSON text (or build the structs directly).

pub mod case;
pub mod efficiency;
pub mod network;
pub mod options;
pub mod parse;
pub mod path;
pub mod plan_options;
pub mod profile;
mod tagged;
pub mod topology;
pub mod track;
pub mod train;

pub use efficiency::EfficiencySpec;
pub use options::{AuxConnection, ReceptivityAt, Season, SimulationOptions, Smoothing, StorageChoice, StorageControl, StoragePriority};
pub use profile::ProfileSpec;
pub use topology::{BlockSpec, TopologySpec};
pub use train::{ComponentSpec, EffortSpec, InfrastructureSpec, ResistanceSpec, TrainSpec, VehicleSpec};

pub use parse::{from_json, from_value, parse_all, Parsed};

/// The JSON schemas of the options of a case (`options`: the simulation's, `plan_options`: the
/// planner's), from which the front ends take their option names, types, choices and help.
pub fn option_schemas() -> serde_json::Value {
    serde_json::json!({
        "options": schemars::schema_for!(SimulationOptions),
        "plan_options": schemars::schema_for!(plan_options::PlanOptions),
    })
}
