//! Writing results: CSV through the library's atomic write (temporary file renamed into place),
//! so an interrupted or failed run never leaves a half-written output behind.

use anyhow::Result;
use serde::Serialize;
use std::path::Path;

/// Write `rows` as CSV (header from the field names) to `path`, atomically.
pub fn write_csv<T: Serialize>(path: &Path, rows: &[T]) -> Result<()> {
    aerostat::output::write_atomically(path, |file| {
        let mut w = csv::Writer::from_writer(file);
        for r in rows {
            w.serialize(r).map_err(|e| e.to_string())?;
        }
        w.flush().map_err(|e| e.to_string())
    })?;
    Ok(())
}
