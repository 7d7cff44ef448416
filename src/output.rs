//! Writing outputs so that nothing half-written is ever left under the final name: every file
//! aerostat writes (databases, batch results, CSV tables, figures) goes to a temporary sibling
//! that is renamed into place, and is removed on failure. Also the Parquet form of batch
//! results.

use std::fs::File;
use std::io::Write;
use std::path::Path;
use std::sync::Arc;

use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;

use crate::error::{Error, Result};
use crate::query::batch::BatchRow;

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
        return write(path).map_err(|e| Error::Io(format!("{}: {e}", path.display())));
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
        .map_err(|e| Error::Io(format!("{}: {e}", path.display())));
    if result.is_err() {
        std::fs::remove_file(&tmp).ok();
    }
    result
}

/// Remove the temporary siblings `.NAME.tmp-PID…` of `path` left by writers that were killed
/// (their process is gone; Linux's /proc tells), so that an interrupted run leaves nothing
/// behind after the next one. A live writer's temporary file is left alone.
fn remove_stale_temporaries(path: &Path, name: &str) {
    let proc = Path::new("/proc");
    if !proc.is_dir() {
        return;
    }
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
        if !pid.is_empty() && !proc.join(&pid).exists() {
            std::fs::remove_file(e.path()).ok();
        }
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

/// Write batch results to `path` as Parquet, atomically: one row per target row, the columns
/// of [`BatchRow`] in order (numbers nullable where a row has no answer).
///
/// # Errors
/// [`Error::Io`] when the file cannot be written.
pub fn write_batch_parquet(path: &Path, rows: &[BatchRow]) -> Result<()> {
    use arrow_array::UInt64Array;
    let f = |name: &str, get: fn(&BatchRow) -> Option<f64>| -> (Field, ArrayRef) {
        (
            Field::new(name, DataType::Float64, true),
            Arc::new(rows.iter().map(get).collect::<Float64Array>()),
        )
    };
    let s = |name: &str, get: fn(&BatchRow) -> &str| -> (Field, ArrayRef) {
        (
            Field::new(name, DataType::Utf8, false),
            Arc::new(rows.iter().map(|r| Some(get(r))).collect::<StringArray>()),
        )
    };
    let columns: Vec<(Field, ArrayRef)> = vec![
        s("id", |r| &r.id),
        f("target_drift_m", |r| r.target_drift_m),
        f("target_altitude_m", |r| r.target_altitude_m),
        f("target_diameter_m", |r| r.target_diameter_m),
        f("target_tether_length_m", |r| r.target_tether_length_m),
        s("status", |r| &r.status),
        f("diameter_m", |r| r.diameter_m),
        f("tether_length_m", |r| r.tether_length_m),
        f("drift_m", |r| r.drift_m),
        f("altitude_m", |r| r.altitude_m),
        f("distance_m", |r| r.distance_m),
        f("tension_top_n", |r| r.tension_top_n),
        f("stress_max_pa", |r| r.stress_max_pa),
        f("safety_factor", |r| r.safety_factor),
        (
            Field::new("refine_iterations", DataType::UInt64, true),
            Arc::new(
                rows.iter()
                    .map(|r| r.refine_iterations)
                    .collect::<UInt64Array>(),
            ),
        ),
        (
            Field::new("n_solutions", DataType::UInt64, false),
            Arc::new(
                rows.iter()
                    .map(|r| Some(r.n_solutions as u64))
                    .collect::<UInt64Array>(),
            ),
        ),
        s("error", |r| &r.error),
    ];
    let (fields, arrays): (Vec<Field>, Vec<ArrayRef>) = columns.into_iter().unzip();
    let schema = Arc::new(Schema::new(fields));
    let batch =
        RecordBatch::try_new(schema.clone(), arrays).map_err(|e| Error::Io(e.to_string()))?;
    write_atomically(path, |file| {
        let mut w = ArrowWriter::try_new(file, schema, None).map_err(|e| e.to_string())?;
        w.write(&batch).map_err(|e| e.to_string())?;
        w.close().map_err(|e| e.to_string())?;
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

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
