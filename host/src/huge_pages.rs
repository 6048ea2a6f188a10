//! A global allocator that asks Linux for transparent huge pages (2 MiB) on
//! large allocations, for the binaries that run the engines.
//!
//! Above about 2e4 disks the EDMD working set (about 200 bytes per disk)
//! outgrows the reach of the TLB with 4 KiB pages, and each event touches
//! records anywhere in it, so page walks add to the cache misses. Allocations
//! of at least [`THRESHOLD`] bytes are rounded up to whole huge pages,
//! aligned to 2 MiB and marked `MADV_HUGEPAGE` before they are first touched,
//! so that all of such an array lies on huge pages (at the cost of at most
//! one page per allocation). The kernel faults them in as huge pages when
//! `/sys/kernel/mm/transparent_hugepage/enabled` is `madvise` or `always`;
//! otherwise, and off Linux, this is the system allocator. Results do not
//! depend on where memory lives; the measured gains are in
//! `bench/results/2026-12-15-vm-engine-tuning/`.
//!
//! Use in a binary: `#[global_allocator] static ALLOC: host::huge_pages::HugePageAlloc = host::huge_pages::HugePageAlloc;`

use std::alloc::{GlobalAlloc, Layout, System};

/// Size of a transparent huge page on x86-64 and aarch64 (4 KiB base pages).
pub const HUGE_PAGE: usize = 2 << 20;

/// Allocations at least this large get huge pages, their size rounded up
/// to a whole number of them.
pub const THRESHOLD: usize = HUGE_PAGE / 2;

/// The allocator of the module doc.
#[derive(Debug, Clone, Copy, Default)]
pub struct HugePageAlloc;

/// The layout actually requested from the system allocator for `layout`:
/// for a large one, whole huge pages on a huge-page boundary.
#[inline]
fn backing(layout: Layout) -> Layout {
    if layout.size() >= THRESHOLD && layout.align() < HUGE_PAGE {
        let whole = layout.size().checked_next_multiple_of(HUGE_PAGE);
        whole.and_then(|size| Layout::from_size_align(size, HUGE_PAGE).ok()).unwrap_or(layout)
    } else {
        layout
    }
}

/// Marks the whole huge pages of a fresh allocation for THP. Advice only:
/// a failure (e.g. THP disabled) leaves ordinary pages.
#[inline]
fn advise(ptr: *mut u8, size: usize) {
    #[cfg(target_os = "linux")]
    if size >= THRESHOLD && !ptr.is_null() {
        let len = size & !(HUGE_PAGE - 1);
        // SAFETY: [ptr, ptr + len) lies inside the allocation just returned
        // (ptr is 2 MiB aligned by `backing`, len <= size); madvise with
        // MADV_HUGEPAGE changes no contents and no mapping.
        unsafe {
            libc::madvise(ptr.cast(), len, libc::MADV_HUGEPAGE);
        }
    }
    #[cfg(not(target_os = "linux"))]
    let _ = (ptr, size);
}

/// Memory of this process on transparent huge pages (`AnonHugePages` of
/// `/proc/self/smaps_rollup`, Linux), to see whether the allocator took effect.
pub fn huge_pages_kib() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/smaps_rollup").ok()?;
    let line = s.lines().find(|l| l.starts_with("AnonHugePages:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

// SAFETY: every method forwards to `System` with the layout `backing`
// derives deterministically from the caller's layout, so each block is freed
// or resized with the layout it was allocated with; `backing` only raises
// the size and the alignment, so the block satisfies the caller's layout too.
unsafe impl GlobalAlloc for HugePageAlloc {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let backing = backing(layout);
        let ptr = unsafe { System.alloc(backing) };
        advise(ptr, backing.size());
        ptr
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        if layout.size() < THRESHOLD {
            return unsafe { System.alloc_zeroed(layout) };
        }
        // zero after the advice, so that the first touch faults huge pages
        let ptr = unsafe { self.alloc(layout) };
        if !ptr.is_null() {
            unsafe { ptr.write_bytes(0, layout.size()) };
        }
        ptr
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, backing(layout)) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if layout.size() < THRESHOLD && new_size < THRESHOLD {
            return unsafe { System.realloc(ptr, layout, new_size) };
        }
        // a large block on either side: a fresh block, advised before the
        // copy first touches it
        let Ok(new_layout) = Layout::from_size_align(new_size, layout.align()) else {
            return std::ptr::null_mut();
        };
        let p = unsafe { self.alloc(new_layout) };
        if !p.is_null() {
            unsafe {
                std::ptr::copy_nonoverlapping(ptr, p, layout.size().min(new_size));
                self.dealloc(ptr, layout);
            }
        }
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Large layouts become whole, aligned huge pages; small ones, and ones
    /// whose rounding would overflow, stay as they are.
    #[test]
    fn large_blocks_take_whole_huge_pages() {
        let l = |size, align| Layout::from_size_align(size, align).unwrap();
        assert_eq!(backing(l(THRESHOLD - 1, 8)), l(THRESHOLD - 1, 8));
        assert_eq!(backing(l(THRESHOLD, 8)), l(HUGE_PAGE, HUGE_PAGE));
        assert_eq!(backing(l(HUGE_PAGE, 64)), l(HUGE_PAGE, HUGE_PAGE));
        assert_eq!(backing(l(HUGE_PAGE + 1, 64)), l(2 * HUGE_PAGE, HUGE_PAGE));
        assert_eq!(backing(l(3 * THRESHOLD + 5, 16)), l(2 * HUGE_PAGE, HUGE_PAGE));
        let huge = l(isize::MAX as usize - 100, 8);
        assert_eq!(backing(huge), huge);
    }

    /// Small and large blocks through alloc, alloc_zeroed and realloc across
    /// the threshold: aligned as asked (large ones to 2 MiB), usable, and
    /// their contents kept by realloc.
    #[test]
    fn blocks_are_aligned_usable_and_kept_by_realloc() {
        let a = HugePageAlloc;
        for &(size, align) in &[(64usize, 8usize), (THRESHOLD - 1, 16), (THRESHOLD, 8), (3 * THRESHOLD + 5, 64)] {
            let layout = Layout::from_size_align(size, align).unwrap();
            unsafe {
                let p = a.alloc(layout);
                assert!(!p.is_null());
                assert_eq!(p as usize % align, 0);
                if size >= THRESHOLD {
                    assert_eq!(p as usize % HUGE_PAGE, 0);
                }
                p.write_bytes(0xab, size);
                assert_eq!(*p.add(size - 1), 0xab);
                a.dealloc(p, layout);

                let z = a.alloc_zeroed(layout);
                assert!((0..size).step_by(4093).all(|k| *z.add(k) == 0) && *z.add(size - 1) == 0);
                a.dealloc(z, layout);
            }
        }
        // grow from small to large and back, keeping the prefix
        unsafe {
            let small = Layout::from_size_align(1000, 8).unwrap();
            let p = a.alloc(small);
            for k in 0..1000 {
                *p.add(k) = (k % 251) as u8;
            }
            let big = a.realloc(p, small, 5 * HUGE_PAGE);
            assert_eq!(big as usize % HUGE_PAGE, 0);
            assert!((0..1000).all(|k| *big.add(k) == (k % 251) as u8));
            let big_layout = Layout::from_size_align(5 * HUGE_PAGE, 8).unwrap();
            let back = a.realloc(big, big_layout, 500);
            assert!((0..500).all(|k| *back.add(k) == (k % 251) as u8));
            a.dealloc(back, Layout::from_size_align(500, 8).unwrap());
        }
    }
}
