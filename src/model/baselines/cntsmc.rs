//! Baseline of Section IV-B: a continuous nonsingular terminal sliding mode controller (CNTSMC).
//!
//! The paper's reference [25] is not available, so this is the standard form. Per axis:
//! - nonsingular terminal surface s = e + β⁻¹·sig^γ(ė), γ = p/q ∈ (1, 2), sig^γ(x) = |x|^γ·sign(x);
//! - control τ = ẍᵈ − Ĝ − (β/γ)·sig^(2−γ)(ė) − k_s·s − k_t·sig^ρ(s), ρ ∈ (0, 1): the equivalent control
//!   plus a continuous power reaching law, so that ṡ = (γ/β)·|ė|^(γ−1)·(G − Ĝ − k_s·s − k_t·sig^ρ(s));
//! - Ĝ from one of two observers of ẋ₂ = G + τ, both on the estimate z of x₂ (explicit Euler at h):
//!   - first-order sliding-mode observer: ż = τ + v, v = L·sign(x₂ − z), and the switching injection v
//!     itself is Ĝ (its equivalent value is G) — the source of the "severe fluctuations" of Figs. 8–9;
//!   - super-twisting observer: ż = τ + λ₁·|x₂ − z|^½·sign(x₂ − z) + w, ẇ = λ₂·sign(x₂ − z), Ĝ = w
//!     (continuous).
//!
//! M = I*·W⁻¹·τ as for the paper's scheme.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::model::params::{self, ParamError};
use crate::model::plant::AttitudeState;
use crate::model::reaching_law::sign;
use crate::model::smc::{tracking, Command, ControlError, ControlOutput, Tracking};
use crate::model::{kinematics, DEG_PER_RAD};

/// sig^γ(x) = |x|^γ·sign(x).
pub fn sig(x: f64, gamma: f64) -> f64 {
    x.abs().powf(gamma) * sign(x)
}

/// The disturbance observer of the CNTSMC.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Observer {
    /// First-order sliding-mode observer with switching gain L [rad/s²].
    SlidingMode { l: f64 },
    /// Super-twisting observer with gains λ₁ [rad^½/s^(3/2)], λ₂ [rad/s³].
    SuperTwisting { lambda1: f64, lambda2: f64 },
}

impl Observer {
    /// L = 12 rad/s², above the largest |G| ≈ 8 rad/s² of the paper scenario.
    pub fn sliding_mode() -> Self {
        Observer::SlidingMode { l: 12.0 }
    }

    /// λ₁ = 1.5·√Λ, λ₂ = 1.1·Λ with Λ = 40 rad/s³ ≥ |Ġ| (the usual super-twisting tuning rule).
    pub fn super_twisting() -> Self {
        let big_l: f64 = 40.0;
        Observer::SuperTwisting {
            lambda1: 1.5 * big_l.sqrt(),
            lambda2: 1.1 * big_l,
        }
    }
}

/// CNTSMC gains (same for the three axes) and the nominal inertia.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CntsmcParams {
    /// β of the surface [s^(γ−1)·…]; larger β weighs ė more.
    pub beta: f64,
    /// γ = p/q ∈ (1, 2).
    pub gamma: f64,
    /// Linear reaching gain k_s [1/s].
    pub k_s: f64,
    /// Power reaching gain k_t and exponent ρ ∈ (0, 1), acting on s in deg (as a sign-like term).
    pub k_t: f64,
    pub rho: f64,
    pub observer: Observer,
    pub inertia_nominal: Matrix3<f64>,
}

impl CntsmcParams {
    /// Gains tuned so that the paper scenario enters ±2° about as fast as with the paper's scheme
    /// (mean over the axes ≈ 0.5 s): β = 2, γ = 5/3, k_s = 10, k_t = 1, ρ = 0.5.
    pub fn tuned(inertia_nominal: Matrix3<f64>, observer: Observer) -> Self {
        Self {
            beta: 2.0,
            gamma: 5.0 / 3.0,
            k_s: 10.0,
            k_t: 1.0,
            rho: 0.5,
            observer,
            inertia_nominal,
        }
    }

