//! The CPU's prefetch instruction: a hint to the memory system that never
//! changes a result. The EDMD event loop uses it to overlap the cache misses
//! of coming events with the current one (which hints it issues is
//! [`crate::edmd::PrefetchPolicy`]).

/// Asks the CPU to bring the cache line of `v[i]` into the first-level
/// cache. Any index is allowed: out of range the hint is wasted, never a
/// fault, and no memory is read.
#[inline(always)]
pub fn prefetch_line<T>(v: &[T], i: usize) {
    #[cfg(target_arch = "x86_64")]
    {
        // wrapping: forming an out-of-range address is then defined
        let p = v.as_ptr().wrapping_add(i) as *const i8;
        // SAFETY: PREFETCHh is a hint; it never faults and has no
        // architecturally visible effect, whatever the address (Intel SDM
        // vol. 2B, PREFETCHh), and SSE is part of the x86-64 baseline.
        unsafe { std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(p) };
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (v, i);
}

#[cfg(test)]
mod tests {
    use super::prefetch_line;

    /// In range, one past the end, far out of range and on an empty slice:
    /// no fault, and the data are untouched.
    #[test]
    fn prefetch_is_harmless_for_any_index() {
        let v: Vec<u64> = (0..1000).collect();
        for i in [0, 1, 999, 1000, 1 << 20, usize::MAX / 16, usize::MAX] {
            prefetch_line(&v, i);
        }
        prefetch_line::<u8>(&[], 5);
        assert!(v.iter().enumerate().all(|(k, &x)| x == k as u64));
    }
}
