//! Bad arguments and bad values (issue #7, items 2 and 3) against the REAL built shared libraries:
//! every case gets the status the spec prescribes and a message naming the variable or condition;
//! usage errors leave the instance unchanged (byte-identical serialized FMU state); no NaN is ever
//! returned as an output.
//!
//! `bad_input_catalogue` runs every case and writes the table of (input, status, message) to
//! `<target>/conformance/bad_inputs.md` (also printed with `--nocapture`).

mod common;

use std::ptr::{null, null_mut};

use common::*;
use fmi_sys::fmi2::*;

/// The state a case starts from.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Prep {
    Instantiated,
    Init,
    Ready,
}

struct Row {
    fmu: &'static str,
    input: String,
    status: fmi2Status,
    message: String,
}

struct Catalogue {
    rows: Vec<Row>,
}

fn blob(i: &Fmu) -> Vec<fmi2Byte> {
    let s = i.state();
    let b = i.serialize(s);
    i.free_state(s);
    b
}

fn fresh(fmu: &str, prep: Prep) -> Fmu {
    let i = Fmu::new(fmu);
    match prep {
        Prep::Instantiated => {}
        Prep::Init => {
            assert_eq!(i.setup(0.0, None), OK);
            assert_eq!(i.enter_init(), OK);
        }
        Prep::Ready => i.init(),
    }
    i
}

impl Catalogue {
    /// Runs `act` on a fresh instance of `fmu` prepared as `prep`; checks the status, that the new
    /// message (at the status's level) contains every needle, and for usage errors that the
    /// instance is unchanged.
    #[allow(clippy::too_many_arguments)]
    fn case(
        &mut self,
        fmu: &'static str,
        prep: Prep,
        input: &str,
        expect: fmi2Status,
        needles: &[&str],
        unchanged: bool,
        act: impl FnOnce(&Fmu) -> fmi2Status,
    ) {
        let i = fresh(fmu, prep);
        let before = blob(&i);
        let n_logs = i.logs().len();
        let status = act(&i);
        let level = match expect {
            WARNING => log::Level::Warn,
            DISCARD => log::Level::Trace,
            _ => log::Level::Error,
        };
        let message = i
            .logs()
            .into_iter()
            .skip(n_logs)
            .filter(|(l, _)| *l == level)
            .map(|(_, m)| m)
            .next_back()
            .unwrap_or_default();
        assert_eq!(
            status,
            expect,
            "{fmu}: {input}: expected {}, got {} ({message})",
            status_name(expect),
            status_name(status)
        );
        for n in needles {
            assert!(message.contains(n), "{fmu}: {input}: message {message:?} lacks {n:?}");
        }
        if expect != OK {
            assert!(!message.is_empty(), "{fmu}: {input}: no message logged");
        }
        if unchanged {
            assert_eq!(blob(&i), before, "{fmu}: {input}: the failed call changed the instance");
        }
        // Whatever happened, outputs read with fmi2OK are finite.
        let (s, v) = i.get_reals(&i.api.real_outputs());
        if s == OK {
            assert!(v.iter().all(|x| x.is_finite()), "{fmu}: {input}: outputs {v:?}");
        }
        self.rows.push(Row {
            fmu,
            input: input.to_owned(),
            status,
            message,
        });
    }

    /// A case without an instance to log to (NULL or foreign component, fmi2Instantiate failures).
    fn row(&mut self, fmu: &'static str, input: &str, status: fmi2Status, message: String) {
        self.rows.push(Row {
            fmu,
            input: input.to_owned(),
            status,
            message,
        });
    }

    fn write(&self) {
        let mut md = String::from("| FMU | bad input | status | message logged |\n|---|---|---|---|\n");
        for r in &self.rows {
            md.push_str(&format!(
                "| {} | {} | {} | {} |\n",
                r.fmu,
                r.input.replace('|', "\\|"),
                status_name(r.status),
                r.message.replace('|', "\\|")
            ));
        }
        let dir = target_dir().join("conformance");
        let _ = std::fs::create_dir_all(&dir);
        let path = dir.join("bad_inputs.md");
        let _ = std::fs::write(&path, &md);
        eprintln!("{md}\n({} cases, written to {})", self.rows.len(), path.display());
    }
}

/// `$CARGO_TARGET_DIR` or `<workspace>/target`.
fn target_dir() -> std::path::PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(d) => {
            let d = std::path::PathBuf::from(d);
            if d.is_absolute() {
                d
            } else {
                workspace_root().join(d)
            }
        }
        None => workspace_root().join("target"),
    }
}

fn set_vr(i: &Fmu, vr: u32, v: f64) -> fmi2Status {
    i.set_reals(&[vr], &[v])
}

