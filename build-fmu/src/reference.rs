//! The reference result an FMU ships in `documentation/` (as the Modelica Reference-FMUs do): the
//! inputs it saw in the paper's closed loop (`<Name>_in.csv`, for FMUs with inputs), the outputs the
//! built FMU gives alone with those inputs (`<Name>_ref.csv`) and a plot of them (`<Name>_ref.png`).
//!
//! The closed loop is the library's Section IV-A run (gains on errors in rad), sampled every
//! [`INTERVAL`]. The FMU runs alone through its FMI 2.0 interface in the order fmpy's `simulate_fmu`
//! uses, so that `simulate_fmu(fmu, input=<Name>_in.csv, output_interval=INTERVAL)` reproduces
//! `<Name>_ref.csv`: the inputs of row 0 are set during initialisation and row 0 is read after it;
//! then at each t_n = n·INTERVAL the inputs of row n are set, `fmi2DoStep(t_n, t_(n+1) − t_n)` is
//! taken and row n + 1
//! is read at t_(n+1). A direct-feedthrough output (the controller's M) in row n + 1 is therefore
//! the one of row n's inputs with the states at t_(n+1).

use std::path::Path;

use quadrotor_fmu::cosim::output::{plot, Panel, Series, PALETTE};
use quadrotor_fmu::cosim::scenario::wiring::{COMMAND, DISTURBANCES, MEASUREMENTS, TORQUES};
use quadrotor_fmu::cosim::slave::Slave;
use quadrotor_fmu::fmi::contract::{Causality, CoSimModel};
use quadrotor_fmu::model::closed_loop::{run, Sample, Scenario};
use quadrotor_fmu::model::smc::GainUnits;

/// Communication step and row spacing of the reference result [s] (the closed loop runs at 1 ms).
pub const INTERVAL: f64 = 0.01;
/// Length of the reference result [s]: the default experiment's.
pub const DURATION: f64 = 60.0;

/// The files of one FMU's reference result.
pub struct Files {
    /// `<Name>_in.csv`, `None` for an FMU without inputs.
    pub input: Option<String>,
    pub result: String,
    pub plot_png: Vec<u8>,
    /// For each output the closed loop also has (the plant's Θ, Ω; the controller's M): its name, the
    /// largest |this result − the closed loop's| over the run, and its unit's name (`""` for none).
    pub drift: Vec<(&'static str, f64, &'static str)>,
}

/// The value an input of our FMUs had at a closed-loop sample, by variable name.
fn closed_loop_value(s: &Sample, name: &str) -> Option<f64> {
    let at = |names: &[&str]| names.iter().position(|n| *n == name);
    if let Some(i) = at(&MEASUREMENTS) {
        return Some(if i < 3 {
            s.measured.attitude[i]
        } else {
            s.measured.omega[i - 3]
        });
    }
    let command = [s.command.x_d, s.command.x_d_dot, s.command.x_d_ddot];
    for (names, values) in COMMAND.iter().zip(command) {
        if let Some(i) = at(names) {
            return Some(values[i]);
        }
    }
    if let Some(i) = at(&TORQUES) {
        return Some(s.control.m[i]);
    }
    at(&DISTURBANCES).map(|i| s.d[i])
}

fn csv(columns: &[&str], rows: &[Vec<f64>]) -> String {
    let mut out = format!("time,{}\n", columns.join(","));
    for row in rows {
        let line: Vec<String> = row.iter().map(|x| format!("{x:e}")).collect();
        out.push_str(&line.join(","));
        out.push('\n');
    }
    out
}

