//! Partial switch-off and optimal load distribution between traction groups (report 2.5.16).

mod common;

use common::*;
use proptest::prelude::*;
use railwatt_core::chain::configure_traction;
use railwatt_core::control::Split;
use railwatt_core::planner::{plan, Mode, PlanOptions};
use railwatt_core::spec::{ProfileSpec, SimulationOptions};
use railwatt_core::vehicle::Vehicle;
use railwatt_core::Model;

fn default_profile() -> ProfileSpec {
    let t = train("regional_emu_15kv");
    plan(&Vehicle::from_spec(&t.vehicle), &regional_140(), &PlanOptions { mode: Mode::Coasting, ..Default::default() }).unwrap().to_profile()
}

fn with(switch_off: bool, optimal: bool) -> SimulationOptions {
    SimulationOptions { partial_switch_off: switch_off, load_distribution: optimal, ..Default::default() }
}

#[test]
fn switch_off_lowers_traction_losses_on_the_default_scenario() {
    let t = train("regional_emu_15kv");
    let prof = default_profile();
    let all_on = run(&t, &topology("T01"), &prof, &with(false, false));
    let off = run(&t, &topology("T01"), &prof, &with(true, false));
    let opt = run(&t, &topology("T01"), &prof, &with(true, true));
    for r in [&all_on, &off, &opt] {
        assert_balanced(r);
    }
    let (a, b, c) = (all_on.summary.traction_losses_kwh, off.summary.traction_losses_kwh, opt.summary.traction_losses_kwh);
    assert!(b < a, "switch-off {b} kWh, all on {a} kWh");
    assert!(c <= b + 1e-12, "optimal {c} kWh, switch-off {b} kWh");
    // the reference computed alongside equals the real all-on run
    assert!((off.summary.traction_losses_all_on_kwh - a).abs() < 1e-9 * a);
    assert!((off.summary.traction_loss_saving_kwh - (a - b)).abs() < 1e-9 * a);
    assert!(off.summary.energy_pantograph_net_kwh < all_on.summary.energy_pantograph_net_kwh);
    println!("traction losses: all on {a:.3} kWh, switch-off {b:.3} kWh, optimal {c:.3} kWh");
    // no demand (below a millionth of the rated power): all groups off, with switch-off and with
    // load distribution alone, which is never worse than switching off
    let dist = run(&t, &topology("T01"), &prof, &with(false, true));
    assert_balanced(&dist);
    assert!(dist.summary.traction_losses_kwh <= b + 1e-12, "load distribution {} kWh", dist.summary.traction_losses_kwh);
    for r in [&off, &dist] {
        let pw = r.columns.get("power_electrodynamic_kw").unwrap();
        let act = r.columns.get("active_motors").unwrap();
        for i in 0..pw.len() {
            // far below the rule's millionth of the rated power, and above the rounding of coasting
            if pw[i].abs() <= 1e-6 {
                assert_eq!(act[i], 0.0, "step {i}: {} kW", pw[i]);
            }
        }
    }
    assert_eq!(all_on.columns.get("active_motors").unwrap()[0], 4.0);
}

struct Groups {
    model: Model,
}

impl Groups {
    fn new(switch_off: bool, optimal: bool) -> Groups {
        let t = train("regional_emu_15kv");
        let mut model = Model::compile(&t, &topology("T01"), &SimulationOptions::default()).unwrap();
        configure_traction(&mut model.chain, &t, switch_off, optimal).unwrap();
        Groups { model }
    }
    fn losses(&self, p: f64, w: f64) -> (f64, Split) {
        let ch = &self.model.chain;
        let tg = ch.traction.as_ref().unwrap();
        let (mb, ib) = (ch.nodes[tg.motor].block().unwrap(), ch.nodes[tg.inverter].block().unwrap());
        let s = tg.choose(mb, ib, p, w);
        (tg.losses(mb, ib, &s, p, w), s)
    }
    fn all_on(&self, p: f64, w: f64) -> f64 {
        let ch = &self.model.chain;
        let tg = ch.traction.as_ref().unwrap();
        let (mb, ib) = (ch.nodes[tg.motor].block().unwrap(), ch.nodes[tg.inverter].block().unwrap());
        tg.losses(mb, ib, &tg.all_on(p), p, w)
    }
    /// Brute force over a fine grid of splits between the two groups (each may be off).
    fn brute(&self, p: f64, w: f64) -> f64 {
        let ch = &self.model.chain;
        let tg = ch.traction.as_ref().unwrap();
        let (mb, ib) = (ch.nodes[tg.motor].block().unwrap(), ch.nodes[tg.inverter].block().unwrap());
        let group = |q: f64| -> f64 {
            if q == 0.0 {
                return 0.0;
            }
            let m = mb.eval_unit(q / 2.0, w) * 2.0;
            ib.eval_unit(m, w) - q
        };
        // per group: its power, and the torque of its two motors
        let cap = tg.p_group_max().min(3100.0 * 2.0 * w / tg.w_pu_per_rad_s);
        let mut best = f64::INFINITY;
        let n = 4000; // steps of at most 650 W
        for j in 0..=n {
            let q1 = p * j as f64 / n as f64;
            let q2 = p - q1;
            if q1.abs() > cap * (1.0 + 1e-9) || q2.abs() > cap * (1.0 + 1e-9) {
                continue;
            }
            best = best.min(group(q1) + group(q2));
        }
        best
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, .. ProptestConfig::default() })]

    #[test]
    fn switch_off_never_raises_losses(p in -2.6e6f64..2.6e6, w in 0.01f64..1.0) {
        let g = Groups::new(true, false);
        let (l, _) = g.losses(p, w);
        prop_assert!(l <= g.all_on(p, w) + 1e-9 * (1.0 + p.abs()), "at {} kW, w {}: {} > {}", p / 1e3, w, l, g.all_on(p, w));
    }

    #[test]
    fn optimal_is_never_worse_than_switch_off(p in -2.6e6f64..2.6e6, w in 0.01f64..1.0) {
        let off = Groups::new(true, false);
        // load distribution alone, and with switch-off
        for opt in [Groups::new(false, true), Groups::new(true, true)] {
            prop_assert!(opt.losses(p, w).0 <= off.losses(p, w).0 + 1e-9 * (1.0 + p.abs()));
        }
    }
}

#[test]
fn optimal_equals_the_brute_force_optimum_on_two_groups() {
    let g = Groups::new(true, true);
    let mut worst: f64 = 0.0;
    for &w in &[0.1, 0.33, 0.6, 0.9] {
        for j in 1..40 {
            for sign in [1.0, -1.0] {
                let p = sign * 2.6e6 * j as f64 / 40.0;
                let (ours, s) = g.losses(p, w);
                let brute = g.brute(p, w);
                if !brute.is_finite() {
                    continue; // beyond what the groups can deliver at this speed
                }
                // never better than the optimum (up to the brute force grid), and at most 0.2 % of
                // the losses above it
                // (the brute-force grid is 650 W wide at most: near a limit it can miss the optimum by
                // a few tens of W)
                assert!(ours >= brute - 1e-3 * brute.abs(), "{p} W: ours {ours} < brute {brute}, {s:?}");
                let rel = (ours - brute) / brute.abs().max(1.0);
                if rel > 0.001 {
                    println!("gap {rel:.4} at {p} W, w {w}: ours {ours} {s:?}, brute {brute}");
                }
                worst = worst.max(rel);
            }
        }
    }
    println!("largest gap to the brute-force optimum: {:.4} %", worst * 100.0);
    assert!(worst <= 0.002, "gap {worst}");
}
