//! Parquet files aerostat did not write (a long table of profiles, an upload to `aerostat
//! serve`, a `--merge` part, a database from elsewhere), opened defensively.
//!
//! The parquet crate trusts a file's footer: it builds the schema tree recursively whatever its
//! depth (a 4 KB footer nested 1,500 deep overflows an 8 MiB stack), asserts that offsets are
//! not negative (a panic), and allocates what page headers claim. So before the crate sees the
//! footer, [`open`] walks it here — the Thrift compact protocol, iteratively where the data
//! nests and to a bounded depth where the protocol does — and refuses:
//!
//! - a schema nested deeper than [`MAX_NESTING`] (a long table is flat: depth 1);
//! - an offset or size outside the file, or negative, in any column chunk;
//! - more rows than the file's bytes can honestly hold ([`max_rows`]: [`ROWS_PER_BYTE`] rows a
//!   byte, at least [`MIN_ROWS`]): a 114 kB file of 10⁷ rows is a bomb, not a table;
//! - a page that decodes to more than [`MAX_PAGE_BYTES`], or pages that decode to more than
//!   [`max_decoded_bytes`] in all (every page header of every column chunk is read here first).
//!
//! Only then is the footer handed to the crate (parsed once), and the reader built on it,
//! projected onto the columns asked for.

use std::fs::File;
use std::io::{Read, Seek, SeekFrom};
use std::path::Path;
use std::sync::Arc;

use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::arrow_reader::{
    ArrowReaderMetadata, ArrowReaderOptions, ParquetRecordBatchReader,
    ParquetRecordBatchReaderBuilder,
};
use parquet::arrow::ProjectionMask;
use parquet::file::metadata::{ParquetMetaData, ParquetMetaDataReader};

/// The deepest schema accepted: groups within groups below the root. A long table and an
/// aerostat database are flat (1); a list column as pyarrow writes it is 3; the parquet crate
/// recurses once per level, pyarrow refuses beyond 100.
pub const MAX_NESTING: usize = 8;
/// The largest footer read [bytes] (a footer of 10⁴ row groups of 10 columns is ~2 MB).
pub const MAX_FOOTER_BYTES: u64 = 16 << 20;
/// Rows a byte of file may hold at most (beyond [`MIN_ROWS`]): a measured level has at least
/// a height and a speed that vary — an ERA5-like table of 7,300 profiles × 37 levels written
/// by pandas takes 4.1 bytes a row in zstd with three columns, 5.9 with five — so only a
/// constructed file compresses a row below 1/16 of a byte.
pub const ROWS_PER_BYTE: u64 = 16;
/// Rows any file may hold whatever its size (small files of constant columns are honest).
pub const MIN_ROWS: u64 = 1 << 20;
/// The largest decoded page [bytes]: writers cut pages at ~1 MiB (pyarrow, polars, arrow-rs).
pub const MAX_PAGE_BYTES: u64 = 16 << 20;
/// Decoded bytes a byte of file may give in all (beyond [`MIN_DECODED_BYTES`]).
pub const DECODED_PER_BYTE: u64 = 64;
/// Decoded bytes any file may give whatever its size.
pub const MIN_DECODED_BYTES: u64 = 256 << 20;
/// How deep the walk follows structs the format does not define (the crate's own skip stops
/// at 64).
const MAX_THRIFT_DEPTH: usize = 16;
/// Page headers read at most in one column chunk before giving up on it.
const MAX_PAGES_PER_CHUNK: usize = 1 << 20;

/// The rows a file of `bytes` bytes may hold.
pub fn max_rows(bytes: u64) -> u64 {
    bytes.saturating_mul(ROWS_PER_BYTE).max(MIN_ROWS)
}

/// The decoded bytes a file of `bytes` bytes may give.
pub fn max_decoded_bytes(bytes: u64) -> u64 {
    bytes
        .saturating_mul(DECODED_PER_BYTE)
        .max(MIN_DECODED_BYTES)
}

