//! Writing results: CSV through the library's atomic write (temporary file renamed into place),
//! so an interrupted or failed run never leaves a half-written output behind.

use anyhow::Result;
use serde::Serialize;
use std::path::Path;

/// Write `rows` as CSV (header from the field names) to `path`, atomically, with the columns
/// that record what the rows were computed with appended, the same on every row: `model` (the
/// profile and the switches that differ from it) when the switches are not one profile's, and
/// `wind_profile` (the profile's label) when the wind is a measured profile. A bare profile on
/// the power law adds nothing.
pub fn write_csv<T: Serialize>(path: &Path, rows: &[T], config: &aerostat::Config) -> Result<()> {
    let options = config.model.resolve();
    let labels: Vec<(&str, String)> = (!options.is_bare_profile())
        .then(|| ("model", options.label()))
        .into_iter()
        .chain(config.wind.record().map(|r| ("wind_profile", r.label())))
        .collect();
    aerostat::output::write_atomically(path, |file| {
        let mut w = csv::Writer::from_writer(file);
        if labels.is_empty() {
            for r in rows {
                w.serialize(r).map_err(|e| e.to_string())?;
            }
            return w.flush().map_err(|e| e.to_string());
        }
        // serialise as usual, then append the columns to every record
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
            for (name, label) in &labels {
                record.push_field(if k == 0 { name } else { label });
            }
            w.write_record(&record).map_err(|e| e.to_string())?;
        }
        w.flush().map_err(|e| e.to_string())
    })?;
    Ok(())
}
