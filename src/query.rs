//! Inverse design on the database: given any two of diameter D, released length L, drift X and
//! altitude H, find the other two (paper §5.2), refined on the forward model so that answers
//! are not limited by the grid spacing.
//!
//! - **X\* and H\*** (the main case): the isolines X(D, u) = X\* and H(D, u) = H\* of the
//!   database grid (marching squares, the `contour` crate, with its half-cell origin and its
//!   border rings split into open polylines) are intersected; each intersection seeds a Brent
//!   root in D of X(D, H\*) − X\*, where one continuous march with the balloon at H\* gives X and
//!   L at once, so the refined design hits H\* exactly and X\* to the root tolerance. Several
//!   intersections → all, sorted by tether length. The isolines are only extracted in windows
//!   around the cells where both X − X\* and H − H\* change sign (found by a binary search per
//!   column, X and H rising with u), the only cells where they can cross. None (or none within
//!   the constraints) → the nearest feasible design: the closest grid cell by the metric (brute
//!   force over the whole grid), refined on the model along the boundary it lies on (the maxima
//!   curve L = L_max(D), each H_max root started from the database's maxima row, or a diameter
//!   bound; argmin's Brent minimiser started on the parabola through the grid's distances) or,
//!   with stress, safety-factor or length limits, inside (argmin's Nelder–Mead); a refinement
//!   is kept only if it is feasible and closer.
//! - **D and X\* or H\***: a root on the ascent path of that balloon (Brent in H); out of reach →
//!   the nearest end (usually L_max).
//! - **L and X\* or H\***: the grid diameters that reach L bracket a Brent root in D on the model
//!   (with H\*: L(D, H\*) = L, one march per step; with X\*: each step a Brent root in H of
//!   L(H) = L bracketed from the grid). Below the first column that reaches L lies the edge
//!   L_max(D) = L (Brent on L_max(D)); between it and that column there may be a root, and it is
//!   where the nearest lies when the target is beyond the small-balloon end. No sign change →
//!   the nearest: an end of the line, or a Brent minimisation between grid diameters.
//! - **D and L**: a forward evaluation.
//!
//! Constraints (maximum stress, minimum safety factor, maximum diameter, maximum length) make a
//! design infeasible. In the X\*/H\* case they shape the nearest-feasible search. In the 1-D
//! cases the length and diameter limits bound the line; a stress or safety-factor limit (one
//! stress limit: the safety factor's is the failure strength over it) that the free answer
//! breaks is searched along the line (33 altitudes of the ascent for D; for L the L_max edge and
//! the grid diameters): a root between feasible samples, else the nearest of the best feasible
//! sample and the points where the stress meets the limit. Only D and L both given, with
//! nothing to move, make a violation an error.
//!
//! Accuracy: exact answers reproduce their targets to the root tolerance (≪ 1 mm); a nearest
//! answer on the maxima curve carries a few mm of noise, and its place along the curve about
//! 1e-3 m in D: L_max and X there are ill-conditioned where the tether meets the ground
//! tangentially (near touchdown h ≈ (L − s)²/2R, so an integrator error δh in height moves the
//! touchdown by √(2R δh)), and the distance is flat along the curve.

use serde::Serialize;

use crate::ascent::{self, Reach};
use crate::config::Config;
use crate::continuum::march_continuous;
use crate::error::{Error, Result};
use crate::model::Model;
use crate::numerics::recent::Recent;
use crate::numerics::root;
use crate::store::DesignTable;
use crate::tether::{March, TetherSolution};
use crate::Method;

/// A design is exact when it reproduces each target to this [m].
pub const EXACT_TOLERANCE_M: f64 = 0.01;

/// Limits a design must respect.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Constraints {
    /// Largest tether stress [Pa].
    pub max_stress_pa: Option<f64>,
    /// Smallest safety factor [-].
    pub min_safety_factor: Option<f64>,
    /// Largest balloon diameter [m].
    pub max_diameter_m: Option<f64>,
    /// Largest released length [m].
    pub max_length_m: Option<f64>,
}

/// How "nearest" is measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Metric {
    /// Euclidean distance in metres.
    #[default]
    Euclidean,
    /// Each quantity relative to its target.
    Relative,
}

/// What is asked: exactly two of the four given.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Target {
    /// Target drift X\* [m].
    pub drift_m: Option<f64>,
    /// Target altitude H\* [m above ground].
    pub altitude_m: Option<f64>,
    /// Given diameter D [m].
    pub diameter_m: Option<f64>,
    /// Given released length L [m].
    pub tether_length_m: Option<f64>,
}

/// A question.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Query {
    /// Targets and given values.
    pub target: Target,
    /// Limits.
    pub constraints: Constraints,
    /// Distance measure for the nearest design.
    pub metric: Metric,
}

/// Exact or only nearest.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// Every target met to [`EXACT_TOLERANCE_M`].
    Exact,
    /// No design meets the targets: the closest feasible one.
    Nearest,
}

impl Status {
    /// Exact if a design misses its targets by at most [`EXACT_TOLERANCE_M`], else nearest.
    fn of_miss(miss_m: f64) -> Self {
        if miss_m.abs() <= EXACT_TOLERANCE_M {
            Self::Exact
        } else {
            Self::Nearest
        }
    }
}

/// One design.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Solution {
    /// Balloon diameter [m].
    pub diameter_m: f64,
    /// Released length [m].
    pub tether_length_m: f64,
    /// Drift [m].
    pub drift_m: f64,
    /// Altitude [m above ground].
    pub altitude_m: f64,
    /// Euclidean distance of the given quantities from their targets [m].
    pub distance_m: f64,
    /// Tension at the balloon [N].
    pub tension_top_n: f64,
    /// Largest tether stress [Pa].
    pub stress_max_pa: f64,
    /// Safety factor [-].
    pub safety_factor: f64,
    /// Model evaluations spent refining it.
    pub refine_iterations: u64,
}

/// The answer to a query.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Answer {
    /// Exact or nearest.
    pub status: Status,
    /// Designs, the primary one first.
    pub solutions: Vec<Solution>,
    /// The question.
    pub target: Target,
}

fn invalid(field: &str, value: f64, expected: &str) -> Error {
    Error::InvalidParameter {
        field: field.into(),
        value,
        expected: expected.into(),
    }
}

impl Query {
    /// Check the question: exactly two of the four, each finite and in range.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the offending input.
    pub fn validate(&self) -> Result<()> {
        let t = &self.target;
        let given = [t.drift_m, t.altitude_m, t.diameter_m, t.tether_length_m]
            .iter()
            .filter(|v| v.is_some())
            .count();
        if given != 2 {
            return Err(invalid(
                "query",
                given as f64,
                "exactly two of drift_m, altitude_m, diameter_m, tether_length_m (got that many)",
            ));
        }
        for (name, v, positive) in [
            ("drift_m", t.drift_m, false),
            ("altitude_m", t.altitude_m, true),
            ("diameter_m", t.diameter_m, true),
            ("tether_length_m", t.tether_length_m, false),
        ] {
            if let Some(v) = v {
                if positive {
                    crate::error::positive(name, v)?
                } else {
                    crate::error::non_negative(name, v)?
                }
            }
        }
        let c = &self.constraints;
        for (name, v) in [
            ("max_stress_pa", c.max_stress_pa),
            ("min_safety_factor", c.min_safety_factor),
            ("max_diameter_m", c.max_diameter_m),
            ("max_length_m", c.max_length_m),
        ] {
            if let Some(v) = v {
                crate::error::positive(name, v)?;
            }
        }
        Ok(())
    }
}

