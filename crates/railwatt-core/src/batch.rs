//! Parameter studies: many variants of a few base documents, run across threads.
//!
//! A batch holds each distinct document once, as JSON text; a variant names its documents by index
//! and lists the fields its axes set. Each base is parsed once; a variant's documents are the
//! parsed base with its fields set. Planning is done once per distinct set of planner inputs and
//! shared, and each trajectory (a plan's or a profile's) is prepared once per smoothing. Every
//! variant is computed on its own, so the results do not depend on the number of threads.

use crate::error::{Error, Result};
use crate::planner::Plan;
use crate::spec::case::{self, CaseDocs, Override, Task};
use crate::spec::{self, ProfileSpec};
use crate::{simulate_recorded, Case, Model, Trajectory};
use rayon::prelude::*;
use serde_json::Value;
use std::collections::{BTreeMap, HashMap};

/// One variant: a case whose documents are texts of the batch, by index, with the overrides its
/// axes set. With a `track` it is planned first, else the batch's profile `profile` is simulated.
#[derive(Debug, Clone, Default)]
pub struct Variant {
    pub train: usize,
    pub topology: Option<usize>,
    pub train_topology: Option<usize>,
    pub track: Option<usize>,
    pub profile: Option<usize>,
    pub options: Option<usize>,
    pub plan_options: Option<usize>,
    pub overrides: Vec<Override>,
}

/// The variants of a study, with the documents and profiles they refer to, the summary
/// indicators to keep (any numeric field of [`crate::Summary`]) and where each text came from
/// (`sources`, by text index: a file, to name it in messages).
#[derive(Debug, Clone, Default)]
pub struct Batch {
    pub texts: Vec<String>,
    pub sources: Vec<String>,
    pub profiles: Vec<ProfileSpec>,
    pub variants: Vec<Variant>,
    pub indicators: Vec<String>,
}

/// What a variant gives: its indicators in the batch's order (NaN for a field that is not a number
/// in this run, e.g. a state of charge without storage) and, when planned, the plan's running time.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    pub indicators: Vec<f64>,
    pub plan_duration_s: Option<f64>,
}

/// Runs a batch on `threads` threads (0: all cores): an outcome, or the error that stopped it,
/// per variant.
pub fn run(batch: &Batch, threads: usize) -> Vec<Result<Outcome>> {
    let pool = match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
        Ok(p) => p,
        Err(e) => return batch.variants.iter().map(|_| Err(Error::Simulation(format!("no thread pool: {e}")))).collect(),
    };
    pool.install(|| run_in_pool(batch))
}

