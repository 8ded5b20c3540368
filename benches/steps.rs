//! Per-step cost of the math alone: one controller step and one plant step (1 ms).
//!
//! `cargo bench --bench steps`. Targets (issue #5, 2-core machine): controller step ≤ 150 ns,
//! plant step (1 ms, one RK4 substep) ≤ 300 ns. Both are measured at a state taken from the middle of
//! the paper scenario (t = 10 s), so the trigonometry and the DHRL see realistic arguments.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, Criterion, Throughput};
use quadrotor_fmu::model::closed_loop::{self, Scenario};
use quadrotor_fmu::model::plant::AttitudePlant;
use quadrotor_fmu::model::reference::command_at;
use quadrotor_fmu::model::smc::{GainUnits, UsdeSmc};

/// The plant, controller and scenario after 10 s of the paper run.
fn mid_run() -> (Scenario, AttitudePlant, UsdeSmc) {
    let mut scn = Scenario::paper_simulation(GainUnits::Rad);
    let mut plant = AttitudePlant::new(scn.plant_inertia, scn.initial, scn.plant_max_substep).unwrap();
    let (mut ctrl, _) = UsdeSmc::new(scn.controller.clone(), &scn.initial).unwrap();
    for n in 0..10_000 {
        let t = n as f64 * scn.step;
        let out = ctrl.output(&plant.state, &command_at(&scn.command, t)).unwrap();
        plant.step(scn.step, &out.m, &scn.disturbance.at(t)).unwrap();
        ctrl.advance(&out, scn.step).unwrap();
    }
    scn.duration = 10.0;
    (scn, plant, ctrl)
}

fn steps(c: &mut Criterion) {
    let (scn, plant, ctrl) = mid_run();
    let t = scn.duration;
    let cmd = command_at(&scn.command, t);
    let d = scn.disturbance.at(t);
    let out = ctrl.output(&plant.state, &cmd).unwrap();

    let mut g = c.benchmark_group("step");
    g.throughput(Throughput::Elements(1));
    g.measurement_time(Duration::from_secs(3));
    // Controller step = evaluate M (eqs. 9, 18, 13, 20) + advance the USDE filters (eq. 5).
    g.bench_function("controller (output + advance)", |b| {
        let mut ctrl = ctrl.clone();
        b.iter(|| {
            let o = ctrl.output(black_box(&plant.state), black_box(&cmd)).unwrap();
            ctrl.advance(&o, black_box(1e-3)).unwrap();
            black_box(o.m)
        })
    });
    g.bench_function("controller output only", |b| {
        b.iter(|| black_box(ctrl.output(black_box(&plant.state), black_box(&cmd)).unwrap().m))
    });
    // Plant step: h = 1 ms with max substep 1 ms, i.e. one classical RK4 step of eq. (1). The state is
    // reset every iteration so the benchmark measures the same step each time.
    g.bench_function("plant (1 ms, RK4)", |b| {
        let mut p = plant.clone();
        let s0 = plant.state;
        b.iter(|| {
            p.state = s0;
            p.step(black_box(1e-3), black_box(&out.m), black_box(&d)).unwrap();
            black_box(p.state.omega)
        })
    });
    g.finish();

    // The library closed loop for reference at the per-step scale (the floor of benches/closed_loop.rs).
    let mut g = c.benchmark_group("step/closed-loop");
    let mut short = Scenario::paper_simulation(GainUnits::Rad);
    short.duration = 1.0;
    g.throughput(Throughput::Elements(short.n_steps() as u64));
    g.bench_function("closed_loop::run 1 s (1000 steps)", |b| {
        b.iter(|| black_box(closed_loop::run(black_box(&short)).unwrap().samples.len()))
    });
    g.finish();
}

/// `STEPS_PROFILE=controller|plant N` runs N steps without criterion, for
/// `valgrind --tool=callgrind` instruction counts per step (deterministic, unlike wall time).
fn profile(what: &str, n: usize) {
    let (scn, plant, ctrl) = mid_run();
    let cmd = command_at(&scn.command, scn.duration);
    let d = scn.disturbance.at(scn.duration);
    let out = ctrl.output(&plant.state, &cmd).unwrap();
    match what {
        "controller" => {
            let mut ctrl = ctrl;
            for _ in 0..n {
                let o = ctrl.output(black_box(&plant.state), black_box(&cmd)).unwrap();
                ctrl.advance(&o, black_box(1e-3)).unwrap();
                black_box(o.m);
            }
        }
        "plant" => {
            let mut p = plant.clone();
            for _ in 0..n {
                p.state = plant.state;
                p.step(black_box(1e-3), black_box(&out.m), black_box(&d)).unwrap();
                black_box(p.state.omega);
            }
        }
        other => panic!("STEPS_PROFILE={other}: expected controller or plant"),
    }
}

fn main() {
    if let Ok(what) = std::env::var("STEPS_PROFILE") {
        let n = std::env::var("STEPS_PROFILE_N").map_or(100_000, |v| v.parse().expect("STEPS_PROFILE_N"));
        profile(&what, n);
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}

criterion_group!(benches, steps);
