//! Sets `cfg(host_avx512)` when the machine building the crate has the AVX-512 features of
//! `sim::wide` (and builds for itself), so that the tests comparing the AVX-512 build with the
//! portable one are reported as ignored, not passed, where there is nothing to compare.

fn main() {
    println!("cargo::rustc-check-cfg=cfg(host_avx512)");
    println!("cargo::rerun-if-changed=build.rs");
    let native = std::env::var("TARGET").ok() == std::env::var("HOST").ok();
    if native && host_has_wide_features() {
        println!("cargo::rustc-cfg=host_avx512");
    }
}

/// The features `sim::wide::available` asks for.
#[cfg(target_arch = "x86_64")]
fn host_has_wide_features() -> bool {
    std::arch::is_x86_feature_detected!("avx512f")
        && std::arch::is_x86_feature_detected!("avx512vl")
        && std::arch::is_x86_feature_detected!("avx512dq")
        && std::arch::is_x86_feature_detected!("avx512bw")
        && std::arch::is_x86_feature_detected!("bmi1")
        && std::arch::is_x86_feature_detected!("bmi2")
        && std::arch::is_x86_feature_detected!("lzcnt")
        && std::arch::is_x86_feature_detected!("popcnt")
}

#[cfg(not(target_arch = "x86_64"))]
fn host_has_wide_features() -> bool {
    false
}
