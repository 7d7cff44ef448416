//! A document as Python gets it: the lists of records in it (the ascent path, the tether
//! nodes, batch rows) as columns of one type each, the rest as plain values. Any `Serialize`
//! document works, so the Python API returns exactly what the CLI's `--json` prints, field for
//! field, without a second list of fields to keep in step.
//!
//! The columns are collected by a serde serializer that writes each record's fields straight
//! into typed vectors (no intermediate JSON values), so a table of thousands of rows costs
//! microseconds.

use serde::ser::{self, Impossible, Serialize};
use std::fmt::Display;

/// Not a table (or not a scalar cell): the caller falls back to a plain value.
#[derive(Debug)]
pub struct NotTable;

impl Display for NotTable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("not a table of records")
    }
}

impl std::error::Error for NotTable {}

impl ser::Error for NotTable {
    fn custom<T: Display>(_: T) -> Self {
        NotTable
    }
}

/// The cells of one column.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// No value seen yet (every cell so far missing).
    Empty,
    /// Numbers.
    F64(Vec<f64>),
    /// Integers.
    I64(Vec<i64>),
    /// Booleans.
    Bool(Vec<bool>),
    /// Text (an enum's variant name as well).
    Str(Vec<String>),
    /// Anything else, as JSON values.
    Json(Vec<serde_json::Value>),
}

/// One column: its name, cells and which cells are present.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// Field name (as in the CLI's JSON).
    pub name: String,
    /// The cells (a missing cell holds a stand-in: NaN, 0, false or "").
    pub values: Values,
    /// `valid[k]`: row k has a value.
    pub valid: Vec<bool>,
    /// Address of the field name the column was made from (a struct's names are static).
    key: usize,
    /// Rows expected (the sequence's length), to allocate once.
    capacity: usize,
}

impl Column {
    fn new(name: &str, rows: usize, capacity: usize) -> Self {
        let mut valid = Vec::with_capacity(capacity.max(rows));
        valid.resize(rows, false);
        Self {
            name: name.to_owned(),
            values: Values::Empty,
            valid,
            key: 0,
            capacity,
        }
    }

    /// `n` stand-ins, room for the rows expected.
    fn filled<T: Clone>(&self, n: usize, stand_in: T) -> Vec<T> {
        let mut v = Vec::with_capacity(self.capacity.max(n + 1));
        v.resize(n, stand_in);
        v
    }

    /// Whether any cell is missing.
    pub fn has_missing(&self) -> bool {
        self.valid.iter().any(|v| !v)
    }

    fn push_missing(&mut self) {
        match &mut self.values {
            Values::Empty => {}
            Values::F64(v) => v.push(f64::NAN),
            Values::I64(v) => v.push(0),
            Values::Bool(v) => v.push(false),
            Values::Str(v) => v.push(String::new()),
            Values::Json(v) => v.push(serde_json::Value::Null),
        }
        self.valid.push(false);
    }

    /// Turn this column into JSON values (a column whose cells are of mixed kinds).
    fn make_json(&mut self) {
        let n = self.valid.len();
        let json: Vec<serde_json::Value> = match std::mem::replace(&mut self.values, Values::Empty)
        {
            Values::Empty => vec![serde_json::Value::Null; n],
            Values::F64(v) => v.into_iter().map(serde_json::Value::from).collect(),
            Values::I64(v) => v.into_iter().map(serde_json::Value::from).collect(),
            Values::Bool(v) => v.into_iter().map(serde_json::Value::from).collect(),
            Values::Str(v) => v.into_iter().map(serde_json::Value::from).collect(),
            Values::Json(v) => v,
        };
        let json = json
            .into_iter()
            .zip(&self.valid)
            .map(|(j, &ok)| if ok { j } else { serde_json::Value::Null })
            .collect();
        self.values = Values::Json(json);
    }

