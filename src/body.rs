//! A lifting body: a kite-balloon or a streamlined aerostat described by its wind-tunnel or
//! CFD coefficients, trimmed quasi-statically about its tether's confluence point (the
//! paper's §6 future work: "tethered helikites or streamlined airships, provided their
//! aerodynamic characteristics are obtained").
//!
//! Conventions (the airship convention):
//! - α is the angle of attack of the body's reference axis to the local wind, positive nose
//!   up; the body yaws straight into the wind at its height;
//! - forces are q V^(2/3) C (lift C_L perpendicular to the wind, upward for a horizontal wind;
//!   drag C_D along it), the pitching moment about the centre of volume q V C_M, positive nose
//!   up; q = ½ ρ v², V the envelope volume;
//! - the body is a geometrically scaled shape of equivalent-sphere diameter D = (6V/π)^(1/3):
//!   its volume is the sphere's πD³/6 (so buoyancy, helium and weight are Eqs 9–10 unchanged)
//!   and the points of `confluence_point`, `centre_of_buoyancy`, `centre_of_gravity` are given
//!   in body axes (x forward along the reference axis, z up at α = 0) from the centre of
//!   volume, in units of D;
//! - a table without a drag column keeps the sphere's drag law (Eq 19 on πD²/4) exactly.
//!
//! The coefficients are interpolated **linearly** in α between the table's rows, the same for
//! every output, and never extrapolated: the trim is sought within the table's range only.
//! The trim is the zero of the pitching moment about the confluence point (aerodynamic moment
//! plus the arms of lift, drag, buoyancy and weight; the tether pulls through that point),
//! nearest α = 0 among the statically stable ones (dM/dα < 0); where there is none the body
//! has no stable trim ([`NoTrim`]), never a number from an unstable root.

use serde::{Deserialize, Serialize};
use std::path::PathBuf;

use crate::numerics::root;

/// The body's shape: the paper's sphere or a coefficient table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Shape {
    /// The sphere of paper §3.1: no lift, no moment, the drag curve of Eq 19.
    #[default]
    Sphere,
    /// A body from its coefficients against α.
    Table,
}

/// The body flown (`[body]` in a design TOML). `Default` is the paper's sphere.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct Body {
    /// `sphere` (default) or `table`.
    pub shape: Shape,
    /// The CSV the table was read from (`alpha_deg, lift_coefficient, moment_coefficient[,
    /// drag_coefficient]`), relative to the TOML that names it; recorded, not re-read.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coefficients_file: Option<PathBuf>,
    /// FNV-1a checksum of that file's bytes, as 16 hex digits.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub checksum_fnv1a64: Option<String>,
    /// Angles of attack of the table's rows, strictly increasing within [−180, 180] [deg].
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub alpha_deg: Vec<f64>,
    /// Lift coefficient C_L on V^(2/3) at each angle [-].
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub lift_coefficient: Vec<f64>,
    /// Pitching-moment coefficient C_M on V about the centre of volume at each angle [-].
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub moment_coefficient: Vec<f64>,
    /// Drag coefficient C_D on V^(2/3) at each angle [-]; empty: the sphere's drag law.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub drag_coefficient: Vec<f64>,
    /// The tether's confluence point [x, z] from the centre of volume, in units of D.
    #[serde(skip_serializing_if = "is_origin")]
    pub confluence_point: [f64; 2],
    /// The centre of buoyancy [x, z] from the centre of volume, in units of D.
    #[serde(skip_serializing_if = "is_origin")]
    pub centre_of_buoyancy: [f64; 2],
    /// The centre of gravity of envelope, payload and helium [x, z] from the centre of
    /// volume, in units of D.
    #[serde(skip_serializing_if = "is_origin")]
    pub centre_of_gravity: [f64; 2],
}

fn is_origin(p: &[f64; 2]) -> bool {
    *p == [0.0, 0.0]
}

/// What the trim needs of the balloon at one altitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimInput {
    /// Dynamic pressure q = ½ ρ v² of the wind at the centre [Pa].
    pub dynamic_pressure_pa: f64,
    /// Equivalent-sphere diameter D [m].
    pub diameter_m: f64,
    /// Buoyancy ρ g V (Eq 10) [N].
    pub buoyancy_n: f64,
    /// Weight of envelope, payload and helium (Eq 9) [N].
    pub weight_n: f64,
    /// The sphere's drag (Eq 11), used where the table has no drag column [N].
    pub sphere_drag_n: f64,
}

