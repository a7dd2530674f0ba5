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
pub mod network;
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
pub use simulate::{simulate, simulate_profile, simulate_profile_recorded, simulate_recorded, Model, Runner};
pub use spec::case::{Case, CaseSpec, Override, Task};

/// Runs a case: plans its track and simulates the plan, or simulates the given `profile` when the
/// case has no track. Returns the plan (when planned) and the results, or every problem found in
/// any of the case's documents.
pub fn run_case(case: &CaseSpec, profile: Option<&spec::ProfileSpec>) -> Result<(Option<planner::Plan>, Results)> {
    run_resolved(&spec::case::resolve(case.docs(), case.task())?, profile, true)
}

/// Runs a resolved case (see [`run_case`]); with `record == false` the results have the summary
/// only, no time series (what a long profile needs when only its totals are wanted).
pub fn run_resolved(case: &Case, profile: Option<&spec::ProfileSpec>, record: bool) -> Result<(Option<planner::Plan>, Results)> {
    run_checked(case, profile, record).map_err(|e| case.named(e))
}

fn run_checked(case: &Case, profile: Option<&spec::ProfileSpec>, record: bool) -> Result<(Option<planner::Plan>, Results)> {
    let topology = chosen_topology(case)?;
    let (model, line) = (Model::compile(&case.train, topology, &case.options), case.track.as_ref().map(planner::compile_track));
    let model = match (model, line) {
        (Err(a), Some(Err(b))) => return Err(Error::Spec([a.issues(), b.issues()].concat())),
        (Err(a), _) | (Ok(_), Some(Err(a))) => return Err(a),
        (Ok(m), _) => m,
    };
    let (plan, mut results) = match (&case.track, profile) {
        (Some(track), _) => {
            let plan = plan_specs(&case.train, track, &case.plan_options, Some((topology, &case.options)))?;
            let results = simulate_profile_recorded(&model, &plan.to_profile(), &case.options, record)?;
            (Some(plan), results)
        }
        (None, Some(profile)) => (None, simulate_profile_recorded(&model, profile, &case.options, record)?),
        (None, None) => return Err(Error::spec("case", "", "give a track to plan or a profile to simulate")),
    };
    results.summary.warnings.splice(0..0, case.warnings.iter().cloned());
    Ok((plan, results))
}

fn chosen_topology(case: &Case) -> Result<&spec::TopologySpec> {
    case.topology.as_ref().ok_or_else(|| Error::spec("case", "topology", "no topology was chosen"))
}

/// Plans a case's track (through the chain for the energy-optimal mode's pantograph objective).
pub fn plan_case(case: &CaseSpec) -> Result<(planner::Plan, Vec<String>)> {
    let case = spec::case::resolve(case.docs(), Task::Plan)?;
    let track = case.track.as_ref().ok_or_else(|| Error::spec("case", "track", "planning needs a track"))?;
    let chain = case.topology.as_ref().map(|t| (t, &case.options));
    let plan = plan_specs(&case.train, track, &case.plan_options, chain).map_err(|e| case.named(e))?;
    Ok((plan, case.warnings))
}

/// Every problem of a case without running it: its documents, the chain its train and topology
/// make, its track and its profile.
pub fn validate_case(case: &CaseSpec, profile: Option<&spec::ProfileSpec>) -> Vec<SpecIssue> {
    let resolved = match spec::case::resolve(case.docs(), case.task()) {
        Ok(c) => c,
        Err(e) => return e.issues().to_vec(),
    };
    let mut issues = Vec::new();
    if resolved.track.is_some() {
        let mut is = error::Issues::new("plan_options");
        resolved.plan_options.validate(&mut is);
        issues.extend(is.list);
    }
    if let Ok(topology) = chosen_topology(&resolved) {
        if let Err(e) = Model::compile(&resolved.train, topology, &resolved.options) {
            issues.extend(e.issues().iter().cloned());
        }
    }
    if let Some(Err(e)) = resolved.track.as_ref().map(planner::compile_track) {
        issues.extend(e.issues().iter().cloned());
    }
    if let Some(p) = profile {
        let mut is = error::Issues::new("profile");
        p.validate(&mut is);
        issues.extend(is.list);
    }
    resolved.named(Error::Spec(issues)).issues().to_vec()
}

/// Simulates JSON documents (a case of a train, a topology, a profile and options).
pub fn simulate_json(train: &str, topology: &str, profile: &str, options: &str) -> Result<Results> {
    let mut issues = Vec::new();
    let mut value = |doc: &str, text: &str| match serde_json::from_str::<serde_json::Value>(text) {
        Ok(v) => v,
        Err(e) => {
            issues.push(SpecIssue::new(doc, "", format!("not valid JSON: {e}")));
            serde_json::Value::Null
        }
    };
    let case =
        CaseSpec { train: value("train", train), topology: Some(value("topology", topology)), options: Some(value("options", options)), ..Default::default() };
    let profile = spec::from_json::<spec::ProfileSpec>("profile", profile).map_err(|e| issues.extend(e.issues().to_vec())).ok();
    match (issues.is_empty(), profile) {
        (true, Some(p)) => run_case(&case, Some(&p)).map(|(_, r)| r),
        _ => {
            if let Err(e) = spec::case::resolve(case.docs(), Task::Simulate) {
                issues.extend(e.issues().iter().cloned());
            }
            Err(Error::Spec(issues))
        }
    }
}

