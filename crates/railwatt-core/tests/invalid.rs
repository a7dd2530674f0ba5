//! Invalid inputs: each gives an error naming the document and the field, never a panic.

mod common;

use common::*;
use serde_json::{json, Value};

fn default_docs() -> (Value, Value, Value) {
    let t: Value = serde_json::from_str(&train_json("regional_emu_15kv")).unwrap();
    let g: Value = serde_json::from_str(&topology_json("T01")).unwrap();
    let p = json!({"time_s": [0.0, 1.0, 2.0, 3.0], "speed_mps": [0.0, 1.0, 2.0, 2.0]});
    (t, g, p)
}

/// Runs and returns the issues as (doc, path, message).
fn issues(t: &Value, g: &Value, p: &Value) -> Vec<(String, String, String)> {
    match railwatt_core::simulate_json(&t.to_string(), &g.to_string(), &p.to_string(), "{}") {
        Ok(_) => vec![],
        Err(e) => e.issues().iter().map(|i| (i.doc.clone(), i.path.clone(), i.message.clone())).collect(),
    }
}

fn expect(t: &Value, g: &Value, p: &Value, doc: &str, path: &str, words: &str) {
    let is = issues(t, g, p);
    assert!(is.iter().any(|(d, pa, m)| d == doc && pa == path && m.contains(words)), "expected {doc}: {path}: ...{words}..., got {is:?}");
    for (_, _, m) in &is {
        assert!(!m.contains('\n'), "a message spans lines: {m}");
    }
}

#[test]
fn the_valid_documents_are_accepted() {
    let (t, g, p) = default_docs();
    assert!(issues(&t, &g, &p).is_empty());
}

#[test]
fn missing_field() {
    let (mut t, g, p) = default_docs();
    t["vehicle"].as_object_mut().unwrap().remove("mass_t");
    expect(&t, &g, &p, "train", "vehicle.mass_t", "required field 'mass_t' is missing");
}

#[test]
fn wrong_type() {
    let (mut t, g, p) = default_docs();
    t["vehicle"]["mass_t"] = json!("heavy");
    expect(&t, &g, &p, "train", "vehicle.mass_t", "'heavy' is not a number");
}

#[test]
fn unknown_field_is_a_typo() {
    let (mut t, g, p) = default_docs();
    t["vehicle"]["mass_tonnes"] = json!(100.0);
    expect(&t, &g, &p, "train", "vehicle.mass_tonnes", "unknown key 'mass_tonnes' (known: mass_t,");
}

#[test]
fn unknown_field_inside_a_component() {
    let (mut t, g, p) = default_docs();
    t["components"]["motor"]["p_maximum_kw"] = json!(1.0);
    let is = issues(&t, &g, &p);
    assert!(is.iter().any(|(_, pa, m)| pa.starts_with("components.motor") && m.contains("p_maximum_kw")), "{is:?}");
}

#[test]
fn efficiency_of_the_wrong_shape() {
    let (mut t, g, p) = default_docs();
    t["components"]["transformer"]["efficiency"] = json!("high");
    let is = issues(&t, &g, &p);
    assert!(is.iter().any(|(_, pa, _)| pa == "components.transformer.efficiency"), "{is:?}");
}

#[test]
fn efficiency_above_one() {
    let (mut t, g, p) = default_docs();
    t["components"]["motor"]["efficiency"]["values"][3][2] = json!(1.7);
    expect(&t, &g, &p, "train", "components.motor.efficiency.values[3][2]", "efficiency 1.7 is outside (0, 1]");
}

#[test]
fn map_axis_not_increasing() {
    let (mut t, g, p) = default_docs();
    t["components"]["transformer"]["efficiency"]["power_pu"][2] = json!(0.0005);
    expect(&t, &g, &p, "train", "components.transformer.efficiency.power_pu[2]", "not strictly increasing");
}

#[test]
fn map_shape_mismatch() {
    let (mut t, g, p) = default_docs();
    t["components"]["motor_inverter"]["efficiency"]["values"][1].as_array_mut().unwrap().pop();
    expect(&t, &g, &p, "train", "components.motor_inverter.efficiency.values[1]", "has 5 values for 6 speed points");
}

#[test]
fn negative_mass() {
    let (mut t, g, p) = default_docs();
    t["vehicle"]["mass_t"] = json!(-5.0);
    expect(&t, &g, &p, "train", "vehicle.mass_t", "must be greater than 0");
}

#[test]
fn traction_mass_above_mass() {
    let (mut t, g, p) = default_docs();
    t["vehicle"]["traction_mass_t"] = json!(500.0);
    expect(&t, &g, &p, "train", "vehicle.traction_mass_t", "exceeds the train mass");
}

#[test]
fn negative_brake_force() {
    let (mut t, g, p) = default_docs();
    t["vehicle"]["max_brake_force_kn"] = json!(-1.0);
    expect(&t, &g, &p, "train", "vehicle.max_brake_force_kn", "must be greater than 0");
}