    fn push_f64(&mut self, x: f64) {
        let n = self.valid.len();
        match &mut self.values {
            Values::Empty => {
                let mut v = self.filled(n, f64::NAN);
                v.push(x);
                self.values = Values::F64(v);
            }
            Values::F64(v) => v.push(x),
            Values::I64(v) => {
                // integers then a number: the column is numbers
                let mut f: Vec<f64> = v.iter().map(|&i| i as f64).collect();
                f.push(x);
                self.values = Values::F64(f);
            }
            _ => {
                self.make_json();
                self.push_json(serde_json::Value::from(x));
                return;
            }
        }
        self.valid.push(true);
    }

    fn push_i64(&mut self, x: i64) {
        let n = self.valid.len();
        match &mut self.values {
            Values::Empty => {
                let mut v = self.filled(n, 0);
                v.push(x);
                self.values = Values::I64(v);
            }
            Values::I64(v) => v.push(x),
            Values::F64(_) => return self.push_f64(x as f64),
            _ => {
                self.make_json();
                self.push_json(serde_json::Value::from(x));
                return;
            }
        }
        self.valid.push(true);
    }

    fn push_bool(&mut self, x: bool) {
        let n = self.valid.len();
        match &mut self.values {
            Values::Empty => {
                let mut v = self.filled(n, false);
                v.push(x);
                self.values = Values::Bool(v);
            }
            Values::Bool(v) => v.push(x),
            _ => {
                self.make_json();
                self.push_json(serde_json::Value::from(x));
                return;
            }
        }
        self.valid.push(true);
    }

    fn push_str(&mut self, x: &str) {
        let n = self.valid.len();
        match &mut self.values {
            Values::Empty => {
                let mut v = self.filled(n, String::new());
                v.push(x.to_owned());
                self.values = Values::Str(v);
            }
            Values::Str(v) => v.push(x.to_owned()),
            _ => {
                self.make_json();
                self.push_json(serde_json::Value::from(x));
                return;
            }
        }
        self.valid.push(true);
    }

    fn push_json(&mut self, x: serde_json::Value) {
        if !matches!(self.values, Values::Json(_)) {
            self.make_json();
        }
        if let Values::Json(v) = &mut self.values {
            let present = !x.is_null();
            v.push(x);
            self.valid.push(present);
        }
    }
}

/// A table: columns in the order of the records' fields.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    /// The columns.
    pub columns: Vec<Column>,
    /// Rows.
    pub rows: usize,
    /// Rows expected (the sequence's length).
    capacity: usize,
}

impl Table {
    /// The table of `value` if it is a sequence of records (structs or maps of scalars).
    pub fn of<T: Serialize + ?Sized>(value: &T) -> Option<Table> {
        let mut table = Table::default();
        value.serialize(TableSer(&mut table)).ok()?;
        Some(table)
    }

    /// The column `name` (made if new); `hint` is where the field was in the last row, and a
    /// `static_name` (a struct's field) is matched by its address.
    fn column(&mut self, name: &str, hint: usize, static_name: bool) -> &mut Column {
        let key = if static_name {
            name.as_ptr() as usize
        } else {
            0
        };
        let k = match self.columns.get(hint) {
            // the same struct field as the row before: the same static name, no compare
            Some(c) if (key != 0 && c.key == key) || c.name == name => hint,
            _ => match self.columns.iter().position(|c| c.name == name) {
                Some(k) => k,
                None => {
                    let mut c = Column::new(name, self.rows, self.capacity);
                    c.key = key;
                    self.columns.push(c);
                    self.columns.len() - 1
                }
            },
        };
        &mut self.columns[k]
    }

    fn end_row(&mut self) {
        self.rows += 1;
        for c in &mut self.columns {
            if c.valid.len() < self.rows {
                c.push_missing();
            }
        }
    }
}

struct TableSer<'a>(&'a mut Table);

/// One record being written.
struct RowSer<'a> {
    table: &'a mut Table,
    field: usize,
    key: Option<String>,
}

impl RowSer<'_> {
    fn cell<T: Serialize + ?Sized>(&mut self, key: &str, static_name: bool, value: &T) {
        let column = self.table.column(key, self.field, static_name);
        if value.serialize(CellSer(&mut *column)).is_err() {
            let json = serde_json::to_value(value).unwrap_or(serde_json::Value::Null);
            column.push_json(json);
        }
        self.field += 1;
    }
}

