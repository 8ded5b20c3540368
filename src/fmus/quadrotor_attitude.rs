//! Adapter of the `QuadrotorAttitude` FMU: the rigid-body attitude plant of eq. (1).
//!
//! Inputs M (control torque) and D (disturbance torque) are held over each communication step;
//! `fmi2DoStep(t, h)` integrates exactly to t + h with RK4 substeps no longer than `h_max`, at most
//! [`MAX_SUBSTEPS`](crate::model::plant::MAX_SUBSTEPS) of them per step (so h ≤ 100 s at the default h_max = 1 ms; a longer step is refused
//! with fmi2Error before anything changes). Outputs are the states Θ and Ω: no direct feedthrough.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use super::table::{bounded, input, output, parameter};
use crate::fmi2::model::{CoSimModel, Environment, ModelError, Restored, Unit, Variable, Warnings};
use crate::model::kinematics::THETA_LIMIT;
use crate::model::plant::{AttitudePlant, AttitudeState, PlantError, MIN_SUBSTEP};

/// Parameters, inputs and the plant state of the `QuadrotorAttitude` FMU.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct QuadrotorAttitude {
    /// True inertia I = I* + ΔI: [I_xx, I_yy, I_zz, I_xy, I_xz, I_yz] [kg·m²].
    inertia: [f64; 6],
    /// Θ(0) [rad].
    attitude_0: [f64; 3],
    /// Ω(0) [rad/s].
    omega_0: [f64; 3],
    /// Largest RK4 substep [s].
    h_max: f64,
    /// Control torque M [N·m].
    m: [f64; 3],
    /// Disturbance torque D [N·m].
    d: [f64; 3],
    /// Outputs Θ, Ω.
    outputs: AttitudeState,
    /// The plant, built at the end of initialisation.
    plant: Option<AttitudePlant>,
}

impl QuadrotorAttitude {
    fn inertia_matrix(&self) -> Matrix3<f64> {
        let [xx, yy, zz, xy, xz, yz] = self.inertia;
        Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz)
    }

    fn initial_state(&self) -> AttitudeState {
        AttitudeState {
            attitude: Vector3::from(self.attitude_0),
            omega: Vector3::from(self.omega_0),
        }
    }
}

const RAD: Option<Unit> = Some(Unit::Rad);
const RAD_S: Option<Unit> = Some(Unit::RadPerS);
const NM: Option<Unit> = Some(Unit::NewtonMetre);
const KGM2: Option<Unit> = Some(Unit::KgM2);

type Q = QuadrotorAttitude;

