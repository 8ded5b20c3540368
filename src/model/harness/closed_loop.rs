//! The library closed loop: plant (1) + USDE-SMC (18)–(20) + disturbance, sampled with a zero-order hold.
//!
//! At each sample t_n = n·h (computed as n·h, never accumulated): measure Θ, Ω → evaluate the control law
//! with the command at t_n → hold M and D(t_n) → advance the plant and the USDE over [t_n, t_n + h).
//! This is the canonical step of design.md §3, so the FMU path must reproduce it exactly.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::noise::NoisySensor;
use crate::model::controller::Controller;
use crate::model::metrics::{axis_metrics, AxisMetrics};
use crate::model::params::{ParamError, ParamWarning};
use crate::model::plant::{AttitudePlant, AttitudeState, PlantError};
use crate::model::reference::command_at;
use crate::model::smc::{Command, ControlError, ControlOutput};

/// The loop's inputs, where they are defined (re-exported for the loop's callers).
pub use super::{
    noise::MeasurementNoise,
    scenario::{GainSwitch, Scenario},
};

/// One sample of the closed loop, all SI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    pub t: f64,
    /// Plant state at t.
    pub state: AttitudeState,
    /// What the controller measured at t (the state plus noise, if any).
    pub measured: AttitudeState,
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
    let (plant, mut measure) = setup(scn)?;
    let first = measure(&scn.initial);
    let (ctrl, warnings) = Controller::new(scn.controller_kind, scn.controller.clone(), &first)?;
    run_loop(scn, plant, ctrl, warnings, first, measure)
}

/// Runs the scenario's closed loop with a controller built by the caller (e.g. with non-default
/// gains); `scn.controller_kind` is ignored, `scn.controller.inertia_nominal` is used for G.
pub fn run_with(scn: &Scenario, mut ctrl: Controller) -> Result<Trace, LoopError> {
    let (plant, mut measure) = setup(scn)?;
    let first = measure(&scn.initial);
    ctrl.reset(&first);
    run_loop(scn, plant, ctrl, Vec::new(), first, measure)
}

/// The plant and the measurement function (state plus seeded noise, if any).
fn setup(scn: &Scenario) -> Result<(AttitudePlant, impl FnMut(&AttitudeState) -> AttitudeState), LoopError> {
    let plant = AttitudePlant::new(scn.plant_inertia, scn.initial, scn.plant_max_substep)
        .map_err(|source| LoopError::Plant { t: 0.0, source })?;
    let mut sensor = scn.noise.as_ref().map(NoisySensor::new);
    let measure = move |state: &AttitudeState| match sensor.as_mut() {
        None => *state,
        Some(sensor) => sensor.measure(state),
    };
    Ok((plant, measure))
}

fn run_loop(
    scn: &Scenario,
    mut plant: AttitudePlant,
    mut ctrl: Controller,
    mut warnings: Vec<ParamWarning>,
    first: AttitudeState,
    mut measure: impl FnMut(&AttitudeState) -> AttitudeState,
) -> Result<Trace, LoopError> {
    let n = scn.n_steps();
    let mut samples = Vec::with_capacity(n);
    let mut measured = first;
    let mut switches = scn.gain_schedule.iter().peekable();
    for i in 0..n {
        let t = i as f64 * scn.step;
        let state = plant.state;
        if i > 0 {
            measured = measure(&state);
        }
        while let Some(switch) = switches.next_if(|s| s.at < t + 0.5 * scn.step) {
            warnings.extend(ctrl.retune(&switch.gains)?);
        }
        let command = command_at(&scn.command, t);
        let control = ctrl
            .output(&measured, &command)
            .map_err(|source| LoopError::Control { t, source })?;
        let d = scn.disturbance.at(t);
        let g = plant
            .lumped_disturbance(&control.m, &d, &scn.controller.inertia_nominal)
            .map_err(|source| LoopError::Plant { t, source })?;
        samples.push(Sample {
            t,
            state,
            measured,
            command,
            control,
            d,
            g,
        });
        plant
            .step(scn.step, &control.m, &d)
            .map_err(|source| LoopError::Plant { t, source })?;
        ctrl.advance(&measured, &control, scn.step)?;
    }
    Ok(Trace {
        samples,
        step: scn.step,
        warnings,
    })
}
