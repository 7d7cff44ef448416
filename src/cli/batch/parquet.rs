//! Batch results as Parquet: the columns of [`BatchColumn::ALL`] (numbers nullable where a
//! row has no answer), written a chunk at a time in row groups.

use std::io::Write;
use std::sync::Arc;

use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;

use aerostat::query::batch::{BatchCell, BatchColumn, BatchRow};
use aerostat::{Error, Result};

/// Batch results written to Parquet a chunk at a time ([`aerostat::query::batch::TargetStream`]):
/// row groups of at most [`BatchParquet::ROW_GROUP_ROWS`] rows, so memory stays bounded
/// however many rows are written.
pub struct BatchParquet<W: Write + Send> {
    writer: ArrowWriter<W>,
}

impl<W: Write + Send> BatchParquet<W> {
    /// Rows per row group.
    pub const ROW_GROUP_ROWS: usize = 65_536;

    /// A writer of batch results to `sink`.
    ///
    /// # Errors
    /// [`Error::Io`] when the header cannot be written.
    pub fn new(sink: W) -> Result<Self> {
        let props = parquet::file::properties::WriterProperties::builder()
            .set_max_row_group_row_count(Some(Self::ROW_GROUP_ROWS))
            .build();
        let writer = ArrowWriter::try_new(sink, batch_schema(), Some(props))
            .map_err(|e| Error::io_from(e.to_string(), e))?;
        Ok(Self { writer })
    }

    /// Append `batch` (from [`batch_record`]).
    ///
    /// # Errors
    /// [`Error::Io`] when it cannot be written.
    pub fn write(&mut self, batch: &RecordBatch) -> Result<()> {
        self.writer
            .write(batch)
            .map_err(|e| Error::io_from(e.to_string(), e))?;
        Ok(())
    }

    /// Write the footer.
    ///
    /// # Errors
    /// [`Error::Io`] when it cannot be written.
    pub fn finish(self) -> Result<()> {
        self.writer
            .close()
            .map_err(|e| Error::io_from(e.to_string(), e))?;
        Ok(())
    }
}

/// The Arrow schema of batch results ([`BatchColumn::ALL`]).
pub fn batch_schema() -> Arc<Schema> {
    let fields = BatchColumn::ALL.iter().map(|&c| {
        let (data_type, nullable) = match (c, c.cell(&BatchRow::empty())) {
            (_, BatchCell::Text(_)) => (DataType::Utf8, false),
            (BatchColumn::NSolutions, _) => (DataType::UInt64, false),
            (_, BatchCell::Count(_)) => (DataType::UInt64, true),
            (_, BatchCell::Number(_)) => (DataType::Float64, true),
        };
        Field::new(c.name(), data_type, nullable)
    });
    Arc::new(Schema::new(fields.collect::<Vec<_>>()))
}

/// `rows` as one Arrow record batch of [`batch_schema`].
///
/// # Errors
/// [`Error::Io`] if the arrays do not fit the schema (a bug).
pub fn batch_record(rows: &[BatchRow]) -> Result<RecordBatch> {
    use arrow_array::UInt64Array;
    let arrays: Vec<ArrayRef> = BatchColumn::ALL
        .iter()
        .map(|&c| -> ArrayRef {
            match c.cell(&BatchRow::empty()) {
                BatchCell::Text(_) => Arc::new(
                    rows.iter()
                        .map(|r| match c.cell(r) {
                            BatchCell::Text(s) => Some(s),
                            _ => None,
                        })
                        .collect::<StringArray>(),
                ),
                BatchCell::Number(_) => Arc::new(
                    rows.iter()
                        .map(|r| match c.cell(r) {
                            BatchCell::Number(v) => v,
                            _ => None,
                        })
                        .collect::<Float64Array>(),
                ),
                BatchCell::Count(_) => Arc::new(
                    rows.iter()
                        .map(|r| match c.cell(r) {
                            BatchCell::Count(v) => v,
                            _ => None,
                        })
                        .collect::<UInt64Array>(),
                ),
            }
        })
        .collect();
    RecordBatch::try_new(batch_schema(), arrays).map_err(|e| Error::io_from(e.to_string(), e))
}
