//! One FMU instance: the model value, the master's callbacks, and the runtime's bookkeeping.
//!
//! Everything an instance needs lives here. `fmi2Instantiate` puts an [`Instance`] into a
//! [`super::handle::Cell`] and hands the cell's address to the master as its `fmi2Component`.

use serde::{Deserialize, Serialize};

use super::contract::{Access, CoSimModel, ModelError, Start, Text};
use super::logger::Logger;
use super::rules::is_settable;
use super::state::Phase;
use super::values::{non_finite_outputs, Kind, Table};

/// A 64-bit FNV-1a hash, used to tag instances and FMU states with the model's GUID.
pub const fn fnv1a(bytes: &[u8]) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    let mut i = 0;
    while i < bytes.len() {
        hash ^= bytes[i] as u64;
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
        i += 1;
    }
    hash
}

/// The part of the runtime's state that belongs to the FMU state (saved by `fmi2GetFMUstate`,
/// serialized with the model).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RuntimeState {
    /// Where the instance is in the FMI state machine.
    pub phase: Phase,
    /// The current communication point (the time the model is at).
    pub time: f64,
    /// `startTime` of `fmi2SetupExperiment`.
    pub start_time: f64,
    /// `stopTime` of `fmi2SetupExperiment`, if defined.
    pub stop_time: Option<f64>,
    /// An input or parameter was set since the outputs were last recomputed.
    pub outputs_stale: bool,
    /// The status the last `fmi2DoStep` returned (for `fmi2GetStatus(fmi2DoStepStatus)`).
    pub last_step_status: u32,
}

impl RuntimeState {
    /// The state right after `fmi2Instantiate` / `fmi2Reset`.
    pub fn new() -> RuntimeState {
        RuntimeState {
            phase: Phase::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            outputs_stale: true,
            last_step_status: fmi_sys::fmi2::fmi2Status_fmi2OK,
        }
    }
}

impl Default for RuntimeState {
    fn default() -> Self {
        RuntimeState::new()
    }
}

/// A live FMU instance, handed to the master inside a [`super::handle::Cell`] whose cookie is
/// [`Instance::TAG`].
pub struct Instance<M: CoSimModel> {
    /// The master's logger, environment, instance name and log category switches.
    pub logger: Logger,
    /// The model value (parameters, inputs, states, outputs).
    pub model: M,
    /// State machine, time, experiment.
    pub rt: RuntimeState,
    /// The value table of `M` (shared by all its instances).
    pub table: &'static Table<M>,
    /// The texts the last `fmi2GetString` handed out (they must outlive the call).
    pub(crate) strings: Vec<std::ffi::CString>,
    /// `fmuResourceLocation` as given (NULL or empty → `None`).
    pub resource_location: Option<String>,
}

impl<M: CoSimModel> Instance<M> {
    /// The cookie of a live instance of model `M`.
    pub const TAG: u64 = fnv1a(M::GUID.as_bytes()) ^ 0x4649_4e53_5441_4e43; // "FINSTANC"

    /// A new instance in state `Instantiated`, with the table's start values applied.
    pub fn new(logger: Logger, table: &'static Table<M>, resource_location: Option<String>) -> Self {
        Instance {
            logger,
            model: fresh_model::<M>(),
            rt: RuntimeState::new(),
            table,
            strings: Vec::new(),
            resource_location,
        }
    }

    /// Back to `Instantiated` with start values (fmi2Reset). Logging settings are kept.
    pub fn reset(&mut self) {
        self.model = fresh_model::<M>();
        self.rt = RuntimeState::new();
    }

    /// Recomputes the outputs if they are stale (an input they depend on or a parameter was set, or
    /// a step was taken, since the last recomputation), and checks that every Real output is finite.
    ///
    /// A failure (the model's error, or non-finite outputs — a `ModelError::Error` naming the
    /// variables) puts the previous outputs back ([`CoSimModel::save_outputs`]) and leaves them
    /// marked stale, so a failed `fmi2Get*` has no side effect and the next read or step retries
    /// (and reports) it. No value computed by a failed update is ever handed to a master.
    pub fn refresh_outputs(&mut self) -> Result<(), ModelError> {
        self.refresh_outputs_at(self.rt.time)
    }

    /// [`Instance::refresh_outputs`] for communication point `t`.
    #[inline]
    fn refresh_outputs_at(&mut self, t: f64) -> Result<(), ModelError> {
        if self.rt.outputs_stale {
            let saved = self.model.save_outputs();
            if let Err(e) = self.model.update_outputs(t).and_then(|()| self.check_outputs()) {
                self.model.restore_outputs(saved);
                return Err(e);
            }
            self.rt.outputs_stale = false;
        }
        Ok(())
    }

    /// Recomputes and checks the outputs unconditionally (after initialisation).
    pub fn recompute_and_check_outputs(&mut self) -> Result<(), ModelError> {
        self.rt.outputs_stale = true;
        self.refresh_outputs()
    }