fn arguments(c: &mut Catalogue) {
    for fmu in FMUS {
        let input = if fmu == PLANT { "M_x" } else { "phi" };
        let output = if fmu == PLANT { "phi" } else { "M_x" };
        c.case(
            fmu,
            Prep::Ready,
            "fmi2GetReal vr = NULL, nvr = 1",
            ERROR,
            &["fmi2GetReal", "vr is NULL but 1 elements"],
            true,
            |i| {
                let mut v = 0.0;
                // SAFETY: the FMU must reject NULL before reading.
                unsafe { (i.api.get_real)(i.c, null(), 1, &mut v) }
            },
        );
        c.case(
            fmu,
            Prep::Ready,
            "fmi2GetReal value = NULL, nvr = 1",
            ERROR,
            &["value is NULL"],
            true,
            |i| {
                let vr = i.vr(output);
                // SAFETY: as above.
                unsafe { (i.api.get_real)(i.c, &vr, 1, null_mut()) }
            },
        );
        c.case(
            fmu,
            Prep::Ready,
            "fmi2SetReal value = NULL, nvr = 1",
            ERROR,
            &["fmi2SetReal", "value is NULL"],
            true,
            |i| {
                let vr = i.vr(input);
                // SAFETY: as above.
                unsafe { (i.api.set_real)(i.c, &vr, 1, null()) }
            },
        );
        c.case(
            fmu,
            Prep::Ready,
            "fmi2GetReal / fmi2SetReal with nvr = 0 and NULL arrays",
            OK,
            &[],
            true,
            |i| {
                // SAFETY: nvr = 0: nothing is read or written.
                let a = unsafe { (i.api.get_real)(i.c, null(), 0, null_mut()) };
                // SAFETY: nvr = 0: nothing is read or written.
                let b = unsafe { (i.api.set_real)(i.c, null(), 0, null()) };
                a.max(b)
            },
        );
        c.case(
            fmu,
            Prep::Ready,
            "fmi2GetReal unknown vr 9999",
            ERROR,
            &["unknown Real value reference 9999"],
            true,
            |i| i.get_reals(&[9999]).0,
        );
        c.case(
            fmu,
            Prep::Ready,
            "fmi2SetReal unknown vr 9999",
            ERROR,
            &["unknown Real value reference 9999", "none applied"],
            true,
            |i| set_vr(i, 9999, 1.0),
        );
        c.case(
            fmu,
            Prep::Ready,
            &format!("fmi2GetInteger on Real vr of '{output}'"),
            ERROR,
            &["is not an Integer variable", output],
            true,
            |i| {
                let vr = i.vr(output);
                let mut v = 0;
                // SAFETY: valid pointers.
                unsafe { (i.api.get_integer)(i.c, &vr, 1, &mut v) }
            },
        );
        c.case(
            fmu,
            Prep::Ready,
            &format!("fmi2SetBoolean on Real vr of '{input}'"),
            ERROR,
            &["is not a Boolean variable", input],
            true,
            |i| {
                let vr = i.vr(input);
                // SAFETY: valid pointers.
                unsafe { (i.api.set_boolean)(i.c, &vr, 1, &1) }
            },
        );
        c.case(
            fmu,
            Prep::Ready,
            &format!("fmi2SetReal on output '{output}'"),
            ERROR,
            &[output, "causality output", "cannot be set by a master"],
            true,
            |i| i.set_real(output, 1.0),
        );
        c.case(
            fmu,
            Prep::Ready,
            "fmi2SetString with invalid UTF-8 (0xff 0xfe)",
            ERROR,
            &["fmi2SetString", "not valid UTF-8", "no String variables"],
            true,
            |i| {
                let vr = 0u32;
                let s = c"\xff\xfe".as_ptr();
                // SAFETY: a NUL-terminated (non-UTF-8) string.
                unsafe { (i.api.set_string)(i.c, &vr, 1, &s) }
            },
        );
        c.case(
            fmu,
            Prep::Ready,
            "fmi2SetString value[0] = NULL",
            ERROR,
            &["value[0] is NULL"],
            true,
            |i| {
                let vr = 0u32;
                let s: fmi2String = null();
                // SAFETY: the FMU must reject the NULL string.
                unsafe { (i.api.set_string)(i.c, &vr, 1, &s) }
            },
        );
        c.case(
            fmu,
            Prep::Ready,
            "fmi2GetString vr 0",
            ERROR,
            &["is not a String variable", "no String variables"],
            true,
            |i| {
                let vr = 0u32;
                let mut s: fmi2String = null();
                // SAFETY: valid pointers.
                unsafe { (i.api.get_string)(i.c, &vr, 1, &mut s) }
            },
        );
        c.case(
            fmu,
            Prep::Ready,
            "fmi2SetDebugLogging categories = NULL, nCategories = 2",
            ERROR,
            &["fmi2SetDebugLogging", "categories is NULL but 2 elements"],
            true,
            |i| {
                // SAFETY: the FMU must reject NULL before reading.
                unsafe { (i.api.set_debug_logging)(i.c, 1, 2, null()) }
            },
        );
        c.case(
            fmu,
            Prep::Ready,
            "fmi2SetDebugLogging categories[0] = NULL",
            ERROR,
            &["categories[0] is NULL"],
            true,
            |i| {
                let cats: [fmi2String; 1] = [null()];
                // SAFETY: one (NULL) element.
                unsafe { (i.api.set_debug_logging)(i.c, 1, 1, cats.as_ptr()) }
            },
        );
        c.case(
            fmu,
            Prep::Ready,
            "fmi2SetDebugLogging unknown category \"logEverything\"",
            ERROR,
            &["unknown log category \"logEverything\"", "logAll", "nothing changed"],
            true,
            |i| {
                let a = cstr("logCalls");
                let b = cstr("logEverything");
                let cats = [a.as_ptr(), b.as_ptr()];
                // SAFETY: two valid strings.
                unsafe { (i.api.set_debug_logging)(i.c, 1, 2, cats.as_ptr()) }
            },
        );
        c.case(
            fmu,
            Prep::Ready,
            "fmi2SetDebugLogging categories = NULL, nCategories = 0 (all)",
            OK,
            &[],
            true,
            |i| {
                // SAFETY: nCategories = 0 means all categories.
                unsafe { (i.api.set_debug_logging)(i.c, 0, 0, null()) }
            },
        );
        c.case(
            fmu,
            Prep::Ready,
            "fmi2GetStatus value = NULL",
            ERROR,
            &["fmi2GetStatus", "output pointer value is NULL"],
            true,
            |i| {
                // SAFETY: the FMU must reject NULL.
                unsafe { (i.api.get_status)(i.c, fmi2StatusKind_fmi2DoStepStatus, null_mut()) }
            },
        );
        c.case(
            fmu,
            Prep::Ready,
            "fmi2GetRealStatus(fmi2PendingStatus)",
            DISCARD,
            &["fmi2PendingStatus is not provided"],
            true,
            |i| {
                let mut r = 0.0;
                // SAFETY: valid out pointer.
                unsafe { (i.api.get_real_status)(i.c, fmi2StatusKind_fmi2PendingStatus, &mut r) }
            },
        );
        c.case(
            fmu,
            Prep::Ready,
            "fmi2GetDirectionalDerivative",
            ERROR,
            &["providesDirectionalDerivative"],
            true,
            |i| {
                let (vr, mut out) = (0u32, 0.0);
                // SAFETY: valid pointers.
                unsafe { (i.api.get_directional_derivative)(i.c, &vr, 1, &vr, 1, &1.0, &mut out) }
            },
        );
        c.case(
            fmu,
            Prep::Ready,
            "fmi2SetRealInputDerivatives",
            ERROR,
            &["canInterpolateInputs"],
            true,
            |i| {
                let vr = i.vr(input);
                // SAFETY: valid pointers.
                unsafe { (i.api.set_real_input_derivatives)(i.c, &vr, 1, &1, &1.0) }
            },
        );
        c.case(
            fmu,
            Prep::Ready,
            "fmi2CancelStep (no step pending)",
            ERROR,
            &["fmi2CancelStep", "not allowed"],
            true,
            |i| {
                // SAFETY: live instance.
                unsafe { (i.api.cancel_step)(i.c) }
            },
        );
        fmu_state_arguments(c, fmu);
        null_and_foreign_components(c, fmu);
        instantiate_arguments(c, fmu);
    }
}

