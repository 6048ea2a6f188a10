//! The CPU time of the calling thread: on a loaded shared machine a steadier
//! measure of a computation's cost than wall time.
//!
//! Read from `/proc/thread-self/schedstat` (nanoseconds, the scheduler's
//! `sum_exec_runtime`), falling back to `utime + stime` of
//! `/proc/thread-self/stat` (clock ticks, 100 Hz assumed, so no `sysconf`).
//! Stolen time of a busy machine is not counted; cache contention is.

/// Which thread clock was read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ClockSource {
    Schedstat,
    Stat,
}

impl ClockSource {
    pub fn name(self) -> &'static str {
        match self {
            ClockSource::Schedstat => "/proc/thread-self/schedstat (ns)",
            ClockSource::Stat => "/proc/thread-self/stat utime+stime (10 ms ticks)",
        }
    }
}

/// CPU time of the calling thread in nanoseconds, and where it came from
/// (None off Linux).
pub fn thread_cpu_ns() -> Option<(u64, ClockSource)> {
    if let Some(ns) = std::fs::read_to_string("/proc/thread-self/schedstat").ok().as_deref().and_then(parse_schedstat) {
        return Some((ns, ClockSource::Schedstat));
    }
    let ticks = std::fs::read_to_string("/proc/thread-self/stat").ok().as_deref().and_then(parse_stat_ticks)?;
    Some((ticks * 10_000_000, ClockSource::Stat))
}

/// First field of `schedstat`: time on the CPU in ns.
pub fn parse_schedstat(text: &str) -> Option<u64> {
    text.split_whitespace().next()?.parse().ok()
}

/// utime + stime (fields 14 and 15) of `stat`, in clock ticks. The command
/// name (field 2) may contain spaces and parentheses, so fields are counted
/// after its last `)`.
pub fn parse_stat_ticks(text: &str) -> Option<u64> {
    let rest = &text[text.rfind(')')? + 1..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    // rest starts at field 3 (state): utime is field 14, i.e. index 11
    Some(f.get(11)?.parse::<u64>().ok()? + f.get(12)?.parse::<u64>().ok()?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn proc_parsers() {
        assert_eq!(parse_schedstat("131835 1080136 2\n"), Some(131835));
        assert_eq!(parse_schedstat(""), None);
        let stat = "6636 (a b) c) R 6633 6633 6137 0 -1 4194304 117 0 0 0 17 4 0 0 20 0 1 0";
        assert_eq!(parse_stat_ticks(stat), Some(21));
        assert_eq!(parse_stat_ticks("6636 (x) R 1 2"), None);
    }

    /// The live clock is monotone on this thread and counts a busy loop.
    #[test]
    fn the_thread_clock_advances_with_work() {
        let Some((a, _)) = thread_cpu_ns() else { return };
        let mut x = 1u64;
        let start = std::time::Instant::now();
        while start.elapsed().as_millis() < 30 {
            x = x.wrapping_mul(6364136223846793005).wrapping_add(1);
        }
        std::hint::black_box(x);
        let (b, _) = thread_cpu_ns().expect("the clock read once reads again");
        assert!(b > a, "{a} -> {b}");
    }
}
