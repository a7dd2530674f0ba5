//! Cost of one sweep variant in the core, by stage (parse, compile, trajectory, simulate), and of a
//! batch of 200 simulation-only variants on one thread (the transformer's idle losses varied).

mod common;

use common::{example_profile, lib};
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use railwatt_core::spec::{SimulationOptions, TopologySpec, TrainSpec};
use railwatt_core::{simulate_recorded, Model, Trajectory};

fn bench(c: &mut Criterion) {
    let train_json = lib("trains/regional_emu_15kv.yaml");
    let topo_json = lib("topologies/T01.yaml");
    let prof = example_profile();
    let opts = SimulationOptions::default();
    let train: TrainSpec = railwatt_core::spec::from_json("train", &train_json).unwrap();
    let topo: TopologySpec = railwatt_core::spec::from_json("topology", &topo_json).unwrap();
    let model = Model::compile(&train, &topo, &opts).unwrap();
    let traj = Trajectory::from_spec(&prof, opts.smoothing).unwrap();
    let mut g = c.benchmark_group("variant");
    g.bench_function("parse_train", |b| b.iter(|| black_box(railwatt_core::spec::from_json::<TrainSpec>("train", &train_json).unwrap())));
    g.bench_function("compile", |b| b.iter(|| black_box(Model::compile(&train, &topo, &opts).unwrap())));
    g.bench_function("trajectory", |b| b.iter(|| black_box(Trajectory::from_spec(&prof, opts.smoothing).unwrap())));
    g.bench_function("simulate_summary", |b| b.iter(|| black_box(simulate_recorded(&model, &traj, false).unwrap().summary.wh_per_km)));
    let b = railwatt_core::batch::Batch {
        texts: vec![train_json.clone(), topo_json.clone(), "{}".into()],
        profiles: vec![prof.clone()],
        variants: (0..200)
            .map(|i| railwatt_core::batch::Variant {
                train: 0,
                topology: Some(1),
                profile: Some(0),
                overrides: vec![railwatt_core::Override {
                    path: "train.components.transformer.p_idle_kw".into(),
                    value: (1.0 + 2.0 * i as f64).into(),
                    origin: String::new(),
                }],
                ..Default::default()
            })
            .collect(),
        indicators: vec!["energy_pantograph_net_kwh".into(), "wh_per_km".into()],
        ..Default::default()
    };
    g.sample_size(10);
    g.bench_function("batch_200_one_thread", |bch| bch.iter(|| black_box(railwatt_core::batch::run(&b, 1).len())));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
