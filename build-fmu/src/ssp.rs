//! `dist/<name>.ssp`: the committed system `ssp/SystemStructure.ssd` (SSP 1.0) zipped with the FMUs it
//! names under `resources/`. Before packing, the system is checked against the FMUs' variable tables:
//! every component's source is one of the packaged FMUs, every connector is a variable of that FMU
//! with the matching causality, every connection runs from an output connector to an input connector,
//! and every input is fed exactly once.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use quadrotor_fmu::fmi::contract::{Causality, CoSimModel};
use quick_xml::events::Event;
use quick_xml::{Reader, XmlVersion};

use crate::package;

/// The (name, causality) of every variable of FMU `M`, for the connector checks.
pub fn interface<M: CoSimModel>() -> (&'static str, Vec<(&'static str, Causality)>) {
    (
        M::MODEL_IDENTIFIER,
        M::variables().iter().map(|v| (v.name, v.causality)).collect(),
    )
}

#[derive(Debug, Default)]
struct Component {
    fmu: String,
    /// Connector name → kind ("input" / "output").
    connectors: HashMap<String, String>,
}

/// A connection: start element, start connector, end element, end connector.
type Connection = [String; 4];

/// The components (by name) and connections of an SSD.
fn read_ssd(text: &str) -> Result<(HashMap<String, Component>, Vec<Connection>), String> {
    let mut reader = Reader::from_str(text);
    let (mut components, mut connections) = (HashMap::new(), Vec::new());
    let mut current: Option<String> = None;
    loop {
        let event = reader.read_event().map_err(|e| format!("XML error: {e}"))?;
        let (start, closes) = match &event {
            Event::Start(e) => (e, false),
            Event::Empty(e) => (e, true),
            Event::End(e) if e.local_name().into_inner() == "Component" => {
                current = None;
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let attrs: HashMap<String, String> = start
            .attributes()
            .filter_map(Result::ok)
            .map(|a| {
                let key = a.key.local_name().into_inner().to_owned();
                (
                    key,
                    a.normalized_value(XmlVersion::default())
                        .map(|v| v.into_owned())
                        .unwrap_or_default(),
                )
            })
            .collect();
        let get = |k: &str| attrs.get(k).cloned().ok_or_else(|| format!("an element lacks `{k}`"));
        match start.local_name().into_inner() {
            "Component" => {
                let name = get("name")?;
                let source = get("source")?;
                let fmu = source
                    .strip_prefix("resources/")
                    .and_then(|s| s.strip_suffix(".fmu"))
                    .ok_or_else(|| format!("component {name}: source {source:?} is not resources/<Name>.fmu"))?;
                components.insert(
                    name.clone(),
                    Component {
                        fmu: fmu.to_owned(),
                        ..Default::default()
                    },
                );
                if !closes {
                    current = Some(name);
                }
            }
            "Connector" => {
                let owner = current.as_ref().ok_or("a connector outside a component")?;
                let c = components.get_mut(owner).expect("inserted above");
                c.connectors.insert(get("name")?, get("kind")?);
            }
            "Connection" => connections.push([
                get("startElement")?,
                get("startConnector")?,
                get("endElement")?,
                get("endConnector")?,
            ]),
            _ => {}
        }
    }
    Ok((components, connections))
}

/// Checks `ssd` against the FMUs' interfaces; returns the FMU names it uses.
pub fn check(ssd: &str, interfaces: &[(&str, Vec<(&str, Causality)>)]) -> Result<Vec<String>, String> {
    let (components, connections) = read_ssd(ssd)?;
    for (name, c) in &components {
        let (_, vars) = interfaces
            .iter()
            .find(|(id, _)| *id == c.fmu)
            .ok_or_else(|| format!("component {name}: {} is not one of the packaged FMUs", c.fmu))?;
        for (connector, kind) in &c.connectors {
            let causality = vars
                .iter()
                .find(|(v, _)| v == connector)
                .map(|(_, c)| *c)
                .ok_or_else(|| format!("component {name}: {} has no variable {connector}", c.fmu))?;
            let expected = match causality {
                Causality::Input => "input",
                Causality::Output => "output",
                _ => "parameter",
            };
            if kind != expected {
                return Err(format!(
                    "component {name}: connector {connector} is {kind}, the variable is {expected}"
                ));
            }
        }
    }
    let kind = |element: &str, connector: &str| -> Result<String, String> {
        components
            .get(element)
            .and_then(|c| c.connectors.get(connector))
            .cloned()
            .ok_or_else(|| format!("connection names {element}.{connector}, which is not a connector"))
    };
    let mut fed: HashMap<(String, String), usize> = HashMap::new();
    for [se, sc, ee, ec] in &connections {
        if kind(se, sc)? != "output" || kind(ee, ec)? != "input" {
            return Err(format!(
                "connection {se}.{sc} -> {ee}.{ec} must run from an output to an input"
            ));
        }
        *fed.entry((ee.clone(), ec.clone())).or_default() += 1;
    }
    for (name, c) in &components {
        for (connector, kind) in &c.connectors {
            let n = fed.get(&(name.clone(), connector.clone())).copied().unwrap_or(0);
            if kind == "input" && n != 1 {
                return Err(format!(
                    "input {name}.{connector} is fed by {n} connections, not exactly one"
                ));
            }
        }
    }
    let mut fmus: Vec<String> = components.values().map(|c| c.fmu.clone()).collect();
    fmus.sort();
    fmus.dedup();
    Ok(fmus)
}

/// Checks `root/ssp/SystemStructure.ssd` and writes `out/<name>.ssp` with the FMUs from `out/`.
pub fn write(
    root: &Path,
    out: &Path,
    name: &str,
    interfaces: &[(&str, Vec<(&str, Causality)>)],
) -> Result<PathBuf, String> {
    let source = root.join("ssp").join("SystemStructure.ssd");
    let ssd = std::fs::read_to_string(&source).map_err(|e| format!("{}: {e}", source.display()))?;
    let fmus = check(&ssd, interfaces).map_err(|e| format!("{}: {e}", source.display()))?;
    let mut entries = vec![("SystemStructure.ssd".to_owned(), ssd.into_bytes())];
    for fmu in fmus {
        let path = out.join(format!("{fmu}.fmu"));
        let bytes = std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        entries.push((format!("resources/{fmu}.fmu"), bytes));
    }
    let ssp = out.join(format!("{name}.ssp"));
    package::write_zip(&ssp, entries)?;
    Ok(ssp)
}

#[cfg(test)]
mod tests {
    use super::*;
    use quadrotor_fmu::fmus::{AttitudeReference, QuadrotorAttitude, UsdeSmcController, WindDisturbance};

    fn interfaces() -> Vec<(&'static str, Vec<(&'static str, Causality)>)> {
        vec![
            interface::<QuadrotorAttitude>(),
            interface::<UsdeSmcController>(),
            interface::<AttitudeReference>(),
            interface::<WindDisturbance>(),
        ]
    }

    fn committed() -> String {
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../ssp/SystemStructure.ssd")).unwrap()
    }

    #[test]
    fn the_committed_system_matches_the_fmus() {
        let fmus = check(&committed(), &interfaces()).unwrap();
        assert_eq!(
            fmus,
            [
                "AttitudeReference",
                "QuadrotorAttitude",
                "UsdeSmcController",
                "WindDisturbance"
            ]
        );
    }

    #[test]
    fn broken_systems_are_refused_with_the_reason() {
        let ssd = committed();
        let err = |s: String| check(&s, &interfaces()).unwrap_err();
        let e = err(ssd.replace(
            r#"name="psi_ref_ddot" kind="output""#,
            r#"name="psi_ref_dddot" kind="output""#,
        ));
        assert!(e.contains("AttitudeReference has no variable psi_ref_dddot"), "{e}");
        let e = err(ssd.replace(
            r#"<ssd:Connection startElement="wind" startConnector="D_y" endElement="plant" endConnector="D_y"/>"#,
            "",
        ));
        assert!(e.contains("input plant.D_y is fed by 0 connections"), "{e}");
        let e = err(ssd.replace("resources/WindDisturbance.fmu", "resources/Gusts.fmu"));
        assert!(e.contains("Gusts is not one of the packaged FMUs"), "{e}");
    }
}