/// A Parquet file whose footer passed the checks, parsed once.
#[derive(Debug)]
pub struct Checked {
    file: File,
    /// Its size [bytes].
    pub bytes: u64,
    /// Its rows (the footer's count, within [`max_rows`]).
    pub rows: u64,
    /// The footer as the parquet crate parsed it.
    pub metadata: Arc<ParquetMetaData>,
}

/// What the columns of a read are asked as.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Strings {
    /// As the file stores them.
    AsStored,
    /// Text columns as dictionaries (keys into the distinct values): a dictionary page's one
    /// long value referenced by every row stays one value, never a copy per row.
    Dictionary,
}

impl Checked {
    /// The value of the footer's key-value metadata `key`.
    pub fn key_value(&self, key: &str) -> Option<&str> {
        self.metadata
            .file_metadata()
            .key_value_metadata()?
            .iter()
            .find(|k| k.key == key)
            .and_then(|k| k.value.as_deref())
    }

    /// A reader of the columns named `columns` (those the file has; all when `None`), in
    /// batches of `batch_rows`.
    ///
    /// # Errors
    /// The crate's message when the schema cannot be read as Arrow.
    pub fn reader(
        self,
        columns: Option<&[&str]>,
        batch_rows: usize,
        strings: Strings,
    ) -> Result<Batches, String> {
        let options = ArrowReaderOptions::new();
        let plain = ArrowReaderMetadata::try_new(self.metadata.clone(), options.clone())
            .map_err(|e| e.to_string())?;
        let meta = match strings {
            Strings::AsStored => plain,
            Strings::Dictionary => {
                let fields: Vec<Field> = plain
                    .schema()
                    .fields()
                    .iter()
                    .map(|f| match f.data_type() {
                        DataType::Utf8 | DataType::LargeUtf8 | DataType::Utf8View => {
                            f.as_ref().clone().with_data_type(DataType::Dictionary(
                                Box::new(DataType::Int32),
                                Box::new(DataType::Utf8),
                            ))
                        }
                        _ => f.as_ref().clone(),
                    })
                    .collect();
                let schema = Arc::new(Schema::new_with_metadata(
                    fields,
                    plain.schema().metadata().clone(),
                ));
                ArrowReaderMetadata::try_new(self.metadata.clone(), options.with_schema(schema))
                    .map_err(|e| e.to_string())?
            }
        };
        let builder = ParquetRecordBatchReaderBuilder::new_with_metadata(self.file, meta);
        let builder = match columns {
            Some(names) => {
                let mask = ProjectionMask::columns(builder.parquet_schema(), names.iter().copied());
                builder.with_projection(mask)
            }
            None => builder,
        };
        let inner = builder
            .with_batch_size(batch_rows.max(1))
            .build()
            .map_err(|e| e.to_string())?;
        Ok(Batches {
            inner,
            failed: false,
        })
    }
}

/// The record batches of a [`Checked`] file. A decoder of the crate that panics on data the
/// checks cannot see (a mutated page of a rare encoding) ends the batches with an error, not
/// the process: the last line of defence, after the footer's and page headers' checks.
pub struct Batches {
    inner: ParquetRecordBatchReader,
    failed: bool,
}

impl Batches {
    /// The batches' schema.
    pub fn schema(&self) -> arrow_schema::SchemaRef {
        arrow_array::RecordBatchReader::schema(&self.inner)
    }
}

impl Iterator for Batches {
    type Item = Result<arrow_array::RecordBatch, String>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.failed {
            return None;
        }
        let inner = &mut self.inner;
        match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| inner.next())) {
            Ok(batch) => batch.map(|b| b.map_err(|e| e.to_string())),
            Err(panic) => {
                self.failed = true;
                let why = panic
                    .downcast_ref::<String>()
                    .map(String::as_str)
                    .or_else(|| panic.downcast_ref::<&str>().copied())
                    .unwrap_or("a panic");
                Some(Err(format!(
                    "its data is corrupt (the Parquet decoder failed: {why})"
                )))
            }
        }
    }
}

