//! Reading a database back: one file or a directory of shard files into a [`DesignTable`],
//! the rectangular (D, u) grid of the columns asked for.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use arrow_array::{Float64Array, StringArray};

use crate::design::Column;
use crate::error::{Error, Result};

use super::{database_files, parameter_differences, read_metadata, DbMetadata};

/// A database in memory: the rectangular (D, u) grid of every column, row-major
/// (`index = i·n_u + j` for diameter i, length fraction j). Failed cells hold NaN and
/// `ok = false`.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignTable {
    /// Metadata (equal across shards).
    pub meta: DbMetadata,
    /// Diameters D_i [m].
    pub diameters: Vec<f64>,
    /// Length fractions u_j [-].
    pub fractions: Vec<f64>,
    /// Released length L [m].
    pub tether_length_m: Vec<f64>,
    /// The value columns that were loaded ([`Column::VALUES`] or a part of them).
    pub values: BTreeMap<Column, Vec<f64>>,
    /// Cell solved.
    pub ok: Vec<bool>,
    /// Files it was read from.
    pub files: Vec<PathBuf>,
}

impl DesignTable {
    /// Number of length fractions.
    pub fn n_u(&self) -> usize {
        self.fractions.len()
    }

    /// A value column, if it was loaded (see [`load_columns`]).
    pub fn column(&self, column: Column) -> Option<&[f64]> {
        self.values.get(&column).map(Vec::as_slice)
    }

    /// The value columns `wanted`, each loaded and covering the whole grid.
    ///
    /// # Errors
    /// [`Error::Database`] naming the first column that was not loaded.
    pub fn columns<const N: usize>(&self, wanted: [Column; N]) -> Result<[&[f64]; N]> {
        let cells = self.diameters.len() * self.n_u();
        let mut out = [&[][..]; N];
        for (slot, c) in out.iter_mut().zip(wanted) {
            *slot = self
                .column(c)
                .filter(|v| v.len() == cells)
                .ok_or_else(|| Error::database(format!("column {c} was not loaded")))?;
        }
        Ok(out)
    }

    /// The row of diameter `i`'s maximum (u = 1).
    pub fn top_index(&self, i: usize) -> usize {
        (i + 1) * self.n_u() - 1
    }

    /// L_max of diameter `i` [m] (NaN if that diameter failed).
    pub fn max_length_m(&self, i: usize) -> f64 {
        let k = self.top_index(i);
        if self.ok[k] {
            self.tether_length_m[k]
        } else {
            f64::NAN
        }
    }
}

/// One file's columns: the diameter and length of each row, whether its cell was solved, and
/// the value columns asked for (NaN where null), in file order.
pub(super) struct FileColumns {
    pub(super) diameter_m: Vec<f64>,
    pub(super) tether_length_m: Vec<f64>,
    pub(super) ok: Vec<bool>,
    /// Rows whose status is `grounded` (wind-axis databases).
    pub(super) grounded: Vec<bool>,
    pub(super) values: Vec<Vec<f64>>,
}

pub(super) fn read_columns(path: &Path, values: &[Column]) -> Result<FileColumns> {
    use crate::input::columnar::{self, Strings};
    use arrow_array::Array;
    let bad = |why: String| Error::database(format!("{}: {why}", path.display()));
    let checked = columnar::open(path).map_err(bad)?;
    let rows = usize::try_from(checked.rows).unwrap_or(0);
    let numeric: Vec<Column> = [Column::DiameterM, Column::TetherLengthM]
        .into_iter()
        .chain(values.iter().copied())
        .collect();
    // decode only what is asked for (and the status), in batches as large as the file
    let names: Vec<&str> = numeric
        .iter()
        .map(|c| c.name())
        .chain([Column::Status.name()])
        .collect();
    let reader = checked
        .reader(Some(&names), rows.clamp(1, 1 << 20), Strings::AsStored)
        .map_err(bad)?;
    let mut cols: Vec<Vec<f64>> = numeric.iter().map(|_| Vec::with_capacity(rows)).collect();
    let mut ok = Vec::with_capacity(rows);
    let mut grounded = Vec::with_capacity(rows);
    for batch in reader {
        let batch = batch.map_err(|e| bad(format!("corrupt data ({e})")))?;
        for (c, col) in numeric.iter().zip(cols.iter_mut()) {
            let a = batch
                .column_by_name(c.name())
                .ok_or_else(|| bad(format!("missing column {c}")))?;
            let a = a
                .as_any()
                .downcast_ref::<Float64Array>()
                .ok_or_else(|| bad(format!("column {c} is not Float64")))?;
            if a.null_count() == 0 {
                col.extend_from_slice(a.values());
            } else {
                col.extend((0..a.len()).map(|k| if a.is_valid(k) { a.value(k) } else { f64::NAN }));
            }
        }
        let s = batch
            .column_by_name(Column::Status.name())
            .ok_or_else(|| bad("missing column status".into()))?;
        let s = s
            .as_any()
            .downcast_ref::<StringArray>()
            .ok_or_else(|| bad("column status is not text".into()))?;
        ok.extend((0..s.len()).map(|k| s.is_valid(k) && s.value(k) == "ok"));
        grounded.extend((0..s.len()).map(|k| s.is_valid(k) && s.value(k) == "grounded"));
    }
    let mut cols = cols.into_iter();
    let (diameter_m, tether_length_m) = (
        cols.next().unwrap_or_default(),
        cols.next().unwrap_or_default(),
    );
    Ok(FileColumns {
        diameter_m,
        tether_length_m,
        ok,
        grounded,
        values: cols.collect(),
    })
}

