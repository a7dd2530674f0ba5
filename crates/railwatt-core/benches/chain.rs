//! Throughput of the T01 chain: one chain step (`Chain::solve`) and the whole simulation loop
//! (vehicle, chain, result columns, summary), on the default train and the example profile.
//! Criterion prints the figures as elements (steps) per second.

mod common;

use common::{example_profile, lib};
use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use railwatt_core::spec::{SimulationOptions, TopologySpec, TrainSpec};
use railwatt_core::{simulate, Model, Trajectory};

fn train_spec() -> TrainSpec {
    railwatt_core::spec::from_json("train", &lib("trains/regional_emu_15kv.yaml")).unwrap()
}

fn setup() -> (Model, Trajectory) {
    let train = train_spec();
    let topo: TopologySpec = railwatt_core::spec::from_json("topology", &lib("topologies/T01.yaml")).unwrap();
    let prof = example_profile();
    let opts = SimulationOptions::default();
    let model = Model::compile(&train, &topo, &opts).unwrap();
    let traj = Trajectory::from_spec(&prof, opts.smoothing).unwrap();
    (model, traj)
}

fn bench(c: &mut Criterion) {
    let (model, traj) = setup();
    let res = simulate(&model, &traj).unwrap();
    let p_ed: Vec<f64> = res.columns.get("power_electrodynamic_kw").unwrap().iter().map(|p| p * 1e3).collect();
    let w_pu: Vec<f64> = res.columns.get("speed_kmh").unwrap().iter().map(|v| v / 3.6 * model.chain.speed_pu_per_mps).collect();
    let dt: Vec<f64> = res.columns.get("duration_s").unwrap().to_vec();
    let n = p_ed.len();

    let mut g = c.benchmark_group("t01");
    g.throughput(Throughput::Elements(n as u64));
    g.bench_function("chain_steps", |b| {
        let mut st = model.chain.new_state();
        b.iter(|| {
            let mut acc = 0.0;
            for i in 0..n {
                model.chain.solve(&mut st, black_box(p_ed[i]), w_pu[i], false, dt[i]);
                acc += st.p_out[model.chain.pantograph];
            }
            black_box(acc)
        })
    });
    g.bench_function("simulate_steps", |b| b.iter(|| black_box(simulate(&model, &traj).unwrap().summary.energy_pantograph_net_kwh)));
    // the same chain with partial switch-off and with optimal load distribution
    for (name, off, opt) in [("chain_steps_switch_off", true, false), ("chain_steps_load_distribution", true, true)] {
        let mut m = model.clone();
        railwatt_core::chain::configure_traction(&mut m.chain, &train_spec(), off, opt).unwrap();
        g.bench_function(name, |b| {
            let mut st = m.chain.new_state();
            b.iter(|| {
                let mut acc = 0.0;
                for i in 0..n {
                    m.chain.solve(&mut st, black_box(p_ed[i]), w_pu[i], false, dt[i]);
                    acc += st.p_out[m.chain.pantograph];
                }
                black_box(acc)
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
