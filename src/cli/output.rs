//! Writing results: CSV through the library's atomic write (temporary file renamed into place),
//! so an interrupted or failed run never leaves a half-written output behind.

use anyhow::Result;
use serde::Serialize;
use std::path::Path;

/// Write `rows` as CSV (header from the field names) to `path`, atomically, with a last
/// column `wind_profile` (the profile's label, the same on every row) when `wind` is a
/// measured profile, so that the file records it; a power-law wind adds nothing.
pub fn write_csv<T: Serialize>(
    path: &Path,
    rows: &[T],
    wind: &aerostat::config::Wind,
) -> Result<()> {
    let label = wind.record().map(|r| r.label());
    aerostat::output::write_atomically(path, |file| {
        let mut w = csv::Writer::from_writer(file);
        let Some(label) = &label else {
            for r in rows {
                w.serialize(r).map_err(|e| e.to_string())?;
            }
            return w.flush().map_err(|e| e.to_string());
        };
        // serialise as usual, then append the column to every record
        let mut plain = csv::Writer::from_writer(Vec::new());
        for r in rows {
            plain.serialize(r).map_err(|e| e.to_string())?;
        }
        let bytes = plain.into_inner().map_err(|e| e.to_string())?;
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .from_reader(bytes.as_slice());
        for (k, record) in reader.records().enumerate() {
            let mut record = record.map_err(|e| e.to_string())?;
            record.push_field(if k == 0 { "wind_profile" } else { label });
            w.write_record(&record).map_err(|e| e.to_string())?;
        }
        w.flush().map_err(|e| e.to_string())
    })?;
    Ok(())
}
