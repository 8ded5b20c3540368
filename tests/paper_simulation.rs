//! Section IV-A through the library closed loop, in both gain-unit conventions, against Table 2's
//! "Proposed Scheme" column. Run `cargo test --release --test paper_simulation -- --nocapture` to
//! print the table.
//!
//! What reproduces: the control effort IAU (within 3.5 % of Table 2 on every axis) and convergence
//! of every axis without chattering. What does not, and is pinned here so that a change shows:
//! - convergence time: ours is 0.97–3.10× Table 2's 0.278/0.303/0.337 s (roll is the slowest; the
//!   paper leaves its initial rates and gain units unstated, `../shared/design.md`);
//! - steady std over the whole run: ours 1.20–3.11× Table 2's (the initial transient weighs in);
//! - IADU: 1.12–1.30× on roll and pitch, 3.84–3.86× on yaw, where Table 2's 10.00 is below the floor
//!   of any controller that tracks D₃ = 1 + cos(1.6 t).

use quadrotor_fmu::model::closed_loop::{run, Scenario};
use quadrotor_fmu::model::metrics::{format_table2, AxisMetrics, PAPER_TABLE2_PROPOSED};
use quadrotor_fmu::model::smc::GainUnits;

/// Our measured indices per axis: (steady std over the whole run [deg], convergence time [s], IAU
/// [N·m·s], IADU [N·m·s]), in the order of [`PAPER_TABLE2_PROPOSED`].
type Indices = [(f64, f64, f64, f64); 3];

const OURS_RAD: Indices = [
    (0.5361, 0.686, 60.1373, 19.4337),
    (0.3459, 0.398, 60.7787, 15.2855),
    (0.3701, 0.407, 60.6423, 38.3574),
];
const OURS_DEG: Indices = [
    (0.8524, 0.862, 60.1404, 19.8192),
    (0.4092, 0.373, 60.7765, 15.3045),
    (0.5082, 0.326, 60.6570, 38.6107),
];

/// Relative tolerance of the pinned values: the run is deterministic; this absorbs only the last
/// printed digit and a platform's libm.
const PINNED_REL: f64 = 2e-4;

fn indices(m: &[AxisMetrics; 3]) -> Indices {
    m.each_ref()
        .map(|a| (a.std_all, a.conv_time.expect("every axis converges"), a.iau, a.iadu))
}

fn assert_pinned(label: &str, ours: &Indices, pinned: &Indices) {
    let names = ["std", "convergence time", "IAU", "IADU"];
    for (axis, (o, p)) in ours.iter().zip(pinned).enumerate() {
        let (o, p) = ([o.0, o.1, o.2, o.3], [p.0, p.1, p.2, p.3]);
        for k in 0..4 {
            // Convergence times are sample times (1 ms): pinned to the sample.
            let tol = if k == 1 { 0.5e-3 } else { PINNED_REL * p[k].abs() };
            assert!(
                (o[k] - p[k]).abs() <= tol,
                "{label} e{}: {} {} moved from the pinned {}",
                axis + 1,
                names[k],
                o[k],
                p[k]
            );
        }
    }
}

#[test]
fn paper_simulation_matches_table2_iau_and_keeps_its_pinned_indices() {
    let mut runs = Vec::new();
    for (label, units, pinned) in [
        ("ours (rad)", GainUnits::Rad, OURS_RAD),
        ("ours (deg)", GainUnits::Deg, OURS_DEG),
    ] {
        let scn = Scenario::paper_simulation(units);
        let trace = run(&scn).expect("paper scenario runs");
        assert_eq!(trace.samples.len(), 60_000);
        assert!(trace.warnings.is_empty());
        let m = trace.metrics();
        let ours = indices(&m);
        assert_pinned(label, &ours, &pinned);
        for (axis, (o, paper)) in ours.iter().zip(&PAPER_TABLE2_PROPOSED).enumerate() {
            assert!(
                (o.2 / paper.2 - 1.0).abs() < 0.035,
                "{label} e{}: IAU {} against Table 2's {}",
                axis + 1,
                o.2,
                paper.2
            );
        }
        // The USDE tracks the true lumped disturbance once the initial transient is over.
        let worst_g = trace
            .samples
            .iter()
            .filter(|s| s.t > 1.0)
            .map(|s| (s.control.g_hat - s.g).abs().max())
            .fold(0.0, f64::max);
        let g_scale = trace.samples.iter().map(|s| s.g.abs().max()).fold(0.0, f64::max);
        assert!(
            worst_g < 0.1 * g_scale,
            "{label}: |G_hat - G| up to {worst_g} (|G| up to {g_scale})"
        );
        runs.push((label, m));
    }
    // The deviations the module comment lists, as ratios to Table 2 over both conventions.
    let ratio = |f: fn(&(f64, f64, f64, f64)) -> f64, axes: std::ops::Range<usize>| {
        let r: Vec<f64> = [OURS_RAD, OURS_DEG]
            .iter()
            .flat_map(|o| axes.clone().map(move |a| f(&o[a]) / f(&PAPER_TABLE2_PROPOSED[a])))
            .collect();
        (
            r.iter().copied().fold(f64::INFINITY, f64::min),
            r.iter().copied().fold(0.0, f64::max),
        )
    };
    // Rounded as the comment prints them.
    let within = |(lo, hi): (f64, f64), (a, b): (f64, f64)| (lo - a).abs() < 0.006 && (hi - b).abs() < 0.006;
    assert!(within(ratio(|x| x.1, 0..3), (0.97, 3.10)), "{:?}", ratio(|x| x.1, 0..3));
    assert!(within(ratio(|x| x.0, 0..3), (1.20, 3.11)), "{:?}", ratio(|x| x.0, 0..3));
    assert!(within(ratio(|x| x.3, 0..2), (1.12, 1.30)), "{:?}", ratio(|x| x.3, 0..2));
    assert!(within(ratio(|x| x.3, 2..3), (3.84, 3.86)), "{:?}", ratio(|x| x.3, 2..3));
    println!(
        "Section IV-A, 60 s at 1 ms, library closed loop\n{}",
        format_table2(&runs)
    );
}
