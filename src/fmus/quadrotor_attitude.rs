//! Adapter of the `QuadrotorAttitude` FMU: the rigid-body attitude plant of eq. (1).
//!
//! Inputs M (control torque) and D (disturbance torque) are held over each communication step;
//! a step `DoStep(t, h)` integrates exactly to t + h with RK4 substeps no longer than `h_max`, at most
//! [`MAX_SUBSTEPS`](crate::model::plant::MAX_SUBSTEPS) of them per step (so h ≤ 100 s at the default
//! h_max = 1 ms; a longer step is refused with Error before anything changes). Outputs are the
//! states Θ and Ω: no direct feedthrough.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use super::table::{identity, variables, KGM2, NM, POSITIVE, RAD, RAD_S, S, UNBOUNDED};
use crate::fmi::contract::{CoSimModel, Environment, ModelError, Restored, Warnings};
use crate::model::defaults;
use crate::model::kinematics::THETA_LIMIT;
use crate::model::params::ParamError;
use crate::model::plant::{AttitudePlant, AttitudeState, PlantError, MIN_SUBSTEP};

/// Parameters, inputs and the plant state of the `QuadrotorAttitude` FMU.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct QuadrotorAttitude {
    /// True inertia I = I* + ΔI, principal moments [I_xx, I_yy, I_zz] [kg·m²].
    inertia: [f64; 3],
    /// Its products of inertia [I_xy, I_xz, I_yz] [kg·m²].
    products: [f64; 3],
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
        let ([xx, yy, zz], [xy, xz, yz]) = (self.inertia, self.products);
        Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz)
    }

    fn initial_state(&self) -> AttitudeState {
        AttitudeState {
            attitude: Vector3::from(self.attitude_0),
            omega: Vector3::from(self.omega_0),
        }
    }
}

variables! {
static VARIABLES: [Variable<QuadrotorAttitude>; 25] = [
    // Outputs: Θ and Ω of eq. (1).
    output(["phi", "theta", "psi"], 0, RAD,
        ["Roll angle phi, the last rotation of the Z-Y-X Euler sequence (about body x); continuous, never wrapped, \
          as integrators and plots want (Theta_1 of eq. 1)",
         "Pitch angle theta, about the once-rotated y axis; a step reaching |theta| = 89 deg is discarded (gimbal \
          lock) (Theta_2 of eq. 1)",
         "Yaw angle psi, about the Earth-fixed z axis; continuous, never wrapped (Theta_3 of eq. 1)"],
        outputs.attitude),
    output(["p", "q", "r"], 3, RAD_S,
        ["Angular rate about body x, roll rate p (Omega_1 of eq. 1)",
         "Angular rate about body y, pitch rate q (Omega_2 of eq. 1)",
         "Angular rate about body z, yaw rate r (Omega_3 of eq. 1)"],
        outputs.omega),
    // Inputs: M and D of eq. (1), body frame.
    input(["M_x", "M_y", "M_z"], 10, [0.0; 3], NM, [UNBOUNDED; 3],
        ["Control torque about body x, from the controller, held over the step (M_1 of eq. 1)",
         "Control torque about body y, from the controller, held over the step (M_2 of eq. 1)",
         "Control torque about body z, from the controller, held over the step (M_3 of eq. 1)"],
        m),
    input(["D_x", "D_y", "D_z"], 13, [0.0; 3], NM, [UNBOUNDED; 3],
        ["Disturbance torque about body x (wind, from your model), held over the step (D_1 of eq. 1)",
         "Disturbance torque about body y (wind, from your model), held over the step (D_2 of eq. 1)",
         "Disturbance torque about body z (wind, from your model), held over the step (D_3 of eq. 1)"],
        d),
    // Parameters: true inertia I = I* + Delta I (Section IV-A) and the initial state Theta(0), Omega(0).
    parameter(["I_xx", "I_yy", "I_zz"], 100, defaults::INERTIA_TRUE, KGM2, [POSITIVE; 3],
        ["Moment of inertia about body x of the simulated vehicle (> 0, and the tensor with the products of inertia \
          positive definite; the controller assumes its own, nominal, value). Default 0.262 = 0.23 + 0.032 (I*_x + Delta I_x, Section IV-A)",
         "Moment of inertia about body y (> 0). Default 0.178 = 0.21 - 0.032 (I*_y + Delta I_y, Section IV-A)",
         "Moment of inertia about body z (> 0). Default 0.486 = 0.39 + 0.096 (I*_z + Delta I_z, Section IV-A)"],
        inertia),
    parameter(["I_xy", "I_xz", "I_yz"], 103, [0.0; 3], KGM2, [UNBOUNDED; 3],
        ["Off-diagonal entry xy of the inertia tensor, with the tensor sign I_xy = -integral(x y dm) (flip the sign of \
          a CAD product of inertia); 0: principal axes",
         "Off-diagonal entry xz of the inertia tensor, I_xz = -integral(x z dm); 0: principal axes",
         "Off-diagonal entry yz of the inertia tensor, I_yz = -integral(y z dm); 0: principal axes"],
        products),
    parameter(["phi_0", "theta_0", "psi_0"], 110, defaults::ATTITUDE_0, RAD,
        [UNBOUNDED, (Some(-THETA_LIMIT), Some(THETA_LIMIT)), UNBOUNDED],
        ["Initial roll angle. Default 5 deg (Section IV-A)",
         "Initial pitch angle, |theta| < 89 deg. Default 5 deg (Section IV-A)",
         "Initial yaw angle. Default 35 deg (Section IV-A)"],
        attitude_0),
    parameter(["p_0", "q_0", "r_0"], 113, defaults::OMEGA_0, RAD_S, [UNBOUNDED; 3],
        ["Initial angular rate about body x. Default 0 (Section IV-A)",
         "Initial angular rate about body y. Default 0 (Section IV-A)",
         "Initial angular rate about body z. Default 0 (Section IV-A)"],
        omega_0),
    parameter("h_max", 120, defaults::STEP, S, (Some(MIN_SUBSTEP), None),
        "Largest internal RK4 substep (at least 1e-6 s); a communication step h is split into ceil(h/h_max) equal substeps, at most 100000 per step (so h <= 100000*h_max)",
        h_max),
];
}

