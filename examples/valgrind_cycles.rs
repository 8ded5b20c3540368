//! The memcheck driver of `scripts/valgrind.sh` (issue #7, item 8): loads the REAL built FMU shared
//! libraries with `libloading` and runs, for each FMU and each face (FMI 2.0, FMI 3.0), N cycles of
//! instantiate → initialise → 100 steps → FMU state get / serialize / deserialize / set / free →
//! terminate → free, plus the error paths (bad arguments, a state the master forgets to free,
//! stale pointers) every 10th cycle. Run it under `valgrind --leak-check=full`.
//!
//! Usage: `valgrind_cycles [CYCLES]` (default 1000). The shared libraries are looked up like the
//! conformance tests do (`FMU_LIB_DIR`, then `x86_64-unknown-linux-gnu/release` under
//! `$CARGO_TARGET_DIR` or `target/`: the glibc-2.17 build `cargo build-fmu` ships).

#[path = "../tests/common/mod.rs"]
mod common;

use common::*;

fn cycle(face: &'static Face, fmu: &str, k: usize) {
    let i = Fmu::on(face, fmu);
    // An input set at every step; the external-model FMUs have none, but a parameter that makes
    // their state richer (the turbulence generator, the step prefilter).
    let (input, parameter) = match fmu {
        PLANT => (Some("M_x"), "h_max"),
        CONTROLLER => (Some("theta_ref"), "k"),
        WIND => (None, "D_x_turbulence_std"),
        _ => (None, "phi_ref_step_height"),
    };
    assert_eq!(i.setup(0.0, Some(1.0)), OK);
    assert_eq!(i.enter_init(), OK);
    if input.is_none() {
        assert_eq!(i.set_real(parameter, 0.1), OK);
    }
    assert_eq!(i.exit_init(), OK);
    let h = 1e-3;
    let mut t = 0.0;
    for n in 0..100 {
        if let Some(input) = input {
            assert_eq!(i.set_real(input, 0.01 * (n as f64 * 0.1).sin()), OK);
        }
        let out = i.outputs();
        assert!(out.iter().all(|x| x.is_finite()));
        assert_eq!(i.step(t, h), OK);
        t += h;
    }
    let s = i.state();
    let blob = i.serialize(s);
    let (st, back) = i.deserialize(&blob);
    assert_eq!(st, OK);
    assert_eq!(i.set_state(back), OK);
    i.free_state(back);
    i.free_state(s);
    if k.is_multiple_of(10) {
        // Error paths allocate messages: they must not leak either.
        assert_eq!(i.set_real(input.unwrap_or(parameter), f64::NAN), ERROR);
        assert_eq!(i.step(0.0, h), ERROR);
        assert_eq!(i.deserialize(&blob[..blob.len() / 2]).0, ERROR);
        let forgotten = i.state(); // freed by FreeInstance
        let _ = forgotten;
        let gone = i.state();
        i.free_state(gone);
        assert_eq!(i.set_state(gone), ERROR); // stale: rejected by its retired cell (an invalid read here would fail memcheck)
    }
    assert_eq!(i.terminate(), OK);
    if k % 10 == 5 {
        assert_eq!(i.reset(), OK);
    }
    drop(i); // FreeInstance
}

fn main() {
    let cycles: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(1000);
    for face in FACES {
        for fmu in ALL_FMUS {
            eprintln!(
                "{} {fmu}: {} ({cycles} cycles)",
                face.version,
                library_path(fmu).display()
            );
            for k in 0..cycles {
                cycle(face, fmu, k);
            }
        }
        // A stale instance pointer is rejected by its retired cell, which the FMU keeps: no invalid read.
        let api = api_on(face, PLANT);
        let i = Fmu::on(face, PLANT);
        let c = i.c;
        drop(i);
        // SAFETY: the FMU must reject the freed instance (its cell says so) without an invalid read.
        assert_eq!(unsafe { api.driver.do_step(c, 0.0, 1e-3, false) }, ERROR);
    }
    eprintln!("valgrind_cycles: {cycles} cycles of each FMU through each face done");
}
