//! `quadrotor_fmu._native`: the Rust co-simulation master for Python. Thin on purpose: scenario and
//! campaign files are parsed, sampled and run by `quadrotor_fmu::cosim`, exactly as the main command
//! and `batch` do; this module only converts to and from Python objects and releases the GIL while
//! FMUs run. The Python package (`python/quadrotor_fmu`) wraps it.

mod convert;

use std::path::{Path, PathBuf};

use numpy::IntoPyArray;
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use quadrotor_fmu::cosim::bundled;
use quadrotor_fmu::cosim::campaign::{undefined_note, Campaign, RunRow};
use quadrotor_fmu::cosim::fmu_log;
use quadrotor_fmu::cosim::master::Recording;
use quadrotor_fmu::cosim::run::{metric_names, metric_values, run};
use quadrotor_fmu::cosim::scenario::validate::parse;
use quadrotor_fmu::cosim::scenario::FmuSet;
use quadrotor_fmu::cosim::{CosimError, FmiVersion};
use quadrotor_fmu::model::smc::GainUnits;

create_exception!(
    _native,
    FmuError,
    PyRuntimeError,
    "A run failed in an FMU or in the master; the message carries what the FMU logged."
);
create_exception!(
    _native,
    ScenarioError,
    PyValueError,
    "A scenario or campaign is invalid; the message names the file, the line and the field."
);

/// A failure, converted inside the GIL-free section (plain data, so it crosses threads).
enum Failure {
    Scenario(String),
    Fmu(Box<FmuFailure>),
}

/// What an `FmuError` carries besides its message.
struct FmuFailure {
    /// The error, with what the FMUs said.
    text: String,
    /// For a failed FMU call: the FMU instance, the call, the time and the status.
    call: Option<(String, &'static str, f64, &'static str)>,
    /// What the FMUs logged meanwhile.
    messages: Vec<String>,
    /// The recorded columns up to the last complete step of a run that stopped.
    partial: Option<Recording>,
}

impl Failure {
    fn new(e: CosimError, messages: &[String]) -> Self {
        let text = fmu_log::with_messages(&e, messages);
        let call = match e.cause() {
            CosimError::Scenario { .. } | CosimError::Campaign { .. } | CosimError::Io { .. } => {
                return Failure::Scenario(text)
            }
            CosimError::Fmi { fmu, call, t, status } => Some((fmu.clone(), *call, *t, status.name())),
            _ => None,
        };
        let partial = match e {
            CosimError::Stopped { partial, .. } => Some(*partial),
            _ => None,
        };
        Failure::Fmu(Box::new(FmuFailure {
            text,
            call,
            messages: messages.to_vec(),
            partial,
        }))
    }
}

impl From<Failure> for PyErr {
    fn from(f: Failure) -> Self {
        match f {
            Failure::Scenario(m) => ScenarioError::new_err(m),
            Failure::Fmu(f) => Python::attach(|py| fmu_error(py, *f).unwrap_or_else(|e| e)),
        }
    }
}

/// An `FmuError` with attributes `fmu`, `call`, `time`, `status` (None where the failure was not an
/// FMU call), `fmu_messages` and `partial_columns` / `partial_series` (the recorded columns up to the
/// last complete step of a run that stopped, else None; the package makes them a `Simulation`).
fn fmu_error(py: Python<'_>, f: FmuFailure) -> PyResult<PyErr> {
    let err = FmuError::new_err(f.text);
    let v = err.value(py);
    let (fmu, call, t, status) = match f.call {
        Some((fmu, call, t, status)) => (Some(fmu), Some(call), Some(t), Some(status)),
        None => (None, None, None, None),
    };
    v.setattr("fmu", fmu)?;
    v.setattr("call", call)?;
    v.setattr("time", t)?;
    v.setattr("status", status)?;
    v.setattr("fmu_messages", f.messages)?;
    match f.partial {
        Some(rec) => {
            let series = PyList::empty(py);
            for c in &rec.columns {
                series.append(rec.column(c).unwrap_or_default().into_pyarray(py))?;
            }
            v.setattr("partial_columns", rec.columns)?;
            v.setattr("partial_series", series)?;
        }
        None => {
            v.setattr("partial_columns", py.None())?;
            v.setattr("partial_series", py.None())?;
        }
    }
    Ok(err)
}

