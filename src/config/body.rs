//! A body's coefficient table read from its CSV (`--body FILE.csv`, `[body] coefficients_file`)
//! and the `[body]` section's checks.

use std::path::Path;

use crate::body::{Body, Shape};
use crate::error::{Error, Result};

/// Columns of a coefficient table.
const COLUMNS: &str =
    "alpha_deg, lift_coefficient, moment_coefficient and optionally drag_coefficient";

impl Body {
    /// Read the table in `path` into this body (shape `table`), recording the file as given
    /// (`recorded`) and its checksum.
    ///
    /// # Errors
    /// [`Error::Config`] naming the file (and the row and column) for a file that cannot be
    /// read, a missing column, a cell that is not a number, and as [`Body::validate`].
    pub fn load_coefficients_file(&mut self, path: &Path, recorded: &Path) -> Result<()> {
        let bytes = crate::input::text::read_whole(path, crate::input::text::MAX_WHOLE_FILE_BYTES)
            .map_err(|e| {
                Error::config_from(
                    format!("body table {}: cannot read ({e})", path.display()),
                    e,
                )
            })?;
        let text = String::from_utf8_lossy(&bytes);
        let table = parse(&text, &path.display().to_string())?;
        *self = Body {
            coefficients_file: Some(recorded.to_path_buf()),
            checksum_fnv1a64: Some(format!(
                "{:016x}",
                crate::input::fnv1a64(bytes.iter().copied())
            )),
            confluence_point: self.confluence_point,
            centre_of_buoyancy: self.centre_of_buoyancy,
            centre_of_gravity: self.centre_of_gravity,
            ..table
        };
        self.validate().map_err(|e| {
            // the check's own message, without a second "config: "
            let why = match e {
                Error::Config(m, _) => m,
                other => other.to_string(),
            };
            Error::config(format!("body table {}: {why}", path.display()))
        })
    }

    /// Check the section: a table's columns of one length (at least two rows), finite, its
    /// angles strictly increasing within [−180, 180]°, drag ≥ 0; the points within ±10 D; a
    /// sphere with no table.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] or [`Error::Config`] naming the field (and row).
    pub fn validate(&self) -> Result<()> {
        for (name, p) in [
            ("body.confluence_point", self.confluence_point),
            ("body.centre_of_buoyancy", self.centre_of_buoyancy),
            ("body.centre_of_gravity", self.centre_of_gravity),
        ] {
            for (axis, v) in ["x", "z"].iter().zip(p) {
                crate::error::within(&format!("{name}.{axis}"), v, -10.0, 10.0)?;
            }
        }
        let given = !self.alpha_deg.is_empty()
            || !self.lift_coefficient.is_empty()
            || !self.moment_coefficient.is_empty()
            || !self.drag_coefficient.is_empty();
        if self.shape == Shape::Sphere {
            if given || self.coefficients_file.is_some() {
                return Err(Error::config(
                    "[body] gives a coefficient table with shape = \"sphere\": set shape = \
                     \"table\" (or remove the table)",
                ));
            }
            return Ok(());
        }
        let n = self.alpha_deg.len();
        if n < 2 {
            return Err(Error::config(format!(
                "body.alpha_deg has {n} rows: a table needs at least 2 (columns {COLUMNS})"
            )));
        }
        for (name, c) in [
            ("body.lift_coefficient", &self.lift_coefficient),
            ("body.moment_coefficient", &self.moment_coefficient),
        ] {
            if c.len() != n {
                return Err(Error::config(format!(
                    "{name} has {} values for the {n} angles of body.alpha_deg",
                    c.len()
                )));
            }
        }
        if !self.drag_coefficient.is_empty() && self.drag_coefficient.len() != n {
            return Err(Error::config(format!(
                "body.drag_coefficient has {} values for the {n} angles of body.alpha_deg \
                 (or none: the sphere's drag law)",
                self.drag_coefficient.len()
            )));
        }
        for k in 0..n {
            let row = k + 1;
            let a = self.alpha_deg[k];
            if !(a.is_finite() && (-180.0..=180.0).contains(&a)) {
                return Err(Error::config(format!(
                    "row {row}: body.alpha_deg = {} is invalid: must be finite and within \
                     [-180, 180]",
                    crate::error::number(a)
                )));
            }
            if k > 0 && a <= self.alpha_deg[k - 1] {
                return Err(Error::config(format!(
                    "row {row}: body.alpha_deg = {a} is invalid: the angles must increase \
                     strictly (the row before is {})",
                    self.alpha_deg[k - 1]
                )));
            }
            for (name, c) in [
                ("lift_coefficient", &self.lift_coefficient),
                ("moment_coefficient", &self.moment_coefficient),
            ] {
                if !(c[k].is_finite() && c[k].abs() <= 100.0) {
                    return Err(Error::config(format!(
                        "row {row}: body.{name} = {} is invalid: must be finite and within \
                         [-100, 100]",
                        crate::error::number(c[k])
                    )));
                }
            }
            if let Some(&cd) = self.drag_coefficient.get(k) {
                if !(cd.is_finite() && (0.0..=100.0).contains(&cd)) {
                    return Err(Error::config(format!(
                        "row {row}: body.drag_coefficient = {} is invalid: must be finite \
                         and within [0, 100]",
                        crate::error::number(cd)
                    )));
                }
            }
        }
        Ok(())
    }
}

