//! The Rust master on the FMI 3.0 archives (`dist/fmi3/<Name>.fmu`): the same loops as on the FMI
//! 2.0 ones give the same numbers bit for bit, a failed run names the FMU's cause alike, and an archive
//! the master cannot run is refused with a clear error.
//! Needs `cargo build-fmu` first (the README's test command does it; `--platform linux64` is enough).

use std::io::Write;
use std::path::{Path, PathBuf};

use quadrotor_fmu::cosim::bundled::{self, FmuDirFrom};
use quadrotor_fmu::cosim::run::{run, RunResult};
use quadrotor_fmu::cosim::scenario::validate::parse;
use quadrotor_fmu::cosim::scenario::ScenarioFile;
use quadrotor_fmu::cosim::slave::Slave;
use quadrotor_fmu::cosim::{fmu_log, CosimError, FmiVersion};
use quadrotor_fmu::model::smc::GainUnits;

const MODELS: [&str; 4] = [
    "QuadrotorAttitude",
    "UsdeSmcController",
    "AttitudeReference",
    "WindDisturbance",
];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The checkout's `dist/`, with every FMU of both versions in it.
fn fmu_dir() -> PathBuf {
    let dir = bundled::checkout_dist();
    for version in [FmiVersion::V2, FmiVersion::V3] {
        for model in MODELS {
            let f = bundled::fmu_file(&dir, model, version);
            assert!(f.is_file(), "{} is missing: run `cargo build-fmu`", f.display());
        }
    }
    dir
}

