//! The attitude command of the `AttitudeReference` FMU: per axis a sinusoid plus a step shaped by a
//! critically damped second-order prefilter, with both derivatives in closed form (the controller's
//! law (20) needs ẋ₁ᵈ and ẍ₁ᵈ, and differencing a command would inject noise).
//!
//! x(t) = offset + amplitude·sin(ω·t + phase) + H·(1 − (1 + ωn·τ)·e^(−ωn·τ)),  τ = t − t_step ≥ 0,
//!
//! the step part being the response of ωn²/(s + ωn)² to a step of height H at t_step: it starts with
//! zero value and rate, so the command stays twice differentiable except for a finite jump of ẍ at
//! t_step.

use serde::{Deserialize, Serialize};

use crate::model::params::{self, ParamError};
use crate::model::reference::{paper_simulation_command, Signal};

/// A step of height `height` at `time`, through the prefilter ωn²/(s + ωn)².
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PrefilteredStep {
    /// Time of the step t_step [s].
    pub time: f64,
    /// Height H [rad]; 0 = no step.
    pub height: f64,
    /// Natural frequency ωn of the prefilter [rad/s], > 0.
    pub omega_n: f64,
}

impl PrefilteredStep {
    /// (value, first derivative, second derivative) at time t; zero before the step.
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let tau = t - self.time;
        if tau < 0.0 || self.height == 0.0 {
            return (0.0, 0.0, 0.0);
        }
        let (h, wn) = (self.height, self.omega_n);
        let decay = (-wn * tau).exp();
        (
            h * (1.0 - (1.0 + wn * tau) * decay),
            h * wn * wn * tau * decay,
            h * wn * wn * (1.0 - wn * tau) * decay,
        )
    }
}

/// One axis of the command: a sinusoid plus a prefiltered step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CommandAxis {
    pub offset: f64,
    pub amplitude: f64,
    pub omega: f64,
    pub phase: f64,
    pub step: PrefilteredStep,
}

impl CommandAxis {
    /// A constant command `value`.
    pub const fn constant(value: f64) -> Self {
        Self {
            offset: value,
            amplitude: 0.0,
            omega: 0.0,
            phase: 0.0,
            step: PrefilteredStep {
                time: 0.0,
                height: 0.0,
                omega_n: 1.0,
            },
        }
    }

    /// amplitude·sin(ω·t + phase), no offset, no step.
    pub const fn sinusoid(amplitude: f64, omega: f64, phase: f64) -> Self {
        Self {
            amplitude,
            omega,
            phase,
            ..Self::constant(0.0)
        }
    }

    /// (value, first derivative, second derivative) at time t. Without a step, bit-identical to
    /// the [`Signal::Sinusoid`] with the same coefficients, or to the [`Signal::Constant`] `offset`
    /// when the amplitude is zero (the scenarios' command signals).
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let (x, dx, ddx) = if self.amplitude == 0.0 {
            // Like `Signal::Constant`: exact zeros (the sinusoid would give −0.0 for ẍ).
            (self.offset, 0.0, 0.0)
        } else {
            Signal::Sinusoid {
                offset: self.offset,
                amplitude: self.amplitude,
                omega: self.omega,
                phase: self.phase,
            }
            .eval(t)
        };
        if self.step.height == 0.0 {
            return (x, dx, ddx);
        }
        let (s, ds, dds) = self.step.eval(t);
        (x + s, dx + ds, ddx + dds)
    }

    /// Every coefficient finite, ωn > 0 (`axis` names the parameters, e.g. "phi_ref").
    pub fn validate(&self, axis: &str) -> Result<(), ParamError> {
        for (what, x) in [
            ("offset", self.offset),
            ("amplitude", self.amplitude),
            ("omega", self.omega),
            ("phase", self.phase),
            ("step_time", self.step.time),
            ("step_height", self.step.height),
        ] {
            params::finite(&format!("{axis}_{what}"), x)?;
        }
        params::positive(&format!("{axis}_step_omega_n"), self.step.omega_n)?;
        Ok(())
    }
}

/// The three axes φ, θ, ψ of the command.
pub type Command3 = [CommandAxis; 3];

