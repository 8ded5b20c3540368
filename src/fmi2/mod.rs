//! The generic FMI 2.0 Co-Simulation export runtime. Knows nothing of quadrotors.
//!
//! An FMU adapter implements [`contract::CoSimModel`]; a cdylib crate then exports it with
//! [`export_fmi2!`](crate::export_fmi2), and the packager writes its XML with
//! [`description::model_description`].
//!
//! | module | job |
//! |---|---|
//! | [`contract`] | the model contract: `CoSimModel`, the variable table types |
//! | [`ffi`] | generic bodies of every `fmi2…` entry point |
//! | `export` | the `export_fmi2!` macro emitting the `extern "C"` symbols |
//! | `guard` | instance check, state check, array-argument checks, failure → status + log |
//! | `panic` | panic containment: a panic hook that prints nothing, its message routed to the logger |
//! | [`instance`] | one instance: model, logger, runtime state |
//! | `handle` | the cells behind instance and FMU-state pointers: a cookie check rejects NULL, stale and foreign ones |
//! | [`state`] | the FMI 2.0 CS state machine (which call is allowed when) |
//! | [`logger`] | logging through the master's callback, log categories |
//! | [`values`] | the one value path: each model type's table, built once; every get/set is checked and applied there |
//! | [`fmu_state`] | FMU state snapshots and their versioned, checksummed byte format |
//! | [`rules`] | the spec's causality/variability/initial rules |
//! | [`validate`] | variable table validation |
//! | [`description`] | `modelDescription.xml` generation |
//!
//! Status mapping, in short: bad arguments or call order → `fmi2Error`, logged, instance unchanged;
//! something the FMU cannot provide (a status kind) → `fmi2Discard`, logged, instance unchanged;
//! model errors, panics and non-finite outputs → `fmi2Error` and state `Error`; a discarded step →
//! `fmi2Discard` and state `StepFailed` (recoverable with `fmi2SetFMUstate`).

pub mod contract;

pub mod description;
mod export;
pub mod ffi;
pub mod fmu_state;
mod guard;
mod handle;
pub mod instance;
pub mod logger;
mod panic;
pub mod rules;
pub mod state;
pub mod validate;
pub mod values;

pub use description::{model_description, model_description_at};
pub use validate::{validate_model, validate_variables};
