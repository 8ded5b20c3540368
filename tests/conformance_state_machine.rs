//! FMI 2.0 Co-Simulation state machine conformance (spec section 4.2.4; issue #7, items 1 and 5) of
//! the REAL built shared libraries, driven through their C ABI.
//!
//! Every entry point is called in every reachable state of both FMUs; the expected table below is
//! written from the spec, independently of the runtime's own table. An illegal call must return
//! fmi2Error, log the function, the current state and the states it is allowed in, and leave the
//! instance unchanged (byte-identical serialized FMU state).

mod common;

use std::ptr::{null, null_mut};

use common::*;
use fmi_sys::fmi2::*;

/// The states a test can bring an instance into.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum S {
    Instantiated,
    Init,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
}

const ALL: [S; 6] = [
    S::Instantiated,
    S::Init,
    S::StepComplete,
    S::StepFailed,
    S::Terminated,
    S::Error,
];

/// The name the runtime uses for a state in its messages.
fn runtime_name(s: S) -> &'static str {
    match s {
        S::Instantiated => "Instantiated",
        S::Init => "InitializationMode",
        S::StepComplete => "StepComplete",
        S::StepFailed => "StepFailed",
        S::Terminated => "Terminated",
        S::Error => "Error",
    }
}

/// The entry points exercised, with arguments that are valid apart from the state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum F {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetRealInput,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    DoStep,
    GetStatus,
    GetRealStatus,
    GetBooleanStatus,
}

const FUNCS: [F; 22] = [
    F::SetDebugLogging,
    F::SetupExperiment,
    F::EnterInitializationMode,
    F::ExitInitializationMode,
    F::Terminate,
    F::Reset,
    F::GetReal,
    F::GetInteger,
    F::GetBoolean,
    F::GetString,
    F::SetRealInput,
    F::SetInteger,
    F::SetBoolean,
    F::SetString,
    F::GetFMUstate,
    F::SetFMUstate,
    F::FreeFMUstate,
    F::SerializedFMUstateSize,
    F::DoStep,
    F::GetStatus,
    F::GetRealStatus,
    F::GetBooleanStatus,
];

impl F {
    fn c_name(self) -> &'static str {
        match self {
            F::SetDebugLogging => "fmi2SetDebugLogging",
            F::SetupExperiment => "fmi2SetupExperiment",
            F::EnterInitializationMode => "fmi2EnterInitializationMode",
            F::ExitInitializationMode => "fmi2ExitInitializationMode",
            F::Terminate => "fmi2Terminate",
            F::Reset => "fmi2Reset",
            F::GetReal => "fmi2GetReal",
            F::GetInteger => "fmi2GetInteger",
            F::GetBoolean => "fmi2GetBoolean",
            F::GetString => "fmi2GetString",
            F::SetRealInput => "fmi2SetReal",
            F::SetInteger => "fmi2SetInteger",
            F::SetBoolean => "fmi2SetBoolean",
            F::SetString => "fmi2SetString",
            F::GetFMUstate => "fmi2GetFMUstate",
            F::SetFMUstate => "fmi2SetFMUstate",
            F::FreeFMUstate => "fmi2FreeFMUstate",
            F::SerializedFMUstateSize => "fmi2SerializedFMUstateSize",
            F::DoStep => "fmi2DoStep",
            F::GetStatus => "fmi2GetStatus",
            F::GetRealStatus => "fmi2GetRealStatus",
            F::GetBooleanStatus => "fmi2GetBooleanStatus",
        }
    }

    /// The FMI 2.0 CS state table (spec 4.2.4), as written in the standard.
    fn allowed_by_spec(self, fmu: &str, s: S) -> bool {
        use S::*;
        match self {
            // The controller's only Integer is the fixed parameter gain_units: settable before
            // fmi2ExitInitializationMode only.
            F::SetInteger if fmu == CONTROLLER => matches!(s, Instantiated | Init),
            F::SetDebugLogging | F::Reset => true,
            F::GetFMUstate | F::SetFMUstate | F::FreeFMUstate | F::SerializedFMUstateSize => true,
            F::SetupExperiment | F::EnterInitializationMode => s == Instantiated,
            F::ExitInitializationMode => s == Init,
            F::Terminate => matches!(s, StepComplete | StepFailed),
            F::GetReal | F::GetInteger | F::GetBoolean | F::GetString => s != Instantiated,
            // Inputs: before initialization (the lenient case every master relies on), during it, and
            // between steps.
            F::SetRealInput | F::SetBoolean | F::SetString => matches!(s, Instantiated | Init | StepComplete),
            // Called with nvr = 0 on the plant (it has no Integer), like the other setters.
            F::SetInteger => matches!(s, Instantiated | Init | StepComplete),
            F::DoStep => s == StepComplete,
            F::GetStatus | F::GetRealStatus | F::GetBooleanStatus => {
                matches!(s, StepComplete | StepFailed | Terminated)
            }
        }
    }
}

