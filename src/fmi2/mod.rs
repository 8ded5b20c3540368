//! runtime
pub mod model;