impl CoSimModel for QuadrotorAttitude {
    identity!(
        "QuadrotorAttitude",
        "{7a94d2c1-5e3b-4f60-8b1d-9c2e4a6f0d83}",
        "Quadrotor rigid-body attitude dynamics, eq. (1) of 'USDE-based Continuous Sliding Mode Control for Quadrotor Attitude Regulation'",
        direct_feedthrough: false,
        table: VARIABLES
    );

    fn exit_initialization(&mut self, _env: &Environment) -> Result<Warnings, ModelError> {
        let plant =
            AttitudePlant::new(self.inertia_matrix(), self.initial_state(), self.h_max).map_err(|e| match e {
                PlantError::Param(ParamError::InertiaNotPositiveDefinite { .. }) => {
                    let ([xx, yy, zz], [xy, xz, yz]) = (self.inertia, self.products);
                    ModelError::Error(format!(
                        "invalid parameter: the inertia tensor of I_xx = {xx}, I_yy = {yy}, I_zz = {zz}, I_xy = {xy}, \
                         I_xz = {xz}, I_yz = {yz} is not positive definite"
                    ))
                }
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

    fn update_outputs(&mut self, _t: f64) -> Result<(), ModelError> {
        self.outputs = match &self.plant {
            Some(plant) => plant.state,
            None => self.initial_state(),
        };
        Ok(())
    }

    /// Θ and Ω start at Θ(0) and Ω(0): at initialisation each output depends on its initial-value
    /// parameter only, never on the inputs (so a master sees no algebraic loop with the controller).
    fn initial_dependencies(output: &str) -> Option<&'static [&'static str]> {
        Some(match output {
            "phi" => &["phi_0"],
            "theta" => &["theta_0"],
            "psi" => &["psi_0"],
            "p" => &["p_0"],
            "q" => &["q_0"],
            "r" => &["r_0"],
            _ => return None,
        })
    }

    /// Refuses a step that would need more than [`MAX_SUBSTEPS`](crate::model::plant::MAX_SUBSTEPS)
    /// RK4 substeps.
    fn check_step(&self, _t: f64, h: f64) -> Result<Warnings, String> {
        match &self.plant {
            Some(plant) => plant.substeps(h).map(|_| Vec::new()).map_err(|e| e.to_string()),
            None => Ok(Vec::new()),
        }
    }

    fn validate_snapshot(&self, restored: Restored) -> Result<(), String> {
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
