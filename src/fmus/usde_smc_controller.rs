//! Adapter of the `UsdeSmcController` FMU: the USDE-based SMC with the DHRL, eqs. (5), (9), (13), (18), (20).
//!
//! Sampled-data semantics (design.md §3): the torque M is a direct-feedthrough function of the current
//! inputs (measurement and command at t) and the USDE filter states, so a master reads M right after
//! setting the inputs, with no extra delay. `fmi2DoStep(t, h)` then advances the USDE filters over
//! [t, t + h) with those inputs and that M. The filters are initialised at the measurement present at
//! the first communication point (x₂ᶠ(0) = x₂(0)), not at whatever the inputs held during initialisation.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use super::table::{identity, row, variables, KGM2, NM, PARAMETER, PER_S, POSITIVE, RAD, RAD_S, RAD_S2, S, UNBOUNDED};
use crate::fmi2::contract::{Access, CoSimModel, Environment, ModelError, Restored, Start, Variable, Warnings};
use crate::model::controller::{Controller, ControllerKind};
use crate::model::defaults;
use crate::model::kinematics::wrap_angle;
use crate::model::params;
use crate::model::plant::AttitudeState;
use crate::model::reaching_law::ReachingLaw;
use crate::model::smc::{Command, ControlError, ControlOutput, GainUnits, SmcParams};

/// Parameters, inputs, outputs and the controller state of the `UsdeSmcController` FMU.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct UsdeSmcController {
    // Parameters (Table 1 and I*).
    a: f64,
    b: f64,
    k1: [f64; 3],
    k2: [f64; 3],
    k3: [f64; 3],
    mu: [f64; 3],
    k: f64,
    inertia_nominal: [f64; 3],
    gain_units: i32,
    /// Structural parameter: which controller runs ([`ControllerKind::code`]).
    controller: i32,
    // Inputs.
    attitude: [f64; 3],
    omega: [f64; 3],
    x_d: [f64; 3],
    x_d_dot: [f64; 3],
    x_d_ddot: [f64; 3],
    // Outputs of the last evaluation.
    out: ControlOutput,
    // The controller, built at the end of initialisation.
    ctrl: Option<Controller>,
    /// False until the first `fmi2DoStep`: until then the USDE is re-initialised at the current measurement.
    primed: bool,
    /// Whether the attitude errors are taken the shortest way round, in (−π, π].
    wrap_angle_errors: bool,
}

impl UsdeSmcController {
    fn params(&self) -> Result<SmcParams, ModelError> {
        let units = match self.gain_units {
            0 => GainUnits::Rad,
            1 => GainUnits::Deg,
            other => {
                return Err(ModelError::Error(format!(
                    "invalid parameter: gain_units = {other} must be 0 (gains act on errors in rad) or 1 (in deg)"
                )))
            }
        };
        let law = |i: usize| ReachingLaw::Dhrl {
            a: self.a,
            b: self.b,
            k1: self.k1[i],
            k2: self.k2[i],
        };
        Ok(SmcParams {
            reaching: [law(0), law(1), law(2)],
            k3: self.k3,
            mu: self.mu,
            k: self.k,
            inertia_nominal: Matrix3::from_diagonal(&Vector3::from(self.inertia_nominal)),
            units,
        })
    }

    fn kind(&self) -> Result<ControllerKind, ModelError> {
        ControllerKind::from_code(self.controller).ok_or_else(|| {
            ModelError::Error(format!(
                "invalid parameter: controller = {} must be one of {}",
                self.controller,
                ControllerKind::ALL
                    .map(|k| format!("{} ({})", k.code(), k.name()))
                    .join(", ")
            ))
        })
    }

    fn measurement(&self) -> AttitudeState {
        AttitudeState {
            attitude: Vector3::from(self.attitude),
            omega: Vector3::from(self.omega),
        }
    }