/// A scalar cell into its column.
struct CellSer<'a>(&'a mut Column);

macro_rules! not_table {
    ($($f:ident($($t:ty),*)),* $(,)?) => {
        $(fn $f(self, $(_: $t),*) -> Result<Self::Ok, NotTable> { Err(NotTable) })*
    };
}

/// The `Serializer` methods for what is not a table's or a document's shape, by name (each
/// refuses with `NotTable`), so each serializer lists what it does not take.
macro_rules! not_table_compound {
    ($($m:tt),* $(,)?) => { $(not_table_compound!(@ $m);)* };
    (@ some) => {
        fn serialize_some<T: Serialize + ?Sized>(self, _: &T) -> Result<Self::Ok, NotTable> {
            Err(NotTable)
        }
    };
    (@ newtype_struct) => {
        fn serialize_newtype_struct<T: Serialize + ?Sized>(
            self,
            _: &'static str,
            _: &T,
        ) -> Result<Self::Ok, NotTable> {
            Err(NotTable)
        }
    };
    (@ newtype_variant) => {
        fn serialize_newtype_variant<T: Serialize + ?Sized>(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: &T,
        ) -> Result<Self::Ok, NotTable> {
            Err(NotTable)
        }
    };
    (@ seq) => {
        fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, NotTable> {
            Err(NotTable)
        }
    };
    (@ tuple) => {
        fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, NotTable> {
            Err(NotTable)
        }
    };
    (@ tuple_struct) => {
        fn serialize_tuple_struct(
            self,
            _: &'static str,
            _: usize,
        ) -> Result<Self::SerializeTupleStruct, NotTable> {
            Err(NotTable)
        }
    };
    (@ tuple_variant) => {
        fn serialize_tuple_variant(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: usize,
        ) -> Result<Self::SerializeTupleVariant, NotTable> {
            Err(NotTable)
        }
    };
    (@ map) => {
        fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, NotTable> {
            Err(NotTable)
        }
    };
    (@ struct) => {
        fn serialize_struct(
            self,
            _: &'static str,
            _: usize,
        ) -> Result<Self::SerializeStruct, NotTable> {
            Err(NotTable)
        }
    };
    (@ struct_variant) => {
        fn serialize_struct_variant(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: usize,
        ) -> Result<Self::SerializeStructVariant, NotTable> {
            Err(NotTable)
        }
    };
}

impl<'a> ser::Serializer for TableSer<'a> {
    type Ok = ();
    type Error = NotTable;
    type SerializeSeq = Self;
    type SerializeTuple = Impossible<(), NotTable>;
    type SerializeTupleStruct = Impossible<(), NotTable>;
    type SerializeTupleVariant = Impossible<(), NotTable>;
    type SerializeMap = Impossible<(), NotTable>;
    type SerializeStruct = Impossible<(), NotTable>;
    type SerializeStructVariant = Impossible<(), NotTable>;

    fn serialize_seq(self, len: Option<usize>) -> Result<Self, NotTable> {
        self.0.capacity = len.unwrap_or(0);
        Ok(self)
    }
    not_table!(
        serialize_bool(bool),
        serialize_i8(i8),
        serialize_i16(i16),
        serialize_i32(i32),
        serialize_i64(i64),
        serialize_u8(u8),
        serialize_u16(u16),
        serialize_u32(u32),
        serialize_u64(u64),
        serialize_f32(f32),
        serialize_f64(f64),
        serialize_char(char),
        serialize_str(&str),
        serialize_bytes(&[u8]),
        serialize_none(),
        serialize_unit(),
        serialize_unit_struct(&'static str),
        serialize_unit_variant(&'static str, u32, &'static str),
    );
    not_table_compound!(
        some,
        newtype_struct,
        newtype_variant,
        tuple,
        tuple_struct,
        tuple_variant,
        map,
        struct,
        struct_variant
    );
}

impl ser::SerializeSeq for TableSer<'_> {
    type Ok = ();
    type Error = NotTable;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), NotTable> {
        value.serialize(RecordSer(&mut *self.0))?;
        self.0.end_row();
        Ok(())
    }
    fn end(self) -> Result<(), NotTable> {
        Ok(())
    }
}

