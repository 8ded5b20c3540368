//! Disturbance torques D(t) [N·m] of Section IV.

use super::defaults;
use super::reference::{sinusoids, Signal, Signal3};

/// Section IV-A: D = [1 + 0.5·cos(2t), 1 + 0.4·sin(t), 1 + cos(1.6t)] N·m ([`defaults`]).
pub fn paper_simulation() -> Signal3 {
    sinusoids(
        defaults::DISTURBANCE_OFFSET,
        defaults::DISTURBANCE_AMPLITUDE,
        defaults::DISTURBANCE_OMEGA,
        defaults::DISTURBANCE_PHASE,
    )
}

/// A constant torque on every axis, e.g. the 5 m/s blower wind of Section IV-C.
pub fn constant(d: [f64; 3]) -> Signal3 {
    d.map(|value| Signal::Constant { value })
}

/// No disturbance.
pub fn none() -> Signal3 {
    [Signal::ZERO; 3]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::reference::value_at;

    #[test]
    fn paper_disturbance_values() {
        let t: f64 = 1.234;
        let d = value_at(&paper_simulation(), t);
        assert!((d.x - (1.0 + 0.5 * (2.0 * t).cos())).abs() < 1e-15);
        assert!((d.y - (1.0 + 0.4 * t.sin())).abs() < 1e-15);
        assert!((d.z - (1.0 + (1.6 * t).cos())).abs() < 1e-15);
        assert_eq!(value_at(&constant([0.1, 0.2, 0.3]), 5.0).y, 0.2);
        assert_eq!(value_at(&none(), 5.0).norm(), 0.0);
    }
}