fn fmu_state_arguments(c: &mut Catalogue, fmu: &'static str) {
    c.case(
        fmu,
        Prep::Ready,
        "fmi2FreeFMUstate with *FMUstate = NULL",
        OK,
        &[],
        true,
        |i| {
            let mut p: fmi2FMUstate = null_mut();
            // SAFETY: a NULL state is a no-op.
            unsafe { (i.api.free_fmu_state)(i.c, &mut p) }
        },
    );
    c.case(
        fmu,
        Prep::Ready,
        "fmi2FreeFMUstate with FMUstate = NULL (no slot)",
        ERROR,
        &["fmi2FreeFMUstate", "FMUstate is NULL"],
        true,
        |i| {
            // SAFETY: the FMU must reject NULL.
            unsafe { (i.api.free_fmu_state)(i.c, null_mut()) }
        },
    );
    c.case(
        fmu,
        Prep::Ready,
        "fmi2GetFMUstate with FMUstate = NULL (no slot)",
        ERROR,
        &["FMUstate is NULL"],
        true,
        |i| {
            // SAFETY: the FMU must reject NULL.
            unsafe { (i.api.get_fmu_state)(i.c, null_mut()) }
        },
    );
    c.case(
        fmu,
        Prep::Ready,
        "fmi2SetFMUstate(NULL)",
        ERROR,
        &["fmi2SetFMUstate", "FMUstate is NULL"],
        true,
        |i| i.set_state(null_mut()),
    );
    c.case(
        fmu,
        Prep::Ready,
        "fmi2SerializedFMUstateSize(NULL state)",
        ERROR,
        &["FMUstate is NULL"],
        true,
        |i| {
            let mut n = 0;
            // SAFETY: the FMU must reject NULL.
            unsafe { (i.api.serialized_fmu_state_size)(i.c, null_mut(), &mut n) }
        },
    );
    c.case(
        fmu,
        Prep::Ready,
        "fmi2SerializeFMUstate with a buffer 1 byte too small",
        ERROR,
        &["fmi2SerializeFMUstate", "does not match the serialized size"],
        true,
        |i| {
            let s = i.state();
            let n = i.serialize(s).len();
            let mut buf = vec![0 as fmi2Byte; n - 1];
            // SAFETY: `buf` has n - 1 bytes and that is the size passed.
            let st = unsafe { (i.api.serialize_fmu_state)(i.c, s, buf.as_mut_ptr(), n - 1) };
            i.free_state(s);
            st
        },
    );
    c.case(
        fmu,
        Prep::Ready,
        "fmi2SerializeFMUstate with serializedState = NULL",
        ERROR,
        &["serializedState is NULL"],
        true,
        |i| {
            let s = i.state();
            let n = i.serialize(s).len();
            // SAFETY: the FMU must reject NULL.
            let st = unsafe { (i.api.serialize_fmu_state)(i.c, s, null_mut(), n) };
            i.free_state(s);
            st
        },
    );
    c.case(
        fmu,
        Prep::Ready,
        "fmi2DeSerializeFMUstate of 0 bytes",
        ERROR,
        &["cannot deserialize", "bad magic"],
        true,
        |i| i.deserialize(&[]).0,
    );
    c.case(
        fmu,
        Prep::Ready,
        "fmi2DeSerializeFMUstate of a blob truncated by 1 byte",
        ERROR,
        &["truncated"],
        true,
        |i| {
            let s = i.state();
            let b = i.serialize(s);
            i.free_state(s);
            i.deserialize(&b[..b.len() - 1]).0
        },
    );
    c.case(
        fmu,
        Prep::Ready,
        "fmi2DeSerializeFMUstate of a blob with one payload bit flipped",
        ERROR,
        &["corrupted FMU state: checksum"],
        true,
        |i| {
            let s = i.state();
            let mut b = i.serialize(s);
            i.free_state(s);
            let k = b.len() / 2;
            b[k] ^= 1;
            i.deserialize(&b).0
        },
    );
    c.case(
        fmu,
        Prep::Ready,
        "fmi2DeSerializeFMUstate of random bytes",
        ERROR,
        &["bad magic"],
        true,
        |i| {
            let b: Vec<fmi2Byte> = (0..200).map(|k| (k * 37 % 251) as fmi2Byte).collect();
            i.deserialize(&b).0
        },
    );
    let other = if fmu == PLANT { CONTROLLER } else { PLANT };
    c.case(
        fmu,
        Prep::Ready,
        &format!("fmi2DeSerializeFMUstate of a {other} blob"),
        ERROR,
        &["belongs to another FMU", other],
        true,
        |i| {
            let o = Fmu::new(other);
            o.init();
            let s = o.state();
            let b = o.serialize(s);
            o.free_state(s);
            i.deserialize(&b).0
        },
    );
    c.case(
        fmu,
        Prep::Ready,
        &format!("fmi2SetFMUstate with a {other} FMU state pointer"),
        ERROR,
        &["is not an FMU state of", fmu],
        true,
        |i| {
            let o = Fmu::new(other);
            o.init();
            let s = o.state();
            let st = i.set_state(s);
            o.free_state(s);
            st
        },
    );
    c.case(
        fmu,
        Prep::Ready,
        "fmi2SetFMUstate with an already freed FMU state",
        ERROR,
        &["is not an FMU state of", "already freed"],
        true,
        |i| {
            let s = i.state();
            let stale = s;
            i.free_state(s);
            i.set_state(stale)
        },
    );
    c.case(
        fmu,
        Prep::Ready,
        "fmi2FreeFMUstate twice (stale copy of the pointer)",
        ERROR,
        &["fmi2FreeFMUstate", "already freed"],
        true,
        |i| {
            let s = i.state();
            let mut stale = s;
            i.free_state(s);
            // SAFETY: the FMU must reject the stale pointer: its cell (memory the FMU keeps) says it was freed.
            unsafe { (i.api.free_fmu_state)(i.c, &mut stale) }
        },
    );
}

