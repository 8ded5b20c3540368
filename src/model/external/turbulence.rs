//! Turbulent disturbance torque: per body axis a first-order Gauss–Markov process (the Dryden form of
//! a first-order turbulence spectrum),
//!
//! τ·ẋ = −x + σ·√(2τ)·w(t),   stationary: E[x] = 0, E[x²] = σ², E[x(t)·x(t + Δ)] = σ²·e^(−|Δ|/τ),
//!
//! discretised exactly for any step h: x(t + h) = a·x(t) + σ·√(1 − a²)·n, a = e^(−h/τ), n standard
//! normal. So the variance and the autocorrelation do not depend on the communication step, and a
//! master may change the step between calls. It starts from a stationary draw x(0) = σ·n₀.
//!
//! Draws come from the seeded [`Gaussian`] (version-stable), one per axis with σ > 0 in the order
//! x, y, z: at the start, then at every step. Same seed → the same torque sequence.
//!
//! Bound: |n| ≤ [`Gaussian::MAX_ABS_SAMPLE`] = R and a, √(1 − a²) ≤ 1, so each step adds at most σ·R
//! to |x|: after k steps |x| ≤ (k + 1)·σ·R. [`GaussMarkov::new`] accepts σ only if that bound is
//! finite for k = 2⁶⁴ steps (more than any run takes), σ ≤ about 1.1e288 N·m: the torque never
//! overflows, whatever the step sizes.

use serde::{Deserialize, Serialize};

use crate::model::noise::Gaussian;
use crate::model::params::{self, ParamError};

/// The Gauss–Markov torque of three axes with its generator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GaussMarkov {
    /// Stationary standard deviation σ per axis [N·m] (0: off).
    std: [f64; 3],
    /// Correlation time τ [s].
    tau: f64,
    /// The current torque x [N·m].
    x: [f64; 3],
    gaussian: Gaussian,
}

impl GaussMarkov {
    /// A process with standard deviations `std` ≥ 0 and correlation time `tau` > 0, started from a
    /// stationary draw of the generator seeded with `seed`.
    pub fn new(std: [f64; 3], tau: f64, seed: u64) -> Result<Self, ParamError> {
        for ((name, s), bound) in ["D_x", "D_y", "D_z"].iter().zip(std).zip(Self::bound(std)) {
            let name = format!("{name}_turbulence_std");
            params::non_negative(&name, s)?;
            if !bound.is_finite() {
                return Err(params::rejected(
                    &name,
                    s,
                    format!(
                        "the torque can reach std*{}*(2^64 + 1) (2^64 steps of at most std*{} each) = {} N.m, which overflows",
                        Gaussian::MAX_ABS_SAMPLE,
                        Gaussian::MAX_ABS_SAMPLE,
                        params::number(bound)
                    ),
                ));
            }
        }
        params::positive("turbulence_tau", tau)?;
        let mut gaussian = Gaussian::new(seed);
        let x = std.map(|s| if s > 0.0 { s * gaussian.sample() } else { 0.0 });
        Ok(Self { std, tau, x, gaussian })
    }

    /// Per axis the bound (2⁶⁴ + 1)·σ·R of |x| over 2⁶⁴ steps [N·m] (see the module documentation).
    pub fn bound(std: [f64; 3]) -> [f64; 3] {
        std.map(|s| s * Gaussian::MAX_ABS_SAMPLE * 18_446_744_073_709_551_617.0)
    }

    /// The torque now [N·m].
    pub fn torque(&self) -> [f64; 3] {
        self.x
    }

    /// Advances the process by `h` > 0 (exact discretisation).
    pub fn advance(&mut self, h: f64) {
        let a = (-h / self.tau).exp();
        // √(1 − a²) without cancellation for small h/τ: 1 − a² = −expm1(−2h/τ).
        let b = (-(-2.0 * h / self.tau).exp_m1()).sqrt();
        for i in 0..3 {
            if self.std[i] > 0.0 {
                self.x[i] = a * self.x[i] + self.std[i] * b * self.gaussian.sample();
            }
        }
    }

