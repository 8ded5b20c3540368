//! `modelDescription.xml` of FMI 2.0 Co-Simulation, from a model's variable table and constants
//! (the neutral half in [`crate::fmi::description`]), and FMI 2.0's `file:` URIs.
//!
//! Elements the strict `fmi-schema` parser rejects (`canHandleMultipleSetPerTimeInstant`,
//! `<Annotations>`) are not written.

use std::path::PathBuf;

use crate::fmi::contract::{Access, CoSimModel, Start, Variable};
use crate::fmi::description::{
    generation_tool, initial_unknowns, output_dependencies, outputs, real, root_attributes, write_default_experiment,
    write_log_categories, write_unit_definitions, Known, Xml,
};
use crate::fmi::face::Face;
use crate::fmi::rules::{causality_name, initial_name, variability_name};

use super::Fmi2;

/// The complete `modelDescription.xml` for `M`, without `generationDateAndTime` (the committed copy).
///
/// # Panics
/// As [`model_description_at`].
pub fn model_description<M: CoSimModel>() -> String {
    model_description_at::<M>(None)
}

/// [`model_description`] with `generationDateAndTime` (xs:dateTime, e.g. `2026-12-16T13:20:00Z`) when
/// given: what the packager zips.
///
/// # Panics
/// If the model's table or constants are invalid ([`crate::fmi::validate_model`]).
pub fn model_description_at<M: CoSimModel>(generation_date_and_time: Option<&str>) -> String {
    let mut x = Xml::document::<M>();
    let vars = M::variables();
    let tool = generation_tool(Fmi2::RULES);
    let first = [
        ("fmiVersion", "2.0"),
        ("modelName", M::MODEL_IDENTIFIER),
        ("guid", M::GUID),
    ];
    let mut attrs = root_attributes::<M>(&first, &tool, generation_date_and_time);
    attrs.push(("numberOfEventIndicators", "0"));
    x.open("fmiModelDescription", &attrs);
    x.empty(
        "CoSimulation",
        &[
            ("modelIdentifier", M::MODEL_IDENTIFIER),
            ("needsExecutionTool", "false"),
            ("canHandleVariableCommunicationStepSize", "true"),
            ("canInterpolateInputs", "false"),
            ("maxOutputDerivativeOrder", "0"),
            ("canRunAsynchronuously", "false"),
            ("canBeInstantiatedOnlyOncePerProcess", "false"),
            ("canNotUseMemoryManagementFunctions", "true"),
            ("canGetAndSetFMUstate", "true"),
            ("canSerializeFMUstate", "true"),
            ("providesDirectionalDerivative", "false"),
        ],
    );
    write_unit_definitions(&mut x, vars);
    write_log_categories(&mut x, Fmi2::RULES);
    write_default_experiment::<M>(&mut x);
    x.open("ModelVariables", &[]);
    for (i, v) in vars.iter().enumerate() {
        write_variable(&mut x, i, v);
    }
    x.close("ModelVariables");
    write_model_structure::<M>(&mut x);
    x.close("fmiModelDescription");
    x.finish()
}

/// One `<ScalarVariable>` with its `<Real>`/`<Integer>`/`<Boolean>`/`<String>` child.
fn write_variable<M>(x: &mut Xml, i: usize, v: &Variable<M>) {
    x.comment(&format!(" index {} ", i + 1));
    let vr = v.value_reference.to_string();
    let mut attrs = vec![("name", v.name), ("valueReference", vr.as_str())];
    if !v.description.is_empty() {
        attrs.push(("description", v.description));
    }
    attrs.push(("causality", causality_name(v.causality)));
    attrs.push(("variability", variability_name(v.variability)));
    if let Some(initial) = v.initial {
        attrs.push(("initial", initial_name(initial)));
    }
    x.open("ScalarVariable", &attrs);
    let mut owned: Vec<(&str, String)> = Vec::new();
    let tag = match v.access {
        Access::Real(_) => {
            if let Some(u) = v.unit {
                owned.push(("unit", u.name.to_owned()));
                if let Some((display, _)) = u.display {
                    owned.push(("displayUnit", display.to_owned()));
                }
            }
            owned.extend(v.min.map(|m| ("min", real(m))));
            owned.extend(v.max.map(|m| ("max", real(m))));
            "Real"
        }
        Access::Integer(_) => "Integer",
        Access::Boolean(_) => "Boolean",
        Access::String(_) => "String",
    };
    owned.extend(v.start.map(|s| ("start", start_text(s))));
    let attrs: Vec<(&str, &str)> = owned.iter().map(|(k, s)| (*k, s.as_str())).collect();
    x.empty(tag, &attrs);
    x.close("ScalarVariable");
}

/// A start value as the XML writes it.
pub fn start_text(start: Start) -> String {
    match start {
        Start::Real(s) => real(s),
        Start::Integer(s) => s.to_string(),
        Start::Boolean(s) => s.to_string(),
        Start::String(s) => s.to_owned(),
    }
}

/// `<ModelStructure>` per spec 2.2.8, dependencies by variable index (1-based).
fn write_model_structure<M: CoSimModel>(x: &mut Xml) {
    let index_of = |i: usize| (i + 1).to_string();
    let unknown = |x: &mut Xml, idx: &str, deps: Option<&[usize]>| match deps {
        None => x.empty("Unknown", &[("index", idx)]),
        Some(deps) => {
            let kinds = vec!["dependent"; deps.len()].join(" ");
            let deps: Vec<String> = deps.iter().map(|d| index_of(*d)).collect();
            let deps = deps.join(" ");
            let mut attrs = vec![("index", idx), ("dependencies", deps.as_str())];
            if !kinds.is_empty() {
                attrs.push(("dependenciesKind", kinds.as_str()));
            }
            x.empty("Unknown", &attrs);
        }
    };
    x.open("ModelStructure", &[]);
    let rows = outputs(M::variables());
    if !rows.is_empty() {
        let deps: Vec<usize> = output_dependencies::<M>(Fmi2::RULES)
            .into_iter()
            .filter_map(|k| match k {
                Known::Row(i) => Some(i),
                Known::Time => None,
            })
            .collect();
        x.open("Outputs", &[]);
        for i in rows {
            unknown(x, &index_of(i), Some(&deps));
        }
        x.close("Outputs");
    }
    let initial = initial_unknowns::<M>();
    if !initial.is_empty() {
        x.open("InitialUnknowns", &[]);
        for (i, deps) in initial {
            unknown(x, &index_of(i), deps.as_deref());
        }
        x.close("InitialUnknowns");
    }
    x.close("ModelStructure");
}

/// The local path of a `file:` URI (`file:///C:/x`, `file:///home/x`, `file://localhost/x`,
/// `file:/x`), percent-decoded; `None` for other schemes or invalid escapes.
pub fn file_uri_path(uri: &str) -> Option<PathBuf> {
    let rest = uri.strip_prefix("file:")?;
    let rest = match rest.strip_prefix("//") {
        Some(r) => r.strip_prefix("localhost").unwrap_or(r),
        None => rest,
    };
    if !rest.starts_with('/') {
        return None;
    }
    let bytes = rest.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    let mut path = String::from_utf8(out).ok()?;
    // `/C:/dir` is a Windows drive path.
    if path.len() > 2 && path.as_bytes()[2] == b':' {
        path.remove(0);
    }
    Some(PathBuf::from(path))
}
