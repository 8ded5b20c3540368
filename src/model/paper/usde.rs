//! The unknown system dynamics estimator (USDE), eqs. (5) and (9).
//!
//! Filters (5): k·ẋ₂ᶠ + x₂ᶠ = x₂ and k·τ̇ᶠ + τᶠ = τ; estimate (9): Ĝ = (x₂ − x₂ᶠ)/k − τᶠ.
//! In the continuous domain this is exactly a first-order low-pass disturbance observer, Ĝ = G/(k·s + 1).
//!
//! # Sampled-data realisation
//! Both filters are discretised exactly for a zero-order-held input over a sample of length Ts:
//! x[n+1] = α·x[n] + (1 − α)·u[n] with α = e^(−Ts/k) (stable for every Ts, unlike Euler which needs
//! Ts < 2k). The measured x₂ is not piecewise constant, however: with the continuous gain 1/k of eq. (9)
//! the estimate of a constant G settles at G·(Ts/k)/(1 − α) ≈ G·(1 + Ts/(2k)), 1 % high at the paper's
//! Ts = 1 ms, k = 0.05. We therefore use the matched gain 1/k_d, k_d = Ts/(1 − α) (→ k as Ts → 0):
//! Ĝ[n] = (x₂[n] − x₂ᶠ[n])/k_d − τᶠ[n]. Then the estimate obeys Ĝ[n+1] = α·Ĝ[n] + (1 − α)·Ḡ[n], where
//! Ḡ[n] is the mean of G over sample n: the exact discrete twin of G/(k·s + 1), whose response to a
//! constant G is G·(1 − e^(−t/k)) at every sample and which is blind to the control τ (held constant
//! over the sample) — the property eq. (9) is built on.
//!
//! Initialisation (design): x₂ᶠ(0) = x₂(0) and τᶠ(0) = 0, so Ĝ(0) = 0 instead of the spike x₂(0)/k
//! that the paper's x₂ᶠ(0) = 0 would give.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::params::{self, ParamError};

/// The USDE filter states of eq. (5) for the three axes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Usde {
    /// Filter time constant k [s] of eq. (5).
    k: f64,
    /// Filtered Euler rates x₂ᶠ [rad/s].
    pub x2f: Vector3<f64>,
    /// Filtered control input τᶠ [rad/s²].
    pub tau_f: Vector3<f64>,
    /// Discrete-equivalent filter constant k_d = Ts/(1 − e^(−Ts/k)) of the last update (k before any).
    k_d: f64,
    /// α and 1 − α of the last Ts (a fixed-step run computes `exp` and `exp_m1` once, not per sample).
    #[serde(skip)]
    discretisation: Discretisation,
}

/// Memo of (Ts, α = e^(−Ts/k), 1 − α). Not part of the filter's value: it never affects equality or
/// the serialized state, and is recomputed whenever Ts differs (NaN before the first update).
#[derive(Debug, Clone, Copy)]
struct Discretisation {
    ts: f64,
    alpha: f64,
    one_minus_alpha: f64,
}

impl Default for Discretisation {
    fn default() -> Self {
        Self {
            ts: f64::NAN,
            alpha: f64::NAN,
            one_minus_alpha: f64::NAN,
        }
    }
}

impl PartialEq for Discretisation {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl Usde {
    /// A USDE with filter constant `k` > 0, initialised at the measured Euler rates `x2_0`.
    pub fn new(k: f64, x2_0: Vector3<f64>) -> Result<Self, ParamError> {
        params::positive("k", k)?;
        Ok(Self {
            k,
            x2f: x2_0,
            tau_f: Vector3::zeros(),
            k_d: k,
            discretisation: Discretisation::default(),
        })
    }

    /// Filter time constant k [s].
    pub fn k(&self) -> f64 {
        self.k
    }

    /// Changes the filter constant k mid-run (a tuning), keeping the filter states. The next
    /// [`Usde::update`] discretises with the new k (the memoised e^(−Ts/k) is dropped); until then the
    /// estimate keeps the k_d of the last update, which belongs to the filter states it divides.
    pub fn set_k(&mut self, k: f64) -> Result<(), ParamError> {
        params::positive("k", k)?;
        if k != self.k {
            self.k = k;
            self.discretisation = Discretisation::default();
        }
        Ok(())
    }

