//! A typed scenario → the canonical closed loop of design.md §3 on our two FMUs: every scenario
//! field set on its FMU parameter, plant outputs → (noisy) controller inputs, controller M → plant,
//! and the command and the disturbance as named external signals.

use std::path::Path;

use nalgebra::Vector3;

use super::params;
use crate::cosim::master::{Master, Recording};
use crate::cosim::slave::Slave;
use crate::cosim::CosimError;
use crate::model::reference::command_at;
use crate::model::scenario::Scenario;
use crate::model::smc::Command;

/// Instance names used in the master (and in `"instance.variable"` paths).
pub const PLANT: &str = "plant";
pub const CONTROLLER: &str = "controller";

/// The measurement: plant outputs, controller inputs of the same name, in the noise's draw order.
pub const MEASUREMENTS: [&str; 6] = ["phi", "theta", "psi", "p", "q", "r"];
/// Controller inputs of the command x₁ᵈ, ẋ₁ᵈ, ẍ₁ᵈ, per axis.
const COMMAND: [[&str; 3]; 3] = [
    ["phi_ref", "theta_ref", "psi_ref"],
    ["phi_ref_dot", "theta_ref_dot", "psi_ref_dot"],
    ["phi_ref_ddot", "theta_ref_ddot", "psi_ref_ddot"],
];
/// Controller outputs → plant inputs.
pub const TORQUES: [&str; 3] = ["M_x", "M_y", "M_z"];
/// Plant inputs of the disturbance torque.
pub const DISTURBANCES: [&str; 3] = ["D_x", "D_y", "D_z"];
/// Controller outputs recorded besides M.
const DIAGNOSTICS: [&str; 12] = [
    "G_hat_1", "G_hat_2", "G_hat_3", "s_1", "s_2", "s_3", "e_1", "e_2", "e_3", "tau_1", "tau_2", "tau_3",
];

/// Which external signal of the master each loop input is.
#[derive(Debug, Clone, Copy)]
struct Externals {
    x_d: [usize; 3],
    x_d_dot: [usize; 3],
    x_d_ddot: [usize; 3],
    d: [usize; 3],
}

impl Externals {
    /// Writes the command and the disturbance torque D [N·m] into the master's external values.
    fn write(&self, c: &Command, d: &Vector3<f64>, out: &mut [f64]) {
        for i in 0..3 {
            out[self.x_d[i]] = c.x_d[i];
            out[self.x_d_dot[i]] = c.x_d_dot[i];
            out[self.x_d_ddot[i]] = c.x_d_ddot[i];
            out[self.d[i]] = d[i];
        }
    }
}

/// The two FMUs wired for one scenario.
pub struct LoopWiring {
    pub master: Master,
    externals: Externals,
}

fn set_all(m: &mut Master, inst: &str, table: &[params::Param], scn: &Scenario) -> Result<(), CosimError> {
    for p in table {
        let v = (p.get)(scn)
            .ok_or_else(|| CosimError::Wiring(format!("{inst}.{} cannot express the scenario's value", p.name)))?;
        m.slave_mut(inst)?.set_by_name(&p.name, v)?;
    }
    Ok(())
}

/// Loads both FMUs, sets every parameter from `scn` and wires the canonical closed loop of design.md §3.
pub fn build_master(scn: &Scenario, plant_fmu: &Path, controller_fmu: &Path) -> Result<LoopWiring, CosimError> {
    let mut m = Master::new();
    m.add(Slave::load(plant_fmu, PLANT)?);
    m.add(Slave::load(controller_fmu, CONTROLLER)?);
    set_all(&mut m, PLANT, &params::plant(), scn)?;
    set_all(&mut m, CONTROLLER, &params::controller(), scn)?;
    m.slave_mut(CONTROLLER)?
        .set_by_name("gain_units", scn.controller.units.code() as f64)?;
    let std = scn.noise.map_or([0.0; 6], |n| n.channel_std());
    if let Some(n) = &scn.noise {
        m.seed(n.seed);
    }
    for (name, std) in MEASUREMENTS.iter().zip(std) {
        m.connect_noisy(&format!("{PLANT}.{name}"), &format!("{CONTROLLER}.{name}"), std)?;
    }
    let mut command = [[0; 3]; 3];
    for (slots, names) in command.iter_mut().zip(COMMAND) {
        for (slot, name) in slots.iter_mut().zip(names) {
            *slot = m.external(&format!("{CONTROLLER}.{name}"))?;
        }
    }
    let mut d = [0; 3];
    for (slot, name) in d.iter_mut().zip(DISTURBANCES) {
        *slot = m.external(&format!("{PLANT}.{name}"))?;
    }
    for name in TORQUES {
        m.connect(&format!("{CONTROLLER}.{name}"), &format!("{PLANT}.{name}"))?;
    }
    let recorded = MEASUREMENTS
        .iter()
        .map(|n| (PLANT, *n))
        .chain(COMMAND[0].iter().map(|n| (CONTROLLER, *n)))
        .chain(TORQUES.iter().map(|n| (CONTROLLER, *n)))
        .chain(DISTURBANCES.iter().map(|n| (PLANT, *n)))
        .chain(DIAGNOSTICS.iter().map(|n| (CONTROLLER, *n)));
    for (inst, name) in recorded {
        m.record(&format!("{inst}.{name}"), name)?;
    }
    let [x_d, x_d_dot, x_d_ddot] = command;
    Ok(LoopWiring {
        master: m,
        externals: Externals {
            x_d,
            x_d_dot,
            x_d_ddot,
            d,
        },
    })
}

impl LoopWiring {
    /// Runs `scn` from t = 0 with the disturbance torque scaled by `d_scale`; `progress(n)` after each step.
    pub fn run(&mut self, scn: &Scenario, d_scale: f64, progress: impl FnMut(usize)) -> Result<Recording, CosimError> {
        let ext = self.externals;
        let inputs = |t: f64, out: &mut [f64]| {
            ext.write(&command_at(&scn.command, t), &(scn.disturbance.at(t) * d_scale), out);
        };
        self.master.run(0.0, scn.step, scn.n_steps(), inputs, progress)
    }
}
