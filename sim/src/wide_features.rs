// The CPU features of the wide build (`sim::wide`), as one function that `wide.rs` and the
// crate's build script both include: the build script cannot call the crate.

/// True when this CPU has every feature the wide build is compiled for. (The same features as
/// the `target_feature` attribute in `wide_dispatch!`: an attribute cannot take the list from a
/// constant or a macro.)
#[inline]
fn cpu_has_wide_features() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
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
    {
        false
    }
}