/// The paper scenario (Section IV-A, 60 s at 1 ms, every output recorded), with `extra` appended,
/// as FMI `version`.
fn paper(extra: &str, version: FmiVersion) -> ScenarioFile {
    let path = root().join("scenarios/paper-simulation.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut file = parse(&format!("{text}\n{extra}"), &path).expect("scenario parses");
    file.fmi_version = version;
    file
}

/// Asserts that two runs recorded the same columns with the same bits, and returns how many values
/// were compared.
fn assert_bit_identical(label: &str, a: &RunResult, b: &RunResult) -> usize {
    assert_eq!(a.recording.columns, b.recording.columns, "{label}: columns");
    assert_eq!(a.recording.data.len(), b.recording.data.len(), "{label}: rows");
    let width = a.recording.columns.len();
    for (k, (x, y)) in a.recording.data.iter().zip(&b.recording.data).enumerate() {
        assert!(
            x.to_bits() == y.to_bits(),
            "{label}: column {} at row {} is {x:e} through FMI 2.0, {y:e} through FMI 3.0",
            a.recording.columns[k % width],
            k / width
        );
    }
    a.recording.data.len()
}

/// The FMI 3.0 archives are the FMI 2.0 FMUs: the same variables (name, value reference, type,
/// causality, start value), plus FMI 3.0's independent `time`, and the same outputs.
#[test]
fn the_fmi3_archives_have_the_fmi2_variables() {
    let dir = fmu_dir();
    for model in MODELS {
        let two = Slave::load(&bundled::fmu_file(&dir, model, FmiVersion::V2), "two").unwrap();
        let three = Slave::load(&bundled::fmu_file(&dir, model, FmiVersion::V3), "three").unwrap();
        assert_eq!((two.version(), three.version()), (FmiVersion::V2, FmiVersion::V3));
        assert_eq!(two.outputs(), three.outputs(), "{model}: outputs");
        let time = three.var("time").expect("FMI 3.0's independent variable");
        assert_eq!(time.value_reference, 1_000_000, "{model}: time");
        for name in two.outputs() {
            let (v2, v3) = (two.var(&name).unwrap(), three.var(&name).unwrap());
            assert_eq!(
                (v2.value_reference, v2.kind, v2.causality, v2.start),
                (v3.value_reference, v3.kind, v3.causality, v3.start),
                "{model}.{name}"
            );
        }
    }
}

/// Section IV-A through the FMI 3.0 plant and controller equals the FMI 2.0 run bit for bit in
/// every recorded column (the wired signals, Ĝ, s and τ), in both gain-unit conventions.
#[test]
fn paper_simulation_through_fmi3_equals_fmi2_bit_for_bit() {
    let dir = fmu_dir();
    let (two, three) = (paper("", FmiVersion::V2), paper("", FmiVersion::V3));
    assert_eq!(three.fmu_paths(&dir).plant, dir.join("fmi3/QuadrotorAttitude.fmu"));
    for units in GainUnits::ALL {
        let a = run(&two, &dir, units, |_| {}).expect("FMI 2.0 run");
        let b = run(&three, &dir, units, |_| {}).expect("FMI 3.0 run");
        assert_eq!(a.recording.rows(), 60_000);
        assert!(b.recording.columns.contains(&"G_hat_1".to_owned()), "record = \"all\"");
        let n = assert_bit_identical(&format!("paper-simulation ({units:?})"), &a, &b);
        eprintln!("paper-simulation ({units:?}): {n} recorded values bit-identical through FMI 2.0 and 3.0");
    }
}

/// The four-FMU loop (command and disturbance from the AttitudeReference and WindDisturbance FMUs)
/// through the four FMI 3.0 archives equals the FMI 2.0 one bit for bit.
#[test]
fn four_fmu_loop_through_fmi3_equals_fmi2_bit_for_bit() {
    let dir = fmu_dir();
    let sources = "[sources]\ncommand = \"fmu\"\ndisturbance = \"fmu\"\n";
    let (mut two, mut three) = (paper(sources, FmiVersion::V2), paper(sources, FmiVersion::V3));
    let set = three.fmu_paths(&dir);
    assert_eq!(set.reference, Some(dir.join("fmi3/AttitudeReference.fmu")));
    assert_eq!(set.wind, Some(dir.join("fmi3/WindDisturbance.fmu")));
    two.scenario.duration = 20.0;
    three.scenario.duration = 20.0;
    for units in GainUnits::ALL {
        let a = run(&two, &dir, units, |_| {}).expect("FMI 2.0 run");
        let b = run(&three, &dir, units, |_| {}).expect("FMI 3.0 run");
        let n = assert_bit_identical(&format!("four FMUs ({units:?})"), &a, &b);
        eprintln!("four FMUs ({units:?}): {n} recorded values bit-identical through FMI 2.0 and 3.0");
    }
}

/// A loop may mix versions: the FMI 2.0 plant named in `[fmus]` with the FMI 3.0 controller of the
/// directory gives the same bits again.
#[test]
fn a_loop_of_both_versions_runs_the_same() {
    let dir = fmu_dir();
    let plant = dir.join("QuadrotorAttitude.fmu");
    let mixed_text = format!("[fmus]\nplant = {:?}\n", plant.to_str().unwrap());
    let (mut two, mut mixed) = (paper("", FmiVersion::V2), paper(&mixed_text, FmiVersion::V3));
    let set = mixed.fmu_paths(&dir);
    assert_eq!(
        (set.plant, set.controller),
        (plant, dir.join("fmi3/UsdeSmcController.fmu"))
    );
    two.scenario.duration = 5.0;
    mixed.scenario.duration = 5.0;
    let a = run(&two, &dir, GainUnits::Deg, |_| {}).expect("FMI 2.0 run");
    let b = run(&mixed, &dir, GainUnits::Deg, |_| {}).expect("mixed run");
    assert_bit_identical("FMI 2.0 plant, FMI 3.0 controller", &a, &b);
}

/// A run that pitches past 89° stops at the same step with the same status through both versions,
/// and the FMI 3.0 plant's message reaches the error under the instance's name as the FMI 2.0 one's.
#[test]
fn a_gimbal_lock_stops_both_versions_alike_with_the_fmus_message() {
    let dir = fmu_dir();
    // q(0) = 30 rad/s.
    let spin = "[initial]\nunit = \"deg\"\nattitude = [5.0, 5.0, 35.0]\nrates = [0.0, 1718.8733853924696, 0.0]\n";
    let failure = |version| {
        let text = std::fs::read_to_string(root().join("scenarios/paper-simulation.toml")).unwrap();
        let cut = text.find("[initial]").unwrap();
        let rest = &text[text.find("# x1^d").unwrap()..];
        let mut file = parse(&format!("{}{spin}{rest}", &text[..cut]), Path::new("spin.toml")).unwrap();
        file.fmi_version = version;
        file.scenario.duration = 1.0;
        let (result, messages) = fmu_log::capture(|| run(&file, &dir, GainUnits::Rad, |_| {}));
        let Err(e) = result else {
            panic!("{version}: the run went past gimbal lock");
        };
        let CosimError::Fmi { fmu, call, t, status } = e.cause() else {
            panic!("{version}: {e}");
        };
        (fmu.clone(), *call, *t, *status, messages)
    };
    let (two, three) = (failure(FmiVersion::V2), failure(FmiVersion::V3));
    eprintln!("FMI 2.0: {two:?}\nFMI 3.0: {three:?}");
    assert_eq!((two.0.as_str(), two.1), ("plant", "fmi2DoStep"));
    assert_eq!((three.0.as_str(), three.1), ("plant", "fmi3DoStep"));
    assert_eq!((two.2, two.3), (three.2, three.3), "the same step, the same status");
    assert!(
        !three.4.is_empty() && three.4.iter().all(|m| m.starts_with("plant: ")),
        "{:?}",
        three.4
    );
    // The cause as the FMI 2.0 plant words it (its call names and hints are its version's).
    let cause = |messages: &[String]| {
        let m = messages.iter().find_map(|m| m.find("gimbal lock").map(|at| &m[at..]))?;
        Some(m[..m.find(" [").unwrap_or(m.len())].to_owned())
    };
    let said = cause(&two.4).expect("the FMI 2.0 plant names the cause");
    assert!(said.contains("theta = 89.050 deg"), "{said}");
    assert_eq!(cause(&three.4).as_deref(), Some(said.as_str()), "{:?}", three.4);
}

/// A zip archive at `path` holding `files` (name, content).
fn archive(path: &Path, files: &[(&str, &[u8])]) {
    let mut zip = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
    for (name, content) in files {
        zip.start_file(*name, zip::write::SimpleFileOptions::default()).unwrap();
        zip.write_all(content).unwrap();
    }
    zip.finish().unwrap();
}

/// An FMI 3.0 model description of one Float64 output, with `interface` (e.g. a `<CoSimulation>`).
fn fmi3_description(interface: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Toy" instantiationToken="{{0}}">
  {interface}
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="y" valueReference="1" causality="output" variability="continuous"/>
  </ModelVariables>
  <ModelStructure><Output valueReference="1"/></ModelStructure>
</fmiModelDescription>"#
    )
}

