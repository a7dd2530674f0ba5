//! Energy storage at the DC link: balances, control, unpowered stretches (report 2.5.13-2.5.15).

mod common;

use common::*;
use proptest::prelude::*;
use railwatt_core::planner::{plan, Mode, PlanOptions};
use railwatt_core::spec::track::{TrackRow, TrackSpec};
use railwatt_core::spec::{ProfileSpec, SimulationOptions, StorageChoice, StorageControl};
use railwatt_core::vehicle::Vehicle;
use serde_json::{json, Value};

fn battery_train() -> Value {
    serde_json::from_str(&train_json("battery_emu_15kv")).unwrap()
}

fn with_dlc(mut t: Value) -> Value {
    // Maxwell BMOD0165 P048 modules: 165 F, 6.3 mOhm, 48 V rated; 14 in series, 6 strings
    t["components"]["dlc"] = json!({"kind": "dlc", "n_series": 14, "n_parallel": 6, "module_capacitance_f": 165.0,
        "module_esr_ohm": 0.0063, "module_u_min_v": 24.0, "module_u_max_v": 48.0, "module_i_max_a": 200.0,
        "soc_initial": 0.5});
    t["components"]["dlc_converter"] = json!({"kind": "dlc_converter", "n": 1, "p_max_kw": 1000.0, "efficiency": 0.98});
    t
}

fn regional_plan() -> ProfileSpec {
    let t = train("regional_emu_15kv");
    plan(&Vehicle::from_spec(&t.vehicle), &regional_140(), &PlanOptions { mode: Mode::AllOut, ..Default::default() }).unwrap().to_profile()
}

fn opts(storage: StorageChoice) -> SimulationOptions {
    SimulationOptions { storage, ..Default::default() }
}

#[test]
fn storage_lowers_rheostat_and_net_energy_on_a_non_receptive_line() {
    let mut t = with_dlc(battery_train());
    t["infrastructure"]["receptivity_kw"] = json!(0.0);
    let train = parse_train(&t.to_string());
    let prof = regional_plan();
    let none = run(&train, &topology("T01"), &prof, &opts(StorageChoice::None));
    assert_balanced(&none);
    assert!(none.summary.energy_rheostat_kwh > 50.0);
    for choice in [StorageChoice::Battery, StorageChoice::Dlc, StorageChoice::Both] {
        let r = run(&train, &topology("T01"), &prof, &opts(choice));
        assert_balanced(&r);
        let s = &r.summary;
        assert!(s.energy_rheostat_kwh < none.summary.energy_rheostat_kwh, "{choice:?}: rheostat {}", s.energy_rheostat_kwh);
        // compared at equal stored energy: the storage brought back to its start state
        let net = s.energy_pantograph_net_corrected_kwh.unwrap();
        assert!(net < none.summary.energy_pantograph_net_kwh, "{choice:?}: net {net} vs {}", none.summary.energy_pantograph_net_kwh);
        assert!(s.energy_storage_charged_kwh > 0.0 && s.energy_storage_discharged_kwh > 0.0);
        // terminal energy = stored change + internal losses
        let internal: f64 = r
            .columns
            .names
            .iter()
            .zip(&r.columns.data)
            .filter(|(n, _)| n.ends_with("_internal_loss_kw"))
            .map(|(_, c)| c.iter().zip(r.columns.get("duration_s").unwrap()).map(|(p, dt)| p * dt).sum::<f64>())
            .sum::<f64>()
            / 3600.0;
        let terminal = s.energy_storage_charged_kwh - s.energy_storage_discharged_kwh;
        let stored = s.energy_storage_change_kwh.unwrap();
        assert!((terminal - (stored + internal)).abs() < 1e-6 * (1.0 + terminal.abs()), "{terminal} vs {}", stored + internal);
    }
}