/// What one simulation returns before it becomes Python objects.
struct Simulated {
    name: String,
    units: GainUnits,
    columns: Vec<(String, Vec<f64>)>,
    metrics: Vec<Option<f64>>,
}

fn simulate_inner(
    text: &str,
    path: &Path,
    fmu_dir: &Path,
    units: Option<GainUnits>,
    noise: bool,
    fmi_version: Option<FmiVersion>,
) -> Result<Simulated, Failure> {
    let mut file = parse(text, path).map_err(|e| Failure::new(e, &[]))?;
    if noise {
        file.enable_noise().map_err(|e| Failure::new(e, &[]))?;
    }
    if let Some(version) = fmi_version {
        file.fmi_version = version;
    }
    let units = units.unwrap_or(file.gain_units[0]);
    let (result, messages) = fmu_log::capture(|| run(&file, fmu_dir, units, |_| {}));
    let r = result.map_err(|e| Failure::new(e, &messages))?;
    let g = r.g_true().map_err(|e| Failure::new(e, &[]))?;
    let mut columns: Vec<(String, Vec<f64>)> = r
        .recording
        .columns
        .iter()
        .map(|c| (c.clone(), r.recording.column(c).unwrap_or_default()))
        .collect();
    for i in 0..3 {
        columns.push((format!("G_{}", i + 1), g.iter().map(|x| x[i]).collect()));
    }
    Ok(Simulated {
        name: r.scenario.name.clone(),
        units,
        columns,
        metrics: metric_values(&r.metrics),
    })
}

/// `"2.0"` / `"3.0"` (or `"2"`, `"3"`) → the version; a bad one is a `ScenarioError`.
fn parse_fmi_version(given: Option<&str>) -> PyResult<Option<FmiVersion>> {
    given
        .map(FmiVersion::parse)
        .transpose()
        .map_err(|e| ScenarioError::new_err(format!("fmi_version: {e}")))
}

/// Runs a scenario (TOML `text`; `path` names it in errors and anchors its relative paths) through
/// the FMUs in `fmu_dir` (as FMI `fmi_version`, default the scenario's). Returns a dict: `name`,
/// `gain_units`, `columns` (the main command's CSV header), `series` (one float64 array per column)
/// and `metrics` (name → value or None).
#[pyfunction]
#[pyo3(signature = (text, path, fmu_dir, gain_units=None, noise=false, fmi_version=None))]
fn simulate<'py>(
    py: Python<'py>,
    text: &str,
    path: PathBuf,
    fmu_dir: PathBuf,
    gain_units: Option<&str>,
    noise: bool,
    fmi_version: Option<&str>,
) -> PyResult<Bound<'py, PyDict>> {
    let units = gain_units
        .map(GainUnits::parse)
        .transpose()
        .map_err(|e| ScenarioError::new_err(format!("gain_units: {e}")))?;
    let version = parse_fmi_version(fmi_version)?;
    let text = text.to_owned();
    let sim = py.detach(move || simulate_inner(&text, &path, &fmu_dir, units, noise, version))?;
    let out = PyDict::new(py);
    out.set_item("name", sim.name)?;
    out.set_item("gain_units", sim.units.label())?;
    let names: Vec<&str> = sim.columns.iter().map(|(n, _)| n.as_str()).collect();
    out.set_item("columns", PyList::new(py, names)?)?;
    let series = PyList::empty(py);
    for (_, v) in sim.columns {
        series.append(v.into_pyarray(py))?;
    }
    out.set_item("series", series)?;
    let metrics = PyDict::new(py);
    for (n, v) in metric_names().into_iter().zip(sim.metrics) {
        metrics.set_item(n, v)?;
    }
    out.set_item("metrics", metrics)?;
    Ok(out)
}

/// Converts a dict (a scenario or campaign as TOML would hold it) to TOML text.
#[pyfunction]
fn dict_to_toml(value: &Bound<'_, PyAny>) -> PyResult<String> {
    convert::to_toml_text(value)
}

