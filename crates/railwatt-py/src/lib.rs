//! The only PyO3 code of railwatt: converts and forwards to railwatt-core, nothing else.
//! Specs come in as JSON text; columns go out as little-endian f64 bytes (one copy, no JSON).

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use railwatt_core::planner::{Plan, TRACK_COLUMNS};
use railwatt_core::spec::ProfileSpec;
use railwatt_core::{CaseSpec, Error, Override};

create_exception!(_core, SpecError, PyValueError, "An input is invalid; args[1] lists (document, path, message).");
create_exception!(_core, SimulationError, PyRuntimeError, "A valid input could not be simulated.");

fn to_py(e: Error) -> PyErr {
    match e {
        Error::Spec(issues) => {
            let list: Vec<(String, String, String)> = issues.iter().map(|i| (i.doc.clone(), i.path.clone(), i.message.clone())).collect();
            let msg = issues.iter().map(|i| i.to_string()).collect::<Vec<_>>().join("\n");
            SpecError::new_err((msg, list))
        }
        Error::Simulation(m) => SimulationError::new_err(m),
    }
}

fn column(profile: &Bound<'_, PyDict>, name: &str) -> PyResult<Option<Vec<f64>>> {
    let Some(v) = profile.get_item(name)? else { return Ok(None) };
    let b = v.downcast::<PyBytes>().map_err(|_| to_py(Error::spec("profile", name, "expected the column as float64 bytes")))?;
    let bytes = b.as_bytes();
    if bytes.len() % 8 != 0 {
        return Err(to_py(Error::spec("profile", name, "column bytes are not a whole number of float64 values")));
    }
    Ok(Some(bytes.chunks_exact(8).map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]])).collect()))
}

fn flags(profile: &Bound<'_, PyDict>, name: &str) -> PyResult<Option<Vec<bool>>> {
    Ok(column(profile, name)?.map(|c| c.iter().map(|v| *v != 0.0).collect()))
}

type Table<'py> = (Vec<String>, Bound<'py, PyBytes>);

/// Columns as one block of little-endian float64, column after column.
fn block<'py>(py: Python<'py>, names: Vec<String>, data: &[Vec<f64>]) -> PyResult<Table<'py>> {
    let n = data.first().map(|c| c.len()).unwrap_or(0);
    let bytes = PyBytes::new_with(py, 8 * n * data.len(), |buf| {
        for (chunk, col) in buf.chunks_exact_mut(8 * n.max(1)).zip(data) {
            for (out, v) in chunk.chunks_exact_mut(8).zip(col) {
                out.copy_from_slice(&v.to_le_bytes());
            }
        }
        Ok(())
    })?;
    Ok((names, bytes))
}

fn json<T: serde::Serialize>(v: &T) -> PyResult<String> {
    serde_json::to_string(v).map_err(|e| SimulationError::new_err(e.to_string()))
}

fn results_to_py(py: Python<'_>, res: railwatt_core::Results) -> PyResult<(Vec<String>, Bound<'_, PyBytes>, String)> {
    let summary = json(&res.summary)?;
    let (names, data) = block(py, res.columns.names, &res.columns.data)?;
    Ok((names, data, summary))
}

/// The planned steps as columns; `drive` is the code of railwatt_core::planner::section::Drive.
fn plan_steps<'py>(py: Python<'py>, plan: &Plan) -> PyResult<Table<'py>> {
    let names = ["time_s", "duration_s", "position_m", "distance_m", "speed_start_mps", "speed_end_mps", "acceleration_mps2", "drive"];
    let names: Vec<String> = names.iter().chain(TRACK_COLUMNS.iter()).map(|s| s.to_string()).collect();
    let mut cols = vec![Vec::with_capacity(plan.steps.len()); names.len()];
    for s in &plan.steps {
        let row = [s.t, s.dt, s.s, s.ds, s.v0, s.v1, s.acceleration(), s.drive as u8 as f64];
        for (c, v) in cols.iter_mut().zip(row.into_iter().chain(s.track_values())) {
            c.push(v);
        }
    }
    block(py, names, &cols)
}

