//! What people fly instead (1): a PX4-style cascade. Attitude P on the quaternion error gives a
//! body-rate setpoint ([`super::attitude_error`]); a body-rate PID with derivative on the measurement
//! and a clamped integrator gives an angular-acceleration command α, scaled by I* to the torque M = I*·α.
//!
//! In the [`ControlOutput`] diagnostics: `s` holds the rate error Ω_sp − Ω, `tau` the command α
//! (body frame) and `g_hat` the integral term (the PID's implicit disturbance estimate, body frame).

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::model::attitude_error::rate_setpoint;
use crate::model::params::{self, ParamError};
use crate::model::plant::AttitudeState;
use crate::model::smc::{tracking, Command, ControlError, ControlOutput};

/// Gains of the cascade (per body axis).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CascadePidParams {
    /// Attitude P gain [1/s].
    pub k_att: Vector3<f64>,
    /// Rate P [1/s], I [1/s²], D [-] gains.
    pub k_p: Vector3<f64>,
    pub k_i: Vector3<f64>,
    pub k_d: Vector3<f64>,
    /// Integrator clamp |∫| [rad/s²·…] on the integral term's contribution to α [rad/s²].
    pub i_limit: f64,
    pub inertia_nominal: Matrix3<f64>,
}

impl CascadePidParams {
    /// Tuned on the paper scenario so that the slowest axis (roll) enters ±2° as fast as with the paper's
    /// scheme (0.71 s against 0.69 s; pitch and yaw are faster, 0.23 s and 0.20 s):
    /// K_att = 2, K_p = 25, K_i = 120, K_d = 0.1, integral term clamped at 30 rad/s².
    pub fn tuned(inertia_nominal: Matrix3<f64>) -> Self {
        Self {
            k_att: Vector3::repeat(2.0),
            k_p: Vector3::repeat(25.0),
            k_i: Vector3::repeat(120.0),
            k_d: Vector3::repeat(0.1),
            i_limit: 30.0,
            inertia_nominal,
        }
    }

    pub fn validate(&self) -> Result<(), ParamError> {
        let gains = [
            ("k_att", &self.k_att),
            ("k_p", &self.k_p),
            ("k_i", &self.k_i),
            ("k_d", &self.k_d),
        ];
        params::gains_scalar_inertia(&gains, ("i_limit", self.i_limit), &self.inertia_nominal)
    }
}

/// The cascade with its integrator and derivative memory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CascadePid {
    params: CascadePidParams,
    /// Integral term K_i·∫(Ω_sp − Ω)dt [rad/s²].
    integral: Vector3<f64>,
    /// Body rates and step of the previous sample, for the derivative on the measurement.
    previous: Option<(Vector3<f64>, f64)>,
}

impl CascadePid {
    /// Checks a controller restored from outside against `expected`, the one its parameters build.
    pub fn check_restored(&self, expected: &Self) -> Result<(), String> {
        params::restored::same("cascade PID parameters", &self.params, &expected.params)?;
        params::restored::finite("rate integrator", self.integral.iter())?;
        params::restored::previous("previous sample", &self.previous)
    }

    pub fn new(params: CascadePidParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self {
            params,
            integral: Vector3::zeros(),
            previous: None,
        })
    }

    pub fn reset(&mut self) {
        self.integral = Vector3::zeros();
        self.previous = None;
    }

    pub fn output(&self, meas: &AttitudeState, cmd: &Command) -> Result<ControlOutput, ControlError> {
        let tr = tracking(meas, cmd)?;
        let p = &self.params;
        let rate_error = rate_setpoint(&meas.attitude, cmd, &p.k_att) - meas.omega;
        let omega_dot = self.previous.map_or(Vector3::zeros(), |(w, h)| (meas.omega - w) / h);
        let alpha = p.k_p.component_mul(&rate_error) + self.integral - p.k_d.component_mul(&omega_dot);
        let m = p.inertia_nominal * alpha;
        Ok(ControlOutput {
            m,
            tau: alpha,
            s: rate_error,
            e: tr.e,
            g_hat: self.integral,
            x2: tr.x2,
        })
    }

    /// Integrates the rate error (clamped) and remembers Ω for the next derivative.
    pub fn advance(&mut self, meas: &AttitudeState, out: &ControlOutput, h: f64) -> Result<(), ParamError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(ParamError::InvalidSampleTime { ts: h });
        }
        let lim = self.params.i_limit;
        self.integral = (self.integral + self.params.k_i.component_mul(&out.s) * h).map(|x| x.clamp(-lim, lim));
        self.previous = Some((meas.omega, h));
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pid_terms_and_clamp() {
        let nominal = Matrix3::from_diagonal(&Vector3::new(0.2, 0.3, 0.4));
        let mut c = CascadePid::new(CascadePidParams::tuned(nominal)).unwrap();
        let meas = AttitudeState {
            attitude: Vector3::zeros(),
            omega: Vector3::new(0.1, 0.0, 0.0),
        };
        let cmd = Command::default();
        let out = c.output(&meas, &cmd).unwrap();
        // Zero attitude error: rate error −Ω, P term only at the first sample.
        assert!((out.tau.x + 25.0 * 0.1).abs() < 1e-12);
        assert!((out.m.x - 0.2 * out.tau.x).abs() < 1e-15);
        for _ in 0..10_000 {
            c.advance(&meas, &out, 1e-3).unwrap();
        }
        assert_eq!(c.integral.x, -30.0, "integral clamped");
        // Derivative on the measurement: a rate increase of 0.01 in 1 ms adds −K_d·10 rad/s².
        let faster = AttitudeState {
            omega: Vector3::new(0.11, 0.0, 0.0),
            ..meas
        };
        let out2 = c.output(&faster, &cmd).unwrap();
        assert!(
            (out2.tau.x - (-25.0 * 0.11 - 30.0 - 0.1 * 10.0)).abs() < 1e-9,
            "{}",
            out2.tau.x
        );
    }
}
