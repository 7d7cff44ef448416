//! Between Python objects and the library's: the design keywords into
//! [`aerostat::config::Overrides`], documents and JSON values into Python objects.

use std::path::PathBuf;

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyByteArray, PyDict, PyList, PyTuple};
use pyo3::IntoPyObjectExt;

use aerostat::config::{ModelProfile, Overrides};

use crate::columns::{Column, Table, Values};
use crate::document::Document;

/// The design keywords, every one of them a CLI design flag without its dashes.
pub fn design_keywords() -> Vec<&'static str> {
    Overrides::keywords().collect()
}

/// The design given as keywords (`None` values are absent).
pub fn overrides(design: &Bound<'_, PyDict>) -> PyResult<Overrides> {
    let mut o = Overrides::default();
    for (key, value) in design.iter() {
        let key: String = key.extract()?;
        if value.is_none() {
            continue;
        }
        let number = || -> PyResult<f64> {
            // True is an int to Python, not a diameter
            if value.is_instance_of::<pyo3::types::PyBool>() {
                return Err(PyValueError::new_err(format!(
                    "{key} = {} is invalid: must be a number, not a bool",
                    value.repr().map(|r| r.to_string()).unwrap_or_default()
                )));
            }
            value.extract().map_err(|_| {
                PyTypeError::new_err(format!(
                    "{key} = {} is invalid: must be a number",
                    value.repr().map(|r| r.to_string()).unwrap_or_default()
                ))
            })
        };
        match key.as_str() {
            "config" => o.config_file = Some(value.extract::<PathBuf>()?),
            "wind_profile" => o.wind_profile = Some(value.extract::<PathBuf>()?),
            "body" => o.body = Some(value.extract::<PathBuf>()?),
            "wind_format" => {
                let name: String = value.extract()?;
                o.wind_format = Some(
                    name.parse()
                        .map_err(|e: aerostat::Error| PyValueError::new_err(e.to_string()))?,
                );
            }
            "model" => {
                let name: String = value.extract()?;
                o.model = Some(match name.as_str() {
                    "hatasim" => ModelProfile::Hatasim,
                    "paper" => ModelProfile::Paper,
                    _ => {
                        return Err(PyValueError::new_err(format!(
                            "model = {name:?} is invalid: must be \"hatasim\" or \"paper\""
                        )))
                    }
                });
            }
            name if aerostat::config::parameters::find(name).is_some() => {
                o.set(name, number()?)
                    .map_err(|e| PyValueError::new_err(e.to_string()))?;
            }
            _ => {
                return Err(PyTypeError::new_err(format!(
                    "unknown design keyword {key:?} (known: {})",
                    design_keywords().join(", ")
                )))
            }
        }
    }
    Ok(o)
}

/// A JSON value as a Python object (numbers keep their exact value).
pub fn json_to_py<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value as J;
    match v {
        J::Null => Ok(py.None().into_bound(py)),
        J::Bool(b) => b.into_bound_py_any(py),
        J::Number(n) => {
            if let Some(i) = n.as_i64() {
                i.into_bound_py_any(py)
            } else if let Some(u) = n.as_u64() {
                u.into_bound_py_any(py)
            } else {
                n.as_f64().unwrap_or(f64::NAN).into_bound_py_any(py)
            }
        }
        J::String(s) => s.into_bound_py_any(py),
        J::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(json_to_py(py, item)?)?;
            }
            Ok(list.into_any())
        }
        J::Object(map) => {
            let dict = PyDict::new(py);
            for (k, item) in map {
                dict.set_item(k, json_to_py(py, item)?)?;
            }
            Ok(dict.into_any())
        }
    }
}

fn le_bytes<const N: usize, T>(values: &[T], bytes: impl Fn(&T) -> [u8; N]) -> Vec<u8> {
    let mut out = Vec::with_capacity(values.len() * N);
    for v in values {
        out.extend_from_slice(&bytes(v));
    }
    out
}

/// One column as `(name, kind, data, valid)`: kind `f8`/`i8`/`b1` with little-endian bytes
/// (a `bytearray`), `str`/`obj` with a list, `null` with the row count; `valid` is a
/// `bytearray` of 0/1 per row when a cell is missing, else None.
fn column<'py>(py: Python<'py>, c: &Column, rows: usize) -> PyResult<Bound<'py, PyTuple>> {
    let (kind, data): (&str, Bound<'py, PyAny>) = match &c.values {
        Values::Empty => ("null", rows.into_bound_py_any(py)?),
        Values::F64(v) => (
            "f8",
            PyByteArray::new(py, &le_bytes(v, |x| x.to_le_bytes())).into_any(),
        ),
        Values::I64(v) => (
            "i8",
            PyByteArray::new(py, &le_bytes(v, |x| x.to_le_bytes())).into_any(),
        ),
        Values::Bool(v) => (
            "b1",
            PyByteArray::new(py, &le_bytes(v, |&x| [u8::from(x)])).into_any(),
        ),
        Values::Str(v) => ("str", PyList::new(py, v)?.into_any()),
        Values::Json(v) => {
            let list = PyList::empty(py);
            for item in v {
                list.append(json_to_py(py, item)?)?;
            }
            ("obj", list.into_any())
        }
    };
    let valid = if c.has_missing() {
        PyByteArray::new(py, &le_bytes(&c.valid, |&x| [u8::from(x)])).into_any()
    } else {
        py.None().into_bound(py)
    };
    PyTuple::new(
        py,
        [
            c.name.as_str().into_bound_py_any(py)?,
            kind.into_bound_py_any(py)?,
            data,
            valid,
        ],
    )
}

fn table<'py>(py: Python<'py>, t: &Table) -> PyResult<Bound<'py, PyAny>> {
    let cols = PyList::empty(py);
    for c in &t.columns {
        cols.append(column(py, c, t.rows)?)?;
    }
    (t.rows, cols).into_bound_py_any(py)
}

/// A document as `(values, tables)`: a dict of its plain fields and a dict of its tables,
/// each `(rows, [column, …])`.
pub fn document<'py>(py: Python<'py>, d: &Document) -> PyResult<Bound<'py, PyAny>> {
    let values = PyDict::new(py);
    for (k, v) in &d.values {
        values.set_item(k, json_to_py(py, v)?)?;
    }
    let tables = PyDict::new(py);
    for (k, t) in &d.tables {
        tables.set_item(k, table(py, t)?)?;
    }
    (values, tables).into_bound_py_any(py)
}
