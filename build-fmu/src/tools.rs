//! Finding the cross-compilation tools. Each is installed by the README's commands
//! (`scripts/system-deps.sh`, which `scripts/run.sh` and `scripts/test.sh` source); a missing one is an
//! error that says so.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The error for a missing tool: what it is for and how the README's commands install it; a tool
/// only a cross platform needs also points at the native-only build.
fn missing(tool: &str, what_for: &str, cross_only: bool) -> String {
    let native = if cross_only {
        ", or build only the native binary with `cargo build-fmu --platform linux64`"
    } else {
        ""
    };
    format!(
        "{tool} not found; {what_for}. The README's commands install it: run `bash scripts/system-deps.sh` \
         (also part of `bash scripts/run.sh` and `bash scripts/test.sh`){native}"
    )
}

/// `name` in a directory of `PATH`.
fn on_path(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|dir| dir.join(name))
        .find(|p| p.is_file())
}

/// The tools venv of scripts/cross-tools.sh: ziglang and cargo-zigbuild from PyPI.
pub fn tools_bin(root: &Path) -> PathBuf {
    root.join(".tools").join("bin")
}

/// `PATH` with the tools venv first, so that cargo-zigbuild finds zig (`python3 -m ziglang`).
pub fn path_with_tools(root: &Path) -> std::ffi::OsString {
    let mut dirs = vec![tools_bin(root)];
    if let Some(path) = std::env::var_os("PATH") {
        dirs.extend(std::env::split_paths(&path));
    }
    std::env::join_paths(dirs).expect("PATH entries contain no separator")
}

/// cargo-zigbuild: the tools venv's, else one on `PATH`.
pub fn cargo_zigbuild(root: &Path) -> Result<PathBuf, String> {
    let venv = tools_bin(root).join("cargo-zigbuild");
    if venv.is_file() {
        return Ok(venv);
    }
    on_path("cargo-zigbuild").ok_or_else(|| {
        missing(
            "cargo-zigbuild",
            "it links the linux64 (glibc 2.17) and darwin64 binaries with zig (PyPI: ziglang, cargo-zigbuild, into .tools/)",
            false,
        )
    })
}

/// zig's library directory (its libc headers and macOS `libSystem.tbd`), asked from the ziglang package.
pub fn zig_lib_dir(root: &Path) -> Result<PathBuf, String> {
    let python = tools_bin(root).join("python");
    let out = Command::new(&python)
        .args([
            "-c",
            "import os, ziglang; print(os.path.join(os.path.dirname(ziglang.__file__), 'lib'))",
        ])
        .output()
        .map_err(|_| {
            missing(
                "the ziglang package (.tools/)",
                "the darwin64 binaries link against its libSystem.tbd",
                true,
            )
        })?;
    let dir = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    if out.status.success() && dir.is_dir() {
        Ok(dir)
    } else {
        Err(missing(
            "the ziglang package (.tools/)",
            "the darwin64 binaries link against its libSystem.tbd",
            true,
        ))
    }
}

/// MinGW-w64 gcc: the win64 linker, whose headers bindgen also needs.
pub fn mingw_gcc() -> Result<PathBuf, String> {
    on_path("x86_64-w64-mingw32-gcc").ok_or_else(|| {
        missing(
            "x86_64-w64-mingw32-gcc",
            "it links the win64 DLLs (Debian package gcc-mingw-w64-x86-64)",
            true,
        )
    })
}

/// llvm-lipo (Debian 12 names it llvm-lipo-14): joins the two macOS slices.
pub fn llvm_lipo() -> Result<PathBuf, String> {
    ["llvm-lipo", "llvm-lipo-14"]
        .into_iter()
        .find_map(on_path)
        .ok_or_else(|| {
            missing(
                "llvm-lipo",
                "it joins the x86_64 and arm64 macOS slices (Debian package llvm)",
                true,
            )
        })
}

/// Whether rustup has the standard library of `target`; the error says how to add it.
pub fn require_rust_target(target: &str) -> Result<(), String> {
    let out = Command::new("rustc")
        .args(["--print", "target-libdir", "--target", target])
        .output()
        .map_err(|e| format!("cannot run rustc: {e}"))?;
    let dir = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    if out.status.success() && dir.is_dir() {
        Ok(())
    } else {
        Err(missing(
            &format!("the Rust target {target}"),
            &format!("`rustup target add {target}` installs it"),
            true,
        ))
    }
}