/// Plans a track and simulates the planned trajectory, from JSON documents.
pub fn plan_and_simulate_documents(train: &str, topology: &str, track: &str, plan_options: &str, options: &str) -> Result<(planner::Plan, Results)> {
    let value = |doc: &str, text: &str| serde_json::from_str::<serde_json::Value>(text).map_err(|e| Error::spec(doc, "", format!("not valid JSON: {e}")));
    let case = CaseSpec {
        train: value("train", train)?,
        topology: Some(value("topology", topology)?),
        track: Some(value("track", track)?),
        options: Some(value("options", options)?),
        plan_options: Some(value("plan_options", plan_options)?),
        ..Default::default()
    };
    let (plan, results) = run_case(&case, None)?;
    plan.map(|p| (p, results)).ok_or_else(|| Error::spec("case", "track", "the case was not planned"))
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
    let storage = chain.map_or(spec::StorageChoice::Auto, |(_, so)| so.storage).carried_by(t);
    let map = match chain {
        Some((g, so)) if planned_through_chain(o) => {
            let bare = spec::SimulationOptions { storage: spec::StorageChoice::None, ..so.clone() };
            Some(planner::optimal::PantographMap::new(&Model::compile(t, g, &bare)?, storage)?)
        }
        _ => None,
    };
    // off the wire: what the storage serves from its start state, at half the top speed
    let off_wire_w = match (storage, chain) {
        (false, _) => Some(0.0),
        (true, Some((g, so))) if o.max_power_unelectrified_kw.is_none() && k.rows.iter().any(|r| !r.is_electrified()) => {
            Some(Model::compile(t, g, so)?.chain.off_wire_power(0.5, 1.0))
        }
        (true, _) => None,
    };
    planner::plan_with(&vehicle::Vehicle::from_spec(&t.vehicle), k, o, map.as_ref(), off_wire_w)
}

/// Checks one document without running anything and returns every problem found: `kind` is
/// `train`, `topology` (checked with `train` for its block data), `track`, `profile` or `options`.
pub fn validate_document(kind: &str, json: &str, train: Option<&str>) -> Vec<SpecIssue> {
    let value: serde_json::Value = match serde_json::from_str(json) {
        Ok(v) => v,
        Err(e) => return vec![SpecIssue::new(kind, "", format!("not valid JSON: {e}"))],
    };
    match kind {
        "train" => checked::<spec::TrainSpec>("train", &value, |t, is| t.validate(is)),
        "topology" => {
            let g = spec::parse_all::<spec::TopologySpec>("topology", &value);
            let (Some(g), true) = (g.value, g.issues.is_empty()) else { return g.issues };
            let t =
                train.map(|t| serde_json::from_str::<serde_json::Value>(t).map_err(|e| e.to_string()).map(|v| spec::parse_all::<spec::TrainSpec>("train", &v)));
            match t {
                Some(Ok(spec::Parsed { value: Some(t), issues, .. })) if issues.is_empty() => {
                    chain::compile(&t, &g, spec::Season::default()).err().map(|e| e.issues().to_vec()).unwrap_or_default()
                }
                Some(Ok(p)) => p.issues,
                Some(Err(e)) => vec![SpecIssue::new("train", "", format!("not valid JSON: {e}"))],
                None => vec![SpecIssue::new("topology", "", "a topology is checked with a train for its block data")],
            }
        }
        "track" => checked::<spec::track::TrackSpec>("track", &value, |k, is| k.validate(is)),
        "profile" => checked::<spec::ProfileSpec>("profile", &value, |p, is| p.validate(is)),
        "options" => checked::<spec::SimulationOptions>("options", &value, |o, is| o.validate(is)),
        "plan_options" => checked::<planner::PlanOptions>("plan_options", &value, |o, is| o.validate(is)),
        other => vec![SpecIssue::new("", "", format!("unknown document kind '{other}'"))],
    }
}

/// Every structural problem of a document, and the problems of the values that were given.
fn checked<T: serde::de::DeserializeOwned>(kind: &str, value: &serde_json::Value, check: impl Fn(&T, &mut error::Issues)) -> Vec<SpecIssue> {
    let p = spec::parse_all::<T>(kind, value);
    let values = p.value_issues(kind, check);
    p.issues.into_iter().chain(values).collect()
}
