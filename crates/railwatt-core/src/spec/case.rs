//! A case: everything one run needs (the documents, the options of the simulation and of the
//! planner, the changes made to them) and the one resolver that turns it into checked specs. The
//! resolver applies the overrides, chooses the topology (the one rule: the one given, else the
//! train's own), checks track against profile and reports every problem of every document at once.

use super::parse::{parse_all, Parsed};
use super::path::{is_within, join, set_path};
use super::plan_options::PlanOptions;
use super::{track::TrackSpec, SimulationOptions, TopologySpec, TrainSpec};
use crate::error::{Error, Result, SpecIssue};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::borrow::Cow;
use std::collections::BTreeMap;
use std::sync::OnceLock;

/// A case as the front ends give it: every document already read (library names and files resolved
/// by the front end), as JSON values.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseSpec {
    pub train: Value,
    /// The topology named for this case (a command's `--topology`, a scenario's); none: the train's own.
    #[serde(default)]
    pub topology: Option<Value>,
    /// The topology the train names (`train.topology`), as the front end read it.
    #[serde(default)]
    pub train_topology: Option<Value>,
    /// A track to plan; without one the case simulates the profile it is given.
    #[serde(default)]
    pub track: Option<Value>,
    /// [`SimulationOptions`].
    #[serde(default)]
    pub options: Option<Value>,
    /// [`PlanOptions`].
    #[serde(default)]
    pub plan_options: Option<Value>,
    #[serde(default)]
    pub overrides: Vec<Override>,
    /// Where each document came from (`train` -> its file), to name it in messages.
    #[serde(default)]
    pub sources: BTreeMap<String, String>,
}

/// A changed field: `path` starts with the document it changes (see [`target`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Override {
    pub path: String,
    pub value: Value,
    /// Where it was given (`--set`, a scenario file, a sweep axis): its problems are reported there.
    #[serde(default)]
    pub origin: String,
}

/// A case's documents by reference, so that many cases can share them (a parameter study).
#[derive(Debug, Clone, Copy)]
pub struct CaseDocs<'a> {
    pub train: &'a Value,
    pub topology: Option<&'a Value>,
    pub train_topology: Option<&'a Value>,
    pub track: Option<&'a Value>,
    pub options: Option<&'a Value>,
    pub plan_options: Option<&'a Value>,
    pub overrides: &'a [Override],
    pub sources: &'a BTreeMap<String, String>,
}

impl CaseSpec {
    /// What running the case does: plan and simulate with a track, else simulate a profile.
    pub fn task(&self) -> Task {
        if self.track.is_some() {
            Task::PlanAndSimulate
        } else {
            Task::Simulate
        }
    }

    pub fn docs(&self) -> CaseDocs<'_> {
        CaseDocs {
            train: &self.train,
            topology: self.topology.as_ref(),
            train_topology: self.train_topology.as_ref(),
            track: self.track.as_ref(),
            options: self.options.as_ref(),
            plan_options: self.plan_options.as_ref(),
            overrides: &self.overrides,
            sources: &self.sources,
        }
    }
}

/// What is done with a case: it decides which documents are needed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Task {
    /// Simulate a given profile (no track).
    Simulate,
    /// Plan the track (the topology and simulation options only for the pantograph objective).
    Plan,
    /// Plan the track and simulate the plan.
    PlanAndSimulate,
}

/// A resolved case: checked documents with the overrides applied and the topology chosen.
#[derive(Debug, Clone)]
pub struct Case {
    pub train: TrainSpec,
    /// Present whenever the task needs it.
    pub topology: Option<TopologySpec>,
    pub track: Option<TrackSpec>,
    pub options: SimulationOptions,
    pub plan_options: PlanOptions,
    /// Said about the inputs (a topology replacing the train's own), for the run's warnings.
    pub warnings: Vec<String>,
    /// The fields the overrides set, and where each document came from (the topology's: the
    /// chosen one's), to name each problem where it was given.
    sets: Vec<FieldSet>,
    sources: BTreeMap<String, String>,
}

impl Case {
    /// The documents as used, every override applied (for the record of a run's inputs).
    pub fn documents(&self) -> Value {
        serde_json::json!({"train": self.train, "topology": self.topology, "options": self.options, "plan_options": self.plan_options})
    }

    /// The error with each problem named where it was given (see [`locate`]).
    pub fn named(&self, e: Error) -> Error {
        match e {
            Error::Spec(list) => Error::Spec(list.into_iter().map(|i| locate(i, &self.sets, &self.sources)).collect()),
            other => other,
        }
    }
}

/// A field set by an override: in document `part`, at `within`.
#[derive(Debug, Clone)]
struct FieldSet {
    part: &'static str,
    within: String,
    path: String,
    origin: String,
}

