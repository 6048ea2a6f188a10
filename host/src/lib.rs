//! Host concerns of the project's binaries, kept out of the physics crates:
//! - [`huge_pages`]: a global allocator that backs large arrays with 2 MiB
//!   transparent huge pages (Linux);
//! - [`sigpipe`]: command-line tools that stop quietly when their reader goes away;
//! - [`cpu_clock`]: the CPU time of the calling thread, for benchmarks on a shared machine.
//!
//! None of them changes a simulated number.

pub mod cpu_clock;
pub mod huge_pages;
pub mod sigpipe;
