//! System tests: the built `.fmu` files driven by the Rust co-simulation master.
//! Needs `cargo build-fmu` first (the README's test command does it).

use std::path::{Path, PathBuf};

use quadrotor_fmu::cosim::run::{run, RunResult};
use quadrotor_fmu::cosim::scenario::validate::parse;
use quadrotor_fmu::cosim::scenario::{Record, ScenarioFile};
use quadrotor_fmu::model::closed_loop::{self, MeasurementNoise, Scenario as LibScenario, Trace};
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

fn scenario(name: &str) -> ScenarioFile {
    ScenarioFile::load(&root().join("scenarios").join(name)).expect("scenario loads")
}

/// The largest difference between an FMU run and a library run over the states, M, Ĝ, s, e and τ.
fn worst_difference(fmu: &RunResult, lib: &Trace) -> f64 {
    assert_eq!(fmu.recording.rows(), lib.samples.len());
    let names = [
        "phi", "theta", "psi", "p", "q", "r", "M_x", "M_y", "M_z", "G_hat_1", "G_hat_2", "G_hat_3", "s_1", "s_2",
        "s_3", "e_1", "e_2", "e_3", "tau_1", "tau_2", "tau_3",
    ];
    let cols: Vec<Vec<f64>> = names.iter().map(|c| fmu.recording.column(c).unwrap()).collect();
    let mut worst: f64 = 0.0;
    for (n, s) in lib.samples.iter().enumerate() {
        let c = &s.control;
        let expected = [s.state.attitude, s.state.omega, c.m, c.g_hat, c.s, c.e, c.tau];
        for (k, col) in cols.iter().enumerate() {
            worst = worst.max((col[n] - expected[k / 3][k % 3]).abs());
        }
    }
    worst
}

/// The FMI path adds no error: the Rust master's closed loop equals the library closed loop to 1e-12.
#[test]
fn fmu_closed_loop_equals_library_closed_loop() {
    let mut scn = scenario("paper-simulation.toml");
    scn.scenario.duration = 20.0;
    for units in GainUnits::ALL {
        let fmu = run(&scn, &fmu_dir(), units, |_| {}).expect("FMU run");
        let mut lib_scn = LibScenario::paper_simulation(units);
        lib_scn.duration = 20.0;
        let lib = closed_loop::run(&lib_scn).expect("library run");
        let worst = worst_difference(&fmu, &lib);
        assert!(worst <= 1e-12, "{units:?}: FMU vs library differ by up to {worst:e}");
        // The true lumped disturbance recomputed from the FMU recording matches the library's.
        let g_err = fmu
            .g_true()
            .unwrap()
            .iter()
            .zip(&lib.samples)
            .map(|(g, s)| (g - s.g).abs().max())
            .fold(0.0, f64::max);
        assert!(g_err < 1e-9, "G differs by {g_err:e}");
    }
}

/// With IMU noise on, both paths draw the same numbers (one generator, one draw order), so the FMU
/// run still equals the library run of the same typed scenario to 1e-12 — and the noise is really on.
#[test]
fn noisy_fmu_closed_loop_equals_noisy_library_closed_loop() {
    for name in ["paper-simulation.toml", "paper-experiment.toml"] {
        let mut file = scenario(name);
        file.declared_noise.get_or_insert(MeasurementNoise {
            seed: 11,
            attitude_std: 0.1f64.to_radians(),
            rate_std: 0.2f64.to_radians(),
        });
        file.enable_noise().unwrap();
        file.scenario.duration = 10.0;
        // Ĝ, s and τ are compared too: record every output (paper-experiment.toml records the wired default).
        file.record = Record::All;
        for units in GainUnits::ALL {
            let fmu = run(&file, &fmu_dir(), units, |_| {}).expect("noisy FMU run");
            let lib = closed_loop::run(&file.with_units(units)).expect("noisy library run");
            let worst = worst_difference(&fmu, &lib);
            eprintln!("{name} ({units:?}), noise on: FMU vs library differ by up to {worst:e}");
            assert!(
                worst <= 1e-12,
                "{name} {units:?}: noisy FMU vs library differ by up to {worst:e}"
            );
            let noise = lib
                .samples
                .iter()
                .map(|s| (s.measured.omega - s.state.omega).abs().max())
                .fold(0.0, f64::max);
            assert!(
                noise > 1e-3,
                "{name}: the measurement noise is off (largest |Ω̃ − Ω| = {noise:e})"
            );
        }
    }
}

