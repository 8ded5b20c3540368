//! Reaching laws ṡ = f(s) of Section III-B.
//!
//! The DHRL is implemented in its odd form. **Erratum:** eq. (13) as printed,
//! ṡ = −k1·tanh(a·s) − k2·|s|·cosh(b·s), has an even second term that pushes s away from zero when
//! s < 0 (the proof of Theorem 2 only treats s > 0, where |s| = s). The intended law, used here, is
//! ṡ = −k1·tanh(a·s) − k2·s·cosh(b·s), which is odd and makes s·ṡ < 0 for every s ≠ 0.

use serde::{Deserialize, Serialize};

use super::defaults;

/// One reaching law with its parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum ReachingLaw {
    /// Double hyperbolic reaching law, eq. (13) in odd form: −k1·tanh(a·s) − k2·s·cosh(b·s).
    Dhrl { a: f64, b: f64, k1: f64, k2: f64 },
    /// Exponential reaching law [30]: −κ·sign(s) / (δ0 + (1 − δ0)·e^(−α·|s|^p)).
    Erl {
        kappa: f64,
        delta0: f64,
        alpha: f64,
        p: f64,
    },
    /// Power reaching law [31]: −κ·|s|^γ·sign(s).
    Prl { kappa: f64, gamma: f64 },
    /// Linear law −κ·s.
    Linear { kappa: f64 },
}

impl ReachingLaw {
    /// Table 1's DHRL for roll and pitch (a = 3, b = 0.1, k1 = 2.5, k2 = 2).
    pub const TABLE1_ROLL_PITCH: ReachingLaw = ReachingLaw::table1(0);

    /// Table 1's DHRL of axis `i` (0 = roll, 1 = pitch, 2 = yaw), eq. (13).
    pub const fn table1(i: usize) -> ReachingLaw {
        ReachingLaw::Dhrl {
            a: defaults::A,
            b: defaults::B,
            k1: defaults::K1[i],
            k2: defaults::K2[i],
        }
    }
    /// Fig. 3's DHRL (a = 0.1, b = 0.05, k1 = k2 = 3).
    pub const FIG3: ReachingLaw = ReachingLaw::Dhrl {
        a: 0.1,
        b: 0.05,
        k1: 3.0,
        k2: 3.0,
    };
    /// Section III-B's ERL (κ = 3, δ0 = 0.5, α = 2, p = 2).
    pub const PAPER_ERL: ReachingLaw = ReachingLaw::Erl {
        kappa: 3.0,
        delta0: 0.5,
        alpha: 2.0,
        p: 2.0,
    };
    /// Section III-B's PRL (κ = 3, γ = 0.5).
    pub const PAPER_PRL: ReachingLaw = ReachingLaw::Prl { kappa: 3.0, gamma: 0.5 };

    /// The commanded rate ṡ for the current sliding variable s.
    pub fn s_dot(&self, s: f64) -> f64 {
        match *self {
            ReachingLaw::Dhrl { a, b, k1, k2 } => -k1 * (a * s).tanh() - k2 * s * (b * s).cosh(),
            ReachingLaw::Erl {
                kappa,
                delta0,
                alpha,
                p,
            } => -kappa * sign(s) / (delta0 + (1.0 - delta0) * (-alpha * s.abs().powf(p)).exp()),
            ReachingLaw::Prl { kappa, gamma } => -kappa * s.abs().powf(gamma) * sign(s),
            ReachingLaw::Linear { kappa } => -kappa * s,
        }
    }
}

/// sign(s) with sign(0) = 0, as in the switching laws of the paper.
pub fn sign(s: f64) -> f64 {
    if s > 0.0 {
        1.0
    } else if s < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Integrates ṡ = law(s) with forward Euler at step `ts` for `n` steps (the experiment of Fig. 4).
pub fn simulate(law: &ReachingLaw, s0: f64, ts: f64, n: usize) -> Vec<f64> {
    let mut s = s0;
    let mut out = Vec::with_capacity(n + 1);
    out.push(s);
    for _ in 0..n {
        s += ts * law.s_dot(s);
        out.push(s);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const TS: f64 = 1e-3;
    const N: usize = 5000;

    fn first_below(trace: &[f64], threshold: f64) -> Option<f64> {
        trace.iter().position(|s| s.abs() < threshold).map(|n| n as f64 * TS)
    }

    fn sign_changes(trace: &[f64]) -> usize {
        trace.windows(2).filter(|w| w[0] * w[1] < 0.0).count()
    }

    #[test]
    fn dhrl_is_odd_unlike_the_printed_equation() {
        let law = ReachingLaw::TABLE1_ROLL_PITCH;
        for &s in &[0.01, 0.5, 3.0, 10.0] {
            assert_eq!(law.s_dot(-s), -law.s_dot(s));
            assert!(law.s_dot(s) < 0.0 && law.s_dot(-s) > 0.0);
        }
        // The printed form −k1·tanh(a·s) − k2·|s|·cosh(b·s) at s = −10 would drive s further negative.
        let printed = -2.5 * (3.0_f64 * -10.0).tanh() - 2.0 * 10.0 * (0.1_f64 * -10.0).cosh();
        assert!(printed < 0.0);
    }

    /// Fig. 4 from s(0) = 10 at 1 ms: DHRL (Table 1 values) reaches |s| < 0.01 first and never changes sign,
    /// ERL and PRL chatter around zero with thousands of sign changes.
    #[test]
    fn fig4_dhrl_converges_first_without_chattering() {
        let dhrl = simulate(&ReachingLaw::TABLE1_ROLL_PITCH, 10.0, TS, N);
        let erl = simulate(&ReachingLaw::PAPER_ERL, 10.0, TS, N);
        let prl = simulate(&ReachingLaw::PAPER_PRL, 10.0, TS, N);
        let (t_d, t_e, t_p) = (
            first_below(&dhrl, 0.01).unwrap(),
            first_below(&erl, 0.01).unwrap(),
            first_below(&prl, 0.01).unwrap(),
        );
        assert!((t_d - 1.3).abs() < 0.1, "DHRL {t_d}");
        assert!((t_e - 1.8).abs() < 0.1, "ERL {t_e}");
        assert!((t_p - 2.0).abs() < 0.1, "PRL {t_p}");
        assert!(t_d < t_e && t_d < t_p);
        assert_eq!(sign_changes(&dhrl), 0);
        assert!(dhrl.iter().all(|s| *s > 0.0));
        assert!(sign_changes(&erl) > 1000, "ERL {}", sign_changes(&erl));
        assert!(sign_changes(&prl) > 1000, "PRL {}", sign_changes(&prl));
    }

    /// With Fig. 3's parameters (a = 0.1, b = 0.05, k1 = k2 = 3) the DHRL is *not* the fastest (≈ 2.1 s).
    #[test]
    fn fig3_parameters_are_slower_than_erl() {
        let dhrl = simulate(&ReachingLaw::FIG3, 10.0, TS, N);
        let erl = simulate(&ReachingLaw::PAPER_ERL, 10.0, TS, N);
        let t_d = first_below(&dhrl, 0.01).unwrap();
        assert!((t_d - 2.1).abs() < 0.15, "DHRL(Fig. 3) {t_d}");
        assert!(t_d > first_below(&erl, 0.01).unwrap());
        assert_eq!(sign_changes(&dhrl), 0);
    }

    #[test]
    fn linear_law_is_exponential() {
        let trace = simulate(&ReachingLaw::Linear { kappa: 2.0 }, 1.0, TS, 1000);
        let expected = (1.0 - 2.0 * TS).powi(1000);
        assert!((trace[1000] - expected).abs() < 1e-12);
    }
}
