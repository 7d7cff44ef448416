//! Reading one wind of a database with a wind axis as the single-wind grid the query engine
//! works on.
//!
//! A wind-axis database has the same (D, L) rows at every speed: L_j = u_j · L*(D), with
//! L*(D) the largest L_max of the balloon over the speeds. In one wind v the tether hangs
//! free up to that wind's L_max(D, v) and is grounded beyond. The engine wants each diameter
//! sampled in u = L / L_max(D, v) ∈ [0, 1] with the maximum itself as the last row, so the
//! rows of wind v are resampled: each value linear in L between the free rows and the maximum
//! (H_max, L_max and X at L_max from the `max_*` columns; tensions and stress there from a
//! grounded row, which carries the maximum's, or from the last row where none grounds).
//! The engine refines every answer on the model, so the resampling only seeds it.

use std::path::{Path, PathBuf};

use crate::config::Config;
use crate::design::Column;
use crate::error::{Error, Names, Result};

use super::table::{read_columns, shared_metadata};
use super::{database_files, wind_axis_list, DesignTable};

/// The configuration in which a database at `path`, whose wind axis is `axis`, answers at
/// reference speed `wind_speed_m_per_s`: `config` at that speed.
///
/// # Errors
/// [`Error::InvalidQuestion`] listing the axis's speeds when no speed is chosen (the field
/// named as `names` spells it); a bad speed.
pub fn config_at_wind(
    path: &Path,
    axis: &[f64],
    config: &Config,
    wind_speed_m_per_s: Option<f64>,
    names: Names,
) -> Result<Config> {
    let Some(v) = wind_speed_m_per_s else {
        return Err(Error::InvalidQuestion(format!(
            "{} has a wind axis ({} m/s): choose one with {}",
            path.display(),
            wind_axis_list(axis),
            names.field("wind_speed_m_per_s")
        )));
    };
    config.at_wind_speed(v)
}

/// The index of `speed_m_per_s` in a wind axis (to 1e-9 relative).
///
/// # Errors
/// [`Error::Database`] listing the axis's speeds when it is not one of them.
pub fn wind_index(axis: &[f64], speed_m_per_s: f64) -> Result<usize> {
    axis.iter()
        .position(|&v| (v - speed_m_per_s).abs() <= 1e-9 * v.abs().max(1.0))
        .ok_or_else(|| {
            Error::database(format!(
                "wind_speed_m_per_s = {speed_m_per_s} is not on this database's wind axis: its speeds are {} m/s",
                wind_axis_list(axis)
            ))
        })
}

/// The rows of reference wind speed `speed_m_per_s` of the wind-axis database at `path`, as
/// a single-wind [`DesignTable`] (see the module doc) holding the `values` columns; its
/// metadata's parameters are those of that wind and it has no wind axis.
///
/// # Errors
/// [`Error::Database`] for a database without a wind axis, a speed not on it, missing or
/// duplicated rows, or any reading error.
pub fn load_at_wind(path: &Path, values: &[Column], speed_m_per_s: f64) -> Result<DesignTable> {
    let (mut meta, files, mut slots) = read_by_wind(path)?;
    let axis = meta.wind_axis_m_per_s.clone().unwrap_or_default();
    let w = wind_index(&axis, speed_m_per_s)?;
    let speed = axis[w];
    let grid = meta.grid.clone();
    let (n_d, n_u) = (grid.diameter_count(), grid.length_samples);
    let wanted = wanted_in(&meta);
    let at = |c: Column| wanted.iter().position(|&x| x == c).unwrap_or(0);
    let slots = std::mem::take(&mut slots[w]);
    let fractions = grid.fractions();
    let mut lengths = Vec::with_capacity(n_d * n_u);
    let mut ok = Vec::with_capacity(n_d * n_u);
    let mut columns: Vec<Vec<f64>> = values
        .iter()
        .map(|_| Vec::with_capacity(n_d * n_u))
        .collect();
    for cells in slots.into_iter().flatten() {
        let points = free_points(&cells, &wanted);
        let top = points.last().map_or(f64::NAN, |p| p.0);
        for &u in &fractions {
            let l = if u >= 1.0 { top } else { u * top };
            let row = interpolate(&points, l);
            ok.push(row.is_some());
            lengths.push(if l.is_finite() { l } else { 0.0 });
            for (out, &c) in columns.iter_mut().zip(values) {
                out.push(row.as_ref().map_or(f64::NAN, |r| r[at(c)]));
            }
        }
    }
    meta.parameters = meta.parameters.at_wind_speed(speed)?;
    meta.wind_axis_m_per_s = None;
    Ok(DesignTable {
        meta,
        diameters: grid.diameters(),
        fractions,
        tether_length_m: lengths,
        values: values.iter().copied().zip(columns).collect(),
        ok,
        files,
    })
}

