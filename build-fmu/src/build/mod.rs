//! Building the FMU shared libraries: one cargo call per Rust target for all FMU crates, then the
//! path of each FMU's library, per platform.

mod darwin64;
mod linux64;
mod win64;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use crate::platform::Platform;

/// Where the build runs and what it builds.
pub struct Context<'a> {
    /// The workspace root.
    pub root: &'a Path,
    /// Cargo's target directory.
    pub target_dir: &'a Path,
    /// The FMU crates (named after their modelIdentifier).
    pub crates: &'a [&'a str],
}

impl Context<'_> {
    /// `cargo <subcommand> --release --target <target> -p <crate>…` for the workspace, run from the target
    /// directory: zig reports its library directory relative to the working directory when that contains
    /// it (the tools venv is inside the workspace), and a build script in another directory then misses
    /// zig's headers; from the target directory every path zig hands out is absolute.
    fn cargo(&self, program: &Path, subcommand: &str, target: &str) -> Command {
        let mut cmd = Command::new(program);
        cmd.current_dir(self.target_dir)
            .arg(subcommand)
            .arg("--manifest-path")
            .arg(self.root.join("Cargo.toml"))
            .args(["--release", "--target", target]);
        for name in self.crates {
            cmd.args(["-p", name]);
        }
        cmd
    }

    /// `target/<triple>/release/`.
    fn release_dir(&self, triple: &str) -> PathBuf {
        self.target_dir.join(triple).join("release")
    }
}

/// Runs one cargo call; the error names it.
fn run(mut cmd: Command, what: &str) -> Result<(), String> {
    let status = cmd
        .status()
        .map_err(|e| format!("cannot run {:?}: {e}", cmd.get_program()))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{what} failed ({status})"))
    }
}

/// Builds the libraries of every FMU crate for `platform` and reports the time taken.
pub fn build(cx: &Context, platform: Platform) -> Result<(), String> {
    let start = Instant::now();
    match platform {
        Platform::Linux64 => linux64::build(cx)?,
        Platform::Win64 => win64::build(cx)?,
        Platform::Darwin64 => darwin64::build(cx)?,
    }
    println!(
        "build-fmu: {} built in {:.1} s",
        platform.dir(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

/// The built library of FMU `name` for `platform` (what goes into `binaries/<platform>/`).
/// The library of FMU `name` for FMI 3.0's platform tuple `dir` of `platform`: the same file as
/// [`library`], except darwin's thin slices.
pub fn fmi3_library(cx: &Context, platform: Platform, name: &str, dir: &str) -> PathBuf {
    match platform {
        Platform::Darwin64 => darwin64::slice(cx, name, dir),
        _ => library(cx, platform, name),
    }
}

pub fn library(cx: &Context, platform: Platform, name: &str) -> PathBuf {
    match platform {
        Platform::Linux64 => linux64::library(cx, name),
        Platform::Win64 => win64::library(cx, name),
        Platform::Darwin64 => darwin64::library(cx, name),
    }
}
