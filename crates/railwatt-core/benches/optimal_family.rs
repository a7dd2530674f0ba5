//! Energy-optimal planning over a family of sections (release build): 200 seeded random sections
//! (2-70 km, gradients to +-35 per mille, speed limits 40-300 km/h, neutral sections, margins
//! 3-40 %) at the wheel, every fourth of them also with the pantograph objective, a pathological
//! climb and the library lines (these for both objectives). Prints, per objective and length
//! class, the median and worst planning time, the miss of the scheduled time and the energy gap
//! between the planner's grid and its halving, and between its speed states and states placed
//! elsewhere at nearly the same resolution (the DP's own noise); on some short sections also the
//! gap to the tests' plain reference DP.
//!
//! `cargo bench --bench optimal_family` runs it all; under `cargo test` it plans three sections.
//! Environment: `FAMILY_ONLY=i` plans random section `i` alone, `FAMILY_NO_REFERENCE=1` skips the
//! reference DP (minutes on the high-speed sections), `FAMILY_VERBOSE=1` names the sections the
//! trains cannot run.

mod common;

use common::{energy_price_w, lib, pantograph_energy, pantograph_map, pathological_climb, reference_dp};
use railwatt_core::planner::optimal::{Objective, PantographMap, StepCost};
use railwatt_core::planner::{plan, plan_with, Mode, Plan, PlanOptions};
use railwatt_core::spec::track::{TrackRow, TrackSpec};
use railwatt_core::spec::TrainSpec;
use railwatt_core::vehicle::Vehicle;
use std::time::Instant;

/// A small seeded generator (splitmix64).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}

fn row(stop: Option<&str>, km: f64, limit: f64, height: f64, neutral: bool) -> TrackRow {
    TrackRow { stop: stop.map(str::to_string), distance_km: km, speed_limit_kmh: limit, height_m: Some(height), neutral_section: neutral, ..Default::default() }
}

/// A random section of `km` kilometres: gradient stretches of 0.3-4 km up to `grade` per mille,
/// speed limits of 40-300 km/h over 1-15 km, a 300 m neutral section now and then.
fn random_section(rng: &mut Rng, km: f64, grade: f64) -> TrackSpec {
    let mut rows = vec![row(Some("A"), 0.0, 0.0, 0.0, false)];
    let (mut s, mut h) = (0.0, 0.0);
    let mut limit = rng.range(40.0, 300.0).round();
    let mut limit_until = rng.range(1.0, 15.0);
    while s < km - 0.3 {
        let len = rng.range(0.3, 4.0).min(km - s);
        let g = rng.range(-grade, grade);
        if s >= limit_until {
            limit = rng.range(40.0, 300.0).round();
            limit_until = s + rng.range(1.0, 15.0);
        }
        let neutral = s > 0.5 && rng.next() < 0.1;
        rows.last_mut().expect("a row").speed_limit_kmh = limit;
        if neutral {
            rows.push(row(None, s + 0.3f64.min(len / 2.0), limit, h + g * 0.3f64.min(len / 2.0), false));
            let i = rows.len() - 2;
            rows[i].neutral_section = true;
        }
        s += len;
        h += g * len;
        rows.push(row(None, s, limit, h, false));
    }
    let last = rows.last_mut().expect("a row");
    last.stop = Some("B".into());
    last.distance_km = km.max(s);
    TrackSpec { name: format!("random {km:.1} km"), source: String::new(), rows }
}

fn vehicle(name: &str) -> Vehicle {
    let t: TrainSpec = railwatt_core::spec::from_json("train", &lib(&format!("trains/{name}.yaml"))).expect("train");
    Vehicle::from_spec(&t.vehicle)
}

/// The track with its last stop given the running time `t`.
fn timed(k: &TrackSpec, t: f64) -> TrackSpec {
    let mut k = k.clone();
    k.rows.last_mut().expect("a row").travel_time_s = Some(t);
    k
}

struct Measured {
    class: usize,
    /// The section's traction energy is less than a twentieth of its all-out energy (a descent):
    /// its gaps are given in kWh, not relative to a near-zero energy.
    low_energy: bool,
    ms: f64,
    miss_s: f64,
    halving: Option<f64>,
    /// The gap to the plan whose speed states lie elsewhere ([`SHIFTED_STEP`]).
    shifted: Option<f64>,
    reference: Option<f64>,
}

