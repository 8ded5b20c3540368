//! `cargo run --release --bin reproduce [-- --out report]`: the paper's comparisons and what lies
//! beyond them, for every controller, written to `report/`:
//! `results.json` (`{scenario: {controller: {metric: [axis1, axis2, axis3]}}}` plus `cpu_ns_per_step`),
//! `REPORT.md` (Tables 2–5 beside ours, Fig. 4, the noise / 4 ms / inertia-sweep study) and PNG figures.
//!
//! Runs use the library closed loop, which the system tests prove identical to the FMU path to 1e-12.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Parser;
use nalgebra::{Matrix3, Vector3};
use plotters::style::RGBColor;

use quadrotor_fmu::cosim::output::{plot, Panel, Series};
use quadrotor_fmu::model::closed_loop::{run, run_with, MeasurementNoise, Scenario, Trace};
use quadrotor_fmu::model::controller::{Controller, ControllerKind};
use quadrotor_fmu::model::metrics::AxisMetrics;
use quadrotor_fmu::model::plant::{AttitudePlant, AttitudeState};
use quadrotor_fmu::model::rbf_nn::{NnSmc, RbfParams};
use quadrotor_fmu::model::reaching_law::{simulate, ReachingLaw};
use quadrotor_fmu::model::reference::Signal;
use quadrotor_fmu::model::smc::{GainUnits, SmcParams};
use quadrotor_fmu::model::{disturbance, reference};

#[derive(Parser)]
#[command(about = "Reproduce the paper's comparisons (Tables 2-5, Figs. 4, 8-10) for every controller")]
struct Cli {
    /// Output directory.
    #[arg(long, default_value = "report")]
    out: PathBuf,
}

/// Section IV-C's setup as a simulation: experiment inertia (assumed: I* with Section IV-A's relative
/// uncertainty), 4 ms, constant wind torque (assumed 0.02, 0.03, 0.01 N·m), as scenarios/paper-experiment.toml.
fn experiment(pitch: Signal, theta_0_deg: f64) -> Scenario {
    let mut s = Scenario::paper_simulation(GainUnits::Rad);
    s.controller.inertia_nominal = Matrix3::from_diagonal(&Vector3::new(0.023, 0.021, 0.039));
    s.plant_inertia = Matrix3::from_diagonal(&Vector3::new(0.0262, 0.0178, 0.0486));
    s.initial = AttitudeState {
        attitude: Vector3::new(-5f64, theta_0_deg, 35.0).map(f64::to_radians),
        omega: Vector3::zeros(),
    };
    let mut cmd = reference::paper_experiment_command();
    cmd[1] = pitch;
    s.command = cmd;
    s.disturbance = disturbance::constant([0.02, 0.03, 0.01]);
    s.step = 0.004;
    s
}

/// Every scenario of the report, by name.
fn scenarios() -> Vec<(String, Scenario)> {
    let mut out = vec![(
        "paper-simulation".to_string(),
        Scenario::paper_simulation(GainUnits::Rad),
    )];
    out.push((
        "experiment-case1".into(),
        experiment(Signal::cos(15f64.to_radians(), 0.3, 0.0), 15.0),
    ));
    // Case 2: a 15° pitch step; started level in pitch so that the step is a step (the paper's Θ(0) has θ = 15°).
    out.push((
        "experiment-case2".into(),
        experiment(
            Signal::Constant {
                value: 15f64.to_radians(),
            },
            0.0,
        ),
    ));
    let mut noisy = Scenario::paper_simulation(GainUnits::Rad);
    noisy.step = 0.004;
    noisy.noise = Some(MeasurementNoise {
        seed: 1,
        attitude_std: 0.1f64.to_radians(),
        rate_std: 0.1f64.to_radians(),
    });
    out.push(("noise-4ms".into(), noisy));
    for pct in [-50, -25, 0, 25, 50] {
        let mut s = Scenario::paper_simulation(GainUnits::Rad);
        s.plant_inertia = s.controller.inertia_nominal * (1.0 + pct as f64 / 100.0);
        out.push((format!("inertia{pct:+}%"), s));
    }
    out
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

struct Run {
    trace: Trace,
    metrics: [AxisMetrics; 3],
    ctrl_ns: f64,
    plant_ns: f64,
}

fn fmt3(v: [f64; 3], digits: usize) -> String {
    format!("{:.d$} / {:.d$} / {:.d$}", v[0], v[1], v[2], d = digits)
}

fn conv3(m: &[AxisMetrics; 3]) -> String {
    let c = |a: &AxisMetrics| a.conv_time.map_or("never".into(), |t| format!("{t:.3}"));
    format!("{} / {} / {}", c(&m[0]), c(&m[1]), c(&m[2]))
}

fn col(trace: &Trace, f: impl Fn(&quadrotor_fmu::model::closed_loop::Sample) -> f64) -> Vec<f64> {
    trace.samples.iter().map(f).collect()
}

const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(127, 127, 127),
];

