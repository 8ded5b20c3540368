//! What people fly instead (2): incremental nonlinear dynamic inversion (INDI).
//!
//! The outer loops are a quaternion attitude P and a rate P giving the desired angular acceleration
//! α_des; the inner loop inverts only the increment: M = M_f + I*·(α_des − Ω̇_f), where Ω̇_f is the
//! measured angular acceleration (finite difference of the body rates) low-pass filtered with the
//! USDE's filter constant k, and M_f the applied torque through the same filter (so that both are
//! synchronised). Discretised exactly like the USDE: x ← e^(−h/k)·x + (1 − e^(−h/k))·u.
//!
//! In the [`ControlOutput`] diagnostics: `s` holds the rate error, `tau` α_des, and `g_hat` the implicit
//! disturbance acceleration Ω̇_f − (I*)⁻¹·M_f (body frame).

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::model::attitude_error::rate_setpoint;
use crate::model::params::{self, ParamError};
use crate::model::plant::AttitudeState;
use crate::model::smc::{tracking, Command, ControlError, ControlOutput};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IndiParams {
    /// Attitude P [1/s] and rate P [1/s] gains.
    pub k_att: Vector3<f64>,
    pub k_rate: Vector3<f64>,
    /// Filter time constant of Ω̇ and M [s] (the USDE's k).
    pub k: f64,
    pub inertia_nominal: Matrix3<f64>,
}

impl IndiParams {
    /// Tuned on the paper scenario to enter ±2° about as fast as the paper's scheme (0.58 / 0.35 / 0.30 s
    /// against 0.69 / 0.40 / 0.41 s): K_att = 2, K_rate = 12, filter constant k (0.05 s in Table 1).
    pub fn tuned(inertia_nominal: Matrix3<f64>, k: f64) -> Self {
        Self {
            k_att: Vector3::repeat(2.0),
            k_rate: Vector3::repeat(12.0),
            k,
            inertia_nominal,
        }
    }

    pub fn validate(&self) -> Result<(), ParamError> {
        let gains = [("k_att", &self.k_att), ("k_rate", &self.k_rate)];
        params::gains_scalar_inertia(&gains, ("k", self.k), &self.inertia_nominal)
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Indi {
    params: IndiParams,
    /// Filtered angular acceleration Ω̇_f [rad/s²] and filtered applied torque M_f [N·m].
    omega_dot_f: Vector3<f64>,
    m_f: Vector3<f64>,
    /// Body rates and step of the previous sample.
    previous: Option<(Vector3<f64>, f64)>,
}

impl Indi {
    /// Checks a controller restored from outside against `expected`, the one its parameters build.
    pub fn check_restored(&self, expected: &Self) -> Result<(), String> {
        params::restored::same("INDI parameters", &self.params, &expected.params)?;
        params::restored::finite("filtered angular acceleration", self.omega_dot_f.iter())?;
        params::restored::finite("filtered torque", self.m_f.iter())?;
        params::restored::previous("previous sample", &self.previous)
    }

    pub fn new(params: IndiParams, initial: &AttitudeState) -> Result<Self, ParamError> {
        params.validate()?;
        let mut c = Self {
            params,
            omega_dot_f: Vector3::zeros(),
            m_f: Vector3::zeros(),
            previous: None,
        };
        c.reset(initial);
        Ok(c)
    }

    /// Changes the filter constant k mid-run, keeping the filter states (acts from the next sample).
    pub fn retune(&mut self, k: f64) -> Result<(), ParamError> {
        let params = IndiParams {
            k,
            ..self.params.clone()
        };
        params.validate()?;
        self.params = params;
        Ok(())
    }

    pub fn reset(&mut self, _meas: &AttitudeState) {
        self.omega_dot_f = Vector3::zeros();
        self.m_f = Vector3::zeros();
        self.previous = None;
    }

    /// Ω̇_f updated with the finite difference up to this sample.
    fn filtered_acceleration(&self, omega: &Vector3<f64>) -> Vector3<f64> {
        match self.previous {
            None => self.omega_dot_f,
            Some((w, h)) => {
                let a = (-h / self.params.k).exp();
                self.omega_dot_f * a + (omega - w) / h * (1.0 - a)
            }
        }
    }

    pub fn output(&self, meas: &AttitudeState, cmd: &Command) -> Result<ControlOutput, ControlError> {
        let tr = tracking(meas, cmd)?;
        let p = &self.params;
        let rate_error = rate_setpoint(&meas.attitude, cmd, &p.k_att) - meas.omega;
        let alpha_des = p.k_rate.component_mul(&rate_error);
        let omega_dot_f = self.filtered_acceleration(&meas.omega);
        let m = self.m_f + p.inertia_nominal * (alpha_des - omega_dot_f);
        let g_hat = omega_dot_f - p.inertia_nominal.try_inverse().unwrap_or_else(Matrix3::zeros) * self.m_f;
        Ok(ControlOutput {
            m,
            tau: alpha_des,
            s: rate_error,
            e: tr.e,
            g_hat,
            x2: tr.x2,
        })
    }

    pub fn advance(&mut self, meas: &AttitudeState, out: &ControlOutput, h: f64) -> Result<(), ParamError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(ParamError::InvalidSampleTime { ts: h });
        }
        self.omega_dot_f = self.filtered_acceleration(&meas.omega);
        let a = (-h / self.params.k).exp();
        self.m_f = self.m_f * a + out.m * (1.0 - a);
        self.previous = Some((meas.omega, h));
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// With perfect acceleration measurement at steady state, INDI's torque is M_f + I*·(α_des − Ω̇_f):
    /// for a held torque and zero acceleration, M converges to M_f + I*·α_des.
    #[test]
    fn increment_law() {
        let nominal = Matrix3::from_diagonal(&Vector3::new(0.2, 0.3, 0.4));
        let mut c = Indi::new(IndiParams::tuned(nominal, 0.05), &AttitudeState::default()).unwrap();
        let meas = AttitudeState {
            attitude: Vector3::zeros(),
            omega: Vector3::zeros(),
        };
        let applied = ControlOutput {
            m: Vector3::new(1.0, -2.0, 0.5),
            ..Default::default()
        };
        for _ in 0..2000 {
            c.advance(&meas, &applied, 1e-3).unwrap();
        }
        assert!((c.m_f - applied.m).norm() < 1e-9, "M_f follows the applied torque");
        let out = c.output(&meas, &Command::default()).unwrap();
        assert!(
            (out.m - applied.m).norm() < 1e-9,
            "no error, no acceleration: torque held"
        );
        // Ω stays 0 although M = (1, −2, 0.5) is applied: the implied disturbance is −I*⁻¹·M.
        assert!((out.g_hat + nominal.try_inverse().unwrap() * applied.m).norm() < 1e-9);
    }
}
