//! The library closed loop: plant (1) + USDE-SMC (18)–(20) + disturbance, sampled with a zero-order hold.
//!
//! At each sample t_n = n·h (computed as n·h, never accumulated): measure Θ, Ω → evaluate the control law
//! with the command at t_n → hold M and D(t_n) → advance the plant and the USDE over [t_n, t_n + h).
//! This is the canonical step of design.md §3, so the FMU path must reproduce it exactly.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::controller::{Controller, ControllerKind};
use super::disturbance;
use super::metrics::{axis_metrics, AxisMetrics};
use super::params::{ParamError, ParamWarning};
use super::plant::{AttitudePlant, AttitudeState, PlantError};
use super::reference::{self, command_at, value_at, Signal3};
use super::smc::{Command, ControlError, ControlOutput, GainUnits, SmcParams};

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
    /// Which controller runs (the paper's scheme by default).
    #[serde(default)]
    pub controller_kind: ControllerKind,
    /// Controller parameters: Table 1 and I* (the baselines take I*, the unit convention and k from here).
    pub controller: SmcParams,
    /// Additive Gaussian measurement noise (seeded), if any.
    #[serde(default)]
    pub noise: Option<MeasurementNoise>,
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
            controller_kind: ControllerKind::UsdeSmc,
            controller,
            noise: None,
            step: 1e-3,
            duration: 60.0,
        }
    }

    /// Number of samples (steps) of the run.
    pub fn n_steps(&self) -> usize {
        (self.duration / self.step).round() as usize
    }
}

/// Seeded white Gaussian noise added to the measurement the controller sees (the plant is unaffected).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MeasurementNoise {
    pub seed: u64,
    /// Standard deviation on Θ [rad] and on Ω [rad/s], per sample.
    pub attitude_std: f64,
    pub rate_std: f64,
}

/// A small, fast, seeded generator of standard normal samples (xorshift64* + Box–Muller), so the
/// library needs no RNG dependency and runs are reproducible across platforms.
#[derive(Debug, Clone)]
struct Gaussian {
    state: u64,
    spare: Option<f64>,
}

impl Gaussian {
    fn new(seed: u64) -> Self {
        Self {
            state: seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1,
            spare: None,
        }
    }

    fn uniform(&mut self) -> f64 {
        self.state ^= self.state >> 12;
        self.state ^= self.state << 25;
        self.state ^= self.state >> 27;
        let x = self.state.wrapping_mul(0x2545_F491_4F6C_DD1D);
        ((x >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    fn sample(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let (u1, u2) = (self.uniform(), self.uniform());
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (2.0 * std::f64::consts::PI * u2).sin_cos();
        self.spare = Some(r * s);
        r * c
    }
}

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
    let mut noise = scn.noise.map(|n| (n, Gaussian::new(n.seed)));
    let measure = move |state: &AttitudeState| match noise.as_mut() {
        None => *state,
        Some((n, g)) => AttitudeState {
            attitude: state.attitude + Vector3::from_fn(|_, _| n.attitude_std * g.sample()),
            omega: state.omega + Vector3::from_fn(|_, _| n.rate_std * g.sample()),
        },
    };
    Ok((plant, measure))
}

fn run_loop(
    scn: &Scenario,
    mut plant: AttitudePlant,
    mut ctrl: Controller,
    warnings: Vec<ParamWarning>,
    first: AttitudeState,
    mut measure: impl FnMut(&AttitudeState) -> AttitudeState,
) -> Result<Trace, LoopError> {
    let n = scn.n_steps();
    let mut samples = Vec::with_capacity(n);
    let mut measured = first;
    for i in 0..n {
        let t = i as f64 * scn.step;
        let state = plant.state;
        if i > 0 {
            measured = measure(&state);
        }
        let command = command_at(&scn.command, t);
        let control = ctrl
            .output(&measured, &command)
            .map_err(|source| LoopError::Control { t, source })?;
        let d = value_at(&scn.disturbance, t);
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaussian_samples_have_unit_variance_and_are_seeded() {
        let mut g = Gaussian::new(7);
        let x: Vec<f64> = (0..200_000).map(|_| g.sample()).collect();
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / x.len() as f64;
        assert!(mean.abs() < 0.01 && (var - 1.0).abs() < 0.01, "mean {mean}, var {var}");
        let mut again = Gaussian::new(7);
        assert_eq!(again.sample(), x[0]);
        assert_ne!(Gaussian::new(8).sample(), x[0]);
    }
}