/// The speed step of the plan that measures the DP's own noise, as a multiple of the planner's:
/// 1 % longer, its states fall elsewhere between the band's edges (they drift against the
/// planner's by a whole step every 5 m/s, so every offset occurs) at nearly the same resolution.
/// The band's edges stay where they are. The gap between the two plans is then the
/// noise of where the states lie, not of how fine they are: the halving's gap means as much as
/// this one is small (at most 0.006 % over the family when it was added).
const SHIFTED_STEP: f64 = 1.01;

impl Measured {
    /// `, name gap` where there is a gap, else nothing.
    fn part(&self, name: &str, x: Option<f64>) -> String {
        x.map_or(String::new(), |x| format!(", {name} {}", self.gap(x)))
    }

    /// The gap, or `-` where there is none.
    fn shown(&self, x: Option<f64>) -> String {
        x.map_or("-".into(), |x| self.gap(x))
    }

    fn gap(&self, x: f64) -> String {
        if self.low_energy {
            format!("{x:+.5} kWh")
        } else {
            format!("{:+.4} %", 100.0 * x)
        }
    }
}

const CLASSES: [(f64, &str); 4] = [(5.0, "2-5 km"), (15.0, "5-15 km"), (35.0, "15-35 km"), (f64::INFINITY, "35-70 km")];

/// What a plan is measured by: the wheel traction energy, or with the train's chain the
/// pantograph objective's (above the standstill draw), J.
fn energy(veh: &Vehicle, chain: Option<&PantographMap>, p: &Plan) -> f64 {
    chain.map_or(p.energy_wheel_traction_j, |m| pantograph_energy(veh, m, p))
}

/// Energy of plan `p` moved to running time `t` with its time price, J.
fn at_time(veh: &Vehicle, chain: Option<&PantographMap>, p: &Plan, t: f64) -> f64 {
    let s = &p.sections[0];
    energy(veh, chain, p) + energy_price_w(chain, s.time_price_kw.unwrap_or(0.0)) * (s.achieved_s - t)
}

/// Plans one section for `1 + margin` times its all-out time, at the wheel or, with the train's
/// `chain`, with the pantograph objective; `None` where the train cannot run it.
fn measure(veh: &Vehicle, k0: &TrackSpec, margin: f64, halve: bool, reference: bool, chain: Option<&PantographMap>) -> Option<Measured> {
    let a = match plan(veh, &timed(k0, 1e5), &PlanOptions { mode: Mode::AllOut, ..Default::default() }) {
        Ok(a) => a,
        Err(e) if std::env::var_os("FAMILY_VERBOSE").is_some() => {
            eprintln!("{}: {e}", k0.name);
            return None;
        }
        Err(_) => return None,
    };
    let km = a.distance_m / 1e3;
    let target = (a.sections[0].achieved_s * (1.0 + margin)).round();
    let k = timed(k0, target);
    let objective = if chain.is_some() { Objective::Pantograph } else { Objective::Wheel };
    let opts = PlanOptions { mode: Mode::EnergyOptimal, objective, ..Default::default() };
    let t0 = Instant::now();
    let p = plan_with(veh, &k, &opts, chain, None).unwrap_or_else(|e| panic!("{}: {e}", k.name));
    let ms = t0.elapsed().as_secs_f64() * 1e3;
    let s = &p.sections[0];
    let miss_s = (s.achieved_s - target).abs();
    let low_energy = energy(veh, chain, &p) < 0.05 * energy(veh, chain, &a);
    // the gap to another energy: relative, or in kWh for a low-energy section
    let gap = |e: f64, other: f64| if low_energy { (e - other) / 3.6e6 } else { e / other - 1.0 };
    // the gap to the plan with other options, at its running time
    let gap_to = |other: PlanOptions| {
        let q = plan_with(veh, &k, &other, chain, None).unwrap_or_else(|e| panic!("{}, {other:?}: {e}", k.name));
        gap(at_time(veh, chain, &p, q.sections[0].achieved_s), energy(veh, chain, &q))
    };
    let halving = halve.then(|| gap_to(PlanOptions { max_step_m: opts.max_step_m / 2.0, speed_step_mps: opts.speed_step_mps / 2.0, ..opts.clone() }));
    let shifted = halve.then(|| gap_to(PlanOptions { speed_step_mps: SHIFTED_STEP * opts.speed_step_mps, ..opts.clone() }));
    let reference = reference.then(|| {
        let (tr, er) = match chain {
            None => reference_dp::reference(veh, &k, 0.05, 24, 5.0),
            // on the pulsed costs, as the tests
            Some(m) => reference_dp::reference_with(veh, &k, 0.05, reference_dp::PULSED_CONTROLS, 5.0, reference_dp::pulsed(veh, StepCost::Pantograph(m))),
        };
        gap(at_time(veh, chain, &p, tr), er)
    });
    let class = CLASSES.iter().position(|c| km <= c.0).unwrap_or(CLASSES.len() - 1);
    Some(Measured { class, low_energy, ms, miss_s, halving, shifted, reference })
}

