//! The disturbance torque of the `WindDisturbance` FMU: per body axis the sum of a sinusoid and a
//! (1 − cos) gust,
//!
//! D(t) = offset + amplitude·sin(ω·t + phase) + peak·(1 − cos(2π·(t − t_g)/T_g))/2  for t_g ≤ t ≤ t_g + T_g,
//!
//! the gust (start t_g, duration T_g) being shared by the axes, each with its own peak. The default
//! is the paper's Section IV-A disturbance D = [1 + 0.5·cos 2t, 1 + 0.4·sin t, 1 + cos 1.6t] N·m.
//!
//! [`Wind::validate`] accepts exactly the coefficients for which D stays finite and meaningful over
//! the time domain |t| ≤ [`super::TIME_DOMAIN`]: every coefficient finite, T_g > 0, |ω|·1e9 s and
//! |phase| within [`super::MAX_SINE_ARGUMENT`] (the sine's argument stays resolved), 2π·T_g finite
//! (the gust's argument), and per axis
//! the bound |offset| + |amplitude| + |peak| of |D| finite (the sum of the parts cannot overflow).

use serde::{Deserialize, Serialize};

use super::check_sinusoid;
use crate::model::disturbance;
use crate::model::params::{self, number, rejected, ParamError};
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

    /// Per axis the largest |D| the deterministic part reaches: |offset| + |amplitude| + |peak| [N·m].
    pub fn bound(&self) -> [f64; 3] {
        self.axes.map(|a| a.offset.abs() + a.amplitude.abs() + a.gust.abs())
    }

    /// The coefficients for which D(t) stays finite over the time domain (see the module
    /// documentation), names as the FMU's parameters.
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
            check_sinusoid(axis, a.omega, a.phase)?;
        }
        params::finite("gust_start", self.gust.start)?;
        params::positive("gust_duration", self.gust.duration)?;
        if !(std::f64::consts::TAU * self.gust.duration).is_finite() {
            return Err(rejected(
                "gust_duration",
                self.gust.duration,
                "2*pi*(t - gust_start) overflows during the gust",
            ));
        }
        for (axis, a) in ["D_x", "D_y", "D_z"].iter().zip(&self.axes) {
            let names = ["offset", "amplitude", "gust"].map(|what| format!("{axis}_{what}"));
            let parts: Vec<(&str, f64, f64)> = names
                .iter()
                .zip([a.offset, a.amplitude, a.gust])
                .map(|(name, x)| (name.as_str(), x, x.abs()))
                .collect();
            params::finite_sum(&parts, |bound| {
                format!(
                    "|{axis}| would reach |offset| + |amplitude| + |gust| = {} N.m, which overflows",
                    number(bound)
                )
            })?;
        }
        Ok(())
    }
}

/// One part of D on the three axes, for [`check_sum_of_parts`]: per axis the bound |·| ≤ `bound`
/// [N·m] and the parameter (name, value) a message names when this part is the largest.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    pub names: [String; 3],
    pub values: [f64; 3],
    pub bound: [f64; 3],
}

/// Refuses parts of D (the deterministic part's [`Wind::bound`], a turbulence's, a played table's)
/// whose bounds do not sum to a finite number on some axis: D, their sum, could overflow. The message
/// names the largest part's parameter.
pub fn check_sum_of_parts(parts: &[Part]) -> Result<(), ParamError> {
    for (i, axis) in ["D_x", "D_y", "D_z"].iter().enumerate() {
        let axis_parts: Vec<(&str, f64, f64)> = parts
            .iter()
            .map(|p| (p.names[i].as_str(), p.values[i], p.bound[i]))
            .collect();
        params::finite_sum(&axis_parts, |sum| {
            format!(
                "the bounds of the parts of {axis} (sinusoid and gust, turbulence, table) sum to {} N.m, which overflows",
                number(sum)
            )
        })?;
    }
    Ok(())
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
        assert_eq!(
            wind.validate().unwrap_err().to_string(),
            "'D_z_omega' = inf rejected: not a finite number"
        );
        wind = Wind::paper_simulation();
        wind.gust.duration = 0.0;
        assert_eq!(
            wind.validate().unwrap_err().to_string(),
            "'gust_duration' = 0 rejected: must be > 0"
        );
    }

    /// The values, each accepted before and failing later: now refused, by name.
    #[test]
    fn coefficients_whose_torque_is_not_finite_over_the_time_domain_are_refused() {
        let refused = |f: &dyn Fn(&mut Wind)| {
            let mut wind = Wind::paper_simulation();
            f(&mut wind);
            wind.validate().unwrap_err().to_string()
        };
        // NaN by t = 1e6 s: omega*t overflows.
        assert_eq!(
            refused(&|w| w.axes[0].omega = 1e308),
            "'D_x_omega' = 1e308 rejected: omega*t reaches 1e317 rad over |t| <= 1000000000 s, more than the \
             10000000000000 rad at which sin still resolves its argument (|omega| <= 10000 rad/s)"
                .replace("1e317", "inf")
        );
        assert!(refused(&|w| w.axes[1].omega = -1e308)
            .starts_with("'D_y_omega' = -1e308 rejected: omega*t reaches inf rad"));
        assert!(refused(&|w| w.axes[2].omega = 1.0001e4)
            .starts_with("'D_z_omega' = 10001 rejected: omega*t reaches 10001000000000 rad"));
        assert!(refused(&|w| w.axes[0].phase = 2e13).starts_with("'D_x_phase' = 20000000000000 rejected: more than"));
        // inf at t = 0.45 s: offset + gust overflows.
        assert_eq!(
            refused(&|w| {
                w.axes[0].gust = 1e308;
                w.axes[0].offset = 1e308;
            }),
            "'D_x_offset' = 1e308 rejected: |D_x| would reach |offset| + |amplitude| + |gust| = inf N.m, which overflows"
        );
        assert!(refused(&|w| {
            w.axes[1].gust = 1.5e308;
            w.axes[1].amplitude = -1e308;
        })
        .starts_with("'D_y_gust' = 1.5e308 rejected: |D_y| would reach"));
        assert_eq!(
            refused(&|w| w.gust.duration = 1e308),
            "'gust_duration' = 1e308 rejected: 2*pi*(t - gust_start) overflows during the gust"
        );
        // The largest accepted frequency, and large but summable parts, pass.
        let mut wind = Wind::paper_simulation();
        wind.axes[0].omega = -1e4;
        wind.axes[0].gust = 8e307;
        wind.axes[0].offset = -8e307;
        assert!(wind.validate().is_ok());
    }

    #[test]
    fn the_sum_of_the_parts_must_be_finite() {
        let part = |name: &str, x: f64| Part {
            names: std::array::from_fn(|_| name.to_owned()),
            values: [x; 3],
            bound: [0.0, x, 0.0],
        };
        assert!(check_sum_of_parts(&[part("a", 1e308), part("b", 7e307)]).is_ok());
        assert_eq!(
            check_sum_of_parts(&[part("a", 1e308), part("b", 9e307)])
                .unwrap_err()
                .to_string(),
            "'a' = 1e308 rejected: the bounds of the parts of D_y (sinusoid and gust, turbulence, table) sum to \
             inf N.m, which overflows"
        );
    }
}
