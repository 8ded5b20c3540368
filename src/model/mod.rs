//! Pure math of the paper: no FMI, no I/O.
//!
//! One concept per file:
//! - [`kinematics`]: the Euler-rate transfer matrix W(φ, θ) of eq. (1), its inverse and derivative.
//! - [`plant`]: the rigid-body attitude plant of eq. (1) and its fixed-substep RK4 integrator.
//! - [`usde`]: the unknown system dynamics estimator, eqs. (5) and (9).
//! - [`reaching_law`]: DHRL (13, odd form), ERL, PRL and a linear law.
//! - [`smc`]: the USDE-based sliding mode control law, eqs. (18) and (20), M = I*·W⁻¹·τ.
//! - [`params`]: parameter validation errors and Theorem 3 warnings.
//! - [`reference`], [`disturbance`]: attitude commands and disturbance torques of Section IV.
//! - [`command_generator`], [`wind`]: the models of the `AttitudeReference` and `WindDisturbance` FMUs.
//! - [`metrics`]: the indices of Table 2.
//! - baselines: [`cntsmc`] (CNTSMC with SMO / super-twisting observers), [`rbf_nn`] (RBF-NN estimator),
//!   [`cascade_pid`] (PX4-style cascade), [`indi`]; [`controller`] puts every scheme behind one interface.
//! - [`closed_loop`]: plant + controller + disturbance in a sampled-data loop (the reference the FMU path
//!   is checked against).

pub mod attitude_error;
pub mod cascade_pid;
pub mod closed_loop;
pub mod cntsmc;
pub mod command_generator;
pub mod controller;
pub mod disturbance;
pub mod indi;
pub mod kinematics;
pub mod metrics;
pub mod params;
pub mod plant;
pub mod rbf_nn;
pub mod reaching_law;
pub mod reference;
pub mod smc;
pub mod usde;
pub mod wind;

pub use nalgebra::{Matrix3, Vector3};

/// Degrees per radian, for display and for gains that act on errors in degrees.
pub const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;

/// Converts degrees to radians.
pub fn deg(x: f64) -> f64 {
    x.to_radians()
}
