//! File-shaped input structs (serde) and their validation. Units are in the key names. Nothing here
//! reads files: the front ends hand over JSON text (or build the structs directly).

pub mod efficiency;
pub mod options;
pub mod profile;
mod tagged;
pub mod topology;
pub mod track;
pub mod train;

pub use efficiency::EfficiencySpec;
pub use options::{AuxConnection, Season, SimulationOptions, Smoothing, StorageChoice, StorageControl, StoragePriority};
pub use profile::ProfileSpec;
pub use topology::{BlockSpec, TopologySpec};
pub use train::{ComponentSpec, EffortSpec, InfrastructureSpec, ResistanceSpec, TrainSpec, VehicleSpec};

use crate::error::{Error, Result, SpecIssue};
use serde::de::DeserializeOwned;

/// Parses JSON text into a spec struct; a type error or a missing field is reported with the path of
/// the field and the document it belongs to (`vehicle.mass_t: invalid type: string "heavy", expected f64`).
pub fn from_json<T: DeserializeOwned>(doc: &str, json: &str) -> Result<T> {
    // the plain parse is the quick one; only a failed one is parsed again for the field's path
    serde_json::from_str(json).or_else(|_| {
        let de = &mut serde_json::Deserializer::from_str(json);
        serde_path_to_error::deserialize(de).map_err(|e| issue(doc, e))
    })
}

/// As [`from_json`], from a parsed JSON value.
pub fn from_value<T: DeserializeOwned>(doc: &str, value: &serde_json::Value) -> Result<T> {
    T::deserialize(value).or_else(|_| serde_path_to_error::deserialize(value).map_err(|e| issue(doc, e)))
}

fn issue(doc: &str, e: serde_path_to_error::Error<serde_json::Error>) -> Error {
    let path = e.path().to_string();
    let mut path = if path == "." { String::new() } else { path };
    let msg = e.inner().to_string();
    // serde_json appends " at line L column C" which refers to the JSON text we were handed,
    // not to the user's file: drop it.
    let mut msg = match msg.rfind(" at line ") {
        Some(i) => msg[..i].to_string(),
        None => msg,
    };
    if let Some((inner, m)) = tagged::split(&msg) {
        path = if path.is_empty() { inner.to_string() } else { format!("{path}.{inner}") };
        msg = m.to_string();
    }
    Error::Spec(vec![SpecIssue::new(doc, path, msg)])
}
