//! REPORT.md. Every number is computed from the runs, and every sentence that compares is generated
//! from the numbers it compares (the words are picked by [`crate::compare`]), so a change that moved
//! the numbers cannot leave the text contradicting them. Text marked *Reading of the paper* states what
//! the paper prints or omits (errata, assumptions); it compares nothing we computed.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use quadrotor_fmu::model::controller::ControllerKind;
use quadrotor_fmu::model::metrics::AxisMetrics;
use quadrotor_fmu::model::reaching_law::simulate;

use crate::compare::{closest, iadu_of, lower_higher, mean_rel_dev, ratio_range};
use crate::paper;
use crate::{Run, LAWS};

type Runs = BTreeMap<(String, ControllerKind), Run>;

fn fmt3(v: [f64; 3], digits: usize) -> String {
    format!("{:.d$} / {:.d$} / {:.d$}", v[0], v[1], v[2], d = digits)
}

fn conv(c: Option<f64>) -> String {
    c.map_or("never".into(), |t| format!("{t:.3}"))
}

fn conv3(m: &[AxisMetrics; 3]) -> String {
    format!(
        "{} / {} / {}",
        conv(m[0].conv_time),
        conv(m[1].conv_time),
        conv(m[2].conv_time)
    )
}

/// Our Table 2 indices beside the paper's proposed column: (ours, paper) for std, conv, IAU, IADU.
fn table2_pairs(m: &[AxisMetrics; 3], convergence_only: bool) -> Vec<(Option<f64>, f64)> {
    let p = paper::table2_proposed();
    let mut out = Vec::new();
    for i in 0..3 {
        if convergence_only {
            out.push((m[i].conv_time, p[i][1]));
        } else {
            out.push((Some(m[i].std_all), p[i][0]));
            out.push((m[i].conv_time, p[i][1]));
            out.push((Some(m[i].iau), p[i][2]));
            out.push((Some(m[i].iadu), p[i][3]));
        }
    }
    out
}

pub fn report(runs: &Runs, names: &[String], nn_sweep: &[(f64, [AxisMetrics; 3])], figs: &[String]) -> String {
    let mut r = String::new();
    intro(&mut r, runs);
    table2(&mut r, runs);
    conventions(&mut r, runs);
    table3(&mut r, runs, nn_sweep);
    fig4(&mut r);
    experiment(&mut r, runs);
    studies(&mut r, runs, names);
    let _ = writeln!(r, "## Figures\n");
    for f in figs {
        let _ = writeln!(r, "![{f}]({f})");
    }
    r
}

fn get<'a>(runs: &'a Runs, s: &str, k: ControllerKind) -> &'a Run {
    &runs[&(s.to_string(), k)]
}

const P: &str = "paper-simulation";

fn intro(r: &mut String, runs: &Runs) {
    let p = &get(runs, P, ControllerKind::UsdeSmc).scenario;
    let _ = writeln!(
        r,
        "# Reproduction report\n\nWritten by `cargo run --release --bin reproduce` from the scenarios in `scenarios/`. \
All runs: library closed loop (tests/cosim_closed_loop.rs checks it against the FMU path to 1e-12, IMU noise off and on), \
gains acting on errors in rad unless a run is marked deg, {} s runs at h = {} ms for Section IV-A, metrics as in Table 2 \
(std of e in deg over the whole run and over t >= 5 s, first time |e| < 2 deg, IAU = integral |M| dt, IADU = integral \
|M - mean M| dt, TV = sum |dM|). Controllers: `usde-smc` (the paper's scheme), `cntsmc-smo` / `cntsmc-sto` (continuous \
nonsingular terminal SMC with a first-order sliding-mode observer feeding its switching injection to the control, or a \
super-twisting observer), `nn-smc` (RBF network in place of the USDE), `cascade-pid` (PX4-style quaternion P + rate \
PID), `indi`. Gains: see the `tuned()` constructors in src/model/baselines/.\n",
        p.duration,
        p.step * 1e3
    );
}

