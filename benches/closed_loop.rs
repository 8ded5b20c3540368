//! The 60 s paper scenario (60,000 steps of 1 ms): the pure library loop (our floor) against the same
//! closed loop through the two FMUs driven by the Rust master, plus the cost of one FMU step.
//!
//! `cargo bench --bench closed_loop`. The FMUs are taken from `$QUADROTOR_FMU_DIR` (default `dist/`,
//! filled by `cargo build-fmu`). Targets (issue #5): FMU closed loop ≤ 1.3× the library loop; the whole
//! scenario through the FMUs (load + run + record) ≤ 60 ms. After the criterion groups, a summary is
//! printed with medians of interleaved runs (library, FMU, library, …) so that the FMU/library ratio is
//! measured in the same run under the same machine load.

use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use criterion::{criterion_group, BatchSize, Criterion, Throughput};
use quadrotor_fmu::cosim::scenario::{build_master, FmuSet, LoopWiring, ScenarioFile};
use quadrotor_fmu::cosim::slave::Slave;
use quadrotor_fmu::model::closed_loop::{self, Scenario};
use quadrotor_fmu::model::plant::AttitudePlant;
use quadrotor_fmu::model::reference::command_at;
use quadrotor_fmu::model::smc::{GainUnits, UsdeSmc};

#[path = "common/bare_loop.rs"]
mod common;
use common::bare_loop;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `$QUADROTOR_FMU_DIR` or `<repo>/dist`; panics with the fix if the .fmu files are missing.
fn fmu_dir() -> PathBuf {
    let dir = std::env::var_os("QUADROTOR_FMU_DIR").map_or_else(|| root().join("dist"), PathBuf::from);
    for f in ["QuadrotorAttitude.fmu", "UsdeSmcController.fmu"] {
        assert!(
            dir.join(f).is_file(),
            "{} is missing: run `cargo build-fmu` (or set QUADROTOR_FMU_DIR to a directory holding the .fmu files)",
            dir.join(f).display()
        );
    }
    dir
}

/// The paper scenario as the main command reads it (gains in rad).
fn paper_scenario() -> Scenario {
    ScenarioFile::load(&root().join("scenarios/paper-simulation.toml"))
        .expect("paper scenario loads")
        .with_units(GainUnits::Rad)
}

/// Runs a built master over the scenario; returns the master so that dropping it (unloading the FMUs)
/// happens outside the timed region when the caller wants that.
fn run_master(mut m: LoopWiring, scn: &Scenario) -> (LoopWiring, usize) {
    let rec = m.run(scn, |_| {}).unwrap();
    (m, rec.rows())
}

fn master(scn: &Scenario, dir: &Path) -> LoopWiring {
    build_master(scn, &FmuSet::in_dir(dir), 1.0).unwrap()
}

fn closed_loop_benches(c: &mut Criterion) {
    let dir = fmu_dir();
    let cosim = paper_scenario();
    let lib = Scenario::paper_simulation(GainUnits::Rad);
    let n = lib.n_steps();
    assert_eq!(n, cosim.n_steps());

    let mut g = c.benchmark_group("paper-60s");
    g.throughput(Throughput::Elements(n as u64));
    g.sample_size(20);
    g.measurement_time(Duration::from_secs(8));
    g.bench_function("library bare loop (floor)", |b| {
        b.iter(|| black_box(bare_loop(black_box(&lib))))
    });
    g.bench_function("library closed_loop::run (with trace)", |b| {
        b.iter(|| black_box(closed_loop::run(black_box(&lib)).unwrap().samples.len()))
    });
    g.bench_function("FMUs + Rust master, run (with recording)", |b| {
        b.iter_batched(
            || master(&cosim, &dir),
            |m| run_master(m, &cosim),
            BatchSize::PerIteration,
        )
    });
    g.bench_function("FMUs + Rust master, load + run + unload", |b| {
        b.iter(|| black_box(run_master(master(&cosim, &dir), &cosim).1))
    });
    g.finish();

    fmu_step_benches(c, &dir, &lib);
    summary(&dir, &cosim, &lib);
}

