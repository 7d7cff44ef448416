//! Writing outputs so that nothing half-written is ever left under the final name: every file
//! aerostat writes (databases, batch results, CSV tables, figures) goes to a temporary sibling
//! that is renamed into place, and is removed on failure.

use std::fs::File;
use std::io::Write;
use std::path::Path;

use crate::error::{Error, Result};

/// Write `path` through a temporary sibling renamed into place: `write` writes the temporary
/// file by its path (it keeps `path`'s extension, for writers that choose a format by it); on
/// any failure the temporary file is removed and `path` is left as it was. A `path` that is
/// not a regular file (a device such as /dev/null, a FIFO) is written directly.
///
/// # Errors
/// [`Error::Io`] naming the path, with `write`'s message.
pub fn write_atomically_at(
    path: &Path,
    write: impl FnOnce(&Path) -> std::result::Result<(), String>,
) -> Result<()> {
    // A device, FIFO or socket (`-o /dev/null`, `-o /dev/stdout`) is written in place: a rename
    // would replace it with a regular file (as root, /dev/null itself).
    if std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir()) {
        return write(path).map_err(|e| Error::io(format!("{}: {e}", path.display())));
    }
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let ext = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    remove_stale_temporaries(path, &name);
    let tmp = path.with_file_name(format!(".{name}.tmp-{}{ext}", std::process::id()));
    let result = write(&tmp)
        .and_then(|()| std::fs::rename(&tmp, path).map_err(|e| format!("cannot write: {e}")))
        .map_err(|e| Error::io(format!("{}: {e}", path.display())));
    if result.is_err() {
        std::fs::remove_file(&tmp).ok();
    }
    result
}

/// Remove the temporary siblings `.NAME.tmp-PID…` of `path` left by writers that were killed
/// (their process is gone; Linux's /proc tells), so that an interrupted run leaves nothing
/// behind after the next one. A live writer's temporary file is left alone.
fn remove_stale_temporaries(path: &Path, name: &str) {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let prefix = format!(".{name}.tmp-");
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let file = e.file_name().to_string_lossy().into_owned();
        let Some(rest) = file.strip_prefix(&prefix) else {
            continue;
        };
        let pid: String = rest.chars().take_while(char::is_ascii_digit).collect();
        if pid.parse().is_ok_and(process_is_gone) {
            std::fs::remove_file(e.path()).ok();
        }
    }
}

/// Whether process `pid` is gone, as far as Linux's /proc tells: no such process, or one that
/// has died and not yet been reaped (a zombie, state `Z` or `X`). `false` where /proc is
/// missing (nothing can be told).
pub fn process_is_gone(pid: u32) -> bool {
    let proc = Path::new("/proc");
    if !proc.is_dir() {
        return false;
    }
    match std::fs::read_to_string(proc.join(pid.to_string()).join("stat")) {
        // "pid (comm) S …": the state follows the last ')' (comm may hold one)
        Ok(stat) => stat
            .rsplit_once(')')
            .and_then(|(_, rest)| rest.trim_start().chars().next())
            .is_some_and(|state| matches!(state, 'Z' | 'X')),
        Err(_) => !proc.join(pid.to_string()).exists(),
    }
}

/// [`write_atomically_at`] for a writer of an open file: `fill` writes it, then it is flushed
/// and synced before the rename.
///
/// # Errors
/// [`Error::Io`] naming the path.
pub fn write_atomically(
    path: &Path,
    fill: impl FnOnce(&mut File) -> std::result::Result<(), String>,
) -> Result<()> {
    write_atomically_at(path, |tmp| {
        let mut file = File::create(tmp).map_err(|e| format!("cannot create: {e}"))?;
        fill(&mut file).map_err(|e| format!("cannot write: {e}"))?;
        file.flush().map_err(|e| format!("cannot write: {e}"))?;
        file.sync_all().ok();
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_dead_unreaped_process_is_gone_a_live_one_is_not() {
        if !Path::new("/proc").is_dir() {
            eprintln!("skipped: no /proc");
            return;
        }
        assert!(!process_is_gone(std::process::id()));
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let pid = child.id();
        // exited but not yet waited for: a zombie, whose /proc entry still exists
        let started = std::time::Instant::now();
        while !process_is_gone(pid) && started.elapsed().as_secs() < 10 {
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        assert!(
            Path::new("/proc").join(pid.to_string()).exists(),
            "still a zombie"
        );
        assert!(process_is_gone(pid));
        child.wait().unwrap();
        assert!(process_is_gone(pid));
    }

    #[cfg(unix)]
    #[test]
    fn a_device_is_written_in_place_not_replaced() {
        use std::os::unix::fs::FileTypeExt;
        let null = Path::new("/dev/null");
        let is_device = || std::fs::metadata(null).is_ok_and(|m| m.file_type().is_char_device());
        if !is_device() {
            eprintln!("skipped: /dev/null is not a device on this machine");
            return;
        }
        write_atomically(null, |f| {
            f.write_all(b"discarded").map_err(|e| e.to_string())
        })
        .unwrap();
        assert!(is_device(), "/dev/null was replaced by the rename");
        let dir = std::env::temp_dir().join(format!("aerostat-output-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("x.csv");
        write_atomically(&file, |f| f.write_all(b"a\n").map_err(|e| e.to_string())).unwrap();
        assert_eq!(std::fs::read(&file).unwrap(), b"a\n");
        std::fs::remove_dir_all(&dir).ok();
    }
}