/// What the master cannot run is refused, saying why: a missing FMI 3.0 archive (and where the
/// directory came from), an FMI version it does not run, an FMI 3.0 archive without this platform's
/// binary or without Co-Simulation.
#[test]
fn an_archive_the_master_cannot_run_is_refused_clearly() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let given = bundled::fmu_dir(Some(dir));
    assert_eq!(given.from, FmuDirFrom::Given);
    let set = paper("", FmiVersion::V3).fmu_paths(dir);
    assert_eq!(
        given.check(set.files()).unwrap_err(),
        format!(
            "{} is missing (the directory given)",
            dir.join("fmi3/QuadrotorAttitude.fmu").display()
        )
    );
    let refused = |name: &str, files: &[(&str, &[u8])]| {
        let path = dir.join(name);
        archive(&path, files);
        match Slave::load(&path, "toy") {
            Ok(_) => panic!("{name} loaded"),
            Err(e) => e.to_string(),
        }
    };
    let v4 = r#"<?xml version="1.0"?><fmiModelDescription fmiVersion="4.0" modelName="Toy"/>"#;
    let e = refused("v4.fmu", &[("modelDescription.xml", v4.as_bytes())]);
    assert_eq!(
        e,
        format!(
            "FMU {}: fmiVersion \"4.0\": this master runs FMI 2.0 and FMI 3.0 archives",
            dir.join("v4.fmu").display()
        )
    );
    let cs = fmi3_description(r#"<CoSimulation modelIdentifier="Toy"/>"#);
    let e = refused(
        "no-binary.fmu",
        &[
            ("modelDescription.xml", cs.as_bytes()),
            ("binaries/x86_64-windows/Toy.dll", b"MZ"),
        ],
    );
    let expected = format!("no binary for this platform: binaries/{}/Toy", platform_folder());
    assert!(e.contains(&expected) && e.ends_with("is not in the archive"), "{e}");
    let me = fmi3_description(r#"<ModelExchange modelIdentifier="Toy"/>"#);
    let e = refused("me-only.fmu", &[("modelDescription.xml", me.as_bytes())]);
    assert!(e.ends_with("Model type CoSimulation not supported by this FMU"), "{e}");
}

/// FMI 3.0's platform folder of this machine.
fn platform_folder() -> &'static str {
    fmi::fmi3::platform_folder(std::env::consts::OS, std::env::consts::ARCH).unwrap()
}