fn table2(r: &mut String, runs: &Runs) {
    let _ = writeln!(r, "## Table 2: proposed vs CNTSMC (Section IV-A)\n");
    let _ = writeln!(
        r,
        "| index | paper CNTSMC | paper proposed | cntsmc-smo | cntsmc-sto | usde-smc |\n|---|---|---|---|---|---|"
    );
    let (smo, sto, us) = (
        get(runs, P, ControllerKind::CntsmcSmo),
        get(runs, P, ControllerKind::CntsmcSto),
        get(runs, P, ControllerKind::UsdeSmc),
    );
    let (pc, pp) = (paper::TABLE2_CNTSMC, paper::table2_proposed());
    let col = |t: [[f64; 4]; 3], j: usize| [t[0][j], t[1][j], t[2][j]];
    let row = |r: &mut String, name: &str, paper: Option<(usize, usize)>, f: &dyn Fn(&Run) -> String| {
        let (a, b) = paper.map_or(("-".into(), "-".into()), |(j, d)| {
            (fmt3(col(pc, j), d), fmt3(col(pp, j), d))
        });
        let _ = writeln!(r, "| {name} | {a} | {b} | {} | {} | {} |", f(smo), f(sto), f(us));
    };
    row(r, "std e (whole run) [deg]", Some((0, 4)), &|x| {
        fmt3(x.metrics.map(|m| m.std_all), 3)
    });
    row(r, "std e (t >= 5 s) [deg]", None, &|x| {
        fmt3(x.metrics.map(|m| m.std_ss), 3)
    });
    row(r, "convergence time [s]", Some((1, 3)), &|x| conv3(&x.metrics));
    row(r, "IAU [N.m.s]", Some((2, 2)), &|x| fmt3(x.metrics.map(|m| m.iau), 2));
    row(r, "IADU [N.m.s]", Some((3, 2)), &|x| fmt3(x.metrics.map(|m| m.iadu), 2));
    row(r, "TV [N.m]", None, &|x| fmt3(x.metrics.map(|m| m.tv), 0));

    let m = |x: &Run, f: fn(&AxisMetrics) -> f64| x.metrics.map(|a| f(&a));
    let (iau_lo, iau_hi) = ratio_range(m(smo, |a| a.iau), m(us, |a| a.iau));
    let (iadu_lo, iadu_hi) = ratio_range(m(smo, |a| a.iadu), m(us, |a| a.iadu));
    let (piau_lo, piau_hi) = ratio_range(col(pc, 2), col(pp, 2));
    let (piadu_lo, piadu_hi) = ratio_range(col(pc, 3), col(pp, 3));
    let sum = |v: [f64; 3]| v.iter().sum::<f64>();
    let (tv_smo, tv_us) = (sum(m(smo, |a| a.tv)), sum(m(us, |a| a.tv)));
    let (std_smo, std_us) = (sum(m(smo, |a| a.std_ss)), sum(m(us, |a| a.std_ss)));
    let (sto_iau_lo, sto_iau_hi) = ratio_range(m(sto, |a| a.iau), m(us, |a| a.iau));
    let (sto_iadu_lo, sto_iadu_hi) = ratio_range(m(sto, |a| a.iadu), m(us, |a| a.iadu));
    let _ = writeln!(
        r,
        "\nComputed: cntsmc-smo uses {iau_lo:.2}-{iau_hi:.2}x the IAU and {iadu_lo:.2}-{iadu_hi:.2}x the IADU of \
usde-smc over the three axes (the paper: {piau_lo:.2}-{piau_hi:.2}x and {piadu_lo:.2}-{piadu_hi:.2}x), its torque's \
summed TV is {tv_smo:.0} N.m against {tv_us:.0} N.m ({:.0}x), and its summed steady std is {std_smo:.3} deg against \
{std_us:.3} deg: {} than usde-smc. cntsmc-sto uses {sto_iau_lo:.2}-{sto_iau_hi:.2}x the IAU and \
{sto_iadu_lo:.2}-{sto_iadu_hi:.2}x the IADU of usde-smc.",
        tv_smo / tv_us,
        if std_smo < std_us {
            "it tracks more precisely"
        } else {
            "it tracks less precisely"
        },
    );
    // The same terminal surface with a continuous observer: where the torque roughness comes from.
    let smo_rough = iadu_lo > 2.0;
    let sto_smooth = sto_iadu_hi < 1.5;
    let _ = writeln!(
        r,
        "\n{}",
        match (smo_rough, sto_smooth) {
            (true, true) =>
                "With the switching observer the CNTSMC's IADU is more than twice the proposed scheme's on \
every axis, with the continuous super-twisting observer within 1.5x on every axis: the torque fluctuations the paper \
reports come with the observer, not with the terminal surface.",
            (true, false) =>
                "Both CNTSMC variants fluctuate more than the proposed scheme (IADU ratio above 1.5 with the \
super-twisting observer too): the terminal surface itself costs torque smoothness here.",
            (false, _) =>
                "The switching-observer CNTSMC is not twice as rough as the proposed scheme on every axis here, \
so these runs do not reproduce the paper's contrast in torque smoothness.",
        }
    );
    // Yaw IADU floor: a controller that tracks cancels D, so its torque varies at least as D3 does.
    let d3: Vec<f64> = us.trace.samples.iter().map(|s| s.d[2]).collect();
    let floor = iadu_of(&d3, us.trace.step);
    let paper_yaw = pp[2][3];
    let _ = writeln!(
        r,
        "\nThe IADU of D3 itself over the run (what a controller that tracks and so cancels D3 must at least spend) is \
{floor:.2} N.m.s; Table 2's proposed yaw IADU of {paper_yaw:.2} is {} it, ours is {:.2}.\n",
        if paper_yaw < floor { "below" } else { "not below" },
        us.metrics[2].iadu
    );
}

