//! Sets `cfg(host_avx512)` when the machine building the crate has the AVX-512 features of
//! `sim::wide` (and builds for itself), so that the tests comparing the AVX-512 build with the
//! portable one are reported as ignored, not passed, where there is nothing to compare.

include!("src/wide_features.rs");

fn main() {
    println!("cargo::rustc-check-cfg=cfg(host_avx512)");
    println!("cargo::rerun-if-changed=build.rs");
    println!("cargo::rerun-if-changed=src/wide_features.rs");
    let native = std::env::var("TARGET").ok() == std::env::var("HOST").ok();
    if native && cpu_has_wide_features() {
        println!("cargo::rustc-cfg=host_avx512");
    }
}
