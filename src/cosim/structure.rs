//! What an FMI 2.0 FMU's outputs depend on, from `<ModelStructure><Outputs>` of its modelDescription.xml,
//! read here because the `fmi` crate's schema turns an absent `dependencies` attribute ("depends on
//! every input", FMI 2.0 §2.2.8) and an empty one ("depends on no input") into the same empty list.
//! (Its FMI 3.0 schema keeps them apart, and names variables by value reference: [`super::fmi3`]
//! reads `<Output>` from it.)
//! The master uses it to set, in one `fmi2SetReal` after every slave has been read, the inputs that
//! no output it reads depends on.

use std::collections::HashMap;

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

/// The inputs one output depends on: `None` = every input (no `dependencies` attribute), else the
/// 1-based indices into `<ModelVariables>` of the variables listed.
pub type Dependencies = Option<Vec<usize>>;

/// `<Outputs>` of `xml`: output variable index (1-based, into `<ModelVariables>`) → its dependencies.
/// An output missing from the map was not listed (treat it as depending on every input).
pub fn output_dependencies(xml: &str) -> Result<HashMap<usize, Dependencies>, String> {
    let mut reader = Reader::from_str(xml);
    let (mut in_structure, mut in_outputs) = (false, false);
    let mut out = HashMap::new();
    loop {
        let event = reader
            .read_event()
            .map_err(|e| format!("modelDescription.xml at byte {}: {e}", reader.buffer_position()))?;
        match event {
            Event::Start(e) | Event::Empty(e) if in_outputs && e.local_name().as_ref() == "Unknown" => {
                let (index, deps) = unknown(&e)?;
                out.insert(index, deps);
            }
            Event::Start(e) => match e.local_name().as_ref() {
                "ModelStructure" => in_structure = true,
                "Outputs" if in_structure => in_outputs = true,
                _ => {}
            },
            Event::End(e) => match e.local_name().as_ref() {
                "ModelStructure" => in_structure = false,
                "Outputs" => in_outputs = false,
                _ => {}
            },
            Event::Eof => return Ok(out),
            _ => {}
        }
    }
}

/// `index` and `dependencies` of one `<Unknown>`.
fn unknown(e: &BytesStart) -> Result<(usize, Dependencies), String> {
    let attr = |name: &str| -> Result<Option<String>, String> {
        let a = e.try_get_attribute(name).map_err(|err| format!("<Unknown>: {err}"))?;
        Ok(a.map(|a| a.value.to_string()))
    };
    let number = |s: &str| {
        s.parse::<usize>()
            .ok()
            .filter(|i| *i > 0)
            .ok_or_else(|| format!("<Unknown>: {s:?} is not a variable index (1, 2, …)"))
    };
    let index = number(&attr("index")?.ok_or("<Unknown> without index")?)?;
    let deps = attr("dependencies")?
        .map(|list| list.split_whitespace().map(number).collect::<Result<Vec<_>, _>>())
        .transpose()?;
    Ok((index, deps))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn absent_empty_and_listed_dependencies_are_told_apart() {
        let xml = r#"<?xml version="1.0"?>
            <fmiModelDescription>
              <ModelVariables><ScalarVariable name="u"/></ModelVariables>
              <ModelStructure>
                <Outputs>
                  <Unknown index="4" dependencies=""/>
                  <Unknown index="5"/>
                  <Unknown index="6" dependencies="1 3" dependenciesKind="dependent dependent"></Unknown>
                </Outputs>
                <InitialUnknowns><Unknown index="7" dependencies="2"/></InitialUnknowns>
              </ModelStructure>
            </fmiModelDescription>"#;
        let deps = output_dependencies(xml).unwrap();
        assert_eq!(deps.len(), 3, "{deps:?}");
        assert_eq!(deps[&4], Some(vec![]));
        assert_eq!(deps[&5], None);
        assert_eq!(deps[&6], Some(vec![1, 3]));
        assert!(!deps.contains_key(&7), "initial unknowns are not outputs");
    }

    #[test]
    fn bad_indices_are_errors() {
        let bad = r#"<m><ModelStructure><Outputs><Unknown index="0"/></Outputs></ModelStructure></m>"#;
        assert!(output_dependencies(bad).unwrap_err().contains("not a variable index"));
        let bad =
            r#"<m><ModelStructure><Outputs><Unknown index="2" dependencies="1 x"/></Outputs></ModelStructure></m>"#;
        assert!(output_dependencies(bad).unwrap_err().contains("\"x\""));
    }
}