/// The plan sampled every `dt` seconds (the manual's Table 2).
fn plan_samples<'py>(py: Python<'py>, plan: &Plan, dt: f64) -> PyResult<Table<'py>> {
    let samples = plan.resample(dt);
    let names: Vec<String> =
        ["time_s", "position_m", "speed_mps", "acceleration_mps2", "drive"].iter().chain(TRACK_COLUMNS.iter()).map(|s| s.to_string()).collect();
    let mut cols = vec![Vec::with_capacity(samples.len()); names.len()];
    for x in samples {
        for (c, v) in cols.iter_mut().zip([x.t, x.s, x.v, x.a, x.step.drive as u8 as f64].into_iter().chain(x.step.track_values())) {
            c.push(v);
        }
    }
    block(py, names, &cols)
}

fn case_from(text: &str) -> PyResult<CaseSpec> {
    railwatt_core::spec::from_json::<CaseSpec>("case", text).map_err(to_py)
}

/// run_case(case_json, profile=None, record=True) -> (steps or None, plan_summary_json or None, names, data, summary_json, used_json)
///
/// `case`: a [`CaseSpec`] as JSON. `profile` maps column names (`time_s`, `speed_mps`, optional
/// `position_m`, `gradient_permille`, `curve_radius_m`, `tunnel`, `neutral_section`, `receptivity_kw`,
/// `electrified`) to little-endian float64 bytes; it is simulated when the case has no track.
/// `data` holds every result column one after the other, one float64 per step (none without
/// `record`). `used`: the documents as used (train, topology, options, plan_options), every
/// override applied.
#[pyfunction]
#[pyo3(signature = (case, profile=None, record=true))]
fn run_case<'py>(py: Python<'py>, case: &str, profile: Option<&Bound<'py, PyDict>>, record: bool) -> PyResult<RunOut<'py>> {
    let case = case_from(case)?;
    let profile = profile.map(profile_from_dict).transpose()?;
    let (case, plan, res) = py
        .allow_threads(|| {
            let case = railwatt_core::spec::case::resolve(case.docs(), case.task())?;
            railwatt_core::run_resolved(&case, profile.as_ref(), record).map(|(plan, res)| (case, plan, res))
        })
        .map_err(to_py)?;
    let (steps, plan_summary) = match &plan {
        Some(p) => (Some(plan_steps(py, p)?), Some(json(&p.summary())?)),
        None => (None, None),
    };
    let (names, data, summary) = results_to_py(py, res)?;
    Ok((steps, plan_summary, names, data, summary, json(&case.documents())?))
}

type RunOut<'py> = (Option<Table<'py>>, Option<String>, Vec<String>, Bound<'py, PyBytes>, String, String);

/// plan_case(case_json, sample_s=None) -> (steps, samples or None, summary_json, warnings)
#[pyfunction]
#[pyo3(signature = (case, sample_s=None))]
fn plan_case<'py>(py: Python<'py>, case: &str, sample_s: Option<f64>) -> PyResult<(Table<'py>, Option<Table<'py>>, String, Vec<String>)> {
    let case = case_from(case)?;
    let (p, warnings) = py.allow_threads(|| railwatt_core::plan_case(&case)).map_err(to_py)?;
    let samples = match sample_s {
        Some(dt) => Some(plan_samples(py, &p, dt)?),
        None => None,
    };
    Ok((plan_steps(py, &p)?, samples, json(&p.summary())?, warnings))
}

