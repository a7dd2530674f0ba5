//! Parameter studies: many variants of a few base documents, run across threads.
//!
//! A batch holds each distinct document once, as JSON text; a variant names its documents by index
//! and lists the fields its axes set. Each base is parsed once; a variant's documents are the
//! parsed base with its fields set. Planning is done once per distinct set of planner inputs and
//! shared, and each trajectory (a plan's or a profile's) is prepared once per smoothing. Every
//! variant is computed on its own, so the results do not depend on the number of threads.

use crate::error::{Error, Result};
use crate::planner::{Plan, PlanOptions};
use crate::spec::{self, track::TrackSpec, ProfileSpec, SimulationOptions, TopologySpec, TrainSpec};
use crate::{simulate_recorded, Model, Trajectory};
use rayon::prelude::*;
use serde_json::Value;
use std::collections::HashMap;

/// A document of a variant: the batch's text `base`, with each `(path, JSON value)` of `set`
/// applied in order (`vehicle.mass_t`, `rows[3].speed_limit_kmh`; the last key may be new).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DocRef {
    pub base: usize,
    pub set: Vec<(String, String)>,
}

impl DocRef {
    pub fn new(base: usize) -> Self {
        DocRef { base, set: Vec::new() }
    }
}

/// One variant: its documents. With a `track` it is planned first (`plan_options`), else the
/// batch's profile `profile` is simulated as given.
#[derive(Debug, Clone)]
pub struct Variant {
    pub train: DocRef,
    pub topology: DocRef,
    pub track: Option<DocRef>,
    pub profile: Option<usize>,
    pub plan_options: DocRef,
    pub options: DocRef,
}

/// The variants of a study, with the documents and profiles they refer to, and the summary
/// indicators to keep (any numeric field of [`crate::Summary`]).
#[derive(Debug, Clone, Default)]
pub struct Batch {
    pub texts: Vec<String>,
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

/// A variant's documents, parsed.
struct Specs {
    train: TrainSpec,
    topology: TopologySpec,
    track: Option<TrackSpec>,
    plan_options: PlanOptions,
    options: SimulationOptions,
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
    let specs: Vec<Result<Specs>> = batch.variants.par_iter().map(|v| parse(&bases, v)).collect();

    // a plan per distinct set of planner inputs, and a trajectory per distinct source (a plan or a
    // profile) and smoothing; each variant's trajectory by index
    let mut plan_index: HashMap<String, usize> = HashMap::new();
    let mut to_plan: Vec<(&Specs, &TrackSpec)> = Vec::new();
    let mut sources: Vec<(Source, spec::Smoothing)> = Vec::new();
    let trajectory_of: Vec<Option<usize>> = batch
        .variants
        .iter()
        .zip(&specs)
        .map(|(v, s)| {
            let s = s.as_ref().ok()?;
            let source = match (&s.track, &v.track) {
                (Some(track), Some(track_ref)) => {
                    let j = *plan_index.entry(plan_key(v, track_ref, s)).or_insert_with(|| {
                        to_plan.push((s, track));
                        to_plan.len() - 1
                    });
                    Source::Plan(j)
                }
                _ => Source::Profile(v.profile?),
            };
            let key = (source, s.options.smoothing);
            Some(sources.iter().position(|k| *k == key).unwrap_or_else(|| {
                sources.push(key);
                sources.len() - 1
            }))
        })
        .collect();
    let plans: Vec<Result<Plan>> =
        to_plan.par_iter().map(|(s, track)| crate::plan_specs(&s.train, track, &s.plan_options, Some((&s.topology, &s.options)))).collect();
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

