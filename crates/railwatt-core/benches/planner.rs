//! Planning time of Regional 140 with the default train in each mode (release build).

mod common;

use common::lib;
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use railwatt_core::planner::{plan, Mode, PlanOptions};
use railwatt_core::spec::track::TrackSpec;
use railwatt_core::spec::TrainSpec;
use railwatt_core::vehicle::Vehicle;

fn regional_140() -> TrackSpec {
    common::track("regional_140")
}

fn bench(c: &mut Criterion) {
    let train: TrainSpec = railwatt_core::spec::from_json("train", &lib("trains/regional_emu_15kv.yaml")).unwrap();
    let veh = Vehicle::from_spec(&train.vehicle);
    let track = regional_140();
    let mut g = c.benchmark_group("plan_regional_140");
    for mode in [Mode::AllOut, Mode::ReducedSpeed, Mode::Coasting, Mode::EnergyOptimal] {
        let opts = PlanOptions { mode, ..Default::default() };
        g.bench_function(mode.name(), |b| b.iter(|| black_box(plan(&veh, &track, &opts).unwrap().duration_s)));
    }
    g.finish();
    // energy-optimal per section: Regional 140's 14 sections (2-10 km), and the long sections of
    // the high-speed line (30-70 km) with its train
    let ms = ms_per_run(|| plan(&veh, &track, &PlanOptions { mode: Mode::EnergyOptimal, ..Default::default() }).unwrap());
    println!("energy-optimal, Regional 140: {ms:.1} ms per run, {:.1} ms per section (14 sections, 70 km)", ms / 14.0);
    let hs: TrainSpec = railwatt_core::spec::from_json("train", &lib("trains/high_speed_25kv.yaml")).unwrap();
    let hv = Vehicle::from_spec(&hs.vehicle);
    let hk = common::track("high_speed_line");
    let ms = ms_per_run(|| plan(&hv, &hk, &PlanOptions { mode: Mode::EnergyOptimal, ..Default::default() }).unwrap());
    println!("energy-optimal, high-speed line: {ms:.1} ms per run, {:.1} ms per section (3 sections, 150 km)", ms / 3.0);
}

/// Mean wall time of `f` over about 3 s of runs, ms.
fn ms_per_run<T>(mut f: impl FnMut() -> T) -> f64 {
    let t0 = std::time::Instant::now();
    let mut runs = 0;
    while t0.elapsed().as_secs_f64() < 3.0 {
        black_box(f());
        runs += 1;
    }
    t0.elapsed().as_secs_f64() * 1e3 / runs as f64
}

criterion_group!(benches, bench);
criterion_main!(benches);