/// The body in its trim at one altitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trim {
    /// Trim angle of attack [deg].
    pub alpha_deg: f64,
    /// Aerodynamic lift perpendicular to the wind [N].
    pub lift_n: f64,
    /// Aerodynamic drag along the wind [N].
    pub drag_n: f64,
    /// dM/dα at the trim, negative (statically stable) [N·m/deg].
    pub moment_slope_n_m_per_deg: f64,
}

/// No statically stable zero of the pitching moment within the table's angles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoTrim {
    /// The table's first angle [deg].
    pub alpha_min_deg: f64,
    /// The table's last angle [deg].
    pub alpha_max_deg: f64,
}

/// The largest step of α between moment evaluations when looking for its zeros [deg]: the
/// moment is linear × trigonometric on each table piece, so a zero pair closer than this
/// inside one piece would need a curvature no measured table has.
const SCAN_STEP_DEG: f64 = 2.5;

impl Body {
    /// Whether this is the paper's sphere (nothing of a table given).
    pub fn is_sphere(&self) -> bool {
        *self == Body::default()
    }

    /// Whether the body is a coefficient table.
    pub fn is_table(&self) -> bool {
        self.shape == Shape::Table
    }

    /// The table's angle range [deg].
    pub fn alpha_range_deg(&self) -> (f64, f64) {
        (
            self.alpha_deg.first().copied().unwrap_or(0.0),
            self.alpha_deg.last().copied().unwrap_or(0.0),
        )
    }

    /// (C_L, C_M, C_D) at `alpha_deg` by linear interpolation between the table's rows
    /// (C_D `None` without a drag column); `None` outside the table's range (no extrapolation).
    pub fn coefficients_at(&self, alpha_deg: f64) -> Option<(f64, f64, Option<f64>)> {
        let a = &self.alpha_deg;
        let (first, last) = (*a.first()?, *a.last()?);
        if !(first..=last).contains(&alpha_deg) {
            return None;
        }
        let k = a.partition_point(|&x| x <= alpha_deg).clamp(1, a.len() - 1);
        let t = (alpha_deg - a[k - 1]) / (a[k] - a[k - 1]);
        let lerp = |c: &[f64]| c[k - 1] + t * (c[k] - c[k - 1]);
        let drag = (!self.drag_coefficient.is_empty()).then(|| lerp(&self.drag_coefficient));
        Some((
            lerp(&self.lift_coefficient),
            lerp(&self.moment_coefficient),
            drag,
        ))
    }

    /// Lift and drag at `alpha_deg` [N]: q V^(2/3) C_L and q V^(2/3) C_D, or the sphere's
    /// drag without a drag column; `None` outside the table.
    pub fn forces_n(&self, input: &TrimInput, alpha_deg: f64) -> Option<(f64, f64)> {
        let (cl, _, cd) = self.coefficients_at(alpha_deg)?;
        let qa = input.dynamic_pressure_pa * reference_area_m2(input.diameter_m);
        Some((qa * cl, cd.map_or(input.sphere_drag_n, |cd| qa * cd)))
    }

    /// The pitching moment about the confluence point at `alpha_deg`, positive nose up [N·m]:
    /// q V C_M (about the centre of volume) plus the moments of lift and drag (acting at the
    /// centre of volume), buoyancy (at the centre of buoyancy) and weight (at the centre of
    /// gravity) about the confluence point; `None` outside the table.
    ///
    /// In the vertical plane of the wind, x̂ downwind and ẑ up, the nose points upwind: the
    /// body axes are b_x = (−cos α, sin α), b_z = (sin α, cos α), a point (x, z) of the body
    /// lies at r = D [(x − x_P) b_x + (z − z_P) b_z] from the confluence point P, and a force
    /// F there pitches the nose up by r_z F_x − r_x F_z.
    pub fn moment_n_m(&self, input: &TrimInput, alpha_deg: f64) -> Option<f64> {
        let (_, cm, _) = self.coefficients_at(alpha_deg)?;
        let (lift, drag) = self.forces_n(input, alpha_deg)?;
        let d = input.diameter_m;
        let (s, c) = alpha_deg.to_radians().sin_cos();
        let p = self.confluence_point;
        let arm = |q: [f64; 2]| {
            let (dx, dz) = (q[0] - p[0], q[1] - p[1]);
            (d * (-dx * c + dz * s), d * (dx * s + dz * c))
        };
        let nose_up = |r: (f64, f64), fx: f64, fz: f64| r.1 * fx - r.0 * fz;
        let volume = crate::balloon::volume_m3(d);
        Some(
            input.dynamic_pressure_pa * volume * cm
                + nose_up(arm([0.0, 0.0]), drag, lift)
                + nose_up(arm(self.centre_of_buoyancy), 0.0, input.buoyancy_n)
                + nose_up(arm(self.centre_of_gravity), 0.0, -input.weight_n),
        )
    }

