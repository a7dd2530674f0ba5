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

/// The document kinds with a schema ([`document_schema`]).
pub const SCHEMA_KINDS: [&str; 4] = ["train", "topology", "track", "network"];

/// The JSON schema of a document kind (`train`, `topology`, `track` in its YAML/JSON form,
/// `network`), derived from the structs the core reads it into: what it accepts, field by field.
pub fn document_schema(kind: &str) -> Option<serde_json::Value> {
    let schema = match kind {
        "train" => schemars::schema_for!(TrainSpec),
        "topology" => schemars::schema_for!(TopologySpec),
        "track" => schemars::schema_for!(track::TrackSpec),
        "network" => schemars::schema_for!(network::NetworkSpec),
        _ => return None,
    };
    serde_json::to_value(schema).ok()
}

/// The JSON schema of an output (`summary`: a run's, `network_summary`: a network run's), with
/// each key's meaning from its documentation: the data dictionary.
pub fn output_schema(kind: &str) -> Option<serde_json::Value> {
    let schema = match kind {
        "summary" => schemars::schema_for!(crate::results::Summary),
        "network_summary" => schemars::schema_for!(crate::network::NetworkSummary),
        _ => return None,
    };
    serde_json::to_value(schema).ok()
}

/// The JSON schemas of the options of a case (`options`: the simulation's, `plan_options`: the
/// planner's), from which the front ends take their option names, types, choices and help.
pub fn option_schemas() -> serde_json::Value {
    serde_json::json!({
        "options": schemars::schema_for!(SimulationOptions),
        "plan_options": schemars::schema_for!(plan_options::PlanOptions),
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_schema_kind_has_its_schema() {
        for kind in super::SCHEMA_KINDS {
            assert!(super::document_schema(kind).is_some(), "{kind}");
        }
        assert!(super::document_schema("timetable").is_none());
    }
}
