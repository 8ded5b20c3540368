//! Adapter of the `UsdeSmcController` FMU: the USDE-based SMC with the DHRL, eqs. (5), (9), (13), (18), (20).
//!
//! Sampled-data semantics (design.md §3): the torque M is a direct-feedthrough function of the current
//! inputs (measurement and command at t) and the USDE filter states, so a master reads M right after
//! setting the inputs, with no extra delay. a step `DoStep(t, h)` then advances the USDE filters over
//! [t, t + h) with those inputs and that M. The filters are initialised at the measurement present at
//! the first communication point (x₂ᶠ(0) = x₂(0)), not at whatever the inputs held during initialisation.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use super::table::{identity, row, variables, KGM2, NM, PARAMETER, PER_S, POSITIVE, RAD, RAD_S, RAD_S2, S, UNBOUNDED};
use crate::fmi::contract::{Access, CoSimModel, Environment, ModelError, Restored, Start, Warnings};
use crate::model::controller::{Controller, ControllerKind};
use crate::model::defaults;
use crate::model::kinematics::wrap_angle;
use crate::model::params;
use crate::model::plant::AttitudeState;
use crate::model::reaching_law::ReachingLaw;
use crate::model::smc::{Command, ControlError, ControlOutput, GainUnits, SmcParams};

/// The gains whose unit follows `gain_units` (stem, unit with gains on rad, on deg): FMI declares no
/// unit for them; their descriptions and the documentation page say both.
pub const GAIN_UNITS_OF: [(&str, &str, &str); 3] = [
    ("a", "s/rad", "s/deg"),
    ("b", "s/rad", "s/deg"),
    ("k1", "rad/s2", "deg/s2"),
];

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
    /// Which controller runs ([`ControllerKind::code`]); fixed for the run.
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
    /// False until the first step: until then the USDE is re-initialised at the current measurement.
    primed: bool,
    /// Whether the attitude errors are taken the shortest way round, in (−π, π].
    wrap_angle_errors: bool,
}