/// The query engine: a database and the parameters it was built with.
pub struct Engine<'a> {
    table: &'a DesignTable,
    config: &'a Config,
    /// X and H in the contour crate's layout (values[j·n_d + i]), made once.
    contour_grids: [Vec<f64>; 2],
    /// Per diameter: X and H finite and non-decreasing in u (true of every design the model
    /// produces; a column where it fails is scanned cell by cell instead).
    rising: Vec<bool>,
}

/// A polyline in (D, u).
pub type Polyline = Vec<(f64, f64)>;

/// A line segment in (D, u).
type Segment = ((f64, f64), (f64, f64));

/// The two gridded columns the isolines are drawn from, in `contour_grids` order.
const GRID_COLUMNS: [&str; 2] = ["drift_m", "altitude_m"];

/// A rectangle of grid samples, diameters `i0..=i1` by length fractions `j0..=j1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Window {
    i0: usize,
    i1: usize,
    j0: usize,
    j1: usize,
}

impl<'a> Engine<'a> {
    /// An engine over `table`, whose parameters must be `config` (see
    /// [`crate::store::check_matches`]).
    pub fn new(table: &'a DesignTable, config: &'a Config) -> Self {
        let (nx, ny) = (table.diameters.len(), table.n_u());
        let transpose = |name: &str| {
            let v = table.column(name);
            let mut out = vec![f64::NAN; nx * ny];
            if v.len() == nx * ny {
                for i in 0..nx {
                    for j in 0..ny {
                        out[j * nx + i] = v[i * ny + j];
                    }
                }
            }
            out
        };
        let rising = (0..nx)
            .map(|i| {
                GRID_COLUMNS.iter().all(|name| {
                    let v = table.column(name);
                    v.len() == nx * ny
                        && v[i * ny..(i + 1) * ny]
                            .windows(2)
                            .all(|w| w[0].is_finite() && w[1].is_finite() && w[0] <= w[1])
                })
            })
            .collect();
        Self {
            table,
            config,
            rising,
            contour_grids: GRID_COLUMNS.map(transpose),
        }
    }

    fn model(&self, d: f64) -> Result<Model> {
        let c = self.config.with_diameter_m(d);
        Model::new(&c)
    }

    /// H_max at diameter `d` interpolated along the database's maxima row (u = 1), quadratic
    /// through the three nearest columns; None outside the grid or next to a failed column.
    fn max_altitude_hint(&self, d: f64) -> Option<f64> {
        let t = self.table;
        let (nx, ny) = (t.diameters.len(), t.n_u());
        let hs = t.column("altitude_m");
        if nx < 3 || hs.len() != nx * ny {
            return None;
        }
        let p = (d - t.diameters[0]) / self.grid_step();
        if !(-0.5..=nx as f64 - 0.5).contains(&p) {
            return None;
        }
        let i = (p.round() as usize).clamp(1, nx - 2);
        let top = |k: usize| t.ok[t.top_index(k)].then(|| hs[t.top_index(k)]);
        let (a, b, c) = (top(i - 1)?, top(i)?, top(i + 1)?);
        let s = p - i as f64;
        Some(b + 0.5 * s * (c - a) + 0.5 * s * s * (c - 2.0 * b + a))
    }

    /// What balloon `m` reaches (its H_max root started from the maxima row), or None if it
    /// does not fly.
    fn reach(&self, m: &Model) -> Option<Reach> {
        let hint = self.max_altitude_hint(m.diameter_m());
        ascent::reach_near(m, Method::Continuous, hint).ok()
    }

    fn grid_step(&self) -> f64 {
        self.table.meta.grid.d_step_m
    }

    fn d_range(&self, q: &Query) -> (f64, f64) {
        let g = &self.table.meta.grid;
        let hi = q
            .constraints
            .max_diameter_m
            .map_or(g.d_max_m, |m| m.min(g.d_max_m));
        (g.d_min_m, hi)
    }

    /// The largest tether stress of `s` [Pa].
    fn stress_pa(&self, s: &TetherSolution) -> f64 {
        s.tension_max_n / self.config.tether.area_m2()
    }

    fn solution(&self, d: f64, s: &TetherSolution, q: &Query, iterations: u64) -> Solution {
        let stress = self.stress_pa(s);
        let mut sol = Solution {
            diameter_m: d,
            tether_length_m: s.released_length_m,
            drift_m: s.drift_m,
            altitude_m: s.altitude_m,
            distance_m: 0.0,
            tension_top_n: s.tension_top_n,
            stress_max_pa: stress,
            safety_factor: self.config.tether.failure_strength_pa / stress,
            refine_iterations: iterations,
        };
        sol.distance_m = distance(&q.target, &sol);
        sol
    }

    fn feasible(&self, s: &Solution, q: &Query) -> bool {
        let c = &q.constraints;
        c.max_stress_pa.is_none_or(|m| s.stress_max_pa <= m)
            && c.min_safety_factor.is_none_or(|m| s.safety_factor >= m)
            && c.max_diameter_m.is_none_or(|m| s.diameter_m <= m + 1e-12)
            && c.max_length_m.is_none_or(|m| s.tether_length_m <= m + 1e-9)
    }

    /// Answer `q`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a malformed query, [`Error::LengthBeyondMax`] for a D and
    /// L that do not fit, a constraint violation in a 1-D query, or a solver failure.
    pub fn answer(&self, q: &Query) -> Result<Answer> {
        q.validate()?;
        let t = q.target;
        let (status, solutions) = match (t.drift_m, t.altitude_m, t.diameter_m, t.tether_length_m) {
            (Some(x), Some(h), None, None) => self.drift_and_altitude(q, x, h)?,
            (x, h, Some(d), None) => {
                let free = self.given_diameter(q, d, x, h)?;
                if free.1.iter().all(|s| self.feasible(s, q)) {
                    free
                } else {
                    self.diameter_line_limited(q, d, x, h)?
                }
            }
            (x, h, None, Some(l)) => {
                let free = self.given_length(q, l, x, h)?;
                if free.1.iter().all(|s| self.feasible(s, q)) {
                    free
                } else {
                    self.length_line_limited(q, l, x, h)?
                }
            }
            (None, None, Some(d), Some(l)) => {
                let m = self.model(d)?;
                let s = ascent::profile(&m, Method::Continuous, l, ascent::Lookup::Root, 0.0)?;
                (Status::Exact, vec![self.solution(d, &s, q, 0)])
            }
            _ => {
                return Err(invalid(
                    "query",
                    f64::NAN,
                    "two of drift_m, altitude_m, diameter_m, tether_length_m",
                ))
            }
        };
        for s in &solutions {
            if !self.feasible(s, q) {
                return Err(invalid(
                    "constraints",
                    s.stress_max_pa,
                    "met by the given design (its stress or safety factor violates the limits; relax --max-stress-pa / --min-safety-factor)",
                ));
            }
        }
        Ok(Answer {
            status,
            solutions,
            target: t,
        })
    }

    // ---- X* and H* ------------------------------------------------------------------------

    /// The isolines `column` = `level` of the database grid as open polylines in (D, u)
    /// (`column`: `drift_m` or `altitude_m`).
    ///
    /// # Errors
    /// [`Error::NoConvergence`] if the contour extraction fails.
    pub fn isolines(&self, column: &str, level: f64) -> Result<Vec<Polyline>> {
        let (nx, ny) = (self.table.diameters.len(), self.table.n_u());
        if nx < 2 || ny < 2 {
            return Ok(Vec::new());
        }
        let all = Window {
            i0: 0,
            i1: nx - 1,
            j0: 0,
            j1: ny - 1,
        };
        self.isolines_in(usize::from(column == "altitude_m"), level, all)
    }