/// One element of the sequence: must be a struct or a map.
struct RecordSer<'a>(&'a mut Table);

impl<'a> ser::Serializer for RecordSer<'a> {
    type Ok = ();
    type Error = NotTable;
    type SerializeSeq = Impossible<(), NotTable>;
    type SerializeTuple = Impossible<(), NotTable>;
    type SerializeTupleStruct = Impossible<(), NotTable>;
    type SerializeTupleVariant = Impossible<(), NotTable>;
    type SerializeMap = RowSer<'a>;
    type SerializeStruct = RowSer<'a>;
    type SerializeStructVariant = Impossible<(), NotTable>;

    fn serialize_struct(self, _: &'static str, _: usize) -> Result<RowSer<'a>, NotTable> {
        Ok(RowSer {
            table: self.0,
            field: 0,
            key: None,
        })
    }
    fn serialize_map(self, _: Option<usize>) -> Result<RowSer<'a>, NotTable> {
        Ok(RowSer {
            table: self.0,
            field: 0,
            key: None,
        })
    }
    not_table!(
        serialize_bool(bool),
        serialize_i8(i8),
        serialize_i16(i16),
        serialize_i32(i32),
        serialize_i64(i64),
        serialize_u8(u8),
        serialize_u16(u16),
        serialize_u32(u32),
        serialize_u64(u64),
        serialize_f32(f32),
        serialize_f64(f64),
        serialize_char(char),
        serialize_str(&str),
        serialize_bytes(&[u8]),
        serialize_none(),
        serialize_unit(),
        serialize_unit_struct(&'static str),
        serialize_unit_variant(&'static str, u32, &'static str),
    );
    not_table_compound!(
        some,
        newtype_struct,
        newtype_variant,
        seq,
        tuple,
        tuple_struct,
        tuple_variant,
        struct_variant
    );
}

impl ser::SerializeStruct for RowSer<'_> {
    type Ok = ();
    type Error = NotTable;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), NotTable> {
        self.cell(key, true, value);
        Ok(())
    }
    fn end(self) -> Result<(), NotTable> {
        Ok(())
    }
}

impl ser::SerializeMap for RowSer<'_> {
    type Ok = ();
    type Error = NotTable;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), NotTable> {
        match serde_json::to_value(key) {
            Ok(serde_json::Value::String(s)) => {
                self.key = Some(s);
                Ok(())
            }
            _ => Err(NotTable),
        }
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), NotTable> {
        let key = self.key.take().ok_or(NotTable)?;
        self.cell(&key, false, value);
        Ok(())
    }
    fn end(self) -> Result<(), NotTable> {
        Ok(())
    }
}

