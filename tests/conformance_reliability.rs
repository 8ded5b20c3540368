//! Reliability II (issue #11) against the REAL built shared libraries: no call sequence can abort,
//! hang or silently corrupt an FMU. One test per class of defect found by an adversarial master:
//! crafted (checksum-valid) FMU states, unbounded work in one call, time overflow, the FMI 2.0
//! deviations, and argument sizes that used to reach a panic. Each failed call must return the
//! status the standard prescribes with a message naming the cause, and leave the instance unchanged.

mod common;

use std::ptr::{null, null_mut};

use ciborium::Value;
use common::face::StatePtr;
use common::state_tree::{at, from_tree, to_tree};
use common::*;
use fmi_sys::fmi2::*;

/// An initialised controller running controller mode `mode` through `face`, after 20 steps of 1 ms.
fn running_controller(face: &'static Face, mode: i32) -> Fmu {
    let i = Fmu::on(face, CONTROLLER);
    assert_eq!(i.set_int("controller", mode), OK);
    i.init();
    for k in 0..20 {
        assert_eq!(i.set_real("theta", 0.01 * k as f64), OK);
        assert_eq!(i.step(k as f64 * 1e-3, 1e-3), OK);
    }
    i
}

/// An initialised plant through `face` after 20 steps of 1 ms with a torque applied.
fn running_plant(face: &'static Face) -> Fmu {
    let i = Fmu::on(face, PLANT);
    i.init();
    assert_eq!(i.set_real("M_x", 0.5), OK);
    for k in 0..20 {
        assert_eq!(i.step(k as f64 * 1e-3, 1e-3), OK);
    }
    i
}

/// Crafts a blob from `i`'s current state by editing its tree, then asserts that its face's
/// DeSerializeFMUstate rejects it with Error, a message containing every needle, no state
/// handed out, and the instance unchanged (it still steps).
fn assert_crafted_rejected(i: &Fmu, edit: impl FnOnce(&mut Value), needles: &[&str]) {
    let before = i.blob();
    let mut tree = to_tree(i.api, &before);
    edit(&mut tree);
    let crafted = from_tree(i.api, &tree).expect("the edit keeps the types");
    assert_ne!(crafted, before, "the edit changed nothing");
    let (status, state) = i.deserialize(&crafted);
    assert_eq!(status, ERROR, "{}: crafted state accepted", i.name);
    assert!(state.is_null());
    let e = i.last_error();
    let prefix = format!("{}: cannot deserialize: ", i.func("DeSerializeFMUstate"));
    assert!(e.contains(&prefix), "{e}");
    for n in needles {
        assert!(e.contains(n), "message {e:?} lacks {n:?}");
    }
    assert_eq!(i.blob(), before, "a rejected blob changed the instance");
    let (_, t) = i.time();
    assert_eq!(
        i.step(t, 1e-3),
        OK,
        "the instance is still usable: {:?}",
        i.errors().last()
    );
}

fn floats(n: usize, x: f64) -> Value {
    Value::Array(vec![Value::Float(x); n])
}

