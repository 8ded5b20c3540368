//! The paper's own math, one concept per file.

pub mod defaults;
pub mod disturbance;
pub mod kinematics;
pub mod params;
pub mod plant;
pub mod reaching_law;
pub mod reference;
pub mod smc;
pub mod state;
pub mod usde;
