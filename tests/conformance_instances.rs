//! Many instances and many threads (issue #7, item 6; libcosim's habits, item 5) against the REAL
//! built shared libraries: 64 instances of each FMU in one process are independent, and 8 threads,
//! each driving its own instances (created on one thread, stepped on others, as libcosim's worker
//! pool does), give results bit-identical to a serial run.

mod common;

use std::sync::mpsc;
use std::thread;

use common::*;

/// A closed loop plant ↔ controller with per-pair parameters; returns every output sample's bits.
/// `delayed` wires the controller's torque into the plant one step late (libcosim's connections).
fn closed_loop(plant: &Fmu, ctrl: &Fmu, steps: usize, delayed: bool) -> Vec<u64> {
    let h = 1e-3;
    let meas = ["phi", "theta", "psi", "p", "q", "r"];
    let (pv, cv): (Vec<u32>, Vec<u32>) = meas.iter().map(|n| (plant.vr(n), ctrl.vr(n))).unzip();
    let torque = ["M_x", "M_y", "M_z"];
    let (cm, pm): (Vec<u32>, Vec<u32>) = torque.iter().map(|n| (ctrl.vr(n), plant.vr(n))).unzip();
    let mut trace = Vec::new();
    let mut last_m = vec![0.0; 3];
    let mut t: f64 = 0.0;
    for k in 0..steps {
        let (s, y) = plant.get_reals(&pv);
        assert_eq!(s, OK);
        assert_eq!(ctrl.set_reals(&cv, &y), OK);
        let (s, m) = ctrl.get_reals(&cm);
        assert_eq!(s, OK);
        let applied = if delayed { last_m.clone() } else { m.clone() };
        last_m = m;
        assert_eq!(plant.set_reals(&pm, &applied), OK);
        let d = [1.0 + (1.6 * t).sin(), 0.5, 1.0 + (1.6 * t).cos()];
        let dv = [plant.vr("D_x"), plant.vr("D_y"), plant.vr("D_z")];
        assert_eq!(plant.set_reals(&dv, &d), OK);
        assert_eq!(plant.step(t, h), OK, "step {k}: {:?}", plant.errors());
        assert_eq!(ctrl.step(t, h), OK, "step {k}: {:?}", ctrl.errors());
        t += h;
        trace.extend(bits(&y));
        trace.extend(bits(&applied));
    }
    trace
}

/// A plant/controller pair whose parameters depend on `seed`, initialised, the plant through
/// `faces.0` and the controller through `faces.1` (one library serves both faces at once).
fn pair_on(faces: (&'static Face, &'static Face), seed: usize) -> (Fmu, Fmu) {
    let plant = Fmu::on(faces.0, PLANT);
    let ctrl = Fmu::on(faces.1, CONTROLLER);
    let x = seed as f64;
    assert_eq!(plant.set_real("phi_0", (0.02 * x).sin() * 0.2), OK);
    assert_eq!(plant.set_real("I_zz", 0.4 + 0.003 * x), OK);
    assert_eq!(ctrl.set_real("k1_1", 2.0 + 0.01 * x), OK);
    assert_eq!(ctrl.set_real("psi_ref", 0.01 * x), OK);
    plant.init();
    ctrl.init();
    (plant, ctrl)
}

/// [`pair_on`] with both through FMI 2.0.
fn pair(seed: usize) -> (Fmu, Fmu) {
    pair_on((&FMI2, &FMI2), seed)
}

