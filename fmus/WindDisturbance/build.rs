//! Hides every dynamic symbol but the `fmi2…` functions (see fmus/fmi2.map).
#[path = "../fmi2_build.rs"]
mod fmi2_build;

fn main() {
    fmi2_build::link_version_script();
}
