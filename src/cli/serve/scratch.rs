//! A request's scratch files for `aerostat serve`: an uploaded body (a batch's target list, a
//! wind profile) or a drawn figure, for the commands that read or write a file. They live in a
//! folder of the request's own (`aerostat-serve-PID-` and a random name, 0700, created only once
//! a file is needed), each file created exclusively with mode 0600, all removed with the
//! request; their names never reach the client ([`Scratch::hide`]). A server stopped by a
//! signal removes its own folders ([`sweep_own`]); one killed outright leaves them, and the
//! next server to start removes the folders of servers that are gone ([`sweep_dead`]).

use anyhow::{Context, Result};
use std::path::{Path, PathBuf};

/// The name of an uploaded target list in the folder.
pub(super) const TARGETS_FILE: &str = "targets.csv";
/// The name of an uploaded wind profile in the folder.
pub(super) const WIND_FILE: &str = "wind.csv";
/// The name of an uploaded set of profiles (a long table in CSV, or an IGRA 2 file: told
/// apart by their content) in the folder.
pub(super) const PROFILES_FILE: &str = "profiles.txt";
/// The name of a lifting body's coefficient table given as the `body_table` parameter.
pub(super) const BODY_FILE: &str = "body.csv";
/// The name of an uploaded set of profiles in Parquet (its magic bytes `PAR1`).
pub(super) const PROFILES_PARQUET: &str = "profiles.parquet";
/// The name of an uploaded IGRA 2 station list (the `stations` part).
pub(super) const STATIONS_FILE: &str = "igra2-station-list.txt";

/// The start of every scratch folder's name, before the server's process id.
const PREFIX: &str = "aerostat-serve-";

/// The scratch folders in the system's temporary folder, with the process id their name
/// carries: folders only (never a link), and only this user's.
fn folders() -> Vec<(u32, PathBuf)> {
    let Ok(entries) = std::fs::read_dir(std::env::temp_dir()) else {
        return Vec::new();
    };
    entries
        .flatten()
        .filter_map(|e| {
            let name = e.file_name().into_string().ok()?;
            let pid: u32 = name.strip_prefix(PREFIX)?.split('-').next()?.parse().ok()?;
            let meta = std::fs::symlink_metadata(e.path()).ok()?;
            #[cfg(unix)]
            {
                // this process's user owns /proc/self (Linux; elsewhere nothing is swept)
                use std::os::unix::fs::MetadataExt;
                let own = std::fs::metadata("/proc/self").ok()?.uid();
                if meta.uid() != own {
                    return None;
                }
            }
            meta.is_dir().then(|| (pid, e.path()))
        })
        .collect()
}

/// Remove the scratch folders of servers whose process is gone (killed, or crashed).
pub(super) fn sweep_dead() {
    let own = std::process::id();
    for (pid, dir) in folders() {
        if pid != own && aerostat::output::process_is_gone(pid) {
            std::fs::remove_dir_all(dir).ok();
        }
    }
}

/// Remove this server's scratch folders (it is stopping).
pub(super) fn sweep_own() {
    let own = std::process::id();
    for (pid, dir) in folders() {
        if pid == own {
            std::fs::remove_dir_all(dir).ok();
        }
    }
}

/// A request's private folder (0700, a random name, created exclusively, and only once a file
/// is needed) and its files, removed with it.
pub(super) struct Scratch {
    dir: std::cell::OnceCell<tempfile::TempDir>,
}

impl Scratch {
    pub(super) fn new() -> Self {
        Self {
            dir: std::cell::OnceCell::new(),
        }
    }

    pub(super) fn dir(&self) -> Result<&Path> {
        if let Some(d) = self.dir.get() {
            return Ok(d.path());
        }
        let mut builder = tempfile::Builder::new();
        let prefix = format!("{PREFIX}{}-", std::process::id());
        builder.prefix(&prefix);
        #[cfg(unix)]
        builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o700));
        let created = builder
            .tempdir()
            .context("cannot create the request's scratch folder")?;
        Ok(self.dir.get_or_init(|| created).path())
    }

    pub(super) fn path(&self, name: &str) -> Result<PathBuf> {
        Ok(self.dir()?.join(name))
    }

    /// Write `bytes` to a new file `name` (0600, created exclusively).
    pub(super) fn write(&self, name: &str, bytes: &[u8]) -> Result<PathBuf> {
        use std::io::Write;
        let path = self.path(name)?;
        let mut options = std::fs::OpenOptions::new();
        options.write(true).create_new(true);
        #[cfg(unix)]
        std::os::unix::fs::OpenOptionsExt::mode(&mut options, 0o600);
        let mut f = options
            .open(&path)
            .context("cannot store the request body")?;
        f.write_all(bytes)
            .context("cannot store the request body")?;
        Ok(path)
    }

    /// `message` with the scratch files' names replaced by what they hold.
    pub(super) fn hide(&self, message: &str) -> String {
        let Some(dir) = self.dir.get().map(|d| d.path()) else {
            return message.to_owned();
        };
        // a message that names the table as "body table FILE" names it once
        let body = dir.join(BODY_FILE).display().to_string();
        let mut m = message.replace(
            &format!("body table {body}"),
            "the body table (the body_table parameter)",
        );
        for (name, what) in [
            (TARGETS_FILE, "the request body (target list)"),
            (WIND_FILE, "the request body (wind profile)"),
            (PROFILES_FILE, "the request body (profiles)"),
            (PROFILES_PARQUET, "the request body (profiles)"),
            (BODY_FILE, "the body_table parameter"),
            (STATIONS_FILE, "the stations part"),
        ] {
            m = m.replace(&dir.join(name).display().to_string(), what);
        }
        m.replace(&dir.display().to_string(), "(the request's folder)")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_request_s_files_are_private_exclusive_and_go_with_it() {
        use std::os::unix::fs::PermissionsExt;
        let scratch = Scratch::new();
        assert!(
            scratch.dir.get().is_none(),
            "no folder before a file is needed"
        );
        let p = scratch.write(TARGETS_FILE, b"id\n").unwrap();
        let dir = scratch.dir().unwrap().to_path_buf();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&dir), 0o700);
        assert_eq!(mode(&p), 0o600);
        // never written through an existing name
        assert!(scratch.write(TARGETS_FILE, b"again").is_err());
        assert_eq!(std::fs::read(&p).unwrap(), b"id\n");
        // a link planted under a name the request will write: the write fails, the file the
        // link points to (outside the folder) stays as it was
        let outside = tempfile::tempdir().unwrap();
        let victim = outside.path().join("victim.txt");
        std::fs::write(&victim, b"keep me").unwrap();
        std::os::unix::fs::symlink(&victim, dir.join(WIND_FILE)).unwrap();
        assert!(scratch.write(WIND_FILE, b"overwritten").is_err());
        assert_eq!(std::fs::read(&victim).unwrap(), b"keep me");
        // and a dangling link does not create its target either
        let absent = outside.path().join("created.txt");
        std::os::unix::fs::symlink(&absent, dir.join(BODY_FILE)).unwrap();
        assert!(scratch.write(BODY_FILE, b"x").is_err());
        assert!(!absent.exists());
        let message = format!("cannot read {}: row 2", p.display());
        assert_eq!(
            scratch.hide(&message),
            "cannot read the request body (target list): row 2"
        );
        drop(scratch);
        assert!(!dir.exists());
    }
}
