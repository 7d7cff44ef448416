//! Crossings of two sets of isolines in (D, u): marching-squares segments stay inside one grid
//! cell, so segments are bucketed by column and each is tested against its neighbours only.

use crate::error::Result;

use super::Engine;

/// A polyline in (D, u).
pub type Polyline = Vec<(f64, f64)>;

/// A line segment in (D, u).
type Segment = ((f64, f64), (f64, f64));

impl<'a> Engine<'a> {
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
    pub(super) fn intersect(&self, xs: &[Polyline], hs: &[Polyline], points: &mut Vec<(f64, f64)>) {
        // Marching-squares segments stay inside one grid cell: bucket the H segments by the
        // column of their left end and test each X segment against its own and the
        // neighbouring columns only.
        let (d0, dd) = (self.grid.table.diameters[0], self.grid.step());
        let column = |p: (f64, f64), q: (f64, f64)| {
            ((p.0.min(q.0) - d0) / dd + 1.0).floor().max(0.0) as usize
        };
        let n_cols = self.grid.n_d() + 2;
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
}