/// Open the Parquet file at `path` after checking its footer and page headers (module doc).
///
/// # Errors
/// A message (without the path: the caller names the file) for a file that cannot be read,
/// is not Parquet, or breaks a bound.
pub fn open(path: &Path) -> Result<Checked, String> {
    let (mut file, bytes) =
        super::text::open_regular(path).map_err(|e| format!("cannot read ({e})"))?;
    if bytes < 12 {
        return Err(format!("not a Parquet file or truncated ({bytes} bytes)"));
    }
    let mut read_at = |offset: u64, len: u64| -> Result<Vec<u8>, String> {
        let mut buf = vec![0; usize::try_from(len).map_err(|_| "too large".to_owned())?];
        file.seek(SeekFrom::Start(offset))
            .and_then(|_| file.read_exact(&mut buf))
            .map_err(|e| format!("cannot read ({e})"))?;
        Ok(buf)
    };
    let head = read_at(0, 4)?;
    let tail = read_at(bytes - 8, 8)?;
    if head != b"PAR1" || &tail[4..] != b"PAR1" {
        return Err("not a Parquet file or truncated (no PAR1 at its start and end)".into());
    }
    let footer_len = u64::from(u32::from_le_bytes([tail[0], tail[1], tail[2], tail[3]]));
    if footer_len > bytes - 12 || footer_len > MAX_FOOTER_BYTES {
        return Err(format!(
            "a corrupt footer: {footer_len} bytes claimed in a file of {bytes} (at most {} \
             and {MAX_FOOTER_BYTES})",
            bytes - 12
        ));
    }
    let footer_at = bytes - 8 - footer_len;
    let footer = read_at(footer_at, footer_len)?;
    let walked = walk_footer(&footer).map_err(|e| format!("a corrupt footer: {e}"))?;
    nesting(&walked.children)?;
    check_layout(&walked, footer_at, bytes)?;
    let mut decoded = 0u64;
    for chunk in walked.row_groups.iter().flat_map(|g| &g.columns) {
        decoded = decoded.saturating_add(chunk_pages(&mut read_at, chunk)?);
        if decoded > max_decoded_bytes(bytes) {
            return Err(format!(
                "its pages decode to over {} bytes, more than a file of {bytes} bytes may \
                 ({DECODED_PER_BYTE} a byte, at least {MIN_DECODED_BYTES})",
                max_decoded_bytes(bytes)
            ));
        }
    }
    let metadata = ParquetMetaDataReader::decode_metadata(&footer)
        .map_err(|e| format!("a corrupt footer ({e})"))?;
    file.seek(SeekFrom::Start(0))
        .map_err(|e| format!("cannot read ({e})"))?;
    Ok(Checked {
        file,
        bytes,
        rows: walked.rows,
        metadata: Arc::new(metadata),
    })
}

/// What the walk keeps of a footer.
#[derive(Debug, Default)]
struct Footer {
    /// Each schema element's `num_children` (0 for a leaf), in the footer's depth-first order.
    children: Vec<i64>,
    rows: u64,
    row_groups: Vec<RowGroup>,
}

#[derive(Debug, Default)]
struct RowGroup {
    rows: i64,
    columns: Vec<Chunk>,
}

/// A column chunk's byte range as the crate computes it (the dictionary page's offset if any,
/// else the first data page's; the compressed size).
#[derive(Debug, Default, Clone, Copy)]
struct Chunk {
    start: u64,
    len: u64,
    values: i64,
    codec: i64,
}

/// The codecs this build decodes, by their number in the format: uncompressed, snappy, gzip,
/// lz4 (the deprecated framing and LZ4_RAW), zstd. Brotli and LZO are not built in (brotli's
/// decoder alone would add more compile time than the other four together; no writer
/// aerostat's users name defaults to either).
const CODECS: [i64; 6] = [0, 1, 2, 5, 6, 7];