    /// Brings the outputs up to date after a successful `do_step`.
    ///
    /// - Without direct feedthrough the outputs are functions of the states (and of time) only: they are
    ///   recomputed and checked now, so a step that leaves them non-finite fails itself.
    /// - With direct feedthrough they also depend on the inputs, which the master normally sets
    ///   before reading them again: recomputing them now with the old inputs would be thrown away.
    ///   The values the step itself wrote are checked now (a state-like output that became
    ///   non-finite fails the step), and the outputs are marked stale, so the next `fmi2Get*` or
    ///   `fmi2DoStep` evaluates them with the inputs current by then (and reports a failure there).
    ///
    /// `end` is the communication point the step reached (t + h).
    pub fn outputs_after_step(&mut self, end: f64) -> Result<(), ModelError> {
        self.rt.outputs_stale = true;
        if M::DIRECT_FEEDTHROUGH {
            self.check_outputs()
        } else {
            self.refresh_outputs_at(end)
        }
    }

    /// One `fmi2SetReal`/`fmi2SetInteger`/`fmi2SetBoolean` call of `func`: every value checked by the
    /// table ([`Table::check`]), then all applied through [`Instance::set_values`]. A function of its
    /// own, so that its two loops keep their pointers in registers.
    #[inline(never)]
    pub fn set<K: Kind>(
        &mut self,
        func: &str,
        vrs: &[u32],
        values: &[K::C],
    ) -> Result<fmi_sys::fmi2::fmi2Status, String> {
        let table = self.table;
        let parameter = table.check::<K>(self.rt.phase, vrs, values)?;
        self.set_values(func, parameter, |model| table.apply::<K>(model, vrs, values))
    }

    /// Applies a set that passed its checks: `apply` writes the values, `parameter` (from the
    /// check) says whether a parameter is among them. Setting values marks the outputs stale when
    /// they may depend on them: parameters always, inputs only for a model with direct feedthrough.
    /// Parameters set while the model runs (state `StepComplete`, where only tunable ones pass the
    /// check) are tuning: the model's [`CoSimModel::tuned`] hook validates them, and a refusal puts
    /// the model and the staleness flag back as they were (`Err`); warnings are logged under `func`
    /// (`fmi2Warning` is then the status). Only tuning takes a backup of the model.
    pub fn set_values(
        &mut self,
        func: &str,
        parameter: bool,
        apply: impl FnOnce(&mut M),
    ) -> Result<fmi_sys::fmi2::fmi2Status, String> {
        let tuning = parameter && self.rt.phase == Phase::StepComplete;
        let backup = tuning.then(|| (self.model.clone(), self.rt.outputs_stale));
        apply(&mut self.model);
        if parameter || M::DIRECT_FEEDTHROUGH {
            self.rt.outputs_stale = true;
        }
        let Some((model, stale)) = backup else {
            return Ok(fmi_sys::fmi2::fmi2Status_fmi2OK);
        };
        match self.model.tuned() {
            Ok(warnings) if warnings.is_empty() => Ok(fmi_sys::fmi2::fmi2Status_fmi2OK),
            Ok(warnings) => {
                for w in &warnings {
                    self.logger.warning(&format!("{func}: {w}"));
                }
                Ok(fmi_sys::fmi2::fmi2Status_fmi2Warning)
            }
            Err(e) => {
                self.model = model;
                self.rt.outputs_stale = stale;
                Err(format!("tunable parameters rejected, previous values kept: {e}"))
            }
        }
    }

    /// `Err` naming the Real outputs that are not finite.
    #[inline]
    fn check_outputs(&self) -> Result<(), ModelError> {
        if self.table.outputs_finite(&self.model) {
            return Ok(());
        }
        Err(self.non_finite_outputs())
    }

    /// The error of [`Instance::check_outputs`].
    #[cold]
    #[inline(never)]
    fn non_finite_outputs(&self) -> ModelError {
        ModelError::Error(format!(
            "the model produced non-finite outputs: {}",
            non_finite_outputs(&self.model).join(", ")
        ))
    }
}

/// `M::default()` with the start value of every variable a master may set written into it.
pub fn fresh_model<M: CoSimModel>() -> M {
    let mut model = M::default();
    for var in M::variables().iter().filter(|v| is_settable(v)) {
        match (var.access, var.start) {
            (Access::Real(at), Some(Start::Real(x))) => at.set(&mut model, x),
            (Access::Integer(at), Some(Start::Integer(x))) => at.set(&mut model, x),
            (Access::Boolean(at), Some(Start::Boolean(x))) => at.set(&mut model, x),
            (Access::String(Text { set: Some(set), .. }), Some(Start::String(x))) => set(&mut model, x),
            // Type mismatches are rejected by table validation before any instance exists.
            _ => {}
        }
    }
    model
}