    pub fn validate(&self) -> Result<(), ParamError> {
        params::positive("beta", self.beta)?;
        params::finite("gamma", self.gamma)?;
        if !(self.gamma > 1.0 && self.gamma < 2.0) {
            return Err(ParamError::NotPositive {
                name: "gamma - 1 (need 1 < p/q < 2)".into(),
                value: self.gamma - 1.0,
            });
        }
        params::non_negative("k_s", self.k_s)?;
        params::non_negative("k_t", self.k_t)?;
        params::positive("rho", self.rho)?;
        params::inertia("I_nom", &self.inertia_nominal)?;
        match self.observer {
            Observer::SlidingMode { l } => {
                params::non_negative("L", l)?;
            }
            Observer::SuperTwisting { lambda1, lambda2 } => {
                params::non_negative("lambda1", lambda1)?;
                params::non_negative("lambda2", lambda2)?;
            }
        }
        Ok(())
    }
}

/// The CNTSMC with its observer states.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Cntsmc {
    params: CntsmcParams,
    /// Observer estimate z of x₂ [rad/s].
    z: Vector3<f64>,
    /// Super-twisting integral state w [rad/s²] (unused by the sliding-mode observer).
    w: Vector3<f64>,
}

impl Cntsmc {
    pub fn new(params: CntsmcParams, initial: &AttitudeState) -> Result<Self, ParamError> {
        params.validate()?;
        let mut c = Self {
            params,
            z: Vector3::zeros(),
            w: Vector3::zeros(),
        };
        c.reset(initial);
        Ok(c)
    }

    /// Checks a controller restored from outside against `expected`, the one its parameters build.
    pub fn check_restored(&self, expected: &Self) -> Result<(), String> {
        params::restored::same("CNTSMC parameters", &self.params, &expected.params)?;
        params::restored::finite("observer estimate z", self.z.iter())?;
        params::restored::finite("super-twisting state w", self.w.iter())
    }

    pub fn reset(&mut self, meas: &AttitudeState) {
        self.z = kinematics::initial_euler_rates(meas);
        self.w = Vector3::zeros();
    }

    /// The observer's estimate of G and its injection, from the current x₂.
    fn estimate(&self, x2: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let err = x2 - self.z;
        match self.params.observer {
            Observer::SlidingMode { l } => {
                let v = err.map(|x| l * sign(x));
                (v, v)
            }
            Observer::SuperTwisting { lambda1, .. } => (self.w, err.map(|x| lambda1 * sig(x, 0.5)) + self.w),
        }
    }

    pub fn output(&self, meas: &AttitudeState, cmd: &Command) -> Result<ControlOutput, ControlError> {
        let Tracking { x2, e, e_dot } = tracking(meas, cmd)?;
        let p = &self.params;
        let (g_hat, _) = self.estimate(&x2);
        let mut s = Vector3::zeros();
        let mut tau = Vector3::zeros();
        for i in 0..3 {
            s[i] = e[i] + sig(e_dot[i], p.gamma) / p.beta;
            // The power term acts on s in degrees, where ρ < 1 gives a boundary-layer-free, sign-like push.
            let s_deg = s[i] * DEG_PER_RAD;
            tau[i] = cmd.x_d_ddot[i]
                - g_hat[i]
                - p.beta / p.gamma * sig(e_dot[i], 2.0 - p.gamma)
                - p.k_s * s[i]
                - p.k_t * sig(s_deg, p.rho) / DEG_PER_RAD;
        }
        let m = p.inertia_nominal * kinematics::w_inv(meas.attitude.x, meas.attitude.y) * tau;
        Ok(ControlOutput {
            m,
            tau,
            s,
            e,
            g_hat,
            x2,
        })
    }