    /// Re-initialises the filters at `x2_0` (x₂ᶠ = x₂(0), τᶠ = 0).
    pub fn reset(&mut self, x2_0: Vector3<f64>) {
        self.x2f = x2_0;
        self.tau_f = Vector3::zeros();
        self.k_d = self.k;
    }

    /// Checks a USDE restored from outside against `expected` (same k): finite filter states and a
    /// positive, finite discrete filter constant k_d.
    pub fn check_restored(&self, expected: &Self) -> Result<(), String> {
        params::restored::same("USDE filter constant k", &self.k, &expected.k)?;
        params::restored::finite("USDE filter state x2f", self.x2f.iter())?;
        params::restored::finite("USDE filter state tau_f", self.tau_f.iter())?;
        if self.k_d.is_finite() && self.k_d > 0.0 {
            Ok(())
        } else {
            Err(format!(
                "USDE discrete filter constant k_d = {} must be finite and > 0",
                self.k_d
            ))
        }
    }

    /// The estimate Ĝ of eq. (9) from the current filter states and the current x₂ = Θ̇.
    pub fn estimate(&self, x2: &Vector3<f64>) -> Vector3<f64> {
        (x2 - self.x2f) / self.k_d - self.tau_f
    }

    /// Advances both filters of eq. (5) over one sample of length `ts`, with x₂ and τ held.
    pub fn update(&mut self, x2: &Vector3<f64>, tau: &Vector3<f64>, ts: f64) -> Result<(), ParamError> {
        if !(ts.is_finite() && ts > 0.0) {
            return Err(ParamError::InvalidSampleTime { ts });
        }
        if self.discretisation.ts != ts {
            self.discretisation = Discretisation {
                ts,
                alpha: (-ts / self.k).exp(),
                one_minus_alpha: -(-ts / self.k).exp_m1(),
            };
        }
        let Discretisation {
            alpha, one_minus_alpha, ..
        } = self.discretisation;
        self.x2f = self.x2f * alpha + x2 * one_minus_alpha;
        self.tau_f = self.tau_f * alpha + tau * one_minus_alpha;
        self.k_d = ts / one_minus_alpha;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const K: f64 = 0.05;
    const TS: f64 = 1e-3;

    /// Open loop, τ = 0, constant G: x₂ = G·t, and Ĝ must follow G·(1 − e^(−t/k)) within 1 % of G.
    #[test]
    fn constant_disturbance_follows_first_order_response() {
        let g = Vector3::new(1.0, -2.0, 0.5);
        let mut usde = Usde::new(K, Vector3::zeros()).unwrap();
        let mut worst: f64 = 0.0;
        for n in 0..2000 {
            let t = n as f64 * TS;
            let x2 = g * t;
            let est = usde.estimate(&x2);
            let expected = g * (1.0 - (-t / K).exp());
            worst = worst.max(((est - expected).component_div(&g)).abs().max());
            usde.update(&x2, &Vector3::zeros(), TS).unwrap();
        }
        assert!(worst < 0.01, "worst error {worst} of G");
        // The matched gain makes it exact to rounding, much better than the 1 % required.
        assert!(worst < 1e-9, "worst error {worst} of G");
    }

    /// The continuous gain 1/k of eq. (9) would be ~1 % high at steady state: this is why k_d is used.
    #[test]
    fn continuous_gain_would_bias_the_estimate() {
        let alpha = (-TS / K).exp();
        let bias = (TS / K) / (1.0 - alpha) - 1.0;
        assert!(bias > 0.01 && bias < 0.0101, "{bias}");
    }

    /// Sinusoidal G = A·sin(ωt), τ = 0: amplitude within 2 % and phase within 0.01 rad of G/(k·s + 1).
    #[test]
    fn sinusoidal_disturbance_matches_low_pass_amplitude_and_phase() {
        for &omega in &[1.0, 2.0, 5.0, 20.0] {
            let a = 1.5;
            let mut usde = Usde::new(K, Vector3::new(-a / omega, 0.0, 0.0)).unwrap();
            // Settle for 1 s (20·k), then project on sin/cos over exactly 10 periods.
            let settle = (1.0 / TS) as usize;
            let window = (10.0 * 2.0 * std::f64::consts::PI / omega / TS).round() as usize;
            let (mut sc, mut ss, mut count) = (0.0, 0.0, 0.0);
            for n in 0..settle + window {
                let t = n as f64 * TS;
                let x2 = Vector3::new(-a / omega * (omega * t).cos(), 0.0, 0.0);
                let est = usde.estimate(&x2).x;
                if n >= settle {
                    sc += est * (omega * t).sin();
                    ss += est * (omega * t).cos();
                    count += 1.0;
                }
                usde.update(&x2, &Vector3::zeros(), TS).unwrap();
            }
            let (in_phase, quad) = (2.0 * sc / count, 2.0 * ss / count);
            let amp = in_phase.hypot(quad);
            let phase = quad.atan2(in_phase);
            let amp_expected = a / (1.0 + (omega * K).powi(2)).sqrt();
            let phase_expected = -(omega * K).atan();
            assert!(
                (amp / amp_expected - 1.0).abs() < 0.02,
                "ω={omega}: amp {amp} vs {amp_expected}"
            );
            assert!(
                (phase - phase_expected).abs() < 0.01,
                "ω={omega}: phase {phase} vs {phase_expected}"
            );
        }
    }

    /// Ĝ must not react to the control: with G = 0, a ZOH τ moves x₂ but Ĝ stays 0.
    #[test]
    fn estimate_is_blind_to_the_control_input() {
        let mut usde = Usde::new(K, Vector3::zeros()).unwrap();
        let mut x2 = Vector3::zeros();
        for n in 0..3000 {
            let tau = Vector3::new((n as f64 * 0.01).sin(), 2.0, -(n as f64 * 0.003).cos());
            assert!(usde.estimate(&x2).norm() < 1e-9, "n={n}: {}", usde.estimate(&x2));
            usde.update(&x2, &tau, TS).unwrap();
            x2 += tau * TS;
        }
    }

    /// A new k (a tuning between samples) keeps the filter states and the k_d that belongs to them
    /// for the next estimate, and the next update discretises eq. (5) with e^(-Ts/k_new), not with
    /// the memo of the old k.
    #[test]
    fn a_new_filter_constant_acts_from_the_next_update() {
        let (x2, tau) = (Vector3::new(0.3, -0.2, 0.1), Vector3::new(1.0, 2.0, -1.0));
        let mut usde = Usde::new(K, Vector3::zeros()).unwrap();
        for _ in 0..10 {
            usde.update(&x2, &tau, TS).unwrap();
        }
        let before = usde.clone();
        usde.set_k(0.02).unwrap();
        assert_eq!((usde.x2f, usde.tau_f), (before.x2f, before.tau_f));
        assert_eq!(usde.estimate(&x2), before.estimate(&x2));
        usde.update(&x2, &tau, TS).unwrap();
        let alpha = (-TS / 0.02f64).exp();
        let expected = before.x2f * alpha + x2 * (1.0 - alpha);
        assert!((usde.x2f - expected).norm() < 1e-15, "{} vs {expected}", usde.x2f);
        assert!((usde.k_d - TS / (1.0 - alpha)).abs() < 1e-12);
        assert!(usde.set_k(0.0).is_err() && usde.k() == 0.02);
    }

    #[test]
    fn initialisation_and_validation() {
        let x2_0 = Vector3::new(0.3, -0.2, 0.1);
        let usde = Usde::new(K, x2_0).unwrap();
        assert_eq!(usde.estimate(&x2_0), Vector3::zeros());
        assert!(matches!(Usde::new(0.0, x2_0), Err(ParamError::NotPositive { .. })));
        assert!(matches!(Usde::new(-1.0, x2_0), Err(ParamError::NotPositive { .. })));
        let mut usde = usde;
        assert!(matches!(
            usde.update(&x2_0, &x2_0, 0.0),
            Err(ParamError::InvalidSampleTime { .. })
        ));
    }
}