    specs
        .par_iter()
        .zip(trajectory_of.par_iter())
        .map(|(s, t)| -> Result<Outcome> {
            let s = s.as_ref().map_err(Clone::clone)?;
            let Some(t) = t else {
                return Err(Error::spec("profile", "", "a variant needs a track or a profile"));
            };
            let (traj, plan_duration_s) = trajectories[*t].as_ref().map_err(Clone::clone)?;
            let model = Model::compile(&s.train, &s.topology, &s.options)?;
            let results = simulate_recorded(&model, traj, false)?;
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

/// The planner's inputs of a planned variant, as a key: the vehicle, the track and the planner
/// options, or every document when it is planned through the chain.
fn plan_key(v: &Variant, track: &DocRef, s: &Specs) -> String {
    if crate::planned_through_chain(&s.plan_options) {
        format!("{:?}", (&v.train, &v.topology, &v.options, track, &v.plan_options))
    } else {
        format!("{:?}", (&s.train.vehicle, track, &v.plan_options))
    }
}

/// A variant's documents, parsed; every problem found in any of them is reported.
fn parse(bases: &[std::result::Result<Value, String>], v: &Variant) -> Result<Specs> {
    let mut issues = Vec::new();
    let train = document(bases, "train", &v.train, &mut issues);
    let topology = document(bases, "topology", &v.topology, &mut issues);
    // None: no track; Some(None): a track with problems
    let track = v.track.as_ref().map(|r| document(bases, "track", r, &mut issues));
    let plan_options = document(bases, "options", &v.plan_options, &mut issues);
    let options = document(bases, "options", &v.options, &mut issues);
    match (train, topology, plan_options, options) {
        (Some(train), Some(topology), Some(plan_options), Some(options)) if issues.is_empty() => {
            Ok(Specs { train, topology, track: track.flatten(), plan_options, options })
        }
        _ => Err(Error::Spec(issues)),
    }
}

/// A variant's document: its base with its fields set, parsed (its problems go to `issues`).
fn document<T: serde::de::DeserializeOwned>(bases: &[std::result::Result<Value, String>], name: &str, r: &DocRef, issues: &mut Vec<crate::SpecIssue>) -> Option<T> {
    let parsed = match bases.get(r.base) {
        Some(Ok(base)) if r.set.is_empty() => spec::from_value(name, base),
        Some(Ok(base)) => with_fields(base, name, &r.set).and_then(|doc| spec::from_value(name, &doc)),
        Some(Err(e)) => Err(Error::spec(name, "", format!("not valid JSON: {e}"))),
        None => Err(Error::spec(name, "", format!("the batch has no document {}", r.base))),
    };
    parsed.map_err(|e| issues.extend(e.issues().to_vec())).ok()
}

/// A copy of `base` with each `(path, JSON value)` set.
fn with_fields(base: &Value, name: &str, set: &[(String, String)]) -> Result<Value> {
    let mut doc = base.clone();
    for (path, text) in set {
        let value: Value = serde_json::from_str(text).map_err(|e| Error::spec(name, path.clone(), format!("not a JSON value: {e}")))?;
        set_path(&mut doc, path, value).map_err(|m| Error::spec(name, path.clone(), m))?;
    }
    Ok(doc)
}

/// Sets `path` (keys separated by dots, list elements as `[i]`) in a JSON document. A missing or
/// null key on the way becomes an empty mapping; the last key may be new.
pub fn set_path(doc: &mut Value, path: &str, value: Value) -> std::result::Result<(), String> {
    let tokens = tokens(path)?;
    let Some((last, head)) = tokens.split_last() else {
        return Err("an empty path".into());
    };
    let mut node = doc;
    for t in head {
        node = match t {
            Token::Index(j) => match node {
                Value::Array(a) if *j < a.len() => &mut a[*j],
                _ => return Err(format!("no element [{j}] here")),
            },
            Token::Key(k) => match node {
                Value::Object(m) => {
                    let child = m.entry(k.clone()).or_insert(Value::Null);
                    if child.is_null() {
                        *child = Value::Object(Default::default());
                    }
                    child
                }
                _ => return Err(format!("'{k}' is not a field here")),
            },
        };
    }
    match (last, node) {
        (Token::Index(j), Value::Array(a)) if *j < a.len() => a[*j] = value,
        (Token::Index(j), _) => return Err(format!("no element [{j}] here")),
        (Token::Key(k), Value::Object(m)) => {
            m.insert(k.clone(), value);
        }
        (Token::Key(k), _) => return Err(format!("'{k}' is not a field here")),
    }
    Ok(())
}

enum Token {
    Key(String),
    Index(usize),
}

fn tokens(path: &str) -> std::result::Result<Vec<Token>, String> {
    let mut out = Vec::new();
    let mut rest = path;
    while !rest.is_empty() {
        if let Some(r) = rest.strip_prefix('.') {
            rest = r;
        } else if let Some(r) = rest.strip_prefix('[') {
            let end = r.find(']').ok_or_else(|| format!("'[' without ']' in '{path}'"))?;
            let j = r[..end].parse::<usize>().map_err(|_| format!("'[{}]' is not a list index", &r[..end]))?;
            out.push(Token::Index(j));
            rest = &r[end + 1..];
        } else {
            let end = rest.find(['.', '[', ']']).unwrap_or(rest.len());
            if end == 0 {
                return Err(format!("']' without '[' in '{path}'"));
            }
            out.push(Token::Key(rest[..end].to_string()));
            rest = &rest[end..];
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn set_path_sets_keys_and_elements() {
        let mut d = json!({"vehicle": {"mass_t": 122}, "rows": [{"v": 1}, {"v": 2}], "none": null});
        set_path(&mut d, "vehicle.mass_t", json!(140)).unwrap();
        set_path(&mut d, "rows[1].v", json!(5)).unwrap();
        set_path(&mut d, "new.deep.key", json!("x")).unwrap();
        set_path(&mut d, "none.k", json!(1)).unwrap();
        assert_eq!(d, json!({"vehicle": {"mass_t": 140}, "rows": [{"v": 1}, {"v": 5}], "new": {"deep": {"key": "x"}}, "none": {"k": 1}}));
    }

    #[test]
    fn set_path_names_what_is_wrong() {
        let mut d = json!({"rows": [{"v": 1}], "x": 3});
        assert_eq!(set_path(&mut d, "rows[4].v", json!(0)).unwrap_err(), "no element [4] here");
        assert_eq!(set_path(&mut d, "x.y", json!(0)).unwrap_err(), "'y' is not a field here");
        assert_eq!(set_path(&mut d, "rows.v", json!(0)).unwrap_err(), "'v' is not a field here");
        assert!(set_path(&mut d, "rows[a]", json!(0)).unwrap_err().contains("not a list index"));
        assert!(set_path(&mut d, "rows[0", json!(0)).unwrap_err().contains("without ']'"));
        assert!(set_path(&mut d, "", json!(0)).is_err());
    }
}