#[test]
fn priority_decides_which_storage_serves_first() {
    let train = parse_train(&with_dlc(battery_train()).to_string());
    let prof = regional_plan();
    let dlc_first = run(&train, &topology("T01"), &prof, &opts(StorageChoice::Both));
    let mut o = opts(StorageChoice::Both);
    o.storage_control.priority = railwatt_core::spec::StoragePriority::Battery;
    let bat_first = run(&train, &topology("T01"), &prof, &o);
    let e = |r: &railwatt_core::Results, id: &str| -> f64 {
        let p = r.columns.get(&format!("{id}_power_kw")).unwrap();
        p.iter().zip(r.columns.get("duration_s").unwrap()).map(|(p, dt)| p.abs() * dt).sum::<f64>()
    };
    assert!(e(&dlc_first, "dlc") > e(&bat_first, "dlc"));
    assert!(e(&bat_first, "battery") > e(&dlc_first, "battery"));
}

/// A 30 km line whose middle 10 km have no catenary.
fn branch_line() -> TrackSpec {
    let row = |stop: Option<&str>, km: f64, lim: f64, el: bool| TrackRow {
        stop: stop.map(String::from),
        distance_km: km,
        speed_limit_kmh: lim,
        electrified: Some(el),
        ..Default::default()
    };
    let mut rows = vec![
        row(Some("A"), 0.0, 120.0, true),
        row(None, 10.0, 120.0, false),
        row(Some("B"), 15.0, 120.0, false),
        row(None, 20.0, 120.0, true),
        row(Some("C"), 30.0, 0.0, true),
    ];
    rows[0].departure_s = Some(0.0);
    rows[2].travel_time_s = Some(560.0);
    rows[2].stopping_time_min = Some(1.0);
    rows[4].travel_time_s = Some(560.0);
    TrackSpec { name: "branch".into(), source: String::new(), rows }
}

fn battery_run(mut t: Value, control: StorageControl) -> railwatt_core::Results {
    t["infrastructure"]["receptivity_kw"] = json!(null);
    let train = parse_train(&t.to_string());
    // off the wire the battery (800 A at about 690 V, less the auxiliaries and the chain losses)
    // limits traction
    let popts = PlanOptions { mode: Mode::Coasting, max_power_unelectrified_kw: Some(300.0), ..Default::default() };
    let p = plan(&Vehicle::from_spec(&train.vehicle), &branch_line(), &popts).unwrap();
    let o = SimulationOptions { storage_control: control, ..Default::default() };
    run(&train, &topology("T01"), &p.to_profile(), &o)
}

#[test]
fn a_battery_train_crosses_the_unelectrified_stretch() {
    // under the catenary it only stores regeneration and charges toward 80 %
    let control = StorageControl { a_split: 0.0, t_split: 0.0, charge_target_soc: Some(0.8), charge_max_power_kw: 300.0, ..Default::default() };
    let r = battery_run(battery_train(), control);
    assert_balanced(&r);
    let s = &r.summary;
    assert!(s.energy_unserved_kwh < 1e-9, "unserved {} kWh: {:?}", s.energy_unserved_kwh, s.unserved_events);
    let soc = r.columns.get("battery_soc").unwrap();
    let el = r.columns.get("electrified").unwrap();
    let pant = r.columns.get("pantograph_kw").unwrap();
    // on the stretch: nothing from the catenary, the battery discharges
    for i in 0..soc.len() {
        if el[i] == 0.0 {
            assert_eq!(pant[i], 0.0);
        }
    }
    assert!(s.soc_min.unwrap() < 0.75 && s.soc_min.unwrap() >= 0.1 - 1e-12, "soc min {:?}", s.soc_min);
    assert!(s.energy_storage_discharged_kwh > 20.0);
}