/// Computes the reference result of `M` by running the built FMU at `fmu`; the plot is drawn into
/// `scratch` (a directory) on the way.
pub fn files<M: CoSimModel>(fmu: &Path, scratch: &Path) -> Result<Files, String> {
    let vars = M::variables();
    let names = |c: Causality| -> Vec<&str> { vars.iter().filter(|v| v.causality == c).map(|v| v.name).collect() };
    let (inputs, outputs) = (names(Causality::Input), names(Causality::Output));
    let n = (DURATION / INTERVAL).round() as usize;
    let every = (INTERVAL / Scenario::paper_simulation(GainUnits::Rad).step).round() as usize;

    // The closed loop, one step past the end so that the last row has inputs too.
    let mut scn = Scenario::paper_simulation(GainUnits::Rad);
    scn.duration = DURATION + INTERVAL;
    let trace = run(&scn).map_err(|e| format!("library closed loop: {e}"))?;
    let in_rows: Vec<Vec<f64>> = (0..=n)
        .map(|k| {
            let s = &trace.samples[k * every];
            let values = inputs.iter().map(|name| {
                closed_loop_value(s, name)
                    .ok_or_else(|| format!("{}: no closed-loop signal for input {name}", M::MODEL_IDENTIFIER))
            });
            std::iter::once(Ok(k as f64 * INTERVAL)).chain(values).collect()
        })
        .collect::<Result<_, String>>()?;

    let fail = |e: quadrotor_fmu::cosim::CosimError| format!("{}: {e}", fmu.display());
    let mut slave = Slave::load(fmu, "reference-result").map_err(fail)?;
    let in_vrs: Vec<u32> = inputs
        .iter()
        .map(|v| slave.real_vr(v))
        .collect::<Result<_, _>>()
        .map_err(fail)?;
    let out_vrs: Vec<u32> = outputs
        .iter()
        .map(|v| slave.real_vr(v))
        .collect::<Result<_, _>>()
        .map_err(fail)?;
    let mut y = vec![0.0; out_vrs.len()];
    let mut read = |slave: &mut Slave, t: f64| -> Result<Vec<f64>, String> {
        slave.get_real(&out_vrs, &mut y, t).map_err(fail)?;
        Ok(std::iter::once(t).chain(y.iter().copied()).collect())
    };
    slave.enter_initialization(0.0, DURATION).map_err(fail)?;
    slave.set_real(&in_vrs, &in_rows[0][1..], 0.0).map_err(fail)?;
    slave.exit_initialization(0.0).map_err(fail)?;
    let mut out_rows = vec![read(&mut slave, 0.0)?];
    for (k, row) in in_rows.iter().take(n).enumerate() {
        // Communication points t_k = k·INTERVAL, each step their difference (as fmpy computes them).
        let (t, t_next) = (k as f64 * INTERVAL, (k + 1) as f64 * INTERVAL);
        slave.set_real(&in_vrs, &row[1..], t).map_err(fail)?;
        slave.do_step(t, t_next - t).map_err(fail)?;
        out_rows.push(read(&mut slave, t_next)?);
    }
    slave.terminate().map_err(fail)?;

    let drift = (outputs.iter().enumerate())
        .filter_map(|(j, name)| {
            let worst = (out_rows.iter().enumerate())
                .map(|(k, row)| Some((row[j + 1] - closed_loop_value(&trace.samples[k * every], name)?).abs()))
                .try_fold(0.0, |worst: f64, d| Some(worst.max(d?)))?;
            let unit = vars
                .iter()
                .find(|v| v.name == *name)
                .and_then(|v| v.unit)
                .map_or("", |u| u.name);
            Some((*name, worst, unit))
        })
        .collect();
    let png = scratch.join(format!("{}_ref.png", M::MODEL_IDENTIFIER));
    draw::<M>(&png, &outputs, &out_rows, !inputs.is_empty())?;
    Ok(Files {
        input: (!inputs.is_empty()).then(|| csv(&inputs, &in_rows)),
        result: csv(&outputs, &out_rows),
        plot_png: std::fs::read(&png).map_err(|e| format!("{}: {e}", png.display()))?,
        drift,
    })
}

/// The panels of each FMU's plot: three outputs each (angles drawn in degrees).
const FIGURES: [(&str, &[[&str; 3]]); 4] = [
    ("QuadrotorAttitude", &[["phi", "theta", "psi"], ["p", "q", "r"]]),
    (
        "UsdeSmcController",
        &[
            ["M_x", "M_y", "M_z"],
            ["e_1", "e_2", "e_3"],
            ["G_hat_1", "G_hat_2", "G_hat_3"],
        ],
    ),
    (
        "AttitudeReference",
        &[
            ["phi_ref", "theta_ref", "psi_ref"],
            ["phi_ref_dot", "theta_ref_dot", "psi_ref_dot"],
        ],
    ),
    ("WindDisturbance", &[["D_x", "D_y", "D_z"]]),
];

fn draw<M: CoSimModel>(png: &Path, outputs: &[&str], rows: &[Vec<f64>], has_inputs: bool) -> Result<(), String> {
    let groups = FIGURES
        .iter()
        .find(|(name, _)| *name == M::MODEL_IDENTIFIER)
        .map(|(_, groups)| *groups)
        .ok_or_else(|| format!("no reference plot defined for {}", M::MODEL_IDENTIFIER))?;
    let t: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    let mut curves: Vec<(String, [Vec<f64>; 3])> = Vec::new();
    for group in groups {
        // The three outputs of a panel share a unit; angles are drawn in degrees.
        let var = M::variables()
            .iter()
            .find(|v| v.name == group[0])
            .expect("a table variable");
        let unit = var.unit.map_or("1", |u| u.name);
        let (unit, scale) = if unit == "rad" {
            ("deg", 180.0 / std::f64::consts::PI)
        } else {
            (unit, 1.0)
        };
        let ys = group.map(|name| {
            let j = outputs.iter().position(|o| *o == name).expect("a listed output");
            rows.iter().map(|r| r[j + 1] * scale).collect()
        });
        curves.push((format!("{} [{unit}]", group.join(", ")), ys));
    }
    let panels: Vec<Panel> = groups
        .iter()
        .zip(&curves)
        .map(|(names, (y_label, ys))| Panel {
            y_label,
            series: (0..3)
                .map(|k| Series {
                    label: names[k],
                    color: PALETTE[k],
                    y: &ys[k],
                })
                .collect(),
        })
        .collect();
    let inputs = if has_inputs {
        "inputs from the Section IV-A closed loop"
    } else {
        "default parameters, Section IV-A"
    };
    let title = format!(
        "{}: reference result ({inputs}, {} ms steps)",
        M::MODEL_IDENTIFIER,
        INTERVAL * 1e3
    );
    plot(png, &title, &t, &panels)
}