impl UsdeSmcController {
    /// The tunable gains away from their defaults that controller mode `kind` does not read
    /// ([`ControllerKind::gains_read`]), said at initialisation and at every tuning: set, but changing
    /// nothing.
    fn unread_gains_warning(&self, kind: ControllerKind) -> Option<String> {
        let read = kind.gains_read();
        let per_axis = |stem: &'static str, now: [f64; 3], default: [f64; 3]| {
            (0..3).map(move |i| (stem, format!("{stem}_{}", i + 1), now[i], default[i]))
        };
        let unread: Vec<String> = [
            ("a", "a".to_owned(), self.a, defaults::A),
            ("b", "b".to_owned(), self.b, defaults::B),
        ]
        .into_iter()
        .chain(per_axis("k1", self.k1, defaults::K1))
        .chain(per_axis("k2", self.k2, defaults::K2))
        .chain(per_axis("k3", self.k3, defaults::K3))
        .chain(per_axis("mu", self.mu, defaults::MU))
        .chain(std::iter::once(("k", "k".to_owned(), self.k, defaults::K)))
        .filter(|(stem, _, now, default)| !read.contains(stem) && now.to_bits() != default.to_bits())
        .map(|(_, name, ..)| name)
        .collect();
        (!unread.is_empty()).then(|| {
            format!(
                "controller mode {} ({}) does not read {}: the value{} set change{} nothing",
                kind.code(),
                kind.name(),
                unread.join(", "),
                if unread.len() > 1 { "s" } else { "" },
                if unread.len() > 1 { "" } else { "s" },
            )
        })
    }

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
        // The nominal inertia is diagonal: positive definite exactly when each moment is > 0, which
        // names the parameter at fault.
        for (name, moment) in ["I_xx_nom", "I_yy_nom", "I_zz_nom"]
            .into_iter()
            .zip(self.inertia_nominal)
        {
            params::positive(name, moment).map_err(|e| ModelError::Error(format!("invalid parameter: {e}")))?;
        }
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
        ["Measured roll angle phi: the last rotation of the ZYX Euler sequence, about body x (x_11)",
         "Measured pitch angle theta, about the once-rotated y axis; |theta| must stay below 89 deg, where the \
          Euler angles become singular (x_12, Assumption 1)",
         "Measured yaw angle psi, about the Earth-fixed z axis; any value, the error is taken the shortest way \
          round when wrap_angle_errors (x_13)"],
        attitude),
    input(["p", "q", "r"], 3, [0.0; 3], RAD_S, [UNBOUNDED; 3],
        ["Measured angular rate about body x, roll rate p (Omega_1)",
         "Measured angular rate about body y, pitch rate q (Omega_2)",
         "Measured angular rate about body z, yaw rate r (Omega_3)"],
        omega),
    input(["phi_ref", "theta_ref", "psi_ref"], 6, [0.0; 3], RAD, [UNBOUNDED; 3],
        ["Roll angle command (x_11^d)", "Pitch angle command (x_12^d)", "Yaw angle command (x_13^d)"],
        x_d),
    input(["phi_ref_dot", "theta_ref_dot", "psi_ref_dot"], 9, [0.0; 3], RAD_S, [UNBOUNDED; 3],
        ["Rate of the roll command, 0 for a constant command (dx_11^d/dt)",
         "Rate of the pitch command, 0 for a constant command (dx_12^d/dt)",
         "Rate of the yaw command, 0 for a constant command (dx_13^d/dt)"],
        x_d_dot),
    input(["phi_ref_ddot", "theta_ref_ddot", "psi_ref_ddot"], 12, [0.0; 3], RAD_S2, [UNBOUNDED; 3],
        ["Acceleration of the roll command, fed forward (d2x_11^d/dt2 of eq. 20)",
         "Acceleration of the pitch command, fed forward (d2x_12^d/dt2 of eq. 20)",
         "Acceleration of the yaw command, fed forward (d2x_13^d/dt2 of eq. 20)"],
        x_d_ddot),
    // Outputs: torque M = I* W^-1 tau and diagnostics.
    output(["M_x", "M_y", "M_z"], 100, NM,
        ["Control torque about body x, to apply to the plant: the nominal inertia times the commanded acceleration \
          (M_1 = (I* W^-1 tau)_1)",
         "Control torque about body y, to apply to the plant (M_2 = (I* W^-1 tau)_2)",
         "Control torque about body z, to apply to the plant (M_3 = (I* W^-1 tau)_3)"],
        out.m),
    output(["G_hat_1", "G_hat_2", "G_hat_3"], 103, RAD_S2,
        ["Estimated lumped disturbance of the roll axis: the Euler acceleration not explained by the control, from \
          model error, coupling and outside torques (USDE estimate G_hat_1, eq. 9)",
         "Estimated lumped disturbance of the pitch axis (USDE estimate G_hat_2, eq. 9)",
         "Estimated lumped disturbance of the yaw axis (USDE estimate G_hat_3, eq. 9)"],
        out.g_hat),
    output(["s_1", "s_2", "s_3"], 106, RAD_S,
        ["Sliding variable of the roll axis, de_1/dt + mu_1 e_1; the law drives it to 0 (eq. 18)",
         "Sliding variable of the pitch axis, de_2/dt + mu_2 e_2 (eq. 18)",
         "Sliding variable of the yaw axis, de_3/dt + mu_3 e_3 (eq. 18)"],
        out.s),
    output(["e_1", "e_2", "e_3"], 109, RAD,
        ["Roll tracking error phi - phi_ref, in (-pi, pi] when wrap_angle_errors",
         "Pitch tracking error theta - theta_ref, in (-pi, pi] when wrap_angle_errors",
         "Yaw tracking error psi - psi_ref, in (-pi, pi] when wrap_angle_errors"],
        out.e),
    output(["tau_1", "tau_2", "tau_3"], 112, RAD_S2,
        ["Commanded roll Euler acceleration (virtual control tau_1 of eq. 20)",
         "Commanded pitch Euler acceleration (virtual control tau_2 of eq. 20)",
         "Commanded yaw Euler acceleration (virtual control tau_3 of eq. 20)"],
        out.tau),
    // Gains (Table 1), tunable between steps. Units of a, b, k1 depend on gain_units, so they stay undeclared.
    tunable("a", 200, defaults::A, None, POSITIVE,
        "Slope of the reaching law's tanh term (> 0), how sharply the correction near the sliding surface saturates; \
         s/rad (gain_units = 0) or s/deg (1). Used by controller modes 0 and 3. Default 3 (a of eq. 13, Table 1)", a),
    tunable("b", 201, defaults::B, None, POSITIVE,
        "Slope of the reaching law's cosh term, how fast the correction far from the sliding surface grows; \
         s/rad (gain_units = 0) or s/deg (1). Used by controller modes 0 and 3. Default 0.1 (b of eq. 13, Table 1)", b),
    tunable(["k1_1", "k1_2", "k1_3"], 202, defaults::K1, None, [POSITIVE; 3],
        ["Roll reaching-law gain of the tanh term, dominant near the sliding surface; rad/s2 (gain_units = 0) or \
          deg/s2 (1). Used by controller modes 0 and 3. Default 2.5 (k_11 of eq. 13, Table 1)",
         "Pitch reaching-law gain of the tanh term; rad/s2 (gain_units = 0) or deg/s2 (1). Used by controller modes \
          0 and 3. Default 2.5 (k_12 of eq. 13, Table 1)",
         "Yaw reaching-law gain of the tanh term; rad/s2 (gain_units = 0) or deg/s2 (1). Used by controller modes \
          0 and 3. Default 4 (k_13 of eq. 13, Table 1)"],
        k1),
    tunable(["k2_1", "k2_2", "k2_3"], 205, defaults::K2, PER_S, [POSITIVE; 3],
        ["Roll reaching-law gain of the s cosh(b s) term (the odd form of eq. 13, -k2 s cosh(b s)), dominant far from the sliding surface. Used by \
          controller modes 0 and 3. Default 2 (k_21 of eq. 13, Table 1)",
         "Pitch reaching-law gain of the s cosh(b s) term. Used by controller modes 0 and 3. Default 2 \
          (k_22 of eq. 13, Table 1)",
         "Yaw reaching-law gain of the s cosh(b s) term. Used by controller modes 0 and 3. Default 3 \
          (k_23 of eq. 13, Table 1)"],
        k2),
    tunable(["k3_1", "k3_2", "k3_3"], 208, defaults::K3, PER_S, [POSITIVE; 3],
        ["Roll linear gain on the sliding variable; above 0.5 for the stability guarantee (a warning otherwise). \
          Used by controller modes 0 and 3. Default 1 (k_31 of eq. 20, Table 1; Theorem 3)",
         "Pitch linear gain on the sliding variable; above 0.5 for the stability guarantee. Used by controller \
          modes 0 and 3. Default 1 (k_32 of eq. 20, Table 1; Theorem 3)",
         "Yaw linear gain on the sliding variable; above 0.5 for the stability guarantee. Used by controller \
          modes 0 and 3. Default 1.5 (k_33 of eq. 20, Table 1; Theorem 3)"],
        k3),
    tunable(["mu_1", "mu_2", "mu_3"], 211, defaults::MU, PER_S, [POSITIVE; 3],
        ["Roll sliding-surface slope (> 0): on the surface the error decays like exp(-mu_1 t). Used by controller modes \
          0 and 3. Default 2 (mu_1 of eq. 18, Table 1)",
         "Pitch sliding-surface slope (> 0). Used by controller modes 0 and 3. Default 2 (mu_2 of eq. 18, Table 1)",
         "Yaw sliding-surface slope (> 0). Used by controller modes 0 and 3. Default 2 (mu_3 of eq. 18, Table 1)"],
        mu),
    tunable("k", 214, defaults::K, S, POSITIVE,
        "Time constant of the disturbance estimator's low-pass filters (> 0): smaller follows disturbances faster and \
         passes more noise; below 1 s for the stability guarantee (a warning otherwise), and the communication \
         step should not exceed it. Used by controller modes 0 and 5. Default 0.05 s (k of eq. 5, Table 1; Theorem 3)",
        k),
    // Fixed for the run.
    parameter(["I_xx_nom", "I_yy_nom", "I_zz_nom"], 215, defaults::INERTIA_NOMINAL, KGM2, [POSITIVE; 3],
        ["Nominal inertia about body x that the controller assumes (> 0; the plant's may differ). Used by every \
          controller mode. Default 0.23 (I*_x, Section IV-A)",
         "Nominal inertia about body y (> 0) that the controller assumes. Used by every controller mode. Default 0.21 \
          (I*_y, Section IV-A)",
         "Nominal inertia about body z (> 0) that the controller assumes. Used by every controller mode. Default 0.39 \
          (I*_z, Section IV-A)"],
        inertia_nominal),
    integer("gain_units", 218, GainUnits::Rad.code(),
        "Unit in which the gains act on the errors: 0 = rad (e in rad, s in rad/s), 1 = deg (e in deg, s in deg/s); \
         the paper does not say. Used by controller modes 0 and 3",
        gain_units),
    integer("controller", 219, 0,
        "Which controller runs, fixed for the run: 0 = the USDE-based sliding-mode controller (the paper's); \
         baselines with their own fixed gains: 1 = nonsingular terminal SMC with a sliding-mode observer, \
         2 = the same with a super-twisting observer, 3 = the paper's SMC with a neural-network estimator, \
         4 = PX4-style cascade PID, 5 = incremental nonlinear dynamic inversion (INDI)",
        controller),
    row("wrap_angle_errors", 220,
        "Take each attitude error e = x - x_ref the shortest way round, in (-pi, pi] (a yaw command of +179 deg at -179 deg \
         is 2 deg away, not 358 deg); false: the raw difference, as in the paper",
        PARAMETER, Some(Start::Boolean(true)), None,
        Access::Boolean(crate::place!(UsdeSmcController, wrap_angle_errors))),
];
}