#[test]
fn crafted_rbf_grids_are_rejected_before_anything_is_allocated() {
    for face in FACES {
        let i = running_controller(face, 3);
        let grid = ["1", "ctrl", "NnSmc", "nn"];
        // The abuse suite's case: 100 000 nodes per axis (an 80 GB activation vector at the next read);
        // its 1.6 MB blob is over the size cap already.
        assert_crafted_rejected(
            &i,
            |t| {
                let nn = at(t, &grid);
                *at(nn, &["centres_e"]) = floats(100_000, 0.0);
                *at(nn, &["centres_e_dot"]) = floats(100_000, 0.0);
            },
            &["exceeds the largest FMU state this FMU accepts (1048576 bytes)"],
        );
        // Under the cap, the grid itself is checked: 60 000 x 5 nodes.
        assert_crafted_rejected(
            &i,
            |t| *at(at(t, &grid), &["centres_e"]) = floats(60_000, 0.0),
            &["invalid FMU state: controller: RBF node grid is 60000x5, the parameters imply 5x5"],
        );
        // 3000 x 3000 (a 49 KB blob that made every call take 0.23 s).
        assert_crafted_rejected(
            &i,
            |t| {
                let nn = at(t, &grid);
                *at(nn, &["centres_e"]) = floats(3000, 0.0);
                *at(nn, &["centres_e_dot"]) = floats(3000, 0.0);
            },
            &["RBF node grid is 3000x3000"],
        );
        // Right grid, wrong number of weights; a moved centre; a NaN weight.
        assert_crafted_rejected(
            &i,
            |t| *at(t, &["1", "ctrl", "NnSmc", "weights", "0"]) = floats(7, 0.0),
            &["RBF weights of axis 1 number 7, the grid has 25 nodes"],
        );
        assert_crafted_rejected(
            &i,
            |t| *at(t, &["1", "ctrl", "NnSmc", "nn", "centres_e", "2"]) = Value::Float(0.3),
            &["RBF network parameters do not match"],
        );
        assert_crafted_rejected(
            &i,
            |t| *at(t, &["1", "ctrl", "NnSmc", "weights", "2", "4"]) = Value::Float(f64::NAN),
            &["RBF weights holds the non-finite value NaN"],
        );
    }
}

#[test]
fn crafted_controller_states_are_rejected() {
    for face in FACES {
        let i = running_controller(face, 0);
        let usde = ["1", "ctrl", "UsdeSmc", "usde"];
        assert_crafted_rejected(
            &i,
            |t| *at(t, &[&usde[..], &["x2f", "1"]].concat()) = Value::Float(f64::INFINITY),
            &["USDE filter state x2f holds the non-finite value inf"],
        );
        assert_crafted_rejected(
            &i,
            |t| *at(t, &[&usde[..], &["k_d"]].concat()) = Value::Float(0.0),
            &["k_d = 0 must be finite and > 0"],
        );
        assert_crafted_rejected(
            &i,
            |t| *at(t, &[&usde[..], &["k"]].concat()) = Value::Float(0.5),
            &["USDE filter constant k do not match"],
        );
        // The gains inside the controller differ from the FMU's parameters.
        assert_crafted_rejected(
            &i,
            |t| *at(t, &["1", "ctrl", "UsdeSmc", "params", "k3", "0"]) = Value::Float(-7.0),
            &["controller: controller parameters (gains, k, I*, gain units) do not match"],
        );
        // A parameter outside its valid set, consistently in the table and in the controller.
        assert_crafted_rejected(
            &i,
            |t| {
                *at(t, &["1", "k"]) = Value::Float(-1.0);
            },
            &["'k' = -1 rejected: below min 0"],
        );
        // Another controller kind than the 'controller' parameter says.
        assert_crafted_rejected(
            &i,
            |t| *at(t, &["1", "controller"]) = Value::Integer(4.into()),
            &["controller: the controller kind does not match the 'controller' parameter"],
        );
        // A diagnostic output that is not in the table (x2) but feeds the next step, once the outputs
        // are current (read): stale ones are recomputed before anyone sees them.
        let _ = i.outputs();
        assert_crafted_rejected(
            &i,
            |t| *at(t, &["1", "out", "x2", "0"]) = Value::Float(f64::NAN),
            &["output x2 holds the non-finite value NaN"],
        );
        // Past initialisation without a controller.
        assert_crafted_rejected(
            &i,
            |t| *at(t, &["1", "ctrl"]) = Value::Null,
            &["controller: missing in a state past initialisation"],
        );
    }
}