/// A new instance of `fmu` brought into state `s`, or `None` if this FMU cannot reach it
/// (the controller never discards a step).
fn in_state(fmu: &str, s: S) -> Option<Fmu> {
    let i = Fmu::new(fmu);
    match s {
        S::Instantiated => {}
        S::Init => {
            assert_eq!(i.setup(0.0, None), OK);
            assert_eq!(i.enter_init(), OK);
        }
        S::StepComplete => i.init(),
        S::Terminated => {
            i.init();
            assert_eq!(i.step(0.0, 1e-3), OK);
            assert_eq!(i.terminate(), OK);
        }
        S::StepFailed => {
            if fmu != PLANT {
                return None;
            }
            drive_into_gimbal_lock(&i);
        }
        S::Error => {
            let (var, bad) = if fmu == PLANT { ("I_xx", 0.0) } else { ("k", 0.0) };
            assert_eq!(i.set_real(var, bad), OK);
            assert_eq!(i.setup(0.0, None), OK);
            assert_eq!(i.enter_init(), OK);
            assert_eq!(i.exit_init(), ERROR);
        }
    }
    Some(i)
}

/// Initialises the plant just below the gimbal-lock limit, pitching up, and steps into it.
fn drive_into_gimbal_lock(i: &Fmu) {
    assert_eq!(i.set_real("phi_0", 0.0), OK);
    assert_eq!(i.set_real("theta_0", 88.5f64.to_radians()), OK);
    assert_eq!(i.set_real("q_0", 2.0), OK);
    i.init();
    assert_eq!(i.step(0.0, 0.01), DISCARD, "{:?}", i.logs());
}

/// The input every test sets: the plant's M_x, the controller's phi.
fn an_input(fmu: &str) -> &'static str {
    if fmu == PLANT {
        "M_x"
    } else {
        "phi"
    }
}

/// Calls `f` on `i` (in state `s`) with otherwise valid arguments.
fn call(i: &Fmu, f: F, s: S, donor_state: fmi2FMUstate) -> fmi2Status {
    let api = i.api;
    let c = i.c;
    let out0 = api.real_outputs()[0];
    let (_, t) = i.time();
    let t = if t.is_finite() { t } else { 0.0 };
    let mut r = 0.0;
    let mut n = 0;
    let mut b: fmi2Boolean = 0;
    let mut st: fmi2Status = 0;
    let mut sz = 0usize;
    let mut sp: fmi2String = null();
    let all = cstr("logAll");
    let all_p = all.as_ptr();
    let _ = s;
    // SAFETY: every pointer is valid for the element counts passed.
    unsafe {
        match f {
            F::SetDebugLogging => (api.set_debug_logging)(c, 1, 1, &all_p),
            F::SetupExperiment => (api.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0),
            F::EnterInitializationMode => (api.enter_initialization_mode)(c),
            F::ExitInitializationMode => (api.exit_initialization_mode)(c),
            F::Terminate => (api.terminate)(c),
            F::Reset => (api.reset)(c),
            F::GetReal => (api.get_real)(c, &out0, 1, &mut r),
            F::GetInteger => (api.get_integer)(c, &out0, 0, &mut n),
            F::GetBoolean => (api.get_boolean)(c, &out0, 0, &mut b),
            F::GetString => (api.get_string)(c, &out0, 0, &mut sp),
            F::SetRealInput => {
                let vr = i.vr(an_input(api.name));
                (api.set_real)(c, &vr, 1, &0.0)
            }
            F::SetInteger => {
                if api.name == CONTROLLER {
                    let vr = i.vr("gain_units");
                    (api.set_integer)(c, &vr, 1, &0)
                } else {
                    (api.set_integer)(c, &out0, 0, &0)
                }
            }
            F::SetBoolean => (api.set_boolean)(c, &out0, 0, &0),
            F::SetString => (api.set_string)(c, &out0, 0, &sp),
            F::GetFMUstate => {
                let mut p: fmi2FMUstate = null_mut();
                let s = (api.get_fmu_state)(c, &mut p);
                if !p.is_null() {
                    (api.free_fmu_state)(c, &mut p);
                }
                s
            }
            F::SetFMUstate => (api.set_fmu_state)(c, donor_state),
            F::FreeFMUstate => {
                let mut p: fmi2FMUstate = null_mut();
                (api.free_fmu_state)(c, &mut p)
            }
            F::SerializedFMUstateSize => (api.serialized_fmu_state_size)(c, donor_state, &mut sz),
            F::DoStep => (api.do_step)(c, t, 1e-3, 0),
            F::GetStatus => (api.get_status)(c, fmi2StatusKind_fmi2DoStepStatus, &mut st),
            F::GetRealStatus => (api.get_real_status)(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut r),
            F::GetBooleanStatus => (api.get_boolean_status)(c, fmi2StatusKind_fmi2Terminated, &mut b),
        }
    }
}