fn figures(dir: &Path, runs: &BTreeMap<(String, ControllerKind), Run>) -> Result<Vec<String>, String> {
    let mut written = Vec::new();
    // Fig. 4: reaching laws from s(0) = 10 at 1 ms.
    let n = 5000;
    let t: Vec<f64> = (0..=n).map(|i| i as f64 * 1e-3).collect();
    let laws = [
        ("DHRL (Table 1)", ReachingLaw::TABLE1_ROLL_PITCH),
        ("DHRL (Fig. 3 values)", ReachingLaw::FIG3),
        ("ERL", ReachingLaw::PAPER_ERL),
        ("PRL", ReachingLaw::PAPER_PRL),
    ];
    let traces: Vec<Vec<f64>> = laws.iter().map(|(_, l)| simulate(l, 10.0, 1e-3, n)).collect();
    let series = laws
        .iter()
        .zip(&traces)
        .enumerate()
        .map(|(i, ((name, _), y))| Series {
            label: name,
            color: COLORS[i],
            y,
        })
        .collect();
    plot(
        &dir.join("fig4-reaching-laws.png"),
        "Fig. 4: reaching laws from s(0) = 10",
        &t,
        &[Panel { y_label: "s", series }],
    )?;
    written.push("fig4-reaching-laws.png".to_string());

    // Figs. 8-9: proposed vs CNTSMC, tracking error and torque, paper scenario.
    let get = |k: ControllerKind| &runs[&("paper-simulation".to_string(), k)].trace;
    // The first 5 s, drawn rough to smooth so that the proposed scheme's line is on top.
    let kinds = [
        ControllerKind::CntsmcSmo,
        ControllerKind::CntsmcSto,
        ControllerKind::UsdeSmc,
    ];
    let first = |v: Vec<f64>| v.into_iter().take(5000).collect::<Vec<f64>>();
    let t = first(col(get(ControllerKind::UsdeSmc), |s| s.t));
    for (fig, what, unit, f) in [
        (
            "fig8-tracking-error.png",
            "Fig. 8: tracking error, proposed vs CNTSMC",
            "e [deg]",
            0,
        ),
        (
            "fig9-torque.png",
            "Fig. 9: control torque, proposed vs CNTSMC",
            "M [N.m]",
            1,
        ),
    ] {
        let data: Vec<[Vec<f64>; 3]> = kinds
            .iter()
            .map(|k| {
                std::array::from_fn(|i| {
                    first(col(get(*k), |s| {
                        if f == 0 {
                            s.control.e[i].to_degrees()
                        } else {
                            s.control.m[i]
                        }
                    }))
                })
            })
            .collect();
        let panels: Vec<Panel> = (0..3)
            .map(|i| Panel {
                y_label: ["roll", "pitch", "yaw"][i],
                series: kinds
                    .iter()
                    .enumerate()
                    .map(|(j, k)| Series {
                        label: k.name(),
                        color: COLORS[j],
                        y: &data[j][i],
                    })
                    .collect(),
            })
            .collect();
        plot(&dir.join(fig), &format!("{what} ({unit})"), &t, &panels)?;
        written.push(fig.to_string());
    }

    // Fig. 10: NN vs USDE disturbance estimates.
    let g_true: [Vec<f64>; 3] = std::array::from_fn(|i| col(get(ControllerKind::UsdeSmc), |s| s.g[i]));
    let usde: [Vec<f64>; 3] = std::array::from_fn(|i| col(get(ControllerKind::UsdeSmc), |s| s.control.g_hat[i]));
    let nn: [Vec<f64>; 3] = std::array::from_fn(|i| col(get(ControllerKind::NnSmc), |s| s.control.g_hat[i]));
    let panels: Vec<Panel> = (0..3)
        .map(|i| Panel {
            y_label: ["G_1 [rad/s2]", "G_2 [rad/s2]", "G_3 [rad/s2]"][i],
            series: vec![
                Series {
                    label: "true G",
                    color: COLORS[1],
                    y: &g_true[i],
                },
                Series {
                    label: "USDE",
                    color: COLORS[0],
                    y: &usde[i],
                },
                Series {
                    label: "RBF-NN",
                    color: COLORS[2],
                    y: &nn[i],
                },
            ],
        })
        .collect();
    plot(
        &dir.join("fig10-estimates.png"),
        "Fig. 10: disturbance estimate, RBF-NN vs USDE",
        &t,
        &panels,
    )?;
    written.push("fig10-estimates.png".to_string());
    Ok(written)
}