fn null_and_foreign_components(c: &mut Catalogue, fmu: &'static str) {
    let api = api(fmu);
    let mut v = 0.0;
    let vr = 0u32;
    // SAFETY: NULL components must be rejected without being dereferenced.
    let statuses = unsafe {
        [
            (api.do_step)(null_mut(), 0.0, 1e-3, 0),
            (api.get_real)(null_mut(), &vr, 1, &mut v),
            (api.set_real)(null_mut(), &vr, 1, &v),
            (api.enter_initialization_mode)(null_mut()),
            (api.reset)(null_mut()),
            (api.set_fmu_state)(null_mut(), null_mut()),
        ]
    };
    assert!(statuses.iter().all(|s| *s == ERROR), "{fmu}: {statuses:?}");
    // SAFETY: NULL is ignored.
    unsafe { (api.free_instance)(null_mut()) };
    c.row(fmu, "c = NULL (fmi2DoStep, fmi2GetReal, fmi2SetReal, fmi2EnterInitializationMode, fmi2Reset, fmi2SetFMUstate; fmi2FreeInstance ignores it)", ERROR, "(none: no instance, so no logger)".into());

    let other = if fmu == PLANT { CONTROLLER } else { PLANT };
    let o = Fmu::new(other);
    // SAFETY: a live instance of the other FMU: its tag does not match, so it is not used.
    let s = unsafe { (api.do_step)(o.c, 0.0, 1e-3, 0) };
    assert_eq!(s, ERROR);
    c.row(
        fmu,
        &format!("c = an instance of {other}"),
        s,
        "(none: rejected by the instance tag before any use)".into(),
    );

    let stale = Fmu::new(fmu);
    let ptr = stale.c;
    drop(stale);
    // SAFETY: the FMU must reject a freed instance: its cell (memory the FMU keeps) says it was freed.
    let s = unsafe { (api.do_step)(ptr, 0.0, 1e-3, 0) };
    assert_eq!(s, ERROR);
    // SAFETY: as above; a double free must be ignored.
    unsafe { (api.free_instance)(ptr) };
    c.row(
        fmu,
        "c = an instance already freed (fmi2DoStep; then fmi2FreeInstance again)",
        s,
        "(none: not a live instance; the second free is ignored)".into(),
    );
}

