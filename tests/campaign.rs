//! Campaign files (issue #17): parsing with errors that name the field, the run-id → inputs map,
//! and short runs through the FMUs in dist/ (a gimbal-lock failure carries the FMU's message).

use std::path::PathBuf;

use quadrotor_fmu::cosim::campaign::Campaign;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A campaign file in the repository root's `campaigns/` folder (so `../scenarios/…` resolves).
fn parse(text: &str) -> Result<Campaign, String> {
    Campaign::parse(text, &root().join("campaigns").join("test.toml"), None).map_err(|e| e.to_string())
}

const BASE: &str = "scenario = \"../scenarios/paper-simulation.toml\"\nduration = 0.5\n";

fn error_of(extra: &str) -> String {
    parse(&format!("{BASE}{extra}")).expect_err("must be refused")
}

#[test]
fn campaign_errors_say_campaign_and_name_no_rust_type() {
    for (extra, said) in [
        (
            "[vary]\n\"plant.I_xx\" = 3\n",
            "expected a distribution: { uniform = [lo, hi] } or { normal = [mean, std] }",
        ),
        (
            "noise = \"sometimes\"\n",
            "unknown variant `sometimes`, expected one of `scenario`, `off`, `per_run`",
        ),
    ] {
        let e = error_of(extra);
        assert!(e.starts_with("campaign ") && e.contains(said), "{e}");
        assert!(
            !e.contains("struct") && !e.contains("Spec") && !e.contains("enum"),
            "{e}"
        );
    }
}

#[test]
fn a_metric_no_run_defines_is_said_at_parse_time() {
    // BASE's runs are 0.5 s: the steady-state std (t >= 5 s) has no sample.
    let e = error_of("metrics = [\"iau_1\", \"std_ss_deg_2\"]\n");
    assert!(
        e.contains(
            "line 3: field `metrics`: `std_ss_deg_2` is undefined for runs of 0.5 s: its window starts at t = 5 s"
        ),
        "{e}"
    );
    let c = parse(BASE).unwrap();
    assert_eq!(c.undefined_metrics(), ["std_ss_deg_1", "std_ss_deg_2", "std_ss_deg_3"]);
    assert!(parse(&BASE.replace("0.5", "6.0"))
        .unwrap()
        .undefined_metrics()
        .is_empty());
}

#[test]
fn bad_campaign_files_name_the_field() {
    let e = error_of("[vary]\n\"plant.I_xx\" = { uniform = [0.3, 0.2] }\n");
    assert!(e.contains("vary.plant.I_xx") && e.contains("lo ≤ hi"), "{e}");
    let e = error_of("[vary]\n\"wing.span\" = { normal = [1.0, 0.1] }\n");
    assert!(
        e.contains("unknown input `wing.span`") && e.contains("plant, controller, reference, wind"),
        "{e}"
    );
    let e = error_of("metrics = [\"iau_1\", \"iau_4\"]\n");
    assert!(
        e.contains("line 3") && e.contains("unknown metric `iau_4`") && e.contains("tv_3"),
        "{e}"
    );
    let e = error_of("[grid]\n\"controller.controller\" = [0, 9]\n");
    assert!(
        e.contains("grid.controller.controller") && e.contains("not a controller code"),
        "{e}"
    );
    let e = error_of("[grid]\nstep = [0.001, -1.0]\n");
    assert!(e.contains("grid.step") && e.contains("positive"), "{e}");
    let e = error_of("samples = 0\n");
    assert!(e.contains("samples"), "{e}");
    let e = error_of("noise = \"per_run\"\n");
    assert!(e.contains("[noise]"), "{e}");
    let e = error_of("sample = 3\n");
    assert!(e.contains("unknown field `sample`"), "{e}");
    let e = parse("scenario = \"nowhere.toml\"\n").unwrap_err();
    assert!(e.contains("field `scenario`") && e.contains("nowhere.toml"), "{e}");
}