#[test]
fn sixty_four_instances_of_each_fmu_are_independent() {
    const N: usize = 64;
    const STEPS: usize = 200;
    const MORE: usize = 20;
    // Reference: each pair alone in the process (one at a time), run for STEPS + MORE steps.
    let full: Vec<Vec<u64>> = (0..N)
        .map(|k| {
            let (p, c) = pair(k);
            closed_loop(&p, &c, STEPS + MORE, false)
        })
        .collect();
    let per_step = full[0].len() / (STEPS + MORE);
    let reference: Vec<Vec<u64>> = full.iter().map(|t| t[..STEPS * per_step].to_vec()).collect();
    // All 64 pairs alive at once, stepped interleaved: step j of every pair before step j + 1.
    let pairs: Vec<(Fmu, Fmu)> = (0..N).map(pair).collect();
    let mut traces = vec![Vec::new(); N];
    for _ in 0..STEPS / 20 {
        for (k, (p, c)) in pairs.iter().enumerate() {
            traces[k].extend(closed_loop_resume(p, c, 20));
        }
    }
    for k in 0..N {
        assert_eq!(
            traces[k], reference[k],
            "pair {k} differs when 64 pairs share the process"
        );
    }
    // Distinct parameters gave distinct results (the instances really are separate).
    assert_ne!(reference[0], reference[1]);
    // Freeing half of them leaves the others intact.
    let mut pairs = pairs;
    let survivors: Vec<(Fmu, Fmu)> = pairs
        .drain(..)
        .enumerate()
        .filter(|(k, _)| k % 2 == 0)
        .map(|(_, p)| p)
        .collect();
    for (k, (p, c)) in survivors.iter().enumerate() {
        let continued = closed_loop_resume(p, c, MORE);
        assert_eq!(
            continued,
            full[2 * k][STEPS * per_step..],
            "pair {} continued differently after the others were freed",
            2 * k
        );
    }
}

/// `closed_loop` continued from the instance's current time.
fn closed_loop_resume(plant: &Fmu, ctrl: &Fmu, steps: usize) -> Vec<u64> {
    let h = 1e-3;
    let (_, t0) = plant.time();
    let meas = ["phi", "theta", "psi", "p", "q", "r"];
    let (pv, cv): (Vec<u32>, Vec<u32>) = meas.iter().map(|n| (plant.vr(n), ctrl.vr(n))).unzip();
    let torque = ["M_x", "M_y", "M_z"];
    let (cm, pm): (Vec<u32>, Vec<u32>) = torque.iter().map(|n| (ctrl.vr(n), plant.vr(n))).unzip();
    let dv = [plant.vr("D_x"), plant.vr("D_y"), plant.vr("D_z")];
    let mut trace = Vec::new();
    let mut t = t0;
    for _ in 0..steps {
        let (_, y) = plant.get_reals(&pv);
        assert_eq!(ctrl.set_reals(&cv, &y), OK);
        let (_, m) = ctrl.get_reals(&cm);
        assert_eq!(plant.set_reals(&pm, &m), OK);
        let d = [1.0 + (1.6 * t).sin(), 0.5, 1.0 + (1.6 * t).cos()];
        assert_eq!(plant.set_reals(&dv, &d), OK);
        assert_eq!(plant.step(t, h), OK);
        assert_eq!(ctrl.step(t, h), OK);
        t += h;
        trace.extend(bits(&y));
        trace.extend(bits(&m));
    }
    trace
}

/// The same loops through every combination of faces, FMI 2.0 and FMI 3.0 instances of one library
/// alive at once, interleaved: each equals the FMI 2.0 pair alone, bit for bit.
#[test]
fn instances_of_both_faces_coexist_and_agree_bit_for_bit() {
    const STEPS: usize = 200;
    let reference: Vec<Vec<u64>> = (0..4)
        .map(|k| {
            let (p, c) = pair(k);
            closed_loop(&p, &c, STEPS, false)
        })
        .collect();
    let combos = [(&FMI2, &FMI3), (&FMI3, &FMI2), (&FMI3, &FMI3), (&FMI2, &FMI2)];
    let pairs: Vec<(Fmu, Fmu)> = combos.iter().enumerate().map(|(k, f)| pair_on(*f, k)).collect();
    let mut traces = vec![Vec::new(); pairs.len()];
    for _ in 0..STEPS / 20 {
        for (k, (p, c)) in pairs.iter().enumerate() {
            traces[k].extend(closed_loop_resume(p, c, 20));
        }
    }
    for (k, (plant, ctrl)) in combos.iter().enumerate() {
        assert_eq!(
            traces[k], reference[k],
            "plant through {}, controller through {}",
            plant.version, ctrl.version
        );
    }
}

