//! The schemes the paper compares against (and two more), and the one interface over all of them.

pub mod attitude_error;
pub mod cascade_pid;
pub mod cntsmc;
pub mod controller;
pub mod indi;
pub mod rbf_nn;