#[test]
fn run_ids_map_to_grid_points_and_seeded_draws() {
    let c = parse(&format!(
        "{BASE}seed = 3\nsamples = 2\n[grid]\nstep = [0.001, 0.002]\n\"controller.controller\" = [0, 5, 4]\n\
         [vary]\n\"plant.I_xx\" = {{ uniform = [0.2, 0.3] }}\n\"controller.k\" = {{ normal = [0.05, 0.005], seed = 9 }}\n"
    ))
    .unwrap();
    assert_eq!(c.runs(), 12);
    assert_eq!(
        c.input_names(),
        ["controller.controller", "step", "controller.k", "plant.I_xx"]
    );
    // Grid inputs sorted by name, the last fastest; two samples per point.
    let grid: Vec<[f64; 2]> = (0..12).map(|id| [c.inputs(id)[0], c.inputs(id)[1]]).collect();
    assert_eq!(grid[0], [0.0, 0.001]);
    assert_eq!(grid[1], [0.0, 0.001]);
    assert_eq!(grid[2], [0.0, 0.002]);
    assert_eq!(grid[4], [5.0, 0.001]);
    assert_eq!(grid[11], [4.0, 0.002]);
    // Draws follow from (seed, run id, name): another campaign with the same seed draws the same.
    let other = parse(&format!(
        "{BASE}seed = 3\n[vary]\n\"plant.I_xx\" = {{ uniform = [0.2, 0.3] }}\n"
    ))
    .unwrap();
    for id in 0..12 {
        assert_eq!(other.inputs(id)[0], c.inputs(id)[3]);
        assert!((0.2..0.3).contains(&c.inputs(id)[3]));
    }
    assert_ne!(c.inputs(0)[3], c.inputs(1)[3]);
    // The scenario of a run has its inputs set.
    let scn = c.scenario(5);
    assert_eq!(scn.step, c.inputs(5)[1]);
    assert_eq!(scn.plant_inertia[(0, 0)], c.inputs(5)[3]);
    assert_eq!(scn.controller.k, c.inputs(5)[2]);
    assert_eq!(scn.controller_kind.code() as f64, c.inputs(5)[0]);
    assert_eq!(scn.duration, 0.5);
}

fn fmu_dir() -> PathBuf {
    let dir = root().join("dist");
    assert!(
        dir.join("QuadrotorAttitude.fmu").is_file(),
        "dist/ has no FMUs: run `cargo build-fmu` (or the README's test command)"
    );
    dir
}

#[test]
fn a_gimbal_lock_run_fails_with_the_fmu_message_and_the_others_run() {
    let c = parse(&format!(
        "{BASE}metrics = [\"iau_1\", \"conv_time_s_1\"]\n[grid]\n\"plant.q_0\" = [0.0, 30.0]\n"
    ))
    .unwrap();
    let fmus = c.fmu_files(&fmu_dir());
    let rows = c.run_all(&[0, 1], &fmus, || {});
    let ok = rows[0].outcome.as_ref().expect("q_0 = 0 runs");
    assert_eq!(ok.len(), 2);
    assert!(ok[0].unwrap() > 0.0, "{ok:?}");
    let e = rows[1]
        .outcome
        .as_ref()
        .expect_err("q_0 = 30 rad/s pitches past 89 deg");
    assert!(e.contains("FMU says:") && e.contains("89"), "{e}");
    // Running a run again gives the same numbers (what batch, Dask and a resume rely on).
    assert_eq!(c.run(0, &fmus).outcome, rows[0].outcome);
}