#[test]
fn crafted_plant_states_are_rejected() {
    for face in FACES {
        let i = running_plant(face);
        // h_max = 0 (the next doStep never returned): in the table and in the plant.
        assert_crafted_rejected(
            &i,
            |t| {
                *at(t, &["1", "h_max"]) = Value::Float(0.0);
                *at(t, &["1", "plant", "max_substep"]) = Value::Float(0.0);
            },
            &["'h_max' = 0 rejected: below min 1e-6"],
        );
        // Only inside the plant.
        assert_crafted_rejected(
            &i,
            |t| *at(t, &["1", "plant", "max_substep"]) = Value::Float(1e-12),
            &["plant: the largest substep 0.000000000001 does not match what the parameters imply"],
        );
        assert_crafted_rejected(
            &i,
            |t| *at(t, &["1", "plant", "max_substep"]) = Value::Float(0.01),
            &["plant: the largest substep 0.01 does not match what the parameters imply"],
        );
        // NaN angles, in the outputs (returned with fmi2OK before) and in the plant's state.
        assert_crafted_rejected(
            &i,
            |t| *at(t, &["1", "outputs", "attitude", "0"]) = Value::Float(f64::NAN),
            &["'phi' = NaN rejected: value is not finite"],
        );
        assert_crafted_rejected(
            &i,
            |t| *at(t, &["1", "plant", "state", "attitude", "2"]) = Value::Float(f64::NAN),
            &["plant: plant attitude became non-finite"],
        );
        assert_crafted_rejected(
            &i,
            |t| *at(t, &["1", "plant", "state", "attitude", "1"]) = Value::Float(1.56),
            &["plant: gimbal lock"],
        );
        // An inertia inverse that does not belong to the inertia.
        assert_crafted_rejected(
            &i,
            |t| *at(t, &["1", "plant", "inertia_inv", "0"]) = Value::Float(1.0),
            &["plant: the inverse inertia does not match"],
        );
    }
}

#[test]
fn crafted_runtime_states_are_rejected() {
    for face in FACES {
        for i in [running_plant(face), running_controller(face, 0)] {
            assert_crafted_rejected(
                &i,
                |t| *at(t, &["0", "phase"]) = Value::Text("Fatal".into()),
                &["runtime state: phase Fatal cannot be restored"],
            );
            assert_crafted_rejected(
                &i,
                |t| *at(t, &["0", "time"]) = Value::Float(f64::INFINITY),
                &["runtime state: time = inf must be finite"],
            );
            assert_crafted_rejected(
                &i,
                |t| *at(t, &["0", "time"]) = Value::Float(-1.0),
                &["must be finite and >= startTime = 0"],
            );
            assert_crafted_rejected(
                &i,
                |t| *at(t, &["0", "stop_time"]) = Value::Float(f64::NAN),
                &["runtime state: stopTime = NaN must be finite"],
            );
            assert_crafted_rejected(
                &i,
                |t| *at(t, &["0", "last_step_status"]) = Value::Text("Fatal".into()),
                &[&format!(
                    "last step status {}Fatal is not one a step returns",
                    face.prefix
                )],
            );
        }
    }
}

/// Found by the structure-aware fuzzer: a state saved after a failed initialisation holds the
/// non-finite outputs of that attempt, marked stale; it is a state the FMU really was in, so it must
/// round-trip, and reading its outputs must fail rather than hand out the NaN.
#[test]
fn a_state_with_stale_non_finite_outputs_round_trips() {
    for face in FACES {
        let i = Fmu::on(face, CONTROLLER);
        assert_eq!(i.setup(0.0, None), OK);
        assert_eq!(i.enter_init(), OK);
        // A body rate of 1e300 rad/s: the DHRL's cosh(b*s) overflows.
        assert_eq!(i.set_real("p", 1e300), OK);
        assert_eq!(i.exit_init(), ERROR);
        i.assert_error(&["non-finite outputs"]);
        let b = i.blob();
        let (s, st) = i.deserialize(&b);
        assert_eq!(s, OK, "{:?}", i.errors().last());
        assert_eq!(i.serialize(st), b);
        assert_eq!(i.set_state(st), OK);
        let (s, _) = i.get_reals(&i.api.real_outputs());
        assert_eq!(s, ERROR, "stale non-finite outputs are never handed out");
        i.free_state(st);
    }
}