    /// The isolines of grid `which` (0 = X, 1 = H) = `level` over the samples of `w` only, as
    /// open polylines in (D, u). Inside the window the marching-squares segments are those of
    /// the whole grid; the ring closures through the window's padded border are removed.
    fn isolines_in(&self, which: usize, level: f64, w: Window) -> Result<Vec<Polyline>> {
        let t = self.table;
        let nx = t.diameters.len();
        let (wx, wy) = (w.i1 - w.i0 + 1, w.j1 - w.j0 + 1);
        if wx < 2 || wy < 2 {
            return Ok(Vec::new());
        }
        // contour wants values[j·nx + i], i along x (D), j along y (u)
        let grid = &self.contour_grids[which];
        let mut values = Vec::with_capacity(wx * wy);
        for j in w.j0..=w.j1 {
            values.extend_from_slice(&grid[j * nx + w.i0..=j * nx + w.i1]);
        }
        let (dx, dy) = (self.grid_step(), 1.0 / (t.n_u() - 1) as f64);
        let (x0, y0) = (t.diameters[w.i0], w.j0 as f64 * dy);
        // d3 convention: sample i sits at i + 0.5 → shift the origin by half a cell
        let builder = contour::ContourBuilder::new(wx, wy, false)
            .x_origin(x0 - 0.5 * dx)
            .y_origin(y0 - 0.5 * dy)
            .x_step(dx)
            .y_step(dy);
        let lines = builder
            .lines(&values, &[level])
            .map_err(|e| Error::NoConvergence {
                what: format!("isoline {} = {level}", GRID_COLUMNS[which]),
                detail: format!("{e:?}"),
            })?;
        let (xa, xb) = (x0 - 0.49 * dx, x0 + (wx as f64 - 0.51) * dx);
        let (ya, yb) = (y0 - 0.49 * dy, y0 + (wy as f64 - 0.51) * dy);
        let on_border = |x: f64, y: f64| x < xa || x > xb || y < ya || y > yb;
        let mut out = Vec::new();
        for line in &lines {
            for ring in &line.geometry().0 {
                // split the closed ring at the padded border into open polylines
                let mut current: Polyline = Vec::new();
                for c in &ring.0 {
                    if on_border(c.x, c.y) {
                        if current.len() > 1 {
                            out.push(std::mem::take(&mut current));
                        }
                        current.clear();
                    } else {
                        current.push((c.x, c.y));
                    }
                }
                if current.len() > 1 {
                    out.push(current);
                }
            }
        }
        Ok(out)
    }

