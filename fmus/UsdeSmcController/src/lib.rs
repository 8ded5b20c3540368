//! The `UsdeSmcController` FMI 2.0 and FMI 3.0 Co-Simulation FMU: its adapter in `quadrotor_fmu::fmus`, exported.
#![allow(non_snake_case)] // the crate is named after the FMU's modelIdentifier
quadrotor_fmu::export_fmu!(quadrotor_fmu::fmus::UsdeSmcController);
