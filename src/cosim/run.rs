//! Runs a scenario through the FMUs and derives what the main command reports.

use std::path::Path;

use nalgebra::{Matrix3, Vector3};

use super::master::Recording;
use super::scenario::{build_master, externals, GainUnitsSpec, Scenario, CONTROLLER, PLANT};
use super::CosimError;
use crate::model::metrics::{axis_metrics, AxisMetrics};
use crate::model::plant::{AttitudePlant, AttitudeState};

/// One run of a scenario for one gain-unit convention.
pub struct RunResult {
    pub units: GainUnitsSpec,
    pub recording: Recording,
    pub metrics: [AxisMetrics; 3],
    /// The true lumped disturbance G of eq. (2) at each sample (from the recorded states, M and D),
    /// for comparison with the USDE's Ĝ.
    pub g_true: Vec<[f64; 3]>,
}

/// Runs `scn` with gain units `units` through the FMUs in `fmu_dir`; `progress(n)` after each step.
pub fn run(
    scn: &Scenario,
    fmu_dir: &Path,
    units: GainUnitsSpec,
    progress: impl FnMut(usize),
) -> Result<RunResult, CosimError> {
    let mut master = build_master(scn, fmu_dir, units)?;
    let command = scn.command_signals();
    let disturbance = scn.disturbance()?;
    let recording = master.run(
        0.0,
        scn.step(),
        scn.n_steps(),
        externals(&command, &disturbance),
        progress,
    )?;
    let col = |name: &str| {
        recording
            .column(name)
            .ok_or_else(|| CosimError::Wiring(format!("column {name} not recorded")))
    };
    let t = col("time")?;
    let metrics = {
        let e = [col("e_1")?, col("e_2")?, col("e_3")?];
        let m = [col("M_x")?, col("M_y")?, col("M_z")?];
        std::array::from_fn(|i| axis_metrics(&t, &e[i], &m[i], scn.step()))
    };
    // Inertias as set (or the FMUs' defaults) for the post-hoc G of eq. (2).
    let param = |m: &mut super::master::Master, inst: &str, name: &str, set: Option<f64>| -> Result<f64, CosimError> {
        match set {
            Some(v) => Ok(v),
            None => m
                .slave_mut(inst)?
                .var(name)?
                .start
                .ok_or_else(|| CosimError::Wiring(format!("{inst}.{name} has no start value"))),
        }
    };
    let plant_params = scn.plant_parameters();
    let mut inertia = [0.0; 6];
    for (k, name) in ["I_xx", "I_yy", "I_zz", "I_xy", "I_xz", "I_yz"].iter().enumerate() {
        inertia[k] = param(&mut master, PLANT, name, plant_params.get(*name).copied())?;
    }
    let mut nominal = [0.0; 3];
    for (k, name) in ["I_xx_nom", "I_yy_nom", "I_zz_nom"].iter().enumerate() {
        nominal[k] = param(&mut master, CONTROLLER, name, scn.controller.get(*name).copied())?;
    }
    let g_true = lumped_disturbance(&recording, inertia, nominal)?;
    Ok(RunResult {
        units,
        recording,
        metrics,
        g_true,
    })
}

fn lumped_disturbance(rec: &Recording, i: [f64; 6], nominal: [f64; 3]) -> Result<Vec<[f64; 3]>, CosimError> {
    let inertia = Matrix3::new(i[0], i[3], i[4], i[3], i[1], i[5], i[4], i[5], i[2]);
    let nominal = Matrix3::from_diagonal(&Vector3::from(nominal));
    let names = [
        "phi", "theta", "psi", "p", "q", "r", "M_x", "M_y", "M_z", "D_x", "D_y", "D_z",
    ];
    let cols: Vec<usize> = names
        .iter()
        .map(|n| {
            rec.columns
                .iter()
                .position(|c| c == n)
                .ok_or_else(|| CosimError::Wiring(format!("column {n} not recorded")))
        })
        .collect::<Result<_, _>>()?;
    let w = rec.columns.len();
    let mut plant =
        AttitudePlant::new(inertia, AttitudeState::default(), 1e-3).map_err(|e| CosimError::Wiring(e.to_string()))?;
    Ok(rec
        .data
        .chunks_exact(w)
        .map(|row| {
            let v = |k: usize| row[cols[k]];
            plant.state = AttitudeState {
                attitude: Vector3::new(v(0), v(1), v(2)),
                omega: Vector3::new(v(3), v(4), v(5)),
            };
            let m = Vector3::new(v(6), v(7), v(8));
            let d = Vector3::new(v(9), v(10), v(11));
            plant
                .lumped_disturbance(&m, &d, &nominal)
                .map(|g| [g.x, g.y, g.z])
                .unwrap_or([f64::NAN; 3])
        })
        .collect())
}
