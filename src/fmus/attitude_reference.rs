//! Adapter of the `AttitudeReference` FMU: the attitude command x₁ᵈ(t) with its first and second
//! derivatives in closed form ([`crate::model::command_generator`]), per axis a sinusoid plus a
//! prefiltered step. No inputs; its outputs are exactly the controller's command inputs, so a master
//! wires them by name. Defaults: the paper's Section IV-A command. The outputs at a communication
//! point t are the command at t (the runtime hands the model its time); a step has nothing to do.
//!
//! Domain: every parameter has a physical range, declared as min/max (inclusive; ωn > 0 is said in
//! its description): |offset|, |amplitude|, |step height|, |phase| ≤ 1e3 rad, |ω| ≤ 1e4 rad/s,
//! 0 < ωn ≤ 1e4 rad/s, |step time| ≤ 1e9 s. Inside them, and with the model's derived checks at
//! initialisation ([`CommandAxis::validate`]: ω·t, ωn·τ, H·ωn², the sums of the parts), the
//! outputs stay finite over the time domain |t| ≤ 1e9 s ([`crate::model::external::TIME_DOMAIN`]).

use serde::{Deserialize, Serialize};

use super::table::{
    identity, variables, ANGLE_RANGE, FREQUENCY_RANGE, POSITIVE_FREQUENCY_RANGE, RAD, RAD_S, RAD_S2, S, TIME_RANGE,
};
use crate::fmi::contract::{CoSimModel, Environment, ModelError, Restored, Warnings};
use crate::model::command_generator::{CommandAxis, PrefilteredStep};
use crate::model::defaults;
use crate::model::reference::Sinusoids;

/// Default natural frequency ωn of the step prefilter [rad/s]: a step settles to 1 % in about
/// 6.6/ωn = 1.3 s.
pub const STEP_OMEGA_N: f64 = 5.0;

/// Parameters, time and outputs of the `AttitudeReference` FMU (per axis φ, θ, ψ).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct AttitudeReference {
    sinusoid: Sinusoids,
    step_time: [f64; 3],
    step_height: [f64; 3],
    step_omega_n: [f64; 3],
    /// x₁ᵈ, ẋ₁ᵈ, ẍ₁ᵈ.
    x: [f64; 3],
    x_dot: [f64; 3],
    x_ddot: [f64; 3],
}

impl AttitudeReference {
    fn axis(&self, i: usize) -> CommandAxis {
        let s = &self.sinusoid;
        CommandAxis {
            offset: s.offset[i],
            amplitude: s.amplitude[i],
            omega: s.omega[i],
            phase: s.phase[i],
            step: PrefilteredStep {
                time: self.step_time[i],
                height: self.step_height[i],
                omega_n: self.step_omega_n[i],
            },
        }
    }

    fn validate(&self) -> Result<(), String> {
        for (i, name) in ["phi_ref", "theta_ref", "psi_ref"].iter().enumerate() {
            self.axis(i).validate(name).map_err(|e| e.to_string())?;
        }
        Ok(())
    }
}

/// No step by default: step time 0, height 0.
const NO_STEP: [f64; 3] = [0.0; 3];