fn median(mut x: Vec<f64>) -> f64 {
    x.sort_by(f64::total_cmp);
    if x.is_empty() {
        f64::NAN
    } else {
        x[x.len() / 2]
    }
}

fn worst(x: &[f64]) -> f64 {
    x.iter().copied().fold(f64::NAN, |a, b| if a.is_nan() || b.abs() > a.abs() { b } else { a })
}

/// One planned section, on standard error.
fn report(i: usize, train: &str, km: f64, margin: f64, objective: &str, m: &Measured) {
    eprintln!(
        "{i:3}: {train} {km:.1} km, margin {:.0} %, {objective}: {:.1} ms, miss {:.3} s{}{}{}",
        100.0 * margin,
        m.ms,
        m.miss_s,
        m.part("halving", m.halving),
        m.part("shifted states", m.shifted),
        m.part("reference", m.reference)
    );
}

/// The family's figures per length class.
fn table(title: &str, out: &[Measured]) {
    println!("{title}:");
    println!(
        "| class | sections | median ms | worst ms | worst time miss s | grid vs halving, % | reference, % | low-energy: halving, kWh | low-energy: reference, kWh | shifted states, % | low-energy: shifted, kWh |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    for (c, (_, name)) in CLASSES.iter().enumerate() {
        let m: Vec<&Measured> = out.iter().filter(|m| m.class == c).collect();
        let ms: Vec<f64> = m.iter().map(|m| m.ms).collect();
        let miss: Vec<f64> = m.iter().map(|m| m.miss_s).collect();
        let pick = |low: bool, f: fn(&Measured) -> Option<f64>, scale: f64| -> Vec<f64> {
            m.iter().filter(|m| m.low_energy == low).filter_map(|m| f(m)).map(|x| scale * x).collect()
        };
        let opt = |x: &[f64], digits: usize| if x.is_empty() { "-".to_string() } else { format!("{:+.*} ({})", digits, worst(x), x.len()) };
        println!(
            "| {name} | {} | {:.1} | {:.1} | {:.3} | {} | {} | {} | {} | {} | {} |",
            m.len(),
            median(ms.clone()),
            worst(&ms),
            worst(&miss),
            opt(&pick(false, |m| m.halving, 100.0), 3),
            opt(&pick(false, |m| m.reference, 100.0), 3),
            opt(&pick(true, |m| m.halving, 1.0), 5),
            opt(&pick(true, |m| m.reference, 1.0), 5),
            opt(&pick(false, |m| m.shifted, 100.0), 3),
            opt(&pick(true, |m| m.shifted, 1.0), 5)
        );
    }
}