fn load_campaign(text: &str, path: &Path, scenario_texts: Option<&[(PathBuf, String)]>) -> PyResult<Campaign> {
    Campaign::parse(text, path, scenario_texts).map_err(|e| Failure::new(e, &[]).into())
}

/// The standard file names of a campaign's FMUs and where they are.
fn fmu_files(set: &FmuSet) -> Vec<(&'static str, PathBuf)> {
    let mut files = vec![
        ("QuadrotorAttitude.fmu", set.plant.clone()),
        ("UsdeSmcController.fmu", set.controller.clone()),
    ];
    files.extend(set.reference.clone().map(|p| ("AttitudeReference.fmu", p)));
    files.extend(set.wind.clone().map(|p| ("WindDisturbance.fmu", p)));
    files
}

/// A campaign's shape: `name`, `runs`, `inputs`, `metrics`, `undefined_metrics` (those no run defines)
/// and `undefined_note` (what to say about them, or None), `seed`, `scenario_texts` (the base
/// scenario and the scenarios it stands on, as (path, text) pairs, for workers without the files) and
/// `fmus` (standard file name → path under `fmu_dir`, of FMI `fmi_version`, default the scenario's).
#[pyfunction]
#[pyo3(signature = (text, path, fmu_dir, scenario_texts=None, fmi_version=None))]
fn campaign_info<'py>(
    py: Python<'py>,
    text: &str,
    path: PathBuf,
    fmu_dir: PathBuf,
    scenario_texts: Option<Vec<(PathBuf, String)>>,
    fmi_version: Option<&str>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut c = load_campaign(text, &path, scenario_texts.as_deref())?;
    if let Some(version) = parse_fmi_version(fmi_version)? {
        c.base.fmi_version = version;
    }
    let fmus = c.fmu_files(&fmu_dir);
    if fmus.plant.is_file() && fmus.controller.is_file() {
        // The parameters it sets on the FMUs by name, checked before any run is scheduled.
        c.check_fmus(&fmus).map_err(|e| PyErr::from(Failure::new(e, &[])))?;
    }
    let out = PyDict::new(py);
    out.set_item("name", &c.name)?;
    out.set_item("runs", c.runs())?;
    out.set_item("inputs", c.input_names())?;
    out.set_item("metrics", c.metric_names())?;
    out.set_item("seed", c.seed)?;
    out.set_item("scenario_texts", &c.scenario_texts)?;
    let undefined = c.undefined_metrics();
    out.set_item("undefined_metrics", &undefined)?;
    let note = (!undefined.is_empty()).then(|| undefined_note(&undefined, c.base.scenario.duration));
    out.set_item("undefined_note", note)?;
    let files = PyDict::new(py);
    for (name, p) in fmu_files(&fmus) {
        files.set_item(name, p)?;
    }
    out.set_item("fmus", files)?;
    Ok(out)
}

/// Runs the campaign's runs `ids` one after the other with the FMUs unpacked in `fmu_dir` under
/// their standard names, the GIL released. Returns one tuple per run: (id, inputs, metrics, error,
/// wall time [s]); metrics is None and error the message (FMU messages included) for a failed run.
#[pyfunction]
#[pyo3(signature = (text, path, scenario_texts, fmu_dir, ids))]
fn run_campaign<'py>(
    py: Python<'py>,
    text: &str,
    path: PathBuf,
    scenario_texts: Vec<(PathBuf, String)>,
    fmu_dir: PathBuf,
    ids: Vec<u64>,
) -> PyResult<Bound<'py, PyList>> {
    let c = load_campaign(text, &path, Some(&scenario_texts))?;
    let rows: Vec<RunRow> = py.detach(move || {
        let fmus = c.fmus_in(&fmu_dir);
        ids.iter().map(|&id| c.run(id, &fmus)).collect()
    });
    let out = PyList::empty(py);
    for r in rows {
        let (metrics, error) = match r.outcome {
            Ok(m) => (Some(m), None),
            Err(e) => (None, Some(e)),
        };
        out.append((r.id, r.inputs, metrics, error, r.wall))?;
    }
    Ok(out)
}

