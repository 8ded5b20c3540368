//! What the Rust master records and how it sets the inputs (issue #16): by default the wired signals
//! and the metrics' inputs, everything with `record = "all"`, the same numbers either way; and the
//! plant's D and M in one `fmi2SetReal` per step, because its `ModelStructure` says that no output
//! depends on them. Needs `cargo build-fmu` first (the README's test command does it).

use std::path::PathBuf;

use quadrotor_fmu::cosim::run::{run, run_scenario_recording};
use quadrotor_fmu::cosim::scenario::{build_master, build_master_with, FmuSet, Record, ScenarioFile, Wiring};
use quadrotor_fmu::cosim::slave::Slave;
use quadrotor_fmu::model::smc::GainUnits;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn fmus() -> FmuSet {
    let dir = root().join("dist");
    for f in ["QuadrotorAttitude.fmu", "UsdeSmcController.fmu"] {
        assert!(dir.join(f).exists(), "{f} is missing in dist/: run `cargo build-fmu`");
    }
    FmuSet::in_dir(&dir)
}

fn paper(duration: f64) -> ScenarioFile {
    let mut file = ScenarioFile::load(&root().join("scenarios/paper-simulation.toml")).unwrap();
    file.scenario.duration = duration;
    file
}

const WIRED: [&str; 25] = [
    "time",
    "phi",
    "theta",
    "psi",
    "p",
    "q",
    "r",
    "phi_ref",
    "theta_ref",
    "psi_ref",
    "phi_ref_dot",
    "theta_ref_dot",
    "psi_ref_dot",
    "phi_ref_ddot",
    "theta_ref_ddot",
    "psi_ref_ddot",
    "M_x",
    "M_y",
    "M_z",
    "D_x",
    "D_y",
    "D_z",
    "e_1",
    "e_2",
    "e_3",
];

#[test]
fn the_default_records_the_wired_signals_and_all_adds_every_output() {
    let file = paper(0.05);
    let scn = file.with_units(GainUnits::Rad);
    let wired = run_scenario_recording(&scn, &fmus(), 1.0, Record::Wired, |_| {}).unwrap();
    let all = run_scenario_recording(&scn, &fmus(), 1.0, Record::All, |_| {}).unwrap();
    assert_eq!(wired.recording.columns, WIRED);
    let extra = [
        "G_hat_1", "G_hat_2", "G_hat_3", "s_1", "s_2", "s_3", "tau_1", "tau_2", "tau_3",
    ];
    assert_eq!(all.recording.columns[..25], WIRED[..]);
    assert_eq!(all.recording.columns[25..], extra);
    assert_eq!((wired.recording.rows(), all.recording.rows()), (50, 50));
    // The same run either way: every wired column bit for bit, and the same metrics.
    for c in &wired.recording.columns {
        let (a, b) = (wired.recording.column(c).unwrap(), all.recording.column(c).unwrap());
        assert!(a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()), "{c}");
    }
    assert_eq!(format!("{:?}", wired.metrics), format!("{:?}", all.metrics));
    // The wired command columns are the master's signals: x₁ᵈ(0) = [0, 10°, 40°], ẋ₁ᵈ(0) = [3°/s, 0, 0].
    let at0 = |c: &str| wired.recording.column(c).unwrap()[0];
    assert_eq!(at0("theta_ref"), 10f64.to_radians());
    assert_eq!(at0("psi_ref"), 40f64.to_radians());
    assert!((at0("phi_ref_dot") - 0.3 * 10f64.to_radians()).abs() < 1e-15);
    assert_eq!(at0("D_x"), 1.5, "D_x(0) = 1 + 0.5 cos 0");
}

#[test]
fn the_main_entry_point_records_what_the_scenario_file_asks_for() {
    let mut file = paper(0.01);
    assert_eq!(
        file.record,
        Record::All,
        "scenarios/paper-simulation.toml asks for every output"
    );
    let dist = root().join("dist");
    let columns = |file: &ScenarioFile| {
        run(file, &dist, GainUnits::Rad, |_| {})
            .unwrap()
            .recording
            .columns
            .len()
    };
    assert_eq!(columns(&file), 34);
    file.record = Record::Wired;
    assert_eq!(columns(&file), 25);
    let other = ScenarioFile::load(&root().join("scenarios/paper-experiment.toml")).unwrap();
    assert_eq!(other.record, Record::Wired, "the default");
}

#[test]
fn the_plant_gets_d_and_m_in_one_set_and_only_the_metrics_inputs_are_read_beyond_the_wiring() {
    let scn = paper(0.01).with_units(GainUnits::Rad);
    let mut wiring = build_master(&scn, &fmus(), 1.0).unwrap();
    let inputs = wiring.master.input_schedule();
    let reads = wiring.master.read_schedule();
    let plant = Slave::load(&fmus().plant, "probe").unwrap();
    let vrs = |names: &[&str]| -> Vec<u32> { names.iter().map(|n| plant.real_vr(n).unwrap()).collect() };
    let names: Vec<&str> = inputs.iter().map(|(n, ..)| n.as_str()).collect();
    assert_eq!(names, ["plant", "controller"]);
    // Plant: nothing before it is read; D (external) and M (from the controller) together after.
    assert_eq!(inputs[0].1, Vec::<u32>::new());
    assert_eq!(inputs[0].2, vrs(&["D_x", "D_y", "D_z", "M_x", "M_y", "M_z"]));
    // Controller: its 15 inputs before it is read (its outputs depend on all of them), none after.
    assert_eq!((inputs[1].1.len(), inputs[1].2.len()), (15, 0));
    // Reads: the plant's 6 outputs, the controller's M and e_1..3.
    assert_eq!((reads[0].1.len(), reads[1].1.len()), (6, 6));
    // The dependency the split rests on, read from the XML: none for the plant, all for the controller.
    let (phi, d_x) = (plant.real_vr("phi").unwrap(), plant.real_vr("D_x").unwrap());
    assert!(!plant.depends_on(phi, d_x));
    let ctrl = Slave::load(&fmus().controller, "probe").unwrap();
    let (m_x, theta) = (ctrl.real_vr("M_x").unwrap(), ctrl.real_vr("theta").unwrap());
    assert!(ctrl.depends_on(m_x, theta));
    // Recording everything reads more from the controller but sets the inputs the same way.
    let mut all = build_master_with(
        &scn,
        &fmus(),
        1.0,
        Wiring {
            record: Record::All,
            ..Wiring::default()
        },
    )
    .unwrap();
    assert_eq!(all.master.input_schedule(), inputs);
    assert_eq!(all.master.read_schedule()[1].1.len(), 15);
}
