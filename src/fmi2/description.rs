//! `modelDescription.xml` (FMI 2.0 Co-Simulation) generated from a model's variable table and
//! constants.
//!
//! The output of [`model_description`] is deterministic (no date, no host data) so that a committed copy
//! can be compared with a freshly generated one; the packager stamps `generationDateAndTime` into the
//! copy it zips ([`model_description_at`]). Elements the strict `fmi-schema` parser rejects
//! (`canHandleMultipleSetPerTimeInstant`, `<Annotations>`) are not written.

use std::collections::BTreeMap;

use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;

use super::contract::{Access, Causality, CoSimModel, Initial, Start, Unit, Variable};
use super::logger::declared_categories;
use super::rules::{causality_name, effective_initial, initial_name, variability_name};
use super::validate::validate_model;

/// A human-readable label of a unit, e.g. "rad (display unit deg)", for generated documentation.
pub fn unit_label(u: Unit) -> String {
    match u.display {
        Some((display, _)) => format!("{} (display unit {display})", u.name),
        None => u.name.to_owned(),
    }
}

/// A double in XML Schema lexical form that round-trips exactly (`{:?}` is Rust's shortest
/// round-trip representation; only finite values reach here, table validation guarantees it).
fn real(x: f64) -> String {
    format!("{x:?}")
}

/// The generating tool recorded in the XML.
pub fn generation_tool() -> String {
    format!(
        "quadrotor-fmu {} (Rust FMI 2.0 export runtime)",
        env!("CARGO_PKG_VERSION")
    )
}

/// `author`, `version`, `copyright` and `license` of every FMU: the package's, from its Cargo.toml.
fn package_metadata() -> [(&'static str, &'static str); 4] {
    [
        ("author", env!("CARGO_PKG_AUTHORS")),
        ("version", env!("CARGO_PKG_VERSION")),
        ("copyright", concat!("Copyright (c) 2026 ", env!("CARGO_PKG_AUTHORS"))),
        ("license", env!("CARGO_PKG_LICENSE")),
    ]
}

/// Thin wrapper over `quick_xml::Writer` writing into memory (which cannot fail).
struct Xml {
    w: Writer<Vec<u8>>,
}

const WRITE: &str = "writing XML into memory cannot fail";

impl Xml {
    fn open(&mut self, tag: &str, attrs: &[(&str, &str)]) {
        let mut e = BytesStart::new(tag);
        e.extend_attributes(attrs.iter().copied());
        self.w.write_event(Event::Start(e)).expect(WRITE);
    }

    fn empty(&mut self, tag: &str, attrs: &[(&str, &str)]) {
        let mut e = BytesStart::new(tag);
        e.extend_attributes(attrs.iter().copied());
        self.w.write_event(Event::Empty(e)).expect(WRITE);
    }

    fn close(&mut self, tag: &str) {
        self.w.write_event(Event::End(BytesEnd::new(tag))).expect(WRITE);
    }
}

