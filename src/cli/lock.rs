//! Locks on outputs shared between processes: a sibling file `.NAME.lock` holding the holder's
//! process id, created exclusively, removed when the guard drops. A lock whose process is gone
//! (a killed run) is taken over.

use anyhow::{Context, Result};
use std::path::{Path, PathBuf};

/// A held lock on writing one file.
pub struct FileLock {
    path: PathBuf,
}

/// What to do when a live process holds the lock.
enum Busy {
    /// Wait for it (saying so once on stderr): the database build, whose file the waiter then
    /// reads.
    Wait,
    /// Fail, naming the holder: two batches writing one output cannot both be right.
    Fail,
}

impl FileLock {
    /// Take the lock for `doing` (e.g. "building") `target`, waiting while a live process
    /// holds it.
    pub fn acquire(target: &Path, doing: &str) -> Result<Self> {
        Self::take(target, doing, Busy::Wait)
    }

    /// Take the lock for writing `target`, or fail naming the live process that holds it.
    pub fn acquire_or_fail(target: &Path, doing: &str) -> Result<Self> {
        Self::take(target, doing, Busy::Fail)
    }

    fn take(target: &Path, doing: &str, busy: Busy) -> Result<Self> {
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let path = target.with_file_name(format!(".{name}.lock"));
        // the database's folder (data/) is made on demand; an output's must exist
        let make_folder = matches!(busy, Busy::Wait);
        if let Some(dir) = path
            .parent()
            .filter(|d| make_folder && !d.as_os_str().is_empty())
        {
            std::fs::create_dir_all(dir)
                .with_context(|| format!("cannot create {}", dir.display()))?;
        }
        let mut said = false;
        loop {
            match std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&path)
            {
                Ok(mut f) => {
                    use std::io::Write;
                    write!(f, "{}", std::process::id())
                        .with_context(|| format!("cannot write {}", path.display()))?;
                    return Ok(Self { path });
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    let holder = std::fs::read_to_string(&path).unwrap_or_default();
                    let holder = holder.trim();
                    if Self::is_stale(&path, holder) {
                        eprintln!(
                            "aerostat: taking over the stale lock {} (process {holder} is gone)",
                            path.display(),
                        );
                        std::fs::remove_file(&path).ok();
                        continue;
                    }
                    match busy {
                        Busy::Fail => anyhow::bail!(
                            "{} is being written by process {holder} (lock {}): wait for it to \
                             finish or write elsewhere",
                            target.display(),
                            path.display()
                        ),
                        Busy::Wait if !said => {
                            eprintln!(
                                "aerostat: waiting for process {holder} to finish {doing} {}…",
                                target.display()
                            );
                            said = true;
                        }
                        Busy::Wait => {}
                    }
                    std::thread::sleep(std::time::Duration::from_millis(100));
                }
                Err(e) => {
                    return Err(anyhow::anyhow!("cannot create {}: {e}", path.display()));
                }
            }
        }
    }

    /// Whether the lock's holder is gone: its process no longer exists or is a zombie (Linux's
    /// /proc, [`aerostat::output::process_is_gone`]), or,
    /// where that cannot be told, the lock is over an hour old. A lock still being written
    /// (no id yet) is not stale.
    fn is_stale(path: &Path, holder: &str) -> bool {
        let Ok(pid) = holder.parse::<u32>() else {
            let age = std::fs::metadata(path)
                .and_then(|m| m.modified())
                .ok()
                .and_then(|t| t.elapsed().ok());
            return age.is_some_and(|a| a.as_secs() > 3600);
        };
        aerostat::output::process_is_gone(pid)
    }
}

impl Drop for FileLock {
    fn drop(&mut self) {
        std::fs::remove_file(&self.path).ok();
    }
}
