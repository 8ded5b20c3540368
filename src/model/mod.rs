//! Pure math of the paper: no FMI, no I/O.
//!
//! Laid out by what a file is:
//! - [`paper`]: the paper's math, one concept per file — [`kinematics`] (W(φ, θ) of eq. (1)), [`state`]
//!   (x of eq. (1)), [`plant`] (eq. (1), RK4), [`usde`] (eqs. 5, 9), [`reaching_law`] (DHRL (13), odd form;
//!   ERL, PRL), [`smc`] (eqs. 18, 20, M = I*·W⁻¹·τ), [`params`] (validation, Theorem 3 warnings),
//!   [`reference`] and [`disturbance`] (the signals of Section IV), [`defaults`] (Table 1, I*, ΔI, Θ(0)).
//! - [`baselines`]: [`cntsmc`] (CNTSMC with SMO / super-twisting observers), [`rbf_nn`] (RBF-NN estimator),
//!   [`cascade_pid`] (PX4-style cascade), [`indi`], their shared [`attitude_error`]; [`controller`] puts
//!   every scheme behind one interface.
//! - [`metrics`]: the indices of Table 2.
//! - [`external`]: the models of the external-model FMUs — [`command_generator`] (the attitude command
//!   with closed-form derivatives), [`wind`] (sinusoids and a gust) and [`turbulence`] (Gauss–Markov).
//! - [`harness`]: what runs it — [`scenario`] (the one typed scenario), [`closed_loop`] (the sampled-data
//!   loop the FMU path is checked against), [`noise`] (the seeded measurement noise of both paths),
//!   [`time_table`] (CSV-played signals).
//!
//! Every module is also reachable as `model::<name>` (e.g. `model::smc`).

pub mod baselines;
pub mod external;
pub mod harness;
pub mod metrics;
pub mod paper;

pub use baselines::{attitude_error, cascade_pid, cntsmc, controller, indi, rbf_nn};
pub use external::{command_generator, turbulence, wind};
pub use harness::{closed_loop, noise, scenario, time_table};
pub use paper::{defaults, disturbance, kinematics, params, plant, reaching_law, reference, smc, state, usde};

pub use nalgebra::{Matrix3, Vector3};

/// Degrees per radian, for display and for gains that act on errors in degrees.
pub const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;
