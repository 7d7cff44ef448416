//! A document split as Python gets it: its lists of records as column [`Table`]s
//! ([`crate::columns`]), the rest as JSON values, in the document's order.

use serde::ser::{self, Impossible, Serialize};

use crate::columns::{NotTable, Table};

/// A document split as Python gets it: its fields that are lists of records as [`Table`]s, the
/// others as JSON values, in the document's order.
#[derive(Debug, Default)]
pub struct Document {
    /// `(field, value)` of the fields that are not tables.
    pub values: Vec<(String, serde_json::Value)>,
    /// `(field, table)` of the fields that are.
    pub tables: Vec<(String, Table)>,
}

impl Document {
    /// Split `doc` (a struct or a map at the top) into values and tables; anything else is one
    /// value named `value`.
    pub fn of<T: Serialize + ?Sized>(doc: &T) -> Self {
        let mut d = Document::default();
        if doc.serialize(DocSer(&mut d)).is_err() {
            d = Document::default();
            d.values.push((
                "value".into(),
                serde_json::to_value(doc).unwrap_or(serde_json::Value::Null),
            ));
        }
        d
    }

    fn field<T: Serialize + ?Sized>(&mut self, key: String, value: &T) {
        match Table::of(value) {
            Some(t) => self.tables.push((key, t)),
            None => self.values.push((
                key,
                serde_json::to_value(value).unwrap_or(serde_json::Value::Null),
            )),
        }
    }
}

struct DocSer<'a>(&'a mut Document);

/// The fields of the top-level struct or map.
struct DocFields<'a> {
    doc: &'a mut Document,
    key: Option<String>,
}

impl<'a> ser::Serializer for DocSer<'a> {
    type Ok = ();
    type Error = NotTable;
    type SerializeSeq = Impossible<(), NotTable>;
    type SerializeTuple = Impossible<(), NotTable>;
    type SerializeTupleStruct = Impossible<(), NotTable>;
    type SerializeTupleVariant = Impossible<(), NotTable>;
    type SerializeMap = DocFields<'a>;
    type SerializeStruct = DocFields<'a>;
    type SerializeStructVariant = Impossible<(), NotTable>;

    fn serialize_struct(self, _: &'static str, _: usize) -> Result<DocFields<'a>, NotTable> {
        Ok(DocFields {
            doc: self.0,
            key: None,
        })
    }
    fn serialize_map(self, _: Option<usize>) -> Result<DocFields<'a>, NotTable> {
        Ok(DocFields {
            doc: self.0,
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
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<(), NotTable> {
        value.serialize(self)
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
        struct_variant
    );
}

impl ser::SerializeStruct for DocFields<'_> {
    type Ok = ();
    type Error = NotTable;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), NotTable> {
        self.doc.field(key.to_owned(), value);
        Ok(())
    }
    fn end(self) -> Result<(), NotTable> {
        Ok(())
    }
}

impl ser::SerializeMap for DocFields<'_> {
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
        self.doc.field(key, value);
        Ok(())
    }
    fn end(self) -> Result<(), NotTable> {
        Ok(())
    }
}
