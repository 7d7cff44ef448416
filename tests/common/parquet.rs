//! Hostile and foreign Parquet files, made here: a footer nested deep (Thrift compact protocol
//! by hand: no writer makes one), a footer whose column chunk has a negative size, a "bomb" of
//! many rows in few bytes, and honest long tables under each codec.

use std::sync::Arc;

use arrow_array::types::Int32Type;
use arrow_array::{ArrayRef, DictionaryArray, Float64Array, RecordBatch, StringArray};
use parquet::arrow::ArrowWriter;
use parquet::basic::Compression;
use parquet::file::properties::WriterProperties;

/// A Thrift compact-protocol writer of what a footer needs.
#[derive(Default)]
struct Thrift {
    out: Vec<u8>,
    last: Vec<i16>,
}

impl Thrift {
    fn varint(&mut self, mut v: u64) {
        loop {
            let b = (v & 0x7f) as u8;
            v >>= 7;
            if v == 0 {
                self.out.push(b);
                return;
            }
            self.out.push(b | 0x80);
        }
    }
    fn zigzag(&mut self, v: i64) {
        self.varint(((v << 1) ^ (v >> 63)) as u64);
    }
    fn field(&mut self, id: i16, ty: u8) {
        let last = self.last.last_mut().unwrap();
        let delta = id - *last;
        *last = id;
        if (1..=15).contains(&delta) {
            self.out.push(((delta as u8) << 4) | ty);
        } else {
            self.out.push(ty);
            self.zigzag(i64::from(id));
        }
    }
    fn int(&mut self, id: i16, ty: u8, v: i64) {
        self.field(id, ty);
        self.zigzag(v);
    }
    fn i32(&mut self, id: i16, v: i64) {
        self.int(id, 5, v);
    }
    fn i64(&mut self, id: i16, v: i64) {
        self.int(id, 6, v);
    }
    fn binary(&mut self, id: i16, b: &[u8]) {
        self.field(id, 8);
        self.varint(b.len() as u64);
        self.out.extend_from_slice(b);
    }
    fn list(&mut self, id: i16, elem: u8, n: usize) {
        self.field(id, 9);
        if n < 15 {
            self.out.push(((n as u8) << 4) | elem);
        } else {
            self.out.push(0xf0 | elem);
            self.varint(n as u64);
        }
    }
    /// A struct as a list element (its fields follow, then [`Thrift::end`]).
    fn element(&mut self) {
        self.last.push(0);
    }
    /// A struct as field `id`.
    fn begin(&mut self, id: i16) {
        self.field(id, 12);
        self.last.push(0);
    }
    fn end(&mut self) {
        self.out.push(0);
        self.last.pop();
    }
}

/// A file of `footer` between the magic bytes, with `data` before it.
fn framed(data: &[u8], footer: &[u8]) -> Vec<u8> {
    let mut f = b"PAR1".to_vec();
    f.extend_from_slice(data);
    f.extend_from_slice(footer);
    f.extend_from_slice(&(footer.len() as u32).to_le_bytes());
    f.extend_from_slice(b"PAR1");
    f
}

/// A file of no rows whose schema is `depth` groups deep above one leaf (4 KB at depth 500).
pub fn deep(depth: usize) -> Vec<u8> {
    let mut t = Thrift {
        last: vec![0],
        ..Default::default()
    };
    t.i32(1, 1);
    t.list(2, 12, depth + 1);
    for k in 0..=depth {
        t.element();
        if k == depth {
            t.i32(1, 1); // INT32
            t.i32(3, 1); // OPTIONAL
            t.binary(4, b"a");
        } else {
            if k > 0 {
                t.i32(3, 1);
            }
            t.binary(4, if k == 0 { b"schema" } else { b"g" });
            t.i32(5, 1);
        }
        t.end();
    }
    t.i64(3, 0);
    t.list(4, 12, 0);
    t.out.push(0);
    framed(&[], &t.out)
}

/// A flat file of one DOUBLE column `height_m` whose one column chunk claims `offset` and
/// `size` (a negative one: the parquet crate asserts and panics).
pub fn chunk_at(offset: i64, size: i64) -> Vec<u8> {
    let mut t = Thrift {
        last: vec![0],
        ..Default::default()
    };
    t.i32(1, 1);
    t.list(2, 12, 2);
    t.element();
    t.binary(4, b"schema");
    t.i32(5, 1);
    t.end();
    t.element();
    t.i32(1, 5); // DOUBLE
    t.i32(3, 0); // REQUIRED
    t.binary(4, b"height_m");
    t.end();
    t.i64(3, 1);
    t.list(4, 12, 1);
    t.element(); // RowGroup
    t.list(1, 12, 1);
    t.element(); // ColumnChunk
    t.i64(2, offset);
    t.begin(3); // ColumnMetaData
    t.i32(1, 5);
    t.list(2, 5, 1);
    t.zigzag(0);
    t.list(3, 8, 1);
    t.varint(8);
    t.out.extend_from_slice(b"height_m");
    t.i32(4, 0);
    t.i64(5, 1);
    t.i64(6, size);
    t.i64(7, size);
    t.i64(9, offset);
    t.end();
    t.end();
    t.i64(2, 8); // total_byte_size
    t.i64(3, 1); // num_rows
    t.end();
    t.out.push(0);
    framed(&[0u8; 16], &t.out)
}

