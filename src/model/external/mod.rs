//! The models behind the external-model FMUs, which a master wires around the controller and the
//! plant: the attitude command ([`command_generator`], FMU `AttitudeReference`) and the disturbance
//! torque ([`wind`], FMU `WindDisturbance`).

pub mod command_generator;
pub mod wind;
