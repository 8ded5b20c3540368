//! quadrotor-fmu: the USDE-based continuous sliding mode attitude controller with a double
//! hyperbolic reaching law (DHRL), and the quadrotor attitude plant, as FMI 2.0 Co-Simulation FMUs.
//!
//! Layers (data flows one way):
//! - [`model`]: pure math of the paper — plant (1), USDE (5, 9), reaching laws (13), SMC law (18, 20),
//!   metrics of Section IV. Knows nothing of FMI.
//! - [`fmi2`]: the generic FMI 2.0 Co-Simulation export runtime. Knows nothing of quadrotors.
//! - [`fmus`]: one thin adapter per FMU (variable table + step), joining `model` to `fmi2`.
//! - [`cosim`]: the import side, a co-simulation master that loads `.fmu` files and runs scenarios.

pub mod model;
pub mod text;

#[cfg(feature = "export")]
pub mod fmi2;
#[cfg(feature = "export")]
pub mod fmus;

#[cfg(feature = "cosim")]
pub mod cosim;
