//! The scenarios shipped with the project, and the one rule for naming one.
//!
//! A scenario reference without a folder and without an extension (`"paper-simulation"`) names a
//! bundled scenario: `<scenario dir>/<name>.toml`. Anything else is a file path, relative to whatever
//! names it (the working directory for a command-line argument, the campaign file's folder for a
//! campaign's `scenario`). The scenario dir is the checkout's `scenarios/` unless the distribution
//! that ships them says otherwise once per process (the Python wheel points it at its own copy).

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use super::CosimError;

static SCENARIO_DIR: OnceLock<PathBuf> = OnceLock::new();

/// Points bundled names at `dir` for this process; `false` (and no change) if already fixed.
pub fn set_scenario_dir(dir: PathBuf) -> bool {
    SCENARIO_DIR.set(dir).is_ok()
}

/// Where bundled scenarios are: as set by [`set_scenario_dir`], else the checkout's `scenarios/`.
pub fn scenario_dir() -> &'static Path {
    SCENARIO_DIR.get_or_init(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios"))
}

/// Whether `reference` names a bundled scenario rather than a file.
pub fn is_name(reference: &str) -> bool {
    !reference.is_empty()
        && !reference.contains(['/', '\\'])
        && Path::new(reference).extension().is_none()
        && reference != "."
        && reference != ".."
}

/// The names of the bundled scenarios, sorted.
pub fn names() -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(scenario_dir())
        .into_iter()
        .flatten()
        .flatten()
        .filter_map(|e| {
            let p = e.path();
            match p.extension() {
                Some(ext) if ext == "toml" => Some(p.file_stem()?.to_string_lossy().into_owned()),
                _ => None,
            }
        })
        .collect();
    names.sort();
    names
}

/// The file `reference` stands for: a bundled scenario by name, else `relative_to.join(reference)`.
/// A name that is not bundled is an error listing the bundled ones.
pub fn resolve(reference: &str, relative_to: &Path) -> Result<PathBuf, CosimError> {
    if !is_name(reference) {
        return Ok(relative_to.join(reference));
    }
    let path = scenario_dir().join(format!("{reference}.toml"));
    if path.is_file() {
        return Ok(path);
    }
    Err(CosimError::Scenario {
        path: reference.to_owned(),
        message: format!(
            "no bundled scenario of that name in {} (bundled: {}); a file needs a folder or the .toml extension",
            scenario_dir().display(),
            names().join(", ")
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_paths_apart() {
        for name in ["paper-simulation", "noise-4ms", "x"] {
            assert!(is_name(name), "{name}");
        }
        for path in [
            "paper-simulation.toml",
            "./paper-simulation",
            "scenarios/x",
            "a\\b",
            "",
            ".",
            "..",
        ] {
            assert!(!is_name(path), "{path}");
        }
    }

    #[test]
    fn a_bundled_name_is_the_checkouts_file_and_a_path_stays_relative() {
        let p = resolve("paper-simulation", Path::new("/elsewhere")).unwrap();
        assert_eq!(
            p,
            Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper-simulation.toml")
        );
        assert!(p.is_file());
        let q = resolve("../scenarios/paper-simulation.toml", Path::new("/a/campaigns")).unwrap();
        assert_eq!(q, Path::new("/a/campaigns/../scenarios/paper-simulation.toml"));
        assert!(names().contains(&"paper-experiment".to_string()), "{:?}", names());
    }

    #[test]
    fn an_unknown_name_lists_the_bundled_ones() {
        let e = resolve("paper-simulaton", Path::new(".")).unwrap_err().to_string();
        assert!(e.contains("scenario paper-simulaton: no bundled scenario"), "{e}");
        assert!(e.contains("paper-simulation, paper-simulation-theta0-neg-roll"), "{e}");
    }
}
