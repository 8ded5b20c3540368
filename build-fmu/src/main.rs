//! `cargo build-fmu`: builds the FMU shared libraries in release mode for every platform (linux64 with
//! glibc 2.17, win64, darwin64 universal x86_64 + arm64; see build/), regenerates each
//! `modelDescription/<Name>.xml` (FMI 2.0) and `modelDescription/fmi3/<Name>.xml` (FMI 3.0) from its
//! adapter's variable table, writes `documentation/` (index.html and the reference result the built
//! FMU gives, see reference.rs), zips `dist/<Name>.fmu` (FMI 2.0) and `dist/fmi3/<Name>.fmu` (FMI 3.0,
//! the same binaries) and validates every archive by importing it with the `fmi` crate.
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

use quadrotor_fmu::fmi::contract::CoSimModel;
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

/// The two archives of every FMU, one per FMI version, from one binary per platform.
#[derive(Clone, Copy, PartialEq)]
enum Fmi {
    V2,
    V3,
}

impl Fmi {
    const BOTH: [Fmi; 2] = [Fmi::V2, Fmi::V3];

    /// Its model description (stamped with `date` when given).
    fn xml<M: CoSimModel>(self, date: Option<&str>) -> String {
        match self {
            Fmi::V2 => quadrotor_fmu::fmi2::model_description_at::<M>(date),
            Fmi::V3 => quadrotor_fmu::fmi3::model_description_at::<M>(date),
        }
    }

    /// Where a folder of this version's files lives under `dir`: `dir` itself for FMI 2.0,
    /// `dir/fmi3` for FMI 3.0 (design.md §3).
    fn folder(self, dir: &Path) -> PathBuf {
        match self {
            Fmi::V2 => dir.to_path_buf(),
            Fmi::V3 => dir.join("fmi3"),
        }
    }

    /// (path inside the archive, library on disk) of every platform built.
    fn binaries(self, cx: &build::Context, platforms: &[Platform], name: &str) -> Vec<(String, PathBuf)> {
        let mut out = Vec::new();
        for &p in platforms {
            let file = p.library_file(name);
            match self {
                Fmi::V2 => out.push((format!("binaries/{}/{file}", p.dir()), build::library(cx, p, name))),
                Fmi::V3 => out.extend(
                    p.fmi3_dirs()
                        .iter()
                        .map(|dir| (format!("binaries/{dir}/{file}"), build::fmi3_library(cx, p, name, dir))),
                ),
            }
        }
        out
    }
}

/// Checks (`--check`) or writes the committed model description of `M` for `fmi`.
fn commit_description<M: CoSimModel>(root: &Path, fmi: Fmi, check: bool) -> Result<(), String> {
    let xml = fmi.xml::<M>(None);
    let committed = fmi
        .folder(&root.join("modelDescription"))
        .join(format!("{}.xml", M::MODEL_IDENTIFIER));
    if check {
        let old = std::fs::read_to_string(&committed).unwrap_or_default();
        if old != xml {
            return Err(format!(
                "{} differs from the generated description: run `cargo build-fmu`",
                committed.display()
            ));
        }
        return Ok(());
    }
    std::fs::create_dir_all(committed.parent().expect("has parent")).map_err(|e| e.to_string())?;
    std::fs::write(&committed, &xml).map_err(|e| format!("{}: {e}", committed.display()))
}

/// Packages one FMU in both versions; returns the paths of the two archives.
fn package_one<M: CoSimModel>(cx: &build::Context, opts: &Options, date: Option<&str>) -> Result<[PathBuf; 2], String> {
    let name = M::MODEL_IDENTIFIER;
    for fmi in Fmi::BOTH {
        commit_description::<M>(cx.root, fmi, opts.check)?;
    }
    let index = |reference| vec![("index.html".to_owned(), docs::index_html::<M>(reference).into_bytes())];
    let write = |fmi: Fmi, documentation: Vec<(String, Vec<u8>)>| -> Result<PathBuf, String> {
        let libraries = fmi.binaries(cx, &opts.platforms, name);
        let binaries: Vec<(String, &Path)> = libraries.iter().map(|(i, l)| (i.clone(), l.as_path())).collect();
        let dir = fmi.folder(&opts.out);
        std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        let fmu = dir.join(format!("{name}.fmu"));
        package::write_fmu(&fmu, &fmi.xml::<M>(date), &binaries, documentation)?;
        Ok(fmu)
    };
    let fmi2 = write(Fmi::V2, index(None))?;
    let mut documentation = index(None);
    // The import check and the reference result load the linux64 library, the one this machine can
    // run; the reference result comes from the FMI 2.0 FMU, which is then packaged again with it, and
    // the FMI 3.0 archive carries the same (its tests reproduce it bit for bit).
    if opts.platforms.contains(&Platform::Linux64) {
        validate::validate::<M>(&fmi2)?;
        let scratch = cx.target_dir.join("reference-results");
        std::fs::create_dir_all(&scratch).map_err(|e| format!("{}: {e}", scratch.display()))?;
        let files = reference::files::<M>(&fmi2, &scratch)?;
        documentation = index(Some(&files));
        if let Some(input) = &files.input {
            documentation.push((format!("{name}_in.csv"), input.clone().into_bytes()));
        }
        documentation.push((format!("{name}_ref.csv"), files.result.into_bytes()));
        documentation.push((format!("{name}_ref.png"), files.plot_png));
        write(Fmi::V2, documentation.clone())?;
        validate::validate::<M>(&fmi2)?;
    }
    Ok([fmi2, write(Fmi::V3, documentation)?])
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
    ]
    .into_iter()
    .flatten()
    {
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
