//! railwatt-core: the physics of railwatt, free of I/O.
//!
//! `spec` (file-shaped input, validated) -> `Model::compile` -> `simulate` -> `Results`; `batch` runs
//! the variants of a parameter study.

pub mod batch;
pub mod chain;
pub mod component;
pub mod control;
pub mod error;
pub mod map;
pub mod numeric;
pub mod planner;
pub mod profile;
pub mod results;
pub mod simulate;
pub mod spec;
pub mod storage;
pub mod vehicle;

pub use error::{Error, Result, SpecIssue};
pub use profile::Trajectory;
pub use results::{Columns, Results, Summary};
pub use simulate::{simulate, simulate_profile, simulate_recorded, Model};

/// Simulates from JSON documents: the entry point of the bindings. Returns the results or the
/// problems found, each naming its document and field.
pub fn simulate_json(train: &str, topology: &str, profile: &str, options: &str) -> Result<Results> {
    match spec::from_json::<spec::ProfileSpec>("profile", profile) {
        Ok(p) => simulate_documents(train, topology, &p, options),
        Err(e) => {
            // report the other documents' problems too
            let mut issues = e.issues().to_vec();
            if let Err(e2) = simulate_documents(train, topology, &spec::ProfileSpec::default(), options) {
                issues.extend(e2.issues().iter().filter(|i| i.doc != "profile").cloned());
            }
            Err(Error::Spec(issues))
        }
    }
}

/// As [`simulate_json`], with the profile already in columns.
pub fn simulate_documents(train: &str, topology: &str, profile: &spec::ProfileSpec, options: &str) -> Result<Results> {
    let mut issues = Vec::new();
    let t = spec::from_json::<spec::TrainSpec>("train", train).map_err(|e| issues.extend(e.issues().to_vec())).ok();
    let g = spec::from_json::<spec::TopologySpec>("topology", topology).map_err(|e| issues.extend(e.issues().to_vec())).ok();
    let o = spec::from_json::<spec::SimulationOptions>("options", options).map_err(|e| issues.extend(e.issues().to_vec())).ok();
    match (t, g, o) {
        (Some(t), Some(g), Some(o)) => {
            let model = Model::compile(&t, &g, &o)?;
            simulate_profile(&model, profile, &o)
        }
        _ => Err(Error::Spec(issues)),
    }
}

/// Plans a track with a train, from JSON documents (`options`: [`planner::PlanOptions`]).
/// `chain`: the topology and simulation options, which the energy-optimal mode's pantograph
/// objective plans through.
pub fn plan_documents(train: &str, track: &str, options: &str, chain: Option<(&str, &str)>) -> Result<planner::Plan> {
    let mut issues = Vec::new();
    let t = spec::from_json::<spec::TrainSpec>("train", train).map_err(|e| issues.extend(e.issues().to_vec())).ok();
    let k = spec::from_json::<spec::track::TrackSpec>("track", track).map_err(|e| issues.extend(e.issues().to_vec())).ok();
    let o = spec::from_json::<planner::PlanOptions>("options", options).map_err(|e| issues.extend(e.issues().to_vec())).ok();
    let (Some(t), Some(k), Some(o)) = (t, k, o) else {
        return Err(Error::Spec(issues));
    };
    let chain = match chain {
        Some((topology, sim)) if planned_through_chain(&o) => {
            Some((spec::from_json::<spec::TopologySpec>("topology", topology)?, spec::from_json::<spec::SimulationOptions>("options", sim)?))
        }
        _ => None,
    };
    plan_specs(&t, &k, &o, chain.as_ref().map(|(g, so)| (g, so)))
}

/// Whether a plan with these options goes through the traction chain (the energy-optimal mode's
/// pantograph objective), so that the topology and simulation options are planner inputs too.
pub fn planned_through_chain(o: &planner::PlanOptions) -> bool {
    o.mode == planner::Mode::EnergyOptimal && o.objective == planner::optimal::Objective::Pantograph
}

/// As [`plan_documents`], from parsed documents.
pub fn plan_specs(
    t: &spec::TrainSpec,
    k: &spec::track::TrackSpec,
    o: &planner::PlanOptions,
    chain: Option<(&spec::TopologySpec, &spec::SimulationOptions)>,
) -> Result<planner::Plan> {
    let mut is = error::Issues::new("train");
    t.vehicle.validate("vehicle", &mut is);
    if !is.is_empty() {
        return Err(Error::Spec(is.list));
    }
    let map = match chain {
        Some((g, so)) if planned_through_chain(o) => {
            let with_storage = !Model::compile(t, g, so)?.chain.storages.is_empty();
            let bare = spec::SimulationOptions { storage: spec::StorageChoice::None, ..so.clone() };
            Some(planner::optimal::PantographMap::new(&Model::compile(t, g, &bare)?, with_storage)?)
        }
        _ => None,
    };
    planner::plan_with(&vehicle::Vehicle::from_spec(&t.vehicle), k, o, map.as_ref())
}

/// Plans a track and simulates the planned trajectory through the train's chain.
pub fn plan_and_simulate_documents(
    train: &str,
    topology: &str,
    track: &str,
    plan_options: &str,
    options: &str,
) -> Result<(planner::Plan, Results)> {
    let plan = plan_documents(train, track, plan_options, Some((topology, options)))?;
    let results = simulate_documents(train, topology, &plan.to_profile(), options)?;
    Ok((plan, results))
}

/// Checks one document without running anything and returns every problem found: `kind` is
/// `train`, `topology` (checked with `train` for its block data), `track`, `profile` or `options`.
pub fn validate_document(kind: &str, json: &str, train: Option<&str>) -> Vec<SpecIssue> {
    fn issues<T>(r: Result<T>) -> Vec<SpecIssue> {
        r.err().map(|e| e.issues().to_vec()).unwrap_or_default()
    }
    match kind {
        "train" => match spec::from_json::<spec::TrainSpec>("train", json) {
            Ok(t) => {
                let mut is = error::Issues::new("train");
                t.validate(&mut is);
                is.list
            }
            Err(e) => e.issues().to_vec(),
        },
        "topology" => {
            let g = match spec::from_json::<spec::TopologySpec>("topology", json) {
                Ok(g) => g,
                Err(e) => return e.issues().to_vec(),
            };
            match train.map(|t| spec::from_json::<spec::TrainSpec>("train", t)) {
                Some(Ok(t)) => issues(chain::compile(&t, &g, spec::Season::default())),
                Some(Err(e)) => e.issues().to_vec(),
                None => vec![SpecIssue::new("topology", "", "a topology is checked with a train for its block data")],
            }
        }
        "track" => match spec::from_json::<spec::track::TrackSpec>("track", json) {
            Ok(k) => issues(planner::compile_track(&k)),
            Err(e) => e.issues().to_vec(),
        },
        "profile" => match spec::from_json::<spec::ProfileSpec>("profile", json) {
            Ok(p) => {
                let mut is = error::Issues::new("profile");
                p.validate(&mut is);
                is.list
            }
            Err(e) => e.issues().to_vec(),
        },
        "options" => match spec::from_json::<spec::SimulationOptions>("options", json) {
            Ok(o) => {
                let mut is = error::Issues::new("options");
                o.validate(&mut is);
                is.list
            }
            Err(e) => e.issues().to_vec(),
        },
        other => vec![SpecIssue::new("", "", format!("unknown document kind '{other}'"))],
    }
}