/// Unloads the FMU libraries this process loaded and deletes their unpacked files (registered with
/// `atexit` by the package; a Dask worker's plugin calls it at teardown).
#[pyfunction]
fn unload_fmus() {
    quadrotor_fmu::cosim::library::unload_all();
}

/// This process's folder for unpacked FMUs (made on first use), deleted by `unload_fmus`.
#[pyfunction]
fn process_folder() -> PyResult<String> {
    quadrotor_fmu::cosim::library::process_dir()
        .map(|p| p.to_string_lossy().into_owned())
        .map_err(|e| pyo3::exceptions::PyOSError::new_err(e.to_string()))
}

/// Points bundled scenario names (`"paper-simulation"`) at `dir` for this process (the wheel's own
/// copy); false if already fixed.
#[pyfunction]
fn set_scenario_dir(dir: PathBuf) -> bool {
    bundled::set_scenario_dir(dir)
}

/// Points the FMUs' default at `dir` for this process (the wheel's own copy); false if already fixed.
#[pyfunction]
fn set_fmu_dir(dir: PathBuf) -> bool {
    bundled::set_fmu_dir(dir)
}

/// The FMU directory by the one rule: `given`, else $QUADROTOR_FMU_DIR, else the package's own, else
/// the checkout's dist/.
#[pyfunction]
#[pyo3(signature = (given=None))]
fn fmu_dir(given: Option<PathBuf>) -> PathBuf {
    bundled::fmu_dir(given.as_deref()).path
}

/// The file of FMU `model` as FMI `fmi_version` in an FMU directory, relative to it:
/// `<model>.fmu` or `fmi3/<model>.fmu`.
#[pyfunction]
#[pyo3(signature = (model, fmi_version="2.0"))]
fn fmu_file_name(model: &str, fmi_version: &str) -> PyResult<String> {
    let version = parse_fmi_version(Some(fmi_version))?.unwrap_or_default();
    Ok(bundled::fmu_file_name(model, version).to_string_lossy().into_owned())
}

/// None if every one of `files` exists, else what is missing, where the directory came from and the fix.
#[pyfunction]
#[pyo3(signature = (files, given=None))]
fn missing_fmus(files: Vec<PathBuf>, given: Option<PathBuf>) -> Option<String> {
    bundled::fmu_dir(given.as_deref())
        .check(files.iter().map(PathBuf::as_path))
        .err()
}

/// The file a scenario reference stands for: a bundled scenario by name, else the path as given.
#[pyfunction]
fn resolve_scenario(reference: &str) -> PyResult<String> {
    bundled::resolve(reference, Path::new(""))
        .map(|p| p.to_string_lossy().into_owned())
        .map_err(|e| Failure::new(e, &[]).into())
}

/// The names of the bundled scenarios, sorted.
#[pyfunction]
fn scenario_names() -> Vec<String> {
    bundled::names()
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(dict_to_toml, m)?)?;
    m.add_function(wrap_pyfunction!(campaign_info, m)?)?;
    m.add_function(wrap_pyfunction!(run_campaign, m)?)?;
    m.add_function(wrap_pyfunction!(unload_fmus, m)?)?;
    m.add_function(wrap_pyfunction!(process_folder, m)?)?;
    m.add_function(wrap_pyfunction!(set_scenario_dir, m)?)?;
    m.add_function(wrap_pyfunction!(set_fmu_dir, m)?)?;
    m.add_function(wrap_pyfunction!(fmu_dir, m)?)?;
    m.add_function(wrap_pyfunction!(fmu_file_name, m)?)?;
    m.add_function(wrap_pyfunction!(missing_fmus, m)?)?;
    m.add_function(wrap_pyfunction!(resolve_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(scenario_names, m)?)?;
    m.add("FmuError", m.py().get_type::<FmuError>())?;
    m.add("ScenarioError", m.py().get_type::<ScenarioError>())?;
    m.add("METRICS", metric_names())?;
    Ok(())
}
