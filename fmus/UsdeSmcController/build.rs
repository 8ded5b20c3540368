//! Hides every dynamic symbol but the `fmi2…` and `fmi3…` functions (see fmus/fmi.map).
#[path = "../fmi_build.rs"]
mod fmi_build;

fn main() {
    fmi_build::link_version_script();
}
