//! Parameter-study batches: each variant is the run of its documents, to the bit, whatever the
//! number of threads; plans are shared; a bad variant is an error of its own.

mod common;

use common::*;
use railwatt_core::batch::{self, Batch, Variant};
use railwatt_core::spec::SimulationOptions;
use railwatt_core::Override;

fn set(path: &str, value: &str) -> Vec<Override> {
    vec![Override { path: path.to_string(), value: serde_json::from_str(value).unwrap(), origin: "axes[0]".into() }]
}

fn profile_variant(overrides: Vec<Override>) -> Variant {
    Variant { train: 0, topology: Some(1), profile: Some(0), overrides, ..Default::default() }
}

fn indicators() -> Vec<String> {
    ["energy_pantograph_net_kwh", "wh_per_km", "soc_end", "train", "steps"].iter().map(|s| s.to_string()).collect()
}

#[test]
fn profile_variants_are_their_own_runs() {
    let b = Batch {
        texts: vec![train_json("regional_emu_15kv"), topology_json("T01"), "{}".into()],
        profiles: vec![example_profile()],
        variants: vec![
            profile_variant(vec![]),
            profile_variant(set("train.vehicle.mass_t", "140")),
            profile_variant(set("train.components.transformer.p_idle_kw", "40.5")),
            profile_variant(set("train.vehicle.mass_t", "-5")),
            profile_variant(set("train.vehicle.mass_t.x", "1")),
            profile_variant(set("train.vehicle.mas_t", "1")),
            Variant { profile: Some(7), ..profile_variant(vec![]) },
        ],
        indicators: indicators(),
        ..Default::default()
    };
    let one = batch::run(&b, 1);
    let two = batch::run(&b, 2);
    assert_eq!(one.len(), b.variants.len());
    for (a, c) in one.iter().zip(&two) {
        match (a, c) {
            (Ok(a), Ok(c)) => assert!(a.indicators.iter().zip(&c.indicators).all(|(x, y)| x.to_bits() == y.to_bits())),
            (Err(a), Err(c)) => assert_eq!(a.to_string(), c.to_string()),
            _ => panic!("1 and 2 threads disagree"),
        }
    }
    // the runs done directly
    let o = SimulationOptions::default();
    let mut heavy = train("regional_emu_15kv");
    heavy.vehicle.mass_t = 140.0;
    let mut idle = train("regional_emu_15kv");
    match idle.components.get_mut("transformer") {
        Some(railwatt_core::spec::ComponentSpec::Transformer(b)) => b.p_idle_kw = 40.5,
        _ => panic!("the default train has a transformer"),
    }
    for (i, t) in [(0, train("regional_emu_15kv")), (1, heavy), (2, idle)] {
        let direct = run_summary(&t, &o);
        let got = one[i].as_ref().unwrap();
        assert_eq!(got.indicators[0].to_bits(), direct.energy_pantograph_net_kwh.to_bits(), "variant {i}");
        assert_eq!(got.indicators[1].to_bits(), direct.wh_per_km.to_bits(), "variant {i}");
        // no storage: no state of charge; a text is not a number; a count is
        assert!(got.indicators[2].is_nan() && got.indicators[3].is_nan());
        assert_eq!(got.indicators[4], 4273.0);
        assert_eq!(got.plan_duration_s, None);
    }
    let v1 = one[1].as_ref().unwrap().indicators[0];
    assert!(v1 > one[0].as_ref().unwrap().indicators[0], "a heavier train needs more");
    let err = |i: usize| one[i].as_ref().unwrap_err().to_string();
    assert!(err(3).starts_with("axes[0]: train.vehicle.mass_t: "), "{}", err(3));
    assert_eq!(err(4), "axes[0]: train.vehicle.mass_t.x: 'x' is not a field here");
    assert_eq!(err(5), "axes[0]: train.vehicle.mas_t: unknown key 'mas_t' (did you mean 'mass_t'?)");
    assert!(err(6).contains("no profile 7"), "{}", err(6));
}

fn run_summary(t: &railwatt_core::spec::TrainSpec, o: &SimulationOptions) -> railwatt_core::Summary {
    run(t, &topology("T01"), &example_profile(), o).summary
}

/// A plan is shared between variants whose planner inputs agree (the transformer is none, the mass
/// is one): each planned variant is still the run of its own documents, to the bit.
#[test]
fn planned_variants_are_their_own_runs() {
    let track = serde_json::to_string(&regional_140()).unwrap();
    let planned = |overrides: Vec<Override>| Variant {
        train: 0,
        topology: Some(1),
        track: Some(3),
        plan_options: Some(4),
        options: Some(2),
        overrides,
        ..Default::default()
    };
    let b = Batch {
        texts: vec![train_json("regional_emu_15kv"), topology_json("T01"), "{}".into(), track.clone(), r#"{"mode": "coasting"}"#.into()],
        profiles: vec![],
        variants: vec![
            planned(vec![]),
            planned(set("train.components.transformer.p_idle_kw", "40")),
            planned(set("train.vehicle.mass_t", "140")),
            planned(set("track.rows[99].speed_limit_kmh", "80")),
        ],
        indicators: indicators(),
        ..Default::default()
    };
    let out = batch::run(&b, 2);
    let mut idle = serde_json::from_str::<serde_json::Value>(&b.texts[0]).unwrap();
    idle["components"]["transformer"]["p_idle_kw"] = 40.into();
    let mut heavy = serde_json::from_str::<serde_json::Value>(&b.texts[0]).unwrap();
    heavy["vehicle"]["mass_t"] = 140.into();
    for (i, train) in [(0, b.texts[0].clone()), (1, idle.to_string()), (2, heavy.to_string())] {
        let (plan, results) = railwatt_core::plan_and_simulate_documents(&train, &b.texts[1], &track, &b.texts[4], "{}").unwrap();
        let got = out[i].as_ref().unwrap();
        assert_eq!(got.indicators[0].to_bits(), results.summary.energy_pantograph_net_kwh.to_bits(), "variant {i}");
        assert_eq!(got.plan_duration_s, Some(plan.summary().duration_s), "variant {i}");
    }
    let e = |i: usize| out[i].as_ref().unwrap().indicators[0];
    assert!(e(1) > e(0) && e(2) > e(0), "more idle losses and more mass cost energy");
    assert!(out[3].as_ref().unwrap_err().to_string().contains("no element [99] here"));
}