#[test]
fn topology_cycle() {
    let (t, mut g, p) = default_docs();
    // line_converter -> transformer -> line_converter
    for b in g["blocks"].as_array_mut().unwrap() {
        if b["id"] == "transformer" {
            b["feeds"] = json!("line_converter");
        }
    }
    let is = issues(&t, &g, &p);
    assert!(is.iter().any(|(d, _, m)| d == "topology" && m.contains("cycle")), "{is:?}");
}

#[test]
fn topology_without_pantograph() {
    let (t, mut g, p) = default_docs();
    g["blocks"].as_array_mut().unwrap().retain(|b| b["kind"] != "pantograph");
    let is = issues(&t, &g, &p);
    assert!(is.iter().any(|(d, _, m)| d == "topology" && m.contains("no pantograph")), "{is:?}");
}

#[test]
fn unknown_block_kind() {
    let (t, mut g, p) = default_docs();
    g["blocks"][2]["kind"] = json!("flux_capacitor");
    expect(&t, &g, &p, "topology", "blocks[2].kind", "unknown block kind 'flux_capacitor'");
}

#[test]
fn block_without_data() {
    let (mut t, g, p) = default_docs();
    t["components"].as_object_mut().unwrap().remove("line_converter");
    expect(&t, &g, &p, "topology", "blocks[11].data", "block 'line_converter' has no data");
}

#[test]
fn block_with_data_of_another_kind() {
    let (t, mut g, p) = default_docs();
    g["blocks"][11]["data"] = json!("transformer");
    expect(&t, &g, &p, "topology", "blocks[11].data", "is a transformer");
}

#[test]
fn dc_supply_with_an_ac_topology() {
    let (mut t, g, p) = default_docs();
    t["infrastructure"]["supply"] = json!("dc_750v");
    expect(&t, &g, &p, "topology", "blocks", "is DC but the topology has a transformer");
}

#[test]
fn time_going_backwards() {
    let (t, g, mut p) = default_docs();
    p["time_s"][2] = json!(0.5);
    expect(&t, &g, &p, "profile", "time_s[2]", "time goes backwards");
}

#[test]
fn negative_speed_and_length_mismatch() {
    let (t, g, mut p) = default_docs();
    p["speed_mps"][1] = json!(-1.0);
    expect(&t, &g, &p, "profile", "speed_mps[1]", "negative");
    p["speed_mps"].as_array_mut().unwrap().pop();
    expect(&t, &g, &p, "profile", "speed_mps", "has 3 samples, time_s has 4");
}

#[test]
fn nan_in_a_spec_built_in_code() {
    let mut train = train("regional_emu_15kv");
    train.vehicle.mass_t = f64::NAN;
    let e = railwatt_core::Model::compile(&train, &topology("T01"), &Default::default()).unwrap_err();
    assert!(e.issues().iter().any(|i| i.path == "vehicle.mass_t" && i.message.contains("not a finite number")), "{e}");
}

#[test]
fn cooling_without_an_auxiliary_load() {
    let (t, mut g, p) = default_docs();
    g["blocks"].as_array_mut().unwrap().retain(|b| b["id"] != "auxiliary_load" && b["id"] != "auxiliary_converter");
    let is = issues(&t, &g, &p);
    assert!(is.iter().any(|(_, _, m)| m.contains("no auxiliary_load to carry it")), "{is:?}");
}

#[test]
fn every_problem_in_a_train_is_listed() {
    let (mut t, g, p) = default_docs();
    t["vehicle"]["mass_t"] = json!(-1.0);
    t["components"]["gearbox"]["efficiency"] = json!(1.2);
    t["vehicle"]["adhesion"]["traction_mu"] = json!(3.0);
    let is = issues(&t, &g, &p);
    assert!(is.len() >= 3, "{is:?}");
}

#[test]
fn wrong_type_deep_inside_a_component_keeps_its_path() {
    let (mut t, g, p) = default_docs();
    t["components"]["motor"]["efficiency"]["values"][2][1] = json!("x");
    expect(&t, &g, &p, "train", "components.motor.efficiency.values[2][1]", "'x' is not a number");
    let (mut t, g, p) = default_docs();
    t["components"]["motor"]["p_max_kw"] = json!("lots");
    expect(&t, &g, &p, "train", "components.motor.p_max_kw", "'lots' is not a number");
    let (mut t, g, p) = default_docs();
    t["vehicle"]["resistance"]["k4_kn_per_kmh2"] = json!(null);
    expect(&t, &g, &p, "train", "vehicle.resistance.k4_kn_per_kmh2", "an empty value is not a number");
}

#[test]
fn unknown_component_kind_and_form() {
    let (mut t, g, p) = default_docs();
    t["components"]["motor"]["kind"] = json!("steam_engine");
    expect(&t, &g, &p, "train", "components.motor.kind", "unknown kind 'steam_engine'");
    let (mut t, g, p) = default_docs();
    t["vehicle"]["traction_effort"]["form"] = json!("magic");
    expect(&t, &g, &p, "train", "vehicle.traction_effort.form", "unknown form 'magic'");
}
