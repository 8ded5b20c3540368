//! The one typed scenario: everything a closed loop needs, all SI. The library loop runs it directly;
//! the co-simulation side reads it from a TOML file and sets it on the FMUs, so both paths run the
//! same numbers.

use nalgebra::{Matrix3, Vector3};

use super::noise::MeasurementNoise;
use super::time_table::TimeTable;
use crate::model::controller::ControllerKind;
use crate::model::defaults;
use crate::model::disturbance;
use crate::model::reference::{self, value_at, Signal3};
use crate::model::smc::{GainUnits, SmcParams};
use crate::model::state::AttitudeState;

/// Where a three-axis signal (e.g. the disturbance torque D) comes from. A signal computed by another
/// FMU is the co-simulation's business: it is wired there and has no variant here.
#[derive(Debug, Clone, PartialEq)]
pub enum Signal3Source {
    /// Closed-form signals, one per axis.
    Analytic(Signal3),
    /// A played CSV time table.
    Table(TimeTable),
}

impl Signal3Source {
    /// The value at time t.
    pub fn at(&self, t: f64) -> Vector3<f64> {
        match self {
            Signal3Source::Analytic(s) => value_at(s, t),
            Signal3Source::Table(tab) => tab.at(t),
        }
    }
}

/// A switch of the controller's gains at time `at` [s]: from the sample nearest to `at` on, the
/// controller runs with the gains (reaching law, k3, mu, k) of `gains` ([`Controller::retune`]).
///
/// [`Controller::retune`]: crate::model::controller::Controller::retune
#[derive(Debug, Clone, PartialEq)]
pub struct GainSwitch {
    pub at: f64,
    pub gains: SmcParams,
}

/// Everything needed to run one closed loop.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    pub name: String,
    pub description: String,
    /// True inertia I = I* + ΔI of the plant [kg·m²].
    pub plant_inertia: Matrix3<f64>,
    /// Largest plant integration substep [s].
    pub plant_max_substep: f64,
    /// Initial attitude and rates.
    pub initial: AttitudeState,
    /// Attitude command x₁ᵈ per axis [rad].
    pub command: Signal3,
    /// Disturbance torque D [N·m].
    pub disturbance: Signal3Source,
    /// Which controller runs (the paper's scheme by default).
    pub controller_kind: ControllerKind,
    /// Controller parameters: Table 1 and I* (the baselines take I*, the unit convention and k from here).
    pub controller: SmcParams,
    /// Gain switches during the run, in time order (a tuning as an FMI master does it between two
    /// steps; empty for the paper's scenarios).
    pub gain_schedule: Vec<GainSwitch>,
    /// Additive Gaussian measurement noise (seeded), if on.
    pub noise: Option<MeasurementNoise>,
    /// Sample (communication) step h [s].
    pub step: f64,
    /// Run length [s].
    pub duration: f64,
}

impl Scenario {
    /// Section IV-A exactly: I* and ΔI, Θ(0) = (5, 5, 35)°, Ω(0) = 0 ([`defaults`]),
    /// x₁ᵈ = [10·sin 0.3t, 10·cos 0.3t, 40]°, D(t) as printed, Table 1 gains, h = 1 ms, 60 s.
    pub fn paper_simulation(units: GainUnits) -> Self {
        Self {
            name: "paper-simulation".into(),
            description: "Section IV-A".into(),
            plant_inertia: Matrix3::from_diagonal(&Vector3::from(defaults::INERTIA_TRUE)),
            plant_max_substep: defaults::STEP,
            initial: AttitudeState {
                attitude: Vector3::from(defaults::ATTITUDE_0),
                omega: Vector3::from(defaults::OMEGA_0),
            },
            command: reference::paper_simulation_command(),
            disturbance: Signal3Source::Analytic(disturbance::paper_simulation()),
            controller_kind: ControllerKind::UsdeSmc,
            controller: SmcParams::table1(units),
            gain_schedule: Vec::new(),
            noise: None,
            step: defaults::STEP,
            duration: defaults::DURATION,
        }
    }

    /// Number of samples (steps) of the run.
    pub fn n_steps(&self) -> usize {
        (self.duration / self.step).round() as usize
    }
}