/// The schema's depth below the root and its consistency, without recursion: `children` is
/// the depth-first list of each element's child count.
fn nesting(children: &[i64]) -> Result<usize, String> {
    let Some((&root, rest)) = children.split_first() else {
        return Err("no schema".into());
    };
    // the children still to come at each open level; an element's level is how many are
    // open above it (the root's children are at level 1)
    let mut open: Vec<i64> = vec![root];
    let mut deepest = 0;
    for &n in rest {
        let Some(top) = open.last_mut() else {
            return Err("schema elements beyond the root's children".into());
        };
        *top -= 1;
        deepest = deepest.max(open.len());
        if deepest > MAX_NESTING {
            return Err(format!(
                "its schema is nested deeper than {MAX_NESTING} levels (a long table is flat)"
            ));
        }
        if n > 0 {
            open.push(n);
        }
        while open.last() == Some(&0) {
            open.pop();
        }
    }
    if !open.is_empty() {
        return Err("the schema's elements end before its groups' children".into());
    }
    Ok(deepest)
}

fn check_layout(f: &Footer, footer_at: u64, bytes: u64) -> Result<(), String> {
    let allowed = max_rows(bytes);
    if f.rows > allowed {
        return Err(format!(
            "{} rows in a file of {bytes} bytes: over the {allowed} such a file may hold \
             ({ROWS_PER_BYTE} a byte, at least {MIN_ROWS}); a table of real levels is never \
             compressed this far",
            f.rows
        ));
    }
    let mut sum = 0i64;
    for (k, g) in f.row_groups.iter().enumerate() {
        if g.rows < 0 {
            return Err(format!("row group {k} has {} rows", g.rows));
        }
        sum = sum.saturating_add(g.rows);
        for c in &g.columns {
            if c.start < 4 || c.start.saturating_add(c.len) > footer_at {
                return Err(format!(
                    "row group {k}: a column chunk at bytes {}..{} lies outside the data \
                     (4..{footer_at})",
                    c.start,
                    c.start.saturating_add(c.len)
                ));
            }
            if !CODECS.contains(&c.codec) {
                let name = match c.codec {
                    3 => "lzo".to_owned(),
                    4 => "brotli".to_owned(),
                    other => format!("codec {other}"),
                };
                return Err(format!(
                    "a column compressed with {name}: aerostat reads Parquet uncompressed or \
                     compressed with snappy, gzip, lz4 or zstd (pandas: to_parquet(..., \
                     compression=\"zstd\"))"
                ));
            }
            if c.values < 0 || c.values as u64 > allowed {
                return Err(format!(
                    "row group {k}: a column chunk of {} values",
                    c.values
                ));
            }
        }
    }
    if sum as u64 != f.rows {
        return Err(format!(
            "its row groups hold {sum} rows, its footer says {}",
            f.rows
        ));
    }
    Ok(())
}

/// The decoded size of the pages of one column chunk: each page header read (a window from
/// the page's start, grown until the header fits) and every page's claimed sizes bounded.
fn chunk_pages(
    read_at: &mut impl FnMut(u64, u64) -> Result<Vec<u8>, String>,
    chunk: &Chunk,
) -> Result<u64, String> {
    let end = chunk.start + chunk.len;
    let (mut at, mut total, mut pages) = (chunk.start, 0u64, 0usize);
    while at < end {
        pages += 1;
        if pages > MAX_PAGES_PER_CHUNK {
            return Err(format!(
                "over {MAX_PAGES_PER_CHUNK} pages in a column chunk"
            ));
        }
        let mut window = (4 << 10).min(end - at);
        let (header, decoded, stored) = loop {
            let buf = read_at(at, window)?;
            match page_header(&buf) {
                Err(e) if e == ENDS_EARLY && window < end - at => {
                    window = (window * 8).min(end - at);
                }
                Err(e) => return Err(format!("a corrupt page header ({e})")),
                Ok(h) => break h,
            }
        };
        if decoded > MAX_PAGE_BYTES {
            return Err(format!(
                "a page that decodes to {decoded} bytes (at most {MAX_PAGE_BYTES})"
            ));
        }
        total += decoded;
        at = at
            .checked_add(header + stored)
            .filter(|&p| p <= end)
            .ok_or("a page that runs past its column chunk")?;
    }
    Ok(total)
}

