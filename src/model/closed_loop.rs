//! The library closed loop: plant (1) + USDE-SMC (18)–(20) + disturbance, sampled with a zero-order hold.
//!
//! At each sample t_n = n·h (computed as n·h, never accumulated): measure Θ, Ω → evaluate the control law
//! with the command at t_n → hold M and D(t_n) → advance the plant and the USDE over [t_n, t_n + h).
//! This is the canonical step of design.md §3, so the FMU path must reproduce it exactly.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::disturbance;
use super::metrics::{axis_metrics, AxisMetrics};
use super::params::{ParamError, ParamWarning};
use super::plant::{AttitudePlant, AttitudeState, PlantError};
use super::reference::{self, command_at, value_at, Signal3};
use super::smc::{Command, ControlError, ControlOutput, GainUnits, SmcParams, UsdeSmc};

/// Everything needed to run one closed loop.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scenario {
    /// True inertia I = I* + ΔI of the plant [kg·m²].
    pub plant_inertia: Matrix3<f64>,
    /// Largest plant integration substep [s].
    pub plant_max_substep: f64,
    /// Initial attitude and rates.
    pub initial: AttitudeState,
    /// Attitude command per axis [rad].
    pub command: Signal3,
    /// Disturbance torque per axis [N·m].
    pub disturbance: Signal3,
    /// Controller parameters.
    pub controller: SmcParams,
    /// Sample (communication) step h [s].
    pub step: f64,
    /// Run length [s].
    pub duration: f64,
}

impl Scenario {
    /// Section IV-A exactly: I* = diag(0.23, 0.21, 0.39), ΔI = diag(0.032, −0.032, 0.096),
    /// Θ(0) = [5, 5, 35]°, Ω(0) = 0, x₁ᵈ = [10·sin 0.3t, 10·cos 0.3t, 40]°, D(t) as printed,
    /// Table 1 gains, h = 1 ms, 60 s.
    pub fn paper_simulation(units: GainUnits) -> Self {
        let controller = SmcParams::table1(units);
        let delta = Matrix3::from_diagonal(&Vector3::new(0.032, -0.032, 0.096));
        Self {
            plant_inertia: controller.inertia_nominal + delta,
            plant_max_substep: 1e-3,
            initial: AttitudeState {
                attitude: Vector3::new(5f64.to_radians(), 5f64.to_radians(), 35f64.to_radians()),
                omega: Vector3::zeros(),
            },
            command: reference::paper_simulation_command(),
            disturbance: disturbance::paper_simulation(),
            controller,
            step: 1e-3,
            duration: 60.0,
        }
    }

    /// Number of samples (steps) of the run.
    pub fn n_steps(&self) -> usize {
        (self.duration / self.step).round() as usize
    }
}

/// One sample of the closed loop, all SI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    pub t: f64,
    /// Plant state at t (the measurement).
    pub state: AttitudeState,
    pub command: Command,
    /// Controller outputs at t (held over [t, t + h)).
    pub control: ControlOutput,
    /// Disturbance torque D(t) [N·m] (held over [t, t + h)).
    pub d: Vector3<f64>,
    /// The true lumped disturbance G of eq. (2) at t, for comparison with Ĝ.
    pub g: Vector3<f64>,
}

/// Why a run stopped.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LoopError {
    #[error(transparent)]
    Param(#[from] ParamError),
    #[error("plant at t = {t} s: {source}")]
    Plant { t: f64, source: PlantError },
    #[error("controller at t = {t} s: {source}")]
    Control { t: f64, source: ControlError },
}

/// The result of a run: one sample per step (the torque of sample n is applied over [t_n, t_n + h)).
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    pub samples: Vec<Sample>,
    pub step: f64,
    pub warnings: Vec<ParamWarning>,
}

impl Trace {
    /// Table 2's indices for the three axes.
    pub fn metrics(&self) -> [AxisMetrics; 3] {
        let t: Vec<f64> = self.samples.iter().map(|s| s.t).collect();
        std::array::from_fn(|i| {
            let e: Vec<f64> = self.samples.iter().map(|s| s.control.e[i]).collect();
            let m: Vec<f64> = self.samples.iter().map(|s| s.control.m[i]).collect();
            axis_metrics(&t, &e, &m, self.step)
        })
    }
}

/// Runs the scenario's closed loop.
pub fn run(scn: &Scenario) -> Result<Trace, LoopError> {
    let mut plant = AttitudePlant::new(scn.plant_inertia, scn.initial, scn.plant_max_substep)
        .map_err(|source| LoopError::Plant { t: 0.0, source })?;
    let (mut ctrl, warnings) = UsdeSmc::new(scn.controller.clone(), &scn.initial)?;
    let n = scn.n_steps();
    let mut samples = Vec::with_capacity(n);
    for i in 0..n {
        let t = i as f64 * scn.step;
        let state = plant.state;
        let command = command_at(&scn.command, t);
        let control = ctrl
            .output(&state, &command)
            .map_err(|source| LoopError::Control { t, source })?;
        let d = value_at(&scn.disturbance, t);
        let g = plant
            .lumped_disturbance(&control.m, &d, &scn.controller.inertia_nominal)
            .map_err(|source| LoopError::Plant { t, source })?;
        samples.push(Sample {
            t,
            state,
            command,
            control,
            d,
            g,
        });
        plant
            .step(scn.step, &control.m, &d)
            .map_err(|source| LoopError::Plant { t, source })?;
        ctrl.advance(&control, scn.step)?;
    }
    Ok(Trace {
        samples,
        step: scn.step,
        warnings,
    })
}