impl CoSimModel for UsdeSmcController {
    identity!(
        "UsdeSmcController",
        "{7b1590d1-66c3-4d48-b18a-e6a8c493672e}",
        "USDE-based continuous sliding mode attitude controller with a double hyperbolic reaching law (eqs. 5, 9, 13, 18, 20)",
        direct_feedthrough: true,
        table: VARIABLES
    );

    fn unit_note(name: &str) -> Option<String> {
        let stem = name
            .split_once('_')
            .map_or(name, |(stem, axis)| if axis.len() == 1 { stem } else { name });
        GAIN_UNITS_OF
            .iter()
            .find(|(s, ..)| *s == stem)
            .map(|(_, rad, deg)| format!("{rad} (gain_units = 0) or {deg} (1)"))
    }

    fn exit_initialization(&mut self, env: &Environment) -> Result<Warnings, ModelError> {
        let params = self.params()?;
        let kind = self.kind()?;
        let (ctrl, warnings) = Controller::new(kind, params, &self.measurement())
            .map_err(|e| ModelError::Error(format!("invalid parameter: {e}")))?;
        self.ctrl = Some(ctrl);
        self.primed = false;
        self.update_outputs(env.start_time)?;
        let mut warnings: Warnings = warnings.iter().map(|w| w.to_string()).collect();
        warnings.extend(self.unread_gains_warning(kind));
        Ok(warnings)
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

    /// Tunable gains set between steps: the running controller switches to them, keeping its states
    /// ([`Controller::retune`]); invalid gains are refused (the runtime keeps the previous values).
    fn tuned(&mut self) -> Result<Warnings, String> {
        let params = self.params().map_err(|e| e.to_string())?;
        let kind = self.kind().map_err(|e| e.to_string())?;
        let Some(ctrl) = self.ctrl.as_mut() else {
            return Ok(Vec::new());
        };
        let mut warnings: Warnings = ctrl
            .retune(&params)
            .map_err(|e| format!("invalid parameter: {e}"))?
            .iter()
            .map(|w| w.to_string())
            .collect();
        warnings.extend(self.unread_gains_warning(kind));
        Ok(warnings)
    }

    fn validate_snapshot(&self, restored: Restored) -> Result<(), String> {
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

/// What the paper's closed loop (Section IV-A, gains in rad) does at a communication step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LoopBehaviour {
    /// Every attitude error stays within the 2° band over the last 30 s of the 60 s run.
    Tracks,
    /// Bounded, but an error leaves the 2° band (a sustained oscillation).
    LimitCycle,
    /// The loop fails (gimbal lock, the plant's discard) or an error exceeds 30°.
    Diverges,
}

impl LoopBehaviour {
    /// From the largest |e| [deg] over the last 30 s.
    pub fn classify(worst_error_deg: f64) -> Self {
        match worst_error_deg {
            e if e < 2.0 => LoopBehaviour::Tracks,
            e if e < 30.0 => LoopBehaviour::LimitCycle,
            _ => LoopBehaviour::Diverges,
        }
    }
}

/// One measured point of the step-size guidance in the FMU's documentation.
#[derive(Debug, Clone, Copy)]
pub struct StepLimit {
    /// Communication step [s].
    pub h: f64,
    /// Whether the controller gets the measurement of the previous communication point (a master
    /// that exchanges all values once per step) rather than the current one (design.md §3).
    pub one_step_delayed: bool,
    pub behaviour: LoopBehaviour,
}

/// Measured with the Rust master on the paper scenario (tests/step_limits.rs checks every entry):
/// the largest step that tracks and the first that does not, in both connection orders.
pub const STEP_LIMITS: [StepLimit; 6] = [
    StepLimit {
        h: 0.100,
        one_step_delayed: false,
        behaviour: LoopBehaviour::Tracks,
    },
    StepLimit {
        h: 0.150,
        one_step_delayed: false,
        behaviour: LoopBehaviour::LimitCycle,
    },
    StepLimit {
        h: 0.300,
        one_step_delayed: false,
        behaviour: LoopBehaviour::Diverges,
    },
    StepLimit {
        h: 0.025,
        one_step_delayed: true,
        behaviour: LoopBehaviour::Tracks,
    },
    StepLimit {
        h: 0.030,
        one_step_delayed: true,
        behaviour: LoopBehaviour::LimitCycle,
    },
    StepLimit {
        h: 0.040,
        one_step_delayed: true,
        behaviour: LoopBehaviour::Diverges,
    },
];
