//! libFuzzer target: the input bytes choose an FMU and a face and decode into a call sequence
//! (`common::decode_ops`), which is run on the REAL built shared library through its C ABI with
//! every invariant of `common::run_ops` checked; a broken invariant panics (a finding), a crash is
//! a finding too. The driver is the one the property tests use (`tests/common/mod.rs`).
#![no_main]

#[path = "../../tests/common/mod.rs"]
mod common;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((first, rest)) = data.split_first() else {
        return;
    };
    let fmu = common::ALL_FMUS[*first as usize % common::ALL_FMUS.len()];
    let face = common::FACES[(*first as usize / common::ALL_FMUS.len()) % common::FACES.len()];
    let ops = common::decode_ops(rest);
    if let Err(e) = common::run_ops(face, fmu, &ops) {
        panic!("{} {fmu}: {e}", face.version);
    }
});
