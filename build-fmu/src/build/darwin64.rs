//! darwin64: one universal Mach-O per FMU with an x86_64 (macOS 10.12+) and an arm64 (macOS 11+) slice.
//!
//! cargo-zigbuild provides the C side (bindgen's headers), but zig's Mach-O linker ignores
//! `-exported_symbols_list`, so the slices are linked by rust-lld (shipped with rustup) in ld64 mode,
//! which honours it (fmus/fmi_build.rs passes the list and `-install_name @rpath/<id>.dylib`) and
//! ad-hoc signs the arm64 slice as macOS requires. It links against zig's `libSystem.tbd`, whose arm64
//! entries are tagged `arm64e.x1`, which rust-lld does not take for arm64: [`sdk`] writes a copy with
//! that tag renamed (the same library; plain arm64 code runs on arm64e systems). llvm-lipo joins the slices.

use std::path::{Path, PathBuf};
use std::process::Command;

use super::{run, Context};
use crate::tools;

/// (Rust target, MACOSX_DEPLOYMENT_TARGET): Rust's own minimum for each.
const SLICES: [(&str, &str); 2] = [("x86_64-apple-darwin", "10.12"), ("aarch64-apple-darwin", "11.0")];

/// The tag rust-lld rejects and what it stands for here.
const ZIG_ARM64_TAG: &str = "arm64e.x1-";
const ARM64_TAG: &str = "arm64-";

pub fn build(cx: &Context) -> Result<(), String> {
    let zigbuild = tools::cargo_zigbuild(cx.root)?;
    let lipo = tools::llvm_lipo()?;
    let sdk = sdk(cx, &tools::zig_lib_dir(cx.root)?)?;
    for (target, min_os) in SLICES {
        tools::require_rust_target(target)?;
        let mut cmd = cx.cargo(&zigbuild, "zigbuild", target);
        cmd.env("PATH", tools::path_with_tools(cx.root))
            .env("SDKROOT", &sdk)
            .env("MACOSX_DEPLOYMENT_TARGET", min_os)
            // rust-lld in ld64 mode instead of cargo-zigbuild's zig wrapper (replaces any RUSTFLAGS).
            .env(
                "CARGO_ENCODED_RUSTFLAGS",
                "-Clinker=rust-lld\x1f-Clinker-flavor=ld64.lld",
            );
        run(cmd, &format!("cargo zigbuild --target {target}"))?;
    }
    for name in cx.crates {
        let out = library(cx, name);
        std::fs::create_dir_all(out.parent().expect("has parent")).map_err(|e| e.to_string())?;
        let mut cmd = Command::new(&lipo);
        cmd.arg("-create").arg("-output").arg(&out);
        for (target, _) in SLICES {
            cmd.arg(cx.release_dir(target).join(format!("lib{name}.dylib")));
        }
        run(cmd, &format!("llvm-lipo -create {}", out.display()))?;
    }
    Ok(())
}

/// The thin library of FMU `name` for FMI 3.0's platform tuple `dir` (`x86_64-darwin`,
/// `aarch64-darwin`): the slice llvm-lipo joins into the universal one.
pub fn slice(cx: &Context, name: &str, dir: &str) -> PathBuf {
    let arch = dir.split('-').next().unwrap_or(dir);
    let (target, _) = SLICES
        .into_iter()
        .find(|(target, _)| target.starts_with(arch))
        .expect("an FMI 3.0 darwin tuple of one of the slices");
    cx.release_dir(target).join(format!("lib{name}.dylib"))
}

/// The universal library of FMU `name`.
pub fn library(cx: &Context, name: &str) -> PathBuf {
    cx.target_dir.join("darwin64").join(format!("{name}.dylib"))
}

/// A minimal macOS SDK root for rust-lld (`SDKROOT`, which rustc passes as `-syslibroot`): usr/lib with
/// zig's libSystem.tbd as libSystem, libc and libm (as in Apple's SDK, where the latter two are links to
/// the first), its arm64 tag renamed. Fails if zig's file no longer has that tag, rather than linking blind.
fn sdk(cx: &Context, zig_lib: &Path) -> Result<PathBuf, String> {
    let source = zig_lib.join("libc").join("darwin").join("libSystem.tbd");
    let tbd = std::fs::read_to_string(&source).map_err(|e| format!("{}: {e}", source.display()))?;
    if !tbd.contains(ZIG_ARM64_TAG) {
        return Err(format!(
            "{} has no {ZIG_ARM64_TAG:?} targets any more: check the arm64 handling in build-fmu/src/build/darwin64.rs",
            source.display()
        ));
    }
    let tbd = tbd.replace(ZIG_ARM64_TAG, ARM64_TAG);
    let root = cx.target_dir.join("darwin-sdk");
    let lib = root.join("usr").join("lib");
    std::fs::create_dir_all(&lib).map_err(|e| format!("{}: {e}", lib.display()))?;
    for name in ["libSystem.tbd", "libc.tbd", "libm.tbd"] {
        let path = lib.join(name);
        // Rewriting an unchanged file would change its mtime and make cargo relink.
        if std::fs::read_to_string(&path).ok().as_deref() != Some(tbd.as_str()) {
            std::fs::write(&path, &tbd).map_err(|e| format!("{}: {e}", path.display()))?;
        }
    }
    Ok(root)
}
