//! From scenario text to the typed scenario: parse the [`schema`](super::schema), check it, convert
//! angles to rad and apply the parameters. Unknown fields are errors, and every error names the file,
//! the line and the field.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use toml::Spanned;

use super::params::{self, Param};
use super::schema::{DisturbanceSpec, FileSpec, SourceSpec};
use super::ScenarioFile;
use crate::cosim::CosimError;
use crate::model::controller::ControllerKind;
use crate::model::noise::MeasurementNoise;
use crate::model::reference::Signal;
use crate::model::scenario::{Scenario, Signal3Source};
use crate::model::time_table::TimeTable;

/// 1-based line of byte offset `pos` in `text`.
pub(crate) fn line_of(text: &str, pos: usize) -> usize {
    text[..pos.min(text.len())].bytes().filter(|b| *b == b'\n').count() + 1
}

/// Deserialises TOML `text` (a scenario or a campaign file); a syntax or schema error names its line.
pub(crate) fn from_toml<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, String> {
    toml::from_str(text).map_err(|e| {
        let line = e
            .span()
            .map(|s| format!("line {}: ", line_of(text, s.start)))
            .unwrap_or_default();
        format!("{line}{}", e.message().trim())
    })
}

/// Parses and checks scenario text; `path` is used in error messages and to resolve relative paths.
pub fn parse(text: &str, path: &Path) -> Result<ScenarioFile, CosimError> {
    let err = |message: String| CosimError::Scenario {
        path: path.display().to_string(),
        message,
    };
    let spec: FileSpec = from_toml(text).map_err(err)?;
    let at = |v: &Spanned<f64>| line_of(text, v.span().start);
    for (field, v) in [("duration", &spec.duration), ("step", &spec.step)] {
        if !(v.get_ref().is_finite() && *v.get_ref() > 0.0) {
            return Err(err(format!(
                "line {}: field `{field}` = {} must be a positive number of seconds",
                at(v),
                v.get_ref()
            )));
        }
    }
    if spec.gain_units.is_empty() {
        return Err(err(
            "field `gain_units` must list at least one of \"rad\", \"deg\"".into()
        ));
    }
    if spec.controller.contains_key("gain_units") {
        return Err(err(
            "set the gain units with the top-level field `gain_units`, not in [controller]".into(),
        ));
    }
    if let Some(name) = spec.plant.keys().find(|k| params::INITIAL.contains(&k.as_str())) {
        return Err(err(format!(
            "set the initial state in [initial], not `{name}` in [plant]"
        )));
    }
    if let Some(v) = spec.controller.get("controller") {
        let code = *v.get_ref();
        if code.fract() != 0.0 || ControllerKind::from_code(code as i32).is_none() {
            return Err(err(format!(
                "line {}: [controller] `controller` = {code} is not a controller code (0 to {})",
                at(v),
                ControllerKind::ALL.len() - 1
            )));
        }
    }
    let dir = path.parent().unwrap_or(Path::new("."));
    let relative = |p: &Path| -> PathBuf {
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            dir.join(p)
        }
    };
    // What the file leaves out stays at Section IV-A's values, the FMUs' own defaults.
    let mut scn = Scenario::paper_simulation(spec.gain_units[0]);
    scn.name = spec.name.clone();
    scn.description = spec.description.clone();
    scn.duration = *spec.duration.get_ref();
    scn.step = *spec.step.get_ref();
    let s = spec.initial.unit.scale();
    scn.initial.attitude = Vector3::from(spec.initial.attitude.map(|x| x * s));
    scn.initial.omega = Vector3::from(spec.initial.rates.map(|x| x * s));
    let s = spec.command.unit.scale();
    scn.command = [&spec.command.phi, &spec.command.theta, &spec.command.psi].map(|c| c.to_signal(s));
    scn.disturbance = match &spec.disturbance {
        DisturbanceSpec::None => Signal3Source::Analytic([Signal::ZERO; 3]),
        DisturbanceSpec::Signals { x, y, z } => Signal3Source::Analytic([x, y, z].map(|d| d.to_signal(1.0))),
        DisturbanceSpec::Csv { path: csv } => {
            let csv = relative(csv);
            let text = std::fs::read_to_string(&csv).map_err(|source| CosimError::Io {
                path: csv.display().to_string(),
                source,
            })?;
            let table = TimeTable::parse(&text, ["D_x", "D_y", "D_z"]).map_err(|e| CosimError::Scenario {
                path: csv.display().to_string(),
                message: e.to_string(),
            })?;
            Signal3Source::Table(table)
        }
    };
    for (section, given, table) in [
        ("plant", &spec.plant, params::plant()),
        ("controller", &spec.controller, params::controller()),
    ] {
        apply(&mut scn, given, &table)
            .map_err(|(name, msg)| err(format!("line {}: [{section}] {msg}", at(&given[&name]))))?;
    }
    let declared_noise = spec.noise.as_ref().map(|n| MeasurementNoise {
        seed: n.seed,
        attitude_std: n.attitude_std_deg.to_radians(),
        rate_std: n.rate_std_deg_s.to_radians(),
    });
    if spec.noise.as_ref().is_some_and(|n| n.enabled) {
        scn.noise = declared_noise;
    }
    let fmus = spec.fmus.clone().unwrap_or_default();
    let sources = spec.sources.clone().unwrap_or_default();
    Ok(ScenarioFile {
        scenario: scn,
        gain_units: spec.gain_units.clone(),
        plant_fmu: fmus.plant.map(|p| relative(&p)),
        controller_fmu: fmus.controller.map(|p| relative(&p)),
        reference_fmu: (sources.command == SourceSpec::Fmu).then(|| fmus.reference.map(|p| relative(&p))),
        wind_fmu: (sources.disturbance == SourceSpec::Fmu).then(|| fmus.wind.map(|p| relative(&p))),
        declared_noise,
        record: spec.record,
        path: path.to_path_buf(),
    })
}

/// Sets each `[section]` entry on the field behind its name; an unknown name is an error.
fn apply(scn: &mut Scenario, given: &BTreeMap<String, Spanned<f64>>, table: &[Param]) -> Result<(), (String, String)> {
    for (name, v) in given {
        let p = table.iter().find(|p| p.name == *name).ok_or_else(|| {
            let known: Vec<&str> = table.iter().map(|p| p.name.as_str()).collect();
            (
                name.clone(),
                format!("unknown parameter `{name}` (known: {})", known.join(", ")),
            )
        })?;
        (p.set)(scn, *v.get_ref());
    }
    Ok(())
}
