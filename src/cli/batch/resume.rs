//! A CSV batch output that survives interruption: rows go to `NAME.partial`, flushed a chunk at
//! a time, renamed to `NAME` when the last row is written. A run killed part-way leaves the
//! partial file (never a partial `NAME`); `--resume` keeps its complete rows — after checking
//! that they were made from the same inputs and are the first rows of the same target list —
//! and answers only the rest. Without `--resume` a partial file is removed and the batch starts
//! over. The options the rows depend on are recorded beside it (`.NAME.partial.key`).

use anyhow::{bail, Context, Result};
use std::fs::File;
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};

use aerostat::config::Config;
use aerostat::query::batch::TargetStream;
use aerostat::query::{Limits, Metric};

use crate::cli::lock::FileLock;

/// The partial output of a batch being written, and the lock on its final name.
pub struct Partial {
    out: PathBuf,
    partial: PathBuf,
    key: PathBuf,
    file: File,
    _lock: FileLock,
}

/// `out`'s partial file: `NAME.partial` beside it.
pub fn partial_path(out: &Path) -> PathBuf {
    sibling(out, "", ".partial")
}

fn sibling(out: &Path, before: &str, after: &str) -> PathBuf {
    let name = out
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    out.with_file_name(format!("{before}{name}{after}"))
}

/// What a batch's rows depend on besides their own cells, one `name = value` line each: the
/// program's version, the database's files (size and modification time), the wind speed, the
/// design parameters (a hash), the default limits and the metric.
pub fn key(
    db: &Path,
    wind_speed_m_per_s: Option<f64>,
    config: &Config,
    defaults: Limits,
    metric: Metric,
) -> String {
    let files = aerostat::store::database_files(db).unwrap_or_default();
    let db_line = files
        .iter()
        .map(|f| {
            let m = std::fs::metadata(f).ok();
            let size = m.as_ref().map_or(0, std::fs::Metadata::len);
            let modified = m
                .and_then(|m| m.modified().ok())
                .and_then(|t| t.duration_since(std::time::UNIX_EPOCH).ok())
                .map_or(0, |d| d.as_nanos());
            format!("{} {size} B modified {modified} ns", f.display())
        })
        .collect::<Vec<_>>()
        .join(", ");
    // the parameters as `aerostat config` would give them (every value exact), hashed the
    // same way on every build
    let config_hash = aerostat::input::fnv1a64(serde_json::to_vec(config).unwrap_or_default());
    format!(
        "aerostat = {}\ndatabase = {db_line}\nwind_speed_m_per_s = {wind_speed_m_per_s:?}\n\
         config = {:016x}\nconstraints = {defaults:?}\nmetric = {metric:?}\n",
        env!("CARGO_PKG_VERSION"),
        config_hash
    )
}

impl Partial {
    /// Take `out`'s lock and open its partial file for rows: a fresh one with `header`, or,
    /// with `resume`, the earlier one truncated after its last complete row but one, `stream`
    /// advanced past the rows it holds. Returns the partial output and the number of rows
    /// it already holds.
    ///
    /// # Errors
    /// When another process is writing `out`, or the partial output cannot be resumed: made
    /// with other inputs (the key line that differs is named), another header, or rows that
    /// are not the first rows of the target list (the row is named).
    pub fn open(
        out: &Path,
        key: &str,
        header: &[String],
        resume: bool,
        stream: &mut TargetStream,
        status: &mut dyn FnMut(&str),
    ) -> Result<(Self, usize)> {
        let lock = FileLock::acquire_or_fail(out, "writing")?;
        let partial = partial_path(out);
        let key_path = sibling(&partial, ".", ".key");
        let exists = partial.is_file();
        if exists && resume {
            let Ok(earlier) = std::fs::read_to_string(&key_path) else {
                bail!(
                    "cannot resume {}: the record of its inputs, {}, is missing; run without \
                     --resume to start over",
                    partial.display(),
                    key_path.display()
                );
            };
            let (mut then, mut now) = (earlier.lines(), key.lines());
            let differs = loop {
                match (then.next(), now.next()) {
                    (None, None) => break None,
                    (a, b) if a != b => break Some((a.unwrap_or("–"), b.unwrap_or("–"))),
                    _ => {}
                }
            };
            if let Some((then, now)) = differs {
                bail!(
                    "cannot resume {}: it was made with other inputs ({then}; now {now}); run \
                     without --resume to start over",
                    partial.display()
                );
            }
            let (keep, end) = check_rows(&partial, header, stream, status)?;
            let mut file = std::fs::OpenOptions::new()
                .read(true)
                .write(true)
                .open(&partial)
                .with_context(|| format!("cannot open {}", partial.display()))?;
            file.set_len(end)
                .with_context(|| format!("cannot truncate {}", partial.display()))?;
            file.seek(std::io::SeekFrom::End(0))?;
            return Ok((Self::held(out, partial, key_path, file, lock), keep));
        }
        if exists {
            eprintln!(
                "aerostat: removing {}, the partial output of an interrupted batch (--resume \
                 continues one)",
                partial.display()
            );
        }
        std::fs::write(&key_path, key)
            .with_context(|| format!("cannot write {}", key_path.display()))?;
        let mut file = File::create(&partial)
            .with_context(|| format!("cannot create {}", partial.display()))?;
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(header)?;
        file.write_all(&w.into_inner().context("CSV header")?)
            .with_context(|| format!("cannot write {}", partial.display()))?;
        Ok((Self::held(out, partial, key_path, file, lock), 0))
    }