    /// The command the law sees. With `wrap_angle_errors`, an angle command more than π away from
    /// the measurement is moved by whole turns to the measurement's side (so e = x₁ − x₁ᵈ is the
    /// shortest way round, in (−π, π]); a command within π is passed as it is, bit for bit.
    fn command(&self) -> Command {
        let mut x_d = self.x_d;
        if self.wrap_angle_errors {
            for (x_d, x) in x_d.iter_mut().zip(self.attitude) {
                let e = x - *x_d;
                if e.abs() > std::f64::consts::PI {
                    *x_d = x - wrap_angle(e);
                }
            }
        }
        Command {
            x_d: Vector3::from(x_d),
            x_d_dot: Vector3::from(self.x_d_dot),
            x_d_ddot: Vector3::from(self.x_d_ddot),
        }
    }
}

variables! {
static VARIABLES: [Variable<UsdeSmcController>; 51] = [
    // Inputs: measurement (x_1 = Theta, Omega) and command x_1^d with its derivatives.
    input(["phi", "theta", "psi"], 0, [0.0; 3], RAD, [UNBOUNDED; 3],
        ["Measured roll angle phi, x_11", "Measured pitch angle theta, x_12 (|theta| < 89 deg, Assumption 1)",
         "Measured yaw angle psi, x_13"],
        attitude),
    input(["p", "q", "r"], 3, [0.0; 3], RAD_S, [UNBOUNDED; 3],
        ["Measured body rate p, Omega_1", "Measured body rate q, Omega_2", "Measured body rate r, Omega_3"],
        omega),
    input(["phi_ref", "theta_ref", "psi_ref"], 6, [0.0; 3], RAD, [UNBOUNDED; 3],
        ["Roll command x_11^d", "Pitch command x_12^d", "Yaw command x_13^d"],
        x_d),
    input(["phi_ref_dot", "theta_ref_dot", "psi_ref_dot"], 9, [0.0; 3], RAD_S, [UNBOUNDED; 3],
        ["Roll command rate dx_11^d/dt", "Pitch command rate dx_12^d/dt", "Yaw command rate dx_13^d/dt"],
        x_d_dot),
    input(["phi_ref_ddot", "theta_ref_ddot", "psi_ref_ddot"], 12, [0.0; 3], RAD_S2, [UNBOUNDED; 3],
        ["Roll command acceleration d2x_11^d/dt2, eq. (20)", "Pitch command acceleration d2x_12^d/dt2, eq. (20)",
         "Yaw command acceleration d2x_13^d/dt2, eq. (20)"],
        x_d_ddot),
    // Outputs: torque M = I* W^-1 tau and diagnostics.
    output(["M_x", "M_y", "M_z"], 100, NM,
        ["Control torque M_1 = (I* W^-1 tau)_1, body x", "Control torque M_2 = (I* W^-1 tau)_2, body y",
         "Control torque M_3 = (I* W^-1 tau)_3, body z"],
        out.m),
    output(["G_hat_1", "G_hat_2", "G_hat_3"], 103, RAD_S2,
        ["USDE estimate G_hat_1 of the lumped disturbance, eq. (9)", "USDE estimate G_hat_2 of the lumped disturbance, eq. (9)",
         "USDE estimate G_hat_3 of the lumped disturbance, eq. (9)"],
        out.g_hat),
    output(["s_1", "s_2", "s_3"], 106, RAD_S,
        ["Sliding variable s_1 = de_1/dt + mu_1 e_1, eq. (18)", "Sliding variable s_2 = de_2/dt + mu_2 e_2, eq. (18)",
         "Sliding variable s_3 = de_3/dt + mu_3 e_3, eq. (18)"],
        out.s),
    output(["e_1", "e_2", "e_3"], 109, RAD,
        ["Tracking error e_1 = x_11 - x_11^d", "Tracking error e_2 = x_12 - x_12^d", "Tracking error e_3 = x_13 - x_13^d"],
        out.e),
    output(["tau_1", "tau_2", "tau_3"], 112, RAD_S2,
        ["Virtual control tau_1 of eq. (20)", "Virtual control tau_2 of eq. (20)", "Virtual control tau_3 of eq. (20)"],
        out.tau),
    // Parameters: Table 1 of the paper and I*.
    parameter("a", 200, defaults::A, None, POSITIVE, "DHRL tanh slope a, eq. (13) (Table 1: 3)", a),
    parameter("b", 201, defaults::B, None, POSITIVE, "DHRL cosh slope b, eq. (13) (Table 1: 0.1)", b),
    parameter(["k1_1", "k1_2", "k1_3"], 202, defaults::K1, None, [POSITIVE; 3],
        ["DHRL gain k_11, eq. (13) (Table 1: 2.5)", "DHRL gain k_12, eq. (13) (Table 1: 2.5)",
         "DHRL gain k_13, eq. (13) (Table 1: 4)"],
        k1),
    parameter(["k2_1", "k2_2", "k2_3"], 205, defaults::K2, None, [POSITIVE; 3],
        ["DHRL gain k_21, eq. (13) (Table 1: 2)", "DHRL gain k_22, eq. (13) (Table 1: 2)",
         "DHRL gain k_23, eq. (13) (Table 1: 3)"],
        k2),
    parameter(["k3_1", "k3_2", "k3_3"], 208, defaults::K3, None, [POSITIVE; 3],
        ["Linear SMC gain k_31, eq. (20) (Table 1: 1; Theorem 3 needs > 0.5)",
         "Linear SMC gain k_32, eq. (20) (Table 1: 1; Theorem 3 needs > 0.5)",
         "Linear SMC gain k_33, eq. (20) (Table 1: 1.5; Theorem 3 needs > 0.5)"],
        k3),
    parameter(["mu_1", "mu_2", "mu_3"], 211, defaults::MU, PER_S, [POSITIVE; 3],
        ["Sliding surface slope mu_1, eq. (18) (Table 1: 2)", "Sliding surface slope mu_2, eq. (18) (Table 1: 2)",
         "Sliding surface slope mu_3, eq. (18) (Table 1: 2)"],
        mu),
    parameter("k", 214, defaults::K, S, POSITIVE,
        "USDE filter time constant k, eq. (5) (Table 1: 0.05; Theorem 3 needs k < 1)", k),
    parameter(["I_xx_nom", "I_yy_nom", "I_zz_nom"], 215, defaults::INERTIA_NOMINAL, KGM2, [POSITIVE; 3],
        ["Nominal inertia I*_x (Section IV-A: 0.23)", "Nominal inertia I*_y (Section IV-A: 0.21)",
         "Nominal inertia I*_z (Section IV-A: 0.39)"],
        inertia_nominal),
    integer("gain_units", 218, GainUnits::Rad.code(),
        "Unit in which the gains act on the errors: 0 = rad (e in rad, s in rad/s), 1 = deg (e in deg, s in deg/s); the paper does not say",
        gain_units),
    integer("controller", 219, 0,
        "Structural parameter, which controller runs: 0 = the paper's USDE-based SMC with the DHRL; baselines with their \
         tuned gains (src/model): 1 = CNTSMC with a sliding-mode observer, 2 = CNTSMC with a super-twisting observer, \
         3 = the SMC with an RBF-NN estimator, 4 = PX4-style cascade PID, 5 = INDI (uses k and I_nom)",
        controller),
    row("wrap_angle_errors", 220,
        "Take each attitude error e = x - x_ref the shortest way round, in (-pi, pi] (a yaw command of +179 deg at -179 deg \
         is 2 deg away, not 358 deg); false: the raw difference, as in the paper",
        PARAMETER, Some(Start::Boolean(true)), None,
        Access::Boolean { get: |m| m.wrap_angle_errors, set: Some(|m, v| m.wrap_angle_errors = v) }),
];
}