/// (what, instanceName bytes (`ok` = a unique name), fmuType, GUID, callbacks, expected message).
type InstantiateCase<'a> = (
    &'a str,
    Option<&'a [u8]>,
    fmi2Type,
    Option<String>,
    &'a fmi2CallbackFunctions,
    &'a str,
);

fn instantiate_arguments(c: &mut Catalogue, fmu: &'static str) {
    let api = api(fmu);
    capture();
    let f = callbacks();
    let mut no_logger = callbacks();
    no_logger.logger = None;
    let mut no_alloc = callbacks();
    no_alloc.allocateMemory = None;
    let guid = cstr(&api.guid);
    let res = cstr("file:///tmp");
    let cases: Vec<InstantiateCase> = vec![
        (
            "wrong GUID",
            Some(b"ok"),
            fmi2Type_fmi2CoSimulation,
            Some("{00000000-0000-0000-0000-000000000000}".into()),
            &f,
            "GUID mismatch",
        ),
        (
            "fmuGUID = NULL",
            Some(b"ok"),
            fmi2Type_fmi2CoSimulation,
            None,
            &f,
            "fmuGUID is NULL",
        ),
        (
            "fmuType = fmi2ModelExchange",
            Some(b"ok"),
            fmi2Type_fmi2ModelExchange,
            Some(api.guid.clone()),
            &f,
            "fmi2ModelExchange is not supported",
        ),
        (
            "fmuType = 7",
            Some(b"ok"),
            7,
            Some(api.guid.clone()),
            &f,
            "unknown value 7",
        ),
        (
            "instanceName = \"\"",
            Some(b""),
            fmi2Type_fmi2CoSimulation,
            Some(api.guid.clone()),
            &f,
            "has no non-white-space character",
        ),
        (
            "instanceName = NULL",
            None,
            fmi2Type_fmi2CoSimulation,
            Some(api.guid.clone()),
            &f,
            "instanceName is NULL",
        ),
        (
            "instanceName invalid UTF-8",
            Some(b"\xff"),
            fmi2Type_fmi2CoSimulation,
            Some(api.guid.clone()),
            &f,
            "not valid UTF-8",
        ),
        (
            "functions->allocateMemory = NULL",
            Some(b"ok"),
            fmi2Type_fmi2CoSimulation,
            Some(api.guid.clone()),
            &no_alloc,
            "allocateMemory",
        ),
        (
            "functions->logger = NULL",
            Some(b"ok"),
            fmi2Type_fmi2CoSimulation,
            Some(api.guid.clone()),
            &no_logger,
            "",
        ),
    ];
    let _ = &guid;
    for (what, name, ty, g, funcs, needle) in cases {
        let label = unique_name("instantiate");
        let name_c = name.map(|n| {
            let mut v = if n == b"ok" {
                label.as_bytes().to_vec()
            } else {
                n.to_vec()
            };
            v.push(0);
            v
        });
        let g = g.map(|g| cstr(&g));
        // SAFETY: every pointer is NULL or a NUL-terminated string / valid callback struct.
        let comp = unsafe {
            (api.instantiate)(
                name_c.as_ref().map_or(null(), |n| n.as_ptr().cast()),
                ty,
                g.as_ref().map_or(null(), |g| g.as_ptr()),
                res.as_ptr(),
                funcs,
                0,
                0,
            )
        };
        assert!(
            comp.is_null(),
            "{fmu}: fmi2Instantiate with {what} returned an instance"
        );
        let target = match name {
            Some(b"ok") => label.clone(),
            Some(b"") => String::new(),
            _ => "(invalid instanceName)".into(),
        };
        let msg = if needle.is_empty() {
            "(none: there is no logger)".to_owned()
        } else {
            let logs = errors_of(&target);
            let m = logs.last().cloned().unwrap_or_default();
            assert!(
                m.contains(needle) && m.contains("returning NULL"),
                "{fmu}: {what}: {m:?} lacks {needle:?}"
            );
            m
        };
        c.row(
            fmu,
            &format!("fmi2Instantiate {what}"),
            ERROR,
            format!("returns NULL; {msg}"),
        );
    }
    // NULL functions pointer.
    // SAFETY: the FMU must reject NULL callbacks.
    let comp = unsafe {
        (api.instantiate)(
            guid.as_ptr(),
            fmi2Type_fmi2CoSimulation,
            guid.as_ptr(),
            null(),
            null(),
            0,
            0,
        )
    };
    assert!(comp.is_null());
    c.row(
        fmu,
        "fmi2Instantiate functions = NULL",
        ERROR,
        "returns NULL; (none: there is no logger)".into(),
    );
}