#[test]
fn a_valid_state_re_encoded_through_the_tree_is_accepted_unchanged() {
    for face in FACES {
        // The crafting path itself is faithful: decode → tree → encode gives the same bytes, and the
        // FMU accepts them (so the rejections above are the edits', not the tree's).
        for i in [
            running_plant(face),
            running_controller(face, 3),
            running_controller(face, 4),
        ] {
            let b = i.blob();
            let again = from_tree(i.api, &to_tree(i.api, &b)).expect("round trip");
            assert_eq!(again, b);
            let (s, st) = i.deserialize(&again);
            assert_eq!(s, OK, "{:?}", i.errors());
            i.free_state(st);
        }
    }
}

#[test]
fn the_work_of_a_step_is_capped_and_the_error_says_how() {
    for face in FACES {
        let i = Fmu::on(face, PLANT);
        i.init();
        let before = i.blob();
        // A step in nanoseconds by mistake (1 ms = 1e6 ns), and the abuse suite's 1e9.
        for h in [1e6, 1e9, 100.001] {
            assert_eq!(i.step(0.0, h), ERROR, "h = {h}");
            i.assert_error(&[
                &format!("step from 0 with h = {h} refused"),
                "h_max = 0.001 s",
                "more than the cap of 100000 per step",
                "take steps of at most 100 s",
                &format!("[state {}, instance unchanged]", face.phase_name(Phase::StepComplete)),
            ]);
            assert_eq!(i.blob(), before);
        }
        // The longest allowed step (exactly the cap) works.
        assert_eq!(i.step(0.0, 100.0), OK, "{:?}", i.errors().last());

        // h_max has a floor: 5e-324 and 1e-12 are refused when set, nothing changes.
        let j = Fmu::on(face, PLANT);
        for h_max in [5e-324, 1e-12, 0.0] {
            assert_eq!(j.set_real("h_max", h_max), ERROR);
            j.assert_error(&["'h_max'", "below min 1e-6"]);
        }
        // At the floor a 1 ms step takes 1000 substeps (fine), a 0.2 s step would take 200 000.
        assert_eq!(j.set_real("h_max", 1e-6), OK);
        j.init();
        assert_eq!(j.step(0.0, 1e-3), OK);
        assert_eq!(j.step(1e-3, 0.2), ERROR);
        j.assert_error(&[
            "would need 2.00001e5 RK4 substeps",
            "h_max = 0.000001 s",
            "take steps of at most 0.1 s",
        ]);
    }
}

#[test]
fn a_step_whose_end_time_is_not_finite_is_refused() {
    for face in FACES {
        // Not the wind: at t = 1e308 its sinusoids' argument omega*t overflows, and its initialisation
        // fails with "non-finite outputs 'D_x' = NaN" (a true statement about the model, not this check).
        for fmu in [PLANT, CONTROLLER, REFERENCE] {
            let i = Fmu::on(face, fmu);
            assert_eq!(i.setup(1e308, None), OK);
            assert_eq!(i.enter_init(), OK);
            assert_eq!(i.exit_init(), OK);
            let before = i.blob();
            assert_eq!(i.step(1e308, 1e308), ERROR, "{fmu}");
            i.assert_error(&["ends at inf, which is not a finite time", "instance unchanged"]);
            assert_eq!(i.blob(), before);
            assert_eq!(i.time(), (OK, 1e308), "the FMU's time stays finite");
        }
    }
}

#[test]
fn a_white_space_instance_name_is_refused() {
    capture();
    for fmu in ALL_FMUS {
        let api = api(fmu);
        for name in [" ", "\t \n"] {
            let (n, g) = (cstr(name), cstr(&api.guid));
            // SAFETY: valid strings and callbacks.
            let c = unsafe { api.driver.instantiate(n.as_ptr(), g.as_ptr(), null(), false, false) };
            assert!(c.is_null(), "{fmu}: instanceName {name:?} accepted");
            let e = last_error(name);
            assert!(e.contains("has no non-white-space character"), "{e}");
            clear_logs(name);
        }
    }
}

#[test]
fn the_instance_name_reaches_the_logger_unescaped() {
    for fmu in ALL_FMUS {
        let name = format!("{fmu} %s%d 100%");
        let i = Fmu::named(fmu, &name, false, None);
        assert_eq!(i.step(0.0, 1e-3), ERROR);
        assert!(last_error(&name).contains("not allowed in state Instantiated"));
        let escaped = name.replace('%', "%%");
        assert!(
            logs_of(&escaped).is_empty(),
            "logged under the escaped name {escaped:?}"
        );
    }
}