fn report(
    runs: &BTreeMap<(String, ControllerKind), Run>,
    names: &[String],
    nn_sweep: &[(f64, [AxisMetrics; 3])],
    figs: &[String],
) -> String {
    let mut r = String::new();
    let get = |s: &str, k: ControllerKind| &runs[&(s.to_string(), k)];
    let _ = writeln!(
        r,
        "# Reproduction report\n\nWritten by `cargo run --release --bin reproduce`. All runs: library closed loop \
(identical to the FMU path to 1e-12, see tests/cosim_closed_loop.rs), gains acting on errors in rad, metrics as in \
Table 2 (std of e in deg over the whole run and over t >= 5 s, first time |e| < 2 deg, IAU = integral |M| dt, \
IADU = integral |M - mean M| dt, TV = sum |dM|). Controllers: `usde-smc` (the paper's scheme), `cntsmc-smo` / \
`cntsmc-sto` (continuous nonsingular terminal SMC with a first-order sliding-mode observer feeding its switching \
injection to the control, or a super-twisting observer), `nn-smc` (RBF network in place of the USDE), \
`cascade-pid` (PX4-style quaternion P + rate PID), `indi`. Gains: see the `tuned()` constructors in src/model/.\n"
    );

    let _ = writeln!(r, "## Table 2: proposed vs CNTSMC (Section IV-A)\n");
    let _ = writeln!(
        r,
        "| index | paper CNTSMC | paper proposed | cntsmc-smo | cntsmc-sto | usde-smc |\n|---|---|---|---|---|---|"
    );
    let p = "paper-simulation";
    let (a, b, c) = (
        get(p, ControllerKind::CntsmcSmo),
        get(p, ControllerKind::CntsmcSto),
        get(p, ControllerKind::UsdeSmc),
    );
    let row = |name: &str, pc: &str, pp: &str, f: &dyn Fn(&Run) -> String| {
        format!("| {name} | {pc} | {pp} | {} | {} | {} |\n", f(a), f(b), f(c))
    };
    r += &row(
        "std e (whole run) [deg]",
        "0.3749 / 0.3741 / 0.3525",
        "0.2739 / 0.2857 / 0.3093",
        &|x| fmt3(x.metrics.map(|m| m.std_all), 3),
    );
    r += &row("std e (t >= 5 s) [deg]", "-", "-", &|x| {
        fmt3(x.metrics.map(|m| m.std_ss), 3)
    });
    r += &row(
        "convergence time [s]",
        "0.371 / 0.331 / 0.416",
        "0.278 / 0.303 / 0.337",
        &|x| conv3(&x.metrics),
    );
    r += &row(
        "IAU [N.m.s]",
        "109.51 / 107.01 / 105.70",
        "59.81 / 60.41 / 62.52",
        &|x| fmt3(x.metrics.map(|m| m.iau), 2),
    );
    r += &row("IADU [N.m.s]", "80.57 / 69.18 / 73.21", "15.20 / 13.59 / 10.00", &|x| {
        fmt3(x.metrics.map(|m| m.iadu), 2)
    });
    r += &row("TV [N.m]", "-", "-", &|x| fmt3(x.metrics.map(|m| m.tv), 0));
    let _ = writeln!(
        r,
        "\nReading: the CNTSMC with the sliding-mode observer reproduces the paper's picture — about twice the \
IAU and four to seven times the IADU of the proposed scheme, and a torque that switches every sample (TV in the \
hundreds of thousands) — while tracking *more* precisely (its discontinuous injection cancels G almost exactly). \
With a continuous super-twisting observer the CNTSMC is as economical as the proposed scheme. The paper's \
\"severe fluctuations\" therefore belong to the observer, not to the terminal surface. The yaw IADU of 10.00 is \
below the floor of any controller that tracks D3 = 1 + cos 1.6t (about 38).\n"
    );

    let _ = writeln!(r, "## Table 3: RBF-NN vs USDE (pitch)\n");
    let (nn, us) = (get(p, ControllerKind::NnSmc), get(p, ControllerKind::UsdeSmc));
    let share = |x: &Run| 100.0 * x.ctrl_ns / (x.ctrl_ns + x.plant_ns);
    let _ = writeln!(
        r,
        "| index | paper NN | paper USDE | ours NN | ours USDE |\n|---|---|---|---|---|"
    );
    let _ = writeln!(
        r,
        "| std e2 (whole run) [deg] | 0.527 | 0.289 | {:.3} | {:.3} |",
        nn.metrics[1].std_all, us.metrics[1].std_all
    );
    let _ = writeln!(
        r,
        "| std e2 (t >= 5 s) [deg] | - | - | {:.3} | {:.3} |",
        nn.metrics[1].std_ss, us.metrics[1].std_ss
    );
    let _ = writeln!(
        r,
        "| convergence time e2 [s] | 1.09 | 0.305 | {} | {} |",
        nn.metrics[1].conv_time.map_or("never".into(), |t| format!("{t:.3}")),
        us.metrics[1].conv_time.map_or("never".into(), |t| format!("{t:.3}"))
    );
    let _ = writeln!(
        r,
        "| controller time per step [ns] | - | - | {:.0} | {:.0} |",
        nn.ctrl_ns, us.ctrl_ns
    );
    let _ = writeln!(
        r,
        "| share of the loop (controller / (controller + plant)) | 22.5 % | 0.9 % | {:.1} % | {:.1} % |\n",
        share(nn),
        share(us)
    );
    let _ = writeln!(
        r,
        "The RBF network costs {:.1}x the USDE per step. The paper's 0.9 % share includes MATLAB's whole Simulink \
run time; ours is against an RK4 plant step, so only the ratio compares. How the NN result depends on its adaptation \
gain Gamma (5 x 5 Gaussian nodes on e in [-0.1, 0.1] rad, de in [-0.5, 0.5] rad/s, widths 0.05 rad and 0.25 rad/s, \
sigma = 0.01):\n",
        nn.ctrl_ns / us.ctrl_ns
    );
    let _ = writeln!(
        r,
        "| Gamma | std e (t >= 5 s) [deg] | convergence time [s] | IADU [N.m.s] |\n|---|---|---|---|"
    );
    for (g, m) in nn_sweep {
        let _ = writeln!(
            r,
            "| {g} | {} | {} | {} |",
            fmt3(m.map(|a| a.std_ss), 3),
            conv3(m),
            fmt3(m.map(|a| a.iadu), 2)
        );
    }
    let _ = writeln!(
        r,
        "\nWith a small gain the network is sluggish, as the paper reports; with a large one it tracks better than \
the USDE, because on top of estimating G it acts as an adaptive integral action on the error. The paper's NN numbers \
correspond to a small gain.\n"
    );

    let _ = writeln!(r, "## Fig. 4: reaching laws from s(0) = 10 (1 ms, explicit Euler)\n");
    let first = |law: &ReachingLaw| {
        simulate(law, 10.0, 1e-3, 5000)
            .iter()
            .position(|s| s.abs() < 0.01)
            .map_or(f64::NAN, |n| n as f64 * 1e-3)
    };
    let changes = |law: &ReachingLaw| {
        simulate(law, 10.0, 1e-3, 5000)
            .windows(2)
            .filter(|w| w[0] * w[1] < 0.0)
            .count()
    };
    let _ = writeln!(r, "| law | first |s| < 0.01 [s] | sign changes in 5 s |\n|---|---|---|");
    for (name, law) in [
        ("DHRL, Table 1 values", ReachingLaw::TABLE1_ROLL_PITCH),
        ("DHRL, Fig. 3 values", ReachingLaw::FIG3),
        ("ERL", ReachingLaw::PAPER_ERL),
        ("PRL", ReachingLaw::PAPER_PRL),
    ] {
        let _ = writeln!(r, "| {name} | {:.3} | {} |", first(&law), changes(&law));
    }
    let _ = writeln!(r, "\nThe DHRL never crosses zero; ERL and PRL chatter. With Table 1's values the DHRL is fastest; with the \
values printed under Fig. 3 (a = 0.1, b = 0.05) it is slower than the ERL — the paper's Fig. 4 must have used Table 1's.\n");

    let _ = writeln!(
        r,
        "## Experiment cases (Section IV-C as a simulation: 4 ms, constant wind, pitch channel)\n"
    );
    let _ = writeln!(r, "Assumed (the paper does not give them): true inertia I* x (1.139, 0.848, 1.246) like Section IV-A, wind torque \
(0.02, 0.03, 0.01) N.m, no IMU noise. Case 2 starts level in pitch (the printed Theta(0) already has theta = 15 deg).\n");
    for (case, pc, pp) in [
        (
            "experiment-case1",
            ["1.66", "1.116", "253.96", "190.58"],
            ["0.54", "0.116", "207.26", "168.17"],
        ),
        (
            "experiment-case2",
            ["0.614", "0.336", "374.03", "294.14"],
            ["0.332", "0.124", "300.45", "252.13"],
        ),
    ] {
        let _ = writeln!(r, "{case}:\n\n| controller | std e2 [deg] | convergence e2 [s] | IAU M2 [N.m.s] | IADU M2 [N.m.s] |\n|---|---|---|---|---|");
        let _ = writeln!(
            r,
            "| paper CNTSMC | {} | {} | {} | {} |\n| paper proposed | {} | {} | {} | {} |",
            pc[0], pc[1], pc[2], pc[3], pp[0], pp[1], pp[2], pp[3]
        );
        for k in ControllerKind::ALL {
            let m = get(case, k).metrics[1];
            let _ = writeln!(
                r,
                "| {} | {:.3} | {} | {:.2} | {:.2} |",
                k.name(),
                m.std_all,
                m.conv_time.map_or("never".into(), |t| format!("{t:.3}")),
                m.iau,
                m.iadu
            );
        }
        r.push('\n');
    }
    let _ = writeln!(
        r,
        "The experiment's IAU of 200-370 N.m.s comes from a real rig (hardware torques, noise, a 2.4 GHz link) and \
cannot be compared with a simulation whose wind torque we had to assume; the ranking can.\n"
    );

    let _ = writeln!(r, "## Beyond the paper: IMU noise at 4 ms, and inertia uncertainty\n");
    let _ = writeln!(
        r,
        "Steady std of e over t >= 5 s [deg] (roll / pitch / yaw), and torque TV [N.m] summed over the axes:\n"
    );
    let studies: Vec<&String> = names
        .iter()
        .filter(|n| n.as_str() != "experiment-case1" && n.as_str() != "experiment-case2")
        .collect();
    let _ = write!(r, "| controller |");
    for n in &studies {
        let _ = write!(r, " {n} |");
    }
    let _ = write!(r, "\n|---|");
    for _ in &studies {
        r.push_str("---|");
    }
    r.push('\n');
    for k in ControllerKind::ALL {
        let _ = write!(r, "| {} |", k.name());
        for n in &studies {
            let m = get(n, k).metrics;
            let _ = write!(
                r,
                " {} (TV {:.0}) |",
                fmt3(m.map(|a| a.std_ss), 2),
                m.iter().map(|a| a.tv).sum::<f64>()
            );
        }
        r.push('\n');
    }
    let sum_std = |n: &str, k: ControllerKind| get(n, k).metrics.iter().map(|m| m.std_ss).sum::<f64>();
    let sum_tv = |n: &str, k: ControllerKind| get(n, k).metrics.iter().map(|m| m.tv).sum::<f64>();
    let rank = |n: &str, f: &dyn Fn(&str, ControllerKind) -> f64| {
        let mut ks = ControllerKind::ALL.to_vec();
        ks.sort_by(|a, b| f(n, *a).total_cmp(&f(n, *b)));
        ks.iter().map(|k| k.name()).collect::<Vec<_>>().join(" < ")
    };
    let _ = writeln!(
        r,
        "\nRanked by summed steady std (most precise first) — paper-simulation: {}; noise-4ms: {}.",
        rank("paper-simulation", &sum_std),
        rank("noise-4ms", &sum_std)
    );
    let _ = writeln!(
        r,
        "\nRanked by summed torque TV (smoothest first) — paper-simulation: {}; noise-4ms: {}.",
        rank("paper-simulation", &sum_tv),
        rank("noise-4ms", &sum_tv)
    );
    let _ = write!(r, "\nTV with noise at 4 ms relative to the noise-free 1 ms run:");
    for k in ControllerKind::ALL {
        let _ = write!(
            r,
            " {} x{:.2};",
            k.name(),
            sum_tv("noise-4ms", k) / sum_tv("paper-simulation", k)
        );
    }
    let _ = write!(
        r,
        "\n\nSpread of the summed steady std over the inertia sweep (max - min, deg):"
    );
    let sweep: Vec<&&String> = studies.iter().filter(|n| n.starts_with("inertia")).collect();
    for k in ControllerKind::ALL {
        let v: Vec<f64> = sweep.iter().map(|n| sum_std(n, k)).collect();
        let spread =
            v.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - v.iter().cloned().fold(f64::INFINITY, f64::min);
        let _ = write!(r, " {} {:.3};", k.name(), spread);
    }
    let _ = writeln!(
        r,
        "\n\nReading: every scheme with a disturbance estimate (USDE, observers, NN, INDI's increment, the PID's \
integrator) absorbs a +-50 % inertia error almost completely, so the sweep separates nothing. What separates the \
schemes is the precision/smoothness trade: the switching-observer CNTSMC is the most precise and by far the roughest; \
the proposed scheme sits with the smooth group (TV within a few percent of the PX4-style cascade and INDI) and tracks \
better than the cascade but not better than the continuous super-twisting CNTSMC or the high-gain NN variant. It wins \
where the paper says it does — smooth torque without giving up robustness — and not on raw tracking precision.\n"
    );
    let _ = writeln!(r, "## Figures\n");
    for f in figs {
        let _ = writeln!(r, "![{f}]({f})");
    }
    r
}