fn values(c: &mut Catalogue) {
    for fmu in FMUS {
        let input = if fmu == PLANT { "D_y" } else { "q" };
        let param = if fmu == PLANT { "psi_0" } else { "b" };
        for (label, x) in [("NaN", f64::NAN), ("+Inf", f64::INFINITY), ("-Inf", f64::NEG_INFINITY)] {
            c.case(
                fmu,
                Prep::Ready,
                &format!("fmi2SetReal input '{input}' = {label}"),
                ERROR,
                &[input, "not finite", "none applied"],
                true,
                |i| i.set_real(input, x),
            );
            c.case(
                fmu,
                Prep::Instantiated,
                &format!("fmi2SetReal parameter '{param}' = {label}"),
                ERROR,
                &[param, "not finite"],
                true,
                |i| i.set_real(param, x),
            );
        }
        c.case(
            fmu,
            Prep::Ready,
            &format!("fmi2SetReal ['{input}' = 0.1, '{input}' = NaN] in one call"),
            ERROR,
            &["1 of 2 values rejected, none applied"],
            true,
            |i| {
                let vr = i.vr(input);
                i.set_reals(&[vr, vr], &[0.1, f64::NAN])
            },
        );
        c.case(
            fmu,
            Prep::Instantiated,
            "fmi2SetupExperiment startTime = NaN",
            ERROR,
            &["startTime = NaN is not finite"],
            true,
            |i| i.setup(f64::NAN, None),
        );
        c.case(
            fmu,
            Prep::Instantiated,
            "fmi2SetupExperiment stopTime = Inf (defined)",
            ERROR,
            &["stopTime = inf must be finite"],
            true,
            |i| i.setup(0.0, Some(f64::INFINITY)),
        );
        c.case(
            fmu,
            Prep::Instantiated,
            "fmi2SetupExperiment stopTime 0.5 < startTime 1",
            ERROR,
            &["stopTime = 0.5 must be finite and >= startTime = 1"],
            true,
            |i| i.setup(1.0, Some(0.5)),
        );
        for (label, h) in [("0", 0.0), ("-1e-3", -1e-3), ("NaN", f64::NAN), ("+Inf", f64::INFINITY)] {
            c.case(
                fmu,
                Prep::Ready,
                &format!("fmi2DoStep h = {label}"),
                ERROR,
                &[
                    "fmi2DoStep",
                    "communicationStepSize",
                    "must be finite and > 0",
                    "instance unchanged",
                ],
                true,
                |i| i.step(0.0, h),
            );
        }
        c.case(
            fmu,
            Prep::Ready,
            "fmi2DoStep currentCommunicationPoint = 0.5 at FMU time 0",
            ERROR,
            &["currentCommunicationPoint = 0.5 does not match the FMU's time 0"],
            true,
            |i| i.step(0.5, 1e-3),
        );
        c.case(
            fmu,
            Prep::Ready,
            "fmi2DoStep currentCommunicationPoint = NaN",
            ERROR,
            &["currentCommunicationPoint = NaN"],
            true,
            |i| i.step(f64::NAN, 1e-3),
        );
        c.case(
            fmu,
            Prep::Ready,
            "fmi2DoStep repeated at the same communication point (after a step from 0)",
            ERROR,
            &["currentCommunicationPoint = 0 does not match the FMU's time 0.001"],
            false,
            |i| {
                assert_eq!(i.step(0.0, 1e-3), OK);
                i.step(0.0, 1e-3)
            },
        );
        c.case(
            fmu,
            Prep::Instantiated,
            "fmi2DoStep beyond stopTime (stopTime 0.0105, step 0.01 → 0.02)",
            ERROR,
            &["ends at 0.02 after stopTime = 0.0105"],
            false,
            |i| {
                assert_eq!(i.setup(0.0, Some(0.0105)), OK);
                assert_eq!(i.enter_init(), OK);
                assert_eq!(i.exit_init(), OK);
                assert_eq!(i.step(0.0, 0.01), OK);
                i.step(0.01, 0.01)
            },
        );
    }
    plant_values(c);
    controller_values(c);
}