/// validate_case(case_json, profile=None) -> [(document, path, message)]
#[pyfunction]
#[pyo3(signature = (case, profile=None))]
fn validate_case(case: &str, profile: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<Issue>> {
    let issues = match (railwatt_core::spec::from_json::<CaseSpec>("case", case), profile.map(profile_from_dict).transpose()?) {
        (Ok(c), p) => railwatt_core::validate_case(&c, p.as_ref()),
        (Err(e), _) => e.issues().to_vec(),
    };
    Ok(issues.into_iter().map(|i| (i.doc, i.path, i.message)).collect())
}

type Issue = (String, String, String);

/// indicator_names() -> the summary fields a batch can give as numbers
#[pyfunction]
fn indicator_names() -> Vec<String> {
    railwatt_core::Summary::indicator_names()
}

/// override_target(path) -> (document, path within it): what an override path changes; a
/// SpecError naming the path when it changes nothing.
#[pyfunction]
fn override_target(path: &str) -> PyResult<(String, String)> {
    railwatt_core::spec::case::target(path).map(|(d, r)| (d.to_string(), r.to_string())).map_err(|m| to_py(Error::spec("", path, m)))
}

/// option_schemas() -> JSON text: the schemas of the simulation options (`options`) and of the
/// planner options (`plan_options`).
#[pyfunction]
fn option_schemas() -> String {
    railwatt_core::spec::option_schemas().to_string()
}

/// document_schema(kind) -> JSON text of the schema of a document kind, or None when it has none.
#[pyfunction]
fn document_schema(kind: &str) -> Option<String> {
    railwatt_core::spec::document_schema(kind).map(|s| s.to_string())
}

/// output_schema(kind) -> JSON text of the schema of an output (summary, network_summary), or None.
#[pyfunction]
fn output_schema(kind: &str) -> Option<String> {
    railwatt_core::spec::output_schema(kind).map(|s| s.to_string())
}

/// signal_dictionary() -> [(name template, meaning)]: every signal a run records.
#[pyfunction]
fn signal_dictionary() -> Vec<(String, String)> {
    railwatt_core::simulate::SIGNALS.iter().map(|(t, m)| (t.to_string(), m.to_string())).collect()
}

fn profile_from_dict(profile: &Bound<'_, PyDict>) -> PyResult<ProfileSpec> {
    Ok(ProfileSpec {
        time_s: column(profile, "time_s")?.unwrap_or_default(),
        speed_mps: column(profile, "speed_mps")?.unwrap_or_default(),
        position_m: column(profile, "position_m")?,
        gradient_permille: column(profile, "gradient_permille")?,
        curve_radius_m: column(profile, "curve_radius_m")?,
        tunnel: flags(profile, "tunnel")?,
        neutral_section: flags(profile, "neutral_section")?,
        electrified: flags(profile, "electrified")?,
        receptivity_kw: column(profile, "receptivity_kw")?,
    })
}

/// Per variant: its error or None; the indicators as rows of float64; the plan's running time or None.
type BatchOut<'py> = (Vec<Option<String>>, Bound<'py, PyBytes>, Vec<Option<f64>>);

/// A variant of a batch: its documents as indices into the batch's texts, the overrides its axes
/// set as (path, JSON value, origin).
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
struct PyVariant {
    train: usize,
    topology: Option<usize>,
    train_topology: Option<usize>,
    track: Option<usize>,
    profile: Option<usize>,
    options: Option<usize>,
    plan_options: Option<usize>,
    overrides: Vec<(String, String, String)>,
}

/// batch(texts, sources, profiles, variants, indicators, threads) -> (errors, values, plan_durations)
///
/// `texts`: the distinct JSON documents, `sources` where each came from; `profiles`: profile dicts of float64 bytes; each variant a
/// dict with the keys of a case (`train`, `topology`, `train_topology`, `track`, `options`,
/// `plan_options`: text indices or None; `profile`: a profile index or None; `overrides`: a list
/// of (path, JSON value, origin)). Per variant: its
/// error message or None, its indicators (one row of little-endian float64 in `values`), its
/// plan's running time or None.
#[pyfunction]
fn batch<'py>(
    py: Python<'py>,
    texts: Vec<String>,
    sources: Vec<String>,
    profiles: Vec<Bound<'py, PyDict>>,
    variants: Vec<PyVariant>,
    indicators: Vec<String>,
    threads: usize,
) -> PyResult<BatchOut<'py>> {
    use railwatt_core::batch::{Batch, Variant};
    let mut bad = Vec::new();
    let variants = variants
        .into_iter()
        .map(|v| Variant {
            train: v.train,
            topology: v.topology,
            train_topology: v.train_topology,
            track: v.track,
            profile: v.profile,
            options: v.options,
            plan_options: v.plan_options,
            overrides: v
                .overrides
                .into_iter()
                .map(|(path, value, origin)| {
                    let value = serde_json::from_str(&value).unwrap_or_else(|e| {
                        bad.push(format!("{origin}: {path}: not a JSON value: {e}"));
                        serde_json::Value::Null
                    });
                    Override { path, value, origin }
                })
                .collect(),
        })
        .collect();
    if !bad.is_empty() {
        return Err(SimulationError::new_err(bad.join("; ")));
    }
    let b = Batch { texts, profiles: profiles.iter().map(profile_from_dict).collect::<PyResult<_>>()?, variants, indicators, sources };
    let out = py.allow_threads(|| railwatt_core::batch::run(&b, threads));
    let k = b.indicators.len();
    let (mut errors, mut durations) = (Vec::with_capacity(out.len()), Vec::with_capacity(out.len()));
    let values = PyBytes::new_with(py, 8 * k * out.len(), |buf| {
        for (r, row) in out.iter().zip(buf.chunks_exact_mut(8 * k.max(1))) {
            for (j, cell) in row.chunks_exact_mut(8).enumerate() {
                let v = r.as_ref().ok().and_then(|o| o.indicators.get(j).copied()).unwrap_or(f64::NAN);
                cell.copy_from_slice(&v.to_le_bytes());
            }
        }
        Ok(())
    })?;
    for r in out {
        match r {
            Ok(o) => {
                errors.push(None);
                durations.push(o.plan_duration_s);
            }
            Err(e) => {
                errors.push(Some(e.to_string()));
                durations.push(None);
            }
        }
    }
    Ok((errors, values, durations))
}

