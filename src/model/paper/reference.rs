//! Time signals for attitude commands x₁ᵈ(t) (and disturbance torques), with analytic derivatives.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::defaults;
use super::smc::Command;

/// One scalar signal of time with its first and second derivatives known in closed form.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Signal {
    /// `value` for all t.
    Constant { value: f64 },
    /// offset + amplitude·sin(omega·t + phase).
    Sinusoid {
        offset: f64,
        amplitude: f64,
        omega: f64,
        phase: f64,
    },
    /// `initial` before `time`, `final` from `time` on (derivatives zero; the jump is not differentiated).
    Step { time: f64, initial: f64, r#final: f64 },
}

impl Signal {
    pub const ZERO: Signal = Signal::Constant { value: 0.0 };

    /// amplitude·sin(omega·t) + offset.
    pub fn sin(amplitude: f64, omega: f64, offset: f64) -> Self {
        Signal::Sinusoid {
            offset,
            amplitude,
            omega,
            phase: 0.0,
        }
    }

    /// amplitude·cos(omega·t) + offset, as a sinusoid with phase π/2.
    pub fn cos(amplitude: f64, omega: f64, offset: f64) -> Self {
        Signal::Sinusoid {
            offset,
            amplitude,
            omega,
            phase: std::f64::consts::FRAC_PI_2,
        }
    }

    /// (value, first derivative, second derivative) at time t.
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        match *self {
            Signal::Constant { value } => (value, 0.0, 0.0),
            Signal::Sinusoid {
                offset,
                amplitude,
                omega,
                phase,
            } => {
                let (s, c) = (omega * t + phase).sin_cos();
                (
                    offset + amplitude * s,
                    amplitude * omega * c,
                    -amplitude * omega * omega * s,
                )
            }
            Signal::Step { time, initial, r#final } => (if t < time { initial } else { r#final }, 0.0, 0.0),
        }
    }

    /// (offset, amplitude, ω, phase) of the sinusoid offset + amplitude·sin(ω·t + phase) this signal
    /// is (a constant: amplitude 0); `None` for a step.
    pub fn sinusoid_coefficients(&self) -> Option<(f64, f64, f64, f64)> {
        match *self {
            Signal::Constant { value } => Some((value, 0.0, 0.0, 0.0)),
            Signal::Sinusoid {
                offset,
                amplitude,
                omega,
                phase,
            } => Some((offset, amplitude, omega, phase)),
            Signal::Step { .. } => None,
        }
    }

    pub fn value(&self, t: f64) -> f64 {
        self.eval(t).0
    }
}

/// Three signals, one per axis.
pub type Signal3 = [Signal; 3];

/// The command x₁ᵈ, ẋ₁ᵈ, ẍ₁ᵈ at time t.
pub fn command_at(signals: &Signal3, t: f64) -> Command {
    let mut c = Command::default();
    for (i, sig) in signals.iter().enumerate() {
        let (v, d, dd) = sig.eval(t);
        c.x_d[i] = v;
        c.x_d_dot[i] = d;
        c.x_d_ddot[i] = dd;
    }
    c
}

/// The values of three signals at time t.
pub fn value_at(signals: &Signal3, t: f64) -> Vector3<f64> {
    Vector3::new(signals[0].value(t), signals[1].value(t), signals[2].value(t))
}

/// The coefficients of three sinusoids offset + amplitude·sin(ω·t + phase), one per axis: the
/// parameters of the AttitudeReference and WindDisturbance FMUs (and, in [`defaults`], the paper's
/// command and disturbance).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Sinusoids {
    pub offset: [f64; 3],
    pub amplitude: [f64; 3],
    pub omega: [f64; 3],
    pub phase: [f64; 3],
}

impl Sinusoids {
    /// The three signals ([`sinusoids`]).
    pub fn signals(&self) -> Signal3 {
        sinusoids(self.offset, self.amplitude, self.omega, self.phase)
    }
}

/// Per axis i: offset + amplitude·sin(ω·t + phase), or the constant `offset` where the amplitude
/// is zero.
pub fn sinusoids(offset: [f64; 3], amplitude: [f64; 3], omega: [f64; 3], phase: [f64; 3]) -> Signal3 {
    std::array::from_fn(|i| {
        if amplitude[i] == 0.0 {
            Signal::Constant { value: offset[i] }
        } else {
            Signal::Sinusoid {
                offset: offset[i],
                amplitude: amplitude[i],
                omega: omega[i],
                phase: phase[i],
            }
        }
    })
}

/// Section IV-A's command x₁ᵈ = [10·sin(0.3t), 10·cos(0.3t), 40] deg ([`defaults`]).
pub fn paper_simulation_command() -> Signal3 {
    sinusoids(
        defaults::COMMAND_OFFSET,
        defaults::COMMAND_AMPLITUDE,
        defaults::COMMAND_OMEGA,
        defaults::COMMAND_PHASE,
    )
}

/// Section IV-C's command x₁ᵈ = [15·sin(0.3t), 15·cos(0.3t), 40] deg.
pub fn paper_experiment_command() -> Signal3 {
    let d = |x: f64| x.to_radians();
    [
        Signal::sin(d(15.0), 0.3, 0.0),
        Signal::cos(d(15.0), 0.3, 0.0),
        Signal::Constant { value: d(40.0) },
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sinusoid_derivatives_match_finite_differences() {
        let sig = Signal::Sinusoid {
            offset: 0.2,
            amplitude: 1.3,
            omega: 0.7,
            phase: 0.4,
        };
        let (t, h) = (2.1, 1e-5);
        let (_, d, dd) = sig.eval(t);
        let fd = (sig.value(t + h) - sig.value(t - h)) / (2.0 * h);
        let fdd = (sig.value(t + h) - 2.0 * sig.value(t) + sig.value(t - h)) / (h * h);
        assert!((d - fd).abs() < 1e-9);
        assert!((dd - fdd).abs() < 1e-4);
    }

    #[test]
    fn paper_command_values() {
        let c = command_at(&paper_simulation_command(), 0.0);
        assert!((c.x_d - Vector3::new(0.0, 10f64.to_radians(), 40f64.to_radians())).norm() < 1e-15);
        assert!((c.x_d_dot.x - 0.3 * 10f64.to_radians()).abs() < 1e-15);
        let t = 3.7;
        let c = command_at(&paper_simulation_command(), t);
        assert!((c.x_d.y - 10f64.to_radians() * (0.3 * t).cos()).abs() < 1e-15);
        assert!((c.x_d_ddot.x + 0.09 * 10f64.to_radians() * (0.3 * t).sin()).abs() < 1e-15);
    }

    #[test]
    fn step_switches_at_its_time() {
        let s = Signal::Step {
            time: 1.0,
            initial: 0.0,
            r#final: 0.26,
        };
        assert_eq!(s.value(0.999), 0.0);
        assert_eq!(s.value(1.0), 0.26);
        assert_eq!(s.eval(2.0).1, 0.0);
    }
}
