//! What the benchmarks share: the embedded library and the example profile.
#![allow(dead_code)]

use railwatt_core::spec::ProfileSpec;
use std::path::PathBuf;

/// A library file; YAML files come back as JSON text.
pub fn lib(rel: &str) -> String {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../python/railwatt/library").join(rel);
    let text = std::fs::read_to_string(&p).expect("library file");
    if rel.ends_with(".csv") {
        return text;
    }
    let v: serde_json::Value = serde_yaml_ng::from_str(&text).expect("yaml");
    v.to_string()
}

/// The embedded example profile of Regional 140.
pub fn example_profile() -> ProfileSpec {
    let mut prof = ProfileSpec::default();
    for line in lib("profiles/regional_140_example.csv").lines().skip(1) {
        let f: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        prof.time_s.push(f[0]);
        prof.speed_mps.push(f[1] / 3.6);
    }
    prof
}

#[path = "../../tests/common/mod.rs"]
mod tests_common;

// for the energy-optimal family benchmark; the other benchmarks leave them unused
#[allow(unused_imports)]
pub use tests_common::{energy_price_w, pantograph_energy, pantograph_map, pathological_climb, reference_dp, topology, train};

/// A library track (the tests' CSV reader).
pub fn track(name: &str) -> railwatt_core::spec::track::TrackSpec {
    tests_common::track_csv(&lib(&format!("tracks/{name}.csv")), name)
}