fn blob(i: &Fmu) -> Vec<fmi2Byte> {
    let s = i.state();
    let b = i.serialize(s);
    i.free_state(s);
    b
}

fn check_table(fmu: &str) {
    let donor = Fmu::new(fmu);
    donor.init();
    let donor_state = donor.state();
    let mut checked = 0;
    for s in ALL {
        for f in FUNCS {
            let Some(i) = in_state(fmu, s) else { continue };
            let before = blob(&i);
            let status = call(&i, f, s, donor_state);
            let what = format!("{fmu}: {} in state {s:?}", f.c_name());
            if f.allowed_by_spec(fmu, s) {
                // Allowed calls must not be refused for the state (they may still fail for another
                // reason, e.g. fmi2ExitInitializationMode of invalid parameters: never here).
                assert!(
                    status == OK || status == WARNING,
                    "{what}: allowed by the spec, got {}: {:?}",
                    status_name(status),
                    i.errors().last()
                );
            } else {
                assert_eq!(
                    status,
                    ERROR,
                    "{what}: not allowed by the spec, got {}",
                    status_name(status)
                );
                let e = i.last_error();
                let state_msg = format!("not allowed in state {}", runtime_name(s));
                let needles: Vec<&str> = if f == F::SetInteger && s == S::StepComplete {
                    // The state allows setters, the variable does not: the controller's only Integer
                    // is the fixed parameter gain_units.
                    vec![
                        f.c_name(),
                        "gain_units",
                        "cannot be set in state StepComplete",
                        "instance unchanged",
                    ]
                } else {
                    vec![f.c_name(), &state_msg, "allowed in:", "instance unchanged"]
                };
                for needle in needles {
                    assert!(e.contains(needle), "{what}: message {e:?} lacks {needle:?}");
                }
                assert_eq!(blob(&i), before, "{what}: the refused call changed the instance");
            }
            checked += 1;
        }
    }
    donor.free_state(donor_state);
    eprintln!("{fmu}: {checked} (function, state) pairs checked against the spec table");
}

#[test]
fn every_entry_point_in_every_state_plant() {
    check_table(PLANT);
}

#[test]
fn every_entry_point_in_every_state_controller() {
    check_table(CONTROLLER);
}

#[test]
fn illegal_call_message_names_function_state_and_reason() {
    let i = Fmu::new(PLANT);
    assert_eq!(i.step(0.0, 1e-3), ERROR);
    assert_eq!(
        i.last_error(),
        "fmi2DoStep: not allowed in state Instantiated (allowed in: StepComplete) [state Instantiated, instance unchanged]"
    );
    let (s, _) = i.try_real("phi");
    assert_eq!(s, ERROR);
    i.assert_error(&["fmi2GetReal", "not allowed in state Instantiated", "InitializationMode"]);
}

#[test]
fn free_instance_is_accepted_in_every_state_and_ignores_null() {
    for fmu in FMUS {
        for s in ALL {
            if let Some(i) = in_state(fmu, s) {
                drop(i); // fmi2FreeInstance
            }
        }
        // SAFETY: NULL is ignored per the spec.
        unsafe { (api(fmu).free_instance)(null_mut()) };
    }
}

/// Runs the canonical experiment on a fresh instance: n steps of h with a constant input.
fn run(i: &Fmu, n: usize, h: f64) -> Vec<u64> {
    output_bits(i, 0.0, n, h, an_input(i.api.name), |_| 0.01)
}

