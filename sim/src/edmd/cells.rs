//! Cell lists on the sheared-frame torus.
//!
//! Cells are rectangles in (xi, eta), i.e. parallelograms of tilt gamma in the
//! lab. Two touching disks have |d eta| <= 1 and |d xi| <= sqrt(1 + gamma^2)
//! <= sqrt(5)/2, so with cells at least that wide the 3x3 block around a
//! disk's cell holds every disk it can hit before it leaves its cell. At
//! least 4 cells per side keep the periodic image of every stencil pair
//! unique (see `geometry::ShearFrame::relative`).

use super::collision::select;

/// Smallest cell width along xi for |gamma| <= 1/2.
pub const MIN_CELL_XI: f64 = 1.118_033_988_749_895;

/// A disk's place in its cell's list, with the cell's column and row and
/// the disk's own data (`item`, its state in the event loop), in one cache
/// line: a scan that walks a list reads each disk's link and state from the
/// same line. Whether a neighbour in a list is a disk or a sentinel is read
/// through [`CellGrid::links`] without a branch.
#[derive(Debug, Clone, Copy)]
#[repr(C, align(64))]
struct Slot<P> {
    next: u32,
    prev: u32,
    cx: u32,
    cy: u32,
    item: P,
}

/// A cell's sentinel: the two links only, at the same offsets as in [`Slot`].
#[derive(Debug, Clone, Copy)]
#[repr(C)]
struct Sentinel {
    next: u32,
    prev: u32,
}

/// Cell lists: each cell is a circular doubly linked list through its own
/// sentinel (list index `n + c` for cell c; indices below n are disks), so
/// that inserting and removing never test for an end of list (such tests
/// are mispredicted half the time in a dilute gas, where a cell holds 0 or
/// 1 disk). The lists own each disk's `item` (`P`), which sits in the same
/// cache line as its links.
#[derive(Debug, Clone)]
pub struct CellGrid<P> {
    pub nx: usize,
    pub ny: usize,
    pub wx: f64,
    pub wy: f64,
    slot: Vec<Slot<P>>,
    sentinel: Vec<Sentinel>,
}

impl<P: Copy> CellGrid<P> {
    /// Grid of cells about `target` wide (never fewer than 4 per side) for
    /// n disks, each holding `fill` until set. Returns None when the box is
    /// too small for that.
    pub fn new(l: f64, target: f64, n: usize, fill: P) -> Option<Self> {
        let nx = (l / target.max(MIN_CELL_XI)).floor() as usize;
        let ny = (l / target.max(1.0)).floor() as usize;
        let nx = nx.max(4);
        let ny = ny.max(4);
        if l / (nx as f64) < MIN_CELL_XI * (1.0 + 1e-12) || l / (ny as f64) < 1.0 + 1e-12 {
            return None;
        }
        let unlinked = Slot { next: 0, prev: 0, cx: 0, cy: 0, item: fill };
        let mut g = Self {
            nx,
            ny,
            wx: l / nx as f64,
            wy: l / ny as f64,
            slot: vec![unlinked; n],
            sentinel: vec![Sentinel { next: 0, prev: 0 }; nx * ny],
        };
        g.clear();
        Some(g)
    }

    /// Number of disks.
    #[inline]
    pub fn len(&self) -> usize {
        self.slot.len()
    }

    #[inline]
    pub fn is_empty(&self) -> bool {
        self.slot.is_empty()
    }

    /// Disk i's item.
    #[inline(always)]
    pub fn item(&self, i: usize) -> &P {
        &self.slot[i].item
    }

    #[inline(always)]
    pub fn item_mut(&mut self, i: usize) -> &mut P {
        &mut self.slot[i].item
    }

