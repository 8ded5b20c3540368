//! The seeded measurement noise of both closed-loop paths (the library loop and the co-simulation
//! master), so that a noisy run draws the same numbers on either.
//!
//! Generator, fixed here for good (a run's numbers depend on it, so it never changes with a crate's
//! version): **xorshift64\*** (Marsaglia's xorshift64 with shifts 12, 25, 27, then multiplied by
//! 0x2545F4914F6CDD1D; Vigna, "An experimental exploration of Marsaglia's xorshift generators,
//! scrambled", 2016), seeded as `seed · 0x9E3779B97F4A7C15 | 1` (never zero); a uniform variate
//! u = (x >> 11 + ½) / 2⁵³ in (0, 1); standard normal pairs by **Box–Muller**, z₀ = r·cos 2πu₂,
//! z₁ = r·sin 2πu₂ with r = √(−2 ln u₁), returned z₀ first.
//!
//! Order of the draws, the contract both paths follow: at each sample, one draw per measured channel
//! whose standard deviation is positive, in the order φ, θ, ψ, p, q, r.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::model::state::AttitudeState;

/// Seeded standard normal samples (xorshift64\* + Box–Muller, see the module doc). Serializable, so
/// that a model drawing from it (the WindDisturbance FMU's turbulence) carries it in its FMU state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Gaussian {
    state: u64,
    spare: Option<f64>,
}

impl Gaussian {
    /// A bound of |z| for every sample: u₁ ≥ ½/2⁵³, so r = √(−2 ln u₁) ≤ √(108 ln 2) = 8.652…
    pub const MAX_ABS_SAMPLE: f64 = 8.66;

    pub fn new(seed: u64) -> Self {
        Self {
            state: seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1,
            spare: None,
        }
    }

    /// Whether the generator can go on: xorshift never leaves a non-zero state, and never reaches
    /// zero from one (a restored state could be zero), and a held spare sample must be finite.
    pub fn is_valid(&self) -> bool {
        self.state != 0 && self.spare.is_none_or(f64::is_finite)
    }

    /// A uniform variate in (0, 1) (campaign sampling, [`crate::cosim`], draws these directly).
    pub fn uniform(&mut self) -> f64 {
        self.state ^= self.state >> 12;
        self.state ^= self.state << 25;
        self.state ^= self.state >> 27;
        let x = self.state.wrapping_mul(0x2545_F491_4F6C_DD1D);
        ((x >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// A standard normal variate.
    pub fn sample(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let (u1, u2) = (self.uniform(), self.uniform());
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (2.0 * std::f64::consts::PI * u2).sin_cos();
        self.spare = Some(r * s);
        r * c
    }

    /// `x` plus white noise of standard deviation `std`; draws nothing when `std` is not positive.
    pub fn add_to(&mut self, x: f64, std: f64) -> f64 {
        if std > 0.0 {
            x + std * self.sample()
        } else {
            x
        }
    }
}

/// Additive white Gaussian noise on the measurement the controller sees (the plant is unaffected).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MeasurementNoise {
    pub seed: u64,
    /// Standard deviation on each of φ, θ, ψ [rad], per sample.
    pub attitude_std: f64,
    /// Standard deviation on each of p, q, r [rad/s], per sample.
    pub rate_std: f64,
}

impl MeasurementNoise {
    /// The standard deviation of each measured channel, in the draw order φ, θ, ψ, p, q, r.
    pub fn channel_std(&self) -> [f64; 6] {
        let (a, r) = (self.attitude_std, self.rate_std);
        [a, a, a, r, r, r]
    }
}

/// A noisy sensor: the state plus [`MeasurementNoise`], drawn in the order of the module doc.
#[derive(Debug, Clone)]
pub struct NoisySensor {
    std: [f64; 6],
    gaussian: Gaussian,
}

impl NoisySensor {
    pub fn new(noise: &MeasurementNoise) -> Self {
        Self {
            std: noise.channel_std(),
            gaussian: Gaussian::new(noise.seed),
        }
    }

    /// What the controller measures of `state`.
    pub fn measure(&mut self, state: &AttitudeState) -> AttitudeState {
        let x = [state.attitude, state.omega];
        let [attitude, omega] =
            std::array::from_fn(|j| Vector3::from_fn(|i, _| self.gaussian.add_to(x[j][i], self.std[3 * j + i])));
        AttitudeState { attitude, omega }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_sample_exceeds_the_stated_bound() {
        let smallest_u = 0.5 / (1u64 << 53) as f64;
        let r_max = (-2.0 * smallest_u.ln()).sqrt();
        assert!(r_max <= Gaussian::MAX_ABS_SAMPLE && r_max > 8.65, "{r_max}");
        let mut g = Gaussian::new(11);
        assert!((0..100_000).all(|_| g.sample().abs() <= Gaussian::MAX_ABS_SAMPLE));
    }

    #[test]
    fn gaussian_samples_have_unit_variance_and_are_seeded() {
        let mut g = Gaussian::new(7);
        let x: Vec<f64> = (0..200_000).map(|_| g.sample()).collect();
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / x.len() as f64;
        assert!(mean.abs() < 0.01 && (var - 1.0).abs() < 0.01, "mean {mean}, var {var}");
        let mut again = Gaussian::new(7);
        assert_eq!(again.sample(), x[0]);
        assert_ne!(Gaussian::new(8).sample(), x[0]);
    }

    /// The generator is fixed: these are its first draws for seed 1, for ever.
    #[test]
    fn gaussian_sequence_is_version_stable() {
        let mut g = Gaussian::new(1);
        let first: Vec<f64> = (0..3).map(|_| g.sample()).collect();
        assert_eq!(first, FIRST_DRAWS_SEED_1);
    }

    const FIRST_DRAWS_SEED_1: [f64; 3] = [-1.1834038310489554, 2.1171653891931146, -0.9142438849714214];

    #[test]
    fn sensor_skips_channels_without_noise_and_keeps_the_order() {
        let noise = MeasurementNoise {
            seed: 3,
            attitude_std: 0.0,
            rate_std: 2.0,
        };
        let state = AttitudeState {
            attitude: Vector3::new(0.1, 0.2, 0.3),
            omega: Vector3::new(1.0, 2.0, 3.0),
        };
        let m = NoisySensor::new(&noise).measure(&state);
        assert_eq!(m.attitude, state.attitude);
        let mut g = Gaussian::new(3);
        for i in 0..3 {
            assert_eq!(m.omega[i], state.omega[i] + 2.0 * g.sample());
        }
    }
}
