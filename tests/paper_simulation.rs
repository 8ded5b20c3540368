//! Section IV-A through the library closed loop, in both gain-unit conventions.
//! Run `cargo test --release --test paper_simulation -- --nocapture` to print the table.

use quadrotor_fmu::model::closed_loop::{run, Scenario};
use quadrotor_fmu::model::metrics::format_table2;
use quadrotor_fmu::model::smc::GainUnits;

#[test]
fn paper_simulation_reproduces_table2_proposed() {
    let mut runs = Vec::new();
    for (label, units) in [("ours (rad)", GainUnits::Rad), ("ours (deg)", GainUnits::Deg)] {
        let scn = Scenario::paper_simulation(units);
        let trace = run(&scn).expect("paper scenario runs");
        assert_eq!(trace.samples.len(), 60_000);
        assert!(trace.warnings.is_empty());
        let m = trace.metrics();
        for (i, a) in m.iter().enumerate() {
            let conv = a.conv_time.expect("converges");
            assert!(conv < 1.0, "{label} axis {}: convergence {conv} s", i + 1);
            assert!(a.std_ss < 0.7, "{label} axis {}: steady std {} deg", i + 1, a.std_ss);
            assert!(
                (a.iau / 60.0 - 1.0).abs() < 0.03,
                "{label} axis {}: IAU {}",
                i + 1,
                a.iau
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
    println!(
        "Section IV-A, 60 s at 1 ms, library closed loop\n{}",
        format_table2(&runs)
    );
}
