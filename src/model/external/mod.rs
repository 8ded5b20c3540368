//! The models behind the external-model FMUs, which a master wires around the controller and the
//! plant: the attitude command ([`command_generator`], FMU `AttitudeReference`) and the disturbance
//! torque of FMU `WindDisturbance` — its deterministic part ([`wind`]: sinusoids and a gust) plus
//! [`turbulence`] (a seeded Gauss–Markov torque) plus a played CSV table
//! ([`crate::model::time_table`]).

pub mod command_generator;
pub mod turbulence;
pub mod wind;
