//! What the project ships — its FMUs and its scenarios — and the one rule for finding each.
//!
//! **FMUs** (the main command, `batch` and the Python bindings alike): the directory given (`--fmu-dir`,
//! `fmu_dir=`), else `$QUADROTOR_FMU_DIR`, else the distribution's own (the Python wheel's copy, set
//! once per process), else the checkout's `dist/` (what `cargo build-fmu` writes). [`FmuDir`] says
//! which of these it is, so that a missing file is reported as what it is (`cargo build-fmu` is
//! the fix only for the checkout's `dist/`). In that directory FMU `<Name>` is `<Name>.fmu` as FMI
//! 2.0 and `fmi3/<Name>.fmu` as FMI 3.0 ([`fmu_file`]), as `cargo build-fmu` writes them.
//!
//! **Scenarios**: a reference without a folder and without an extension (`"paper-simulation"`) names
//! a bundled scenario: `<scenario dir>/<name>.toml`. Anything else is a file path, relative to
//! whatever names it (the working directory for a command-line argument, the campaign file's folder
//! for a campaign's `scenario`, the scenario's folder for its `base`). The scenario dir is the
//! checkout's `scenarios/` unless the distribution says otherwise (the wheel: its own copy).

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use super::{CosimError, FmiVersion};

static SCENARIO_DIR: OnceLock<PathBuf> = OnceLock::new();
static FMU_DIR: OnceLock<PathBuf> = OnceLock::new();

/// Where FMUs are looked for, and by which step of the rule.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FmuDir {
    pub path: PathBuf,
    pub from: FmuDirFrom,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmuDirFrom {
    /// `--fmu-dir` or `fmu_dir=`.
    Given,
    /// `$QUADROTOR_FMU_DIR`.
    Environment,
    /// The distribution's own copy ([`set_fmu_dir`]).
    Distribution,
    /// The checkout's `dist/`.
    Checkout,
}

/// The directory of the FMUs: `given`, else `$QUADROTOR_FMU_DIR`, else the distribution's, else the
/// checkout's `dist/`.
pub fn fmu_dir(given: Option<&Path>) -> FmuDir {
    let (path, from) = if let Some(p) = given {
        (p.to_path_buf(), FmuDirFrom::Given)
    } else if let Some(p) = std::env::var_os("QUADROTOR_FMU_DIR").filter(|p| !p.is_empty()) {
        (PathBuf::from(p), FmuDirFrom::Environment)
    } else if let Some(p) = FMU_DIR.get() {
        (p.clone(), FmuDirFrom::Distribution)
    } else {
        (checkout_dist(), FmuDirFrom::Checkout)
    };
    FmuDir { path, from }
}

/// The checkout's `dist/`, where `cargo build-fmu` writes the FMUs.
pub fn checkout_dist() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("dist")
}

/// The file of FMU `model` (e.g. `QuadrotorAttitude`) as FMI `version` in an FMU directory, relative
/// to it: `<model>.fmu` (FMI 2.0) or `fmi3/<model>.fmu` (FMI 3.0).
pub fn fmu_file_name(model: &str, version: FmiVersion) -> PathBuf {
    let file = PathBuf::from(format!("{model}.fmu"));
    match version {
        FmiVersion::V2 => file,
        FmiVersion::V3 => Path::new("fmi3").join(file),
    }
}

/// The file of FMU `model` as FMI `version` in the FMU directory `dir` ([`fmu_file_name`]).
pub fn fmu_file(dir: &Path, model: &str, version: FmiVersion) -> PathBuf {
    dir.join(fmu_file_name(model, version))
}

/// Points the FMUs' default at the distribution's own copy for this process (the Python wheel);
/// `false` (and no change) if already fixed.
pub fn set_fmu_dir(dir: PathBuf) -> bool {
    FMU_DIR.set(dir).is_ok()
}

impl FmuDir {
    /// Checks that every one of `files` exists; else says which is missing, where the directory came
    /// from, and the fix.
    pub fn check<'a>(&self, files: impl IntoIterator<Item = &'a Path>) -> Result<(), String> {
        let Some(missing) = files.into_iter().find(|f| !f.is_file()) else {
            return Ok(());
        };
        let why = match self.from {
            FmuDirFrom::Given => "the directory given",
            FmuDirFrom::Environment => "$QUADROTOR_FMU_DIR",
            FmuDirFrom::Distribution => "the installed package's FMUs",
            FmuDirFrom::Checkout => {
                "the checkout's dist/: run `cargo build-fmu`, or give the directory (--fmu-dir, $QUADROTOR_FMU_DIR)"
            }
        };
        Err(format!("{} is missing ({why})", missing.display()))
    }
}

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
    fn the_fmu_directory_rule_and_its_messages() {
        let given = fmu_dir(Some(Path::new("/x")));
        assert_eq!((given.path.as_path(), given.from), (Path::new("/x"), FmuDirFrom::Given));
        let e = given.check([Path::new("/x/QuadrotorAttitude.fmu")]).unwrap_err();
        assert_eq!(e, "/x/QuadrotorAttitude.fmu is missing (the directory given)");
        assert!(given
            .check([Path::new(env!("CARGO_MANIFEST_DIR")).join("Cargo.toml").as_path()])
            .is_ok());
        let default = fmu_dir(None);
        match std::env::var_os("QUADROTOR_FMU_DIR").filter(|v| !v.is_empty()) {
            Some(v) => assert_eq!(
                (default.path, default.from),
                (PathBuf::from(v), FmuDirFrom::Environment)
            ),
            None => {
                assert_eq!(
                    (default.path.clone(), default.from),
                    (checkout_dist(), FmuDirFrom::Checkout)
                );
                let e = default.check([default.path.join("Nope.fmu").as_path()]).unwrap_err();
                assert!(e.ends_with("(the checkout's dist/: run `cargo build-fmu`, or give the directory (--fmu-dir, $QUADROTOR_FMU_DIR))"), "{e}");
            }
        }
    }

    #[test]
    fn fmi3_archives_sit_in_their_own_folder_of_the_fmu_directory() {
        let dir = Path::new("/d");
        assert_eq!(
            fmu_file(dir, "WindDisturbance", FmiVersion::V2),
            Path::new("/d/WindDisturbance.fmu")
        );
        assert_eq!(
            fmu_file(dir, "WindDisturbance", FmiVersion::V3),
            Path::new("/d/fmi3/WindDisturbance.fmu")
        );
    }

    #[test]
    fn an_unknown_name_lists_the_bundled_ones() {
        let e = resolve("paper-simulaton", Path::new(".")).unwrap_err().to_string();
        assert!(e.contains("scenario paper-simulaton: no bundled scenario"), "{e}");
        assert!(e.contains("paper-simulation, paper-simulation-theta0-neg-roll"), "{e}");
    }
}