    /// Checks a process restored from outside (an FMU state) against the parameters it must have:
    /// the same σ and τ, a finite torque, a usable generator.
    pub fn check_restored(&self, std: [f64; 3], tau: f64) -> Result<(), String> {
        params::restored::same("turbulence standard deviations", &self.std, &std)?;
        params::restored::same("turbulence correlation time", &self.tau, &tau)?;
        params::restored::finite("turbulence torque", self.x.iter())?;
        if !self.gaussian.is_valid() {
            return Err("the turbulence generator's state is invalid (zero, or a non-finite spare)".into());
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Sample mean, standard deviation and lag-τ autocorrelation of axis 0 over `n` steps of `h`.
    fn statistics(h: f64, n: usize, seed: u64) -> (f64, f64, f64) {
        let (sigma, tau) = (0.3, 0.5);
        let mut g = GaussMarkov::new([sigma, 0.0, 0.0], tau, seed).unwrap();
        let xs: Vec<f64> = (0..n)
            .map(|_| {
                let x = g.torque()[0];
                g.advance(h);
                x
            })
            .collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        let lag = (tau / h).round() as usize;
        let cov = xs
            .windows(lag + 1)
            .map(|w| (w[0] - mean) * (w[lag] - mean))
            .sum::<f64>()
            / (n - lag) as f64;
        (mean, var.sqrt() / sigma, cov / var)
    }

    /// Over N samples of a process with correlation time τ, sampled every h, there are about
    /// N_eff = N·h/(2τ) independent values; the tolerances are 5 standard errors of each estimate.
    #[test]
    fn variance_and_autocorrelation_do_not_depend_on_the_step() {
        for (h, n) in [(1e-3, 2_000_000), (1e-2, 400_000)] {
            let n_eff = n as f64 * h / (2.0 * 0.5);
            let (mean, std_ratio, rho) = statistics(h, n, 7);
            assert!(mean.abs() < 5.0 * 0.3 / n_eff.sqrt(), "h = {h}: mean {mean}");
            assert!(
                (std_ratio - 1.0).abs() < 5.0 / (2.0 * n_eff).sqrt(),
                "h = {h}: std ratio {std_ratio}"
            );
            let e1 = (-1.0f64).exp();
            assert!(
                (rho - e1).abs() < 5.0 / n_eff.sqrt(),
                "h = {h}: rho(tau) = {rho}, expected {e1}"
            );
        }
    }

    #[test]
    fn same_seed_same_torques_and_parameters_are_validated() {
        let run = |seed| {
            let mut g = GaussMarkov::new([0.1, 0.0, 0.2], 0.3, seed).unwrap();
            (0..100)
                .map(|_| {
                    g.advance(1e-3);
                    g.torque()
                })
                .collect::<Vec<_>>()
        };
        assert_eq!(run(3), run(3));
        assert_ne!(run(3), run(4));
        assert!(run(3).iter().all(|x| x[1] == 0.0), "sigma = 0: off, no draws");
        let e = GaussMarkov::new([0.1, -1.0, 0.0], 0.3, 1).unwrap_err().to_string();
        assert_eq!(e, "'D_y_turbulence_std' = -1 rejected: must be >= 0");
        // The sigma: -inf at t = 0.6 s. The largest accepted one stays finite at its bound.
        let e = GaussMarkov::new([1e308, 0.0, 0.0], 0.5, 1).unwrap_err().to_string();
        assert!(
            e.starts_with("'D_x_turbulence_std' = 1e308 rejected: the torque can reach std*8.66*(2^64 + 1)"),
            "{e}"
        );
        assert!(e.ends_with("= inf N.m, which overflows"), "{e}");
        assert!(GaussMarkov::new([0.0, 0.0, 1e288], 0.5, 1).is_ok());
        assert!(GaussMarkov::new([0.0, 0.0, 2e288], 0.5, 1).is_err());
        assert!(GaussMarkov::new([0.1; 3], 0.0, 1).is_err());
        let g = GaussMarkov::new([0.1; 3], 0.3, 1).unwrap();
        assert!(g.check_restored([0.1; 3], 0.3).is_ok());
        assert!(g
            .check_restored([0.1; 3], 0.4)
            .unwrap_err()
            .contains("correlation time"));
    }
}