fn main() {
    let full = std::env::args().any(|a| a == "--bench");
    let n = if full { 200 } else { 3 };
    let trains = ["regional_emu_15kv", "intercity_1500v", "high_speed_25kv", "freight_traxx_15kv"];
    let vehicles: Vec<Vehicle> = trains.iter().map(|t| vehicle(t)).collect();
    // the trains' chains, for the pantograph objective (their tables built once, not timed)
    let chains: Vec<PantographMap> = trains.iter().map(|t| pantograph_map(&common::train(t))).collect();
    let mut rng = Rng(19);
    let (mut wheel, mut pantograph): (Vec<Measured>, Vec<Measured>) = (Vec::new(), Vec::new());
    let mut skipped = 0;
    // FAMILY_ONLY=i plans section i alone (for a closer look)
    let only: Option<usize> = std::env::var("FAMILY_ONLY").ok().and_then(|x| x.parse().ok());
    let with_reference = full && std::env::var_os("FAMILY_NO_REFERENCE").is_none();
    let (mut references, mut pantograph_references) = (0, 0);
    let t_all = Instant::now();
    for i in 0..n {
        let km = (2f64.ln() + rng.next() * (70f64 / 2.0).ln()).exp();
        let which = (rng.next() * trains.len() as f64) as usize % trains.len();
        let margin = rng.range(0.03, 0.40);
        let seed = rng.0;
        if only.is_some_and(|o| o != i) {
            continue;
        }
        // the reference DP is slow: on ten of the short sections
        let reference = with_reference && km <= 4.0 && references < 10;
        references += reference as usize;
        // gradients the train cannot climb are halved until it can
        let mut grade = 35.0;
        let mut got = None;
        while grade > 1.0 && got.is_none() {
            let mut r = Rng(seed);
            let k = random_section(&mut r, km, grade);
            got = measure(&vehicles[which], &k, margin, i % 5 == 0, reference, None).map(|m| (m, k));
            grade *= 0.5;
        }
        let Some((m, k)) = got else {
            skipped += 1;
            continue;
        };
        report(i, trains[which], km, margin, "wheel", &m);
        wheel.push(m);
        // the pantograph objective on every fourth section, its reference (slower still, with the
        // chain's levels) on four of the short ones
        if i % 4 == 0 {
            let reference = with_reference && km <= 4.0 && pantograph_references < 4;
            pantograph_references += reference as usize;
            let m = measure(&vehicles[which], &k, margin, i % 20 == 0, reference, Some(&chains[which])).expect("the section runs as at the wheel");
            report(i, trains[which], km, margin, "pantograph", &m);
            pantograph.push(m);
        }
    }
    println!("energy-optimal family: {} random sections planned ({skipped} skipped) in {:.1} s", wheel.len(), t_all.elapsed().as_secs_f64());
    println!("Gaps at equal running time, worst (sections compared); low-energy sections (less than 5 % of their all-out energy) in kWh.");
    table("wheel objective, every section", &wheel);
    table("pantograph objective, every fourth section (energy above the standstill draw through the chain)", &pantograph);
    // the pathological climb (about 1.2 times its all-out time) and the library lines
    let (pv, pk) = pathological_climb();
    // its halving and reference only where it plans fast (else they would take many minutes)
    let quick = measure(&pv, &pk, 0.20, false, false, None).is_some_and(|m| m.ms < 2000.0);
    if let Some(m) = measure(&pv, &pk, 0.20, quick, quick && with_reference, None) {
        println!(
            "pathological climb: {:.1} ms, time miss {:.3} s, grid vs halving {}, shifted states {}, reference {}",
            m.ms,
            m.miss_s,
            m.shown(m.halving),
            m.shown(m.shifted),
            m.shown(m.reference)
        );
    }
    if !full {
        return;
    }
    for (tn, kn, sections) in [("regional_emu_15kv", "regional_140", 14.0), ("high_speed_25kv", "high_speed_line", 3.0), ("metro_750v", "yizhuang_metro", 13.0)]
    {
        let veh = vehicle(tn);
        let k = common::track(kn);
        // the pantograph objective through the train's chain (its table built once, not timed)
        let map = pantograph_map(&common::train(tn));
        for objective in [Objective::Wheel, Objective::Pantograph] {
            let opts = PlanOptions { mode: Mode::EnergyOptimal, objective, ..Default::default() };
            let t0 = Instant::now();
            let p = plan_with(&veh, &k, &opts, Some(&map), None).expect("library line plans");
            let ms = t0.elapsed().as_secs_f64() * 1e3;
            let miss = p.sections.iter().filter(|s| s.mode == "energy-optimal").map(|s| (s.achieved_s - s.scheduled_s).abs()).fold(0.0, f64::max);
            println!(
                "{kn} ({tn}), {} objective: {ms:.1} ms, {:.1} ms per section, {:.2} ms per km, worst time miss {miss:.3} s",
                objective.name(),
                ms / sections,
                ms / (p.distance_m / 1e3)
            );
        }
    }
}
