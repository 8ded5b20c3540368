//! The attitude command of the `AttitudeReference` FMU: per axis a sinusoid plus a step shaped by a
//! critically damped second-order prefilter, with both derivatives in closed form (the controller's
//! law (20) needs ẋ₁ᵈ and ẍ₁ᵈ, and differencing a command would inject noise).
//!
//! x(t) = offset + amplitude·sin(ω·t + phase) + H·(1 − (1 + ωn·τ)·e^(−ωn·τ)),  τ = t − t_step ≥ 0,
//!
//! the step part being the response of ωn²/(s + ωn)² to a step of height H at t_step: it starts with
//! zero value and rate, so the command stays twice differentiable except for a finite jump of ẍ at
//! t_step.
//!
//! [`CommandAxis::validate`] accepts exactly the coefficients for which x, ẋ and ẍ stay finite over
//! the time domain |t| ≤ [`super::TIME_DOMAIN`] as [`CommandAxis::eval`] computes them: every
//! coefficient finite, ωn > 0, the sine's argument resolved ([`super::check_sinusoid`]), and with
//! τ_max = 1e9 s + |t_step| the longest time since the step: ωn·τ_max finite (else
//! (1 + ωn·τ)·e^(−ωn·τ) is ∞·0), |H|·ωn²·max(τ_max, 1 + ωn·τ_max) finite (the products H·ωn²·τ and
//! H·ωn²·(1 − ωn·τ) are formed before the decay multiplies them),
//! and the bounds of the sums of the parts finite: |offset| + |A| + |H| of x, |A|·|ω| + |H|·ωn of ẋ,
//! |A|·ω² + |H|·ωn² of ẍ.

use serde::{Deserialize, Serialize};

use super::{check_sinusoid, TIME_DOMAIN};
use crate::model::params::{self, number, ParamError};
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

    /// The coefficients for which the command stays finite over the time domain (see the module
    /// documentation); `axis` names the parameters, e.g. "phi_ref".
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
        let (wn_name, h_name) = (format!("{axis}_step_omega_n"), format!("{axis}_step_height"));
        let wn = params::positive(&wn_name, self.step.omega_n)?;
        check_sinusoid(axis, self.omega, self.phase)?;
        let (a, w, h) = (self.amplitude.abs(), self.omega.abs(), self.step.height.abs());
        // Per bound: its name, its parts as (parameter named if the part is the largest, value, part).
        let (offset, amp, omega, height) = (
            format!("{axis}_offset"),
            format!("{axis}_amplitude"),
            format!("{axis}_omega"),
            h_name,
        );
        let tau_max = TIME_DOMAIN + self.step.time.abs();
        let step = |part: f64| if h == 0.0 { 0.0 } else { part };
        let bounds = [
            ("omega_n*(t - step_time)", vec![(&wn_name, wn, step(wn * tau_max))]),
            (
                "|height|*omega_n^2*max(t - step_time, 1 + omega_n*(t - step_time))",
                vec![(
                    &height,
                    self.step.height,
                    step(h * wn * wn * tau_max.max(1.0 + wn * tau_max)),
                )],
            ),
            (
                "|offset| + |amplitude| + |height| (the value)",
                vec![
                    (&offset, self.offset, self.offset.abs()),
                    (&amp, self.amplitude, a),
                    (&height, self.step.height, h),
                ],
            ),
            (
                "|amplitude*omega| + |height|*omega_n (the rate)",
                vec![(&omega, self.omega, a * w), (&wn_name, wn, step(h * wn))],
            ),
            (
                "|amplitude|*omega^2 + |height|*omega_n^2 (the acceleration)",
                vec![(&omega, self.omega, a * w * w), (&wn_name, wn, step(h * wn * wn))],
            ),
        ];
        for (what, parts) in bounds {
            let parts: Vec<(&str, f64, f64)> = parts.into_iter().map(|(n, v, p)| (n.as_str(), v, p)).collect();
            params::finite_sum(&parts, |bound| {
                format!(
                    "{what} reaches {} over |t| <= {} s, which overflows",
                    number(bound),
                    number(TIME_DOMAIN)
                )
            })?;
        }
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
        assert_eq!(e, "'theta_ref_step_omega_n' = 0 rejected: must be > 0");
        axis.step.omega_n = 1.0;
        axis.phase = f64::NAN;
        assert!(axis
            .validate("psi_ref")
            .unwrap_err()
            .to_string()
            .contains("psi_ref_phase"));
    }

    /// The values, accepted before and failing later: now refused, by name.
    #[test]
    fn commands_that_are_not_finite_over_the_time_domain_are_refused() {
        let refused = |f: &dyn Fn(&mut CommandAxis)| {
            let mut axis = paper_simulation()[0];
            f(&mut axis);
            axis.validate("phi_ref")
                .map(|_| format!("accepted {axis:?}"))
                .unwrap_or_else(|e| e.to_string())
        };
        // NaN on the first step: (1 + wn*tau)*exp(-wn*tau) is inf*0.
        assert_eq!(
            refused(&|a| {
                a.step.height = 0.1;
                a.step.omega_n = 1e308;
            }),
            "'phi_ref_step_omega_n' = 1e308 rejected: omega_n*(t - step_time) reaches inf over |t| <= 1000000000 s, \
             which overflows"
        );
        // inf at t = 0.5 s: height*omega_n^2.
        assert_eq!(
            refused(&|a| {
                a.step.height = 1e308;
                a.step.time = 0.5;
            }),
            "'phi_ref_step_height' = 1e308 rejected: |height|*omega_n^2*max(t - step_time, 1 + omega_n*(t - step_time)) \
             reaches inf over |t| <= 1000000000 s, which overflows"
        );
        // The sine's argument and the sine's acceleration.
        assert!(refused(&|a| a.omega = 2e4).starts_with("'phi_ref_omega' = 20000 rejected: omega*t reaches"));
        assert_eq!(
            refused(&|a| {
                a.amplitude = 1e301;
                a.omega = 1e4;
            }),
            "'phi_ref_omega' = 10000 rejected: |amplitude|*omega^2 + |height|*omega_n^2 (the acceleration) reaches \
             inf over |t| <= 1000000000 s, which overflows"
        );
        assert!(refused(&|a| {
            a.offset = 1.5e308;
            a.amplitude = -1e308;
        })
        .starts_with("'phi_ref_offset' = 1.5e308 rejected: |offset| + |amplitude| + |height| (the value) reaches inf"));
        // Without a step, omega_n is never used: a huge one is harmless.
        let mut axis = paper_simulation()[1];
        axis.step.omega_n = 1e308;
        assert!(axis.validate("theta_ref").is_ok());
        // The FMU's extremes pass.
        let axis = CommandAxis {
            offset: -1e3,
            amplitude: 1e3,
            omega: -1e4,
            phase: 1e3,
            step: PrefilteredStep {
                time: -1e9,
                height: -1e3,
                omega_n: 1e4,
            },
        };
        assert!(axis.validate("psi_ref").is_ok());
        for t in [-1e9, -1e9 + 1e-4, 0.0, 1.0, 1e9] {
            let (x, dx, ddx) = axis.eval(t);
            assert!(x.is_finite() && dx.is_finite() && ddx.is_finite(), "t = {t}");
        }
    }
}
