//! win64: plain cargo for `x86_64-pc-windows-gnu`, linked by MinGW-w64 gcc. The DLL imports only
//! system DLLs (kernel32, ntdll, msvcrt, api-ms-win-*, bcryptprimitives): Rust's windows-gnu target
//! links libgcc and the unwinder statically and needs no winpthread.

use std::path::PathBuf;

use super::{run, Context};
use crate::tools;

const TARGET: &str = "x86_64-pc-windows-gnu";

pub fn build(cx: &Context) -> Result<(), String> {
    tools::require_rust_target(TARGET)?;
    let gcc = tools::mingw_gcc()?;
    // fmi-sys's bindgen parses the FMI headers for the Windows target; libclang needs MinGW's C headers
    // (<prefix>/x86_64-w64-mingw32/include next to <prefix>/bin/x86_64-w64-mingw32-gcc).
    let prefix = gcc
        .parent()
        .and_then(|bin| bin.parent())
        .ok_or("x86_64-w64-mingw32-gcc has no installation prefix")?;
    let include = prefix.join("x86_64-w64-mingw32").join("include");
    if !include.join("stdlib.h").is_file() {
        return Err(format!("MinGW-w64 headers not found at {}", include.display()));
    }
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut cmd = cx.cargo(cargo.as_ref(), "build", TARGET);
    cmd.env("CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER", &gcc).env(
        "BINDGEN_EXTRA_CLANG_ARGS_x86_64_pc_windows_gnu",
        format!("-isystem {}", include.display()),
    );
    run(cmd, &format!("cargo build --target {TARGET}"))
}

pub fn library(cx: &Context, name: &str) -> PathBuf {
    cx.release_dir(TARGET).join(format!("{name}.dll"))
}