fn conventions(r: &mut String, runs: &Runs) {
    let _ = writeln!(
        r,
        "## Table 2 against both gain conventions and both readings of Theta(0) (usde-smc)\n\n*Reading of the \
paper:* it does not say whether the gains act on errors in rad or in deg, and its simulation text prints \
Theta(0) = (5, 5, 35) deg where the experiment starts at phi = -5 deg (design.md section 4: a likely sign slip).\n"
    );
    let cols = [
        ("rad, (5, 5, 35)", "paper-simulation"),
        ("deg, (5, 5, 35)", "paper-simulation-deg"),
        ("rad, (-5, 5, 35)", "theta0-neg-roll"),
        ("deg, (-5, 5, 35)", "theta0-neg-roll-deg"),
    ];
    let runs_of: Vec<&Run> = cols
        .iter()
        .map(|(_, s)| get(runs, s, ControllerKind::UsdeSmc))
        .collect();
    let _ = write!(r, "| index | paper |");
    for (label, _) in &cols {
        let _ = write!(r, " {label} |");
    }
    let _ = writeln!(r, "\n|---|---|---|---|---|---|");
    let pp = paper::table2_proposed();
    // (index, column of Table 2, digits, our value).
    type Row = (&'static str, usize, usize, fn(&[AxisMetrics; 3]) -> String);
    let rows: [Row; 4] = [
        ("std e (whole run) [deg]", 0, 4, |m| fmt3(m.map(|a| a.std_all), 4)),
        ("convergence time [s]", 1, 3, conv3),
        ("IAU [N.m.s]", 2, 2, |m| fmt3(m.map(|a| a.iau), 2)),
        ("IADU [N.m.s]", 3, 2, |m| fmt3(m.map(|a| a.iadu), 2)),
    ];
    for (name, j, digits, f) in rows {
        let _ = write!(r, "| {name} | {} |", fmt3([pp[0][j], pp[1][j], pp[2][j]], digits));
        for run in &runs_of {
            let _ = write!(r, " {} |", f(&run.metrics));
        }
        r.push('\n');
    }
    let all: Vec<(&str, f64)> = cols
        .iter()
        .zip(&runs_of)
        .map(|((l, _), run)| (*l, mean_rel_dev(&table2_pairs(&run.metrics, false))))
        .collect();
    let convs: Vec<(&str, f64)> = cols
        .iter()
        .zip(&runs_of)
        .map(|((l, _), run)| (*l, mean_rel_dev(&table2_pairs(&run.metrics, true))))
        .collect();
    let list = |v: &[(&str, f64)]| {
        v.iter()
            .map(|(l, d)| format!("{l}: {:.1} %", 100.0 * d))
            .collect::<Vec<_>>()
            .join("; ")
    };
    let _ = writeln!(
        r,
        "\nMean relative deviation from Table 2's proposed column over the 12 numbers above — {}. Closest: {}.\n\n\
Over the three convergence times alone — {}. Closest: {}.",
        list(&all),
        closest(&all),
        list(&convs),
        closest(&convs)
    );
    for (units, a, b) in [("rad", 0, 2), ("deg", 1, 3)] {
        let _ =
            writeln!(
            r,
            "\nGains in {units}: Theta(0) = (-5, 5, 35) deg brings the convergence times {} Table 2 than the printed \
(5, 5, 35) deg ({:.1} % against {:.1} % mean deviation).",
            if convs[b].1 < convs[a].1 { "closer to" } else { "no closer to" },
            100.0 * convs[b].1,
            100.0 * convs[a].1
        );
    }
    r.push('\n');
}

fn table3(r: &mut String, runs: &Runs, nn_sweep: &[(f64, [AxisMetrics; 3])]) {
    let _ = writeln!(r, "## Table 3: RBF-NN vs USDE (pitch)\n");
    let (nn, us) = (
        get(runs, P, ControllerKind::NnSmc),
        get(runs, P, ControllerKind::UsdeSmc),
    );
    let share = |x: &Run| 100.0 * x.ctrl_ns / (x.ctrl_ns + x.plant_ns);
    let (pn, pu) = (paper::TABLE3_NN, paper::TABLE3_USDE);
    let _ = writeln!(
        r,
        "| index | paper NN | paper USDE | ours NN | ours USDE |\n|---|---|---|---|---|"
    );
    let _ = writeln!(
        r,
        "| std e2 (whole run) [deg] | {} | {} | {:.3} | {:.3} |",
        pn[0], pu[0], nn.metrics[1].std_all, us.metrics[1].std_all
    );
    let _ = writeln!(
        r,
        "| std e2 (t >= 5 s) [deg] | - | - | {:.3} | {:.3} |",
        nn.metrics[1].std_ss, us.metrics[1].std_ss
    );
    let _ = writeln!(
        r,
        "| convergence time e2 [s] | {} | {} | {} | {} |",
        pn[1],
        pu[1],
        conv(nn.metrics[1].conv_time),
        conv(us.metrics[1].conv_time)
    );
    let _ = writeln!(
        r,
        "| controller time per step [ns] | - | - | {:.0} | {:.0} |",
        nn.ctrl_ns, us.ctrl_ns
    );
    let _ = writeln!(
        r,
        "| share of the loop (controller / (controller + plant)) | {} % | {} % | {:.1} % | {:.1} % |\n",
        pn[2],
        pu[2],
        share(nn),
        share(us)
    );
    let rbf = quadrotor_fmu::model::rbf_nn::RbfParams::grid(0.0);
    let span = |c: &[f64]| (c[0], c[c.len() - 1]);
    let ((e0, e1), (d0, d1)) = (span(&rbf.centres_e), span(&rbf.centres_e_dot));
    let _ = writeln!(
        r,
        "The RBF network costs {:.1}x the USDE per step (the paper's shares: {:.1}x). *Reading of the paper:* its \
0.9 % share includes MATLAB's whole Simulink run time; ours is against an RK4 plant step, so only the ratio compares. \
How the NN result depends on its adaptation gain Gamma ({} x {} Gaussian nodes on e in [{e0}, {e1}] rad, de in \
[{d0}, {d1}] rad/s, widths {} rad and {} rad/s, sigma = {}):\n",
        nn.ctrl_ns / us.ctrl_ns,
        pn[2] / pu[2],
        rbf.centres_e.len(),
        rbf.centres_e_dot.len(),
        rbf.width_e,
        rbf.width_e_dot,
        rbf.sigma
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
    let us_std = us.metrics[1].std_ss;
    let us_conv = us.metrics[1].conv_time.unwrap_or(f64::INFINITY);
    r.push('\n');
    for (g, m) in nn_sweep {
        let c = m[1].conv_time.unwrap_or(f64::INFINITY);
        let _ = writeln!(
            r,
            "- Gamma = {g}: pitch converges {} than the USDE ({} s against {us_conv:.3} s) and its steady pitch std is \
{} ({:.3} deg against {us_std:.3} deg).",
            if c > us_conv { "slower" } else { "no slower" },
            conv(m[1].conv_time),
            lower_higher(m[1].std_ss, us_std),
            m[1].std_ss
        );
    }
    let by_conv: Vec<(String, f64)> = nn_sweep
        .iter()
        .map(|(g, m)| {
            (
                format!("Gamma = {g}"),
                m[1].conv_time.map_or(f64::INFINITY, |c| (c - pn[1]).abs()),
            )
        })
        .collect();
    let scored: Vec<(&str, f64)> = by_conv.iter().map(|(l, d)| (l.as_str(), *d)).collect();
    let _ = writeln!(
        r,
        "\nClosest to the paper's NN pitch convergence time of {} s: {}.\n",
        pn[1],
        closest(&scored)
    );
}

fn fig4(r: &mut String) {
    let _ = writeln!(r, "## Fig. 4: reaching laws from s(0) = 10 (1 ms, explicit Euler)\n");
    let traces: Vec<Vec<f64>> = LAWS.iter().map(|(_, l)| simulate(l, 10.0, 1e-3, 5000)).collect();
    let first = |s: &[f64]| {
        s.iter()
            .position(|s| s.abs() < 0.01)
            .map_or(f64::INFINITY, |n| n as f64 * 1e-3)
    };
    let changes = |s: &[f64]| s.windows(2).filter(|w| w[0] * w[1] < 0.0).count();
    let _ = writeln!(r, "| law | first |s| < 0.01 [s] | sign changes in 5 s |\n|---|---|---|");
    for ((name, _), s) in LAWS.iter().zip(&traces) {
        let _ = writeln!(r, "| {name} | {:.3} | {} |", first(s), changes(s));
    }
    let t: Vec<f64> = traces.iter().map(|s| first(s)).collect();
    let n: Vec<usize> = traces.iter().map(|s| changes(s)).collect();
    let fastest = LAWS[t
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map_or(0, |(i, _)| i)]
    .0;
    let _ = writeln!(
        r,
        "\nSign changes: the DHRL {} (Table 1 values: {}, Fig. 3 values: {}), the ERL {} ({}), the PRL {} ({}). \
Fastest to |s| < 0.01: {fastest}. With the values printed under Fig. 3 the DHRL is {} than the ERL ({:.3} s against \
{:.3} s).{}\n",
        if n[0] == 0 && n[1] == 0 {
            "never crosses zero"
        } else {
            "crosses zero"
        },
        n[0],
        n[1],
        if n[2] > 0 { "chatters" } else { "does not chatter" },
        n[2],
        if n[3] > 0 { "chatters" } else { "does not chatter" },
        n[3],
        if t[1] > t[2] { "slower" } else { "not slower" },
        t[1],
        t[2],
        if fastest == LAWS[0].0 && t[1] > t[2] {
            " The paper's Fig. 4 shows the DHRL fastest, so it matches Table 1's values, not the ones printed under it."
        } else {
            ""
        }
    );
}

fn experiment(r: &mut String, runs: &Runs) {
    let _ = writeln!(
        r,
        "## Experiment cases (Section IV-C as a simulation: 4 ms, constant wind, pitch channel)\n"
    );
    let s = &get(runs, "experiment-case1", ControllerKind::UsdeSmc).scenario;
    let ratio = [0, 1, 2].map(|i| s.plant_inertia[(i, i)] / s.controller.inertia_nominal[(i, i)]);
    let d = s.disturbance.at(0.0);
    let _ = writeln!(
        r,
        "*Reading of the paper:* it gives neither the rig's true inertia nor the wind torque, so the scenario files \
assume them: true inertia I* x ({:.3}, {:.3}, {:.3}) like Section IV-A, wind torque ({}, {}, {}) N.m, no IMU noise, \
h = {} ms. Case 2 starts level in pitch (the printed Theta(0) already has theta = 15 deg).\n",
        ratio[0],
        ratio[1],
        ratio[2],
        d.x,
        d.y,
        d.z,
        s.step * 1e3
    );
    for (case, pc, pp) in paper::EXPERIMENT {
        let _ = writeln!(r, "{case}:\n\n| controller | std e2 [deg] | convergence e2 [s] | IAU M2 [N.m.s] | IADU M2 [N.m.s] |\n|---|---|---|---|---|");
        let _ = writeln!(
            r,
            "| paper CNTSMC | {} | {} | {} | {} |\n| paper proposed | {} | {} | {} | {} |",
            pc[0], pc[1], pc[2], pc[3], pp[0], pp[1], pp[2], pp[3]
        );
        for k in ControllerKind::ALL {
            let m = get(runs, case, k).metrics[1];
            let _ = writeln!(
                r,
                "| {} | {:.3} | {} | {:.2} | {:.2} |",
                k.name(),
                m.std_all,
                conv(m.conv_time),
                m.iau,
                m.iadu
            );
        }
        let (us, smo) = (
            get(runs, case, ControllerKind::UsdeSmc).metrics[1],
            get(runs, case, ControllerKind::CntsmcSmo).metrics[1],
        );
        let ours = [us.std_all, us.conv_time.unwrap_or(f64::INFINITY), us.iau, us.iadu];
        let theirs = [smo.std_all, smo.conv_time.unwrap_or(f64::INFINITY), smo.iau, smo.iadu];
        let agree = (0..4).filter(|&j| (ours[j] < theirs[j]) == (pp[j] < pc[j])).count();
        let _ = writeln!(
            r,
            "\nusde-smc against cntsmc-smo: std {}, convergence {}, IAU {}, IADU {}; the paper's proposed scheme is lower \
than its CNTSMC on {} of 4; our ranking agrees with the paper's on {agree} of 4.\n",
            lower_higher(ours[0], theirs[0]),
            if ours[1] < theirs[1] { "faster" } else { "not faster" },
            lower_higher(ours[2], theirs[2]),
            lower_higher(ours[3], theirs[3]),
            (0..4).filter(|&j| pp[j] < pc[j]).count()
        );
    }
    let _ = writeln!(
        r,
        "*Reading of the paper:* the experiment's IAU of 200-370 N.m.s comes from a real rig (hardware torques, noise, \
a 2.4 GHz link), so only the rankings above compare, not the magnitudes.\n"
    );
}

fn studies(r: &mut String, runs: &Runs, names: &[String]) {
    let _ = writeln!(r, "## Beyond the paper: IMU noise at 4 ms, and inertia uncertainty\n");
    let _ = writeln!(
        r,
        "Steady std of e over t >= 5 s [deg] (roll / pitch / yaw), and torque TV [N.m] summed over the axes:\n"
    );
    let studies: Vec<&String> = names
        .iter()
        .filter(|n| n.as_str() == P || n.as_str() == "noise-4ms" || n.starts_with("inertia"))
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
            let m = get(runs, n, k).metrics;
            let _ = write!(
                r,
                " {} (TV {:.0}) |",
                fmt3(m.map(|a| a.std_ss), 2),
                m.iter().map(|a| a.tv).sum::<f64>()
            );
        }
        r.push('\n');
    }
    let sum_std = |n: &str, k: ControllerKind| get(runs, n, k).metrics.iter().map(|m| m.std_ss).sum::<f64>();
    let sum_tv = |n: &str, k: ControllerKind| get(runs, n, k).metrics.iter().map(|m| m.tv).sum::<f64>();
    let ranked = |n: &str, f: &dyn Fn(&str, ControllerKind) -> f64| {
        let mut ks = ControllerKind::ALL.to_vec();
        ks.sort_by(|a, b| f(n, *a).total_cmp(&f(n, *b)));
        ks
    };
    let names_of = |ks: &[ControllerKind]| ks.iter().map(|k| k.name()).collect::<Vec<_>>().join(" < ");
    let _ = writeln!(
        r,
        "\nRanked by summed steady std (most precise first) — paper-simulation: {}; noise-4ms: {}.",
        names_of(&ranked(P, &sum_std)),
        names_of(&ranked("noise-4ms", &sum_std))
    );
    let _ = writeln!(
        r,
        "\nRanked by summed torque TV (smoothest first) — paper-simulation: {}; noise-4ms: {}.",
        names_of(&ranked(P, &sum_tv)),
        names_of(&ranked("noise-4ms", &sum_tv))
    );
    let _ = write!(r, "\nTV with noise at 4 ms relative to the noise-free 1 ms run:");
    for k in ControllerKind::ALL {
        let _ = write!(r, " {} x{:.2};", k.name(), sum_tv("noise-4ms", k) / sum_tv(P, k));
    }
    let _ = write!(
        r,
        "\n\nSpread of the summed steady std over the inertia sweep (max - min, deg):"
    );
    let sweep: Vec<&&String> = studies.iter().filter(|n| n.starts_with("inertia")).collect();
    let mut spreads = Vec::new();
    for k in ControllerKind::ALL {
        let v: Vec<f64> = sweep.iter().map(|n| sum_std(n, k)).collect();
        let spread =
            v.iter().copied().fold(f64::NEG_INFINITY, f64::max) - v.iter().copied().fold(f64::INFINITY, f64::min);
        let _ = write!(r, " {} {:.3};", k.name(), spread);
        spreads.push((k, spread, sum_std(P, k)));
    }
    let widest = spreads.iter().max_by(|a, b| a.1.total_cmp(&b.1)).expect("six");
    let rel = spreads.iter().map(|(_, s, base)| s / base).fold(0.0, f64::max);
    let us = ControllerKind::UsdeSmc;
    let pos = |ks: &[ControllerKind]| ks.iter().position(|k| *k == us).expect("listed") + 1;
    let (std_rank, tv_rank) = (ranked(P, &sum_std), ranked(P, &sum_tv));
    let _ =
        writeln!(
        r,
        "\n\nComputed: over I = I* x (1 + p), p from {}% to {}%, the widest spread is {:.3} deg ({}); the largest spread \
relative to a scheme's own summed steady std in the paper scenario is {:.0} %{}. In the paper scenario usde-smc ranks {} of {} on \
precision and {} of {} on smoothness; the most precise scheme is {} (TV {:.0} N.m, rank {} on smoothness) and the \
roughest {}. usde-smc's summed TV is {:.0} % of cascade-pid's and {:.0} % of indi's; its summed steady std is {} than \
cascade-pid's and {} than cntsmc-sto's.\n",
        crate::INERTIA_SWEEP_PCT[0],
        crate::INERTIA_SWEEP_PCT[crate::INERTIA_SWEEP_PCT.len() - 1],
        widest.1,
        widest.0.name(),
        100.0 * rel,
        if rel < 0.5 { ": the sweep separates the schemes little" } else { "" },
        pos(&std_rank),
        std_rank.len(),
        pos(&tv_rank),
        tv_rank.len(),
        std_rank[0].name(),
        sum_tv(P, std_rank[0]),
        pos_of(&tv_rank, std_rank[0]),
        tv_rank[tv_rank.len() - 1].name(),
        100.0 * sum_tv(P, us) / sum_tv(P, ControllerKind::CascadePid),
        100.0 * sum_tv(P, us) / sum_tv(P, ControllerKind::Indi),
        lower_higher(sum_std(P, us), sum_std(P, ControllerKind::CascadePid)),
        lower_higher(sum_std(P, us), sum_std(P, ControllerKind::CntsmcSto)),
    );
}

fn pos_of(ks: &[ControllerKind], k: ControllerKind) -> usize {
    ks.iter().position(|x| *x == k).expect("listed") + 1
}
