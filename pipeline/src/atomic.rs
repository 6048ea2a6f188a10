//! Atomic file writes: write to a temporary file in the destination's
//! directory, flush it to disk, then rename over the destination. A reader
//! (or a resumed run) therefore sees either the old file or the complete
//! new one, never a truncated file.

use std::fs::{self, File};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Temporary files carry this marker so they can be recognised (and
/// ignored when listing finished trajectories).
pub const TMP_MARKER: &str = ".tmp-";

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// The writer's process id if `name` is a temporary of [`temp_path_for`]:
/// `.<file>.tmp-<pid>-<random>-<n>`.
pub fn temp_owner(name: &str) -> Option<u32> {
    let rest = name.strip_prefix('.')?;
    let (_, tail) = rest.rsplit_once(TMP_MARKER)?;
    let mut parts = tail.split('-');
    let (pid, random, n) = (parts.next()?, parts.next()?, parts.next()?);
    let digits =
        |s: &str, hex: bool| !s.is_empty() && s.bytes().all(|b| if hex { b.is_ascii_hexdigit() } else { b.is_ascii_digit() });
    (parts.next().is_none() && digits(pid, false) && digits(random, true) && digits(n, false)).then(|| pid.parse().ok()).flatten()
}

/// A random number fixed for this process, so that temporaries of two processes with the same
/// id (on two hosts sharing a data root) never share a name.
fn process_nonce() -> u64 {
    use std::hash::{BuildHasher, Hasher};
    static NONCE: std::sync::OnceLock<u64> = std::sync::OnceLock::new();
    *NONCE.get_or_init(|| std::collections::hash_map::RandomState::new().build_hasher().finish())
}

/// A unique temporary path next to `dest` (same directory, hence same
/// filesystem, so the final rename is atomic).
pub fn temp_path_for(dest: &Path) -> PathBuf {
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let name = dest.file_name().and_then(|n| n.to_str()).unwrap_or("file");
    let tmp = format!(".{name}{TMP_MARKER}{}-{:016x}-{n}", std::process::id(), process_nonce());
    dest.with_file_name(tmp)
}

/// Writes `dest` atomically with `write`, which receives the open temp
/// file. Creates the parent directory. On any error the temp file is
/// removed and `dest` is untouched.
pub fn write_atomic<F>(dest: &Path, write: F) -> io::Result<()>
where
    F: FnOnce(&mut File) -> io::Result<()>,
{
    let mut one = FileSet::new();
    one.add_with(dest, |tmp| {
        let mut f = File::create(tmp)?;
        write(&mut f)?;
        f.flush()
    })?;
    one.commit().map(drop)
}

/// Atomic write of a byte buffer.
pub fn write_bytes_atomic(dest: &Path, bytes: &[u8]) -> io::Result<()> {
    write_atomic(dest, |f| f.write_all(bytes))
}

/// Files that belong together (a table's CSV, parquet and metadata; a figure's SVG, PNG, CSV
/// and caption), written as one set: each is staged as a temporary beside its destination and
/// flushed to disk, and only [`FileSet::commit`], once every file is staged, renames them into
/// place. A failure while staging (a full disk) leaves every destination as it was and removes
/// the temporaries; a set dropped without commit is discarded the same way.
#[derive(Debug, Default)]
pub struct FileSet {
    /// (temporary, destination)
    staged: Vec<(PathBuf, PathBuf)>,
}

impl FileSet {
    pub fn new() -> FileSet {
        FileSet::default()
    }

    /// Stages `bytes` for `dest` (creating its directory).
    pub fn add(&mut self, dest: &Path, bytes: &[u8]) -> io::Result<()> {
        self.add_with(dest, |tmp| fs::write(tmp, bytes))
    }

    /// Stages `dest` by letting `write` create the file at the temporary path it is given.
    pub fn add_with(&mut self, dest: &Path, write: impl FnOnce(&Path) -> io::Result<()>) -> io::Result<()> {
        if let Some(dir) = dest.parent().filter(|d| !d.as_os_str().is_empty()) {
            fs::create_dir_all(dir)?;
        }
        let tmp = temp_path_for(dest);
        // registered first, so that a failing writer's partial file is removed on drop
        self.staged.push((tmp.clone(), dest.to_path_buf()));
        write(&tmp)?;
        File::open(&tmp)?.sync_all()
    }

    /// Renames every staged file into place; returns the destinations.
    pub fn commit(mut self) -> io::Result<Vec<PathBuf>> {
        for (tmp, dest) in &self.staged {
            // on an error, drop removes the temporaries not yet renamed
            fs::rename(tmp, dest)?;
        }
        Ok(std::mem::take(&mut self.staged).into_iter().map(|(_, dest)| dest).collect())
    }
}

impl Drop for FileSet {
    fn drop(&mut self) {
        for (tmp, _) in &self.staged {
            let _ = fs::remove_file(tmp);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("usf-atomic-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn writes_and_replaces() {
        let d = scratch("replace");
        let p = d.join("sub/out.txt");
        write_bytes_atomic(&p, b"first").unwrap();
        write_bytes_atomic(&p, b"second").unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"second");
        // No temp file left behind.
        let names: Vec<_> = fs::read_dir(p.parent().unwrap()).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names.len(), 1, "{names:?}");
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn failed_write_leaves_old_file_and_no_temp() {
        let d = scratch("fail");
        let p = d.join("out.txt");
        write_bytes_atomic(&p, b"old").unwrap();
        let err = write_atomic(&p, |f| {
            f.write_all(b"partial new contents")?;
            Err(io::Error::other("interrupted"))
        });
        assert!(err.is_err());
        assert_eq!(fs::read(&p).unwrap(), b"old");
        let names: Vec<_> = fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names.len(), 1, "{names:?}");
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_set_is_written_whole_or_not_at_all() {
        let d = scratch("set");
        let (a, b) = (d.join("t.csv"), d.join("t.parquet"));
        let mut set = FileSet::new();
        set.add(&a, b"old csv").unwrap();
        set.add(&b, b"old parquet").unwrap();
        assert!(!a.exists() && !b.exists(), "nothing in place before commit");
        assert_eq!(set.commit().unwrap(), vec![a.clone(), b.clone()]);
        // the second file fails while staging (a full disk): neither changes, no temporary stays
        let mut set = FileSet::new();
        set.add(&a, b"new csv").unwrap();
        let err = set.add_with(&b, |tmp| {
            fs::write(tmp, b"half")?;
            Err(io::Error::other("no space left on device"))
        });
        assert!(err.is_err());
        drop(set);
        assert_eq!(fs::read(&a).unwrap(), b"old csv");
        assert_eq!(fs::read(&b).unwrap(), b"old parquet");
        let names: Vec<_> = fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names.len(), 2, "{names:?}");
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn temporaries_name_their_owner_and_nothing_else_does() {
        let t = temp_path_for(Path::new("/a/traj-00001.parquet"));
        assert_eq!(temp_owner(t.file_name().unwrap().to_str().unwrap()), Some(std::process::id()));
        for other in
            ["notes.tmp-keep.txt", ".notes.tmp-keep", ".x.tmp-12-zz-3", ".x.tmp-12-ab", ".x.tmp-12-ab-3-4", "x.tmp-1-a-2"]
        {
            assert_eq!(temp_owner(other), None, "{other}");
        }
    }

    #[test]
    fn temp_is_in_the_same_directory() {
        let p = Path::new("/a/b/c.parquet");
        let t = temp_path_for(p);
        assert_eq!(t.parent(), p.parent());
        assert!(t.to_str().unwrap().contains(TMP_MARKER));
    }
}