/// A page header's length and the page's decoded and stored sizes.
fn page_header(buf: &[u8]) -> Result<(u64, u64, u64), String> {
    let mut t = Thrift { buf, pos: 0 };
    let (mut decoded, mut stored) = (None, None);
    t.read_struct(0, &mut |t, id, ty| {
        match (id, ty) {
            (2, I32) => decoded = Some(t.int()?),
            (3, I32) => stored = Some(t.int()?),
            _ => t.skip(ty, 1)?,
        }
        Ok(())
    })?;
    let (Some(u), Some(c)) = (decoded, stored) else {
        return Err("no page sizes".into());
    };
    if u < 0 || c < 0 {
        return Err(format!("sizes {c} (stored) and {u} (decoded)"));
    }
    Ok((t.pos as u64, u as u64, c as u64))
}

fn walk_footer(buf: &[u8]) -> Result<Footer, String> {
    let mut t = Thrift { buf, pos: 0 };
    let mut f = Footer::default();
    let mut rows = None;
    t.read_struct(0, &mut |t, id, ty| {
        match (id, ty) {
            (2, LIST) => {
                let (n, elem) = t.list_header()?;
                if elem != STRUCT {
                    return Err("schema elements that are not structs".into());
                }
                f.children.reserve(n);
                for _ in 0..n {
                    let mut children = 0;
                    t.read_struct(1, &mut |t, id, ty| {
                        match (id, ty) {
                            (5, I32) => children = t.int()?,
                            _ => t.skip(ty, 2)?,
                        }
                        Ok(())
                    })?;
                    if children < 0 {
                        return Err(format!("a schema element of {children} children"));
                    }
                    f.children.push(children);
                }
            }
            (3, I64) => {
                let n = t.int()?;
                rows = Some(u64::try_from(n).map_err(|_| format!("{n} rows"))?);
            }
            (4, LIST) => {
                let (n, elem) = t.list_header()?;
                if elem != STRUCT {
                    return Err("row groups that are not structs".into());
                }
                for _ in 0..n {
                    f.row_groups.push(row_group(t)?);
                }
            }
            _ => t.skip(ty, 1)?,
        }
        Ok(())
    })?;
    f.rows = rows.ok_or("no row count")?;
    Ok(f)
}

fn row_group(t: &mut Thrift<'_>) -> Result<RowGroup, String> {
    let mut g = RowGroup::default();
    t.read_struct(1, &mut |t, id, ty| {
        match (id, ty) {
            (1, LIST) => {
                let (n, elem) = t.list_header()?;
                if elem != STRUCT {
                    return Err("column chunks that are not structs".into());
                }
                for _ in 0..n {
                    g.columns.push(column_chunk(t)?);
                }
            }
            (3, I64) => g.rows = t.int()?,
            _ => t.skip(ty, 2)?,
        }
        Ok(())
    })?;
    Ok(g)
}

fn column_chunk(t: &mut Thrift<'_>) -> Result<Chunk, String> {
    let (mut data, mut dictionary, mut len, mut values, mut codec) = (None, None, None, 0, 0);
    let mut has_meta = false;
    t.read_struct(2, &mut |t, id, ty| {
        match (id, ty) {
            (3, STRUCT) => {
                has_meta = true;
                t.read_struct(3, &mut |t, id, ty| {
                    match (id, ty) {
                        (4, I32) => codec = t.int()?,
                        (5, I64) => values = t.int()?,
                        (7, I64) => len = Some(t.int()?),
                        (9, I64) => data = Some(t.int()?),
                        (11, I64) => dictionary = Some(t.int()?),
                        _ => t.skip(ty, 4)?,
                    }
                    Ok(())
                })?;
            }
            _ => t.skip(ty, 3)?,
        }
        Ok(())
    })?;
    if !has_meta {
        return Err("a column chunk without its metadata (in another file)".into());
    }
    let (Some(data), Some(len)) = (data, len) else {
        return Err("a column chunk without its offset or size".into());
    };
    let start = dictionary.unwrap_or(data);
    if start < 0 || len < 0 || data < 0 {
        return Err(format!(
            "a column chunk at offset {start} of size {len} (negative)"
        ));
    }
    Ok(Chunk {
        start: start as u64,
        len: len as u64,
        values,
        codec,
    })
}