fn plant_values(c: &mut Catalogue) {
    let fmu = PLANT;
    c.case(
        fmu,
        Prep::Instantiated,
        "fmi2SetReal I_xx = -0.1 (declared min 0)",
        ERROR,
        &["'I_xx' = -0.1 rejected: below min 0"],
        true,
        |i| i.set_real("I_xx", -0.1),
    );
    c.case(
        fmu,
        Prep::Instantiated,
        "fmi2SetReal theta_0 = 89.5 deg (declared max 89 deg)",
        ERROR,
        &["'theta_0'", "above max"],
        true,
        |i| i.set_real("theta_0", 89.5f64.to_radians()),
    );
    c.case(
        fmu,
        Prep::Init,
        "I_xx = 0 at fmi2ExitInitializationMode",
        ERROR,
        &[
            "fmi2ExitInitializationMode",
            "invalid parameter",
            "inertia I is not symmetric positive definite",
            "-> Error",
        ],
        false,
        |i| {
            assert_eq!(i.set_real("I_xx", 0.0), OK);
            i.exit_init()
        },
    );
    c.case(
        fmu,
        Prep::Init,
        "I_xy = 1 (indefinite inertia) at fmi2ExitInitializationMode",
        ERROR,
        &["inertia I is not symmetric positive definite"],
        false,
        |i| {
            assert_eq!(i.set_real("I_xy", 1.0), OK);
            i.exit_init()
        },
    );
    c.case(
        fmu,
        Prep::Init,
        "h_max = 0 (below the 1 us floor of the substep)",
        ERROR,
        &["'h_max' = 0 rejected: below min 0.000001"],
        true,
        |i| i.set_real("h_max", 0.0),
    );
    c.case(
        fmu,
        Prep::Instantiated,
        "gimbal lock: theta_0 = 88.5 deg, q_0 = 2 rad/s, fmi2DoStep h = 0.01",
        DISCARD,
        &[
            "gimbal lock",
            "pitch angle theta",
            "StepComplete -> StepFailed",
            "fmi2SetFMUstate",
        ],
        false,
        |i| {
            assert_eq!(i.set_real("phi_0", 0.0), OK);
            assert_eq!(i.set_real("theta_0", 88.5f64.to_radians()), OK);
            assert_eq!(i.set_real("q_0", 2.0), OK);
            i.init();
            i.step(0.0, 0.01)
        },
    );
    c.case(
        fmu,
        Prep::Ready,
        "torque M_x = 1e308 (the state overflows in one step)",
        ERROR,
        &["fmi2DoStep", "non-finite", "-> Error"],
        false,
        |i| {
            assert_eq!(i.set_real("M_x", 1e308), OK);
            i.step(0.0, 0.01)
        },
    );
}