#[test]
fn unsupported_status_kinds_are_discarded() {
    for fmu in ALL_FMUS {
        let i = Fmu::new(fmu);
        i.init();
        let before = i.blob();
        let (mut st, mut r, mut n, mut b) = (0, 0.0, 0, 0);
        let mut text: fmi2String = null();
        let f = i.api.fmi2;
        // SAFETY: live instance, valid out pointers.
        let calls = unsafe {
            [
                (f.get_status)(i.c, fmi2StatusKind_fmi2PendingStatus, &mut st),
                (f.get_real_status)(i.c, fmi2StatusKind_fmi2DoStepStatus, &mut r),
                (f.get_integer_status)(i.c, fmi2StatusKind_fmi2DoStepStatus, &mut n),
                (f.get_boolean_status)(i.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut b),
                (f.get_string_status)(i.c, fmi2StatusKind_fmi2PendingStatus, &mut text),
            ]
        }
        .map(|code| FMI2.status(code));
        for (k, s) in calls.into_iter().enumerate() {
            assert_eq!(s, DISCARD, "{fmu}: call {k} returned {}", s.name());
        }
        let discards: Vec<String> = i
            .logs()
            .into_iter()
            .filter(|(l, _)| *l == log::Level::Trace)
            .map(|(_, m)| m)
            .collect();
        assert_eq!(discards.len(), 5, "{discards:?}");
        assert!(
            discards[0].contains("fmi2GetStatus: fmi2PendingStatus is not provided"),
            "{discards:?}"
        );
        assert!(discards[4].contains("instance unchanged"));
        assert_eq!(i.blob(), before);
        // The supported kinds still answer.
        assert_eq!(i.time(), (OK, 0.0));
    }
}

#[test]
fn a_category_list_selects_exactly_what_is_logged() {
    for fmu in ALL_FMUS {
        let i = Fmu::with(fmu, true, None);
        let traced = |i: &Fmu| i.logs().iter().filter(|(l, _)| *l == log::Level::Info).count();
        assert!(traced(&i) > 0, "loggingOn = true traces calls");
        assert_eq!(i.debug_logging(true, &["logStatusWarning"]), OK);
        let n = traced(&i);
        i.init();
        let _ = i.outputs();
        assert_eq!(traced(&i), n, "logCalls was not selected: {:?}", &i.logs()[n..]);
        // Errors are always delivered.
        assert_eq!(i.step(5.0, 1e-3), ERROR);
        assert!(i.last_error().contains("does not match the FMU's time"));
        // nCategories = 0 switches everything on again.
        assert_eq!(i.debug_logging(true, &[]), OK);
        let _ = i.outputs();
        assert!(traced(&i) > n);
    }
}

#[test]
fn a_traced_call_is_logged_after_it_with_the_status_it_returned() {
    for fmu in ALL_FMUS {
        let i = Fmu::with(fmu, true, None);
        assert_eq!(i.step(5.0, 1e-3), ERROR); // not allowed before initialisation
        let logs = i.logs();
        let error = logs
            .iter()
            .position(|(l, m)| *l == log::Level::Error && m.starts_with("fmi2DoStep: not allowed"));
        let trace = logs.iter().position(|(_, m)| m.starts_with("fmi2DoStep("));
        let (Some(error), Some(trace)) = (error, trace) else {
            panic!("{fmu}: {logs:?}");
        };
        assert!(
            error < trace,
            "{fmu}: the trace comes after what the call logged: {logs:?}"
        );
        assert_eq!(
            logs[trace].0,
            log::Level::Error,
            "{fmu}: delivered with the call's status"
        );
        assert!(logs[trace].1.ends_with(") -> fmi2Error"), "{fmu}: {}", logs[trace].1);
        assert_eq!(
            logs.iter().filter(|(_, m)| m.starts_with("fmi2DoStep(")).count(),
            1,
            "{fmu}: once"
        );
        // A call that succeeds: its trace says so.
        assert_eq!(i.setup(0.0, None), OK);
        assert!(i
            .logs()
            .last()
            .is_some_and(|(l, m)| *l == log::Level::Info && m.ends_with(") -> fmi2OK")));
    }
}

