//! linux64: cargo-zigbuild for `x86_64-unknown-linux-gnu.2.17`, so the `.so` needs at most glibc 2.17
//! and loads on any Linux of the last ten years. The tests load this very file.

use std::path::PathBuf;

use super::{run, Context};
use crate::tools;

/// The Rust target; cargo-zigbuild's `.2.17` suffix selects the glibc version zig links against.
pub const TARGET: &str = "x86_64-unknown-linux-gnu";
const ZIG_TARGET: &str = "x86_64-unknown-linux-gnu.2.17";

pub fn build(cx: &Context) -> Result<(), String> {
    let zigbuild = tools::cargo_zigbuild(cx.root)?;
    let mut cmd = cx.cargo(&zigbuild, "zigbuild", ZIG_TARGET);
    cmd.env("PATH", tools::path_with_tools(cx.root));
    run(cmd, &format!("cargo zigbuild --target {ZIG_TARGET}"))
}

pub fn library(cx: &Context, name: &str) -> PathBuf {
    cx.release_dir(TARGET).join(format!("lib{name}.so"))
}
