//! `cargo run --release --bin reproduce [-- --out report]`: the paper's comparisons and what lies
//! beyond them, for every controller, written to `report/`:
//! `results.json` (`{scenario: {controller: {metric: [axis1, axis2, axis3]}}}` plus `cpu_ns_per_step`),
//! `REPORT.md` (Tables 2–5 beside ours in both gain conventions and both readings of Θ(0), Fig. 4, the
//! noise / 4 ms / inertia-sweep study) and PNG figures.
//!
//! The scenarios are the files in `scenarios/` (the inertia sweep scales the paper scenario's plant
//! inertia). Runs use the library closed loop, which tests/cosim_closed_loop.rs checks against the FMU
//! path to 1e-12, noise off and on.

mod compare;
mod figures;
mod paper;
mod report;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Parser;

use quadrotor_fmu::cosim::scenario::ScenarioFile;
use quadrotor_fmu::model::closed_loop::{run, run_with, Sample, Scenario, Trace};
use quadrotor_fmu::model::controller::{Controller, ControllerKind};
use quadrotor_fmu::model::metrics::AxisMetrics;
use quadrotor_fmu::model::plant::AttitudePlant;
use quadrotor_fmu::model::rbf_nn::{NnSmc, RbfParams};
use quadrotor_fmu::model::reaching_law::ReachingLaw;
use quadrotor_fmu::model::smc::GainUnits;

#[derive(Parser)]
#[command(about = "Reproduce the paper's comparisons (Tables 2-5, Figs. 4, 8-10) for every controller")]
struct Cli {
    /// Output directory.
    #[arg(long, default_value = "report")]
    out: PathBuf,
    /// Directory of the scenario files.
    #[arg(long, default_value = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios"))]
    scenarios: PathBuf,
}

/// The reaching laws of Fig. 4, by the name the report and the figure give them.
pub const LAWS: [(&str, ReachingLaw); 4] = [
    ("DHRL, Table 1 values", ReachingLaw::TABLE1_ROLL_PITCH),
    ("DHRL, Fig. 3 values", ReachingLaw::FIG3),
    ("ERL", ReachingLaw::PAPER_ERL),
    ("PRL", ReachingLaw::PAPER_PRL),
];

/// The report's scenarios: (name in the report and results.json, scenario file, gain units).
const SCENARIOS: [(&str, &str, GainUnits); 7] = [
    ("paper-simulation", "paper-simulation.toml", GainUnits::Rad),
    ("paper-simulation-deg", "paper-simulation.toml", GainUnits::Deg),
    (
        "theta0-neg-roll",
        "paper-simulation-theta0-neg-roll.toml",
        GainUnits::Rad,
    ),
    (
        "theta0-neg-roll-deg",
        "paper-simulation-theta0-neg-roll.toml",
        GainUnits::Deg,
    ),
    ("experiment-case1", "paper-experiment.toml", GainUnits::Rad),
    ("experiment-case2", "paper-experiment-case2.toml", GainUnits::Rad),
    ("noise-4ms", "noise-4ms.toml", GainUnits::Rad),
];

/// The inertia sweep: the paper scenario with I = I*·(1 + pct/100).
pub const INERTIA_SWEEP_PCT: [i32; 5] = [-50, -25, 0, 25, 50];

/// Every scenario of the report, by name.
fn scenarios(dir: &Path) -> Result<Vec<(String, Scenario)>, String> {
    let mut out = Vec::new();
    for (name, file, units) in SCENARIOS {
        let f = ScenarioFile::load(&dir.join(file)).map_err(|e| e.to_string())?;
        out.push((name.to_string(), f.with_units(units)));
    }
    let paper = out[0].1.clone();
    for pct in INERTIA_SWEEP_PCT {
        let mut s = paper.clone();
        s.plant_inertia = s.controller.inertia_nominal * (1.0 + pct as f64 / 100.0);
        out.push((format!("inertia{pct:+}%"), s));
    }
    Ok(out)
}