/// One FMU step through the fmi crate against the same math called directly: the cost of the FMI
/// layer (C ABI, runtime checks, value tables) per call.
fn fmu_step_benches(c: &mut Criterion, dir: &Path, lib: &Scenario) {
    let h = lib.step;
    let mut g = c.benchmark_group("fmu-step");
    g.throughput(Throughput::Elements(1));
    g.measurement_time(Duration::from_secs(3));

    let (plant, ctrl) = {
        let plant = AttitudePlant::new(lib.plant_inertia, lib.initial, lib.plant_max_substep).unwrap();
        let (ctrl, _) = UsdeSmc::new(lib.controller.clone(), &lib.initial).unwrap();
        (plant, ctrl)
    };
    let cmd = command_at(&lib.command, 0.0);
    let out = ctrl.output(&plant.state, &cmd).unwrap();
    let d = lib.disturbance.at(0.0);

    // Controller: set 15 inputs, get 3 torques, doStep — what the master does each step.
    let mut fmi = ControllerViaFmi::new(dir, lib);
    g.bench_function("controller via FMI (set 15, get 3, doStep)", |b| {
        b.iter(|| black_box(fmi.step()))
    });
    g.bench_function("controller direct (output + advance)", |b| {
        let mut ctrl = ctrl.clone();
        b.iter(|| {
            let o = ctrl.output(black_box(&plant.state), black_box(&cmd)).unwrap();
            ctrl.advance(&o, h).unwrap();
            black_box(o.m)
        })
    });
    drop(fmi);

    // Plant: set M = -D and D (zero net torque, so the state stays put), get 6 outputs, doStep.
    let mut p = Slave::load(&dir.join("QuadrotorAttitude.fmu"), "plant").unwrap();
    p.enter_initialization(0.0, 1e9).unwrap();
    p.exit_initialization(0.0).unwrap();
    let torque_vrs: Vec<u32> = ["M_x", "M_y", "M_z", "D_x", "D_y", "D_z"]
        .iter()
        .map(|n| p.real_vr(n).unwrap())
        .collect();
    let state_vrs: Vec<u32> = ["phi", "theta", "psi", "p", "q", "r"]
        .iter()
        .map(|n| p.real_vr(n).unwrap())
        .collect();
    let torques = [-d.x, -d.y, -d.z, d.x, d.y, d.z];
    let mut y = [0.0; 6];
    let mut t = 0.0;
    g.bench_function("plant via FMI (get 6, set 6, doStep)", |b| {
        b.iter(|| {
            p.get_real(&state_vrs, &mut y, t).unwrap();
            p.set_real(&torque_vrs, black_box(&torques), t).unwrap();
            p.do_step(t, h).unwrap();
            t += h;
            black_box(y)
        })
    });
    g.bench_function("plant direct (1 ms RK4)", |b| {
        let mut pl = plant.clone();
        let s0 = plant.state;
        b.iter(|| {
            pl.state = s0;
            pl.step(h, black_box(&out.m), black_box(&d)).unwrap();
            black_box(pl.state.omega)
        })
    });
    g.finish();
}

/// One controller step via FMI as the master takes it: set the 15 inputs, get the 3 torques, doStep
/// (the inputs of t = 0 every time: the cost, not the trajectory, is measured).
struct ControllerViaFmi {
    slave: Slave,
    inputs: [f64; 15],
    t: f64,
    h: f64,
}

impl ControllerViaFmi {
    fn new(dir: &Path, lib: &Scenario) -> ControllerViaFmi {
        let plant = AttitudePlant::new(lib.plant_inertia, lib.initial, lib.plant_max_substep).unwrap();
        let cmd = command_at(&lib.command, 0.0);
        let mut slave = Slave::load(&dir.join("UsdeSmcController.fmu"), "controller").unwrap();
        slave.enter_initialization(0.0, 1e9).unwrap();
        slave.exit_initialization(0.0).unwrap();
        let (a, w) = (plant.state.attitude, plant.state.omega);
        let mut inputs = [0.0; 15];
        for (k, v) in [a, w, cmd.x_d, cmd.x_d_dot, cmd.x_d_ddot].iter().enumerate() {
            inputs[3 * k..3 * k + 3].copy_from_slice(v.as_slice());
        }
        ControllerViaFmi {
            slave,
            inputs,
            t: 0.0,
            h: lib.step,
        }
    }

    fn step(&mut self) -> [f64; 3] {
        const IN_VRS: [u32; 15] = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14];
        const OUT_VRS: [u32; 3] = [100, 101, 102];
        let mut m = [0.0; 3];
        self.slave.set_real(&IN_VRS, black_box(&self.inputs), self.t).unwrap();
        self.slave.get_real(&OUT_VRS, &mut m, self.t).unwrap();
        self.slave.do_step(self.t, self.h).unwrap();
        self.t += self.h;
        m
    }
}

/// The controller called directly as the FMU calls it (output + advance), `n` times.
fn controller_direct(lib: &Scenario, n: usize) -> f64 {
    let plant = AttitudePlant::new(lib.plant_inertia, lib.initial, lib.plant_max_substep).unwrap();
    let (mut ctrl, _) = UsdeSmc::new(lib.controller.clone(), &lib.initial).unwrap();
    let cmd = command_at(&lib.command, 0.0);
    let mut acc = 0.0;
    for _ in 0..n {
        let o = ctrl.output(black_box(&plant.state), black_box(&cmd)).unwrap();
        ctrl.advance(&o, lib.step).unwrap();
        acc += o.m.x;
    }
    acc
}

