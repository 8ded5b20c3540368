//! Shared build-script helper for the FMU cdylib crates in `fmus/<Name>/`.
//!
//! Use it from each crate's `build.rs`:
//!
//! ```ignore
//! #[path = "../fmi_build.rs"]
//! mod fmi_build;
//!
//! fn main() {
//!     fmi_build::link_version_script();
//! }
//! ```
//!
//! It makes the `fmi2…` and `fmi3…` entry points the only exports of the shared library, per target OS:
//! - Linux: the version script `fmus/fmi.map` (`global: fmi2*; fmi3*; local: *;`), which GNU ld, lld and
//!   zig's linker (cargo-zigbuild, glibc 2.17) all accept;
//! - macOS: the exported-symbols list `fmus/fmi.exp` (`_fmi2*`, `_fmi3*`) and the install name
//!   `@rpath/<Name>.dylib`; both are ld64 options that clang's driver accepts too, so they work with
//!   rust-lld in ld64 mode (what `cargo build-fmu` links with) and with Apple's toolchain alike;
//! - Windows: nothing to add; rustc's own `.def` file lists the `#[no_mangle]` functions, which are
//!   only the `fmi2…` and `fmi3…` ones (the export feature of fmi-sys compiles no logger, see third_party/).

/// Emits the link arguments for the cdylib of the crate whose build script calls it.
pub fn link_version_script() {
    let fmus = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let target_os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    match target_os.as_str() {
        "linux" => {
            let map = fmus.join("fmi.map");
            println!("cargo:rerun-if-changed={}", map.display());
            println!("cargo:rustc-cdylib-link-arg=-Wl,--version-script={}", map.display());
        }
        "macos" => {
            let list = fmus.join("fmi.exp");
            println!("cargo:rerun-if-changed={}", list.display());
            println!("cargo:rustc-cdylib-link-arg=-exported_symbols_list");
            println!("cargo:rustc-cdylib-link-arg={}", list.display());
            let name = std::env::var("CARGO_PKG_NAME").expect("cargo sets CARGO_PKG_NAME");
            println!("cargo:rustc-cdylib-link-arg=-install_name");
            println!("cargo:rustc-cdylib-link-arg=@rpath/{name}.dylib");
        }
        _ => {}
    }
}