    fn held(out: &Path, partial: PathBuf, key: PathBuf, file: File, lock: FileLock) -> Self {
        Self {
            out: out.to_owned(),
            partial,
            key,
            file,
            _lock: lock,
        }
    }

    /// The partial file, for the rows (appended).
    pub fn file(&self) -> Result<File> {
        Ok(self.file.try_clone()?)
    }

    /// The partial file's name.
    pub fn path(&self) -> &Path {
        &self.partial
    }

    /// Every row is written: sync the partial file and rename it to the output's name.
    pub fn finish(self) -> Result<()> {
        self.file.sync_all().ok();
        std::fs::rename(&self.partial, &self.out).with_context(|| {
            format!(
                "cannot rename {} to {}",
                self.partial.display(),
                self.out.display()
            )
        })?;
        std::fs::remove_file(&self.key).ok();
        Ok(())
    }
}

/// The rows of the partial file at `path` to keep, and the byte offset where they end: its
/// complete rows but the last (a row cut by the kill may still parse), each checked against the
/// target list's row of the same number, which `stream` reads past; `status` is told each kept
/// row's status.
fn check_rows(
    path: &Path,
    header: &[String],
    stream: &mut TargetStream,
    status: &mut dyn FnMut(&str),
) -> Result<(usize, u64)> {
    let cannot = |why: String| {
        anyhow::anyhow!(
            "cannot resume {}: {why}; run without --resume to start over",
            path.display()
        )
    };
    let mut last = [0u8];
    let mut f = File::open(path).with_context(|| format!("cannot read {}", path.display()))?;
    let len = f.metadata()?.len();
    if len > 0 {
        f.seek(std::io::SeekFrom::End(-1))?;
        f.read_exact(&mut last)?;
    }
    let reader = || {
        csv::ReaderBuilder::new()
            .flexible(true)
            .from_path(path)
            .with_context(|| format!("cannot read {}", path.display()))
    };
    // first pass: the complete rows (all fields, ended by a newline)
    let mut r = reader()?;
    let found: Vec<String> = r
        .headers()
        .map_err(|e| cannot(format!("no header ({e})")))?
        .iter()
        .map(str::to_owned)
        .collect();
    if found != header {
        return Err(cannot(format!(
            "its header is {}, this batch's {}",
            found.join(","),
            header.join(",")
        )));
    }
    let mut record = csv::StringRecord::new();
    let mut complete = 0usize;
    while let Ok(true) = r.read_record(&mut record) {
        let end = r.position().byte();
        if record.len() != header.len() || (end == len && last[0] != b'\n') {
            break;
        }
        complete += 1;
    }
    let keep = complete.saturating_sub(1);
    // second pass: the kept rows against the target list's, chunk by chunk
    let mut r = reader()?;
    r.headers()?;
    let mut end = r.position().byte();
    let mut row = 0usize;
    while row < keep {
        let Some(chunk) = stream.next_chunk((keep - row).min(super::CHUNK_ROWS)) else {
            return Err(cannot(format!("it has {keep} rows, the target list {row}")));
        };
        for k in 0..chunk.len() {
            r.read_record(&mut record)?;
            let (id, cells) = chunk.echo(k);
            let written: Vec<Option<f64>> = (1..5)
                .map(|c| record.get(c).and_then(|t| t.parse().ok()))
                .collect();
            if record.get(0) != Some(id.as_str()) || written != cells {
                return Err(cannot(format!(
                    "its row {} (id \"{}\") is not row {} of the target list (id \"{id}\")",
                    row + k + 1,
                    record.get(0).unwrap_or(""),
                    row + k + 1
                )));
            }
            status(record.get(5).unwrap_or(""));
        }
        row += chunk.len();
        end = r.position().byte();
    }
    Ok((keep, end))
}