/// Wall time of `f` (its result is dropped after the clock stops).
fn time<T>(f: impl FnOnce() -> T) -> (f64, T) {
    let t0 = Instant::now();
    let r = black_box(f());
    (t0.elapsed().as_secs_f64(), r)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Interleaved medians: the ratio of the issue, measured in this run.
fn summary(dir: &Path, cosim: &Scenario, lib: &Scenario) {
    const ROUNDS: usize = 15;
    let n = lib.n_steps() as f64;
    let (mut bare, mut traced, mut fmu_run, mut fmu_whole, mut load) = (vec![], vec![], vec![], vec![], vec![]);
    for _ in 0..ROUNDS {
        bare.push(time(|| bare_loop(lib)).0);
        traced.push(time(|| closed_loop::run(lib).unwrap()).0);
        let (dt, m) = time(|| master(cosim, dir));
        load.push(dt);
        let (dt, kept) = time(|| run_master(m, cosim));
        fmu_run.push(dt);
        drop(kept);
        fmu_whole.push(time(|| run_master(master(cosim, dir), cosim).1).0);
    }
    let (bare, traced, fmu_run, fmu_whole, load) = (
        median(bare),
        median(traced),
        median(fmu_run),
        median(fmu_whole),
        median(load),
    );
    let ns = |s: f64| s / n * 1e9;
    println!();
    println!("== paper scenario, 60 s = {n} steps, medians of {ROUNDS} interleaved rounds ==");
    println!(
        "library bare loop (floor)          {:8.2} ms  {:6.1} ns/step",
        bare * 1e3,
        ns(bare)
    );
    println!(
        "library closed_loop::run (trace)   {:8.2} ms  {:6.1} ns/step",
        traced * 1e3,
        ns(traced)
    );
    println!(
        "FMU path, run incl. recording      {:8.2} ms  {:6.1} ns/step",
        fmu_run * 1e3,
        ns(fmu_run)
    );
    println!("FMU path, load (unzip+dlopen+set)  {:8.2} ms", load * 1e3);
    println!(
        "FMU path, whole (load+run+unload)  {:8.2} ms  = {:.0}x real time (target <= 60 ms)",
        fmu_whole * 1e3,
        60.0 / fmu_whole
    );
    println!(
        "ratio FMU run / library closed_loop::run = {:.3} (target <= 1.3)",
        fmu_run / traced
    );
    println!("ratio FMU run / library bare loop        = {:.3}", fmu_run / bare);
}

/// `CLOSED_LOOP_PROFILE=bare|library|fmu|controller-fmi|controller-direct` runs the 60 s scenario once without criterion, for
/// `valgrind --tool=callgrind` instruction counts (`summary`: only the interleaved summary) (FMU loading included; see docs/PERFORMANCE.md for
/// the `--toggle-collect` that isolates the stepping loop).
fn profile(what: &str) {
    let lib = Scenario::paper_simulation(GainUnits::Rad);
    match what {
        "bare" => {
            black_box(bare_loop(&lib));
        }
        "library" => {
            black_box(closed_loop::run(&lib).unwrap());
        }
        "fmu" => {
            let cosim = paper_scenario();
            let m = master(&cosim, &fmu_dir());
            black_box(run_master(m, &cosim).1);
        }
        // One controller step via FMI (set 15, get 3, doStep) and directly, 60 000 times each:
        // per step = inclusive cost of `ControllerViaFmi::step` / `controller_direct` ÷ 60 000.
        "controller-fmi" => {
            let mut fmi = ControllerViaFmi::new(&fmu_dir(), &lib);
            for _ in 0..lib.n_steps() {
                black_box(fmi.step());
            }
        }
        "controller-direct" => {
            black_box(controller_direct(&lib, lib.n_steps()));
        }
        // Bit-exactness guard for optimisations of src/model: a hash of every f64 of both library
        // traces (gain units rad and deg); it must not change when only the speed should.
        "checksum" => {
            let mut h: u64 = 0xcbf2_9ce4_8422_2325;
            for units in [GainUnits::Rad, GainUnits::Deg] {
                for s in closed_loop::run(&Scenario::paper_simulation(units)).unwrap().samples {
                    let c = s.control;
                    let vals = [s.t].into_iter().chain(s.state.attitude.iter().copied());
                    let vals = vals.chain(s.state.omega.iter().copied()).chain(s.d.iter().copied());
                    let vals = vals.chain(s.g.iter().copied()).chain(c.m.iter().copied());
                    let vals = vals.chain(c.tau.iter().copied()).chain(c.s.iter().copied());
                    let vals = vals.chain(c.e.iter().copied()).chain(c.g_hat.iter().copied());
                    for v in vals.chain(c.x2.iter().copied()) {
                        h = (h ^ v.to_bits()).wrapping_mul(0x0000_0100_0000_01b3);
                    }
                }
            }
            println!("library trace checksum {h:016x}");
        }
        // Only the interleaved summary (the issue's ratio), without the criterion groups.
        "summary" => {
            summary(&fmu_dir(), &paper_scenario(), &lib);
        }
        other => panic!("CLOSED_LOOP_PROFILE={other}: expected bare, library, fmu, controller-fmi, controller-direct, checksum or summary"),
    }
}

fn main() {
    if let Ok(what) = std::env::var("CLOSED_LOOP_PROFILE") {
        profile(&what);
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}

criterion_group!(benches, closed_loop_benches);