    /// The statically stable trim nearest α = 0: the zeros of [`Self::moment_n_m`] where it
    /// falls with α, found on sub-steps of at most 2.5° of each table piece and refined by
    /// Brent to 1e-9°. A moment that vanishes everywhere (still air, no arms) rests at α = 0
    /// (or the table's angle nearest it).
    ///
    /// # Errors
    /// [`NoTrim`] when the moment has no falling zero within the table's range.
    pub fn trim(&self, input: &TrimInput) -> Result<Trim, NoTrim> {
        let (lo, hi) = self.alpha_range_deg();
        let none = NoTrim {
            alpha_min_deg: lo,
            alpha_max_deg: hi,
        };
        let m = |a: f64| self.moment_n_m(input, a).unwrap_or(f64::NAN);
        let mut grid = Vec::new();
        for w in self.alpha_deg.windows(2) {
            let n = ((w[1] - w[0]) / SCAN_STEP_DEG).ceil().max(1.0) as usize;
            grid.extend((0..n).map(|k| w[0] + (w[1] - w[0]) * k as f64 / n as f64));
        }
        grid.push(hi);
        let values: Vec<f64> = grid.iter().map(|&a| m(a)).collect();
        // the scale of a moment here: q V and the arms' D (B + W)
        let scale = input.dynamic_pressure_pa * crate::balloon::volume_m3(input.diameter_m)
            + input.diameter_m * (input.buoyancy_n + input.weight_n);
        if values.iter().all(|v| v.abs() <= 1e-14 * scale) {
            let alpha = 0.0_f64.clamp(lo, hi);
            return Ok(self.trim_at(input, alpha));
        }
        let mut best: Option<f64> = None;
        let mut consider = |a: f64| {
            if best.is_none_or(|b: f64| a.abs() < b.abs()) {
                best = Some(a);
            }
        };
        for k in 0..grid.len() - 1 {
            let (a, b, fa, fb) = (grid[k], grid[k + 1], values[k], values[k + 1]);
            if fa > 0.0 && fb < 0.0 {
                let r = root::brent(|x| Ok::<f64, ()>(m(x)), a, b, 1e-9, 200);
                consider(r.map_or(0.5 * (a + b), |r| r.x));
            } else if fa == 0.0 && (k == 0 || values[k - 1] > 0.0) && fb < 0.0 {
                consider(a);
            }
        }
        if values.last() == Some(&0.0) && values.len() > 1 && values[values.len() - 2] > 0.0 {
            consider(hi);
        }
        let alpha = best.ok_or(none)?;
        Ok(self.trim_at(input, alpha))
    }

    fn trim_at(&self, input: &TrimInput, alpha_deg: f64) -> Trim {
        let (lift_n, drag_n) = self.forces_n(input, alpha_deg).unwrap_or((0.0, 0.0));
        let (lo, hi) = self.alpha_range_deg();
        let h = 1e-4_f64.min(0.5 * (hi - lo).max(1e-9));
        let (a, b) = ((alpha_deg - h).max(lo), (alpha_deg + h).min(hi));
        let slope = if b > a {
            (self.moment_n_m(input, b).unwrap_or(0.0) - self.moment_n_m(input, a).unwrap_or(0.0))
                / (b - a)
        } else {
            0.0
        };
        Trim {
            alpha_deg,
            lift_n,
            drag_n,
            moment_slope_n_m_per_deg: slope,
        }
    }

    /// A short label for outputs: `sphere`, or the table's file and checksum.
    pub fn label(&self) -> String {
        match (&self.shape, &self.coefficients_file) {
            (Shape::Sphere, _) => "sphere".into(),
            (Shape::Table, Some(f)) => format!(
                "table {} (fnv1a64 {})",
                f.display(),
                self.checksum_fnv1a64.as_deref().unwrap_or("-")
            ),
            (Shape::Table, None) => format!("table of {} angles", self.alpha_deg.len()),
        }
    }
}

