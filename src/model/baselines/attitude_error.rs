//! The quaternion attitude loop shared by the cascade baselines (PX4's `AttitudeControl` idea):
//! the body-rate setpoint Ω_sp = 2·K_att·sign(q_e,w)·q_e,vec + Ω_ff, with q_e = q⁻¹ ⊗ q_sp the
//! attitude error in the body frame and Ω_ff = W⁻¹(φ, θ)·ẋ₁ᵈ the command's rate as body rates.

use nalgebra::{UnitQuaternion, Vector3};

use crate::model::kinematics;
use crate::model::smc::Command;

/// The body-rate setpoint [rad/s] for attitude gain `k_att` [1/s].
pub fn rate_setpoint(attitude: &Vector3<f64>, cmd: &Command, k_att: &Vector3<f64>) -> Vector3<f64> {
    // nalgebra applies roll, then pitch, then yaw: R = Rz(ψ)·Ry(θ)·Rx(φ), the convention of eq. (1).
    let q = UnitQuaternion::from_euler_angles(attitude.x, attitude.y, attitude.z);
    let q_sp = UnitQuaternion::from_euler_angles(cmd.x_d.x, cmd.x_d.y, cmd.x_d.z);
    let q_e = q.inverse() * q_sp;
    let sign = if q_e.w < 0.0 { -1.0 } else { 1.0 };
    let feedforward = kinematics::w_inv(attitude.x, attitude.y) * cmd.x_d_dot;
    2.0 * sign * k_att.component_mul(&q_e.imag()) + feedforward
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_errors_give_proportional_rates_about_the_body_axes() {
        let att = Vector3::zeros();
        let cmd = Command {
            x_d: Vector3::new(0.01, 0.0, 0.0),
            ..Default::default()
        };
        let sp = rate_setpoint(&att, &cmd, &Vector3::repeat(5.0));
        assert!(
            (sp.x - 5.0 * 0.01).abs() < 1e-6 && sp.y.abs() < 1e-9 && sp.z.abs() < 1e-9,
            "{sp}"
        );
        // The shortest way round: an error of 350° in yaw is −10°.
        let cmd = Command {
            x_d: Vector3::new(0.0, 0.0, 350f64.to_radians()),
            ..Default::default()
        };
        let sp = rate_setpoint(&att, &cmd, &Vector3::repeat(1.0));
        assert!(
            sp.z < 0.0 && (sp.z + 2.0 * (5f64.to_radians()).sin()).abs() < 1e-12,
            "{sp}"
        );
    }

    #[test]
    fn feedforward_maps_euler_rates_to_body_rates() {
        let att = Vector3::new(0.2, -0.3, 0.5);
        let cmd = Command {
            x_d: att,
            x_d_dot: Vector3::new(0.1, 0.2, -0.3),
            ..Default::default()
        };
        let sp = rate_setpoint(&att, &cmd, &Vector3::repeat(4.0));
        let back = kinematics::w(att.x, att.y) * sp;
        assert!((back - cmd.x_d_dot).norm() < 1e-12);
    }
}