#[test]
fn call_traces_read_like_c() {
    let name = unique_name("trace");
    let i = Fmu::named(CONTROLLER, &name, true, Some("file:///tmp/r"));
    i.init();
    let (phi, theta) = (i.vr("phi"), i.vr("theta"));
    let _ = i.get_reals(&[phi, theta]);
    let traces: Vec<String> = i
        .logs()
        .into_iter()
        .filter(|(l, _)| *l == log::Level::Info)
        .map(|(_, m)| m)
        .collect();
    let all = traces.join("\n");
    // The name's `#` is escaped as `##` in the message (a literal `#`, FMI 2.0 section 2.1.5).
    let escaped = name.replace('#', "##");
    assert!(
        all.contains(&format!(
            "fmi2Instantiate(instanceName=\"{escaped}\", fmuType=fmi2CoSimulation, fmuGUID=\"{{"
        )),
        "{all}"
    );
    assert!(all.contains("fmuResourceLocation=\"file:///tmp/r\""), "{all}");
    assert!(
        all.contains(&format!("fmi2GetReal(nvr=2, vr={{{phi}, {theta}}})")),
        "{all}"
    );
    assert!(all.contains("fmi2GetReal: values = {0, 0}"), "{all}");
    assert!(!all.contains("Some("), "Rust formatting in a trace: {all}");
}

#[test]
fn absurd_sizes_are_refused_without_a_panic() {
    for fmu in ALL_FMUS {
        let i = Fmu::new(fmu);
        i.init();
        let before = i.blob();
        let buf = [0u8; 16];
        for size in [usize::MAX, 1 << 63, (1 << 20) + 1] {
            let mut s: StatePtr = null_mut();
            // SAFETY: the FMU must refuse the size before reading past the 16 bytes.
            let st = unsafe { i.driver().deserialize_state(i.c, buf.as_ptr(), size, &mut s) };
            assert_eq!(st, ERROR, "{fmu}: size {size}");
            i.assert_error(&[
                &format!("size = {size} bytes exceeds the largest FMU state this FMU accepts (1048576 bytes)"),
                "instance unchanged",
            ]);
            assert!(s.is_null());
            assert_eq!(i.blob(), before);
        }
        // Arrays announced bigger than any address space, on the getters and setters.
        let vr = [0u32; 4];
        let mut out = [0.0; 4];
        // SAFETY: the FMU must refuse the length before building a slice.
        let st = unsafe {
            i.driver()
                .get_f64(i.c, vr.as_ptr(), usize::MAX, out.as_mut_ptr(), usize::MAX)
        };
        assert_eq!(st, ERROR);
        i.assert_error(&["more than any address space holds"]);
        // SAFETY: as above.
        let st = unsafe { i.driver().set_f64(i.c, vr.as_ptr(), 1 << 62, out.as_ptr(), 1 << 62) };
        assert_eq!(st, ERROR);
        assert_eq!(i.blob(), before);
        assert_eq!(i.step(0.0, 1e-3), OK, "still usable");
    }
}

#[test]
fn messages_about_many_bad_values_stay_bounded() {
    let i = Fmu::new(CONTROLLER);
    let n = 200_000;
    let vrs: Vec<u32> = (0..n).map(|k| 5000 + k).collect();
    let values = vec![1.0; n as usize];
    assert_eq!(i.set_reals(&vrs, &values), ERROR);
    let e = i.last_error();
    assert!(
        e.contains(&format!("{n} of {n} values rejected, none applied")),
        "{}",
        &e[..200]
    );
    assert!(e.contains("... and 199992 more"), "{e}");
    assert!(e.len() < 2000, "message of {} bytes", e.len());
    let (s, _) = i.get_reals(&vrs);
    assert_eq!(s, ERROR);
    assert!(i.last_error().len() < 2000);
}