/// A long table of `profiles` profiles of `levels` levels each (heights 0, 100, …; speeds
/// 3 + level/10), compressed with `codec`.
pub fn long_table(profiles: usize, levels: usize, codec: Compression) -> Vec<u8> {
    let n = profiles * levels;
    let ids: Vec<String> = (0..n).map(|k| format!("p{}", k / levels)).collect();
    let heights: Vec<f64> = (0..n).map(|k| 100.0 * (k % levels) as f64).collect();
    let speeds: Vec<f64> = (0..n).map(|k| 3.0 + (k % levels) as f64 / 10.0).collect();
    let columns: Vec<(&str, ArrayRef)> = vec![
        ("profile_id", Arc::new(StringArray::from(ids))),
        ("height_m", Arc::new(Float64Array::from(heights))),
        ("speed_m_per_s", Arc::new(Float64Array::from(speeds))),
    ];
    written(columns, codec)
}

/// A long table CSV (`profile_id,time,height_m,speed_m_per_s,direction_deg`, as
/// tests/fixtures/climate/long.csv) as Parquet, the same columns and values (zstd).
pub fn long_table_of_csv(csv_text: &str) -> Vec<u8> {
    let mut r = csv::Reader::from_reader(csv_text.as_bytes());
    let (mut ids, mut times, mut h, mut v, mut d) = (vec![], vec![], vec![], vec![], vec![]);
    for rec in r.records() {
        let rec = rec.expect("a row");
        let num = |k: usize| rec[k].parse::<f64>().expect("a number");
        ids.push(rec[0].to_owned());
        times.push(rec[1].to_owned());
        h.push(num(2));
        v.push(num(3));
        d.push(num(4));
    }
    let columns: Vec<(&str, ArrayRef)> = vec![
        ("profile_id", Arc::new(StringArray::from(ids))),
        ("time", Arc::new(StringArray::from(times))),
        ("height_m", Arc::new(Float64Array::from(h))),
        ("speed_m_per_s", Arc::new(Float64Array::from(v))),
        ("direction_deg", Arc::new(Float64Array::from(d))),
    ];
    written(columns, Compression::ZSTD(Default::default()))
}

/// `rows` rows of one profile `a` (a dictionary of one id), every height and speed 0, in zstd:
/// ~12 bytes a thousand rows (written a million rows at a time).
pub fn bomb(rows: usize) -> Vec<u8> {
    let batch = |n: usize| {
        let keys = arrow_array::Int32Array::from(vec![0; n]);
        let ids =
            DictionaryArray::<Int32Type>::try_new(keys, Arc::new(StringArray::from(vec!["a"])))
                .unwrap();
        let columns: Vec<(&str, ArrayRef)> = vec![
            ("profile_id", Arc::new(ids)),
            ("height_m", Arc::new(Float64Array::from(vec![0.0; n]))),
            ("speed_m_per_s", Arc::new(Float64Array::from(vec![0.0; n]))),
        ];
        RecordBatch::try_from_iter(columns).unwrap()
    };
    let step = 1 << 20;
    let first = batch(step.min(rows));
    let props = WriterProperties::builder()
        .set_compression(Compression::ZSTD(Default::default()))
        .set_max_row_group_row_count(Some(usize::MAX))
        .build();
    let mut out = Vec::new();
    let mut w = ArrowWriter::try_new(&mut out, first.schema(), Some(props)).unwrap();
    let mut left = rows;
    while left > 0 {
        let n = step.min(left);
        w.write(&if n == first.num_rows() {
            first.clone()
        } else {
            batch(n)
        })
        .unwrap();
        left -= n;
    }
    w.close().unwrap();
    out
}

fn written(columns: Vec<(&str, ArrayRef)>, codec: Compression) -> Vec<u8> {
    let batch = RecordBatch::try_from_iter(columns).unwrap();
    let props = WriterProperties::builder()
        .set_compression(codec)
        .set_max_row_group_row_count(Some(1 << 24))
        .build();
    let mut out = Vec::new();
    let mut w = ArrowWriter::try_new(&mut out, batch.schema(), Some(props)).unwrap();
    w.write(&batch).unwrap();
    w.close().unwrap();
    out
}
