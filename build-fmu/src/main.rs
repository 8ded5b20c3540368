//! `cargo build-fmu`: builds the FMU shared libraries in release mode for every platform (linux64 with
//! glibc 2.17, win64, darwin64 universal x86_64 + arm64; see build/), regenerates each
//! `modelDescription/<Name>.xml` from its adapter's variable table, writes `documentation/` (index.html and
//! the reference result the built FMU gives, see reference.rs),
//! zips `dist/<Name>.fmu` and validates every archive by importing it with the `fmi` crate.
//!
//! Options: `--out DIR` (default `dist`), `--platform LIST` (comma-separated subset of
//! `linux64,win64,darwin64`, default all; `--platform linux64` is the fast native build), `--no-build`
//! (package the libraries already built), `--check` (fail if a committed modelDescription.xml differs
//! from the generated one).
//!
//! The committed XML has no `generationDateAndTime`; the packaged copy gets one (stamp.rs).

mod build;
mod docs;
mod package;
mod platform;
mod reference;
mod ssp;
mod stamp;
mod tools;
mod validate;

use platform::Platform;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use quadrotor_fmu::fmi2::contract::CoSimModel;
use quadrotor_fmu::fmus::{AttitudeReference, QuadrotorAttitude, UsdeSmcController, WindDisturbance};

struct Options {
    out: PathBuf,
    platforms: Vec<Platform>,
    build: bool,
    check: bool,
}

fn parse_args() -> Result<Options, String> {
    let mut opts = Options {
        out: PathBuf::from("dist"),
        platforms: Platform::ALL.to_vec(),
        build: true,
        check: false,
    };
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--out" => opts.out = args.next().ok_or("--out needs a directory")?.into(),
            "--platform" => {
                opts.platforms = Platform::parse_list(&args.next().ok_or("--platform needs a list")?)?;
            }
            "--no-build" => opts.build = false,
            "--check" => opts.check = true,
            "-h" | "--help" => {
                println!(
                    "usage: cargo build-fmu [--out DIR] [--platform linux64,win64,darwin64] [--no-build] [--check]"
                );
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

/// Cargo's target directory, absolute (the cross builds run cargo from inside it, see build/mod.rs).
fn target_dir(root: &Path) -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from) {
        Some(dir) if dir.is_absolute() => dir,
        Some(dir) => root.join(dir),
        None => root.join("target"),
    }
}

/// Packages one FMU; returns the path of the .fmu.
fn package_one<M: CoSimModel>(cx: &build::Context, opts: &Options, date: Option<&str>) -> Result<PathBuf, String> {
    let root = cx.root;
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
    let libraries: Vec<(String, PathBuf)> = opts
        .platforms
        .iter()
        .map(|&p| {
            let inside = format!("binaries/{}/{}", p.dir(), p.library_file(name));
            (inside, build::library(cx, p, name))
        })
        .collect();
    let binaries: Vec<(String, &Path)> = libraries.iter().map(|(i, l)| (i.clone(), l.as_path())).collect();
    let packaged_xml = quadrotor_fmu::fmi2::model_description_at::<M>(date);
    let fmu = opts.out.join(format!("{name}.fmu"));
    let index = |reference| vec![("index.html".to_owned(), docs::index_html::<M>(reference).into_bytes())];
    package::write_fmu(&fmu, &packaged_xml, &binaries, index(None))?;
    // The import check and the reference result load the linux64 library, the one this machine can
    // run; the reference result comes from that very FMU, which is then packaged again with it.
    if opts.platforms.contains(&Platform::Linux64) {
        validate::validate::<M>(&fmu)?;
        let scratch = cx.target_dir.join("reference-results");
        std::fs::create_dir_all(&scratch).map_err(|e| format!("{}: {e}", scratch.display()))?;
        let files = reference::files::<M>(&fmu, &scratch)?;
        let mut documentation = index(Some(&files));
        if let Some(input) = &files.input {
            documentation.push((format!("{name}_in.csv"), input.clone().into_bytes()));
        }
        documentation.push((format!("{name}_ref.csv"), files.result.into_bytes()));
        documentation.push((format!("{name}_ref.png"), files.plot_png));
        package::write_fmu(&fmu, &packaged_xml, &binaries, documentation)?;
        validate::validate::<M>(&fmu)?;
    }
    Ok(fmu)
}

fn run() -> Result<(), String> {
    let opts = parse_args()?;
    let root = workspace_root();
    let target_dir = target_dir(&root);
    let names = [
        QuadrotorAttitude::MODEL_IDENTIFIER,
        UsdeSmcController::MODEL_IDENTIFIER,
        AttitudeReference::MODEL_IDENTIFIER,
        WindDisturbance::MODEL_IDENTIFIER,
    ];
    let cx = build::Context {
        root: &root,
        target_dir: &target_dir,
        crates: &names,
    };
    if opts.build {
        std::fs::create_dir_all(&target_dir).map_err(|e| format!("{}: {e}", target_dir.display()))?;
        for &platform in &opts.platforms {
            build::build(&cx, platform)?;
        }
    }
    std::fs::create_dir_all(&opts.out).map_err(|e| format!("{}: {e}", opts.out.display()))?;
    let date = stamp::generation_date_and_time(&root);
    for fmu in [
        package_one::<QuadrotorAttitude>(&cx, &opts, date.as_deref())?,
        package_one::<UsdeSmcController>(&cx, &opts, date.as_deref())?,
        package_one::<AttitudeReference>(&cx, &opts, date.as_deref())?,
        package_one::<WindDisturbance>(&cx, &opts, date.as_deref())?,
    ] {
        let size = std::fs::metadata(&fmu).map(|m| m.len()).unwrap_or(0);
        println!(
            "built and validated {} ({:.1} KiB)",
            fmu.display(),
            size as f64 / 1024.0
        );
    }
    let interfaces = [
        ssp::interface::<QuadrotorAttitude>(),
        ssp::interface::<UsdeSmcController>(),
        ssp::interface::<AttitudeReference>(),
        ssp::interface::<WindDisturbance>(),
    ];
    let system = ssp::write(&root, &opts.out, "paper-simulation", &interfaces)?;
    println!(
        "checked and packed {} (ssp/SystemStructure.ssd and the four FMUs)",
        system.display()
    );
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
