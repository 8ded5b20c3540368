//! The FMI 2.0 Co-Simulation state machine (spec section 4.2.4): the states an instance can be in and
//! which entry point is allowed in which state.
//!
//! `stepInProgress` is not modelled: this runtime never returns `fmi2Pending`
//! (`canRunAsynchronuously="false"`), so an instance is never in that state. `StepCanceled` is kept
//! for completeness but is unreachable for the same reason (`fmi2CancelStep` is unsupported).
//!
//! One deliberate deviation: `fmi2FreeInstance` is accepted in every state, `Fatal` included,
//! because releasing the instance's own memory is always safe and masters call it on every path.

use serde::{Deserialize, Serialize};

/// State of one instance in the FMI 2.0 Co-Simulation state machine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Phase {
    /// After `fmi2Instantiate` / `fmi2Reset`: parameters, inputs and the experiment may be set.
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    InitializationMode,
    /// Ready for the next `fmi2DoStep`.
    StepComplete,
    /// The last `fmi2DoStep` returned `fmi2Discard`; values may be read, an earlier FMU state may be
    /// restored (which brings the instance back to the restored state, e.g. `StepComplete`).
    StepFailed,
    /// Unreachable here (no asynchronous steps); kept to mirror the standard.
    StepCanceled,
    /// After `fmi2Terminate`.
    Terminated,
    /// A function returned `fmi2Error` because the *model* failed (or panicked). Only getters (for
    /// debugging), FMU-state functions, `fmi2Reset` and `fmi2FreeInstance` remain allowed.
    Error,
    /// The instance cannot be used any more; only `fmi2FreeInstance` is accepted.
    Fatal,
}

impl Phase {
    /// Every phase, in declaration order (used to list allowed phases in messages).
    pub const ALL: [Phase; 8] = [
        Phase::Instantiated,
        Phase::InitializationMode,
        Phase::StepComplete,
        Phase::StepFailed,
        Phase::StepCanceled,
        Phase::Terminated,
        Phase::Error,
        Phase::Fatal,
    ];

    /// The bit of this phase in a [`Func::allowed`] mask.
    pub const fn bit(self) -> u16 {
        1 << self as u16
    }
}

const INST: u16 = Phase::Instantiated.bit();
const INIT: u16 = Phase::InitializationMode.bit();
const COMPLETE: u16 = Phase::StepComplete.bit();
const FAILED: u16 = Phase::StepFailed.bit();
const CANCELED: u16 = Phase::StepCanceled.bit();
const TERMINATED: u16 = Phase::Terminated.bit();
const ERROR: u16 = Phase::Error.bit();
const FATAL: u16 = Phase::Fatal.bit();

/// Every state except `Fatal`.
const NOT_FATAL: u16 = INST | INIT | COMPLETE | FAILED | CANCELED | TERMINATED | ERROR;
/// States in which values may be read (`fmi2Get*`).
const READABLE: u16 = INIT | COMPLETE | FAILED | CANCELED | TERMINATED | ERROR;
/// States in which values may be written (`fmi2Set*`); which variables depends on the state.
const WRITABLE: u16 = INST | INIT | COMPLETE;

/// An FMI 2.0 entry point that operates on an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Func {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

