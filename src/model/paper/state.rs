//! The state x of eq. (1): attitude Θ and body rates Ω (its own file so that the kinematics and the
//! plant both use it without importing each other).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Attitude Θ = [φ, θ, ψ] [rad] and body rates Ω = [p, q, r] [rad/s].
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct AttitudeState {
    pub attitude: Vector3<f64>,
    pub omega: Vector3<f64>,
}
