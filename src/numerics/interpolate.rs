//! Polynomial interpolation through a few points.

/// The Lagrange polynomial through `pts` (x, y), distinct x, at `x`, and its derivative there.
pub fn lagrange(pts: &[(f64, f64)], x: f64) -> (f64, f64) {
    let (mut y, mut dy) = (0.0, 0.0);
    for (i, &(xi, yi)) in pts.iter().enumerate() {
        let (mut w, mut dw) = (1.0, 0.0);
        for (j, &(xj, _)) in pts.iter().enumerate() {
            if i != j {
                let f = (x - xj) / (xi - xj);
                dw = dw * f + w / (xi - xj);
                w *= f;
            }
        }
        y += w * yi;
        dy += dw * yi;
    }
    (y, dy)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cubic_through_four_points_is_the_cubic_and_its_slope() {
        let f = |x: f64| 2.0 - x + 0.5 * x * x * x;
        let pts: Vec<(f64, f64)> = [-1.0, 0.5, 2.0, 3.0].iter().map(|&x| (x, f(x))).collect();
        for x in [-2.0, 0.0, 1.3, 4.0] {
            let (y, dy) = lagrange(&pts, x);
            assert!((y - f(x)).abs() < 1e-12, "{x}: {y}");
            assert!((dy - (-1.0 + 1.5 * x * x)).abs() < 1e-11, "{x}: {dy}");
        }
    }
}