/// A problem named where it was given: a field an override set (its origin and its path as
/// given, the last override of it winning), else the document's source.
fn locate(mut i: SpecIssue, sets: &[FieldSet], sources: &BTreeMap<String, String>) -> SpecIssue {
    match sets.iter().rev().find(|s| s.part == i.doc && (s.within.is_empty() || is_within(&i.path, &s.within))) {
        Some(s) => {
            let below = i.path.get(s.within.len()..).unwrap_or_default().trim_start_matches('.');
            i.path = join(&s.path, below);
            i.doc = s.origin.clone();
        }
        None => {
            if let Some(src) = sources.get(&i.doc) {
                i.doc = src.clone();
            }
        }
    }
    i
}

/// The documents of a case, as override paths name them.
pub const PARTS: [&str; 5] = ["train", "topology", "track", "options", "plan_options"];

/// The document an override changes and the path within it (a path that names no document is the
/// train's). Besides the documents' own names,
/// the sections of a scenario (the manual's input workbook) may be named: a field of
/// `general_inputs` or `topology_specification` is a simulation option, except
/// `trajectory_mode` (the planner's `mode`) and `plan_options`.
pub fn target(path: &str) -> std::result::Result<(&'static str, &str), String> {
    let (head, rest) = split_head(path);
    if let Some(part) = PARTS.iter().find(|p| **p == head) {
        return Ok((part, rest));
    }
    let option = |section: &str, field: &str| -> std::result::Result<(), String> {
        if simulation_option_names().iter().any(|n| n == field) {
            return Ok(());
        }
        let mut known: Vec<String> = simulation_option_names().to_vec();
        if section == "general_inputs" {
            known.extend(GENERAL_FIELDS.iter().map(|s| s.to_string()));
        }
        Err(format!("unknown field '{field}' of {section}{}", super::parse::hint(field, &known)))
    };
    match head {
        "general_inputs" => {
            let (field, below) = split_head(rest);
            match field {
                "trajectory_mode" if below.is_empty() => Ok(("plan_options", "mode")),
                // the adhesion of the manual's General_Inputs (m_trac, mu_trac, mu_brake): the train's
                "traction_mass_t" if below.is_empty() => Ok(("train", "vehicle.traction_mass_t")),
                "traction_mu" if below.is_empty() => Ok(("train", "vehicle.adhesion.traction_mu")),
                "braking_mu" if below.is_empty() => Ok(("train", "vehicle.adhesion.braking_mu")),
                "plan_options" => Ok(("plan_options", below)),
                "train" | "topology" | "track" | "profile" => {
                    Err(format!("general_inputs.{field} names a document: it is read by the front end, not set as a field"))
                }
                "" => Err("general_inputs: name one of its fields".to_string()),
                _ => option(head, field).map(|()| ("options", rest)),
            }
        }
        "topology_specification" if !rest.is_empty() => option(head, split_head(rest).0).map(|()| ("options", rest)),
        "" | "topology_specification" => {
            Err(format!("a path starts with the document it changes: {}, general_inputs or topology_specification", PARTS.join(", ")))
        }
        // a path without a document is the train's, as `--set vehicle.mass_t=140` has always meant
        _ => Ok(("train", path)),
    }
}

/// The fields of a scenario's general inputs besides the simulation options.
pub const GENERAL_FIELDS: [&str; 9] =
    ["train", "topology", "track", "profile", "trajectory_mode", "plan_options", "traction_mass_t", "traction_mu", "braking_mu"];

/// The names of the simulation options, from their schema.
fn simulation_option_names() -> &'static [String] {
    static NAMES: OnceLock<Vec<String>> = OnceLock::new();
    NAMES.get_or_init(|| {
        let schema = serde_json::to_value(schemars::schema_for!(SimulationOptions)).unwrap_or_default();
        schema.get("properties").and_then(Value::as_object).map(|m| m.keys().cloned().collect()).unwrap_or_default()
    })
}

fn split_head(path: &str) -> (&str, &str) {
    let end = path.find(['.', '[']).unwrap_or(path.len());
    let rest = &path[end..];
    (&path[..end], rest.strip_prefix('.').unwrap_or(rest))
}

