//! The energy-balance identities on the library scenarios and on topology variants.

mod common;

use common::*;
use railwatt_core::spec::{Season, SimulationOptions, TopologySpec};

fn opts(season: Season) -> SimulationOptions {
    SimulationOptions { season, ..Default::default() }
}

#[test]
fn default_train_on_t01_and_t02_in_every_season() {
    let train = train("regional_emu_15kv");
    let prof = example_profile();
    for topo in ["T01", "T02"] {
        for season in [Season::Summer, Season::Winter, Season::AutumnSpring] {
            let r = run(&train, &topology(topo), &prof, &opts(season));
            assert_balanced(&r);
            let s = &r.summary;
            assert!(s.energy_pantograph_net_kwh > 0.0);
            assert!((s.distance_km - 70.0).abs() < 0.05, "distance {}", s.distance_km);
            assert_eq!(s.traction_limit_exceeded_steps, 0);
            assert_eq!(s.cooling_unconverged_steps, 0);
            // consumed - regenerated is the net
            assert!((s.energy_pantograph_consumed_kwh - s.energy_pantograph_regenerated_kwh - s.energy_pantograph_net_kwh).abs() < 1e-9);
        }
    }
}

#[test]
fn seasons_order_the_auxiliary_energy() {
    let train = train("regional_emu_15kv");
    let prof = example_profile();
    let aux = |s| run(&train, &topology("T01"), &prof, &opts(s)).summary.energy_auxiliary_base_kwh;
    let (w, su, a) = (aux(Season::Winter), aux(Season::Summer), aux(Season::AutumnSpring));
    assert!(w > su && su > a);
    // 55 kW for the whole run
    assert!((a - 55.0 * 4259.0 / 3600.0).abs() < 1e-9, "{a}");
}

#[test]
fn e_transformer_saves_against_the_16_7_hz_transformer() {
    let train = train("regional_emu_15kv");
    let prof = example_profile();
    let t1 = run(&train, &topology("T01"), &prof, &opts(Season::AutumnSpring)).summary;
    let t2 = run(&train, &topology("T02"), &prof, &opts(Season::AutumnSpring)).summary;
    assert!(t2.energy_pantograph_net_kwh < t1.energy_pantograph_net_kwh);
    assert!(!t2.losses_kwh.contains_key("transformer") && t2.losses_kwh.contains_key("e_transformer"));
}

#[test]
fn dc_variant_on_t03() {
    let mut train = train("regional_emu_15kv");
    train.infrastructure.supply = railwatt_core::spec::train::Supply::Dc3000V;
    let r = run(&train, &topology("T03"), &example_profile(), &opts(Season::Summer));
    assert_balanced(&r);
    assert!(r.summary.losses_kwh.contains_key("line_inductor"));
}

/// T01 with the auxiliaries at the transformer: the transformer feeds the loads that cool it.
fn t01_aux_at_transformer() -> TopologySpec {
    let mut t = topology("T01");
    for b in &mut t.blocks {
        if b.id == "auxiliary_converter" {
            b.feeds = Some("transformer".into());
        }
    }
    t.name = "T01-aux-at-transformer".into();
    t
}

#[test]
fn auxiliaries_at_the_transformer_close_the_cooling_loop() {
    let train = train("regional_emu_15kv");
    let r = run(&train, &t01_aux_at_transformer(), &example_profile(), &opts(Season::Winter));
    assert_balanced(&r);
    // the cooling demand used is the fixed point: sum of p_cool * |P_out| of the cooled blocks
    let cool = r.columns.get("cooling_kw").unwrap();
    let p_ed = r.columns.get("power_electrodynamic_kw").unwrap();
    let cooled = [("motor", 0.004), ("motor_inverter", 0.003), ("line_converter", 0.003), ("transformer", 0.005)];
    for i in (0..cool.len()).step_by(97) {
        let want: f64 = cooled.iter().map(|(id, p)| p * r.columns.get(&format!("{id}_p_out_kw")).unwrap()[i].abs()).sum();
        // the loop's tolerance: 1e-9 of the power through the chain
        let tol = 1e-9 * (p_ed[i].abs() + cool[i]) + 1e-9;
        assert!((cool[i] - want).abs() <= tol, "step {i}: cooling {} kW, fixed point {want} kW", cool[i]);
    }
    assert_eq!(r.summary.cooling_unconverged_steps, 0);
}

#[test]
fn a_receptive_limit_and_the_rheostat_on_the_default_train() {
    let mut train = train("regional_emu_15kv");
    train.infrastructure.receptivity_kw = Some(500.0);
    let r = run(&train, &topology("T01"), &example_profile(), &opts(Season::Summer));
    assert_balanced(&r);
    assert!(r.summary.energy_rheostat_kwh > 0.0);
    assert!(r.summary.peak_regenerated_power_kw <= 500.0 + 1e-6);
}

#[test]
fn results_are_deterministic() {
    let train = train("regional_emu_15kv");
    let a = run(&train, &topology("T01"), &example_profile(), &opts(Season::Winter));
    let b = run(&train, &topology("T01"), &example_profile(), &opts(Season::Winter));
    for (x, y) in a.columns.data.iter().zip(&b.columns.data) {
        assert!(x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits()));
    }
}

/// A step with the inputs of the one before reuses its solution: the same results, to the bit, as
/// solving every step, on every library train (with its own topology), with and without load
/// distribution, through a neutral section, with the auxiliaries at the transformer.
#[test]
fn repeated_steps_reuse_their_solution_to_the_bit() {
    let mut prof = example_profile();
    // a neutral section over a cruise and the dwell after it
    prof.neutral_section = Some(prof.time_s.iter().map(|&t| (1500.0..1900.0).contains(&t)).collect());
    let mut cases = Vec::new();
    for name in [
        "regional_emu_15kv",
        "regional_emu_15kv_etransformer",
        "battery_emu_15kv",
        "freight_traxx_15kv",
        "high_speed_25kv",
        "intercity_1500v",
        "metro_750v",
        "tram_dlc_750v",
    ] {
        let t = train(name);
        let topo = topology(t.topology.as_deref().unwrap_or("T01"));
        cases.push((t, topo));
    }
    cases.push((train("regional_emu_15kv"), t01_aux_at_transformer()));
    for (t, topo) in &cases {
        for load_distribution in [false, true] {
            let o = SimulationOptions { load_distribution, season: Season::Winter, ..Default::default() };
            let model = railwatt_core::Model::compile(t, topo, &o).unwrap();
            let mut every = model.clone();
            every.chain.reuse_repeated_steps = false;
            let a = railwatt_core::simulate_profile(&model, &prof, &o).unwrap();
            let b = railwatt_core::simulate_profile(&every, &prof, &o).unwrap();
            assert_eq!(a.columns.names, b.columns.names);
            for ((name, x), y) in a.columns.names.iter().zip(&a.columns.data).zip(&b.columns.data) {
                let same = x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits());
                assert!(same, "{} on {}: column {name} differs", t.name, topo.name);
            }
            let (sa, sb) = (serde_json::to_string(&a.summary).unwrap(), serde_json::to_string(&b.summary).unwrap());
            assert_eq!(sa, sb, "{} on {}: summaries differ", t.name, topo.name);
        }
    }
}
