//! The plain-C reference of the library loop (benches/c-reference, issue #16) computes the same numbers
//! as `closed_loop::run`: every state, command, disturbance and controller output of every one of the
//! 60,000 samples of Section IV-A agrees to 1e-12, in both gain-unit conventions. Without this the
//! Rust/C speed ratio of benches/c_reference.rs would compare two different computations.

use c_reference::{Sample, Units};
use quadrotor_fmu::model::closed_loop::{self, Scenario};
use quadrotor_fmu::model::smc::GainUnits;

/// Allowed difference: 1e-12 absolute, or relative for values above 1.
const TOL: f64 = 1e-12;

/// Every f64 of one sample of the Rust trace, in the order of [`c_values`].
fn rust_values(s: &closed_loop::Sample) -> Vec<(&'static str, f64)> {
    let c = &s.control;
    let mut v = vec![("t", s.t)];
    let groups: [(&'static str, &nalgebra::Vector3<f64>); 13] = [
        ("attitude", &s.state.attitude),
        ("omega", &s.state.omega),
        ("x_d", &s.command.x_d),
        ("x_d_dot", &s.command.x_d_dot),
        ("x_d_ddot", &s.command.x_d_ddot),
        ("D", &s.d),
        ("M", &c.m),
        ("tau", &c.tau),
        ("s", &c.s),
        ("e", &c.e),
        ("G_hat", &c.g_hat),
        ("x2", &c.x2),
        ("measured attitude", &s.measured.attitude),
    ];
    for (name, x) in groups {
        v.extend(x.iter().map(|x| (name, *x)));
    }
    v
}

fn c_values(s: &Sample) -> Vec<f64> {
    let (c, k) = (&s.control, &s.command);
    let groups = [
        s.attitude, s.omega, k.x_d, k.x_d_dot, k.x_d_ddot, s.d, c.m, c.tau, c.s, c.e, c.g_hat, c.x2, s.attitude,
    ];
    std::iter::once(s.t).chain(groups.into_iter().flatten()).collect()
}

/// (largest scaled difference, number of values compared, number bit-identical).
fn compare(units: GainUnits, c_units: Units) -> (f64, usize, usize) {
    let rust = closed_loop::run(&Scenario::paper_simulation(units)).unwrap();
    let c = c_reference::trace(c_units, rust.samples.len()).unwrap();
    assert_eq!(c.len(), 60_000);
    let (mut worst, mut n, mut same) = (0.0f64, 0, 0);
    for (k, (r, c)) in rust.samples.iter().zip(&c).enumerate() {
        for ((name, a), b) in rust_values(r).into_iter().zip(c_values(c)) {
            let diff = (a - b).abs() / a.abs().max(1.0);
            assert!(
                diff <= TOL,
                "{units:?}, sample {k} (t = {} s): {name} is {a:e} in Rust, {b:e} in C",
                r.t
            );
            worst = worst.max(diff);
            n += 1;
            same += usize::from(a.to_bits() == b.to_bits());
        }
    }
    (worst, n, same)
}

/// Checks one gain-unit convention (two tests, so that they run in parallel).
fn check(units: GainUnits, c_units: Units) {
    let (worst, n, same) = compare(units, c_units);
    assert_eq!(n, 60_000 * 40);
    println!("{units:?}: {n} values, {same} bit-identical, largest scaled difference {worst:e}");
    // More than the 1e-12 asked: with the same libm and no FMA most values agree bit for bit (measured: all).
    assert!(same > n / 2, "{same} of {n} bit-identical");
}

#[test]
fn the_c_reference_computes_the_library_loop_with_gains_in_rad() {
    check(GainUnits::Rad, Units::Rad);
}

#[test]
fn the_c_reference_computes_the_library_loop_with_gains_in_deg() {
    check(GainUnits::Deg, Units::Deg);
}

#[test]
fn the_bare_c_loop_sums_the_same_torque_as_the_traced_one() {
    let traced: f64 = c_reference::trace(Units::Rad, 5_000)
        .unwrap()
        .iter()
        .map(|s| s.control.m[0])
        .sum();
    let bare = c_reference::bare(Units::Rad, 5_000).unwrap();
    assert_eq!(bare.to_bits(), traced.to_bits());
    assert!(bare.abs() > 1.0, "M_x summed over 5 s is {bare}");
}
