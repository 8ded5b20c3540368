//! The FMU adapters driven through the `CoSimModel` trait (no FFI): start values from the tables,
//! the canonical master step of design.md §3, and bit-for-bit agreement with the library closed loop.

use quadrotor_fmu::fmi2::contract::{Access, CoSimModel, Environment};
use quadrotor_fmu::fmi2::fmu_state::Snapshot;
use quadrotor_fmu::fmi2::instance::{fresh_model, RuntimeState};
use quadrotor_fmu::fmus::{QuadrotorAttitude, UsdeSmcController};
use quadrotor_fmu::model::closed_loop::{run, Scenario};
use quadrotor_fmu::model::reference::command_at;
use quadrotor_fmu::model::smc::GainUnits;

/// What the runtime does on instantiation: Default, then every start value through its setter.
fn instantiate<M: CoSimModel>() -> M {
    fresh_model::<M>()
}

fn set_real<M: CoSimModel>(m: &mut M, name: &str, x: f64) {
    let v = M::variables()
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"));
    match &v.access {
        Access::Real { set: Some(set), .. } => set(m, x),
        _ => panic!("{name} is not a settable Real"),
    }
}

fn set_integer<M: CoSimModel>(m: &mut M, name: &str, x: i32) {
    let v = M::variables().iter().find(|v| v.name == name).unwrap();
    match &v.access {
        Access::Integer { set: Some(set), .. } => set(m, x),
        _ => panic!("{name} is not a settable Integer"),
    }
}

fn set_bool<M: CoSimModel>(m: &mut M, name: &str, x: bool) {
    let v = M::variables().iter().find(|v| v.name == name).unwrap();
    match &v.access {
        Access::Boolean { set: Some(set), .. } => set(m, x),
        _ => panic!("{name} is not a settable Boolean"),
    }
}

fn get_real<M: CoSimModel>(m: &M, name: &str) -> f64 {
    let v = M::variables()
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"));
    match &v.access {
        Access::Real { get, .. } => get(m),
        _ => panic!("{name} is not Real"),
    }
}

const PLANT_OUT: [&str; 6] = ["phi", "theta", "psi", "p", "q", "r"];
const REFS: [&str; 3] = ["phi_ref", "theta_ref", "psi_ref"];
const REFS_DOT: [&str; 3] = ["phi_ref_dot", "theta_ref_dot", "psi_ref_dot"];
const REFS_DDOT: [&str; 3] = ["phi_ref_ddot", "theta_ref_ddot", "psi_ref_ddot"];

#[test]
fn adapters_reproduce_the_library_closed_loop_bit_for_bit() {
    for (units, code) in [(GainUnits::Rad, 0), (GainUnits::Deg, 1)] {
        let mut scn = Scenario::paper_simulation(units);
        scn.duration = 10.0;
        let reference = run(&scn).unwrap();

        // The tables' start values are Section IV-A and Table 1, so only the unit convention is set.
        let mut plant: QuadrotorAttitude = instantiate();
        let mut ctrl: UsdeSmcController = instantiate();
        set_integer(&mut ctrl, "gain_units", code);
        assert!(plant.exit_initialization(&Environment::default()).unwrap().is_empty());
        assert!(ctrl.exit_initialization(&Environment::default()).unwrap().is_empty());
        let h = scn.step;
        for (n, sample) in reference.samples.iter().enumerate() {
            let t = n as f64 * h;
            plant.update_outputs(0.0).unwrap();
            for name in PLANT_OUT {
                set_real(&mut ctrl, name, get_real(&plant, name));
            }
            let cmd = command_at(&scn.command, t);
            for i in 0..3 {
                set_real(&mut ctrl, REFS[i], cmd.x_d[i]);
                set_real(&mut ctrl, REFS_DOT[i], cmd.x_d_dot[i]);
                set_real(&mut ctrl, REFS_DDOT[i], cmd.x_d_ddot[i]);
            }
            ctrl.update_outputs(0.0).unwrap();
            let d = scn.disturbance.at(t);
            for (i, axis) in ["x", "y", "z"].iter().enumerate() {
                let m = get_real(&ctrl, &format!("M_{axis}"));
                assert_eq!(m, sample.control.m[i], "{units:?} t={t} M_{axis}");
                set_real(&mut plant, &format!("M_{axis}"), m);
                set_real(&mut plant, &format!("D_{axis}"), d[i]);
            }
            assert_eq!(get_real(&ctrl, "G_hat_2"), sample.control.g_hat.y);
            assert_eq!(get_real(&ctrl, "s_3"), sample.control.s.z);
            assert_eq!(get_real(&plant, "theta"), sample.state.attitude.y);
            plant.do_step(t, h).unwrap();
            ctrl.do_step(t, h).unwrap();
        }
    }
}