    /// Every disk's item, in index order.
    pub fn items(&self) -> impl ExactSizeIterator<Item = &P> + '_ {
        self.slot.iter().map(|s| &s.item)
    }

    pub fn items_mut(&mut self) -> impl ExactSizeIterator<Item = &mut P> + '_ {
        self.slot.iter_mut().map(|s| &mut s.item)
    }

    #[inline]
    pub fn index(&self, cx: usize, cy: usize) -> usize {
        cy * self.nx + cx
    }

    #[inline]
    pub fn coords(&self, c: usize) -> (usize, usize) {
        (c % self.nx, c / self.nx)
    }

    /// Cell containing a sheared-frame position already wrapped into [0, L).
    pub fn locate(&self, xi: f64, eta: f64) -> usize {
        let cx = ((xi / self.wx) as usize).min(self.nx - 1);
        let cy = ((eta / self.wy) as usize).min(self.ny - 1);
        self.index(cx, cy)
    }

    #[inline]
    pub fn cell_of(&self, i: usize) -> usize {
        let k = &self.slot[i];
        k.cy as usize * self.nx + k.cx as usize
    }

    /// Column and row of particle i's cell.
    #[inline]
    pub fn coords_of(&self, i: usize) -> (usize, usize) {
        let k = &self.slot[i];
        (k.cx as usize, k.cy as usize)
    }

    /// Prefetches disk i's line: its links and item (see [`crate::memory_hint`]).
    #[inline(always)]
    pub fn prefetch_item(&self, i: usize) {
        crate::memory_hint::prefetch_line(&self.slot, i);
    }

    /// Prefetches cell c's sentinel (its list's first link).
    #[inline(always)]
    pub fn prefetch_cell(&self, c: usize) {
        crate::memory_hint::prefetch_line(&self.sentinel, c);
    }

    /// Bytes of the disks' lines and the sentinels.
    pub fn bytes(&self) -> usize {
        std::mem::size_of_val(self.slot.as_slice()) + std::mem::size_of_val(self.sentinel.as_slice())
    }

    /// Empties every cell. Particles must all be inserted again before use.
    pub fn clear(&mut self) {
        let n = self.slot.len() as u32;
        for (c, k) in self.sentinel.iter_mut().enumerate() {
            let s = n + c as u32;
            *k = Sentinel { next: s, prev: s };
        }
    }

    /// The links (next, prev) of list index k, a disk's or a sentinel's,
    /// chosen without a branch: whether a neighbour in a list is a disk or
    /// the sentinel is a coin toss in a dilute gas. Only list indices may be
    /// passed (k < n + cells): every `next` and `prev` ever stored is one,
    /// since `clear` stores sentinels, `insert_at` stores only i and n + c
    /// after indexing `slot[i]` and `sentinel[c]` (checked), and `remove`
    /// copies stored values.
    #[inline(always)]
    fn links(&mut self, k: u32) -> *mut u32 {
        let n = self.slot.len();
        let k = k as usize;
        debug_assert!(k < n + self.sentinel.len());
        let disk = self.slot.as_mut_ptr().wrapping_add(k) as usize;
        let cell = self.sentinel.as_mut_ptr().wrapping_add(k.wrapping_sub(n)) as usize;
        // both records start with `next: u32, prev: u32` (repr(C))
        select(k < n, disk, cell) as *mut u32
    }

    /// Stores `next` in list index k's links; k must have been stored in a
    /// list (see [`CellGrid::links`]).
    #[inline(always)]
    fn set_next(&mut self, k: u32, next: u32) {
        // SAFETY: k is a list index, so `links` points into `slot` or
        // `sentinel`, and both records begin with `next`
        unsafe { self.links(k).write(next) }
    }

    /// As [`CellGrid::set_next`], for `prev`.
    #[inline(always)]
    fn set_prev(&mut self, k: u32, prev: u32) {
        // SAFETY: as in `set_next`; `prev` follows `next` in both records
        unsafe { self.links(k).add(1).write(prev) }
    }

    #[inline]
    pub fn insert(&mut self, i: usize, c: usize) {
        let (cx, cy) = self.coords(c);
        self.insert_at(i, cx, cy);
    }

    /// Inserts i into the cell at column cx, row cy (no division).
    #[inline]
    pub fn insert_at(&mut self, i: usize, cx: usize, cy: usize) {
        let c = cy * self.nx + cx;
        let s = (self.slot.len() + c) as u32;
        let first = self.sentinel[c].next;
        let k = &mut self.slot[i];
        (k.next, k.prev, k.cx, k.cy) = (first, s, cx as u32, cy as u32);
        self.set_prev(first, i as u32);
        self.sentinel[c].next = i as u32;
    }

    #[inline]
    pub fn remove(&mut self, i: usize) {
        let Slot { next, prev, .. } = self.slot[i];
        self.set_next(prev, next);
        self.set_prev(next, prev);
    }

    /// First particle of cell c, or [`CellGrid::end`] of c if it is empty.
    #[inline]
    pub fn head(&self, c: usize) -> u32 {
        self.sentinel[c].next
    }

    /// The value after the last particle of cell c (its sentinel).
    #[inline]
    pub fn end(&self, c: usize) -> u32 {
        (self.slot.len() + c) as u32
    }

    /// The particle after disk k in its cell ([`CellGrid::end`] of the cell at the end).
    #[inline]
    pub fn next(&self, k: usize) -> u32 {
        self.slot[k].next
    }

    /// Calls `f` for every particle in cell `c`.
    #[inline]
    pub fn for_each_in(&self, c: usize, mut f: impl FnMut(usize)) {
        let end = self.end(c);
        let mut k = self.head(c);
        while k != end {
            f(k as usize);
            k = self.slot[k as usize].next;
        }
    }

    /// Renumbers the disks: slot k takes the disk (and item) of old slot
    /// `order[k]`, and the lists are rebuilt with it in cell `cell[order[k]]`,
    /// in order of k. `scratch` is reused (no allocation once grown).
    pub fn renumber(&mut self, order: &[u32], cell: &[u32], scratch: &mut Vec<P>) {
        scratch.clear();
        scratch.extend(order.iter().map(|&old| self.slot[old as usize].item));
        self.clear();
        for (k, (&old, &item)) in order.iter().zip(scratch.iter()).enumerate() {
            self.slot[k].item = item;
            self.insert(k, cell[old as usize] as usize);
        }
    }

    /// The three cells that a disk crossing along `axis` (0: xi, 1: eta)
    /// into the cell at (cx, cy) newly has in its 3x3 block: those of the
    /// column (axis 0) or row (axis 1) `beyond`.
    #[inline(always)]
    pub fn beyond(&self, axis: usize, (cx, cy): (usize, usize), beyond: usize) -> [usize; 3] {
        if axis == 0 {
            CellGrid::around(cy, self.ny).map(|row| row * self.nx + beyond)
        } else {
            CellGrid::around(cx, self.nx).map(|col| beyond * self.nx + col)
        }
    }
}