/// What a read past the end of the bytes in hand says.
const ENDS_EARLY: &str = "it ends early";

// Thrift compact protocol types.
const BOOL_TRUE: u8 = 1;
const BOOL_FALSE: u8 = 2;
const BYTE: u8 = 3;
const I16: u8 = 4;
const I32: u8 = 5;
const I64: u8 = 6;
const DOUBLE: u8 = 7;
const BINARY: u8 = 8;
const LIST: u8 = 9;
const SET: u8 = 10;
const MAP: u8 = 11;
const STRUCT: u8 = 12;
const UUID: u8 = 13;

/// A reader of the Thrift compact protocol over a byte slice: every length checked against
/// what is left, every nesting counted.
struct Thrift<'a> {
    buf: &'a [u8],
    pos: usize,
}

type OnField<'t, 'a> = dyn FnMut(&mut Thrift<'a>, i16, u8) -> Result<(), String> + 't;

impl<'a> Thrift<'a> {
    fn byte(&mut self) -> Result<u8, String> {
        let b = *self.buf.get(self.pos).ok_or(ENDS_EARLY)?;
        self.pos += 1;
        Ok(b)
    }

    fn advance(&mut self, n: usize) -> Result<(), String> {
        self.pos = self
            .pos
            .checked_add(n)
            .filter(|&p| p <= self.buf.len())
            .ok_or(ENDS_EARLY)?;
        Ok(())
    }

    fn varint(&mut self) -> Result<u64, String> {
        let mut v = 0u64;
        for shift in (0..70).step_by(7) {
            let b = self.byte()?;
            v |= u64::from(b & 0x7f) << shift;
            if b & 0x80 == 0 {
                return Ok(v);
            }
        }
        Err("a varint of over 10 bytes".into())
    }

    /// A zigzag-coded integer (i16, i32 and i64 alike).
    fn int(&mut self) -> Result<i64, String> {
        let v = self.varint()?;
        Ok((v >> 1) as i64 ^ -((v & 1) as i64))
    }

    fn list_header(&mut self) -> Result<(usize, u8), String> {
        let b = self.byte()?;
        let n = if b >> 4 == 15 {
            self.varint()?
        } else {
            u64::from(b >> 4)
        };
        // every element takes at least a byte
        let left = (self.buf.len() - self.pos) as u64;
        if n > left {
            // (in a window of a page header: read more)
            return Err(ENDS_EARLY.into());
        }
        Ok((n as usize, b & 0x0f))
    }

    /// Read a struct's fields up to its stop byte, handing each (id, type) to `field`, which
    /// reads or skips its value.
    fn read_struct(&mut self, depth: usize, field: &mut OnField<'_, 'a>) -> Result<(), String> {
        if depth > MAX_THRIFT_DEPTH {
            return Err(format!("structs nested over {MAX_THRIFT_DEPTH} deep"));
        }
        let mut last: i16 = 0;
        loop {
            let b = self.byte()?;
            if b == 0 {
                return Ok(());
            }
            let ty = b & 0x0f;
            let delta = b >> 4;
            let id = if delta == 0 {
                i16::try_from(self.int()?).map_err(|_| "a field id out of range")?
            } else {
                last.checked_add(i16::from(delta))
                    .ok_or("a field id out of range")?
            };
            last = id;
            field(self, id, ty)?;
        }
    }

    /// Skip a value of type `ty` (for a boolean field, its value is its type).
    fn skip(&mut self, ty: u8, depth: usize) -> Result<(), String> {
        if depth > MAX_THRIFT_DEPTH {
            return Err(format!("values nested over {MAX_THRIFT_DEPTH} deep"));
        }
        match ty {
            BOOL_TRUE | BOOL_FALSE => Ok(()),
            BYTE => self.advance(1),
            I16 | I32 | I64 => self.varint().map(|_| ()),
            DOUBLE => self.advance(8),
            UUID => self.advance(16),
            BINARY => {
                let n = self.varint()?;
                self.advance(usize::try_from(n).map_err(|_| "a length out of range")?)
            }
            LIST | SET => {
                let (n, elem) = self.list_header()?;
                for _ in 0..n {
                    self.skip_element(elem, depth + 1)?;
                }
                Ok(())
            }
            MAP => {
                let n = self.varint()?;
                if n == 0 {
                    return Ok(());
                }
                if n > (self.buf.len() - self.pos) as u64 {
                    return Err(ENDS_EARLY.into());
                }
                let kv = self.byte()?;
                for _ in 0..n {
                    self.skip_element(kv >> 4, depth + 1)?;
                    self.skip_element(kv & 0x0f, depth + 1)?;
                }
                Ok(())
            }
            STRUCT => self.read_struct(depth + 1, &mut |t, _, ty| t.skip(ty, depth + 1)),
            other => Err(format!("an unknown value type {other}")),
        }
    }

    /// Skip one element of a list, set or map (a boolean element is a byte there).
    fn skip_element(&mut self, ty: u8, depth: usize) -> Result<(), String> {
        match ty {
            BOOL_TRUE | BOOL_FALSE => self.advance(1),
            other => self.skip(other, depth),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nesting_is_counted_without_recursion_and_inconsistent_schemas_are_refused() {
        // root → a (leaf), b (group of 2 leaves)
        assert_eq!(nesting(&[2, 0, 2, 0, 0]), Ok(2));
        assert_eq!(nesting(&[3, 0, 0, 0]), Ok(1));
        let deep: Vec<i64> = std::iter::repeat_n(1, 1_000_000).chain([0]).collect();
        assert!(nesting(&deep).unwrap_err().contains("nested deeper than 8"));
        // the root, MAX_NESTING − 1 groups, a leaf at level MAX_NESTING
        let ok: Vec<i64> = std::iter::repeat_n(1, MAX_NESTING).chain([0]).collect();
        assert_eq!(nesting(&ok), Ok(MAX_NESTING));
        assert!(nesting(&[1, 0, 0]).is_err(), "an element past the root's");
        assert!(nesting(&[2, 0]).is_err(), "a child missing");
        assert!(nesting(&[]).is_err());
    }

    #[test]
    fn the_bounds_grow_with_the_file_from_their_floors() {
        assert_eq!(max_rows(0), MIN_ROWS);
        assert_eq!(max_rows(1 << 30), 16 << 30);
        assert_eq!(max_decoded_bytes(1), MIN_DECODED_BYTES);
        assert_eq!(max_rows(u64::MAX), u64::MAX);
    }

    #[test]
    fn a_truncated_or_overlong_varint_and_a_list_longer_than_its_bytes_are_errors() {
        let mut t = Thrift {
            buf: &[0x80, 0x80],
            pos: 0,
        };
        assert!(t.varint().is_err());
        let mut t = Thrift {
            buf: &[0xff; 11],
            pos: 0,
        };
        assert!(t.varint().unwrap_err().contains("10 bytes"));
        // a list header claiming 2^20 structs in 3 bytes
        let mut t = Thrift {
            buf: &[0xfc, 0x80, 0x80, 0x40],
            pos: 0,
        };
        assert_eq!(t.list_header().unwrap_err(), ENDS_EARLY);
        // zigzag
        let mut t = Thrift {
            buf: &[0x03, 0x04],
            pos: 0,
        };
        assert_eq!((t.int(), t.int()), (Ok(-2), Ok(2)));
    }
}
