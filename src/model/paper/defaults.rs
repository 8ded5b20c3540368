//! The numbers of Section IV-A and Table 1, written once: the library, the FMU adapters' start values
//! and the scenarios' defaults all read them from here. SI units (angles in rad).

use std::f64::consts::PI;

/// DHRL slope a of eq. (13) (Table 1).
pub const A: f64 = 3.0;
/// DHRL slope b of eq. (13) (Table 1).
pub const B: f64 = 0.1;
/// DHRL gains k₁ᵢ of eq. (13) (Table 1), per axis.
pub const K1: [f64; 3] = [2.5, 2.5, 4.0];
/// DHRL gains k₂ᵢ of eq. (13) (Table 1), per axis.
pub const K2: [f64; 3] = [2.0, 2.0, 3.0];
/// Linear SMC gains k₃ᵢ of eq. (20) (Table 1), per axis.
pub const K3: [f64; 3] = [1.0, 1.0, 1.5];
/// Sliding-surface slopes μᵢ of eq. (18) [1/s] (Table 1), per axis.
pub const MU: [f64; 3] = [2.0, 2.0, 2.0];
/// USDE filter constant k of eq. (5) [s] (Table 1).
pub const K: f64 = 0.05;

/// Nominal inertia I* = diag(0.23, 0.21, 0.39) [kg·m²] (Section IV-A).
pub const INERTIA_NOMINAL: [f64; 3] = [0.23, 0.21, 0.39];
/// Inertia uncertainty ΔI = diag(0.032, −0.032, 0.096) [kg·m²] (Section IV-A).
pub const INERTIA_UNCERTAINTY: [f64; 3] = [0.032, -0.032, 0.096];
/// True inertia I = I* + ΔI [kg·m²] (Section IV-A): 0.262, 0.178, 0.486.
pub const INERTIA_TRUE: [f64; 3] = [
    INERTIA_NOMINAL[0] + INERTIA_UNCERTAINTY[0],
    INERTIA_NOMINAL[1] + INERTIA_UNCERTAINTY[1],
    INERTIA_NOMINAL[2] + INERTIA_UNCERTAINTY[2],
];

/// Θ(0) = (5, 5, 35)° as printed in Section IV-A [rad].
pub const ATTITUDE_0: [f64; 3] = [5.0 * (PI / 180.0), 5.0 * (PI / 180.0), 35.0 * (PI / 180.0)];
/// Ω(0) = 0 [rad/s] (Section IV-A).
pub const OMEGA_0: [f64; 3] = [0.0; 3];

/// One degree [rad].
const DEG: f64 = PI / 180.0;

/// Section IV-A's command x₁ᵈ = [10°·sin(0.3t), 10°·cos(0.3t), 40°], per axis as
/// offset + amplitude·sin(ω·t + phase): offsets [rad] (a constant axis is all offset) …
pub const COMMAND_OFFSET: [f64; 3] = [0.0, 0.0, 40.0 * DEG];
/// … amplitudes [rad] …
pub const COMMAND_AMPLITUDE: [f64; 3] = [10.0 * DEG, 10.0 * DEG, 0.0];
/// … angular frequencies [rad/s] …
pub const COMMAND_OMEGA: [f64; 3] = [0.3, 0.3, 0.0];
/// … and phases [rad] (π/2: the cosine).
pub const COMMAND_PHASE: [f64; 3] = [0.0, PI / 2.0, 0.0];

/// Section IV-A's disturbance D = [1 + 0.5·cos(2t), 1 + 0.4·sin(t), 1 + cos(1.6t)] N·m, per axis as
/// offset + amplitude·sin(ω·t + phase): offsets [N·m] …
pub const DISTURBANCE_OFFSET: [f64; 3] = [1.0, 1.0, 1.0];
/// … amplitudes [N·m] …
pub const DISTURBANCE_AMPLITUDE: [f64; 3] = [0.5, 0.4, 1.0];
/// … angular frequencies [rad/s] …
pub const DISTURBANCE_OMEGA: [f64; 3] = [2.0, 1.0, 1.6];
/// … and phases [rad] (π/2: the cosines).
pub const DISTURBANCE_PHASE: [f64; 3] = [PI / 2.0, 0.0, PI / 2.0];

/// Sampling time h = 1 ms of Section IV-A [s], also the plant's largest RK4 substep.
pub const STEP: f64 = 1e-3;
/// Run length of Section IV-A [s] (Table 2's IAU ≈ 60 is ∫|M|dt over 60 s).
pub const DURATION: f64 = 60.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn true_inertia_and_initial_attitude_are_the_printed_values() {
        assert_eq!(INERTIA_TRUE, [0.262, 0.178, 0.486]);
        assert_eq!(ATTITUDE_0, [5f64.to_radians(), 5f64.to_radians(), 35f64.to_radians()]);
    }
}