    /// Windows of the grid, one sample wider than the cells they cover, that hold every cell
    /// where both X − X\* and H − H\* change sign: the only cells where the two isolines can
    /// cross. Columns closer than three cells share a window.
    fn crossing_windows(&self, x: f64, h: f64) -> Vec<Window> {
        let t = self.table;
        let (nx, ny) = (t.diameters.len(), t.n_u());
        let (xs, hs) = (t.column("drift_m"), t.column("altitude_m"));
        if nx < 2 || ny < 2 || xs.len() != nx * ny || hs.len() != nx * ny {
            return Vec::new();
        }
        let column = |v: &'a [f64], i: usize| &v[i * ny..(i + 1) * ny];
        // Cells j of the column pair (i, i + 1) where `v` − `level` changes sign: for columns
        // that rise with u, those between the two columns' first samples at or above the level
        // (a binary search each); for any other column pair, a scan of its cells (NaN counts as
        // below, as in contour).
        let straddling = |v: &'a [f64], level: f64, i: usize| -> Option<(usize, usize)> {
            let (a, b) = (column(v, i), column(v, i + 1));
            if self.rising[i] && self.rising[i + 1] {
                let (pa, pb) = (
                    a.partition_point(|&s| s < level),
                    b.partition_point(|&s| s < level),
                );
                let lo = pa.min(pb).max(1) - 1;
                let hi = (pa.max(pb).max(1) - 1).min(ny - 2);
                return (pa.min(pb) < ny && pa.max(pb) > 0 && lo <= hi).then_some((lo, hi));
            }
            let above = |s: f64| s >= level;
            let cells = (0..ny - 1).filter(|&j| {
                let c = [above(a[j]), above(a[j + 1]), above(b[j]), above(b[j + 1])];
                c.iter().any(|&y| y) && !c.iter().all(|&y| y)
            });
            let mut range: Option<(usize, usize)> = None;
            for j in cells {
                range = Some(range.map_or((j, j), |(lo, _)| (lo, j)));
            }
            range
        };
        let mut windows: Vec<Window> = Vec::new();
        for i in 0..nx - 1 {
            let (Some(cx), Some(ch)) = (straddling(xs, x, i), straddling(hs, h, i)) else {
                continue;
            };
            // both isolines pass this column pair; the window covers both cell ranges
            if cx.0.max(ch.0) > cx.1.min(ch.1) {
                continue; // in different cells: they cannot cross here
            }
            let cell = Window {
                i0: i.saturating_sub(1),
                i1: (i + 2).min(nx - 1),
                j0: cx.0.max(ch.0).saturating_sub(1),
                j1: (cx.1.min(ch.1) + 2).min(ny - 1),
            };
            match windows.last_mut() {
                Some(last) if cell.i0 <= last.i1 + 1 => {
                    last.i1 = cell.i1;
                    last.j0 = last.j0.min(cell.j0);
                    last.j1 = last.j1.max(cell.j1);
                }
                _ => windows.push(cell),
            }
        }
        windows
    }

    /// Intersections of the X = X\* and H = H\* isolines in (D, u).
    ///
    /// # Errors
    /// [`Error::NoConvergence`] if the contour extraction fails.
    pub fn isoline_intersections(&self, x: f64, h: f64) -> Result<Vec<(f64, f64)>> {
        let mut points = Vec::new();
        for w in self.crossing_windows(x, h) {
            let (xs, hs) = (self.isolines_in(0, x, w)?, self.isolines_in(1, h, w)?);
            self.intersect(&xs, &hs, &mut points);
        }
        points.sort_by(|p, q| p.0.total_cmp(&q.0));
        points.dedup_by(|p, q| (p.0 - q.0).abs() < 1e-9 && (p.1 - q.1).abs() < 1e-9);
        Ok(points)
    }

    /// Add the crossings of the polylines `xs` and `hs` to `points`.
    fn intersect(&self, xs: &[Polyline], hs: &[Polyline], points: &mut Vec<(f64, f64)>) {
        // Marching-squares segments stay inside one grid cell: bucket the H segments by the
        // column of their left end and test each X segment against its own and the
        // neighbouring columns only.
        let (d0, dd) = (self.table.diameters[0], self.grid_step());
        let column = |p: (f64, f64), q: (f64, f64)| {
            ((p.0.min(q.0) - d0) / dd + 1.0).floor().max(0.0) as usize
        };
        let n_cols = self.table.diameters.len() + 2;
        let mut buckets: Vec<Vec<Segment>> = vec![Vec::new(); n_cols];
        for line in hs {
            for w in line.windows(2) {
                buckets[column(w[0], w[1]).min(n_cols - 1)].push((w[0], w[1]));
            }
        }
        for line in xs {
            for w in line.windows(2) {
                let c = column(w[0], w[1]).min(n_cols - 1);
                for bucket in &buckets[c.saturating_sub(1)..(c + 2).min(n_cols)] {
                    for &(r0, r1) in bucket {
                        if let Some(p) = segment_intersection(w[0], w[1], r0, r1) {
                            points.push(p);
                        }
                    }
                }
            }
        }
    }

    /// The tether below balloon D at altitude H, if it reaches the ground.
    fn at_altitude(&self, d: f64, h: f64) -> Result<Option<TetherSolution>> {
        let m = self.model(d)?;
        if ascent::check_flies(&m).is_err() {
            return Ok(None);
        }
        match march_continuous(&m, h, 0.0) {
            Ok(March::Grounded(s)) => Ok(Some(s)),
            Ok(March::Infeasible(_)) | Err(Error::AltitudeOutOfRange { .. }) => Ok(None),
            Err(e) => Err(e),
        }
    }

    fn drift_and_altitude(&self, q: &Query, x: f64, h: f64) -> Result<(Status, Vec<Solution>)> {
        let mut found: Vec<Solution> = Vec::new();
        let seeds: Vec<f64> = self
            .isoline_intersections(x, h)?
            .into_iter()
            .map(|p| p.0)
            .collect();
        self.refine_seeds(q, x, h, &seeds, &mut found)?;
        if found.is_empty() {
            // Fallback: the sign changes of X − X* along H = H* between grid columns.
            let seeds = self.column_seeds(x, h);
            self.refine_seeds(q, x, h, &seeds, &mut found)?;
        }
        found.retain(|s| self.feasible(s, q));
        found.sort_by(|a, b| a.tether_length_m.total_cmp(&b.tether_length_m));
        if !found.is_empty() {
            return Ok((Status::Exact, found));
        }
        Ok((Status::Nearest, vec![self.nearest(q, x, h)?]))
    }

    /// Diameters between grid columns where X − X* changes sign along H = H* (X interpolated
    /// in u at the H* crossing of each column).
    fn column_seeds(&self, x: f64, h: f64) -> Vec<f64> {
        let t = self.table;
        let n_u = t.n_u();
        let (xs, hs) = (t.column("drift_m"), t.column("altitude_m"));
        let at = |i: usize| -> Option<f64> {
            let col = |j: usize| (hs[i * n_u + j], xs[i * n_u + j]);
            let crossing = |j: usize| {
                let ((h0, x0), (h1, x1)) = (col(j), col(j + 1));
                (h0 <= h && h <= h1 && h1 > h0).then(|| x0 + (x1 - x0) * (h - h0) / (h1 - h0) - x)
            };
            if self.rising[i] {
                // the first sample above H* ends the one cell that can hold it
                let p = hs[i * n_u..(i + 1) * n_u].partition_point(|&v| v <= h);
                return (1..n_u).contains(&p).then(|| crossing(p - 1)).flatten();
            }
            (0..n_u - 1).find_map(crossing)
        };
        let values: Vec<Option<f64>> = (0..t.diameters.len()).map(at).collect();
        values
            .windows(2)
            .enumerate()
            .filter_map(|(i, w)| match (w[0], w[1]) {
                (Some(a), Some(b)) if a * b <= 0.0 => {
                    Some(0.5 * (t.diameters[i] + t.diameters[i + 1]))
                }
                // H* becomes reachable between these columns: a root sits at the edge if X − X*
                // on the maxima curve (u = 1 row) where H_max = H* has the other sign
                (None, Some(v)) | (Some(v), None) => {
                    let top = |k: usize| (hs[t.top_index(k)], xs[t.top_index(k)]);
                    let ((h0, x0), (h1, x1)) = (top(i), top(i + 1));
                    let edge = if h1 != h0 {
                        x0 + (x1 - x0) * ((h - h0) / (h1 - h0)).clamp(0.0, 1.0)
                    } else {
                        x0
                    } - x;
                    (edge * v <= 0.0).then_some(if w[0].is_none() {
                        t.diameters[i + 1]
                    } else {
                        t.diameters[i]
                    })
                }
                _ => None,
            })
            .collect()
    }

    /// Refine each seed diameter by a Brent root in D of X(D, H*) − X*, adding the exact
    /// designs to `found` (once each).
    fn refine_seeds(
        &self,
        q: &Query,
        x: f64,
        h: f64,
        seeds: &[f64],
        found: &mut Vec<Solution>,
    ) -> Result<()> {
        let (d_lo, d_hi) = (self.table.meta.grid.d_min_m, self.table.meta.grid.d_max_m);
        let step = self.grid_step();
        for &dc in seeds {
            let recent = Recent::default();
            let at = |d: f64| recent.get(d, |d| self.at_altitude(d, h));
            let g = |d: f64| -> Result<f64> {
                Ok(match at(d)? {
                    Some(s) => s.drift_m - x,
                    None => f64::NAN,
                })
            };
            // Bracket around the grid estimate (good to a small part of a cell), inside the range
            // where H* is reachable. Where the isolines cross at a shallow angle (short tethers)
            // the estimate can be many cells off, so the bracket widens geometrically (each try
            // is two marches).
            // The last feasible point between an infeasible `bad` and a feasible `good` end
            // (H* just reachable), by bisection on feasibility.
            let boundary = |mut bad: f64, mut good: f64| -> Result<(f64, f64)> {
                let mut g_good = g(good)?;
                for _ in 0..24 {
                    let mid = 0.5 * (bad + good);
                    let gm = g(mid)?;
                    if gm.is_finite() {
                        (good, g_good) = (mid, gm);
                    } else {
                        bad = mid;
                    }
                }
                Ok((good, g_good))
            };
            let mut bracket = None;
            let mut w = 0.25;
            while bracket.is_none() && w * step <= 4.0 * (d_hi - d_lo) {
                let (mut a, mut b) = ((dc - w * step).max(d_lo), (dc + w * step).min(d_hi));
                let (mut ga, mut gb) = (g(a)?, g(b)?);
                if !ga.is_finite() && gb.is_finite() {
                    (a, ga) = boundary(a, b)?;
                } else if ga.is_finite() && !gb.is_finite() {
                    (b, gb) = boundary(b, a)?;
                }
                if ga.is_finite() && gb.is_finite() && ga * gb <= 0.0 {
                    bracket = Some((a, b));
                }
                w *= 4.0;
            }
            let Some((a, b)) = bracket else { continue };
            let r = root::brent(
                |d| g(d).map(|v| if v.is_finite() { v } else { 1e12 }),
                a,
                b,
                1e-10,
                100,
            )
            .map_err(|e| match e {
                root::RootError::Function(inner) => inner,
                other => Error::NoConvergence {
                    what: "drift root in D".into(),
                    detail: format!("{other:?}"),
                },
            })?;
            if let Some(s) = at(r.x)? {
                let sol = self.solution(r.x, &s, q, recent.evaluations());
                if sol.distance_m <= EXACT_TOLERANCE_M
                    && !found
                        .iter()
                        .any(|f| (f.diameter_m - sol.diameter_m).abs() < 1e-6)
                {
                    found.push(sol);
                }
            }
        }
        Ok(())
    }

    /// The feasible design closest to (X\*, H\*): grid brute force, then model refinement.
    fn nearest(&self, q: &Query, x: f64, h: f64) -> Result<Solution> {
        let t = self.table;
        let n_u = t.n_u();
        let (d_lo, d_hi) = self.d_range(q);
        let (xs, hs, ls) = (
            t.column("drift_m"),
            t.column("altitude_m"),
            &t.tether_length_m,
        );
        let (stress, sf) = (t.column("stress_max_pa"), t.column("safety_factor"));
        let c = &q.constraints;
        let (wx, wh) = weights(x, h, q.metric);
        let metric = |xv: f64, hv: f64| wx * (xv - x).powi(2) + wh * (hv - h).powi(2);
        let limited =
            c.max_stress_pa.is_some() || c.min_safety_factor.is_some() || c.max_length_m.is_some();
        let mut best: Option<(usize, usize, f64)> = None;
        for (i, &d) in t.diameters.iter().enumerate() {
            if d > d_hi + 1e-12 || d < d_lo - 1e-12 {
                continue;
            }
            let column = i * n_u..(i + 1) * n_u;
            let (cx, ch, cok) = (&xs[column.clone()], &hs[column.clone()], &t.ok[column]);
            for j in 0..n_u {
                let k = i * n_u + j;
                let ok = cok[j]
                    && (!limited
                        || (c.max_stress_pa.is_none_or(|m| stress[k] <= m)
                            && c.min_safety_factor.is_none_or(|m| sf[k] >= m)
                            && c.max_length_m.is_none_or(|m| ls[k] <= m)));
                let dist = metric(cx[j], ch[j]);
                if ok && best.is_none_or(|b| dist < b.2) {
                    best = Some((i, j, dist));
                }
            }
        }
        let (bi, bj, _) = best.ok_or_else(|| {
            invalid(
                "constraints",
                f64::NAN,
                "met by at least one design in the database",
            )
        })?;
        // The grid cell itself, on the model (grid values are model values).
        let cell_d = t.diameters[bi];
        let cell = self
            .at_altitude(cell_d, hs[bi * n_u + bj])?
            .map(|s| self.solution(cell_d, &s, q, 1));
        let score = |s: &Solution| metric(s.drift_m, s.altitude_m);
        let mut chosen = cell;
        let step = self.grid_step();
        let (da, db) = ((cell_d - step).max(d_lo), (cell_d + step).min(d_hi));
        // the best cell's neighbouring rows and their altitudes
        let (j0, j1) = (bj.saturating_sub(1), (bj + 1).min(n_u - 1));
        let (ha, hb) = (hs[bi * n_u + j0], hs[bi * n_u + j1]);
        // Without stress, safety-factor or length limits the feasible set is the (D, L) box
        // under the maxima curve, and a smooth distance has its minimum on that boundary:
        // refine along the edge the best cell lies on (1-D Brent); otherwise in 2-D.
        let d_edge = if cell_d + step > d_hi + 1e-12 {
            Some(d_hi)
        } else if cell_d - step < d_lo - 1e-12 {
            Some(d_lo)
        } else {
            None
        };
        let refined: Option<Solution> = if bj == n_u - 1 && c.max_length_m.is_none() {
            // On the maxima curve: minimise along D with L = L_max(D), each H_max root started
            // from the database's maxima row.
            let recent = Recent::default();
            let top = |d: f64| recent.get(d, |d| Ok(self.reach(&self.model(d)?)));
            let f = |d: f64| -> Result<f64> {
                Ok(match top(d)? {
                    Some(r) => metric(r.top_solution.drift_m, r.top_solution.altitude_m),
                    None => 1e30,
                })
            };
            // Started on the parabola through the maxima row's distances. L_max and X_max
            // carry mm of noise (the tether meets the ground tangentially, see the module
            // doc), so a tolerance of 1e-4 m in D, which costs < 1e-5 m of distance, is enough.
            let guess = (bi > 0 && bi + 1 < t.diameters.len())
                .then(|| {
                    let p = |i: usize| {
                        let k = t.top_index(i);
                        (t.diameters[i], metric(xs[k], hs[k]))
                    };
                    parabola_vertex([p(bi - 1), p(bi), p(bi + 1)])
                })
                .flatten();
            match root::brent_minimum_near(f, da, db, guess, 0.3 * step, 1e-4, 100) {
                Ok(mn) => top(mn.x)?
                    .map(|r| self.solution(mn.x, &r.top_solution, q, recent.evaluations())),
                Err(root::RootError::Function(e)) => return Err(e),
                Err(_) => None,
            }
        } else if let (Some(d), false) = (d_edge, limited) {
            // On a diameter bound: minimise along H at that diameter.
            let recent = Recent::default();
            let at = |hh: f64| recent.get(hh, |hh| self.at_altitude(d, hh));
            let f = |hh: f64| -> Result<f64> {
                Ok(at(hh)?.map_or(1e30, |s| metric(s.drift_m, s.altitude_m)))
            };
            // started on the parabola through the column's distances; 1e-4 m in H costs
            // < 1e-8 m of distance
            let guess = (j0 < bj && bj < j1)
                .then(|| {
                    let p = |j: usize| {
                        let k = bi * n_u + j;
                        (hs[k], metric(xs[k], hs[k]))
                    };
                    parabola_vertex([p(j0), p(bj), p(j1)])
                })
                .flatten();
            let half = 0.3 * (hb - ha).abs().max(1e-3);
            match root::brent_minimum_near(f, ha, hb, guess, half, 1e-4, 100) {
                Ok(mn) => at(mn.x)?.map(|s| self.solution(d, &s, q, recent.evaluations())),
                Err(root::RootError::Function(e)) => return Err(e),
                Err(_) => None,
            }
        } else {
            // Elsewhere: Nelder–Mead in (D, H) over the neighbouring cells.
            let iterations = std::cell::Cell::new(0u64);
            let map = |p: [f64; 2]| (da + p[0] * (db - da), ha + p[1] * (hb - ha));
            let eval = |p: [f64; 2]| -> Result<Option<Solution>> {
                iterations.set(iterations.get() + 1);
                let (d, hh) = map(p);
                Ok(self
                    .at_altitude(d, hh)?
                    .map(|s| self.solution(d, &s, q, 0))
                    .filter(|s| self.feasible(s, q)))
            };
            let f = |p: [f64; 2]| -> Result<f64> { Ok(eval(p)?.map_or(1e30, |s| score(&s))) };
            let start = [
                if db > da {
                    (cell_d - da) / (db - da)
                } else {
                    0.0
                },
                if hb > ha {
                    (hs[bi * n_u + bj] - ha) / (hb - ha)
                } else {
                    0.0
                },
            ];
            match root::nelder_mead_unit_square(f, start, 0.25, 200) {
                Ok(m) => eval(m.point)?.map(|mut s| {
                    s.refine_iterations = iterations.get();
                    s
                }),
                Err(root::RootError::Function(e)) => return Err(e),
                Err(_) => None,
            }
        };
        if let Some(r) = refined.filter(|s| self.feasible(s, q)) {
            if chosen.is_none_or(|c| score(&r) <= score(&c)) {
                chosen = Some(r);
            }
        }
        chosen.ok_or_else(|| Error::NoConvergence {
            what: "nearest design".into(),
            detail: format!("no equilibrium at the best grid cell D = {cell_d} m"),
        })
    }

    // ---- D given --------------------------------------------------------------------------

    fn given_diameter(
        &self,
        q: &Query,
        d: f64,
        x: Option<f64>,
        h: Option<f64>,
    ) -> Result<(Status, Vec<Solution>)> {
        if let Some(m) = q.constraints.max_diameter_m {
            if d > m {
                return Err(invalid("diameter_m", d, &format!("≤ max_diameter_m = {m}")));
            }
        }
        let model = self.model(d)?;
        let reach = ascent::reach(&model, Method::Continuous)?;
        let lo = 0.5 * d;
        let (h_top, top) = line_top(&model, &reach, q)?;
        let value = |s: &TetherSolution| given_value(x, s);
        let target = x.or(h).unwrap_or(f64::NAN);
        if target >= value(&top) {
            return Ok((
                Status::of_miss(target - value(&top)),
                vec![self.solution(d, &top, q, 1)],
            ));
        }
        if h.is_some() && target <= lo {
            let s = ascent::at_length(&model, &reach, 0.0, 0.0, 0.0)?.0;
            return Ok((
                Status::of_miss(target - lo),
                vec![self.solution(d, &s, q, 1)],
            ));
        }
        if let Some(hh) = h {
            let s = self
                .at_altitude(d, hh)?
                .ok_or_else(|| Error::NoConvergence {
                    what: "altitude query".into(),
                    detail: format!("no equilibrium at H = {hh} m"),
                })?;
            return Ok((Status::Exact, vec![self.solution(d, &s, q, 1)]));
        }
        let recent = Recent::default();
        let at = |hh: f64| recent.get(hh, |hh| self.at_altitude(d, hh));
        let f = |hh: f64| -> Result<f64> { Ok(at(hh)?.map_or(f64::NAN, |s| s.drift_m - target)) };
        let r = root::brent(f, lo, h_top, 1e-10, 100).map_err(|e| match e {
            root::RootError::Function(inner) => inner,
            other => Error::NoConvergence {
                what: "drift root in H".into(),
                detail: format!("{other:?}"),
            },
        })?;
        let s = at(r.x)?.ok_or_else(|| Error::NoConvergence {
            what: "drift query".into(),
            detail: format!("no equilibrium at H = {} m", r.x),
        })?;
        Ok((
            Status::Exact,
            vec![self.solution(d, &s, q, r.iterations + 2)],
        ))
    }

    // ---- a line under a stress limit ----------------------------------------------------------

    /// The largest tether stress `q` allows [Pa]: its stress limit, or the failure strength over
    /// its smallest safety factor, whichever is lower; None without either.
    fn stress_limit(&self, q: &Query) -> Option<f64> {
        let c = &q.constraints;
        let from_sf = c
            .min_safety_factor
            .map(|sf| self.config.tether.failure_strength_pa / sf);
        match (c.max_stress_pa, from_sf) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    /// A 1-D query whose free answer breaks the stress limit: along the line's parameter t,
    /// `samples` (t, value − target, stress) in increasing t mark where the line is feasible;
    /// `eval(t)` solves the design at t, `miss` is its signed miss. Exact answers are roots of
    /// the miss between feasible samples; otherwise the nearest is the best feasible sample or a
    /// point where the stress reaches the limit (Brent on stress − limit, on the feasible side).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the constraints if no design on the line meets them.
    fn limited_line(
        &self,
        q: &Query,
        samples: &[(f64, f64, f64)],
        eval: impl Fn(f64) -> Result<Option<(f64, TetherSolution)>>,
        miss: impl Fn(&TetherSolution) -> f64,
    ) -> Result<(Status, Vec<Solution>)> {
        let limit = self.stress_limit(q).unwrap_or(f64::INFINITY);
        let recent = Recent::default();
        let at = |t: f64| recent.get(t, &eval);
        let solution = |t: f64| -> Result<Option<Solution>> {
            Ok(at(t)?
                .map(|(d, s)| self.solution(d, &s, q, recent.evaluations()))
                .filter(|s| self.feasible(s, q)))
        };
        let over = |t: f64| -> Result<f64> {
            Ok(at(t)?.map_or(f64::NAN, |(_, s)| self.stress_pa(&s) - limit))
        };
        let mut exact: Vec<Solution> = Vec::new();
        let mut near: Vec<Solution> = Vec::new();
        for w in samples.windows(2) {
            let ((ta, ga, sa), (tb, gb, sb)) = (w[0], w[1]);
            let (fa, fb) = (sa <= limit, sb <= limit);
            if fa != fb {
                if let Ok(r) = root::brent(over, ta, tb, 1e-9, 100) {
                    // step from the root towards the feasible end until the design is feasible
                    let toward = if fa { ta - r.x } else { tb - r.x };
                    let mut k = 1e-9;
                    while k < 1.0 {
                        if let Some(s) = solution(r.x + k * toward)? {
                            near.push(s);
                            break;
                        }
                        k *= 8.0;
                    }
                }
            }
            if fa && fb && ga * gb <= 0.0 {
                let g = |t: f64| -> Result<f64> { Ok(at(t)?.map_or(f64::NAN, |(_, s)| miss(&s))) };
                if let Ok(r) = root::brent(g, ta, tb, 1e-10, 100) {
                    exact.extend(solution(r.x)?.filter(|s| s.distance_m <= EXACT_TOLERANCE_M));
                }
            }
        }
        if !exact.is_empty() {
            exact.sort_by(|a, b| a.tether_length_m.total_cmp(&b.tether_length_m));
            return Ok((Status::Exact, exact));
        }
        let best_sample = samples
            .iter()
            .filter(|s| s.2 <= limit)
            .min_by(|a, b| a.1.abs().total_cmp(&b.1.abs()));
        if let Some(&(t, _, _)) = best_sample {
            near.extend(solution(t)?);
        }
        let best = near
            .into_iter()
            .min_by(|a, b| a.distance_m.total_cmp(&b.distance_m))
            .ok_or_else(|| {
                invalid(
                    "constraints",
                    limit,
                    "met by some design on this line (no design with the given D or L keeps the tether stress under this limit [Pa]; relax --max-stress-pa / --min-safety-factor)",
                )
            })?;
        Ok((Status::of_miss(best.distance_m), vec![best]))
    }

    /// [`Self::given_diameter`] under a stress limit: the ascent of balloon `d` sampled at 33
    /// altitudes up to its top (L_max or the length limit).
    fn diameter_line_limited(
        &self,
        q: &Query,
        d: f64,
        x: Option<f64>,
        h: Option<f64>,
    ) -> Result<(Status, Vec<Solution>)> {
        let model = self.model(d)?;
        let reach = ascent::reach(&model, Method::Continuous)?;
        let (h_top, top) = line_top(&model, &reach, q)?;
        let lo = 0.5 * d;
        let target = x.or(h).unwrap_or(f64::NAN);
        let miss = |s: &TetherSolution| given_value(x, s) - target;
        let eval = |hh: f64| -> Result<Option<(f64, TetherSolution)>> {
            if hh >= h_top {
                return Ok(Some((d, top.clone())));
            }
            Ok(self.at_altitude(d, hh)?.map(|s| (d, s)))
        };
        let mut samples = Vec::with_capacity(33);
        for k in 0..=32 {
            let hh = lo + (h_top - lo) * k as f64 / 32.0;
            if let Some((_, s)) = eval(hh)? {
                samples.push((hh, miss(&s), self.stress_pa(&s)));
            }
        }
        self.limited_line(q, &samples, eval, miss)
    }

    /// [`Self::given_length`] under a stress limit: the edge L_max(D) = `l` (on the model) and
    /// the grid diameters that reach `l`, with the value and the stress at `l` from the grid.
    fn length_line_limited(
        &self,
        q: &Query,
        l: f64,
        x: Option<f64>,
        h: Option<f64>,
    ) -> Result<(Status, Vec<Solution>)> {
        let t = self.table;
        let (d_lo, d_hi) = self.d_range(q);
        let target = x.or(h).unwrap_or(f64::NAN);
        let column = t.column(if x.is_some() { "drift_m" } else { "altitude_m" });
        let stress = t.column("stress_max_pa");
        let columns: Vec<(usize, (f64, f64, f64))> = t
            .diameters
            .iter()
            .enumerate()
            .filter(|(_, &d)| d >= d_lo && d <= d_hi)
            .filter_map(|(i, &d)| {
                let value = self.column_at_length(column, i, l)?;
                Some((i, (d, value - target, self.column_at_length(stress, i, l)?)))
            })
            .collect();
        let miss = |s: &TetherSolution| given_value(x, s) - target;
        let eval = |d: f64| -> Result<Option<(f64, TetherSolution)>> {
            Ok(self.at_length_near(d, l)?.map(|s| (d, s)))
        };
        // the line starts at the edge L_max(D) = l below the first column that reaches l
        let mut samples = Vec::with_capacity(columns.len() + 1);
        if let Some(&(i0, _)) = columns.first() {
            if i0 > 0 && t.diameters[i0 - 1] >= d_lo - 1e-12 {
                if let (Some((d, s)), _) = self.length_edge(i0, l)? {
                    samples.push((d, miss(&s), self.stress_pa(&s)));
                }
            }
        }
        samples.extend(columns.into_iter().map(|(_, sample)| sample));
        self.limited_line(q, &samples, eval, miss)
    }

    // ---- L given --------------------------------------------------------------------------

    /// `values` (a table column) of grid diameter `k` at released length `l`, linear in u; None
    /// if that diameter failed or does not reach `l`.
    fn column_at_length(&self, values: &[f64], k: usize, l: f64) -> Option<f64> {
        let n_u = self.table.n_u();
        let lmax = self.table.max_length_m(k);
        if lmax.is_nan() || lmax < l || n_u < 2 || values.len() < (k + 1) * n_u {
            return None;
        }
        let u = l / lmax * (n_u - 1) as f64;
        let j = (u.floor() as usize).min(n_u - 2);
        let w = u - j as f64;
        Some(values[k * n_u + j] * (1.0 - w) + values[k * n_u + j + 1] * w)
    }

    /// The grid's estimate at diameter `d` and length `l`: (H, L_max), linear in u along the
    /// two neighbouring columns and linear in D between them; None if either column fails or
    /// does not reach `l`.
    fn grid_at_length(&self, d: f64, l: f64) -> Option<(f64, f64)> {
        let t = self.table;
        let nx = t.diameters.len();
        if nx < 2 {
            return None;
        }
        let p = (d - t.diameters[0]) / self.grid_step();
        let i = (p.floor().max(0.0) as usize).min(nx - 2);
        let w = (p - i as f64).clamp(0.0, 1.0);
        let hs = t.column("altitude_m");
        let column = |k: usize| Some((self.column_at_length(hs, k, l)?, t.max_length_m(k)));
        let ((ha, la), (hb, lb)) = (column(i)?, column(i + 1)?);
        Some((ha + w * (hb - ha), la + w * (lb - la)))
    }

    /// The equilibrium of balloon `d` at released length `l`, or None beyond its L_max: a Brent
    /// root in H of L(H) − l bracketed around the grid's estimate; next to L_max, where L(H)
    /// turns vertical, or when the estimate fails, [`ascent::at_length`] on the path parameter.
    fn at_length_near(&self, d: f64, l: f64) -> Result<Option<TetherSolution>> {
        if let Some((h0, lmax)) = self.grid_at_length(d, l).filter(|e| l < 0.98 * e.1) {
            let recent = Recent::default();
            let at = |hh: f64| recent.get(hh, |hh| self.at_altitude(d, hh));
            let r = |hh: f64| -> Result<f64> {
                Ok(at(hh)?.map_or(f64::NAN, |s| s.released_length_m - l))
            };
            let floor = 0.5 * d + 1e-9;
            let mut half = 0.5 + 1e-4 * h0;
            for _ in 0..3 {
                let (a, b) = ((h0 - half).max(floor), h0 + half);
                let (ra, rb) = (r(a)?, r(b)?);
                if ra <= 0.0 && rb >= 0.0 {
                    match root::brent(r, a, b, 1e-10, 100) {
                        Ok(root) => return at(root.x),
                        Err(root::RootError::Function(e)) => return Err(e),
                        Err(_) => break,
                    }
                }
                if !rb.is_finite() && lmax > l {
                    break; // the bracket reaches past H_max: leave it to the path parameter
                }
                half *= 8.0;
            }
        }
        let m = self.model(d)?;
        let Some(reach) = self.reach(&m) else {
            return Ok(None);
        };
        if l > reach.top.max_length_m {
            return Ok(None);
        }
        Ok(Some(ascent::at_length(&m, &reach, l, 0.0, 0.0)?.0))
    }

    /// The diameter between grid columns `i − 1` (short of `l`) and `i` (reaching it) whose
    /// L_max is `l`, with its top solution: Brent on L_max(D) − l, started from the maxima
    /// row's inverse interpolation.
    /// Also returns the evaluations it took.
    fn length_edge(&self, i: usize, l: f64) -> Result<(Option<(f64, TetherSolution)>, u64)> {
        let t = self.table;
        let (da, db) = (t.diameters[i - 1], t.diameters[i]);
        let recent = Recent::default();
        let top = |d: f64| recent.get(d, |d| Ok(self.reach(&self.model(d)?)));
        let f = |d: f64| -> Result<f64> { Ok(top(d)?.map_or(-l, |r| r.top.max_length_m - l)) };
        let (la, lb) = (t.max_length_m(i - 1), t.max_length_m(i));
        let guess = if la.is_finite() && lb > la {
            da + (db - da) * ((l - la) / (lb - la)).clamp(0.0, 1.0)
        } else {
            0.5 * (da + db)
        };
        let eps = 0.01 * (db - da);
        let (a, b) = ((guess - eps).max(da), (guess + eps).min(db));
        let (a, b) = if f(a)? <= 0.0 && f(b)? >= 0.0 {
            (a, b)
        } else {
            (da, db)
        };
        let Ok(r) = root::brent(f, a, b, 1e-9, 100) else {
            return Ok((None, recent.evaluations()));
        };
        // the side of the root that reaches l (L_max carries mm of noise: step out until it does)
        let mut d = r.x;
        let mut nudge = 1e-9;
        while f(d)? < 0.0 {
            if nudge > 1e-4 {
                return Ok((None, recent.evaluations()));
            }
            d = (r.x + nudge).min(db);
            nudge *= 4.0;
        }
        let edge = top(d)?.map(|reach| (d, reach.top_solution));
        Ok((edge, recent.evaluations()))
    }

    fn given_length(
        &self,
        q: &Query,
        l: f64,
        x: Option<f64>,
        h: Option<f64>,
    ) -> Result<(Status, Vec<Solution>)> {
        if let Some(m) = q.constraints.max_length_m {
            if l > m {
                return Err(invalid(
                    "tether_length_m",
                    l,
                    &format!("≤ max_length_m = {m}"),
                ));
            }
        }
        let t = self.table;
        let column = if x.is_some() { "drift_m" } else { "altitude_m" };
        let target = x.or(h).unwrap_or(f64::NAN);
        let (d_lo, d_hi) = self.d_range(q);
        // grid diameters that reach L: (column, D, grid value at L − target), linear in u
        let v = t.column(column);
        let mut samples: Vec<(usize, f64, f64)> = Vec::new();
        for (i, &d) in t.diameters.iter().enumerate() {
            if d < d_lo || d > d_hi {
                continue;
            }
            if let Some(value) = self.column_at_length(v, i, l) {
                samples.push((i, d, value - target));
            }
        }
        if samples.is_empty() {
            let longest = (0..t.diameters.len())
                .map(|i| t.max_length_m(i))
                .fold(0.0, f64::max);
            return Err(Error::LengthBeyondMax {
                length_m: l,
                max_length_m: longest,
            });
        }
        let value_of = |s: &TetherSolution| given_value(x, s);
        let recent = Recent::default();
        let eval = |d: f64| recent.get(d, |d| self.at_length_near(d, l));
        let g =
            |d: f64| -> Result<f64> { Ok(eval(d)?.map_or(f64::NAN, |s| value_of(&s) - target)) };
        // A root in D on [a, b]. With H* given, L(D, H*) = l is one march per evaluation (and
        // H* out of reach at D means that D needs more than L_max ≥ l); with X* the drift at
        // length l, each evaluation a root in H.
        let solve = |a: f64, b: f64| -> Result<Option<Solution>> {
            let r = if let Some(hh) = h {
                let at = Recent::default();
                let f = |d: f64| -> Result<f64> {
                    Ok(at
                        .get(d, |d| self.at_altitude(d, hh))?
                        .map_or(1e12, |s| s.released_length_m - l))
                };
                root::brent(f, a, b, 1e-10, 100)
            } else {
                root::brent(
                    |d| g(d).map(|v| if v.is_finite() { v } else { 1e12 }),
                    a,
                    b,
                    1e-10,
                    100,
                )
            };
            match r {
                Ok(r) => Ok(eval(r.x)?
                    .map(|s| self.solution(r.x, &s, q, recent.evaluations()))
                    .filter(|s| s.distance_m <= EXACT_TOLERANCE_M)),
                Err(root::RootError::Function(e)) => Err(e),
                Err(_) => Ok(None),
            }
        };
        let mut found = Vec::new();
        for w in samples.windows(2) {
            let ((_, da, ga), (_, db, gb)) = (w[0], w[1]);
            if ga * gb <= 0.0 {
                found.extend(solve(da, db)?);
            }
        }
        if !found.is_empty() {
            return Ok((Status::Exact, found));
        }
        // Below the first reaching column lies the edge where L_max(D) = l, the design at its
        // maximum altitude: a root between it and the first column, or else a candidate nearest.
        let (i0, d0, g0) = samples[0];
        let (edge, edge_evaluations) = if i0 > 0 && t.diameters[i0 - 1] >= d_lo - 1e-12 {
            self.length_edge(i0, l)?
        } else {
            (None, 0)
        };
        if let Some((de, se)) = &edge {
            if (value_of(se) - target) * g0 <= 0.0 {
                if let Some(mut sol) = solve(*de, d0)? {
                    sol.refine_iterations += edge_evaluations;
                    return Ok((Status::Exact, vec![sol]));
                }
            }
        }
        // Nearest: the grid diameter with the smallest miss. At an end of the line (the edge
        // above, or the diameter bound) with the miss growing inwards, the end itself;
        // elsewhere Brent minimisation between its neighbours.
        let k = (0..samples.len())
            .min_by(|&a, &b| samples[a].2.abs().total_cmp(&samples[b].2.abs()))
            .unwrap_or(0);
        let last = samples.len() - 1;
        let grows = |other: usize| samples[other].2.abs() >= samples[k].2.abs();
        let miss = |d: f64| -> Result<f64> {
            Ok(eval(d)?.map_or(1e30, |s| (value_of(&s) - target).abs()))
        };
        let mut candidates: Vec<(f64, TetherSolution)> = Vec::new();
        if k == 0 && (last == 0 || grows(1)) {
            candidates.extend(edge);
            candidates.extend(eval(samples[0].1)?.map(|s| (samples[0].1, s)));
        } else if k == last && grows(last - 1) {
            // the diameter bound may lie between grid columns
            let end = if d_hi - samples[k].1 < self.grid_step() {
                d_hi
            } else {
                samples[k].1
            };
            candidates.extend(eval(end)?.map(|s| (end, s)));
            candidates.extend(eval(samples[k].1)?.map(|s| (samples[k].1, s)));
        } else {
            let (da, db) = (samples[k.saturating_sub(1)].1, samples[(k + 1).min(last)].1);
            if let Ok(m) = root::brent_minimum(miss, da, db, 1e-6, 100) {
                candidates.extend(eval(m.x)?.map(|s| (m.x, s)));
            }
            candidates.extend(eval(samples[k].1)?.map(|s| (samples[k].1, s)));
        }
        let best = candidates
            .iter()
            .map(|(d, s)| self.solution(*d, s, q, recent.evaluations() + edge_evaluations))
            .min_by(|a, b| a.distance_m.total_cmp(&b.distance_m))
            .ok_or_else(|| Error::NoConvergence {
                what: "length query".into(),
                detail: format!("no equilibrium at L = {l} m near D = {} m", samples[k].1),
            })?;
        Ok((Status::of_miss(best.distance_m), vec![best]))
    }
}