impl CoSimModel for UsdeSmcController {
    identity!(
        "UsdeSmcController",
        "{c0f5e6a3-71d2-4b8e-9a4c-3e2d1f0b7a65}",
        "USDE-based continuous sliding mode attitude controller with a double hyperbolic reaching law (eqs. 5, 9, 13, 18, 20)",
        direct_feedthrough: true,
        table: VARIABLES
    );

    fn exit_initialization(&mut self, env: &Environment) -> Result<Warnings, ModelError> {
        let params = self.params()?;
        let kind = self.kind()?;
        let (ctrl, warnings) = Controller::new(kind, params, &self.measurement())
            .map_err(|e| ModelError::Error(format!("invalid parameter: {e}")))?;
        self.ctrl = Some(ctrl);
        self.primed = false;
        self.update_outputs(env.start_time)?;
        Ok(warnings.iter().map(|w| w.to_string()).collect())
    }

    type Outputs = ControlOutput;

    fn save_outputs(&self) -> ControlOutput {
        self.out
    }

    fn restore_outputs(&mut self, saved: ControlOutput) {
        self.out = saved;
    }

    fn update_outputs(&mut self, _t: f64) -> Result<(), ModelError> {
        let (meas, cmd) = (self.measurement(), self.command());
        let Some(ctrl) = self.ctrl.as_ref() else {
            // Before initialisation ends there is no controller yet: outputs stay at zero.
            return Ok(());
        };
        // Until the first step the filters follow the measurement: they are evaluated as if
        // re-initialised there (`do_step` then re-initialises them for real). Only `out` is written.
        let out = if self.primed {
            ctrl.output(&meas, &cmd)
        } else {
            let mut fresh = ctrl.clone();
            fresh.reset(&meas);
            fresh.output(&meas, &cmd)
        };
        self.out = out.map_err(|e: ControlError| ModelError::Error(e.to_string()))?;
        Ok(())
    }