/// Generates the complete `modelDescription.xml` for `M`, without `generationDateAndTime` (the
/// committed copy).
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
/// If the model's table or constants are invalid ([`validate_model`]); the message lists every
/// problem. This is intended: the packager and the tests call this, so an invalid table fails early.
pub fn model_description_at<M: CoSimModel>(generation_date_and_time: Option<&str>) -> String {
    if let Err(errors) = validate_model::<M>() {
        panic!(
            "invalid variable table of FMU '{}':\n  - {}",
            M::MODEL_IDENTIFIER,
            errors.join("\n  - ")
        );
    }
    let vars = M::variables();
    let mut x = Xml {
        w: Writer::new_with_indent(Vec::new(), b' ', 2),
    };
    x.w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
        .expect(WRITE);

    let tool = generation_tool();
    let mut attrs = vec![
        ("fmiVersion", "2.0"),
        ("modelName", M::MODEL_IDENTIFIER),
        ("guid", M::GUID),
        ("description", M::DESCRIPTION),
    ];
    attrs.extend(package_metadata());
    attrs.push(("generationTool", &tool));
    if let Some(date) = generation_date_and_time {
        attrs.push(("generationDateAndTime", date));
    }
    attrs.extend([
        ("variableNamingConvention", "structured"),
        ("numberOfEventIndicators", "0"),
    ]);
    x.open("fmiModelDescription", &attrs);
    write_co_simulation::<M>(&mut x);
    write_unit_definitions(&mut x, vars);
    write_log_categories(&mut x);
    write_default_experiment::<M>(&mut x);
    write_model_variables(&mut x, vars);
    write_model_structure(&mut x, vars, M::DIRECT_FEEDTHROUGH, M::initial_dependencies);
    x.close("fmiModelDescription");

    let mut text = String::from_utf8(x.w.into_inner()).expect("quick-xml writes UTF-8");
    text.push('\n');
    text
}

fn write_co_simulation<M: CoSimModel>(x: &mut Xml) {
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
}

fn write_unit_definitions<M>(x: &mut Xml, vars: &[Variable<M>]) {
    // By name: the order does not depend on the table's (validation made same names alike).
    let units: BTreeMap<&str, Unit> = vars.iter().filter_map(|v| v.unit).map(|u| (u.name, u)).collect();
    if units.is_empty() {
        return;
    }
    x.open("UnitDefinitions", &[]);
    for u in units.into_values() {
        x.open("Unit", &[("name", u.name)]);
        let exps: Vec<(&str, String)> = u.base.iter().map(|(k, e)| (*k, e.to_string())).collect();
        let attrs: Vec<(&str, &str)> = exps.iter().map(|(k, e)| (*k, e.as_str())).collect();
        x.empty("BaseUnit", &attrs);
        if let Some((name, factor)) = u.display {
            x.empty("DisplayUnit", &[("name", name), ("factor", &real(factor))]);
        }
        x.close("Unit");
    }
    x.close("UnitDefinitions");
}

fn write_log_categories(x: &mut Xml) {
    x.open("LogCategories", &[]);
    for (name, description) in declared_categories() {
        x.empty("Category", &[("name", name), ("description", description)]);
    }
    x.close("LogCategories");
}

fn write_default_experiment<M: CoSimModel>(x: &mut Xml) {
    x.empty(
        "DefaultExperiment",
        &[
            ("startTime", &real(M::DEFAULT_START_TIME)),
            ("stopTime", &real(M::DEFAULT_STOP_TIME)),
            ("stepSize", &real(M::DEFAULT_STEP_SIZE)),
        ],
    );
}

fn write_model_variables<M>(x: &mut Xml, vars: &[Variable<M>]) {
    x.open("ModelVariables", &[]);
    for (i, v) in vars.iter().enumerate() {
        x.w.write_event(Event::Comment(quick_xml::events::BytesText::new(&format!(
            " index {} ",
            i + 1
        ))))
        .expect(WRITE);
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
        write_type_element(x, v);
        x.close("ScalarVariable");
    }
    x.close("ModelVariables");
}

/// The `<Real>`/`<Integer>`/`<Boolean>` child with unit, bounds and start.
fn write_type_element<M>(x: &mut Xml, v: &Variable<M>) {
    let mut owned: Vec<(&str, String)> = Vec::new();
    let tag = match v.access {
        Access::Real(_) => {
            if let Some(u) = v.unit {
                owned.push(("unit", u.name.to_owned()));
                if let Some((display, _)) = u.display {
                    owned.push(("displayUnit", display.to_owned()));
                }
            }
            if let Some(min) = v.min {
                owned.push(("min", real(min)));
            }
            if let Some(max) = v.max {
                owned.push(("max", real(max)));
            }
            "Real"
        }
        Access::Integer(_) => "Integer",
        Access::Boolean(_) => "Boolean",
        Access::String(_) => "String",
    };
    match v.start {
        Some(Start::Real(s)) => owned.push(("start", real(s))),
        Some(Start::Integer(s)) => owned.push(("start", s.to_string())),
        Some(Start::Boolean(s)) => owned.push(("start", s.to_string())),
        Some(Start::String(s)) => owned.push(("start", s.to_owned())),
        None => {}
    }
    let attrs: Vec<(&str, &str)> = owned.iter().map(|(k, s)| (*k, s.as_str())).collect();
    x.empty(tag, &attrs);
}