fn run_in_pool(batch: &Batch) -> Vec<Result<Outcome>> {
    let bases: Vec<std::result::Result<Value, String>> = batch.texts.par_iter().map(|t| serde_json::from_str(t).map_err(|e| e.to_string())).collect();
    let cases: Vec<Result<Case>> = batch.variants.par_iter().map(|v| resolve(batch, &bases, v)).collect();

    // a plan per distinct set of planner inputs, and a trajectory per distinct source (a plan or a
    // profile) and smoothing; each variant's trajectory by index
    let mut plan_index: HashMap<String, usize> = HashMap::new();
    let mut to_plan: Vec<&Case> = Vec::new();
    let mut sources: Vec<(Source, spec::Smoothing)> = Vec::new();
    let trajectory_of: Vec<Option<usize>> = batch
        .variants
        .iter()
        .zip(&cases)
        .map(|(v, c)| {
            let c = c.as_ref().ok()?;
            let source = match &c.track {
                Some(_) => {
                    let j = *plan_index.entry(plan_key(v, c)).or_insert_with(|| {
                        to_plan.push(c);
                        to_plan.len() - 1
                    });
                    Source::Plan(j)
                }
                None => Source::Profile(v.profile?),
            };
            let key = (source, c.options.smoothing);
            Some(sources.iter().position(|k| *k == key).unwrap_or_else(|| {
                sources.push(key);
                sources.len() - 1
            }))
        })
        .collect();
    let plans: Vec<Result<Plan>> = to_plan
        .par_iter()
        .map(|c| match (&c.track, &c.topology) {
            (Some(track), topology) => crate::plan_specs(&c.train, track, &c.plan_options, topology.as_ref().map(|t| (t, &c.options))).map_err(|e| c.named(e)),
            (None, _) => Err(Error::Simulation("a planned variant without a track".into())),
        })
        .collect();
    let trajectories: Vec<Result<(Trajectory, Option<f64>)>> = sources
        .par_iter()
        .map(|&(source, smoothing)| match source {
            Source::Plan(j) => {
                let plan = plans[j].as_ref().map_err(Clone::clone)?;
                Ok((Trajectory::from_spec(&plan.to_profile(), smoothing)?, Some(plan.summary().duration_s)))
            }
            Source::Profile(p) => match batch.profiles.get(p) {
                Some(profile) => Ok((Trajectory::from_spec(profile, smoothing)?, None)),
                None => Err(Error::Simulation(format!("the batch has no profile {p}"))),
            },
        })
        .collect();

    cases
        .par_iter()
        .zip(trajectory_of.par_iter())
        .map(|(c, t)| -> Result<Outcome> {
            let c = c.as_ref().map_err(Clone::clone)?;
            let Some(t) = t else {
                return Err(Error::spec("profile", "", "a variant needs a track or a profile"));
            };
            let (traj, plan_duration_s) = trajectories[*t].as_ref().map_err(Clone::clone)?;
            let topology = c.topology.as_ref().ok_or_else(|| Error::spec("case", "topology", "no topology was chosen"))?;
            let model = Model::compile(&c.train, topology, &c.options).map_err(|e| c.named(e))?;
            let mut results = simulate_recorded(&model, traj, false)?;
            results.summary.warnings.splice(0..0, c.warnings.iter().cloned());
            Ok(Outcome { indicators: results.summary.indicators(&batch.indicators), plan_duration_s: *plan_duration_s })
        })
        .collect()
}

/// Where a variant's trajectory comes from: a plan of the batch, or one of its profiles.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Source {
    Plan(usize),
    Profile(usize),
}

/// The planner's inputs of a planned variant, as a key: the vehicle, the track (its text and the
/// fields set in it) and the planner options, or every document when it is planned through the
/// chain.
fn plan_key(v: &Variant, c: &Case) -> String {
    let track_sets: Vec<&Override> = v.overrides.iter().filter(|o| matches!(case::target(&o.path), Ok(("track", _)))).collect();
    if c.topology.is_some() && crate::planned_through_chain(&c.plan_options) {
        format!("{:?}", (v.train, v.topology, v.train_topology, v.options, v.track, &v.overrides, &c.plan_options))
    } else {
        format!("{:?}", (&c.train.vehicle, v.track, track_sets, &c.plan_options))
    }
}

/// A variant's case, resolved from the batch's parsed texts.
fn resolve(batch: &Batch, bases: &[std::result::Result<Value, String>], v: &Variant) -> Result<Case> {
    let mut issues = Vec::new();
    let mut doc = |name: &str, i: Option<usize>| -> Option<&Value> {
        match bases.get(i?) {
            Some(Ok(value)) => Some(value),
            Some(Err(e)) => {
                issues.push(crate::SpecIssue::new(name, "", format!("not valid JSON: {e}")));
                None
            }
            None => {
                issues.push(crate::SpecIssue::new(name, "", format!("the batch has no document {}", i.unwrap_or_default())));
                None
            }
        }
    };
    let train = doc("train", Some(v.train));
    let docs = (
        doc("topology", v.topology),
        doc("train_topology", v.train_topology),
        doc("track", v.track),
        doc("options", v.options),
        doc("plan_options", v.plan_options),
    );
    let Some(train) = train.filter(|_| issues.is_empty()) else {
        return Err(Error::Spec(issues));
    };
    let (topology, train_topology, track, options, plan_options) = docs;
    let task = if v.track.is_some() { Task::PlanAndSimulate } else { Task::Simulate };
    let named = [("train", Some(v.train)), ("topology", v.topology), ("train_topology", v.train_topology), ("track", v.track)];
    let sources: BTreeMap<String, String> =
        named.iter().filter_map(|(doc, i)| Some((doc.to_string(), batch.sources.get((*i)?)?.clone()))).filter(|(_, s)| !s.is_empty()).collect();
    case::resolve(CaseDocs { train, topology, train_topology, track, options, plan_options, overrides: &v.overrides, sources: &sources }, task)
}