#[test]
fn too_small_a_battery_reports_unserved_energy_with_where_and_when() {
    let mut t = battery_train();
    t["components"]["battery"]["n_parallel"] = json!(1);
    let control = StorageControl { a_split: 0.0, t_split: 0.0, ..Default::default() };
    let r = battery_run(t, control);
    assert_balanced(&r);
    let s = &r.summary;
    assert!(s.energy_unserved_kwh > 1.0, "{}", s.energy_unserved_kwh);
    assert!(!s.unserved_events.is_empty());
    let total: f64 = s.unserved_events.iter().map(|e| e.energy_kwh).sum();
    assert!((total - s.energy_unserved_kwh).abs() < 1e-9 * s.energy_unserved_kwh.max(1.0));
    for e in &s.unserved_events {
        // within the unelectrified stretch (10 - 20 km)
        assert!(e.start_m >= 10000.0 - 1e-6 && e.end_m <= 20000.0 + 1e-6, "{e:?}");
    }
    assert!(s.warnings.iter().any(|w| w.contains("could not be served")));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, .. ProptestConfig::default() })]

    #[test]
    fn soc_never_leaves_its_window(
        speeds in prop::collection::vec(0.0f64..40.0, 3..80),
        dt in 0.5f64..30.0,
        grads in prop::collection::vec(-30.0f64..30.0, 80),
        unpowered in prop::collection::vec(prop::bool::weighted(0.3), 80),
        n_par in 1u32..4,
        soc0 in 0.1f64..0.9,
    ) {
        let mut t = with_dlc(battery_train());
        t["components"]["battery"]["n_parallel"] = json!(n_par);
        t["components"]["battery"]["soc_initial"] = json!(soc0);
        t["components"]["dlc"]["soc_initial"] = json!(soc0);
        let train = parse_train(&t.to_string());
        let n = speeds.len();
        let prof = ProfileSpec {
            time_s: (0..n).map(|i| i as f64 * dt).collect(),
            speed_mps: speeds.clone(),
            gradient_permille: Some(grads[..n].to_vec()),
            electrified: Some(unpowered[..n].iter().map(|u| !u).collect()),
            ..Default::default()
        };
        let o = SimulationOptions { storage: StorageChoice::Both, storage_control: StorageControl { charge_target_soc: Some(0.85), charge_max_power_kw: 500.0, ..Default::default() }, ..Default::default() };
        let r = run(&train, &topology("T01"), &prof, &o);
        assert_balanced(&r);
        for v in r.columns.get("battery_soc").unwrap() {
            prop_assert!(*v >= 0.1 - 1e-9 && *v <= 0.9 + 1e-9, "battery SoC {v}");
        }
        for v in r.columns.get("dlc_soc").unwrap() {
            prop_assert!(*v >= -1e-9 && *v <= 1.0 + 1e-9, "DLC SoC {v}");
        }
    }
}

#[test]
fn invalid_storage_data_names_the_field() {
    let g = topology_json("T01");
    let p = json!({"time_s": [0.0, 1.0], "speed_mps": [0.0, 1.0]}).to_string();
    let check = |f: &dyn Fn(&mut Value), path: &str, words: &str| {
        let mut t = battery_train();
        f(&mut t);
        let e = railwatt_core::simulate_json(&t.to_string(), &g, &p, "{}").unwrap_err();
        assert!(e.issues().iter().any(|i| i.path == path && i.message.contains(words)), "{e}");
    };
    check(&|t| t["components"]["battery"]["soc_min"] = json!(0.95), "components.battery.soc_min", "must be below soc_max");
    check(&|t| t["components"]["battery"]["cell_ocv_v"]["values"][4] = json!(2.0), "components.battery.cell_ocv_v.values[4]", "must increase");
    check(&|t| t["components"]["battery"]["cell_capacity_ah"] = json!(0.0), "components.battery.cell_capacity_ah", "greater than 0");
    check(&|t| t["components"]["battery"]["k_eol_resistance"] = json!(0.8), "components.battery.k_eol_resistance", "grows with ageing");
    check(&|t| t["components"]["battery"]["soc_initial"] = json!(0.95), "components.battery.soc_initial", "outside the SoC window");
    let mut t = with_dlc(battery_train());
    t["components"]["dlc"]["module_u_min_v"] = json!(60.0);
    let e = railwatt_core::simulate_json(&t.to_string(), &g, &p, "{}").unwrap_err();
    assert!(e.issues().iter().any(|i| i.path == "components.dlc.module_u_min_v"), "{e}");
    let e = railwatt_core::simulate_json(&train_json("regional_emu_15kv"), &g, &p, r#"{"storage": "battery"}"#).unwrap_err();
    assert!(e.issues().iter().any(|i| i.doc == "options" && i.path == "storage"), "{e}");
    let e = railwatt_core::simulate_json(&train_json("battery_emu_15kv"), &g, &p, r#"{"storage_control": {"a_split": 2}}"#).unwrap_err();
    assert!(e.issues().iter().any(|i| i.path == "storage_control.a_split"), "{e}");
}
