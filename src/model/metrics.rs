//! The performance indices of Table 2, computed from a sampled run with uniform step h.
//!
//! - steady error: standard deviation of e_i [deg] over the whole run (how Table 2 reads) and over
//!   t ≥ 5 s (the actual steady state);
//! - convergence time: first sample at which |e_i| < 2° (Table 2, note a);
//! - IAU = ∫|M_i|dt (note b), IADU = ∫|M_i − mean(M_i)|dt (note c) — M is zero-order held, so the
//!   integrals are exact sums M_n·h;
//! - TV = Σ|M_i[n+1] − M_i[n]|, the total variation of the torque, as a chattering measure.

use serde::{Deserialize, Serialize};

/// Start of the "steady state" window for `std_ss` [s].
pub const STEADY_STATE_FROM: f64 = 5.0;
/// Convergence band of Table 2 [deg].
pub const CONVERGENCE_BAND_DEG: f64 = 2.0;

/// Table 2's indices for one axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AxisMetrics {
    /// std of e [deg] over the whole run.
    pub std_all: f64,
    /// std of e [deg] over t ≥ 5 s.
    pub std_ss: f64,
    /// First time |e| < 2° [s], if ever.
    pub conv_time: Option<f64>,
    /// ∫|M|dt [N·m·s].
    pub iau: f64,
    /// ∫|M − mean(M)|dt [N·m·s].
    pub iadu: f64,
    /// Σ|ΔM| [N·m].
    pub tv: f64,
}

/// Indices for one axis from sample times `t` [s], errors `e` [rad] and torques `m` [N·m], each held for `h`.
pub fn axis_metrics(t: &[f64], e: &[f64], m: &[f64], h: f64) -> AxisMetrics {
    assert!(
        t.len() == e.len() && e.len() == m.len(),
        "metric series must have equal lengths"
    );
    let e_deg: Vec<f64> = e.iter().map(|x| x.to_degrees()).collect();
    let steady: Vec<f64> = t
        .iter()
        .zip(&e_deg)
        .filter(|(t, _)| **t >= STEADY_STATE_FROM - 1e-12)
        .map(|(_, e)| *e)
        .collect();
    let conv_time = t
        .iter()
        .zip(&e_deg)
        .find(|(_, e)| e.abs() < CONVERGENCE_BAND_DEG)
        .map(|(t, _)| *t);
    let mean_m = mean(m);
    AxisMetrics {
        std_all: std_dev(&e_deg),
        std_ss: std_dev(&steady),
        conv_time,
        iau: m.iter().map(|x| x.abs()).sum::<f64>() * h,
        iadu: m.iter().map(|x| (x - mean_m).abs()).sum::<f64>() * h,
        tv: m.windows(2).map(|w| (w[1] - w[0]).abs()).sum(),
    }
}

fn mean(x: &[f64]) -> f64 {
    if x.is_empty() {
        f64::NAN
    } else {
        x.iter().sum::<f64>() / x.len() as f64
    }
}

/// Population standard deviation (NaN for an empty series).
pub fn std_dev(x: &[f64]) -> f64 {
    let m = mean(x);
    (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / x.len() as f64).sqrt()
}

/// The "Proposed Scheme" column of Table 2, per axis: (std, convergence time [s], IAU, IADU).
pub const PAPER_TABLE2_PROPOSED: [(f64, f64, f64, f64); 3] = [
    (0.2739, 0.278, 59.81, 15.20),
    (0.2857, 0.303, 60.41, 13.59),
    (0.3093, 0.337, 62.52, 10.00),
];

/// A plain-text table of our indices beside Table 2's "Proposed" column, one column per labelled run.
pub fn format_table2(runs: &[(&str, [AxisMetrics; 3])]) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    let _ = write!(out, "{:<30}{:>12}", "index (axis)", "paper");
    for (label, _) in runs {
        let _ = write!(out, "{label:>14}");
    }
    out.push('\n');
    type Row = (
        &'static str,
        fn(&AxisMetrics) -> f64,
        Option<fn(&(f64, f64, f64, f64)) -> f64>,
    );
    let rows: [Row; 6] = [
        ("steady std, whole run [deg]", |m| m.std_all, Some(|p| p.0)),
        ("steady std, t>=5 s [deg]", |m| m.std_ss, None),
        (
            "convergence time [s]",
            |m| m.conv_time.unwrap_or(f64::NAN),
            Some(|p| p.1),
        ),
        ("IAU [N.m.s]", |m| m.iau, Some(|p| p.2)),
        ("IADU [N.m.s]", |m| m.iadu, Some(|p| p.3)),
        ("TV [N.m]", |m| m.tv, None),
    ];
    for (name, ours, paper) in rows {
        for axis in 0..3 {
            let label = format!("{name} e{}", axis + 1);
            let p = paper
                .map(|f| format!("{:.4}", f(&PAPER_TABLE2_PROPOSED[axis])))
                .unwrap_or_else(|| "-".into());
            let _ = write!(out, "{label:<30}{p:>12}");
            for (_, m) in runs {
                let _ = write!(out, "{:>14.4}", ours(&m[axis]));
            }
            out.push('\n');
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metrics_of_known_signals() {
        let h = 0.01;
        let n = 1000; // 10 s
        let t: Vec<f64> = (0..n).map(|i| i as f64 * h).collect();
        // e = 5° decaying linearly to 0 at t = 1 s then 0; crosses 2° at t = 0.6 s.
        let e: Vec<f64> = t.iter().map(|t| (5.0 * (1.0 - t).max(0.0)).to_radians()).collect();
        // M alternates ±1 → IAU = 10, mean 0 → IADU = 10, TV = 2·(n − 1).
        let m: Vec<f64> = (0..n).map(|i| if i % 2 == 0 { 1.0 } else { -1.0 }).collect();
        let a = axis_metrics(&t, &e, &m, h);
        assert!((a.iau - 10.0).abs() < 1e-9);
        assert!((a.iadu - 10.0).abs() < 1e-9);
        assert!((a.tv - 2.0 * (n - 1) as f64).abs() < 1e-9);
        assert!((a.conv_time.unwrap() - 0.61).abs() < 1e-9, "{:?}", a.conv_time);
        assert_eq!(a.std_ss, 0.0);
        assert!(a.std_all > 0.5);
        // Constant M = 2 has IAU 2·10 and no deviation from its mean.
        let a = axis_metrics(&t, &e, &vec![2.0; n], h);
        assert!((a.iau - 20.0).abs() < 1e-9 && a.iadu < 1e-12 && a.tv == 0.0);
    }

    #[test]
    fn std_dev_of_a_sine_is_amplitude_over_sqrt2() {
        let x: Vec<f64> = (0..100_000)
            .map(|i| 3.0 * (i as f64 * 2.0 * std::f64::consts::PI / 1000.0).sin())
            .collect();
        assert!((std_dev(&x) - 3.0 / 2f64.sqrt()).abs() < 1e-9);
    }
}
