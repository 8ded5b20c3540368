//! The library loop against a plain-C implementation of the same math (issue #16): the 60 s paper
//! scenario (60,000 steps of 1 ms, gains in rad), the Rust bare loop (command, control law,
//! disturbance, plant step, USDE update; nothing recorded) against `benches/c-reference/closed_loop.c`.
//!
//! `cargo bench --bench c_reference` first checks that the two compute the same numbers (every value
//! of every sample to 1e-12; tests/c_reference.rs does the same in `cargo test`), runs two short
//! criterion groups, then prints the wall ratio Rust/C from interleaved rounds and, when valgrind is
//! on the PATH, the callgrind instruction counts of both loops (this binary re-run under callgrind in
//! a profile mode, counting only inside the loop function).
//!
//! `C_REFERENCE_PROFILE=rust|c` runs one loop once (for callgrind by hand: add
//! `--toggle-collect='*common::bare_loop*'` or `--toggle-collect=qr_closed_loop`); `=summary` prints only
//! the check, the interleaved ratio and the counts.

use std::hint::black_box;
use std::process::Command;
use std::time::{Duration, Instant};

use c_reference::Units;
use criterion::{criterion_group, Criterion, Throughput};
use quadrotor_fmu::model::closed_loop::{self, Scenario};
use quadrotor_fmu::model::smc::GainUnits;

#[path = "common/bare_loop.rs"]
mod common;
use common::bare_loop;

fn c_bare_loop(n: usize) -> f64 {
    c_reference::bare(Units::Rad, n).unwrap()
}

/// The check the ratio rests on: both loops sum the same torque bit for bit, and every value of every
/// sample of the traced loops agrees to 1e-12. Returns (values compared, bit-identical, worst).
fn check(scn: &Scenario) -> (usize, usize, f64) {
    let n = scn.n_steps();
    assert_eq!(
        bare_loop(scn).to_bits(),
        c_bare_loop(n).to_bits(),
        "bare loops: Σ M_x differs"
    );
    let rust = closed_loop::run(scn).unwrap();
    let c = c_reference::trace(Units::Rad, n).unwrap();
    let (mut count, mut same, mut worst) = (0, 0, 0.0f64);
    for (r, c) in rust.samples.iter().zip(&c) {
        let (rc, cc) = (&r.control, &c.control);
        let pairs = [
            (&r.state.attitude, c.attitude),
            (&r.state.omega, c.omega),
            (&r.command.x_d, c.command.x_d),
            (&r.command.x_d_dot, c.command.x_d_dot),
            (&r.command.x_d_ddot, c.command.x_d_ddot),
            (&r.d, c.d),
            (&rc.m, cc.m),
            (&rc.tau, cc.tau),
            (&rc.s, cc.s),
            (&rc.e, cc.e),
            (&rc.g_hat, cc.g_hat),
            (&rc.x2, cc.x2),
        ];
        for (a, b) in pairs.iter().flat_map(|(a, b)| a.iter().zip(b.iter())) {
            let diff = (a - b).abs() / a.abs().max(1.0);
            assert!(diff <= 1e-12, "t = {} s: {a:e} (Rust) vs {b:e} (C)", r.t);
            worst = worst.max(diff);
            count += 1;
            same += usize::from(a.to_bits() == b.to_bits());
        }
    }
    (count, same, worst)
}

fn benches(c: &mut Criterion) {
    let scn = Scenario::paper_simulation(GainUnits::Rad);
    let n = scn.n_steps();
    let mut g = c.benchmark_group("c-reference-60s");
    g.throughput(Throughput::Elements(n as u64));
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(3));
    g.bench_function("Rust bare loop", |b| b.iter(|| black_box(bare_loop(black_box(&scn)))));
    g.bench_function("C bare loop", |b| b.iter(|| black_box(c_bare_loop(black_box(n)))));
    g.finish();
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Callgrind's instruction count inside `function` when this binary runs `C_REFERENCE_PROFILE=what`;
/// `None` without valgrind.
fn callgrind_ir(what: &str, function: &str) -> Option<u64> {
    let exe = std::env::current_exe().ok()?;
    let out = std::env::temp_dir().join(format!("c_reference.{what}.{}.callgrind", std::process::id()));
    let status = Command::new("valgrind")
        .arg("--tool=callgrind")
        .arg(format!("--callgrind-out-file={}", out.display()))
        .arg(format!("--toggle-collect={function}"))
        .arg(&exe)
        .env("C_REFERENCE_PROFILE", what)
        .output()
        .ok()?;
    if !status.status.success() {
        eprintln!("callgrind {what}: {}", String::from_utf8_lossy(&status.stderr));
        return None;
    }
    let text = std::fs::read_to_string(&out).ok()?;
    let _ = std::fs::remove_file(&out);
    text.lines()
        .find_map(|l| l.strip_prefix("totals: ").or_else(|| l.strip_prefix("summary: ")))
        .and_then(|x| x.trim().parse().ok())
}

fn summary() {
    const ROUNDS: usize = 15;
    let scn = Scenario::paper_simulation(GainUnits::Rad);
    let n = scn.n_steps();
    let (count, same, worst) = check(&scn);
    let (mut rust, mut c) = (vec![], vec![]);
    for _ in 0..ROUNDS {
        let t0 = Instant::now();
        black_box(bare_loop(black_box(&scn)));
        rust.push(t0.elapsed().as_secs_f64());
        let t0 = Instant::now();
        black_box(c_bare_loop(black_box(n)));
        c.push(t0.elapsed().as_secs_f64());
    }
    let (rust, c) = (median(rust), median(c));
    let per = |s: f64| s / n as f64 * 1e9;
    println!();
    println!("== paper scenario, 60 s = {n} steps, gains in rad ==");
    println!("check: {count} values of the traced loops agree to 1e-12 ({same} bit-identical, worst {worst:e}); Σ M_x of the bare loops bit-identical");
    println!("medians of {ROUNDS} interleaved rounds:");
    println!("Rust bare loop  {:8.2} ms  {:6.1} ns/step", rust * 1e3, per(rust));
    println!("C bare loop     {:8.2} ms  {:6.1} ns/step", c * 1e3, per(c));
    println!(
        "ratio Rust / C = {:.3} (issue #16: explain and fix above 1.15)",
        rust / c
    );
    match (
        callgrind_ir("rust", "*common::bare_loop*"),
        callgrind_ir("c", "qr_closed_loop"),
    ) {
        (Some(r), Some(cc)) => {
            println!(
                "callgrind Ir: Rust {r} ({:.0}/step), C {cc} ({:.0}/step), ratio {:.3}",
                r as f64 / n as f64,
                cc as f64 / n as f64,
                r as f64 / cc as f64
            );
        }
        _ => println!("callgrind Ir: not measured (valgrind not found or failed)"),
    }
}

fn profile(what: &str) {
    let scn = Scenario::paper_simulation(GainUnits::Rad);
    match what {
        "rust" => {
            black_box(bare_loop(black_box(&scn)));
        }
        "c" => {
            black_box(c_bare_loop(black_box(scn.n_steps())));
        }
        "summary" => summary(),
        other => panic!("C_REFERENCE_PROFILE={other}: expected rust, c or summary"),
    }
}

fn main() {
    if let Ok(what) = std::env::var("C_REFERENCE_PROFILE") {
        profile(&what);
        return;
    }
    c_reference_benches();
    summary();
    Criterion::default().configure_from_args().final_summary();
}

criterion_group!(c_reference_benches, benches);