/// Index arithmetic on the periodic grid (no items involved).
impl CellGrid<()> {
    /// Neighbour column/row with periodic wrap.
    #[inline]
    pub fn shift(k: usize, d: isize, n: usize) -> usize {
        let m = k as isize + d;
        if m < 0 {
            (m + n as isize) as usize
        } else if m >= n as isize {
            (m - n as isize) as usize
        } else {
            m as usize
        }
    }

    /// The column or row after `k` (`up`) or before it, with periodic wrap,
    /// without a branch (which way a disk leaves is a coin toss).
    #[inline(always)]
    pub fn step(k: usize, n: usize, up: bool) -> usize {
        select(up, select(k + 1 == n, 0, k + 1), select(k == 0, n - 1, k.wrapping_sub(1)))
    }

    /// Column before, at and after `k` with periodic wrap.
    #[inline]
    pub fn around(k: usize, n: usize) -> [usize; 3] {
        [if k == 0 { n - 1 } else { k - 1 }, k, if k + 1 == n { 0 } else { k + 1 }]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Random inserts, moves and removals against a plain model (a cell per particle).
    #[test]
    fn lists_match_a_plain_model() {
        let n = 200;
        let mut g = CellGrid::new(30.0, 5.0, n, ()).unwrap();
        let cells = g.nx * g.ny;
        let mut rnd = crate::edmd::test_uniform(3);
        let mut model: Vec<Option<usize>> = vec![None; n];
        for step in 0..50_000 {
            let i = (rnd() * n as f64) as usize % n;
            if model[i].is_some() {
                g.remove(i);
                model[i] = None;
            }
            if step % 7 != 0 {
                let c = (rnd() * cells as f64) as usize % cells;
                g.insert(i, c);
                model[i] = Some(c);
                assert_eq!(g.cell_of(i), c);
                assert_eq!(g.coords_of(i), g.coords(c));
            }
            if step % 997 == 0 {
                for c in 0..cells {
                    let mut got = Vec::new();
                    g.for_each_in(c, |k| got.push(k));
                    got.sort_unstable();
                    let want: Vec<usize> = (0..n).filter(|&k| model[k] == Some(c)).collect();
                    assert_eq!(got, want, "cell {c} at step {step}");
                }
            }
        }
    }

    /// Renumbering moves each item with its disk and files it in the given
    /// cell, and the lists hold exactly the renumbered disks.
    #[test]
    fn renumber_moves_items_with_their_disks() {
        let n = 300;
        let mut g = CellGrid::new(40.0, 5.0, n, 0u64).unwrap();
        let cells = g.nx * g.ny;
        let mut rnd = crate::edmd::test_uniform(7);
        let cell: Vec<u32> = (0..n).map(|_| ((rnd() * cells as f64) as usize % cells) as u32).collect();
        for (i, &c) in cell.iter().enumerate() {
            *g.item_mut(i) = 1000 + i as u64;
            g.insert(i, c as usize);
        }
        // a random permutation: new slot k holds old disk order[k]
        let mut order: Vec<u32> = (0..n as u32).collect();
        for k in (1..n).rev() {
            order.swap(k, (rnd() * (k + 1) as f64) as usize % (k + 1));
        }
        g.renumber(&order, &cell, &mut Vec::new());
        for (k, &old) in order.iter().enumerate() {
            assert_eq!(*g.item(k), 1000 + old as u64);
            assert_eq!(g.cell_of(k), cell[old as usize] as usize);
        }
        let mut met = vec![0; n];
        for c in 0..cells {
            g.for_each_in(c, |k| {
                assert_eq!(g.cell_of(k), c);
                met[k] += 1;
            });
        }
        assert!(met.iter().all(|&m| m == 1));
    }
}