impl Func {
    /// The C name of the entry point, used in every log message.
    pub const fn name(self) -> &'static str {
        match self {
            Func::SetDebugLogging => "fmi2SetDebugLogging",
            Func::FreeInstance => "fmi2FreeInstance",
            Func::SetupExperiment => "fmi2SetupExperiment",
            Func::EnterInitializationMode => "fmi2EnterInitializationMode",
            Func::ExitInitializationMode => "fmi2ExitInitializationMode",
            Func::Terminate => "fmi2Terminate",
            Func::Reset => "fmi2Reset",
            Func::GetReal => "fmi2GetReal",
            Func::GetInteger => "fmi2GetInteger",
            Func::GetBoolean => "fmi2GetBoolean",
            Func::GetString => "fmi2GetString",
            Func::SetReal => "fmi2SetReal",
            Func::SetInteger => "fmi2SetInteger",
            Func::SetBoolean => "fmi2SetBoolean",
            Func::SetString => "fmi2SetString",
            Func::GetFMUstate => "fmi2GetFMUstate",
            Func::SetFMUstate => "fmi2SetFMUstate",
            Func::FreeFMUstate => "fmi2FreeFMUstate",
            Func::SerializedFMUstateSize => "fmi2SerializedFMUstateSize",
            Func::SerializeFMUstate => "fmi2SerializeFMUstate",
            Func::DeSerializeFMUstate => "fmi2DeSerializeFMUstate",
            Func::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Func::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Func::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Func::DoStep => "fmi2DoStep",
            Func::CancelStep => "fmi2CancelStep",
            Func::GetStatus => "fmi2GetStatus",
            Func::GetRealStatus => "fmi2GetRealStatus",
            Func::GetIntegerStatus => "fmi2GetIntegerStatus",
            Func::GetBooleanStatus => "fmi2GetBooleanStatus",
            Func::GetStringStatus => "fmi2GetStringStatus",
        }
    }

    /// Bit mask of the phases in which this function may be called (spec table in 4.2.4).
    pub const fn allowed(self) -> u16 {
        match self {
            Func::FreeInstance => NOT_FATAL | FATAL,
            Func::SetDebugLogging | Func::Reset => NOT_FATAL,
            Func::SetupExperiment | Func::EnterInitializationMode => INST,
            Func::ExitInitializationMode => INIT,
            Func::Terminate => COMPLETE | FAILED,
            Func::GetReal | Func::GetInteger | Func::GetBoolean | Func::GetString => READABLE,
            Func::SetReal | Func::SetInteger | Func::SetBoolean | Func::SetString => WRITABLE,
            Func::GetFMUstate
            | Func::SetFMUstate
            | Func::FreeFMUstate
            | Func::SerializedFMUstateSize
            | Func::SerializeFMUstate
            | Func::DeSerializeFMUstate => NOT_FATAL,
            Func::GetDirectionalDerivative => READABLE,
            Func::SetRealInputDerivatives => WRITABLE,
            Func::GetRealOutputDerivatives => COMPLETE | FAILED | CANCELED | TERMINATED | ERROR,
            Func::DoStep => COMPLETE,
            // Only allowed while a step is pending, which never happens here.
            Func::CancelStep => 0,
            Func::GetStatus
            | Func::GetRealStatus
            | Func::GetIntegerStatus
            | Func::GetBooleanStatus
            | Func::GetStringStatus => COMPLETE | FAILED | CANCELED | TERMINATED,
        }
    }

    /// Whether this function may be called in `phase`.
    pub const fn is_allowed_in(self, phase: Phase) -> bool {
        self.allowed() & phase.bit() != 0
    }

    /// Human-readable list of the phases in which this function is allowed, for error messages.
    pub fn allowed_list(self) -> String {
        let names: Vec<String> = Phase::ALL
            .iter()
            .filter(|p| self.is_allowed_in(**p))
            .map(|p| format!("{p:?}"))
            .collect();
        if names.is_empty() {
            "none (asynchronous stepping is not supported)".to_owned()
        } else {
            names.join(", ")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn do_step_only_in_step_complete() {
        for p in Phase::ALL {
            assert_eq!(Func::DoStep.is_allowed_in(p), p == Phase::StepComplete, "{p:?}");
        }
    }

    #[test]
    fn error_state_allows_reset_free_get_and_fmu_state_only() {
        let allowed: Vec<Func> = [
            Func::Reset,
            Func::FreeInstance,
            Func::GetReal,
            Func::SetFMUstate,
            Func::DoStep,
            Func::SetReal,
            Func::Terminate,
        ]
        .into_iter()
        .filter(|f| f.is_allowed_in(Phase::Error))
        .collect();
        assert_eq!(
            allowed,
            vec![Func::Reset, Func::FreeInstance, Func::GetReal, Func::SetFMUstate]
        );
    }

    #[test]
    fn fatal_allows_only_free_instance() {
        let n = [Func::FreeInstance, Func::Reset, Func::GetReal, Func::SetFMUstate]
            .iter()
            .filter(|f| f.is_allowed_in(Phase::Fatal))
            .count();
        assert_eq!(n, 1);
        assert!(Func::FreeInstance.is_allowed_in(Phase::Fatal));
    }

    #[test]
    fn setters_allowed_before_initialization() {
        assert!(Func::SetReal.is_allowed_in(Phase::Instantiated));
        assert!(Func::SetReal.is_allowed_in(Phase::InitializationMode));
        assert!(Func::SetReal.is_allowed_in(Phase::StepComplete));
        assert!(!Func::SetReal.is_allowed_in(Phase::StepFailed));
        assert!(!Func::GetReal.is_allowed_in(Phase::Instantiated));
    }
}