impl CommandAxis {
    /// The axis that reproduces a scenario command signal (a step signal has no prefilter here and
    /// is not representable: `None`).
    pub fn from_signal(signal: &Signal) -> Option<Self> {
        let (offset, amplitude, omega, phase) = signal.sinusoid_coefficients()?;
        Some(Self {
            offset,
            ..Self::sinusoid(amplitude, omega, phase)
        })
    }
}

/// Section IV-A's command x₁ᵈ = [10°·sin(0.3t), 10°·cos(0.3t), 40°], from
/// [`paper_simulation_command`] (the cosine becomes phase π/2).
pub fn paper_simulation() -> Command3 {
    paper_simulation_command().map(|s| CommandAxis::from_signal(&s).expect("sinusoids and constants"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::reference::command_at;

    #[test]
    fn the_paper_command_is_bit_identical_to_the_scenario_signals() {
        let signals = paper_simulation_command();
        let axes = paper_simulation();
        for k in 0..60_000 {
            let t = k as f64 * 1e-3;
            let c = command_at(&signals, t);
            for (i, axis) in axes.iter().enumerate() {
                let (x, dx, ddx) = axis.eval(t);
                assert_eq!(
                    [x.to_bits(), dx.to_bits(), ddx.to_bits()],
                    [c.x_d[i].to_bits(), c.x_d_dot[i].to_bits(), c.x_d_ddot[i].to_bits()],
                    "axis {i} at t = {t}"
                );
            }
        }
    }

    #[test]
    fn the_prefiltered_step_follows_its_closed_form_and_derivatives() {
        let step = PrefilteredStep {
            time: 1.0,
            height: 0.3,
            omega_n: 4.0,
        };
        assert_eq!(step.eval(0.999), (0.0, 0.0, 0.0));
        let (y0, dy0, ddy0) = step.eval(1.0);
        assert_eq!((y0, dy0), (0.0, 0.0), "starts with zero value and rate");
        assert!((ddy0 - 0.3 * 16.0).abs() < 1e-12, "initial acceleration H wn^2");
        // Closed form at τ = 0.5: H (1 - (1 + 2) e^-2).
        let (y, _, _) = step.eval(1.5);
        assert!((y - 0.3 * (1.0 - 3.0 * (-2.0f64).exp())).abs() < 1e-12);
        // Settles at H.
        assert!((step.eval(20.0).0 - 0.3).abs() < 1e-12);
        // Derivatives against central differences of the values.
        let h = 1e-5;
        for t in [1.1, 1.7, 2.5, 4.0] {
            let (y, dy, ddy) = step.eval(t);
            let fd = (step.eval(t + h).0 - step.eval(t - h).0) / (2.0 * h);
            let fdd = (step.eval(t + h).0 - 2.0 * y + step.eval(t - h).0) / (h * h);
            assert!((dy - fd).abs() < 1e-8, "t = {t}: {dy} vs {fd}");
            assert!((ddy - fdd).abs() < 1e-4, "t = {t}: {ddy} vs {fdd}");
        }
    }

    #[test]
    fn an_axis_adds_sinusoid_and_step_and_validates_its_coefficients() {
        let mut axis = CommandAxis::sinusoid(0.2, 1.5, 0.3);
        axis.offset = 0.1;
        axis.step = PrefilteredStep {
            time: 2.0,
            height: -0.4,
            omega_n: 3.0,
        };
        let t = 2.8;
        let (x, dx, ddx) = axis.eval(t);
        let (s, ds, dds) = axis.step.eval(t);
        let arg = 1.5 * t + 0.3;
        assert!((x - (0.1 + 0.2 * arg.sin() + s)).abs() < 1e-15);
        assert!((dx - (0.2 * 1.5 * arg.cos() + ds)).abs() < 1e-15);
        assert!((ddx - (-0.2 * 2.25 * arg.sin() + dds)).abs() < 1e-15);
        assert!(axis.validate("phi_ref").is_ok());
        axis.step.omega_n = 0.0;
        let e = axis.validate("theta_ref").unwrap_err().to_string();
        assert!(e.contains("theta_ref_step_omega_n = 0 must be > 0"), "{e}");
        axis.step.omega_n = 1.0;
        axis.phase = f64::NAN;
        assert!(axis
            .validate("psi_ref")
            .unwrap_err()
            .to_string()
            .contains("psi_ref_phase"));
    }
}
