//! Writes the library closed loop of Section IV-A as CSV, the reference the FMU paths are checked against.
//!
//! `cargo run --release --example reference_trace -- DIR` writes `DIR/paper-simulation-rad.csv` and
//! `DIR/paper-simulation-deg.csv` (column `time`, then columns named as the FMU variables) and
//! `DIR/paper-simulation-metrics.json` (Table 2's indices for both gain-unit conventions), and
//! `DIR/paper-simulation-tuned.csv` with `DIR/paper-simulation-tuned.json`: 20 s in rad whose gains
//! switch at 10 s to [`TUNED`] (the reference of a master tuning the controller FMU between steps).

use std::fmt::Write as _;
use std::path::PathBuf;

use quadrotor_fmu::model::closed_loop::{run, GainSwitch, Scenario, Trace};
use quadrotor_fmu::model::reaching_law::ReachingLaw;
use quadrotor_fmu::model::smc::{GainUnits, SmcParams};

/// The gain switch of the tuned reference: at [`TUNED_AT`] the controller FMU's tunable parameters
/// of these names take these values.
const TUNED_AT: f64 = 10.0;
const TUNED: [(&str, f64); 6] = [
    ("k1_1", 5.0),
    ("k1_3", 2.0),
    ("k2_2", 1.0),
    ("mu_1", 3.0),
    ("b", 0.2),
    ("k", 0.02),
];

/// Sets the gain of `p` that the controller FMU's tunable parameter `name` is (`a`, `b`, `k`, or a
/// per-axis `k1_i`, `k2_i`, `k3_i`, `mu_i`).
fn set_gain(p: &mut SmcParams, name: &str, value: f64) {
    fn dhrl(law: &mut ReachingLaw) -> [&mut f64; 4] {
        match law {
            ReachingLaw::Dhrl { a, b, k1, k2 } => [a, b, k1, k2],
            _ => unreachable!("Table 1's reaching law is the DHRL"),
        }
    }
    match name.split_once('_') {
        None if name == "k" => p.k = value,
        None => {
            let which = if name == "a" { 0 } else { 1 };
            p.reaching.iter_mut().for_each(|law| *dhrl(law)[which] = value);
        }
        Some((group, axis)) => {
            let i = axis.parse::<usize>().expect("axis 1..3") - 1;
            match group {
                "k1" => *dhrl(&mut p.reaching[i])[2] = value,
                "k2" => *dhrl(&mut p.reaching[i])[3] = value,
                "k3" => p.k3[i] = value,
                _ => p.mu[i] = value,
            }
        }
    }
}

fn csv(trace: &Trace) -> String {
    let mut out = String::from(
        "time,phi,theta,psi,p,q,r,phi_ref,theta_ref,psi_ref,M_x,M_y,M_z,D_x,D_y,D_z,G_hat_1,G_hat_2,G_hat_3,G_1,G_2,G_3,s_1,s_2,s_3,e_1,e_2,e_3,tau_1,tau_2,tau_3\n",
    );
    for s in &trace.samples {
        let c = &s.control;
        let cols = [s.t]
            .into_iter()
            .chain(s.state.attitude.iter().copied())
            .chain(s.state.omega.iter().copied())
            .chain(s.command.x_d.iter().copied())
            .chain(c.m.iter().copied())
            .chain(s.d.iter().copied())
            .chain(c.g_hat.iter().copied())
            .chain(s.g.iter().copied())
            .chain(c.s.iter().copied())
            .chain(c.e.iter().copied())
            .chain(c.tau.iter().copied());
        for (i, x) in cols.enumerate() {
            if i > 0 {
                out.push(',');
            }
            let _ = write!(out, "{x:e}");
        }
        out.push('\n');
    }
    out
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "target/reference".into()));
    std::fs::create_dir_all(&dir)?;
    let mut metrics = String::from("{");
    for (label, units) in [("rad", GainUnits::Rad), ("deg", GainUnits::Deg)] {
        let trace = run(&Scenario::paper_simulation(units))?;
        std::fs::write(dir.join(format!("paper-simulation-{label}.csv")), csv(&trace))?;
        let m = trace.metrics();
        let field = |f: fn(&quadrotor_fmu::model::metrics::AxisMetrics) -> f64| {
            format!("[{:e}, {:e}, {:e}]", f(&m[0]), f(&m[1]), f(&m[2]))
        };
        if label == "deg" {
            metrics.push(',');
        }
        let _ = write!(
            metrics,
            "\"{label}\": {{\"std_all\": {}, \"std_ss\": {}, \"conv_time\": {}, \"IAU\": {}, \"IADU\": {}, \"TV\": {}}}",
            field(|a| a.std_all),
            field(|a| a.std_ss),
            field(|a| a.conv_time.unwrap_or(f64::MAX)),
            field(|a| a.iau),
            field(|a| a.iadu),
            field(|a| a.tv),
        );
    }
    metrics.push('}');
    std::fs::write(dir.join("paper-simulation-metrics.json"), metrics)?;

    let mut scn = Scenario::paper_simulation(GainUnits::Rad);
    scn.duration = 2.0 * TUNED_AT;
    let mut gains = scn.controller.clone();
    TUNED
        .iter()
        .for_each(|&(name, value)| set_gain(&mut gains, name, value));
    scn.gain_schedule = vec![GainSwitch { at: TUNED_AT, gains }];
    std::fs::write(dir.join("paper-simulation-tuned.csv"), csv(&run(&scn)?))?;
    let gains: Vec<String> = TUNED.iter().map(|(n, v)| format!("\"{n}\": {v:e}")).collect();
    std::fs::write(
        dir.join("paper-simulation-tuned.json"),
        format!(
            "{{\"at\": {TUNED_AT:e}, \"duration\": {:e}, \"gains\": {{{}}}}}",
            scn.duration,
            gains.join(", ")
        ),
    )?;
    println!("wrote {}", dir.display());
    Ok(())
}