fn controller_values(c: &mut Catalogue) {
    let fmu = CONTROLLER;
    for (p, v, needle) in [
        ("k", 0.0, "parameter k = 0 must be > 0"),
        ("mu_2", 0.0, "parameter mu_2 = 0 must be > 0"),
        ("a", 0.0, "parameter a = 0 must be > 0"),
        ("I_yy_nom", 0.0, "inertia I_nom is not symmetric positive definite"),
    ] {
        c.case(
            fmu,
            Prep::Init,
            &format!("{p} = {v} at fmi2ExitInitializationMode"),
            ERROR,
            &["fmi2ExitInitializationMode", needle, "-> Error"],
            false,
            |i| {
                assert_eq!(i.set_real(p, v), OK);
                i.exit_init()
            },
        );
    }
    c.case(
        fmu,
        Prep::Instantiated,
        "fmi2SetReal k = -0.05 (declared min 0)",
        ERROR,
        &["'k' = -0.05 rejected: below min 0"],
        true,
        |i| i.set_real("k", -0.05),
    );
    c.case(
        fmu,
        Prep::Init,
        "gain_units = 7 at fmi2ExitInitializationMode",
        ERROR,
        &["gain_units = 7 must be 0", "or 1"],
        false,
        |i| {
            assert_eq!(i.set_int("gain_units", 7), OK);
            i.exit_init()
        },
    );
    c.case(
        fmu,
        Prep::Init,
        "k3_1 = 0.4 (Theorem 3 needs > 0.5)",
        WARNING,
        &["k3_1 = 0.4 violates Theorem 3"],
        false,
        |i| {
            assert_eq!(i.set_real("k3_1", 0.4), OK);
            i.exit_init()
        },
    );
    c.case(
        fmu,
        Prep::Init,
        "k = 1.5 (Theorem 3 needs 0 < k < 1)",
        WARNING,
        &["k = 1.5 violates Theorem 3"],
        false,
        |i| {
            assert_eq!(i.set_real("k", 1.5), OK);
            i.exit_init()
        },
    );
    c.case(
        fmu,
        Prep::Init,
        "k = 0.002 with communication step h = 0.01 (h > k)",
        WARNING,
        &["fmi2DoStep", "h = 0.01", "k = 0.002"],
        false,
        |i| {
            assert_eq!(i.set_real("k", 0.002), OK);
            assert_eq!(i.exit_init(), OK);
            i.step(0.0, 0.01)
        },
    );
    c.case(
        fmu,
        Prep::Ready,
        "measured theta = 90 deg, then fmi2GetReal M_x",
        ERROR,
        &[
            "fmi2GetReal",
            "theta = 90.000 deg is at or beyond the gimbal limit |theta| < 89 deg",
            "instance unchanged",
        ],
        false,
        |i| {
            assert_eq!(i.set_real("theta", 90f64.to_radians()), OK);
            i.try_real("M_x").0
        },
    );
    c.case(
        fmu,
        Prep::Ready,
        "measured theta = 90 deg, then fmi2DoStep",
        ERROR,
        &["fmi2DoStep", "Assumption 1", "-> Error"],
        false,
        |i| {
            assert_eq!(i.set_real("theta", 90f64.to_radians()), OK);
            i.step(0.0, 1e-3)
        },
    );
    c.case(
        fmu,
        Prep::Ready,
        "measured rates p = q = r = 1e308, then fmi2GetReal outputs",
        ERROR,
        &["fmi2GetReal", "non-finite outputs"],
        false,
        |i| {
            let vrs = [i.vr("p"), i.vr("q"), i.vr("r")];
            assert_eq!(i.set_reals(&vrs, &[1e308; 3]), OK);
            i.get_reals(&i.api.real_outputs()).0
        },
    );
}

#[test]
fn bad_input_catalogue() {
    let mut c = Catalogue { rows: Vec::new() };
    arguments(&mut c);
    values(&mut c);
    c.write();
}

#[test]
fn restoring_a_state_after_an_error_lets_the_simulation_continue() {
    for fmu in FMUS {
        let i = Fmu::new(fmu);
        i.init();
        let good = i.state();
        let input = if fmu == PLANT { "M_x" } else { "theta" };
        let bad = if fmu == PLANT { 1e308 } else { 90f64.to_radians() };
        assert_eq!(i.set_real(input, bad), OK);
        assert_eq!(i.step(0.0, 0.01), ERROR);
        i.assert_error(&["-> Error"]);
        assert_eq!(i.set_state(good), OK);
        assert_eq!(i.set_real(input, 0.0), OK);
        let mut t = 0.0;
        for _ in 0..10 {
            assert_eq!(i.step(t, 1e-3), OK, "{fmu}: {:?}", i.errors());
            t += 1e-3;
        }
        assert!(i.outputs().iter().all(|x| x.is_finite()));
        i.free_state(good);
    }
}

#[test]
fn a_failed_set_changes_nothing_even_partially() {
    for fmu in FMUS {
        let i = Fmu::new(fmu);
        i.init();
        let ins = i.api.vars_where(|v| v.is_input());
        let vrs: Vec<u32> = ins.iter().map(|v| v.vr).collect();
        let (_, before) = i.get_reals(&vrs);
        let mut vals: Vec<f64> = vrs.iter().map(|_| 0.123).collect();
        *vals.last_mut().unwrap() = f64::NAN;
        assert_eq!(i.set_reals(&vrs, &vals), ERROR);
        let (_, after) = i.get_reals(&vrs);
        assert_eq!(bits(&before), bits(&after), "{fmu}");
    }
}
