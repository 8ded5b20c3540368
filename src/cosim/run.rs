//! Runs a scenario through the FMUs and derives what the main command, batch runs and the tests report.

use std::path::Path;
use std::process::ExitCode;

use nalgebra::Vector3;

use super::master::Recording;
use super::scenario::{build_master_with, FmuSet, Record, ScenarioFile, Wiring};
use super::CosimError;
use crate::model::metrics::{axis_metrics, AxisMetrics};
use crate::model::plant::{AttitudePlant, AttitudeState};
use crate::model::scenario::Scenario;
use crate::model::smc::GainUnits;

/// One run of a scenario through the FMUs.
pub struct RunResult {
    /// The scenario as run (gain units, noise, inertia included).
    pub scenario: Scenario,
    pub recording: Recording,
    pub metrics: [AxisMetrics; 3],
}

impl RunResult {
    pub fn units(&self) -> GainUnits {
        self.scenario.controller.units
    }

    /// The true lumped disturbance G of eq. (2) at each sample (from the recorded states, M and D and
    /// the scenario's inertias), for comparison with the USDE's Ĝ.
    pub fn g_true(&self) -> Result<Vec<Vector3<f64>>, CosimError> {
        let cols = |names: [&str; 3]| -> Result<[Vec<f64>; 3], CosimError> {
            let mut out: [Vec<f64>; 3] = Default::default();
            for (o, n) in out.iter_mut().zip(names) {
                *o = column(&self.recording, n)?;
            }
            Ok(out)
        };
        let (att, rates) = (cols(["phi", "theta", "psi"])?, cols(["p", "q", "r"])?);
        let (m, d) = (cols(["M_x", "M_y", "M_z"])?, cols(["D_x", "D_y", "D_z"])?);
        let scn = &self.scenario;
        let mut plant = AttitudePlant::new(scn.plant_inertia, AttitudeState::default(), scn.plant_max_substep)
            .map_err(|e| CosimError::Wiring(e.to_string()))?;
        let at = |c: &[Vec<f64>; 3], n: usize| Vector3::new(c[0][n], c[1][n], c[2][n]);
        Ok((0..self.recording.rows())
            .map(|n| {
                plant.state = AttitudeState {
                    attitude: at(&att, n),
                    omega: at(&rates, n),
                };
                plant
                    .lumped_disturbance(&at(&m, n), &at(&d, n), &scn.controller.inertia_nominal)
                    .unwrap_or(Vector3::repeat(f64::NAN))
            })
            .collect())
    }
}

/// The recorded column `name`.
pub fn column(rec: &Recording, name: &str) -> Result<Vec<f64>, CosimError> {
    rec.column(name)
        .ok_or_else(|| CosimError::Wiring(format!("column {name} not recorded")))
}

/// Table 2's indices of a recording with sample step `step`.
pub fn recording_metrics(rec: &Recording, step: f64) -> Result<[AxisMetrics; 3], CosimError> {
    let t = column(rec, "time")?;
    let e = [column(rec, "e_1")?, column(rec, "e_2")?, column(rec, "e_3")?];
    let m = [column(rec, "M_x")?, column(rec, "M_y")?, column(rec, "M_z")?];
    Ok(std::array::from_fn(|i| axis_metrics(&t, &e[i], &m[i], step)))
}

/// Stems of the metric columns of batch and campaign outputs; the column is `<stem>_<axis>`, axis 1..3.
pub const METRIC_STEMS: [&str; 6] = ["std_all_deg", "std_ss_deg", "conv_time_s", "iau", "iadu", "tv"];

/// The metric column names, axis by axis: `std_all_deg_1`, …, `tv_1`, `std_all_deg_2`, …, `tv_3`.
pub fn metric_names() -> Vec<String> {
    (1..=3)
        .flat_map(|axis| METRIC_STEMS.map(|m| format!("{m}_{axis}")))
        .collect()
}

/// The values of [`metric_names`], in that order; a convergence time is `None` if |e| never got below 2°.
pub fn metric_values(m: &[AxisMetrics; 3]) -> Vec<Option<f64>> {
    m.iter()
        .flat_map(|a| {
            [
                Some(a.std_all),
                Some(a.std_ss),
                a.conv_time,
                Some(a.iau),
                Some(a.iadu),
                Some(a.tv),
            ]
        })
        .collect()
}

/// Runs `scn` through the given FMUs with D scaled by `d_scale`, recording the default
/// [`Record::Wired`] (enough for the metrics and [`RunResult::g_true`]); `progress(n)` after each step.
pub fn run_scenario(
    scn: &Scenario,
    fmus: &FmuSet,
    d_scale: f64,
    progress: impl FnMut(usize),
) -> Result<RunResult, CosimError> {
    run_scenario_recording(scn, fmus, d_scale, Record::Wired, progress)
}

/// [`run_scenario`] recording `record`.
pub fn run_scenario_recording(
    scn: &Scenario,
    fmus: &FmuSet,
    d_scale: f64,
    record: Record,
    progress: impl FnMut(usize),
) -> Result<RunResult, CosimError> {
    let mut wiring = build_master_with(
        scn,
        fmus,
        d_scale,
        Wiring {
            record,
            ..Wiring::default()
        },
    )?;
    let recording = wiring.run(scn, progress)?;
    let metrics = recording_metrics(&recording, scn.step)?;
    Ok(RunResult {
        scenario: scn.clone(),
        recording,
        metrics,
    })
}

/// Runs scenario file `file` with gain units `units` through the FMUs in `fmu_dir`, recording what
/// the file asks for (`file.record`).
pub fn run(
    file: &ScenarioFile,
    fmu_dir: &Path,
    units: GainUnits,
    progress: impl FnMut(usize),
) -> Result<RunResult, CosimError> {
    let (scn, fmus) = (file.with_units(units), file.fmu_paths(fmu_dir));
    run_scenario_recording(&scn, &fmus, 1.0, file.record, progress)
}

/// A command's exit: success, or the error printed as `error: …` and failure.
pub fn exit_code(result: Result<(), String>) -> ExitCode {
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