variables! {
static VARIABLES: [Variable<AttitudeReference>; 30] = [
    output(["phi_ref", "theta_ref", "psi_ref"], 0, RAD,
        ["Roll command phi_ref(t)", "Pitch command theta_ref(t)", "Yaw command psi_ref(t)"], x),
    output(["phi_ref_dot", "theta_ref_dot", "psi_ref_dot"], 3, RAD_S,
        ["d(phi_ref)/dt, closed form", "d(theta_ref)/dt, closed form", "d(psi_ref)/dt, closed form"], x_dot),
    output(["phi_ref_ddot", "theta_ref_ddot", "psi_ref_ddot"], 6, RAD_S2,
        ["d2(phi_ref)/dt2, closed form", "d2(theta_ref)/dt2, closed form", "d2(psi_ref)/dt2, closed form"], x_ddot),
    parameter(["phi_ref_offset", "theta_ref_offset", "psi_ref_offset"], 100, defaults::COMMAND_OFFSET, RAD,
        [ANGLE_RANGE; 3],
        ["Constant part of phi_ref (paper: 0; |.| <= 1e3 rad)", "Constant part of theta_ref (paper: 0; |.| <= 1e3 rad)",
         "Constant part of psi_ref (paper: 40 deg; |.| <= 1e3 rad)"],
        sinusoid.offset),
    parameter(["phi_ref_amplitude", "theta_ref_amplitude", "psi_ref_amplitude"], 103, defaults::COMMAND_AMPLITUDE, RAD,
        [ANGLE_RANGE; 3],
        ["Amplitude of the sinusoid amplitude*sin(omega*t + phase) in phi_ref (paper: 10 deg; |.| <= 1e3 rad)",
         "Amplitude of the sinusoid in theta_ref (paper: 10 deg; |.| <= 1e3 rad)",
         "Amplitude of the sinusoid in psi_ref (paper: 0; |.| <= 1e3 rad)"],
        sinusoid.amplitude),
    parameter(["phi_ref_omega", "theta_ref_omega", "psi_ref_omega"], 106, defaults::COMMAND_OMEGA, RAD_S,
        [FREQUENCY_RANGE; 3],
        ["Angular frequency of the sinusoid in phi_ref (paper: 0.3; |.| <= 1e4 rad/s: omega*t resolved over |t| <= 1e9 s)",
         "Angular frequency of the sinusoid in theta_ref (paper: 0.3; |.| <= 1e4 rad/s)",
         "Angular frequency of the sinusoid in psi_ref (|.| <= 1e4 rad/s)"],
        sinusoid.omega),
    parameter(["phi_ref_phase", "theta_ref_phase", "psi_ref_phase"], 109, defaults::COMMAND_PHASE, RAD,
        [ANGLE_RANGE; 3],
        ["Phase of the sinusoid in phi_ref (|.| <= 1e3 rad)", "Phase of the sinusoid in theta_ref (paper: pi/2, a cosine; |.| <= 1e3 rad)",
         "Phase of the sinusoid in psi_ref (|.| <= 1e3 rad)"],
        sinusoid.phase),
    parameter(["phi_ref_step_time", "theta_ref_step_time", "psi_ref_step_time"], 112, NO_STEP, S, [TIME_RANGE; 3],
        ["Time of the step in phi_ref (|.| <= 1e9 s, the time domain)", "Time of the step in theta_ref (|.| <= 1e9 s)",
         "Time of the step in psi_ref (|.| <= 1e9 s)"],
        step_time),
    parameter(["phi_ref_step_height", "theta_ref_step_height", "psi_ref_step_height"], 115, NO_STEP, RAD, [ANGLE_RANGE; 3],
        ["Height H of the step in phi_ref (0: none; |.| <= 1e3 rad), shaped H*(1 - (1 + wn*tau)*exp(-wn*tau)), tau = t - step_time >= 0",
         "Height H of the step in theta_ref (0: none; |.| <= 1e3 rad), shaped like phi_ref's",
         "Height H of the step in psi_ref (0: none; |.| <= 1e3 rad), shaped like phi_ref's"],
        step_height),
    parameter(["phi_ref_step_omega_n", "theta_ref_step_omega_n", "psi_ref_step_omega_n"], 118, [STEP_OMEGA_N; 3], RAD_S,
        [POSITIVE_FREQUENCY_RANGE; 3],
        ["Natural frequency wn (> 0, <= 1e4 rad/s) of the critically damped prefilter of the step in phi_ref",
         "Natural frequency wn (> 0, <= 1e4 rad/s) of the step prefilter in theta_ref",
         "Natural frequency wn (> 0, <= 1e4 rad/s) of the step prefilter in psi_ref"],
        step_omega_n),
];
}

impl CoSimModel for AttitudeReference {
    identity!(
        "AttitudeReference",
        "{6f1d3a2e-9c4b-4e7a-8d15-2b7c0e9a4f31}",
        "Attitude command phi_ref, theta_ref, psi_ref (a sinusoid plus a prefiltered step per axis) with closed-form first and second derivatives; finite outputs over the time domain |t| <= 1e9 s",
        direct_feedthrough: false,
        table: VARIABLES
    );
    /// The outputs are functions of time (FMI 3.0 lists `time` in their dependencies).
    const OUTPUTS_DEPEND_ON_TIME: bool = true;

    fn exit_initialization(&mut self, _env: &Environment) -> Result<Warnings, ModelError> {
        self.validate()
            .map_err(|e| ModelError::Error(format!("invalid parameter: {e}")))?;
        Ok(Vec::new())
    }

    type Outputs = [[f64; 3]; 3];

    fn save_outputs(&self) -> Self::Outputs {
        [self.x, self.x_dot, self.x_ddot]
    }

    fn restore_outputs(&mut self, [x, x_dot, x_ddot]: Self::Outputs) {
        (self.x, self.x_dot, self.x_ddot) = (x, x_dot, x_ddot);
    }

    fn update_outputs(&mut self, t: f64) -> Result<(), ModelError> {
        for i in 0..3 {
            (self.x[i], self.x_dot[i], self.x_ddot[i]) = self.axis(i).eval(t);
        }
        Ok(())
    }

    fn do_step(&mut self, _t: f64, _h: f64) -> Result<(), ModelError> {
        Ok(())
    }

    /// Past initialisation the parameters are valid: they were checked then and are fixed.
    fn validate_snapshot(&self, restored: Restored) -> Result<(), String> {
        if restored.initialized {
            self.validate()?;
        }
        Ok(())
    }
}