/// A body as outputs record it: its table's file and checksum, the size of the table and the
/// conventions of its coefficients.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BodyRecord {
    /// The coefficient file as given (absent for a table written into the TOML).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coefficients_file: Option<PathBuf>,
    /// FNV-1a checksum of its bytes.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub checksum_fnv1a64: Option<String>,
    /// The table's angle range [deg].
    pub alpha_range_deg: [f64; 2],
    /// Rows of the table.
    pub rows: usize,
    /// Whether drag comes from the table (false: the sphere's drag law).
    pub drag_from_table: bool,
    /// The confluence point, centres of buoyancy and gravity [x, z] in units of D.
    pub confluence_point: [f64; 2],
    /// Centre of buoyancy [x, z] / D.
    pub centre_of_buoyancy: [f64; 2],
    /// Centre of gravity [x, z] / D.
    pub centre_of_gravity: [f64; 2],
    /// The references: `forces q V^(2/3) C; moment q V C_M about the centre of volume; alpha
    /// linear between rows, never extrapolated; D = (6V/pi)^(1/3)`.
    pub conventions: &'static str,
}

impl Body {
    /// The record of a table body; `None` for the sphere.
    pub fn record(&self) -> Option<BodyRecord> {
        self.is_table().then(|| {
            let (lo, hi) = self.alpha_range_deg();
            BodyRecord {
                coefficients_file: self.coefficients_file.clone(),
                checksum_fnv1a64: self.checksum_fnv1a64.clone(),
                alpha_range_deg: [lo, hi],
                rows: self.alpha_deg.len(),
                drag_from_table: !self.drag_coefficient.is_empty(),
                confluence_point: self.confluence_point,
                centre_of_buoyancy: self.centre_of_buoyancy,
                centre_of_gravity: self.centre_of_gravity,
                conventions: "forces q V^(2/3) C (lift normal to the wind, drag along it); \
                              moment q V C_M about the centre of volume, nose up positive; \
                              alpha linear between rows, never extrapolated; \
                              D = (6V/pi)^(1/3); points in units of D from the centre of volume",
            }
        })
    }
}