/// The top of balloon `model`'s line in a D-given query: (H, solution) at L_max, or at the
/// length limit of `q` if that is shorter.
fn line_top(model: &Model, reach: &Reach, q: &Query) -> Result<(f64, TetherSolution)> {
    match q.constraints.max_length_m {
        Some(lm) if lm < reach.top.max_length_m => {
            let (s, _) = ascent::at_length(model, reach, lm, 0.0, 0.0)?;
            Ok((s.altitude_m, s))
        }
        _ => Ok((reach.top.max_altitude_m, reach.top_solution.clone())),
    }
}

/// The weights of the squared misses in X and H under `metric` (the squared distance is
/// w_x (X − X\*)² + w_h (H − H\*)²).
fn weights(x: f64, h: f64, metric: Metric) -> (f64, f64) {
    match metric {
        Metric::Euclidean => (1.0, 1.0),
        Metric::Relative => (x.abs().max(1e-9).powi(-2), h.abs().max(1e-9).powi(-2)),
    }
}

/// The value a 1-D query aims at: the drift if `drift_target` is given, else the altitude.
fn given_value(drift_target: Option<f64>, s: &TetherSolution) -> f64 {
    if drift_target.is_some() {
        s.drift_m
    } else {
        s.altitude_m
    }
}

/// The abscissa of the vertex of the parabola through three points, if it opens upwards.
fn parabola_vertex(p: [(f64, f64); 3]) -> Option<f64> {
    let [(x0, y0), (x1, y1), (x2, y2)] = p;
    let (a, b) = ((y1 - y0) / (x1 - x0), (y2 - y1) / (x2 - x1));
    let curvature = (b - a) / (x2 - x0);
    // y = y0 + a (x − x0) + curvature (x − x0)(x − x1)
    (curvature > 0.0 && curvature.is_finite()).then(|| 0.5 * (x0 + x1) - a / (2.0 * curvature))
}