    fn validate_state(&self, restored: Restored) -> Result<(), String> {
        if restored.outputs_current {
            let out = &self.out;
            for (name, v) in [
                ("M", out.m),
                ("tau", out.tau),
                ("s", out.s),
                ("e", out.e),
                ("G_hat", out.g_hat),
                ("x2", out.x2),
            ] {
                params::restored::finite(&format!("output {name}"), v.iter())?;
            }
        }
        let Some(ctrl) = &self.ctrl else {
            return if restored.initialized {
                Err("controller: missing in a state past initialisation".into())
            } else {
                Ok(())
            };
        };
        let kind = self.kind().map_err(|e| e.to_string())?;
        let params = self.params().map_err(|e| e.to_string())?;
        let (expected, _) =
            Controller::new(kind, params, &self.measurement()).map_err(|e| format!("invalid parameter: {e}"))?;
        ctrl.check_restored(&expected).map_err(|e| format!("controller: {e}"))
    }

    /// A communication step longer than the USDE filter constant k is warned about (once, at the
    /// first step). The exact discretisation e^(-h/k) of eq. (5) is stable for every h, so this is
    /// advice, not an error: the estimate G_hat then moves most of the way to the disturbance within
    /// one sample and acts as a one-step-delayed difference quotient rather than the low-pass filter
    /// of eq. (5) (the paper's Euler form would even need h < 2k). The design range, k = 0.05 s with
    /// h in [0.1 ms, 10 ms], gives h/k <= 0.2.
    fn check_step(&self, _t: f64, h: f64) -> Result<Warnings, String> {
        Ok(if !self.primed && h > self.k {
            vec![format!(
                "communication step h = {h} s is longer than the USDE filter constant k = {} s: the disturbance \
                 estimate G_hat degrades to a one-step-delayed difference quotient (stable, but less robust; \
                 use h <= k/5; reported once, at the first step)",
                self.k
            )]
        } else {
            Vec::new()
        })
    }

    /// Advances the filters over [t, t + h) with the torque `out` holds: the runtime has evaluated
    /// it at the current inputs (CoSimModel's contract), so it is not evaluated a second time here.
    fn do_step(&mut self, _t: f64, h: f64) -> Result<(), ModelError> {
        let meas = self.measurement();
        let ctrl = self
            .ctrl
            .as_mut()
            .ok_or_else(|| ModelError::Error("controller not initialised".into()))?;
        if !self.primed {
            // x₂ᶠ(0) = x₂(0) at the first communication point, as `out` was evaluated.
            ctrl.reset(&meas);
        }
        ctrl.advance(&meas, &self.out, h)
            .map_err(|e| ModelError::Error(e.to_string()))?;
        self.primed = true;
        Ok(())
    }
}
