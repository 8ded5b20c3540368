//! System tests: the built `.fmu` files driven by the Rust co-simulation master.
//! Needs `cargo build-fmu` first (the README's test command does it).

use std::path::{Path, PathBuf};

use quadrotor_fmu::cosim::run::run;
use quadrotor_fmu::cosim::scenario::{GainUnitsSpec, Scenario};
use quadrotor_fmu::model::closed_loop::{self, Scenario as LibScenario};
use quadrotor_fmu::model::smc::GainUnits;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn fmu_dir() -> PathBuf {
    let dir = root().join("dist");
    for f in ["QuadrotorAttitude.fmu", "UsdeSmcController.fmu"] {
        assert!(
            dir.join(f).exists(),
            "{} is missing: run `cargo build-fmu` (or the README's test command)",
            dir.join(f).display()
        );
    }
    dir
}

fn scenario(name: &str) -> Scenario {
    Scenario::load(&root().join("scenarios").join(name)).expect("scenario loads")
}

/// The FMI path adds no error: the Rust master's closed loop equals the library closed loop to 1e-12.
#[test]
fn fmu_closed_loop_equals_library_closed_loop() {
    let mut scn = scenario("paper-simulation.toml");
    scn.set_duration(20.0);
    for (spec, units) in [
        (GainUnitsSpec::Rad, GainUnits::Rad),
        (GainUnitsSpec::Deg, GainUnits::Deg),
    ] {
        let fmu = run(&scn, &fmu_dir(), spec, |_| {}).expect("FMU run");
        let mut lib_scn = LibScenario::paper_simulation(units);
        lib_scn.duration = 20.0;
        let lib = closed_loop::run(&lib_scn).expect("library run");
        assert_eq!(fmu.recording.rows(), lib.samples.len());
        let cols: Vec<Vec<f64>> = [
            "phi", "theta", "psi", "p", "q", "r", "M_x", "M_y", "M_z", "G_hat_1", "G_hat_2", "G_hat_3", "s_1", "e_2",
            "tau_3",
        ]
        .iter()
        .map(|c| fmu.recording.column(c).unwrap())
        .collect();
        let mut worst: f64 = 0.0;
        for (n, s) in lib.samples.iter().enumerate() {
            let expected = [
                s.state.attitude.x,
                s.state.attitude.y,
                s.state.attitude.z,
                s.state.omega.x,
                s.state.omega.y,
                s.state.omega.z,
                s.control.m.x,
                s.control.m.y,
                s.control.m.z,
                s.control.g_hat.x,
                s.control.g_hat.y,
                s.control.g_hat.z,
                s.control.s.x,
                s.control.e.y,
                s.control.tau.z,
            ];
            for (c, e) in cols.iter().zip(expected) {
                worst = worst.max((c[n] - e).abs());
            }
        }
        assert!(worst <= 1e-12, "{spec:?}: FMU vs library differ by up to {worst:e}");
        // The true lumped disturbance recomputed from the FMU recording matches the library's.
        let g_err = fmu
            .g_true
            .iter()
            .zip(&lib.samples)
            .map(|(g, s)| (g[1] - s.g.y).abs())
            .fold(0.0, f64::max);
        assert!(g_err < 1e-9, "G differs by {g_err:e}");
    }
}

/// Section IV-C (noise off): every axis converges and stays within ±1.5° after 2 s.
#[test]
fn experiment_scenario_converges_and_stays_within_1_5_deg() {
    let scn = scenario("paper-experiment.toml");
    assert_eq!(scn.step(), 0.004);
    for units in [GainUnitsSpec::Rad, GainUnitsSpec::Deg] {
        let r = run(&scn, &fmu_dir(), units, |_| {}).expect("experiment runs");
        let t = r.recording.column("time").unwrap();
        for e_name in ["e_1", "e_2", "e_3"] {
            let e = r.recording.column(e_name).unwrap();
            let worst = t
                .iter()
                .zip(&e)
                .filter(|(t, _)| **t >= 2.0)
                .map(|(_, e)| e.abs().to_degrees())
                .fold(0.0, f64::max);
            assert!(worst < 1.5, "{units:?} {e_name}: |e| up to {worst} deg after 2 s");
        }
    }
}