/// Resolves a case for a task: every problem of every document in one error.
pub fn resolve<'a>(docs: CaseDocs<'a>, task: Task) -> Result<Case> {
    let mut issues: Vec<SpecIssue> = Vec::new();
    let mut warnings = Vec::new();
    let src = |doc: &str| docs.sources.get(doc).map(String::as_str).unwrap_or(doc).to_string();

    // the overrides, by document
    let mut by_part: BTreeMap<&str, Vec<(&Override, &str)>> = BTreeMap::new();
    for o in docs.overrides {
        match target(&o.path) {
            Ok((part, rest)) => by_part.entry(part).or_default().push((o, rest)),
            Err(m) => issues.push(SpecIssue::new(origin(o), o.path.clone(), m)),
        }
    }

    match (task, docs.track) {
        (Task::Simulate, Some(_)) => issues.push(SpecIssue::new("case", "track", "a simulation of a given profile takes no track")),
        (Task::Plan | Task::PlanAndSimulate, None) => issues.push(SpecIssue::new("case", "track", "planning needs a track")),
        _ => {}
    }

    // each document with its overrides applied (borrowed as given when it has none)
    let mut part = |name: &'static str, base: Option<&'a Value>| -> Cow<'a, Value> {
        let sets = by_part.get(name).map(Vec::as_slice).unwrap_or_default();
        // a planned trajectory is exact: it is smoothed only when asked
        let unsmoothed = name == "options"
            && docs.track.is_some()
            && base.is_none_or(|b| b.get("smoothing").is_none())
            && sets.iter().all(|(_, r)| !r.starts_with("smoothing"));
        if let (Some(b), true, false) = (base, sets.is_empty(), unsmoothed) {
            return Cow::Borrowed(b);
        }
        let mut v = base.cloned().unwrap_or_else(|| Value::Object(Default::default()));
        for (o, rest) in sets {
            if rest.is_empty() {
                v = o.value.clone();
            } else if let Err(m) = set_path(&mut v, rest, o.value.clone()) {
                issues.push(SpecIssue::new(origin(o), o.path.clone(), m));
            }
        }
        if let (true, Value::Object(m)) = (unsmoothed, &mut v) {
            m.insert("smoothing".into(), Value::from("none"));
        }
        Cow::Owned(v)
    };
    let plan: Parsed<PlanOptions> = parse_all("plan_options", &part("plan_options", docs.plan_options));
    // the chain is needed to simulate, and to plan through it (the pantograph objective)
    let needs_chain = task != Task::Plan || plan.value.as_ref().is_some_and(crate::planned_through_chain);

    // the topology: the one named for the case, else the train's own
    let own_name = docs.train_topology.and_then(|t| t.get("name")).or_else(|| docs.train.get("topology")).and_then(Value::as_str).map(str::to_string);
    let (topology, topology_doc) = match (docs.topology, docs.train_topology) {
        (Some(t), _) => {
            let name = t.get("name").and_then(Value::as_str).unwrap_or("(unnamed)");
            if let Some(own) = own_name.as_deref().filter(|own| *own != name) {
                warnings.push(format!("topology {name} from {} replaces the train's own {own}", src("topology")));
            }
            (Some(t), "topology")
        }
        (None, Some(own)) => (Some(own), "train_topology"),
        (None, None) => (None, "topology"),
    };
    let train: Parsed<TrainSpec> = parse_all("train", &part("train", Some(docs.train)));
    let topo: Option<Parsed<TopologySpec>> = if needs_chain { topology.map(|t| parse_all("topology", &part("topology", Some(t)))) } else { None };
    let track: Option<Parsed<TrackSpec>> = docs.track.map(|t| parse_all("track", &part("track", Some(t))));
    let opts: Parsed<SimulationOptions> = parse_all("options", &part("options", docs.options));
    if topology.is_none() && needs_chain {
        let m = match &own_name {
            Some(n) => format!("the train names the topology '{n}', which was not given with it"),
            None => "the train names no topology and the case gives none (T01, T02, T03 or a topology file)".to_string(),
        };
        issues.push(SpecIssue::new(src("train"), "topology", m));
    }
    let doc_src = |part: &str| match part {
        "topology" => src(topology_doc),
        other => src(other),
    };

    let structural = !train.issues.is_empty()
        || topo.as_ref().is_some_and(|p| !p.issues.is_empty())
        || track.as_ref().is_some_and(|p| !p.issues.is_empty())
        || !opts.issues.is_empty()
        || !plan.issues.is_empty();
    let mut found: Vec<SpecIssue> = Vec::new();
    found.extend(train.issues.iter().cloned());
    if let Some(p) = &topo {
        found.extend(p.issues.iter().cloned());
    }
    if let Some(p) = &track {
        found.extend(p.issues.iter().cloned());
    }
    found.extend(opts.issues.iter().cloned());
    found.extend(plan.issues.iter().cloned());
    if structural || !issues.is_empty() {
        // the values that were given are checked too, so that one pass names everything
        found.extend(train.value_issues("train", |t, is| t.validate(is)));
        found.extend(opts.value_issues("options", |o, is| o.validate(is)));
        found.extend(plan.value_issues("plan_options", |o, is| o.validate(is)));
        if let Some(k) = &track {
            found.extend(k.value_issues("track", |k, is| k.validate(is)));
        }
    }
    let sets: Vec<FieldSet> = by_part
        .iter()
        .flat_map(|(p, v)| v.iter().map(move |(o, r)| FieldSet { part: p, within: r.to_string(), path: o.path.clone(), origin: origin(o) }))
        .collect();
    let sources: BTreeMap<String, String> = PARTS.iter().map(|p| (p.to_string(), doc_src(p))).collect();
    issues.extend(found.into_iter().map(|i| locate(i, &sets, &sources)));
    if !issues.is_empty() {
        return Err(Error::Spec(issues));
    }
    let (Some(train), Some(options), Some(plan_options)) = (train.value, opts.value, plan.value) else {
        return Err(Error::spec("case", "", "a document could not be read"));
    };
    Ok(Case { train, topology: topo.and_then(|p| p.value), track: track.and_then(|p| p.value), options, plan_options, warnings, sets, sources })
}

fn origin(o: &Override) -> String {
    if o.origin.is_empty() {
        "--set".to_string()
    } else {
        o.origin.clone()
    }
}
