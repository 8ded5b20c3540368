//! Memory of one FMU instance (issue #5, footprint): resident-set growth per extra initialised
//! instance, measured on the REAL shared libraries through their C API (no interpreter in between).
//!
//! Usage: `cargo run --release --example instance_memory [N]` (default 10 000 instances per FMU).
//! The libraries are looked up like the conformance tests do (`FMU_LIB_DIR`, `target/x86_64-unknown-linux-gnu/release`: the glibc-2.17 build of `cargo build-fmu`).

#[path = "../tests/common/mod.rs"]
mod common;

use common::*;

/// Resident set of this process [KiB] (`/proc/self/statm`, pages of 4 KiB).
fn rss_kib() -> f64 {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("/proc/self/statm");
    let pages: f64 = statm
        .split_whitespace()
        .nth(1)
        .and_then(|p| p.parse().ok())
        .expect("resident pages");
    pages * 4.0
}

fn initialised(fmu: &str) -> Fmu {
    let i = Fmu::new(fmu);
    assert_eq!(i.setup(0.0, None), OK);
    assert_eq!(i.enter_init(), OK);
    assert_eq!(i.exit_init(), OK);
    assert_eq!(i.step(0.0, 1e-3), OK);
    i
}

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(10_000);
    for fmu in ALL_FMUS {
        // One instance first, so the library, the registry and the allocator's arenas exist.
        let warm: Vec<Fmu> = (0..100).map(|_| initialised(fmu)).collect();
        let before = rss_kib();
        let many: Vec<Fmu> = (0..n).map(|_| initialised(fmu)).collect();
        let per = (rss_kib() - before) / n as f64;
        println!("{fmu:20} {per:5.2} KiB resident per extra initialised instance ({n} instances)");
        drop(many);
        drop(warm);
    }
}
