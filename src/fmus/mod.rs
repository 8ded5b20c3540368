//! FMU adapters: one per FMU, each a variable table and a step joining [`crate::model`] to
//! [`crate::fmi`]. The table of each adapter is the single source of truth for its value references,
//! names, units, start values and causalities — in the binary and in the generated modelDescription.xml.

pub mod attitude_reference;
pub mod quadrotor_attitude;
pub mod table;
pub mod usde_smc_controller;
pub mod wind_disturbance;

pub use attitude_reference::AttitudeReference;
pub use quadrotor_attitude::QuadrotorAttitude;
pub use usde_smc_controller::UsdeSmcController;
pub use wind_disturbance::WindDisturbance;