#[test]
fn reset_returns_to_instantiated_with_start_values() {
    for fmu in FMUS {
        let fresh = Fmu::new(fmu);
        fresh.init();
        let reference = run(&fresh, 50, 1e-3);

        let i = Fmu::new(fmu);
        // Change parameters, run, then reset.
        let param = if fmu == PLANT { "I_yy" } else { "k1_1" };
        assert_eq!(i.set_real(param, 0.5), OK);
        i.init();
        run(&i, 20, 1e-3);
        assert_eq!(i.reset(), OK);
        // Instantiated again: reading is not allowed, setting up is.
        assert_eq!(i.try_real(param).0, ERROR);
        i.assert_error(&["not allowed in state Instantiated"]);
        i.init();
        assert_eq!(i.real(param).to_bits(), i.api.var(param).start.unwrap().to_bits());
        assert_eq!(i.time(), (OK, 0.0));
        assert_eq!(
            run(&i, 50, 1e-3),
            reference,
            "{fmu}: a reset instance differs from a fresh one"
        );
        // Reset works from Error and from Terminated too.
        for s in [S::Error, S::Terminated, S::StepFailed] {
            if let Some(j) = in_state(fmu, s) {
                assert_eq!(j.reset(), OK);
                j.init();
                assert_eq!(run(&j, 50, 1e-3), reference, "{fmu}: reset from {s:?}");
            }
        }
    }
}

#[test]
fn parameters_and_inputs_may_be_set_before_and_during_initialization() {
    for fmu in FMUS {
        let (param, input) = if fmu == PLANT {
            ("psi_0", "D_z")
        } else {
            ("I_zz_nom", "psi_ref")
        };
        // Before fmi2EnterInitializationMode (what fmpy, OMSimulator and Simulink do).
        let a = Fmu::new(fmu);
        assert_eq!(a.set_real(param, 0.3), OK);
        assert_eq!(a.set_real(input, 0.2), OK);
        a.init();
        // During initialization mode (what libcosim does).
        let b = Fmu::new(fmu);
        assert_eq!(b.setup(0.0, None), OK);
        assert_eq!(b.enter_init(), OK);
        assert_eq!(b.set_real(param, 0.3), OK);
        assert_eq!(b.set_real(input, 0.2), OK);
        assert_eq!(b.exit_init(), OK);
        assert_eq!(a.real(param), 0.3);
        assert_eq!(b.real(input), 0.2);
        assert_eq!(run(&a, 30, 1e-3), run(&b, 30, 1e-3), "{fmu}");
        // Fixed parameters are frozen after initialization; inputs are not.
        assert_eq!(a.set_real(param, 0.4), ERROR);
        a.assert_error(&[param, "fixed", "cannot be set in state StepComplete"]);
        assert_eq!(a.real(param), 0.3);
        assert_eq!(a.set_real(input, 0.1), OK);
    }
}

#[test]
fn fmusim_style_null_resource_location_and_no_set_prior_flag() {
    for fmu in FMUS {
        let a = Fmu::with(fmu, false, None);
        let b = Fmu::with(fmu, true, Some(""));
        let c = Fmu::new(fmu);
        for i in [&a, &b, &c] {
            i.init();
        }
        let mut t = 0.0;
        for k in 0..100 {
            for i in [&a, &b, &c] {
                assert_eq!(i.set_real(an_input(fmu), 0.02), OK);
            }
            assert_eq!(a.step_with(t, 1e-3, false), OK);
            assert_eq!(b.step_with(t, 1e-3, true), OK);
            assert_eq!(c.step_with(t, 1e-3, k % 2 == 0), OK);
            t += 1e-3;
        }
        assert_eq!(bits(&a.outputs()), bits(&b.outputs()), "{fmu}");
        assert_eq!(bits(&a.outputs()), bits(&c.outputs()), "{fmu}");
        // loggingOn = true traces every call.
        assert!(b.logs().iter().any(|(_, m)| m.starts_with("fmi2DoStep(")), "{fmu}");
    }
}