/// The metadata of a database's files, which must agree (parameters, grid, method).
///
/// # Errors
/// [`Error::Database`] naming two files that disagree and how.
pub(super) fn shared_metadata(files: &[PathBuf]) -> Result<DbMetadata> {
    let meta = read_metadata(&files[0])?;
    for f in &files[1..] {
        let m = read_metadata(f)?;
        let diffs = parameter_differences(&meta.parameters, &m.parameters);
        if !diffs.is_empty()
            || m.grid != meta.grid
            || m.method != meta.method
            || m.wind_axis_m_per_s != meta.wind_axis_m_per_s
        {
            return Err(Error::database(format!(
                "shards disagree: {} and {} were built with different parameters or grids ({})",
                files[0].display(),
                f.display(),
                if diffs.is_empty() {
                    "grid, method or wind axis".to_owned()
                } else {
                    diffs.join("; ")
                }
            )));
        }
    }
    Ok(meta)
}

/// Load a database — one file or a directory of shard files — into a [`DesignTable`], every
/// column.
///
/// # Errors
/// [`Error::Database`] for a missing, non-Parquet, truncated or foreign file, shards built with
/// different parameters or grids, and missing or duplicated diameters.
pub fn load(path: &Path) -> Result<DesignTable> {
    load_columns(path, &Column::VALUES)
}

/// As [`load`], decoding only the value columns `values` (the others are not loaded): a query
/// needs four of the ten ([`Column::QUERY`]), which halves the load time.
///
/// # Errors
/// As [`load`].
pub fn load_columns(path: &Path, values: &[Column]) -> Result<DesignTable> {
    let files = database_files(path)?;
    let meta = shared_metadata(&files)?;
    if let Some(axis) = &meta.wind_axis_m_per_s {
        return Err(Error::database(format!(
            "{} has a wind axis ({} m/s): choose one of its speeds (--wind-speed-m-per-s)",
            path.display(),
            super::wind_axis_list(axis)
        )));
    }
    let grid = &meta.grid;
    let (n_d, n_u) = (grid.diameter_count(), grid.length_samples);
    let mut cells: Vec<FileColumns> = Vec::new();
    let mut by_diameter: Vec<Option<(usize, usize)>> = vec![None; n_d]; // (file, first row)
    for (fi, f) in files.iter().enumerate() {
        let cols = read_columns(f, values)?;
        let d = &cols.diameter_m;
        if d.len() % n_u != 0 {
            return Err(Error::database(format!(
                "{}: {} rows is not a whole number of diameters × {n_u} lengths",
                f.display(),
                d.len()
            )));
        }
        for start in (0..d.len()).step_by(n_u) {
            let dm = d[start];
            let i = ((dm - grid.d_min_m) / grid.d_step_m).round();
            if !(i >= 0.0 && (i as usize) < n_d && (grid.diameter(i as usize) - dm).abs() < 1e-6) {
                return Err(Error::database(format!(
                    "{}: diameter {dm} m is not on the grid",
                    f.display()
                )));
            }
            let i = i as usize;
            if by_diameter[i].is_some() {
                return Err(Error::database(format!(
                    "diameter {dm} m appears twice (overlapping shards?)"
                )));
            }
            by_diameter[i] = Some((fi, start));
        }
        cells.push(cols);
    }
    let missing: Vec<f64> = (0..n_d)
        .filter(|&i| by_diameter[i].is_none())
        .map(|i| grid.diameter(i))
        .collect();
    if !missing.is_empty() {
        return Err(Error::database(format!(
            "{}: {} of {n_d} diameters missing (first {} m): a shard is missing",
            path.display(),
            missing.len(),
            missing[0]
        )));
    }
    // a failed cell's values are NaN whatever the file holds
    let clean = |cols: &mut FileColumns| {
        for v in cols.values.iter_mut() {
            for (x, &ok) in v.iter_mut().zip(&cols.ok) {
                if !ok {
                    *x = f64::NAN;
                }
            }
        }
    };
    let in_order = cells.len() == 1
        && by_diameter
            .iter()
            .enumerate()
            .all(|(i, s)| *s == Some((0, i * n_u)));
    let (tether_length_m, ok, columns) = if in_order {
        // one file in grid order (what `build` writes): its columns are the table's
        let mut cols = cells.remove(0);
        clean(&mut cols);
        (cols.tether_length_m, cols.ok, cols.values)
    } else {
        for cols in cells.iter_mut() {
            clean(cols);
        }
        let mut lengths = Vec::with_capacity(n_d * n_u);
        let mut ok = Vec::with_capacity(n_d * n_u);
        let mut columns: Vec<Vec<f64>> = values
            .iter()
            .map(|_| Vec::with_capacity(n_d * n_u))
            .collect();
        for slot in &by_diameter {
            let (fi, start) = slot.ok_or_else(|| Error::database("internal: diameter slot"))?;
            let cols = &cells[fi];
            let rows = start..start + n_u;
            lengths.extend_from_slice(&cols.tether_length_m[rows.clone()]);
            ok.extend_from_slice(&cols.ok[rows.clone()]);
            for (out, v) in columns.iter_mut().zip(&cols.values) {
                out.extend_from_slice(&v[rows.clone()]);
            }
        }
        (lengths, ok, columns)
    };
    Ok(DesignTable {
        meta: meta.clone(),
        diameters: grid.diameters(),
        fractions: grid.fractions(),
        tether_length_m,
        values: values.iter().copied().zip(columns).collect(),
        ok,
        files: files.clone(),
    })
}