/// Section IV-C (noise off): every axis converges and stays within the paper's ±1.5° after 2 s, and
/// within a regression bound 1.3× our measured worst |e| (rad gains 0.115/0.0057/0.093°, deg gains
/// 0.165/0.022/0.116°; 9–260× inside the paper's bound), so a loss of accuracy shows long before
/// the paper's bound would.
#[test]
fn experiment_scenario_stays_within_the_papers_bound_and_its_regression_bound() {
    const PAPER_BOUND_DEG: f64 = 1.5;
    let regression_deg = |units: GainUnits| match units {
        GainUnits::Rad => [0.150, 0.0075, 0.121],
        GainUnits::Deg => [0.215, 0.029, 0.151],
    };
    let scn = scenario("paper-experiment.toml");
    assert_eq!(scn.scenario.step, 0.004);
    for units in GainUnits::ALL {
        let r = run(&scn, &fmu_dir(), units, |_| {}).expect("experiment runs");
        let t = r.recording.column("time").unwrap();
        for (e_name, bound) in ["e_1", "e_2", "e_3"].into_iter().zip(regression_deg(units)) {
            let e = r.recording.column(e_name).unwrap();
            let worst = t
                .iter()
                .zip(&e)
                .filter(|(t, _)| **t >= 2.0)
                .map(|(_, e)| e.abs().to_degrees())
                .fold(0.0, f64::max);
            assert!(
                worst < PAPER_BOUND_DEG,
                "{units:?} {e_name}: |e| up to {worst} deg after 2 s"
            );
            assert!(
                worst < bound,
                "{units:?} {e_name}: |e| up to {worst} deg after 2 s, beyond the regression bound {bound} deg"
            );
        }
    }
}

/// With seeded IMU noise the run is reproducible and still tracks.
#[test]
fn noisy_experiment_is_reproducible() {
    let mut scn = scenario("paper-experiment.toml");
    scn.enable_noise().unwrap();
    scn.scenario.duration = 5.0;
    let a = run(&scn, &fmu_dir(), GainUnits::Rad, |_| {}).unwrap();
    let b = run(&scn, &fmu_dir(), GainUnits::Rad, |_| {}).unwrap();
    assert_eq!(a.recording.data, b.recording.data);
    scn.scenario.noise.as_mut().unwrap().seed += 1;
    let c = run(&scn, &fmu_dir(), GainUnits::Rad, |_| {}).unwrap();
    assert_ne!(a.recording.data, c.recording.data);
}

#[test]
fn bad_scenario_files_name_file_line_and_field() {
    let good = std::fs::read_to_string(root().join("scenarios/paper-simulation.toml")).unwrap();
    // The error of the paper scenario with `from` replaced by `to`, which must name every one of `expect`.
    let check = |from: &str, to: &str, expect: &[&str]| {
        let err = parse(&good.replace(from, to), Path::new("bad.toml"))
            .unwrap_err()
            .to_string();
        assert!(expect.iter().all(|e| err.contains(e)), "{err}: expected {expect:?}");
    };
    check("step = 0.001", "step = -1.0", &["bad.toml", "line 5", "step"]);
    check("duration = 60.0", "duraton = 60.0", &["bad.toml", "line 4", "duraton"]);
    check(
        "kind = \"sine\", amplitude = 10.0",
        "kind = \"sinus\", amplitude = 10.0",
        &["sinus", "line"],
    );
    // A name the typed scenario does not hold is set on the FMU by name: the FMU refuses it when the
    // loop is built, and the error still names the file, the line and the section.
    let typo = parse(&good.replace("k = 0.05", "kk = 0.05"), Path::new("bad.toml")).unwrap();
    let Err(err) = run(&typo, &fmu_dir(), GainUnits::Rad, |_| {}) else {
        panic!("the controller FMU took a parameter it does not have");
    };
    let err = err.to_string();
    assert!(
        err.starts_with("scenario bad.toml: line 31: [controller] `kk`: FMU controller has no variable named \"kk\""),
        "{err}"
    );
    check("I_zz = 0.486", "I_zz = 0.486\nphi_0 = 0.1", &["[initial]", "phi_0"]);
    check("k = 0.05", "k = 0.05\ncontroller = 9", &["`controller` = 9", "line 32"]);
}

/// A scenario file becomes the typed scenario: angles in rad, parameters on their fields, and what
/// the file leaves out at the defaults of Section IV-A.
#[test]
fn scenario_file_becomes_the_typed_scenario() {
    let file = scenario("paper-experiment.toml");
    let s = &file.scenario;
    assert_eq!(s.initial.attitude.x, -5f64.to_radians());
    assert_eq!(s.plant_inertia[(1, 1)], 0.0178);
    assert_eq!(s.controller.inertia_nominal[(2, 2)], 0.039);
    assert_eq!(s.controller.k3, [1.0, 1.0, 1.5]);
    assert_eq!(s.step, 0.004);
    assert!(s.noise.is_none(), "the file's noise is off");
    assert_eq!(file.declared_noise.unwrap().attitude_std, 0.1f64.to_radians());
    assert_eq!(file.gain_units, GainUnits::ALL);
    assert_eq!(file.with_units(GainUnits::Deg).controller.units, GainUnits::Deg);
}

