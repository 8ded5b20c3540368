//! `cargo build-fmu`: builds the FMU shared libraries in release mode, regenerates each
//! `modelDescription/<Name>.xml` from its adapter's variable table, writes `documentation/index.html`,
//! zips `dist/<Name>.fmu` and validates every archive by importing it with the `fmi` crate.
//!
//! Options: `--out DIR` (default `dist`), `--no-build` (package the libraries already built),
//! `--check` (fail if a committed modelDescription.xml differs from the generated one).

mod docs;
mod package;
mod validate;

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use quadrotor_fmu::fmi2::model::CoSimModel;
use quadrotor_fmu::fmus::{AttitudeReference, QuadrotorAttitude, UsdeSmcController, WindDisturbance};

struct Options {
    out: PathBuf,
    build: bool,
    check: bool,
}

fn parse_args() -> Result<Options, String> {
    let mut opts = Options {
        out: PathBuf::from("dist"),
        build: true,
        check: false,
    };
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--out" => opts.out = args.next().ok_or("--out needs a directory")?.into(),
            "--no-build" => opts.build = false,
            "--check" => opts.check = true,
            "-h" | "--help" => {
                println!("usage: cargo build-fmu [--out DIR] [--no-build] [--check]");
                std::process::exit(0);
            }
            other => return Err(format!("unknown argument {other:?} (try --help)")),
        }
    }
    Ok(opts)
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("build-fmu lives in the workspace")
        .to_path_buf()
}

fn target_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"))
}

fn build_libraries(root: &Path, names: &[&str]) -> Result<(), String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.current_dir(root).args(["build", "--release"]);
    for name in names {
        cmd.args(["-p", name]);
    }
    let status = cmd.status().map_err(|e| format!("cannot run cargo: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("cargo build --release of {names:?} failed ({status})"))
    }
}

/// Packages one FMU; returns the path of the .fmu.
fn package_one<M: CoSimModel>(root: &Path, opts: &Options) -> Result<PathBuf, String> {
    let name = M::MODEL_IDENTIFIER;
    let xml = quadrotor_fmu::fmi2::model_description::<M>();
    let committed = root.join("modelDescription").join(format!("{name}.xml"));
    if opts.check {
        let old = std::fs::read_to_string(&committed).unwrap_or_default();
        if old != xml {
            return Err(format!(
                "{} differs from the generated description: run `cargo build-fmu`",
                committed.display()
            ));
        }
    } else {
        std::fs::create_dir_all(committed.parent().expect("has parent")).map_err(|e| e.to_string())?;
        std::fs::write(&committed, &xml).map_err(|e| format!("{}: {e}", committed.display()))?;
    }
    let library = target_dir(root).join("release").join(format!("lib{name}.so"));
    let fmu = opts.out.join(format!("{name}.fmu"));
    package::write_fmu(&fmu, name, &xml, &library, &docs::index_html::<M>())?;
    validate::validate::<M>(&fmu)?;
    Ok(fmu)
}

fn run() -> Result<(), String> {
    let opts = parse_args()?;
    let root = workspace_root();
    let names = [
        QuadrotorAttitude::MODEL_IDENTIFIER,
        UsdeSmcController::MODEL_IDENTIFIER,
        AttitudeReference::MODEL_IDENTIFIER,
        WindDisturbance::MODEL_IDENTIFIER,
    ];
    if opts.build {
        build_libraries(&root, &names)?;
    }
    std::fs::create_dir_all(&opts.out).map_err(|e| format!("{}: {e}", opts.out.display()))?;
    for fmu in [
        package_one::<QuadrotorAttitude>(&root, &opts)?,
        package_one::<UsdeSmcController>(&root, &opts)?,
        package_one::<AttitudeReference>(&root, &opts)?,
        package_one::<WindDisturbance>(&root, &opts)?,
    ] {
        let size = std::fs::metadata(&fmu).map(|m| m.len()).unwrap_or(0);
        println!(
            "built and validated {} ({:.1} KiB)",
            fmu.display(),
            size as f64 / 1024.0
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("build-fmu: error: {e}");
            ExitCode::FAILURE
        }
    }
}
