//! Where a batch's rows go, a chunk at a time and in input order: CSV (with the measured wind
//! profile's label as a last column), a JSON array, or Parquet row groups. Each keeps only the
//! chunk in hand, so a batch's memory does not grow with its length.

use anyhow::{Context, Result};
use std::io::Write;

use aerostat::query::batch::{BatchColumn, BatchRow};

use super::parquet::{batch_record, BatchParquet};

/// A writer of batch rows.
pub trait Sink {
    /// Write `rows`, the next rows in input order.
    fn rows(&mut self, rows: &[BatchRow]) -> Result<()>;
    /// Push what is written to the operating system (a resumable output's chunk boundary).
    fn flush(&mut self) -> Result<()>;
    /// Close the output (JSON's `]`, Parquet's footer).
    fn finish(self: Box<Self>) -> Result<()>;
}

/// The CSV header of a batch: [`BatchColumn::ALL`], and `wind_profile` when the wind is a measured
/// profile (its label on every row).
pub fn csv_header(label: Option<&str>) -> Vec<String> {
    BatchColumn::ALL
        .iter()
        .map(|c| c.name().to_owned())
        .chain(label.map(|_| "wind_profile".to_owned()))
        .collect()
}

/// CSV rows.
pub struct Csv<W: Write> {
    writer: csv::Writer<W>,
    label: Option<String>,
}

impl<W: Write> Csv<W> {
    /// A CSV sink on `out`; the header is written unless the output continues an earlier one.
    pub fn new(out: W, label: Option<String>, header: bool) -> Result<Self> {
        let mut writer = csv::WriterBuilder::new()
            .has_headers(false)
            .from_writer(out);
        if header {
            writer.write_record(csv_header(label.as_deref()))?;
        }
        Ok(Self { writer, label })
    }
}

impl<W: Write> Sink for Csv<W> {
    fn rows(&mut self, rows: &[BatchRow]) -> Result<()> {
        let Some(label) = &self.label else {
            for r in rows {
                self.writer.serialize(r)?;
            }
            return Ok(());
        };
        // serialise the chunk as usual, then append the label to every record
        let mut plain = csv::WriterBuilder::new()
            .has_headers(false)
            .from_writer(Vec::new());
        for r in rows {
            plain.serialize(r)?;
        }
        let bytes = plain.into_inner().context("CSV buffer")?;
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .from_reader(bytes.as_slice());
        for record in reader.records() {
            let mut record = record?;
            record.push_field(label);
            self.writer.write_record(&record)?;
        }
        Ok(())
    }

    fn flush(&mut self) -> Result<()> {
        self.writer.flush()?;
        Ok(())
    }

    fn finish(mut self: Box<Self>) -> Result<()> {
        self.writer.flush()?;
        Ok(())
    }
}

/// One JSON array of row objects, written element by element.
pub struct Json<W: Write> {
    out: W,
    written: usize,
    newline: bool,
}

impl<W: Write> Json<W> {
    /// A JSON sink on `out`; `newline` ends the array with one (for a terminal).
    pub fn new(mut out: W, newline: bool) -> Result<Self> {
        out.write_all(b"[")?;
        Ok(Self {
            out,
            written: 0,
            newline,
        })
    }
}

impl<W: Write> Sink for Json<W> {
    fn rows(&mut self, rows: &[BatchRow]) -> Result<()> {
        for r in rows {
            if self.written > 0 {
                self.out.write_all(b",")?;
            }
            serde_json::to_writer(&mut self.out, r)?;
            self.written += 1;
        }
        Ok(())
    }

    fn flush(&mut self) -> Result<()> {
        self.out.flush()?;
        Ok(())
    }

    fn finish(mut self: Box<Self>) -> Result<()> {
        self.out
            .write_all(if self.newline { b"]\n" } else { b"]" })?;
        self.out.flush()?;
        Ok(())
    }
}

/// Parquet row groups.
pub struct Parquet<W: Write + Send> {
    writer: BatchParquet<W>,
}

impl<W: Write + Send> Parquet<W> {
    /// A Parquet sink on `out`.
    pub fn new(out: W) -> Result<Self> {
        Ok(Self {
            writer: BatchParquet::new(out)?,
        })
    }
}

impl<W: Write + Send> Sink for Parquet<W> {
    fn rows(&mut self, rows: &[BatchRow]) -> Result<()> {
        self.writer.write(&batch_record(rows)?)?;
        Ok(())
    }

    fn flush(&mut self) -> Result<()> {
        Ok(())
    }

    fn finish(self: Box<Self>) -> Result<()> {
        self.writer.finish()?;
        Ok(())
    }
}