#[test]
fn noise_seeds_come_from_the_grid_or_per_run() {
    let exp = "scenario = \"../scenarios/paper-experiment.toml\"\nduration = 6.0\n";
    let grid = parse(&format!("{exp}[grid]\nnoise_seed = [5, 6]\n")).unwrap();
    assert_eq!(grid.input_names(), ["noise_seed"]);
    let seeds: Vec<Option<u64>> = (0..2).map(|id| grid.scenario(id).noise.map(|n| n.seed)).collect();
    assert_eq!(seeds, [Some(5), Some(6)]);
    let per_run = parse(&format!("{exp}samples = 3\nseed = 1\nnoise = \"per_run\"\n")).unwrap();
    assert_eq!(per_run.input_names(), ["noise_seed"]);
    let s3 = per_run.scenario(0).noise.expect("noise on");
    assert_eq!(s3.seed as f64, per_run.inputs(0)[0]);
    assert_eq!(
        per_run.inputs(2)[0],
        quadrotor_fmu::cosim::campaign::sample::noise_seed(1, 2) as f64
    );
    assert!(s3.attitude_std > 0.0);
    let off = parse(&format!("{exp}noise = \"off\"\n")).unwrap();
    assert!(off.scenario(0).noise.is_none() && off.input_names().is_empty());
    // Noisy runs through the FMUs differ by seed and repeat for the same seed.
    let fmus = grid.fmu_files(&fmu_dir());
    let rows = grid.run_all(&[0, 1, 0], &fmus, || {});
    assert_ne!(rows[0].outcome, rows[1].outcome);
    assert_eq!(rows[0].outcome, rows[2].outcome);
}

#[test]
fn batch_campaign_help_lists_only_the_options_it_uses() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_batch"))
        .args(["campaign", "--help"])
        .output()
        .unwrap();
    let help = String::from_utf8_lossy(&out.stdout);
    for used in ["--fmu-dir", "--out", "--threads", "--quiet"] {
        assert!(help.contains(used), "{used} missing from:\n{help}");
    }
    for unused in ["--scenario", "--gain-units", "--duration"] {
        assert!(!help.contains(unused), "{unused} listed:\n{help}");
    }
}

#[test]
fn missing_fmus_say_where_the_directory_came_from_and_the_fix_only_where_it_is_one() {
    let run = |bin: &str, args: &[&str]| {
        let out = std::process::Command::new(bin).args(args).output().unwrap();
        assert!(!out.status.success());
        String::from_utf8_lossy(&out.stderr).into_owned()
    };
    let e = run(
        env!("CARGO_BIN_EXE_quadrotor-fmu"),
        &["--fmu-dir", "/no/such/dir", "--no-plots"],
    );
    assert!(
        e.contains("/no/such/dir/QuadrotorAttitude.fmu is missing (the directory given)") && !e.contains("build-fmu"),
        "{e}"
    );
    let e = run(
        env!("CARGO_BIN_EXE_batch"),
        &["--fmu-dir", "/no/such/dir", "--quiet", "monte-carlo", "-n", "1"],
    );
    assert!(
        e.contains("/no/such/dir/QuadrotorAttitude.fmu is missing (the directory given)"),
        "{e}"
    );
}

#[test]
fn parameters_set_on_the_fmus_by_name_are_checked_against_them_before_any_run() {
    let fmus = quadrotor_fmu::cosim::scenario::FmuSet::in_dir(&fmu_dir());
    let check = |extra: &str| {
        parse(&format!("{BASE}{extra}"))
            .expect("parses: the FMUs check the names")
            .check_fmus(&fmus)
            .map_err(|e| e.to_string())
    };
    let e = check("[vary]\n\"plant.I_qq\" = { uniform = [0.1, 0.2] }\n").unwrap_err();
    assert!(
        e.starts_with("campaign ")
            && e.contains("line 4: field `vary.plant.I_qq`")
            && e.contains("no variable named \"I_qq\""),
        "{e}"
    );
    // A Boolean parameter takes 0 and 1 (in a grid), not 0.5.
    assert!(check("[grid]\n\"controller.wrap_angle_errors\" = [0, 1]\n").is_ok());
    let e = check("[grid]\n\"controller.wrap_angle_errors\" = [0, 0.5]\n").unwrap_err();
    assert!(
        e.contains("controller.wrap_angle_errors is a Boolean parameter, which these values do not fit"),
        "{e}"
    );
    // An output is not a parameter; the wind FMU is not in a loop whose D comes from the scenario.
    let e = check("[grid]\n\"plant.phi\" = [0, 1]\n").unwrap_err();
    assert!(e.contains("plant.phi is a Real output, not a parameter"), "{e}");
    let e = check("[grid]\n\"wind.D_x_gust\" = [0, 1]\n").unwrap_err();
    assert!(e.contains("the wind FMU is not in this loop"), "{e}");
}