/// The reference area of forces V^(2/3) of a body of equivalent diameter `diameter_m` [m²].
pub fn reference_area_m2(diameter_m: f64) -> f64 {
    crate::balloon::volume_m3(diameter_m).powf(2.0 / 3.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn body(alpha: &[f64], cl: &[f64], cm: &[f64], cd: &[f64]) -> Body {
        Body {
            shape: Shape::Table,
            alpha_deg: alpha.to_vec(),
            lift_coefficient: cl.to_vec(),
            moment_coefficient: cm.to_vec(),
            drag_coefficient: cd.to_vec(),
            ..Body::default()
        }
    }

    fn input(q: f64) -> TrimInput {
        TrimInput {
            dynamic_pressure_pa: q,
            diameter_m: 5.0,
            buoyancy_n: 800.0,
            weight_n: 300.0,
            sphere_drag_n: 42.0,
        }
    }

    /// Constant C_L, C_D and C_M = 0.05 − 0.01 α with no arms: trim at 5°, forces in closed
    /// form q V^(2/3) C, the slope q V (−0.01).
    #[test]
    fn constant_coefficients_trim_in_closed_form() {
        let b = body(
            &[-20.0, 0.0, 30.0],
            &[0.4, 0.4, 0.4],
            &[0.25, 0.05, -0.25],
            &[0.1, 0.1, 0.1],
        );
        let i = input(50.0);
        let t = b.trim(&i).unwrap();
        assert!((t.alpha_deg - 5.0).abs() < 1e-8, "{t:?}");
        let qa = 50.0 * crate::balloon::volume_m3(5.0).powf(2.0 / 3.0);
        assert_relative_eq!(t.lift_n, 0.4 * qa, max_relative = 1e-12);
        assert_relative_eq!(t.drag_n, 0.1 * qa, max_relative = 1e-12);
        let qv = 50.0 * crate::balloon::volume_m3(5.0);
        assert_relative_eq!(t.moment_slope_n_m_per_deg, -0.01 * qv, max_relative = 1e-6);
    }

    /// With the confluence point 0.1 D ahead of the centre of volume, the trim balances the
    /// hand-written moment: q V C_M(α) + the lift and drag arms + the buoyancy and weight arms.
    #[test]
    fn trim_balances_a_hand_written_moment() {
        let mut b = body(
            &[-20.0, 0.0, 30.0],
            &[0.4, 0.4, 0.4],
            &[0.25, 0.05, -0.25],
            &[0.1, 0.1, 0.1],
        );
        b.confluence_point = [0.1, -0.3];
        b.centre_of_gravity = [0.0, -0.2];
        let i = input(50.0);
        let t = b.trim(&i).unwrap();
        let a = t.alpha_deg.to_radians();
        let (d, v) = (5.0, crate::balloon::volume_m3(5.0));
        let qa = 50.0 * v.powf(2.0 / 3.0);
        let cm = 0.05 - 0.01 * t.alpha_deg;
        // positions from P in (x downwind, z up): the body point (x, z) − P rotated by α
        let pos = |x: f64, z: f64| {
            let (dx, dz) = (x - 0.1, z + 0.3);
            (
                d * (-dx * a.cos() + dz * a.sin()),
                d * (dx * a.sin() + dz * a.cos()),
            )
        };
        let (cv, cg) = (pos(0.0, 0.0), pos(0.0, -0.2));
        let m = 50.0 * v * cm + (cv.1 * 0.1 * qa - cv.0 * 0.4 * qa) - cv.0 * 800.0 + cg.0 * 300.0;
        assert!(m.abs() < 1e-6 * 50.0 * v, "moment {m} at {t:?}");
        assert!(t.alpha_deg < 5.0 && t.alpha_deg > -20.0, "{t:?}");
        assert!(t.moment_slope_n_m_per_deg < 0.0);
    }

    #[test]
    fn the_sphere_as_a_table_trims_at_zero_with_the_sphere_drag() {
        let b = body(&[-10.0, 10.0], &[0.0, 0.0], &[0.1, -0.1], &[]);
        let t = b.trim(&input(30.0)).unwrap();
        assert!(t.alpha_deg.abs() < 1e-9, "{t:?}");
        assert_eq!(t.lift_n, 0.0);
        assert_eq!(t.drag_n, 42.0);
        // still air, no arms: no moment anywhere, at rest at 0
        let t = b.trim(&input(0.0)).unwrap();
        assert_eq!(t.alpha_deg, 0.0);
    }

    #[test]
    fn a_rising_moment_or_a_zero_beyond_the_table_has_no_stable_trim() {
        // unstable: the moment rises through zero
        let b = body(&[-10.0, 10.0], &[0.0, 0.0], &[-0.1, 0.1], &[]);
        assert_eq!(
            b.trim(&input(30.0)),
            Err(NoTrim {
                alpha_min_deg: -10.0,
                alpha_max_deg: 10.0
            })
        );
        // stable slope, but its zero at 15° lies beyond the table: no extrapolation
        let b = body(&[-10.0, 10.0], &[0.0, 0.0], &[0.25, 0.05], &[]);
        assert!(b.trim(&input(30.0)).is_err());
        assert_eq!(b.coefficients_at(10.000001), None);
        assert_eq!(b.coefficients_at(-10.0), Some((0.0, 0.25, None)));
    }

    #[test]
    fn of_the_stable_trims_the_one_nearest_zero_is_taken() {
        // falling zeros at −15° and +6°, a rising (unstable) one at −5°, nearer than both
        let b = body(
            &[-20.0, -10.0, 0.0, 10.0, 20.0],
            &[0.0; 5],
            &[0.1, -0.1, 0.1, -0.1, -0.2],
            &[],
        );
        let mut b6 = b.clone();
        b6.moment_coefficient[2] = 0.12;
        b6.moment_coefficient[3] = -0.08;
        let t = b6.trim(&input(10.0)).unwrap();
        assert!((t.alpha_deg - 6.0).abs() < 1e-8, "{t:?}");
        // without the +6° zero (the moment falls from 0 only below zero) the −15° one
        let mut b15 = b;
        b15.moment_coefficient[2] = -0.05;
        b15.moment_coefficient[1] = -0.1;
        b15.moment_coefficient[3] = -0.1;
        let t = b15.trim(&input(10.0)).unwrap();
        assert!((t.alpha_deg + 15.0).abs() < 1e-8, "{t:?}");
    }

    #[test]
    fn interpolation_is_linear_between_rows() {
        let b = body(&[0.0, 10.0], &[0.0, 1.0], &[0.0, -1.0], &[0.1, 0.3]);
        let (cl, cm, cd) = b.coefficients_at(2.5).unwrap();
        assert_relative_eq!(cl, 0.25, max_relative = 1e-15);
        assert_relative_eq!(cm, -0.25, max_relative = 1e-15);
        assert_relative_eq!(cd.unwrap(), 0.15, max_relative = 1e-15);
    }
}
