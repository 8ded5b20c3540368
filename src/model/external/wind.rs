//! The disturbance torque of the `WindDisturbance` FMU: per body axis the sum of a sinusoid and a
//! (1 − cos) gust,
//!
//! D(t) = offset + amplitude·sin(ω·t + phase) + peak·(1 − cos(2π·(t − t_g)/T_g))/2  for t_g ≤ t ≤ t_g + T_g,
//!
//! the gust (start t_g, duration T_g) being shared by the axes, each with its own peak. The default
//! is the paper's Section IV-A disturbance D = [1 + 0.5·cos 2t, 1 + 0.4·sin t, 1 + cos 1.6t] N·m.

use serde::{Deserialize, Serialize};

use crate::model::disturbance;
use crate::model::params::{self, ParamError};
use crate::model::reference::Signal;

/// One body axis of the disturbance torque [N·m].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WindAxis {
    pub offset: f64,
    pub amplitude: f64,
    pub omega: f64,
    pub phase: f64,
    /// Peak of the (1 − cos) gust [N·m]; 0 = none.
    pub gust: f64,
}

impl WindAxis {
    /// offset + amplitude·sin(ω·t + phase), no gust.
    pub const fn sinusoid(offset: f64, amplitude: f64, omega: f64, phase: f64) -> Self {
        Self {
            offset,
            amplitude,
            omega,
            phase,
            gust: 0.0,
        }
    }

    /// The sinusoidal part at t: bit-identical to the [`Signal::Sinusoid`] with the same coefficients.
    pub fn sinusoid_at(&self, t: f64) -> f64 {
        Signal::Sinusoid {
            offset: self.offset,
            amplitude: self.amplitude,
            omega: self.omega,
            phase: self.phase,
        }
        .value(t)
    }
}

/// The shared timing of the gust.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Gust {
    /// Start t_g [s].
    pub start: f64,
    /// Duration T_g [s], > 0.
    pub duration: f64,
}

impl Gust {
    /// The gust's shape (1 − cos(2π(t − t_g)/T_g))/2 in [0, 1] at t; 0 outside [t_g, t_g + T_g].
    pub fn shape(&self, t: f64) -> f64 {
        let tau = t - self.start;
        if !(0.0..=self.duration).contains(&tau) {
            return 0.0;
        }
        0.5 * (1.0 - (std::f64::consts::TAU * tau / self.duration).cos())
    }
}

/// The three axes and the gust timing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Wind {
    pub axes: [WindAxis; 3],
    pub gust: Gust,
}

impl Wind {
    /// Section IV-A: D = [1 + 0.5·cos(2t), 1 + 0.4·sin(t), 1 + cos(1.6t)] N·m, from
    /// [`disturbance::paper_simulation`] (cosines as phase π/2); no gust (start 0, duration 1 s
    /// when one is given a peak).
    pub fn paper_simulation() -> Self {
        let axis = |s: Signal| {
            let (offset, amplitude, omega, phase) = s.sinusoid_coefficients().expect("the paper's D is sinusoidal");
            WindAxis::sinusoid(offset, amplitude, omega, phase)
        };
        Wind {
            axes: disturbance::paper_simulation().map(axis),
            gust: Gust {
                start: 0.0,
                duration: 1.0,
            },
        }
    }

    /// The torque D(t) [N·m] of the deterministic components (sinusoids and gust).
    pub fn torque(&self, t: f64) -> [f64; 3] {
        let shape = self.gust.shape(t);
        self.axes.map(|a| {
            let d = a.sinusoid_at(t);
            if a.gust == 0.0 {
                d
            } else {
                d + a.gust * shape
            }
        })
    }

    /// Every coefficient finite, the gust duration > 0 (names as the FMU's parameters).
    pub fn validate(&self) -> Result<(), ParamError> {
        for (axis, a) in ["D_x", "D_y", "D_z"].iter().zip(&self.axes) {
            for (what, x) in [
                ("offset", a.offset),
                ("amplitude", a.amplitude),
                ("omega", a.omega),
                ("phase", a.phase),
                ("gust", a.gust),
            ] {
                params::finite(&format!("{axis}_{what}"), x)?;
            }
        }
        params::finite("gust_start", self.gust.start)?;
        params::positive("gust_duration", self.gust.duration)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::reference::value_at;

    #[test]
    fn the_paper_disturbance_is_bit_identical_to_the_scenario_signals() {
        let (signals, wind) = (disturbance::paper_simulation(), Wind::paper_simulation());
        for k in 0..60_000 {
            let t = k as f64 * 1e-3;
            let d = value_at(&signals, t);
            let w = wind.torque(t);
            assert_eq!(
                [w[0].to_bits(), w[1].to_bits(), w[2].to_bits()],
                [d.x.to_bits(), d.y.to_bits(), d.z.to_bits()],
                "t = {t}"
            );
        }
    }

    #[test]
    fn the_gust_is_one_minus_cosine_inside_its_window_and_zero_outside() {
        let mut wind = Wind::paper_simulation();
        wind.axes = [WindAxis::sinusoid(0.0, 0.0, 0.0, 0.0); 3];
        wind.axes[1].gust = 2.0;
        wind.gust = Gust {
            start: 3.0,
            duration: 0.8,
        };
        assert_eq!(wind.torque(2.999), [0.0; 3]);
        assert_eq!(wind.torque(3.801), [0.0; 3]);
        for t in [3.0, 3.1, 3.4, 3.55, 3.8] {
            let expected = 2.0 * (1.0 - (std::f64::consts::TAU * (t - 3.0) / 0.8).cos()) / 2.0;
            let d = wind.torque(t);
            assert!((d[1] - expected).abs() < 1e-12, "t = {t}: {} vs {expected}", d[1]);
            assert_eq!((d[0], d[2]), (0.0, 0.0));
        }
        assert!(
            (wind.torque(3.4)[1] - 2.0).abs() < 1e-12,
            "the peak is reached mid-gust"
        );
    }

    #[test]
    fn coefficients_are_validated_by_name() {
        let mut wind = Wind::paper_simulation();
        assert!(wind.validate().is_ok());
        wind.axes[2].omega = f64::INFINITY;
        assert!(wind.validate().unwrap_err().to_string().contains("D_z_omega"));
        wind = Wind::paper_simulation();
        wind.gust.duration = 0.0;
        assert!(wind
            .validate()
            .unwrap_err()
            .to_string()
            .contains("gust_duration = 0 must be > 0"));
    }
}
