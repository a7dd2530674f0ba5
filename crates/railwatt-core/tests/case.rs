//! The one front door: a case resolved in the core. The topology follows the train unless one is
//! named (with a warning where it replaces the train's own), overrides reach every document and
//! the scenario's sections, and every problem of every document is named at once, where it was given.

mod common;

use common::*;
use railwatt_core::spec::case::{resolve, target, Task};
use railwatt_core::{run_case, validate_case, CaseSpec, Override};
use serde_json::{json, Value};

fn doc(text: String) -> Value {
    serde_json::from_str(&text).unwrap()
}

fn case(train: &str) -> CaseSpec {
    let t = doc(train_json(train));
    let own = t["topology"].as_str().unwrap().to_string();
    CaseSpec { train: t, train_topology: Some(doc(topology_json(&own))), ..Default::default() }
}

fn set(path: &str, value: Value) -> Override {
    Override { path: path.into(), value, origin: "--set".into() }
}

fn issues(c: &CaseSpec) -> Vec<String> {
    validate_case(c, Some(&example_profile())).iter().map(|i| i.to_string()).collect()
}

#[test]
fn the_topology_is_the_trains_own_unless_one_is_named() {
    let own = run_case(&case("regional_emu_15kv_etransformer"), Some(&example_profile())).unwrap().1.summary;
    assert_eq!(own.topology, "T02");
    assert!(own.warnings.iter().all(|w| !w.contains("replaces")));
    let mut named = case("regional_emu_15kv_etransformer");
    named.topology = Some(doc(topology_json("T01")));
    named.sources.insert("topology".into(), "scenario.yaml".into());
    let s = run_case(&named, Some(&example_profile())).unwrap().1.summary;
    assert_eq!(s.topology, "T01");
    assert_eq!(s.warnings[0], "topology T01 from scenario.yaml replaces the train's own T02");
    assert!(s.energy_pantograph_net_kwh != own.energy_pantograph_net_kwh);
    // the same topology named again is no replacement
    let mut same = case("regional_emu_15kv");
    same.topology = Some(doc(topology_json("T01")));
    assert!(run_case(&same, Some(&example_profile())).unwrap().1.summary.warnings.iter().all(|w| !w.contains("replaces")));
}

#[test]
fn a_topology_that_does_not_fit_the_supply_is_an_error_naming_where_each_came_from() {
    let mut c = case("metro_750v");
    c.topology = Some(doc(topology_json("T01")));
    c.sources.insert("train".into(), "metro_750v.yaml".into());
    c.sources.insert("topology".into(), "T01.yaml".into());
    let got = issues(&c).join("\n");
    assert!(got.contains("T01.yaml") && got.contains("DC"), "{got}");
    let mut none = case("regional_emu_15kv");
    none.train_topology = None;
    none.train.as_object_mut().unwrap().remove("topology");
    assert_eq!(issues(&none), ["train: topology: the train names no topology and the case gives none (T01, T02, T03 or a topology file)"]);
}

#[test]
fn overrides_reach_every_document_and_the_scenario_sections() {
    let base = run_case(&case("regional_emu_15kv"), Some(&example_profile())).unwrap().1.summary;
    let mut c = case("regional_emu_15kv");
    c.overrides = vec![set("general_inputs.season", json!("winter")), set("train.vehicle.mass_t", json!(140.0))];
    let s = run_case(&c, Some(&example_profile())).unwrap().1.summary;
    assert_eq!(s.season, "winter");
    assert!(s.energy_pantograph_net_kwh > base.energy_pantograph_net_kwh);
    assert_eq!(target("general_inputs.trajectory_mode").unwrap(), ("plan_options", "mode"));
    assert_eq!(target("general_inputs.plan_options.time_margin_percent").unwrap(), ("plan_options", "time_margin_percent"));
    assert_eq!(target("topology_specification.storage_control.a_split").unwrap(), ("options", "storage_control.a_split"));
    assert_eq!(target("track.rows[3].speed_limit_kmh").unwrap(), ("track", "rows[3].speed_limit_kmh"));
    assert!(target("general_inputs.train").is_err() && target("").is_err());
    assert_eq!(target("vehicle.mass_t").unwrap(), ("train", "vehicle.mass_t"));
    // the same as the document changed by hand, to the bit
    let mut t = train("regional_emu_15kv");
    t.vehicle.mass_t = 140.0;
    let o = railwatt_core::spec::SimulationOptions { season: railwatt_core::spec::Season::Winter, ..Default::default() };
    let direct = run(&t, &topology("T01"), &example_profile(), &o).summary;
    assert_eq!(direct.energy_pantograph_net_kwh.to_bits(), s.energy_pantograph_net_kwh.to_bits());
}

#[test]
fn every_problem_is_named_at_once_where_it_was_given() {
    let mut c = case("regional_emu_15kv");
    let v = c.train.get_mut("vehicle").unwrap();
    v.as_object_mut().unwrap().remove("length_m");
    v["mass_t"] = json!(-3.0);
    v["colour"] = json!("red");
    c.train["components"]["gearbox"]["efficiency"] = json!("abc");
    c.sources.insert("train".into(), "train.yaml".into());
    c.overrides = vec![set("train.vehicle.adhesion.mu_0", json!(7.0)), set("options.seasn", json!("winter")), set("plan_options.mode", json!(3))];
    let got = issues(&c);
    for want in [
        "train.yaml: vehicle.colour: unknown key 'colour'",
        "train.yaml: vehicle.length_m: required field 'length_m' is missing",
        "train.yaml: vehicle.mass_t:",
        "train.yaml: components.gearbox.efficiency:",
        "--set: options.seasn: unknown key 'seasn' (did you mean 'season'?)",
        "--set: plan_options.mode:",
    ] {
        assert!(got.iter().any(|g| g.starts_with(want)), "no '{want}' in {got:#?}");
    }
    // an override of a field that does not exist is refused, naming its path
    let mut typo = case("regional_emu_15kv");
    typo.overrides = vec![set("train.vehicle.mas_t", json!(1.0))];
    assert_eq!(issues(&typo), ["--set: train.vehicle.mas_t: unknown key 'mas_t' (did you mean 'mass_t'?)"]);
    assert!(resolve(typo.docs(), Task::Simulate).is_err());
}

#[test]
fn a_case_takes_a_track_or_a_profile() {
    let mut c = case("regional_emu_15kv");
    c.track = Some(serde_json::to_value(regional_140()).unwrap());
    assert!(resolve(c.docs(), Task::Simulate).unwrap_err().to_string().contains("takes no track"));
    let plain = case("regional_emu_15kv");
    assert!(resolve(plain.docs(), Task::Plan).unwrap_err().to_string().contains("planning needs a track"));
    assert!(run_case(&plain, None).unwrap_err().to_string().contains("give a track to plan or a profile to simulate"));
}
