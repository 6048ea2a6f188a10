//! Run-time dispatch of the hot loops to a build for wide vector registers.
//!
//! The event loops are bound by latency and register pressure, not by
//! arithmetic width. Compiled for AVX-512 they get 32 vector registers
//! instead of 16 (fewer spills), three-operand instructions and mask-register
//! selects; `edmd-bench --portable` and `dsmc-bench --portable` run the
//! portable build for comparison. The workspace itself is built for
//! plain x86-64 so that the binaries run anywhere; the loops that gain are
//! compiled a second time with `#[target_feature(enable = ...)]` and chosen
//! at run time when the CPU has the features.
//!
//! Results are the same bit for bit on either path: Rust never fuses a
//! multiply and an add unless asked (`mul_add`), and every other operation
//! used (+, -, *, /, sqrt, comparisons, conversions) is correctly rounded
//! IEEE arithmetic whatever the instruction set. Tests compare the two paths
//! bit for bit (`wide_and_portable_builds_agree_bit_for_bit` in
//! `sim/tests/edmd_robustness.rs` and `sim/tests/dsmc_validation.rs`).

/// Defines a method `$name` that runs `self.$here(args)` compiled for the
/// wide features when `self.$flag` is true (set only where [`available`]),
/// and the portable build otherwise, plus the wide build itself (`$wide`).
/// `$here` should be `#[inline(always)]`, with its hot callees, so that it
/// is compiled into `$wide`.
macro_rules! wide_dispatch {
    ($(#[$doc:meta])* $vis:vis fn $name:ident(&mut self $(, $arg:ident: $ty:ty)*) -> $ret:ty
        = $here:ident, wide build $wide:ident if self.$flag:ident) => {
        $(#[$doc])*
        $vis fn $name(&mut self $(, $arg: $ty)*) -> $ret {
            #[cfg(target_arch = "x86_64")]
            if self.$flag {
                // SAFETY: the flag is set only when the CPU has the features
                // `$wide` is compiled for (`crate::wide::available`).
                return unsafe { self.$wide($($arg),*) };
            }
            #[cfg(not(target_arch = "x86_64"))]
            let _ = self.$flag;
            self.$here($($arg),*)
        }

        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx512f,avx512vl,avx512dq,avx512bw,bmi1,bmi2,lzcnt,popcnt")]
        fn $wide(&mut self $(, $arg: $ty)*) -> $ret {
            self.$here($($arg),*)
        }
    };
}
pub(crate) use wide_dispatch;

include!("wide_features.rs");

/// True when this CPU can run the wide build.
#[inline]
pub fn available() -> bool {
    cpu_has_wide_features()
}
