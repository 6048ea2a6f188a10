//! Claims on trajectories, so that processes sharing one data root (two full runs, a rerun
//! while a run is going, overlapping shards) split the work instead of each doing all of it.
//!
//! Before simulating trajectory `i`, a process creates `traj-NNNNN.claim` with `O_EXCL`, holding
//! its host and process id, and touches it while it works ([`Claim::heartbeat`]); the finished
//! trajectory file, renamed into place, then marks the work done and the claim is removed. A
//! claim is taken over when its owner is gone: a process of this host that is no longer running,
//! or a claim not touched for [`crate::cache::STALE_AFTER`] (an owner on another host, or one
//! killed before it could clean up). Claims never decide a result, only who computes it: were two
//! processes to compute the same trajectory, both would write the same bytes.

use crate::cache::{STALE_AFTER, process_alive};
use std::fs::{self, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant, SystemTime};

/// How often a working process touches its claims (well inside [`STALE_AFTER`]).
pub const HEARTBEAT: Duration = Duration::from_secs(60);

/// The claim file of trajectory `index` in run directory `dir`.
pub fn claim_path(dir: &Path, index: u64) -> PathBuf {
    dir.join(format!("traj-{index:05}.claim"))
}

/// This host's name (`/proc/sys/kernel/hostname`, else `/etc/hostname`).
pub fn host_name() -> &'static str {
    static HOST: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    HOST.get_or_init(|| {
        ["/proc/sys/kernel/hostname", "/etc/hostname"]
            .iter()
            .find_map(|p| fs::read_to_string(p).ok())
            .map(|s| s.trim().to_string())
            .filter(|s| !s.is_empty())
            .unwrap_or_else(|| "unknown-host".into())
    })
}

/// A claim's text on one line (for messages).
fn owner_text(path: &Path) -> String {
    fs::read_to_string(path).unwrap_or_default().split_whitespace().collect::<Vec<_>>().join(" ")
}

/// A held claim; dropping it removes the file.
#[derive(Debug)]
pub struct Claim {
    path: PathBuf,
    touched: std::sync::Mutex<Instant>,
}

/// What [`try_claim`] found.
#[derive(Debug)]
pub enum ClaimOutcome {
    Claimed(Claim),
    /// Another live process holds the claim; the text says who.
    Busy(String),
}

/// Claims `path` for this process, taking over a claim whose owner is gone.
pub fn try_claim(path: &Path) -> io::Result<ClaimOutcome> {
    let me = format!("host = {:?}\npid = {}\n", host_name(), std::process::id());
    for _ in 0..2 {
        match OpenOptions::new().write(true).create_new(true).open(path) {
            Ok(mut f) => {
                f.write_all(me.as_bytes())?;
                return Ok(ClaimOutcome::Claimed(Claim { path: path.to_path_buf(), touched: Instant::now().into() }));
            }
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => {
                if !owner_gone(path, &fs::read_to_string(path).unwrap_or_default()) {
                    return Ok(ClaimOutcome::Busy(owner_text(path)));
                }
                match fs::remove_file(path) {
                    Ok(()) => {}
                    Err(e) if e.kind() == io::ErrorKind::NotFound => {}
                    Err(e) => return Err(e),
                }
            }
            Err(e) => return Err(e),
        }
    }
    // someone else took over the stale claim between our removal and our creation
    Ok(ClaimOutcome::Busy(owner_text(path)))
}

/// Whether the claim at `path`, whose text is `owner`, has lost its owner.
fn owner_gone(path: &Path, owner: &str) -> bool {
    let age = fs::metadata(path).and_then(|m| m.modified()).ok().and_then(|t| SystemTime::now().duration_since(t).ok());
    if age.is_some_and(|a| a > STALE_AFTER) {
        return true;
    }
    let field = |key: &str| {
        owner
            .lines()
            .find_map(|l| l.strip_prefix(key)?.trim_start().strip_prefix('=').map(|v| v.trim().trim_matches('"').to_string()))
    };
    match (field("host"), field("pid").and_then(|p| p.parse::<u32>().ok())) {
        (Some(host), Some(pid)) => host == host_name() && !process_alive(pid),
        // being written this instant (created, text not yet in): a live owner
        _ => false,
    }
}

impl Claim {
    /// Touches the claim if [`HEARTBEAT`] has passed since the last touch (cheap otherwise).
    pub fn heartbeat(&self) {
        let Ok(mut last) = self.touched.try_lock() else { return };
        if last.elapsed() >= HEARTBEAT {
            *last = Instant::now();
            if let Ok(f) = OpenOptions::new().append(true).open(&self.path) {
                let _ = f.set_modified(SystemTime::now());
            }
        }
    }
}

impl Drop for Claim {
    fn drop(&mut self) {
        let _ = fs::remove_file(&self.path);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("usf-claim-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_claim_excludes_others_until_dropped() {
        let d = scratch("excl");
        let p = claim_path(&d, 3);
        let ClaimOutcome::Claimed(c) = try_claim(&p).unwrap() else { panic!("first claim") };
        assert!(matches!(try_claim(&p).unwrap(), ClaimOutcome::Busy(who) if who.contains(&std::process::id().to_string())));
        drop(c);
        assert!(!p.exists());
        assert!(matches!(try_claim(&p).unwrap(), ClaimOutcome::Claimed(_)));
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_dead_or_silent_owners_claim_is_taken_over_a_live_one_is_not() {
        let d = scratch("stale");
        let dead = u32::MAX - 7; // above Linux's pid limit: never a running process
        let here = host_name();
        let write = |i: u64, text: String, aged: bool| {
            let p = claim_path(&d, i);
            fs::write(&p, text).unwrap();
            if aged {
                fs::File::options().append(true).open(&p).unwrap().set_modified(SystemTime::now() - 2 * STALE_AFTER).unwrap();
            }
            p
        };
        let p = write(1, format!("host = {here:?}\npid = {dead}\n"), false);
        assert!(matches!(try_claim(&p).unwrap(), ClaimOutcome::Claimed(_)), "a dead process of this host");
        let p = write(2, format!("host = \"elsewhere\"\npid = {dead}\n"), false);
        assert!(matches!(try_claim(&p).unwrap(), ClaimOutcome::Busy(_)), "another host's recent claim");
        let p = write(3, format!("host = \"elsewhere\"\npid = {dead}\n"), true);
        assert!(matches!(try_claim(&p).unwrap(), ClaimOutcome::Claimed(_)), "not touched for STALE_AFTER");
        let p = write(4, format!("host = {here:?}\npid = {}\n", std::process::id()), false);
        assert!(matches!(try_claim(&p).unwrap(), ClaimOutcome::Busy(_)), "a live process of this host");
        let p = write(5, String::new(), false);
        assert!(matches!(try_claim(&p).unwrap(), ClaimOutcome::Busy(_)), "a claim being written");
        fs::remove_dir_all(&d).unwrap();
    }
}