#[test]
fn stop_time_and_start_time_are_honoured() {
    for fmu in FMUS {
        // stopTimeDefined: steps up to the stop time are fine, one beyond is an error.
        let i = Fmu::new(fmu);
        assert_eq!(i.setup(0.0, Some(0.01)), OK);
        assert_eq!(i.enter_init(), OK);
        assert_eq!(i.exit_init(), OK);
        let mut t = 0.0;
        for _ in 0..10 {
            assert_eq!(i.step(t, 1e-3), OK, "{fmu} at {t}: {:?}", i.errors());
            t += 1e-3;
        }
        let before = blob(&i);
        assert_eq!(i.step(t, 1e-3), ERROR);
        i.assert_error(&["fmi2DoStep", "after stopTime = 0.01", "instance unchanged"]);
        assert_eq!(blob(&i), before);
        // The instance is still usable: it is in StepComplete.
        assert_eq!(i.terminate(), OK);

        // Without stopTimeDefined the stop time value is ignored.
        let j = Fmu::new(fmu);
        // SAFETY: live instance.
        assert_eq!(unsafe { (j.api.setup_experiment)(j.c, 1, 1e-6, 0.0, 0, 0.001) }, OK);
        assert_eq!(j.enter_init(), OK);
        assert_eq!(j.exit_init(), OK);
        assert_eq!(j.step(0.0, 0.01), OK);

        // A start time other than 0: the first communication point must be it.
        let k = Fmu::new(fmu);
        assert_eq!(k.setup(5.0, Some(6.0)), OK);
        assert_eq!(k.enter_init(), OK);
        assert_eq!(k.exit_init(), OK);
        assert_eq!(k.time(), (OK, 5.0));
        assert_eq!(k.step(0.0, 1e-3), ERROR);
        k.assert_error(&["currentCommunicationPoint = 0", "does not match the FMU's time 5"]);
        assert_eq!(k.step(5.0, 1e-3), OK);
        assert_eq!(k.time(), (OK, 5.001));

        // stopTime before startTime.
        let l = Fmu::new(fmu);
        assert_eq!(l.setup(1.0, Some(0.5)), ERROR);
        l.assert_error(&["stopTime = 0.5", "startTime = 1"]);
    }
}

#[test]
fn master_clock_accumulated_as_n_times_h_is_accepted() {
    // Masters compute t as t0 + n·h (fmpy) or by summing h (fmusim): both must be accepted for
    // long runs, and a stop time reached either way.
    for fmu in FMUS {
        let i = Fmu::new(fmu);
        assert_eq!(i.setup(0.0, Some(1.0)), OK);
        assert_eq!(i.enter_init(), OK);
        assert_eq!(i.exit_init(), OK);
        let h = 1e-3;
        for n in 0..1000 {
            assert_eq!(i.step(n as f64 * h, h), OK, "{fmu} step {n}: {:?}", i.errors());
        }
    }
}

#[test]
fn error_state_recovers_by_reset_and_by_restoring_a_state() {
    for fmu in FMUS {
        let i = in_state(fmu, S::Error).unwrap();
        i.assert_error(&["fmi2ExitInitializationMode", "-> Error"]);
        // Only getters, FMU-state functions, reset and free remain allowed.
        assert_eq!(i.step(0.0, 1e-3), ERROR);
        assert_eq!(i.terminate(), ERROR);
        assert_eq!(i.set_real(an_input(fmu), 1.0), ERROR);
        // Restoring a state of a healthy instance brings it back to StepComplete.
        let donor = Fmu::new(fmu);
        donor.init();
        let s = donor.state();
        assert_eq!(i.set_state(s), OK);
        assert_eq!(i.step(0.0, 1e-3), OK);
        donor.free_state(s);
        // Reset brings it back to Instantiated.
        let j = in_state(fmu, S::Error).unwrap();
        assert_eq!(j.reset(), OK);
        j.init();
        assert_eq!(j.step(0.0, 1e-3), OK);
    }
}

#[test]
fn step_failed_allows_reading_and_restoring() {
    let i = Fmu::new(PLANT);
    assert_eq!(i.set_real("phi_0", 0.0), OK);
    assert_eq!(i.set_real("theta_0", 88.5f64.to_radians()), OK);
    assert_eq!(i.set_real("q_0", 2.0), OK);
    i.init();
    let s0 = i.state();
    assert_eq!(i.step(0.0, 0.01), DISCARD);
    let discard = last_at(&i.name, log::Level::Trace).expect("a discard message");
    assert!(
        discard.contains("gimbal lock") && discard.contains("StepFailed"),
        "{discard}"
    );
    // Outputs are still the last valid ones (finite), the time did not advance.
    let out = i.outputs();
    assert!(out.iter().all(|x| x.is_finite()));
    assert_eq!(i.time(), (OK, 0.0));
    let mut st = 0;
    assert_eq!(
        // SAFETY: valid out pointer.
        unsafe { (i.api.get_status)(i.c, fmi2StatusKind_fmi2DoStepStatus, &mut st) },
        OK
    );
    assert_eq!(st, DISCARD);
    // Restore and retry with a smaller step: succeeds.
    assert_eq!(i.set_state(s0), OK);
    assert_eq!(i.step(0.0, 1e-3), OK);
    i.free_state(s0);
}
