//! The communication-step limits the controller FMU's documentation states
//! (`UsdeSmcController::STEP_LIMITS`), measured with the Rust master on the built `.fmu` files in
//! both connection orders: each stated (order, h, behaviour) must be what the paper scenario does.
//! Needs `cargo build-fmu` first (the README's test command does it).

use std::path::PathBuf;

use quadrotor_fmu::cosim::scenario::{build_master_with, Connection, FmuSet, ScenarioFile, Wiring};
use quadrotor_fmu::fmus::usde_smc_controller::{LoopBehaviour, STEP_LIMITS};
use quadrotor_fmu::model::smc::GainUnits;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs the paper scenario (Section IV-A, gains in rad) at step `h` with `connection`.
fn behaviour(connection: Connection, h: f64) -> (LoopBehaviour, String) {
    let file = ScenarioFile::load(&root().join("scenarios/paper-simulation.toml")).expect("scenario");
    let mut scn = file.with_units(GainUnits::Rad);
    scn.step = h;
    let fmus = FmuSet::in_dir(&root().join("dist"));
    let mut wiring = build_master_with(
        &scn,
        &fmus,
        1.0,
        Wiring {
            connection,
            ..Wiring::default()
        },
    )
    .expect("FMUs load (run `cargo build-fmu`)");
    match wiring.run(&scn, |_| {}) {
        Err(e) => (LoopBehaviour::Diverges, e.to_string()),
        Ok(rec) => {
            let t = rec.column("time").unwrap();
            let worst = ["e_1", "e_2", "e_3"]
                .iter()
                .flat_map(|c| {
                    let e = rec.column(c).unwrap();
                    e.into_iter().zip(&t).filter(|(_, &t)| t >= 30.0).map(|(e, _)| e.abs())
                })
                .fold(0.0, f64::max)
                .to_degrees();
            (
                LoopBehaviour::classify(worst),
                format!("largest |e| over the last 30 s {worst:.3} deg"),
            )
        }
    }
}

#[test]
fn the_documented_step_limits_are_what_the_loop_does() {
    for limit in STEP_LIMITS {
        let connection = if limit.one_step_delayed {
            Connection::OneStepDelayed
        } else {
            Connection::Canonical
        };
        let (got, detail) = behaviour(connection, limit.h);
        println!("{connection:?} h = {} ms: {got:?} ({detail})", limit.h * 1e3);
        assert_eq!(got, limit.behaviour, "{connection:?} at h = {} s: {detail}", limit.h);
    }
}

/// The README's sentence on the step limits is the measured table's.
#[test]
fn the_closed_loop_page_states_the_measured_limits() {
    let ms = |delayed: bool| -> Vec<f64> {
        let limits: Vec<_> = STEP_LIMITS.iter().filter(|l| l.one_step_delayed == delayed).collect();
        let behaviours: Vec<_> = limits.iter().map(|l| l.behaviour).collect();
        assert_eq!(
            behaviours,
            [
                LoopBehaviour::Tracks,
                LoopBehaviour::LimitCycle,
                LoopBehaviour::Diverges
            ]
        );
        limits.iter().map(|l| (l.h * 1e3).round()).collect()
    };
    let (c, d) = (ms(false), ms(true));
    let sentence = format!(
        "in the canonical order the loop tracks at h = {} ms, limit-cycles at {} ms and diverges at {} ms; with \
         one-step-delayed connections it tracks at {} ms, limit-cycles at {} ms and diverges at {} ms.",
        c[0], c[1], c[2], d[0], d[1], d[2]
    );
    let page = std::fs::read_to_string(root().join("docs/CLOSED_LOOP.md")).unwrap();
    assert!(
        page.replace('\n', " ").contains(&sentence),
        "docs/CLOSED_LOOP.md does not say: {sentence}"
    );
}