#[test]
fn eight_threads_match_a_serial_run_bit_for_bit() {
    const THREADS: usize = 8;
    const STEPS: usize = 500;
    let serial: Vec<Vec<u64>> = (0..THREADS)
        .map(|k| {
            let (p, c) = pair(k);
            closed_loop(&p, &c, STEPS, true)
        })
        .collect();
    // Instantiate every pair on this thread, then hand each to its own worker thread (libcosim
    // instantiates on the main thread and steps from a worker pool).
    let handles: Vec<_> = (0..THREADS)
        .map(|k| {
            let (p, c) = pair(k);
            thread::spawn(move || closed_loop(&p, &c, STEPS, true))
        })
        .collect();
    for (k, h) in handles.into_iter().enumerate() {
        let parallel = h.join().expect("worker panicked");
        assert_eq!(parallel, serial[k], "thread {k} differs from the serial run");
    }
}

#[test]
fn instances_migrate_between_threads_every_step() {
    // Each step of one pair runs on a different thread (a work-stealing pool), while 7 other threads
    // instantiate, step and free their own instances at the same time.
    const STEPS: usize = 100;
    let reference = {
        let (p, c) = pair(99);
        closed_loop(&p, &c, STEPS, false)
    };
    let churn: Vec<_> = (0..7)
        .map(|k| {
            thread::spawn(move || {
                for j in 0..20 {
                    let (p, c) = pair(k * 100 + j);
                    closed_loop(&p, &c, 10, false);
                    let s = p.state();
                    let b = p.serialize(s);
                    p.free_state(s);
                    assert!(!b.is_empty());
                }
            })
        })
        .collect();
    let (mut p, mut c) = pair(99);
    let mut trace = Vec::new();
    for _ in 0..STEPS {
        let (tx, rx) = mpsc::channel();
        thread::spawn(move || {
            let part = closed_loop_resume(&p, &c, 1);
            tx.send((p, c, part)).expect("send back");
        });
        let (p2, c2, part) = rx.recv().expect("worker");
        p = p2;
        c = c2;
        trace.extend(part);
    }
    for h in churn {
        h.join().expect("churn thread");
    }
    assert_eq!(trace, reference);
}

/// Sixteen instances of every FMU, each with another value of its first fixed parameter, stepped
/// interleaved: each equals the same instance run alone, bit for bit; freeing every other one
/// leaves the rest continuing as they would have alone.
#[test]
fn instances_of_every_fmu_are_independent() {
    const N: usize = 16;
    const STEPS: usize = 60;
    for (face, fmu) in FACES.iter().flat_map(|f| ALL_FMUS.map(|m| (*f, m))) {
        let make = |k: usize| {
            let i = Fmu::on(face, fmu);
            let v = i.api.fixed_real_parameter();
            let x0 = v.start.unwrap_or(0.0);
            let x = (x0 * (1.0 - 0.01 * k as f64) + 1e-3 * k as f64)
                .clamp(v.min.unwrap_or(f64::MIN), v.max.unwrap_or(f64::MAX));
            assert_eq!(i.set_real(&v.name, x), OK, "{fmu}: {:?}", i.errors());
            i.init();
            i
        };
        let alone: Vec<Vec<u64>> = (0..N).map(|k| run_from(&make(k), 2 * STEPS, 1e-3)).collect();
        let per_step = alone[0].len() / (2 * STEPS + 1);
        let many: Vec<Fmu> = (0..N).map(make).collect();
        let mut traces = vec![Vec::new(); N];
        for _ in 0..STEPS / 10 {
            for (k, i) in many.iter().enumerate() {
                let part = run_from(i, 10, 1e-3);
                traces[k].extend_from_slice(&part[..part.len() - per_step]);
            }
        }
        for k in 0..N {
            assert_eq!(
                traces[k],
                alone[k][..STEPS * per_step],
                "{fmu}: instance {k} interleaved"
            );
        }
        let survivors: Vec<(usize, Fmu)> = many.into_iter().enumerate().filter(|(k, _)| k % 2 == 0).collect();
        for (k, i) in &survivors {
            assert_eq!(
                run_from(i, STEPS, 1e-3),
                alone[*k][STEPS * per_step..],
                "{fmu}: instance {k} after the frees"
            );
        }
    }
}