/// Every value column and the wind-axis columns, in this order (what the readers here load),
/// then the place columns of a database built in a wind that turns.
fn wanted_in(meta: &super::DbMetadata) -> Vec<Column> {
    let mut c = all_wanted();
    if !meta.parameters.wind.turns() {
        c.truncate(c.len() - Column::PLACE.len());
    }
    c
}

/// [`wanted_in`] of a database with every column: the order [`AxisTable::column_index`] names.
fn all_wanted() -> Vec<Column> {
    Column::VALUES
        .into_iter()
        .chain(Column::WIND_AXIS)
        .chain(Column::PLACE)
        .collect()
}

type Slots = Vec<Vec<Option<Vec<Cell>>>>;

/// The rows of a wind-axis database by wind and diameter (`slots[w][i]`: the n_u cells of
/// diameter i at wind w), every slot filled once.
fn read_by_wind(path: &Path) -> Result<(super::DbMetadata, Vec<PathBuf>, Slots)> {
    let files = database_files(path)?;
    let meta = shared_metadata(&files)?;
    let axis = meta.wind_axis_m_per_s.clone().ok_or_else(|| {
        Error::database(format!(
            "{} has no wind axis: it holds one wind; leave out the wind speed or build one with --wind-m-per-s",
            path.display()
        ))
    })?;
    let grid = &meta.grid;
    let (n_d, n_u) = (grid.diameter_count(), grid.length_samples);
    let wanted = wanted_in(&meta);
    let at = |c: Column| wanted.iter().position(|&x| x == c).unwrap_or(0);
    let mut slots: Slots = vec![vec![None; n_d]; axis.len()];
    for f in &files {
        let cols = read_columns(f, &wanted)?;
        let rows = cols.diameter_m.len();
        if rows % n_u != 0 {
            return Err(Error::database(format!(
                "{}: {rows} rows is not a whole number of diameters × {n_u} lengths",
                f.display()
            )));
        }
        for k in (0..rows).step_by(n_u) {
            let v = cols.values[at(Column::WindSpeedMPerS)][k];
            let w = wind_index(&axis, v)
                .map_err(|e| Error::database_from(format!("{}: {e}", f.display()), e))?;
            let d = cols.diameter_m[k];
            let i = ((d - grid.d_min_m) / grid.d_step_m).round();
            if !(i >= 0.0 && (i as usize) < n_d && (grid.diameter(i as usize) - d).abs() < 1e-6) {
                return Err(Error::database(format!(
                    "{}: diameter {d} m is not on the grid",
                    f.display()
                )));
            }
            let slot = &mut slots[w][i as usize];
            if slot.is_some() {
                return Err(Error::database(format!(
                    "diameter {d} m appears twice at wind {v} m/s (overlapping shards?)"
                )));
            }
            *slot = Some(
                (k..k + n_u)
                    .map(|r| Cell {
                        length_m: cols.tether_length_m[r],
                        ok: cols.ok[r],
                        grounded: cols.grounded[r],
                        values: cols.values.iter().map(|v| v[r]).collect(),
                    })
                    .collect(),
            );
        }
    }
    for (w, per_wind) in slots.iter().enumerate() {
        if let Some(i) = per_wind.iter().position(Option::is_none) {
            return Err(Error::database(format!(
                "{}: diameter {} m has no rows at wind {} m/s: a shard is missing",
                path.display(),
                grid.diameter(i),
                axis[w]
            )));
        }
    }
    Ok((meta, files, slots))
}