#[test]
fn invalid_parameters_fail_initialisation_with_a_message_naming_them() {
    let mut ctrl: UsdeSmcController = instantiate();
    set_real(&mut ctrl, "k", 0.0);
    let err = ctrl
        .exit_initialization(&Environment::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("k = 0"), "{err}");

    let mut ctrl: UsdeSmcController = instantiate();
    set_integer(&mut ctrl, "gain_units", 7);
    assert!(ctrl
        .exit_initialization(&Environment::default())
        .unwrap_err()
        .to_string()
        .contains("gain_units"));

    let mut ctrl: UsdeSmcController = instantiate();
    set_real(&mut ctrl, "k3_2", 0.3);
    let warnings = ctrl.exit_initialization(&Environment::default()).unwrap();
    assert_eq!(warnings.len(), 1);
    assert!(warnings[0].contains("k3_2"), "{warnings:?}");

    let mut plant: QuadrotorAttitude = instantiate();
    set_real(&mut plant, "I_yy", -0.1);
    assert!(plant
        .exit_initialization(&Environment::default())
        .unwrap_err()
        .to_string()
        .contains("inertia"));
}

#[test]
fn plant_reports_gimbal_lock_as_discard() {
    let mut plant: QuadrotorAttitude = instantiate();
    set_real(&mut plant, "theta_0", 88f64.to_radians());
    set_real(&mut plant, "q_0", 1.0);
    plant.exit_initialization(&Environment::default()).unwrap();
    let err = plant.do_step(0.0, 0.1).unwrap_err();
    assert!(
        matches!(err, quadrotor_fmu::fmi2::contract::ModelError::Discard(_)),
        "{err:?}"
    );
    assert!(err.to_string().contains("gimbal lock"));
}

/// The model value's bytes (the FMU-state encoding), to compare whole models.
fn bytes<M: CoSimModel>(m: &M) -> Vec<u8> {
    Snapshot::new(RuntimeState::new(), m.clone()).encode().unwrap()
}

/// `CoSimModel::update_outputs` must leave the model as it was when it fails: the runtime relies on
/// that instead of copying the model (fmi2DoStep then refuses to step, see tests/conformance_bad_input.rs).
#[test]
fn controller_reports_singular_measurement_and_changes_nothing() {
    let mut ctrl: UsdeSmcController = instantiate();
    ctrl.exit_initialization(&Environment::default()).unwrap();
    for primed in [false, true] {
        if primed {
            set_real(&mut ctrl, "theta", 0.1);
            set_real(&mut ctrl, "q", 0.2);
            ctrl.update_outputs(0.0).unwrap();
            ctrl.do_step(0.0, 1e-3).unwrap();
            ctrl.update_outputs(0.0).unwrap();
        }
        let before_out = get_real(&ctrl, "M_y");
        set_real(&mut ctrl, "theta", 89.5f64.to_radians());
        let before = bytes(&ctrl);
        let err = ctrl.update_outputs(0.0).unwrap_err();
        assert!(err.to_string().contains("Assumption 1"), "primed {primed}: {err}");
        assert_eq!(
            bytes(&ctrl),
            before,
            "primed {primed}: the failed update changed the model"
        );
        assert_eq!(get_real(&ctrl, "M_y"), before_out);
    }
}

/// Issue #15, item 1: with `wrap_angle_errors` (the default) the yaw error of a +179 deg command at
/// -179 deg is 2 deg, not -358 deg, and the torque turns the short way; off, the paper's raw
/// difference. Within pi the command is passed as it is.
#[test]
fn attitude_errors_are_taken_the_shortest_way_round() {
    let run = |wrap: bool| {
        let mut ctrl = instantiate::<UsdeSmcController>();
        set_bool(&mut ctrl, "wrap_angle_errors", wrap);
        set_real(&mut ctrl, "psi", (-179f64).to_radians());
        set_real(&mut ctrl, "psi_ref", 179f64.to_radians());
        ctrl.exit_initialization(&Environment::default()).unwrap();
        ctrl.update_outputs(0.0).unwrap();
        (get_real(&ctrl, "e_3").to_degrees(), get_real(&ctrl, "M_z"))
    };
    let (e_wrapped, m_wrapped) = run(true);
    let (e_raw, m_raw) = run(false);
    assert!((e_wrapped - 2.0).abs() < 1e-9, "{e_wrapped}");
    assert!((e_raw + 358.0).abs() < 1e-9, "{e_raw}");
    assert!(m_wrapped < 0.0 && m_raw > 0.0, "M_z {m_wrapped} vs {m_raw}");
    assert!(
        m_raw.abs() > 10.0 * m_wrapped.abs(),
        "the long way round takes a much larger torque"
    );
}