/// The table in `text` (named `name` in messages): CSV with a header, `#` comments.
///
/// # Errors
/// [`Error::Config`] naming the file and the row for a missing column or a bad cell.
pub fn parse(text: &str, name: &str) -> Result<Body> {
    let bad = |why: String| Error::config(format!("body table {name}: {why}"));
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let columns = crate::input::text::Columns::of(&mut reader).map_err(bad)?;
    let column = |name: &str| columns.find(name);
    let need = |name: &str| {
        column(name).ok_or_else(|| bad(format!("no column {name} (the columns are {COLUMNS})")))
    };
    let (ac, lc, mc, dc) = (
        need("alpha_deg")?,
        need("lift_coefficient")?,
        need("moment_coefficient")?,
        column("drag_coefficient"),
    );
    let mut body = Body {
        shape: Shape::Table,
        ..Body::default()
    };
    for (k, record) in reader.records().enumerate() {
        let row = k + 1;
        let record = record.map_err(|e| bad(format!("row {row}: {e}")))?;
        let cell = |c: usize, name: &str| -> Result<f64> {
            let text = record.get(c).unwrap_or("");
            text.parse::<f64>()
                .map_err(|_| bad(format!("row {row}: {name} = \"{text}\" is not a number")))
        };
        body.alpha_deg.push(cell(ac, "alpha_deg")?);
        body.lift_coefficient.push(cell(lc, "lift_coefficient")?);
        body.moment_coefficient
            .push(cell(mc, "moment_coefficient")?);
        if let Some(dc) = dc {
            body.drag_coefficient.push(cell(dc, "drag_coefficient")?);
        }
    }
    Ok(body)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_table_is_read_with_comments_and_an_optional_drag_column() {
        let b = parse(
            "# illustrative\nalpha_deg,lift_coefficient,moment_coefficient\n-5,0,0.1\n5, 0, -0.1\n",
            "t.csv",
        )
        .unwrap();
        assert_eq!(b.alpha_deg, [-5.0, 5.0]);
        assert!(b.drag_coefficient.is_empty());
        b.validate().unwrap();
    }

    #[test]
    fn bad_tables_name_the_file_row_and_field() {
        let e = parse("alpha_deg,lift_coefficient\n0,0\n", "t.csv").unwrap_err();
        assert!(
            e.to_string().contains("no column moment_coefficient"),
            "{e}"
        );
        let e = parse(
            "alpha_deg,lift_coefficient,moment_coefficient\n0,x,0\n",
            "t.csv",
        )
        .unwrap_err();
        assert!(
            e.to_string()
                .ends_with("body table t.csv: row 1: lift_coefficient = \"x\" is not a number"),
            "{e}"
        );
        let b = parse(
            "alpha_deg,lift_coefficient,moment_coefficient,drag_coefficient\n0,0,0,0.1\n0,0,0,-1\n",
            "t.csv",
        )
        .unwrap();
        let e = b.validate().unwrap_err().to_string();
        assert!(e.contains("row 2: body.alpha_deg = 0 is invalid"), "{e}");
        let mut b2 = b.clone();
        b2.alpha_deg[1] = 1.0;
        let e = b2.validate().unwrap_err().to_string();
        assert!(e.contains("row 2: body.drag_coefficient = -1"), "{e}");
        let mut b3 = b2;
        b3.drag_coefficient[1] = 0.1;
        b3.confluence_point = [0.0, f64::NAN];
        let e = b3.validate().unwrap_err().to_string();
        assert!(e.starts_with("body.confluence_point.z = NaN"), "{e}");
    }
}
