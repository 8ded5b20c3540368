//! Compiles closed_loop.c with the C compiler `cc` finds. `-ffp-contract=off`: no fused multiply-adds,
//! so the C evaluates every expression as rustc does; no fast-math, same glibc libm as Rust's std.

fn main() {
    println!("cargo:rerun-if-changed=closed_loop.c");
    println!("cargo:rerun-if-changed=closed_loop.h");
    cc::Build::new()
        .file("closed_loop.c")
        .flag("-std=c11")
        .flag("-ffp-contract=off")
        .flag("-fno-fast-math")
        .warnings(true)
        .extra_warnings(true)
        .compile("qr_closed_loop");
    println!("cargo:rustc-link-lib=m");
}