/// `<ModelStructure>` per spec 2.2.8:
/// - `<Outputs>`: every output, in index order. In Co-Simulation the knowns at a communication
///   point are the inputs: `dependencies=""` without direct feedthrough, else every input with
///   `dependenciesKind="dependent"` (the runtime cannot know a finer structure).
/// - `<InitialUnknowns>`: outputs with initial approx/calculated and calculated parameters, in
///   index order, with the model's [`CoSimModel::initial_dependencies`] where it states them, else
///   `dependencies` omitted (= may depend on every known; always correct).
fn write_model_structure<M>(
    x: &mut Xml,
    vars: &[Variable<M>],
    direct_feedthrough: bool,
    initial_dependencies: fn(&str) -> Option<&'static [&'static str]>,
) {
    let index_of = |i: usize| (i + 1).to_string();
    let inputs: Vec<String> = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Input)
        .map(|(i, _)| index_of(i))
        .collect();
    let (deps, kinds) = if direct_feedthrough {
        (inputs.join(" "), vec!["dependent"; inputs.len()].join(" "))
    } else {
        (String::new(), String::new())
    };
    x.open("ModelStructure", &[]);
    let outputs: Vec<usize> = (0..vars.len())
        .filter(|i| vars[*i].causality == Causality::Output)
        .collect();
    if !outputs.is_empty() {
        x.open("Outputs", &[]);
        for i in &outputs {
            let idx = index_of(*i);
            let mut attrs = vec![("index", idx.as_str()), ("dependencies", deps.as_str())];
            if !kinds.is_empty() {
                attrs.push(("dependenciesKind", kinds.as_str()));
            }
            x.empty("Unknown", &attrs);
        }
        x.close("Outputs");
    }
    let initial_unknowns: Vec<usize> = (0..vars.len()).filter(|i| is_initial_unknown(&vars[*i])).collect();
    if !initial_unknowns.is_empty() {
        x.open("InitialUnknowns", &[]);
        for i in initial_unknowns {
            let idx = index_of(i);
            match initial_dependencies(vars[i].name) {
                None => x.empty("Unknown", &[("index", &idx)]),
                Some(names) => {
                    let deps: Vec<String> = names
                        .iter()
                        .map(|n| {
                            let k = vars.iter().position(|v| v.name == *n);
                            index_of(k.unwrap_or_else(|| {
                                panic!("initial dependency {n:?} of {} is no variable", vars[i].name)
                            }))
                        })
                        .collect();
                    let kinds = vec!["dependent"; deps.len()].join(" ");
                    let deps = deps.join(" ");
                    let mut attrs = vec![("index", idx.as_str()), ("dependencies", deps.as_str())];
                    if !kinds.is_empty() {
                        attrs.push(("dependenciesKind", kinds.as_str()));
                    }
                    x.empty("Unknown", &attrs);
                }
            }
        }
        x.close("InitialUnknowns");
    }
    x.close("ModelStructure");
}

/// Spec 2.2.8 `<InitialUnknowns>` (no continuous states are exposed in Co-Simulation here).
fn is_initial_unknown<M>(v: &Variable<M>) -> bool {
    match v.causality {
        Causality::Output => matches!(effective_initial(v), Some(Initial::Approx | Initial::Calculated)),
        Causality::CalculatedParameter => true,
        _ => false,
    }
}