static VARIABLES: [Variable<Q>; 25] = [
    // Outputs: Θ and Ω of eq. (1).
    output("phi", 0, RAD, "Roll angle phi, Theta_1 of eq. (1)", |m| {
        m.outputs.attitude.x
    }),
    output("theta", 1, RAD, "Pitch angle theta, Theta_2 of eq. (1)", |m| {
        m.outputs.attitude.y
    }),
    output("psi", 2, RAD, "Yaw angle psi, Theta_3 of eq. (1)", |m| {
        m.outputs.attitude.z
    }),
    output("p", 3, RAD_S, "Body roll rate p, Omega_1 of eq. (1)", |m| {
        m.outputs.omega.x
    }),
    output("q", 4, RAD_S, "Body pitch rate q, Omega_2 of eq. (1)", |m| {
        m.outputs.omega.y
    }),
    output("r", 5, RAD_S, "Body yaw rate r, Omega_3 of eq. (1)", |m| {
        m.outputs.omega.z
    }),
    // Inputs: M and D of eq. (1), body frame.
    input(
        "M_x",
        10,
        0.0,
        NM,
        "Control torque M_1 about body x, eq. (1)",
        |m| m.m[0],
        |m, v| m.m[0] = v,
    ),
    input(
        "M_y",
        11,
        0.0,
        NM,
        "Control torque M_2 about body y, eq. (1)",
        |m| m.m[1],
        |m, v| m.m[1] = v,
    ),
    input(
        "M_z",
        12,
        0.0,
        NM,
        "Control torque M_3 about body z, eq. (1)",
        |m| m.m[2],
        |m, v| m.m[2] = v,
    ),
    input(
        "D_x",
        13,
        0.0,
        NM,
        "Disturbance torque D_1 about body x, eq. (1)",
        |m| m.d[0],
        |m, v| m.d[0] = v,
    ),
    input(
        "D_y",
        14,
        0.0,
        NM,
        "Disturbance torque D_2 about body y, eq. (1)",
        |m| m.d[1],
        |m, v| m.d[1] = v,
    ),
    input(
        "D_z",
        15,
        0.0,
        NM,
        "Disturbance torque D_3 about body z, eq. (1)",
        |m| m.d[2],
        |m, v| m.d[2] = v,
    ),
    // Parameters: true inertia I = I* + Delta I (Section IV-A: I* = diag(0.23, 0.21, 0.39), Delta I =
    // diag(0.032, -0.032, 0.096)) and the initial state.
    bounded(
        parameter(
            "I_xx",
            100,
            0.262,
            KGM2,
            "True inertia I_xx = I*_x + Delta I_x (Section IV-A)",
            |m| m.inertia[0],
            |m, v| m.inertia[0] = v,
        ),
        Some(0.0),
        None,
    ),
    bounded(
        parameter(
            "I_yy",
            101,
            0.178,
            KGM2,
            "True inertia I_yy = I*_y + Delta I_y (Section IV-A)",
            |m| m.inertia[1],
            |m, v| m.inertia[1] = v,
        ),
        Some(0.0),
        None,
    ),
    bounded(
        parameter(
            "I_zz",
            102,
            0.486,
            KGM2,
            "True inertia I_zz = I*_z + Delta I_z (Section IV-A)",
            |m| m.inertia[2],
            |m, v| m.inertia[2] = v,
        ),
        Some(0.0),
        None,
    ),
    parameter(
        "I_xy",
        103,
        0.0,
        KGM2,
        "Product of inertia I_xy of the true inertia I (0: principal axes)",
        |m| m.inertia[3],
        |m, v| m.inertia[3] = v,
    ),
    parameter(
        "I_xz",
        104,
        0.0,
        KGM2,
        "Product of inertia I_xz of the true inertia I (0: principal axes)",
        |m| m.inertia[4],
        |m, v| m.inertia[4] = v,
    ),
    parameter(
        "I_yz",
        105,
        0.0,
        KGM2,
        "Product of inertia I_yz of the true inertia I (0: principal axes)",
        |m| m.inertia[5],
        |m, v| m.inertia[5] = v,
    ),
    parameter(
        "phi_0",
        110,
        0.087_266_462_599_716_48,
        RAD,
        "Initial roll angle phi(0), Theta(0) of Section IV-A (5 deg)",
        |m| m.attitude_0[0],
        |m, v| m.attitude_0[0] = v,
    ),
    bounded(
        parameter(
            "theta_0",
            111,
            0.087_266_462_599_716_48,
            RAD,
            "Initial pitch angle theta(0), Theta(0) of Section IV-A (5 deg); |theta| < 89 deg",
            |m| m.attitude_0[1],
            |m, v| m.attitude_0[1] = v,
        ),
        Some(-THETA_LIMIT),
        Some(THETA_LIMIT),
    ),
    parameter(
        "psi_0",
        112,
        0.610_865_238_198_015_3,
        RAD,
        "Initial yaw angle psi(0), Theta(0) of Section IV-A (35 deg)",
        |m| m.attitude_0[2],
        |m, v| m.attitude_0[2] = v,
    ),
    parameter(
        "p_0",
        113,
        0.0,
        RAD_S,
        "Initial body rate p(0), Omega(0) of Section IV-A",
        |m| m.omega_0[0],
        |m, v| m.omega_0[0] = v,
    ),
    parameter(
        "q_0",
        114,
        0.0,
        RAD_S,
        "Initial body rate q(0), Omega(0) of Section IV-A",
        |m| m.omega_0[1],
        |m, v| m.omega_0[1] = v,
    ),
    parameter(
        "r_0",
        115,
        0.0,
        RAD_S,
        "Initial body rate r(0), Omega(0) of Section IV-A",
        |m| m.omega_0[2],
        |m, v| m.omega_0[2] = v,
    ),
    bounded(
        parameter(
            "h_max",
            120,
            1e-3,
            Some(Unit::S),
            "Largest internal RK4 substep (at least 1e-6 s); a communication step h is split into ceil(h/h_max) equal substeps, at most 100000 per step (so h <= 100000*h_max)",
            |m| m.h_max,
            |m, v| m.h_max = v,
        ),
        Some(MIN_SUBSTEP),
        None,
    ),
];