/// A wind-axis database as its common grid: every (D, L) row at every wind.
#[derive(Debug, Clone)]
pub struct AxisTable {
    /// The files' metadata (with the wind axis).
    pub meta: super::DbMetadata,
    /// The diameters [m].
    pub diameters: Vec<f64>,
    /// The length fractions u_j of the common lengths.
    pub fractions: Vec<f64>,
    /// The common lengths L_j(D_i), `i * n_u + j` [m].
    pub tether_length_m: Vec<f64>,
    /// `values[w][i * n_u + j]`: the value columns ([`Column::VALUES`] then
    /// [`Column::WIND_AXIS`], by [`AxisTable::column_index`]) of the row at wind w, None
    /// where the cell failed.
    pub values: Vec<Vec<Option<Vec<f64>>>>,
    /// Whether the row is grounded, like `values`.
    pub grounded: Vec<Vec<bool>>,
}

impl AxisTable {
    /// Where `column` sits in a row of `values`.
    pub fn column_index(column: Column) -> Option<usize> {
        all_wanted().iter().position(|&c| c == column)
    }
}

/// Read a wind-axis database whole, as its common (D, L) grid at every wind.
///
/// # Errors
/// As [`load_at_wind`].
pub fn load_axis(path: &Path) -> Result<AxisTable> {
    let (meta, _, slots) = read_by_wind(path)?;
    let n_u = meta.grid.length_samples;
    let mut tether_length_m = Vec::new();
    let mut values = Vec::new();
    let mut grounded = Vec::new();
    for (w, per_wind) in slots.into_iter().enumerate() {
        let cells: Vec<Cell> = per_wind.into_iter().flatten().flatten().collect();
        if w == 0 {
            tether_length_m = cells.iter().map(|c| c.length_m).collect();
        }
        grounded.push(cells.iter().map(|c| c.grounded).collect());
        values.push(
            cells
                .into_iter()
                .map(|c| (c.ok || c.grounded).then_some(c.values))
                .collect(),
        );
    }
    debug_assert!(tether_length_m.len() % n_u.max(1) == 0);
    Ok(AxisTable {
        diameters: meta.grid.diameters(),
        fractions: meta.grid.fractions(),
        meta,
        tether_length_m,
        values,
        grounded,
    })
}

#[derive(Debug, Clone)]
struct Cell {
    length_m: f64,
    ok: bool,
    grounded: bool,
    values: Vec<f64>,
}

/// The (L, values) points of one diameter in one wind: its solved free rows, then the maximum
/// (none when the balloon has no reach in this wind).
fn free_points(cells: &[Cell], wanted: &[Column]) -> Vec<(f64, Vec<f64>)> {
    let at = |c: Column| wanted.iter().position(|&x| x == c).unwrap_or(0);
    let Some(any) = cells.iter().find(|c| c.ok || c.grounded) else {
        return Vec::new();
    };
    let (l_max, h_max, x_max) = (
        any.values[at(Column::MaxLengthM)],
        any.values[at(Column::MaxAltitudeM)],
        any.values[at(Column::MaxDriftM)],
    );
    if !(l_max.is_finite() && h_max.is_finite() && x_max.is_finite()) {
        return Vec::new();
    }
    let mut points: Vec<(f64, Vec<f64>)> = cells
        .iter()
        .filter(|c| c.ok && c.length_m < l_max)
        .map(|c| (c.length_m, c.values.clone()))
        .collect();
    // the maximum: a grounded row carries its tensions and stress; else the last row is it
    let top = cells
        .iter()
        .find(|c| c.grounded)
        .or_else(|| cells.last().filter(|c| c.ok));
    if let Some(top) = top {
        let mut v = top.values.clone();
        let laid = v[at(Column::DriftM)] - x_max;
        v[at(Column::AltitudeM)] = h_max;
        v[at(Column::DriftM)] = x_max;
        v[at(Column::DeformedLengthM)] -= laid;
        points.push((l_max, v));
    }
    points
}

/// The values at length `l` by linear interpolation between the points (None outside them).
fn interpolate(points: &[(f64, Vec<f64>)], l: f64) -> Option<Vec<f64>> {
    let last = points.last()?;
    if !(l.is_finite() && l >= points[0].0 && l <= last.0) {
        return None;
    }
    let k = points.partition_point(|p| p.0 < l);
    if k == 0 || points[k].0 == l {
        return Some(points[k].1.clone());
    }
    let (a, b) = (&points[k - 1], &points[k]);
    let w = (l - a.0) / (b.0 - a.0);
    Some(a.1.iter().zip(&b.1).map(|(x, y)| x + w * (y - x)).collect())
}
