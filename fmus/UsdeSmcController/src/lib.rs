//! The UsdeSmcController FMU: one export line over its adapter in quadrotor_fmu::fmus.
