//! The floor of the closed-loop benches, shared by benches/closed_loop.rs and benches/c_reference.rs
//! (each includes this file with `#[path]`).

use quadrotor_fmu::model::closed_loop::Scenario;
use quadrotor_fmu::model::plant::AttitudePlant;
use quadrotor_fmu::model::reference::command_at;
use quadrotor_fmu::model::smc::UsdeSmc;

/// The closed loop of `closed_loop::run` without recording anything (and without the diagnostic G of
/// eq. 2): command, control law, disturbance, plant step, USDE update — nothing else. Returns Σ M_x so
/// that nothing is optimised away. Not inlined, so that callgrind can count it alone
/// (`--toggle-collect='*common::bare_loop*'`).
#[inline(never)]
pub fn bare_loop(scn: &Scenario) -> f64 {
    let mut plant = AttitudePlant::new(scn.plant_inertia, scn.initial, scn.plant_max_substep).unwrap();
    let (mut ctrl, _) = UsdeSmc::new(scn.controller.clone(), &scn.initial).unwrap();
    let mut acc = 0.0;
    for i in 0..scn.n_steps() {
        let t = i as f64 * scn.step;
        let out = ctrl.output(&plant.state, &command_at(&scn.command, t)).unwrap();
        plant.step(scn.step, &out.m, &scn.disturbance.at(t)).unwrap();
        ctrl.advance(&out, scn.step).unwrap();
        acc += out.m.x;
    }
    acc
}