impl CoSimModel for QuadrotorAttitude {
    const MODEL_IDENTIFIER: &'static str = "QuadrotorAttitude";
    const GUID: &'static str = "{2ec3cc6b-7e1a-49b5-ba1f-d5b15649cbc5}";
    const DESCRIPTION: &'static str =
        "Quadrotor rigid-body attitude dynamics, eq. (1) of 'USDE-based Continuous Sliding Mode Control for Quadrotor Attitude Regulation'";
    const DIRECT_FEEDTHROUGH: bool = false;

    fn variables() -> &'static [Variable<Self>] {
        &VARIABLES
    }

    fn exit_initialization(&mut self, _env: &Environment) -> Result<Warnings, ModelError> {
        let plant =
            AttitudePlant::new(self.inertia_matrix(), self.initial_state(), self.h_max).map_err(|e| match e {
                PlantError::Param(p) => ModelError::Error(format!("invalid parameter: {p}")),
                other => ModelError::Error(format!("invalid initial state: {other}")),
            })?;
        self.outputs = plant.state;
        self.plant = Some(plant);
        Ok(Vec::new())
    }

    type Outputs = AttitudeState;

    fn save_outputs(&self) -> AttitudeState {
        self.outputs
    }

    fn restore_outputs(&mut self, saved: AttitudeState) {
        self.outputs = saved;
    }

    fn update_outputs(&mut self) -> Result<(), ModelError> {
        self.outputs = match &self.plant {
            Some(plant) => plant.state,
            None => self.initial_state(),
        };
        Ok(())
    }

    /// Refuses a step that would need more than [`MAX_SUBSTEPS`](crate::model::plant::MAX_SUBSTEPS) RK4 substeps.
    fn check_step(&self, _t: f64, h: f64) -> Result<Warnings, String> {
        match &self.plant {
            Some(plant) => plant.substeps(h).map(|_| Vec::new()).map_err(|e| e.to_string()),
            None => Ok(Vec::new()),
        }
    }

    fn validate_state(&self, restored: Restored) -> Result<(), String> {
        match &self.plant {
            Some(plant) => plant
                .check_restored(self.inertia_matrix(), self.h_max)
                .map_err(|e| format!("plant: {e}")),
            None if restored.initialized => Err("plant: missing in a state past initialisation".into()),
            None => Ok(()),
        }
    }

    fn do_step(&mut self, _t: f64, h: f64) -> Result<(), ModelError> {
        let plant = self
            .plant
            .as_mut()
            .ok_or_else(|| ModelError::Error("plant not initialised".into()))?;
        plant
            .step(h, &Vector3::from(self.m), &Vector3::from(self.d))
            .map_err(|e| match e {
                PlantError::GimbalLock { .. } => ModelError::Discard(e.to_string()),
                other => ModelError::Error(other.to_string()),
            })?;
        self.outputs = plant.state;
        Ok(())
    }
}