/// With seeded IMU noise the run is reproducible and still tracks.
#[test]
fn noisy_experiment_is_reproducible() {
    let mut scn = scenario("paper-experiment.toml");
    scn.noise.as_mut().unwrap().enabled = true;
    scn.set_duration(5.0);
    let a = run(&scn, &fmu_dir(), GainUnitsSpec::Rad, |_| {}).unwrap();
    let b = run(&scn, &fmu_dir(), GainUnitsSpec::Rad, |_| {}).unwrap();
    assert_eq!(a.recording.data, b.recording.data);
    scn.noise.as_mut().unwrap().seed += 1;
    let c = run(&scn, &fmu_dir(), GainUnitsSpec::Rad, |_| {}).unwrap();
    assert_ne!(a.recording.data, c.recording.data);
}

#[test]
fn bad_scenario_files_name_file_line_and_field() {
    let path = Path::new("bad.toml");
    let good = std::fs::read_to_string(root().join("scenarios/paper-simulation.toml")).unwrap();
    let err = Scenario::parse(&good.replace("step = 0.001", "step = -1.0"), path)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("bad.toml") && err.contains("line 5") && err.contains("step"),
        "{err}"
    );
    let err = Scenario::parse(&good.replace("duration = 60.0", "duraton = 60.0"), path)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("bad.toml") && err.contains("line 4") && err.contains("duraton"),
        "{err}"
    );
    let err = Scenario::parse(
        &good.replace(
            "kind = \"sine\", amplitude = 10.0",
            "kind = \"sinus\", amplitude = 10.0",
        ),
        path,
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("sinus") && err.contains("line"), "{err}");
}

#[test]
fn plots_are_written_as_png() {
    use quadrotor_fmu::cosim::output::{plot, Panel, Series};
    let dir = std::env::temp_dir().join(format!("quadrotor-fmu-plot-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let t: Vec<f64> = (0..500).map(|i| i as f64 * 0.01).collect();
    let y: Vec<f64> = t.iter().map(|t| t.sin()).collect();
    let path = dir.join("p.png");
    let panel = Panel {
        y_label: "y",
        series: vec![Series {
            label: "sin",
            color: plotters::style::RGBColor(0, 0, 255),
            y: &y,
        }],
    };
    plot(&path, "test", &t, &[panel]).expect("plot written");
    let bytes = std::fs::read(&path).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    assert!(bytes.len() > 5_000, "suspiciously small PNG: {} bytes", bytes.len());
    std::fs::remove_dir_all(&dir).ok();
}

/// The `controller` structural parameter selects a baseline inside the FMU; each equals its library run.
#[test]
fn baselines_selected_in_the_fmu_equal_the_library() {
    use quadrotor_fmu::model::controller::ControllerKind;
    for kind in [
        ControllerKind::CntsmcSto,
        ControllerKind::NnSmc,
        ControllerKind::CascadePid,
        ControllerKind::Indi,
    ] {
        let mut scn = scenario("paper-simulation.toml");
        scn.set_duration(5.0);
        scn.controller.insert("controller".into(), kind.code() as f64);
        let fmu = run(&scn, &fmu_dir(), GainUnitsSpec::Rad, |_| {}).expect("FMU run");
        let mut lib_scn = LibScenario::paper_simulation(GainUnits::Rad);
        lib_scn.duration = 5.0;
        lib_scn.controller_kind = kind;
        let lib = closed_loop::run(&lib_scn).expect("library run");
        let m_y = fmu.recording.column("M_y").unwrap();
        let theta = fmu.recording.column("theta").unwrap();
        let worst = lib
            .samples
            .iter()
            .enumerate()
            .map(|(n, s)| {
                (m_y[n] - s.control.m.y)
                    .abs()
                    .max((theta[n] - s.state.attitude.y).abs())
            })
            .fold(0.0, f64::max);
        assert!(worst <= 1e-12, "{}: FMU vs library differ by {worst:e}", kind.name());
    }
}