/// Euclidean distance of a design's given quantities from the targets [m].
fn distance(t: &Target, s: &Solution) -> f64 {
    let mut d2 = 0.0;
    for (target, value) in [
        (t.drift_m, s.drift_m),
        (t.altitude_m, s.altitude_m),
        (t.diameter_m, s.diameter_m),
        (t.tether_length_m, s.tether_length_m),
    ] {
        if let Some(v) = target {
            d2 += (value - v).powi(2);
        }
    }
    d2.sqrt()
}

/// Intersection of segments p1p2 and q1q2, if any.
fn segment_intersection(
    p1: (f64, f64),
    p2: (f64, f64),
    q1: (f64, f64),
    q2: (f64, f64),
) -> Option<(f64, f64)> {
    let r = (p2.0 - p1.0, p2.1 - p1.1);
    let s = (q2.0 - q1.0, q2.1 - q1.1);
    let den = r.0 * s.1 - r.1 * s.0;
    if den == 0.0 {
        return None;
    }
    let w = (q1.0 - p1.0, q1.1 - p1.1);
    let t = (w.0 * s.1 - w.1 * s.0) / den;
    let u = (w.0 * r.1 - w.1 * r.0) / den;
    ((0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u))
        .then_some((p1.0 + t * r.0, p1.1 + t * r.1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segments_cross_where_expected() {
        assert_eq!(
            segment_intersection((0.0, 0.0), (2.0, 2.0), (0.0, 2.0), (2.0, 0.0)),
            Some((1.0, 1.0))
        );
        assert_eq!(
            segment_intersection((0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)),
            None
        );
        assert_eq!(
            segment_intersection((0.0, 0.0), (1.0, 1.0), (2.0, 0.0), (3.0, -1.0)),
            None
        );
    }

    #[test]
    fn a_query_needs_exactly_two_givens() {
        let q = Query {
            target: Target {
                drift_m: Some(1.0),
                ..Default::default()
            },
            ..Default::default()
        };
        assert!(q
            .validate()
            .unwrap_err()
            .to_string()
            .contains("exactly two"));
        let q = Query {
            target: Target {
                drift_m: Some(-1.0),
                altitude_m: Some(5.0),
                ..Default::default()
            },
            ..Default::default()
        };
        assert_eq!(
            q.validate().unwrap_err().to_string(),
            "drift_m = -1 is invalid: must be finite and ≥ 0"
        );
    }
}
