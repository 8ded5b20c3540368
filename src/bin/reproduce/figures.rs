//! The report's figures: Fig. 4 (reaching laws), Figs. 8–9 (proposed vs CNTSMC), Fig. 10 (estimates).

use std::collections::BTreeMap;
use std::path::Path;

use quadrotor_fmu::cosim::output::{plot, Panel, Series, PALETTE};
use quadrotor_fmu::model::controller::ControllerKind;
use quadrotor_fmu::model::reaching_law::simulate;

use crate::{col, Run, LAWS};

pub fn figures(dir: &Path, runs: &BTreeMap<(String, ControllerKind), Run>) -> Result<Vec<String>, String> {
    let mut written = Vec::new();
    // Fig. 4: reaching laws from s(0) = 10 at 1 ms.
    let n = 5000;
    let t: Vec<f64> = (0..=n).map(|i| i as f64 * 1e-3).collect();
    let traces: Vec<Vec<f64>> = LAWS.iter().map(|(_, l)| simulate(l, 10.0, 1e-3, n)).collect();
    let series = LAWS
        .iter()
        .zip(&traces)
        .enumerate()
        .map(|(i, ((name, _), y))| Series {
            label: name,
            color: PALETTE[i],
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
                        color: PALETTE[j],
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
                    color: PALETTE[1],
                    y: &g_true[i],
                },
                Series {
                    label: "USDE",
                    color: PALETTE[0],
                    y: &usde[i],
                },
                Series {
                    label: "RBF-NN",
                    color: PALETTE[2],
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