fn main() -> Result<(), String> {
    let cli = Cli::parse();
    std::fs::create_dir_all(&cli.out).map_err(|e| format!("{}: {e}", cli.out.display()))?;
    let scns = scenarios();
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
    let mut nn_sweep = Vec::new();
    for gamma in [20.0, 200.0, 2000.0] {
        let scn = Scenario::paper_simulation(GainUnits::Rad);
        let (nn, _) =
            NnSmc::new(SmcParams::table1(GainUnits::Rad), RbfParams::grid(gamma)).map_err(|e| e.to_string())?;
        let trace = run_with(&scn, Controller::NnSmc(nn)).map_err(|e| e.to_string())?;
        nn_sweep.push((gamma, trace.metrics()));
    }
    let results = cli.out.join("results.json");
    std::fs::write(
        &results,
        serde_json::to_string_pretty(&json).map_err(|e| e.to_string())?,
    )
    .map_err(|e| e.to_string())?;
    let figs = match quadrotor_fmu::cosim::output::ensure_font() {
        Ok(()) => figures(&cli.out, &runs)?,
        Err(e) => {
            eprintln!("warning: figures skipped: {e}");
            Vec::new()
        }
    };
    std::fs::write(cli.out.join("REPORT.md"), report(&runs, &names, &nn_sweep, &figs)).map_err(|e| e.to_string())?;
    println!(
        "wrote {} and {}/REPORT.md ({} figures) in {:.1} s",
        results.display(),
        cli.out.display(),
        figs.len(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
