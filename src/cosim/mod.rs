//! The import side: a small FMI 2.0 Co-Simulation master on the `fmi` crate (libloading beneath).
//!
//! - [`bundled`]: the shipped scenarios, and the rule that a bare name (`paper-simulation`) means one.
//! - [`library`]: the FMU archives this process loaded, each unpacked and loaded once (by content digest).
//! - [`slave`]: one instance of a loaded `.fmu`, with its variables looked up by name.
//! - [`structure`]: what an FMU's outputs depend on (`<ModelStructure>`), read from its XML.
//! - [`master`]: slaves wired output → input by name, external signals, the canonical fixed-step loop.
//! - [`scenario`]: scenario files (TOML) → the model's typed scenario → a master wired for our two FMUs.
//! - [`run`]: one run through the FMUs and Table 2's indices of it.
//! - [`output`]: CSV time series and PNG plots of a run.
//! - [`batch`]: parameter sweeps and seeded Monte Carlo runs in parallel (rayon), one metrics row per run.
//! - [`campaign`]: campaign files (base scenario + what varies), shared by `batch` and the Python bindings.
//! - [`fmu_log`]: the FMUs' messages captured per thread, for the error of a failed run.
//!
//! It is the engine of the main command and of the Rust system tests, not a second copy of the model:
//! everything it simulates comes from the `.fmu` files.

pub mod batch;
pub mod bundled;
pub mod campaign;
pub mod fmu_log;
pub mod library;
pub mod master;
pub mod output;
pub mod run;
pub mod scenario;
pub mod slave;
pub mod structure;

use thiserror::Error;

/// How an FMU call failed, in words every FMI version shares (FMI 2.0's and 3.0's status codes
/// beyond OK and Warning, which pass).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// The FMU could not do what was asked (e.g. a step past gimbal lock) and stays usable.
    Discard,
    Error,
    Fatal,
}

impl Status {
    pub fn name(self) -> &'static str {
        match self {
            Status::Discard => "Discard",
            Status::Error => "Error",
            Status::Fatal => "Fatal",
        }
    }
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl From<fmi::fmi2::Fmi2Error> for Status {
    fn from(e: fmi::fmi2::Fmi2Error) -> Self {
        match e {
            fmi::fmi2::Fmi2Error::Discard => Status::Discard,
            fmi::fmi2::Fmi2Error::Fatal => Status::Fatal,
            _ => Status::Error,
        }
    }
}

impl CosimError {
    /// The error itself, without the partial results of a [`CosimError::Stopped`] run.
    pub fn cause(&self) -> &CosimError {
        match self {
            CosimError::Stopped { error, .. } => error.cause(),
            e => e,
        }
    }
}

/// Anything that can go wrong while loading, wiring or running FMUs.
#[derive(Debug, Error)]
pub enum CosimError {
    #[error("cannot load FMU {path}: {source}")]
    Load { path: String, source: fmi::Error },
    /// A modelDescription.xml the master reads itself (its `ModelStructure`) is unreadable or wrong.
    #[error("FMU {path}: {message}")]
    Description { path: String, message: String },
    #[error("FMU {fmu} has no variable named {name:?}")]
    UnknownVariable { fmu: String, name: String },
    #[error("variable {fmu}.{name} is {actual}, not {expected}")]
    WrongVariable {
        fmu: String,
        name: String,
        actual: String,
        expected: &'static str,
    },
    #[error("{fmu}: {call} failed at t = {t} s: {status}")]
    Fmi {
        fmu: String,
        call: &'static str,
        t: f64,
        status: Status,
    },
    /// A run that stopped at `error`, with what was recorded up to it (the steps that completed).
    #[error("{error}")]
    Stopped {
        error: Box<CosimError>,
        partial: Box<master::Recording>,
    },
    #[error("no FMU instance named {0:?} in this master")]
    UnknownSlave(String),
    #[error("{0}")]
    Wiring(String),
    #[error("scenario {path}: {message}")]
    Scenario { path: String, message: String },
    #[error("campaign {path}: {message}")]
    Campaign { path: String, message: String },
    #[error("{path}: {source}")]
    Io { path: String, source: std::io::Error },
}