/// load_flow(network_json, [(track, position_km, power_kw)]) -> JSON text of the snapshot
#[pyfunction]
fn load_flow(py: Python<'_>, network: &str, injections: Vec<(String, f64, f64)>) -> PyResult<String> {
    let inj: Vec<_> = injections.into_iter().map(|(track, position_km, power_kw)| railwatt_core::network::Injection { track, position_km, power_kw }).collect();
    let snap = py.allow_threads(|| railwatt_core::network::load_flow(network, &inj)).map_err(to_py)?;
    serde_json::to_string(&snap).map_err(|e| to_py(Error::Simulation(e.to_string())))
}

/// network_run(spec_json, progress=None) -> (summary_json, network_table, trains_table,
/// voltage_map_table); the progress callable gets (steps done, steps in all) now and then.
#[pyfunction]
#[pyo3(signature = (spec, progress=None))]
fn network_run<'py>(py: Python<'py>, spec: &str, progress: Option<PyObject>) -> PyResult<(String, Table<'py>, Table<'py>, Table<'py>)> {
    let spec: railwatt_core::network::NetworkRunSpec = railwatt_core::spec::from_json("network run", spec).map_err(to_py)?;
    let report = |done: usize, all: usize| {
        if let Some(cb) = &progress {
            Python::with_gil(|py| {
                // a failing progress callable must not stop the run
                let _ = cb.call1(py, (done, all));
            });
        }
    };
    let out = py.allow_threads(|| railwatt_core::network::run_network(&spec, &report)).map_err(to_py)?;
    let summary = json(&out.summary)?;
    let map = block(py, out.voltage_map.names, &out.voltage_map.data)?;
    Ok((summary, block(py, out.network.names, &out.network.data)?, block(py, out.trains.names, &out.trains.data)?, map))
}

/// validate(kind, json, train_json=None) -> [(document, path, message)]
#[pyfunction]
#[pyo3(signature = (kind, json, train=None))]
fn validate(kind: &str, json: &str, train: Option<&str>) -> Vec<(String, String, String)> {
    railwatt_core::validate_document(kind, json, train).into_iter().map(|i| (i.doc, i.path, i.message)).collect()
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run_case, m)?)?;
    m.add_function(wrap_pyfunction!(plan_case, m)?)?;
    m.add_function(wrap_pyfunction!(validate_case, m)?)?;
    m.add_function(wrap_pyfunction!(option_schemas, m)?)?;
    m.add_function(wrap_pyfunction!(document_schema, m)?)?;
    m.add_function(wrap_pyfunction!(output_schema, m)?)?;
    m.add_function(wrap_pyfunction!(signal_dictionary, m)?)?;
    m.add_function(wrap_pyfunction!(override_target, m)?)?;
    m.add_function(wrap_pyfunction!(indicator_names, m)?)?;
    m.add_function(wrap_pyfunction!(validate, m)?)?;
    m.add_function(wrap_pyfunction!(batch, m)?)?;
    m.add_function(wrap_pyfunction!(load_flow, m)?)?;
    m.add_function(wrap_pyfunction!(network_run, m)?)?;
    m.add("SpecError", m.py().get_type::<SpecError>())?;
    m.add("SimulationError", m.py().get_type::<SimulationError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("GRAVITY_MPS2", railwatt_core::vehicle::G)?;
    m.add("DOCUMENT_SCHEMA_KINDS", railwatt_core::spec::SCHEMA_KINDS.to_vec())?;
    Ok(())
}