    /// One explicit-Euler step of the observer with this sample's x₂ and τ.
    pub fn advance(&mut self, out: &ControlOutput, h: f64) -> Result<(), ParamError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(ParamError::InvalidSampleTime { ts: h });
        }
        let err = out.x2 - self.z;
        let (_, injection) = self.estimate(&out.x2);
        self.z += (out.tau + injection) * h;
        if let Observer::SuperTwisting { lambda2, .. } = self.params.observer {
            self.w += err.map(|x| lambda2 * sign(x)) * h;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sig_is_odd_and_a_power() {
        assert_eq!(sig(0.0, 1.5), 0.0);
        assert!((sig(4.0, 0.5) - 2.0).abs() < 1e-15);
        assert!((sig(-4.0, 0.5) + 2.0).abs() < 1e-15);
        assert!((sig(-2.0, 5.0 / 3.0) + 2f64.powf(5.0 / 3.0)).abs() < 1e-15);
    }

    fn meas() -> AttitudeState {
        AttitudeState {
            attitude: Vector3::new(0.05, -0.02, 0.6),
            omega: Vector3::new(0.1, -0.2, 0.05),
        }
    }

    fn cmd() -> Command {
        Command {
            x_d: Vector3::new(0.0, 0.1, 0.7),
            x_d_dot: Vector3::new(0.05, 0.0, 0.0),
            x_d_ddot: Vector3::zeros(),
        }
    }

    /// τ matches the surface and law written out by hand (Ĝ = 0 right after reset).
    #[test]
    fn law_matches_its_equations() {
        let nominal = Matrix3::from_diagonal(&Vector3::new(0.23, 0.21, 0.39));
        let c = Cntsmc::new(CntsmcParams::tuned(nominal, Observer::super_twisting()), &meas()).unwrap();
        let out = c.output(&meas(), &cmd()).unwrap();
        assert_eq!(out.g_hat, Vector3::zeros());
        let x2 = kinematics::euler_rates(&meas().attitude, &meas().omega);
        for i in 0..3 {
            let e = meas().attitude[i] - cmd().x_d[i];
            let ed = x2[i] - cmd().x_d_dot[i];
            let g = 5.0 / 3.0;
            let s = e + ed.abs().powf(g) * ed.signum() / 2.0;
            let sd = s.to_degrees();
            let tau = -2.0 / g * ed.abs().powf(2.0 - g) * ed.signum()
                - 10.0 * s
                - sd.abs().sqrt() * sd.signum() / DEG_PER_RAD;
            assert!((out.s[i] - s).abs() < 1e-14);
            assert!((out.tau[i] - tau).abs() < 1e-12, "axis {i}: {} vs {tau}", out.tau[i]);
        }
    }

    /// Open loop with a constant G: the super-twisting observer converges to G and stays smooth; the
    /// sliding-mode observer's injection averages to G but switches between ±L.
    #[test]
    fn observers_recover_a_constant_disturbance() {
        let g = Vector3::new(3.0, -2.0, 1.0);
        let h = 1e-3;
        for obs in [Observer::super_twisting(), Observer::sliding_mode()] {
            let nominal = Matrix3::identity();
            let start = AttitudeState::default();
            let mut c = Cntsmc::new(CntsmcParams::tuned(nominal, obs), &start).unwrap();
            let mut x2 = Vector3::zeros();
            let (mut sum, mut n, mut switches, mut last) = (Vector3::zeros(), 0.0, 0, None::<f64>);
            for k in 0..5000 {
                let (g_hat, _) = c.estimate(&x2);
                if k >= 3000 {
                    sum += g_hat;
                    n += 1.0;
                    if last.is_some_and(|l| g_hat.x * l < 0.0 || (g_hat.x - l).abs() > 1.0) {
                        switches += 1;
                    }
                    last = Some(g_hat.x);
                }
                let out = ControlOutput {
                    x2,
                    ..Default::default()
                };
                c.advance(&out, h).unwrap();
                x2 += g * h;
            }
            let mean = sum / n;
            assert!((mean - g).norm() < 0.05, "{obs:?}: mean estimate {mean} vs {g}");
            match obs {
                Observer::SuperTwisting { .. } => {
                    // w chatters by at most a few λ₂·h = 0.044 rad/s² around G.
                    assert!((c.w - g).abs().max() < 0.15, "STO w = {}", c.w);
                    assert_eq!(switches, 0, "STO estimate must be continuous");
                }
                Observer::SlidingMode { .. } => assert!(switches > 100, "SMO injection switches: {switches}"),
            }
        }
    }

    #[test]
    fn invalid_gamma_is_rejected() {
        let mut p = CntsmcParams::tuned(Matrix3::identity(), Observer::sliding_mode());
        p.gamma = 2.5;
        assert!(Cntsmc::new(p, &AttitudeState::default()).is_err());
    }
}