/// Controller time per step [ns]: the run's measurements and commands replayed through a fresh
/// controller (output + advance), and the plant's time per step replayed with the run's torques.
fn cpu_ns(scn: &Scenario, kind: ControllerKind, trace: &Trace) -> (f64, f64) {
    let mut best = (f64::INFINITY, f64::INFINITY);
    for _ in 0..3 {
        let (mut ctrl, _) = Controller::new(kind, scn.controller.clone(), &trace.samples[0].measured).expect("valid");
        let t0 = Instant::now();
        for s in &trace.samples {
            let out = ctrl.output(&s.measured, &s.command).expect("replay");
            ctrl.advance(&s.measured, &out, scn.step).expect("replay");
            std::hint::black_box(&out);
        }
        let c = t0.elapsed().as_nanos() as f64 / trace.samples.len() as f64;
        let mut plant = AttitudePlant::new(scn.plant_inertia, scn.initial, scn.plant_max_substep).expect("valid");
        let t0 = Instant::now();
        for s in &trace.samples {
            plant.step(scn.step, &s.control.m, &s.d).expect("replay");
        }
        std::hint::black_box(&plant.state);
        let p = t0.elapsed().as_nanos() as f64 / trace.samples.len() as f64;
        best = (best.0.min(c), best.1.min(p));
    }
    best
}

fn metric_map(m: &[AxisMetrics; 3], cpu: f64) -> serde_json::Value {
    let f = |g: fn(&AxisMetrics) -> f64| serde_json::json!([g(&m[0]), g(&m[1]), g(&m[2])]);
    serde_json::json!({
        "std_all": f(|a| a.std_all), "std_ss": f(|a| a.std_ss),
        "conv_time": [m[0].conv_time, m[1].conv_time, m[2].conv_time],
        "IAU": f(|a| a.iau), "IADU": f(|a| a.iadu), "TV": f(|a| a.tv),
        "cpu_ns_per_step": cpu,
    })
}

/// One controller on one scenario.
pub struct Run {
    pub scenario: Scenario,
    pub trace: Trace,
    pub metrics: [AxisMetrics; 3],
    pub ctrl_ns: f64,
    pub plant_ns: f64,
}

/// One value per sample.
pub fn col(trace: &Trace, f: impl Fn(&Sample) -> f64) -> Vec<f64> {
    trace.samples.iter().map(f).collect()
}

fn main() -> Result<(), String> {
    let cli = Cli::parse();
    std::fs::create_dir_all(&cli.out).map_err(|e| format!("{}: {e}", cli.out.display()))?;
    let scns = scenarios(&cli.scenarios)?;
    let names: Vec<String> = scns.iter().map(|(n, _)| n.clone()).collect();
    let mut runs = BTreeMap::new();
    let mut json = serde_json::Map::new();
    let started = Instant::now();
    for (name, base) in &scns {
        let mut per = serde_json::Map::new();
        for kind in ControllerKind::ALL {
            let mut scn = base.clone();
            scn.controller_kind = kind;
            let trace = run(&scn).map_err(|e| format!("{name} / {}: {e}", kind.name()))?;
            let metrics = trace.metrics();
            let (ctrl_ns, plant_ns) = cpu_ns(&scn, kind, &trace);
            per.insert(kind.name().into(), metric_map(&metrics, ctrl_ns));
            runs.insert(
                (name.clone(), kind),
                Run {
                    scenario: scn,
                    trace,
                    metrics,
                    ctrl_ns,
                    plant_ns,
                },
            );
        }
        json.insert(name.clone(), serde_json::Value::Object(per));
        eprintln!(
            "{name}: {} controllers done ({:.1} s)",
            ControllerKind::ALL.len(),
            started.elapsed().as_secs_f64()
        );
    }
    let paper = &scns[0].1;
    let mut nn_sweep = Vec::new();
    for gamma in [20.0, 200.0, 2000.0] {
        let (nn, _) = NnSmc::new(paper.controller.clone(), RbfParams::grid(gamma)).map_err(|e| e.to_string())?;
        let trace = run_with(paper, Controller::NnSmc(nn)).map_err(|e| e.to_string())?;
        nn_sweep.push((gamma, trace.metrics()));
    }
    let results = cli.out.join("results.json");
    std::fs::write(
        &results,
        serde_json::to_string_pretty(&json).map_err(|e| e.to_string())?,
    )
    .map_err(|e| e.to_string())?;
    let figs = match quadrotor_fmu::cosim::output::ensure_font() {
        Ok(()) => figures::figures(&cli.out, &runs)?,
        Err(e) => {
            eprintln!("warning: figures skipped: {e}");
            Vec::new()
        }
    };
    let text = report::report(&runs, &names, &nn_sweep, &figs);
    std::fs::write(cli.out.join("REPORT.md"), text).map_err(|e| e.to_string())?;
    println!(
        "wrote {} and {}/REPORT.md ({} figures) in {:.1} s",
        results.display(),
        cli.out.display(),
        figs.len(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