impl ser::Serializer for CellSer<'_> {
    type Ok = ();
    type Error = NotTable;
    type SerializeSeq = Impossible<(), NotTable>;
    type SerializeTuple = Impossible<(), NotTable>;
    type SerializeTupleStruct = Impossible<(), NotTable>;
    type SerializeTupleVariant = Impossible<(), NotTable>;
    type SerializeMap = Impossible<(), NotTable>;
    type SerializeStruct = Impossible<(), NotTable>;
    type SerializeStructVariant = Impossible<(), NotTable>;

    fn serialize_bool(self, v: bool) -> Result<(), NotTable> {
        self.0.push_bool(v);
        Ok(())
    }
    fn serialize_i8(self, v: i8) -> Result<(), NotTable> {
        self.serialize_i64(v.into())
    }
    fn serialize_i16(self, v: i16) -> Result<(), NotTable> {
        self.serialize_i64(v.into())
    }
    fn serialize_i32(self, v: i32) -> Result<(), NotTable> {
        self.serialize_i64(v.into())
    }
    fn serialize_i64(self, v: i64) -> Result<(), NotTable> {
        self.0.push_i64(v);
        Ok(())
    }
    fn serialize_u8(self, v: u8) -> Result<(), NotTable> {
        self.serialize_i64(v.into())
    }
    fn serialize_u16(self, v: u16) -> Result<(), NotTable> {
        self.serialize_i64(v.into())
    }
    fn serialize_u32(self, v: u32) -> Result<(), NotTable> {
        self.serialize_i64(v.into())
    }
    fn serialize_u64(self, v: u64) -> Result<(), NotTable> {
        match i64::try_from(v) {
            Ok(i) => self.serialize_i64(i),
            Err(_) => Err(NotTable),
        }
    }
    fn serialize_f32(self, v: f32) -> Result<(), NotTable> {
        self.serialize_f64(v.into())
    }
    fn serialize_f64(self, v: f64) -> Result<(), NotTable> {
        // JSON has no NaN or infinity: serde_json writes them as null, and so does this
        if v.is_finite() {
            self.0.push_f64(v);
        } else {
            self.0.push_missing_typed_f64();
        }
        Ok(())
    }
    fn serialize_char(self, v: char) -> Result<(), NotTable> {
        self.0.push_str(v.encode_utf8(&mut [0; 4]));
        Ok(())
    }
    fn serialize_str(self, v: &str) -> Result<(), NotTable> {
        self.0.push_str(v);
        Ok(())
    }
    fn serialize_bytes(self, _: &[u8]) -> Result<(), NotTable> {
        Err(NotTable)
    }
    fn serialize_none(self) -> Result<(), NotTable> {
        self.0.push_missing();
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<(), NotTable> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), NotTable> {
        self.0.push_missing();
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), NotTable> {
        self.0.push_missing();
        Ok(())
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
    ) -> Result<(), NotTable> {
        self.0.push_str(variant);
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<(), NotTable> {
        value.serialize(self)
    }
    not_table_compound!(
        newtype_variant,
        seq,
        tuple,
        tuple_struct,
        tuple_variant,
        map,
        struct,
        struct_variant
    );
}

impl Column {
    /// A missing cell of a number column (a non-finite number, which JSON writes as null).
    fn push_missing_typed_f64(&mut self) {
        if matches!(self.values, Values::Empty) {
            self.values = Values::F64(self.filled(self.valid.len(), f64::NAN));
        }
        self.push_missing();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Serialize)]
    struct Row {
        x_m: f64,
        n: u64,
        status: &'static str,
        answer_m: Option<f64>,
    }

    #[test]
    fn records_become_typed_columns_with_missing_cells() {
        let rows = vec![
            Row {
                x_m: 1.5,
                n: 2,
                status: "exact",
                answer_m: None,
            },
            Row {
                x_m: -0.25,
                n: 3,
                status: "error",
                answer_m: Some(7.0),
            },
            Row {
                x_m: f64::NAN,
                n: 4,
                status: "x",
                answer_m: None,
            },
        ];
        let t = Table::of(&rows).unwrap();
        assert_eq!(t.rows, 3);
        let names: Vec<&str> = t.columns.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(names, ["x_m", "n", "status", "answer_m"]);
        assert_eq!(t.columns[0].valid, [true, true, false]);
        assert!(matches!(&t.columns[1].values, Values::I64(v) if v == &[2, 3, 4]));
        match &t.columns[3].values {
            Values::F64(v) => assert_eq!(v[1], 7.0),
            other => panic!("{other:?}"),
        }
        assert_eq!(t.columns[3].valid, [false, true, false]);
    }

    #[test]
    fn a_list_of_numbers_or_a_record_is_not_a_table() {
        assert!(Table::of(&vec![1.0, 2.0]).is_none());
        assert!(Table::of(&Row {
            x_m: 1.0,
            n: 1,
            status: "",
            answer_m: None
        })
        .is_none());
        assert_eq!(Table::of(&Vec::<Row>::new()).unwrap().rows, 0);
    }
}
