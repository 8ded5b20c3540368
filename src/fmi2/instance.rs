//! One FMU instance: the model value, the master's callbacks, and the runtime's bookkeeping.
//!
//! Everything an instance needs lives here (no global mutable state). `fmi2Instantiate` boxes an
//! [`Instance`] and hands the raw pointer to the master as its `fmi2Component`.

use serde::{Deserialize, Serialize};

use super::logger::Logger;
use super::model::{Access, Causality, CoSimModel, ModelError, Start, Variability};
use super::reals::RealSlots;
use super::state::Phase;
use super::values::{non_finite_outputs, VarIndex};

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

/// The getter of a Real variable.
type RealGetter<M> = fn(&M) -> f64;

/// A live FMU instance. `#[repr(C)]` so that the tag is the first word, which lets every entry point
/// reject a pointer that is not an instance of this model (best effort, see [`Instance::TAG`]).
#[repr(C)]
pub struct Instance<M: CoSimModel> {
    tag: u64,
    /// The master's logger, environment, instance name and log category switches.
    pub logger: Logger,
    /// The model value (parameters, inputs, states, outputs).
    pub model: M,
    /// State machine, time, experiment.
    pub rt: RuntimeState,
    /// Value reference lookup.
    pub index: VarIndex,
    /// The getters of the Real outputs, for the finiteness check after every update.
    real_outputs: Box<[RealGetter<M>]>,
    /// The hot path of `fmi2GetReal` / `fmi2SetReal`.
    pub(crate) reals: RealSlots<M>,
    /// Whether the table has tunable parameters (else no set after initialisation is tuning).
    has_tunable: bool,
    /// The texts the last `fmi2GetString` handed out (they must outlive the call).
    pub(crate) strings: Vec<std::ffi::CString>,
    /// `fmuResourceLocation` as given (NULL or empty → `None`).
    pub resource_location: Option<String>,
    /// `visible` as given (this FMU has no GUI; recorded for completeness).
    pub visible: bool,
}

impl<M: CoSimModel> Instance<M> {
    /// Identifies a live instance of model `M`.
    pub const TAG: u64 = fnv1a(M::GUID.as_bytes()) ^ 0x4649_4e53_5441_4e43; // "FINSTANC"

    /// A new instance in state `Instantiated`, with the table's start values applied.
    pub fn new(logger: Logger, resource_location: Option<String>, visible: bool) -> Self {
        Instance {
            tag: Self::TAG,
            logger,
            model: fresh_model::<M>(),
            rt: RuntimeState::new(),
            index: VarIndex::build(M::variables()),
            real_outputs: M::variables()
                .iter()
                .filter(|v| v.causality == Causality::Output)
                .filter_map(|v| match v.access {
                    Access::Real { get, .. } => Some(get),
                    _ => None,
                })
                .collect(),
            reals: RealSlots::build(M::variables()),
            has_tunable: M::variables().iter().any(|v| v.variability == Variability::Tunable),
            strings: Vec::new(),
            resource_location,
            visible,
        }
    }

    /// Whether the tag is intact (the pointer really is a live instance of `M`).
    pub fn tag_ok(&self) -> bool {
        self.tag == Self::TAG
    }

    /// Clears the tag before the instance is freed, so a dangling pointer is more likely rejected.
    pub fn invalidate(&mut self) {
        self.tag = 0;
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

    /// Runs `set` (which writes values and says whether a parameter was among them), then, if that
    /// happened after initialisation, the model's [`CoSimModel::tuned`] hook. A refusal there puts
    /// the model and the staleness flag back as they were and becomes the returned `Err`; warnings
    /// are logged (`fmi2Warning` is then the status). `vrs` are the `ty` value references being
    /// set: a backup is taken only if they include parameters and the model is running (then only
    /// tunable parameters pass the checks); a model without tunable parameters pays one flag test.
    pub fn set_values(
        &mut self,
        func: &str,
        ty: super::values::VarType,
        vrs: &[u32],
        set: impl FnOnce(&mut Self) -> Result<bool, String>,
    ) -> Result<fmi_sys::fmi2::fmi2Status, String> {
        let tuning = self.has_tunable && self.rt.phase == Phase::StepComplete && self.any_parameter(ty, vrs);
        let backup = tuning.then(|| (self.model.clone(), self.rt.outputs_stale));
        let parameter = set(self)?;
        self.values_set(parameter);
        let (Some((model, stale)), true) = (backup, parameter) else {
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

    /// Whether any of `vrs` names a `ty` parameter.
    fn any_parameter(&self, ty: super::values::VarType, vrs: &[u32]) -> bool {
        let vars = M::variables();
        vrs.iter().any(|&vr| {
            self.index
                .find(ty, vr)
                .is_some_and(|row| vars[row].causality == Causality::Parameter)
        })
    }

    /// Setting values marks the outputs stale when they may depend on them: parameters always,
    /// inputs only for a model with direct feedthrough.
    pub fn values_set(&mut self, parameter: bool) {
        if parameter || M::DIRECT_FEEDTHROUGH {
            self.rt.outputs_stale = true;
        }
    }

    /// `Err` naming the Real outputs that are not finite.
    fn check_outputs(&self) -> Result<(), ModelError> {
        if self.real_outputs.iter().all(|get| get(&self.model).is_finite()) {
            return Ok(());
        }
        Err(ModelError::Error(format!(
            "the model produced non-finite outputs: {}",
            non_finite_outputs(&self.model).join(", ")
        )))
    }
}

/// `M::default()` with every table start value applied through its setter.
pub fn fresh_model<M: CoSimModel>() -> M {
    let mut model = M::default();
    for var in M::variables() {
        match (&var.access, var.start) {
            (Access::Real { set: Some(set), .. }, Some(Start::Real(x))) => set(&mut model, x),
            (Access::Integer { set: Some(set), .. }, Some(Start::Integer(x))) => set(&mut model, x),
            (Access::Boolean { set: Some(set), .. }, Some(Start::Boolean(x))) => set(&mut model, x),
            (Access::String { set: Some(set), .. }, Some(Start::String(x))) => set(&mut model, x),
            // No setter (outputs with initial=exact, constants): the model's Default provides the
            // value; type mismatches are rejected by table validation before any instance exists.
            _ => {}
        }
    }
    model
}
