//! The committed `modelDescription/<Name>.xml` must be exactly what the variable tables generate
//! (regenerate with `cargo build-fmu`), and must parse with the `fmi` crate's strict FMI 2.0 schema.

use std::path::Path;

use quadrotor_fmu::fmi2::contract::CoSimModel;
use quadrotor_fmu::fmi2::model_description;
use quadrotor_fmu::fmus::{AttitudeReference, QuadrotorAttitude, UsdeSmcController, WindDisturbance};

fn check<M: CoSimModel>() {
    let generated = model_description::<M>();
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("modelDescription")
        .join(format!("{}.xml", M::MODEL_IDENTIFIER));
    let committed = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(
        committed == generated,
        "{} is stale: run `cargo build-fmu` and commit it",
        path.display()
    );
    let parsed: fmi::schema::fmi2::Fmi2ModelDescription =
        fmi::schema::deserialize(&committed).expect("strict fmi2 schema parses it");
    assert_eq!(parsed.guid, M::GUID);
    assert_eq!(parsed.model_variables.variables.len(), M::variables().len());
    for (xml, table) in parsed.model_variables.variables.iter().zip(M::variables()) {
        assert_eq!(
            (xml.name.as_str(), xml.value_reference),
            (table.name, table.value_reference)
        );
        assert!(!table.description.is_empty(), "{} has no description", table.name);
    }
}

#[test]
fn quadrotor_attitude_description_is_current() {
    check::<QuadrotorAttitude>();
}

#[test]
fn usde_smc_controller_description_is_current() {
    check::<UsdeSmcController>();
}

#[test]
fn external_model_descriptions_are_current() {
    check::<AttitudeReference>();
    check::<WindDisturbance>();
}

/// Issue #15, item 6: the plant's outputs depend at initialisation only on their initial-value
/// parameters (so OMSimulator and other masters see no algebraic loop with the controller).
#[test]
fn plant_initial_unknowns_state_their_true_dependencies() {
    let xml = model_description::<QuadrotorAttitude>();
    let names: Vec<&str> = QuadrotorAttitude::variables().iter().map(|v| v.name).collect();
    let index = |n: &str| names.iter().position(|v| *v == n).unwrap() + 1;
    let initial = &xml[xml.find("<InitialUnknowns>").unwrap()..xml.find("</InitialUnknowns>").unwrap()];
    for x in ["phi", "theta", "psi", "p", "q", "r"] {
        let row = format!(
            r#"<Unknown index="{}" dependencies="{}" dependenciesKind="dependent"/>"#,
            index(x),
            index(&format!("{x}_0"))
        );
        assert!(initial.contains(&row), "{x}: {row} not in {initial}");
    }
    // The controller's outputs still depend on every known at initialisation (inputs included).
    let ctrl = model_description::<UsdeSmcController>();
    let ctrl_initial = &ctrl[ctrl.find("<InitialUnknowns>").unwrap()..];
    assert!(!ctrl_initial
        .split("</InitialUnknowns>")
        .next()
        .unwrap()
        .contains("dependencies="));
}

/// The external-model FMUs' outputs are named exactly like the inputs they feed (wiring by name).
#[test]
fn external_model_outputs_are_named_like_the_inputs_they_feed() {
    let names = |xml: &str, causality: &str| -> Vec<String> {
        xml.split("<ScalarVariable")
            .skip(1)
            .filter(|b| b.contains(&format!("causality=\"{causality}\"")))
            .filter_map(|b| {
                b.split("name=\"")
                    .nth(1)
                    .and_then(|r| r.split('"').next())
                    .map(str::to_owned)
            })
            .collect()
    };
    let ctrl_inputs = names(&model_description::<UsdeSmcController>(), "input");
    let reference = names(&model_description::<AttitudeReference>(), "output");
    assert_eq!(reference.len(), 9);
    for r in &reference {
        assert!(ctrl_inputs.contains(r), "controller has no input {r}");
    }
    let plant_inputs = names(&model_description::<QuadrotorAttitude>(), "input");
    assert_eq!(
        names(&model_description::<WindDisturbance>(), "output"),
        ["D_x", "D_y", "D_z"]
    );
    assert!(["D_x", "D_y", "D_z"]
        .iter()
        .all(|d| plant_inputs.iter().any(|p| p == d)));
}

#[test]
fn contract_variables_exist_with_si_units() {
    let plant = model_description::<QuadrotorAttitude>();
    for v in [
        "M_x", "M_y", "M_z", "D_x", "D_y", "D_z", "phi", "theta", "psi", "p", "q", "r", "I_xx", "I_yy", "I_zz",
        "phi_0", "theta_0", "psi_0", "p_0", "q_0", "r_0",
    ] {
        assert!(plant.contains(&format!("name=\"{v}\"")), "QuadrotorAttitude lacks {v}");
    }
    let ctrl = model_description::<UsdeSmcController>();
    for v in [
        "phi_ref",
        "theta_ref_dot",
        "psi_ref_ddot",
        "M_z",
        "G_hat_1",
        "s_2",
        "e_3",
        "tau_1",
        "a",
        "b",
        "k1_1",
        "k2_3",
        "k3_2",
        "mu_1",
        "k",
        "I_xx_nom",
        "I_zz_nom",
    ] {
        assert!(ctrl.contains(&format!("name=\"{v}\"")), "UsdeSmcController lacks {v}");
    }
    for unit in ["\"rad\"", "\"rad/s\"", "\"N.m\""] {
        assert!(ctrl.contains(unit) && plant.contains(unit), "unit {unit} missing");
    }
    assert!(plant.contains("\"kg.m2\"") && ctrl.contains("\"rad/s2\"") && plant.contains("displayUnit=\"deg\""));
}
