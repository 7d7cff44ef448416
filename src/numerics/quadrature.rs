//! Gauss–Legendre quadrature on [0, 1]: n nodes integrate polynomials of degree 2n − 1
//! exactly.

/// Gauss–Legendre nodes and weights on [0, 1] (Golub–Welsch-free: Newton on P_n).
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            let p = if n == 0 { 1.0 } else { p1 };
            dp = n as f64 * (x * p - p0) / (x * x - 1.0);
            let dx = p / dp;
            x -= dx;
            if dx.abs() < 1e-15 {
                break;
            }
        }
        out.push((0.5 * (1.0 - x), 1.0 / ((1.0 - x * x) * dp * dp)));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn gauss_legendre_integrates_polynomials_exactly() {
        let g = gauss_legendre(5);
        let sum: f64 = g.iter().map(|(x, w)| w * x.powi(9)).sum();
        assert_relative_eq!(sum, 0.1, max_relative = 1e-13);
        assert_relative_eq!(
            g.iter().map(|p| p.1).sum::<f64>(),
            1.0,
            max_relative = 1e-14
        );
    }
}