/// A CSV-played disturbance is the model's time table on both paths: FMU and library agree to 1e-12.
#[test]
fn csv_disturbance_plays_the_same_on_both_paths() {
    let dir = std::env::temp_dir().join(format!("quadrotor-fmu-csv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let rows: String = (0..=40)
        .map(|k| {
            let t = k as f64 * 0.05;
            format!("{t},{},{},{}\n", 0.5 * (3.0 * t).sin(), 0.2 - 0.1 * t, 0.3)
        })
        .collect();
    std::fs::write(dir.join("wind.csv"), format!("time,D_x,D_y,D_z\n{rows}")).unwrap();
    let good = std::fs::read_to_string(root().join("scenarios/paper-simulation.toml")).unwrap();
    let a = good.find("[disturbance]").unwrap();
    let text = format!("{}[disturbance]\nkind = \"csv\"\npath = \"wind.csv\"\n", &good[..a]);
    let mut file = parse(&text, &dir.join("wind.toml")).expect("CSV scenario parses");
    file.scenario.duration = 3.0;
    let fmu = run(&file, &fmu_dir(), GainUnits::Rad, |_| {}).expect("FMU run");
    let lib = closed_loop::run(&file.with_units(GainUnits::Rad)).expect("library run");
    let worst = worst_difference(&fmu, &lib);
    assert!(
        worst <= 1e-12,
        "CSV disturbance: FMU vs library differ by up to {worst:e}"
    );
    // Interpolated between rows and held after the last one (t = 2 s).
    let d_x = fmu.recording.column("D_x").unwrap();
    assert!(
        (d_x[25] - 0.25 * 0.15f64.sin()).abs() < 1e-12,
        "D_x(0.025) = {}",
        d_x[25]
    );
    assert_eq!(d_x[2999], 0.5 * (3.0f64 * 2.0).sin());
    std::fs::remove_dir_all(&dir).ok();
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
        scn.scenario.duration = 5.0;
        scn.scenario.controller_kind = kind;
        let fmu = run(&scn, &fmu_dir(), GainUnits::Rad, |_| {}).expect("FMU run");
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

/// Issue #14: the command and the disturbance from the AttitudeReference and WindDisturbance FMUs
/// (`[sources]` in the scenario file) give the two-FMU result: the four-FMU paper scenario equals the
/// one whose signals the master computes to 1e-12 over every recorded column. (Not bit for bit: the
/// FMUs evaluate their signals at their own time t_n + h, the master at t0 + (n + 1)·h, which differ
/// in the last bit; measured worst difference 8.9e-15.)
#[test]
fn four_fmu_loop_equals_the_two_fmu_loop() {
    let text = std::fs::read_to_string(root().join("scenarios/paper-simulation.toml")).unwrap();
    let path = root().join("scenarios/paper-simulation.toml");
    let mut two = parse(&text, &path).unwrap();
    let mut four = parse(
        &format!("{text}\n[sources]\ncommand = \"fmu\"\ndisturbance = \"fmu\"\n"),
        &path,
    )
    .unwrap();
    assert!(four.reference_fmu.is_some() && four.wind_fmu.is_some());
    for f in ["AttitudeReference.fmu", "WindDisturbance.fmu"] {
        assert!(fmu_dir().join(f).exists(), "{f} missing: run `cargo build-fmu`");
    }
    two.scenario.duration = 10.0;
    four.scenario.duration = 10.0;
    for units in GainUnits::ALL {
        let a = run(&two, &fmu_dir(), units, |_| {}).expect("two-FMU run");
        let b = run(&four, &fmu_dir(), units, |_| {}).expect("four-FMU run");
        assert_eq!(a.recording.columns, b.recording.columns);
        let worst = a
            .recording
            .data
            .iter()
            .zip(&b.recording.data)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-12, "{units:?}: worst difference {worst:e}");
        for (ma, mb) in a.metrics.iter().zip(&b.metrics) {
            assert!(
                (ma.iau - mb.iau).abs() < 1e-9 && (ma.std_all - mb.std_all).abs() < 1e-9,
                "{ma:?} vs {mb:?}"
            );
        }
    }
    // A step command has no AttitudeReference form: a clear error, not a silently different run.
    let stepped = text.replace(
        "psi = { kind = \"constant\", value = 40.0 }",
        "psi = { kind = \"step\", time = 1.0, final = 40.0 }",
    );
    let file = parse(&format!("{stepped}\n[sources]\ncommand = \"fmu\"\n"), &path).unwrap();
    let e = run(&file, &fmu_dir(), GainUnits::Rad, |_| {})
        .err()
        .expect("refused")
        .to_string();
    assert!(e.contains("has no AttitudeReference form"), "{e}");
}
