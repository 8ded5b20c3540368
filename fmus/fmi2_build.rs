//! Shared build-script helper for the FMU cdylib crates in `fmus/<Name>/`.
//!
//! Use it from each crate's `build.rs`:
//!
//! ```ignore
//! #[path = "../fmi2_build.rs"]
//! mod fmi2_build;
//!
//! fn main() {
//!     fmi2_build::link_version_script();
//! }
//! ```
//!
//! It links the shared library with `fmus/fmi2.map`, so that only the `fmi2…` entry points are in
//! its dynamic symbol table (`nm -D --defined-only`), and with `--exclude-libs,ALL`, so that no
//! symbol of a static library pulled in by a dependency is re-exported either. GNU ld and lld on
//! Linux only; other targets are left alone.

/// Emits the link arguments for the cdylib of the crate whose build script calls it.
pub fn link_version_script() {
    let map = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../fmi2.map");
    println!("cargo:rerun-if-changed={}", map.display());
    let target_os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    if target_os == "linux" {
        println!("cargo:rustc-cdylib-link-arg=-Wl,--version-script={}", map.display());
        println!("cargo:rustc-cdylib-link-arg=-Wl,--exclude-libs,ALL");
    }
}
