//! Low-load losses as the library states them: at 1 % of rated power and at zero load each block
//! loses what the per-unit loss model in its `source` says (hand-written here), not the flat value of
//! its first map point.

mod common;

use common::{topology, train};
use railwatt_core::chain;
use railwatt_core::spec::Season;

type Model = fn(f64) -> f64;

#[test]
fn blocks_lose_their_stated_losses_at_one_percent_and_at_no_load() {
    let cases: [(&str, &str, &str, Model); 4] = [
        ("regional_emu_15kv", "T01", "transformer", |p| 0.008 + 0.05 * p * p),
        ("regional_emu_15kv", "T01", "line_converter", |p| 0.003 + 0.01 * p + 0.006 * p * p),
        ("regional_emu_15kv", "T01", "auxiliary_converter", |p| 0.01 + 0.02 * p + 0.02 * p * p),
        ("regional_emu_15kv_etransformer", "T02", "e_transformer", |p| 0.004 + 0.015 * p + 0.01 * p * p),
    ];
    for (tn, topo, id, model) in cases {
        let ch = chain::compile(&train(tn), &topology(topo), Season::AutumnSpring).unwrap();
        let b = ch.nodes[ch.node_index(id).unwrap()].block().unwrap();
        for load in [0.0, 0.01, 0.02] {
            let p = load * b.p_max * b.n;
            let loss = b.eval(p, 0.0) - p;
            let want = model(load) * b.p_max * b.n;
            assert!((loss - want).abs() <= 1e-3 * want, "{tn} {id} at {load}: loses {loss} W, the model says {want} W");
        }
    }
}
