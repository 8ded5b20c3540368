//! quadrotor-fmu: the USDE-based continuous sliding mode attitude controller with a double
//! hyperbolic reaching law (DHRL), and the quadrotor attitude plant, as FMI 2.0 and FMI 3.0 Co-Simulation FMUs.
//!
//! Layers (data flows one way):
//! - [`model`]: pure math of the paper — plant (1), USDE (5, 9), reaching laws (13), SMC law (18, 20),
//!   metrics of Section IV. Knows nothing of FMI.
//! - [`fmi`]: the version-neutral FMI export core. Knows nothing of quadrotors nor of FMI versions.
//! - [`fmi2`], [`fmi3`]: the FMI 2.0 and FMI 3.0 Co-Simulation faces over it: each its rules as
//!   data, its C functions, its XML.
//! - [`fmus`]: one thin adapter per FMU (variable table + step), joining `model` to `fmi`.
//! - [`cosim`]: the import side, a co-simulation master that loads `.fmu` files and runs scenarios.

pub mod model;
pub mod text;

#[cfg(feature = "export")]
pub mod fmi;
#[cfg(feature = "export")]
pub mod fmi2;
#[cfg(feature = "export")]
pub mod fmi3;
#[cfg(feature = "export")]
pub mod fmus;

#[cfg(feature = "cosim")]
pub mod cosim;
