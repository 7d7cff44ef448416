//! One two-node elastic catenary cable element (Peyrot & Goulois 1979; paper Eqs 27–37): its
//! chord under given end forces, the flexibility and stiffness, the deformed length, the shape
//! along it, and the end forces that give a chord (2×2 Newton on the flexibility). See the
//! [`super`] module doc for the formulas.

use crate::error::{Error, Result};
use crate::numerics::root;
use crate::tether::norm;

/// One elastic catenary element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Element {
    /// Unstretched length L [m].
    pub length_m: f64,
    /// Axial stiffness EA [N].
    pub axial_stiffness_n: f64,
    /// Weight per unstretched length w [N/m].
    pub weight_n_per_m: f64,
}

/// Tension components at the element's lower node, along the cable towards the upper node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EndForces {
    /// Horizontal component H (constant along the element) [N].
    pub horizontal_n: f64,
    /// Vertical component V₀ at the lower node [N].
    pub vertical_n: f64,
}

impl Element {
    /// asinh(V_J/|H|) − asinh(V₀/|H|), written so that it stays finite as H → 0 for V₀ > 0.
    fn asinh_difference(h: f64, v0: f64, vj: f64, ti: f64, tj: f64) -> f64 {
        if v0 >= 0.0 {
            ((vj + tj) / (v0 + ti)).ln()
        } else {
            // ti + v0 = h²/(ti − v0) without cancellation
            ((vj + tj) * (ti - v0) / (h * h)).ln()
        }
    }

    fn parts(&self, f: EndForces) -> (f64, f64, f64, f64, f64, f64) {
        let h = f.horizontal_n;
        let v0 = f.vertical_n;
        let vj = v0 + self.weight_n_per_m * self.length_m;
        let ti = norm(h, v0);
        let tj = norm(h, vj);
        let a = Self::asinh_difference(h.abs(), v0, vj, ti, tj);
        (h, v0, vj, ti, tj, a)
    }

    /// Chord projections (l_x, l_z) from I to J for end forces `f` (Eqs 27–28) [m].
    pub fn projections(&self, f: EndForces) -> (f64, f64) {
        let (h, _, _, ti, tj, a) = self.parts(f);
        let (l, ea, w) = (self.length_m, self.axial_stiffness_n, self.weight_n_per_m);
        (
            h * l / ea + h / w * a,
            (tj * tj - ti * ti) / (2.0 * ea * w) + (tj - ti) / w,
        )
    }

    /// Deformed length (Eq 29) [m].
    pub fn deformed_length_m(&self, f: EndForces) -> f64 {
        let (h, v0, vj, ti, tj, a) = self.parts(f);
        self.length_m
            + (vj * tj - v0 * ti + h * h * a) / (2.0 * self.axial_stiffness_n * self.weight_n_per_m)
    }

    /// Flexibility ∂(l_x, l_z)/∂(H, V₀) (Eq 32), row-major [m/N].
    pub fn flexibility(&self, f: EndForces) -> [[f64; 2]; 2] {
        let (h, v0, vj, ti, tj, a) = self.parts(f);
        let (l, ea, w) = (self.length_m, self.axial_stiffness_n, self.weight_n_per_m);
        let c = (vj / tj - v0 / ti) / w;
        let off = h / w * (1.0 / tj - 1.0 / ti);
        [[l / ea + a / w - c, off], [off, l / ea + c]]
    }

    /// Tangent stiffness K = F⁻¹ (Eq 33) [N/m].
    ///
    /// # Errors
    /// [`Error::NoConvergence`] for a singular flexibility (a slack element).
    pub fn stiffness(&self, f: EndForces) -> Result<[[f64; 2]; 2]> {
        let m = self.flexibility(f);
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        if !(det.is_finite() && det.abs() > 0.0) {
            return Err(Error::NoConvergence {
                what: "catenary element".into(),
                detail: format!(
                    "singular flexibility at H = {} N, V0 = {} N",
                    f.horizontal_n, f.vertical_n
                ),
            });
        }
        Ok([
            [m[1][1] / det, -m[0][1] / det],
            [-m[1][0] / det, m[0][0] / det],
        ])
    }

    /// Catenary estimate of the end forces for chord (l_x, l_z) (Eqs 35–37), λ solved from
    /// Eq 37 by Brent; λ = 0.2 for a chord at least as long as the element, a vertical chord
    /// gets H = 0.
    pub fn initial_guess(&self, lx: f64, lz: f64) -> EndForces {
        let (l, w) = (self.length_m, self.weight_n_per_m);
        let chord2 = lx * lx + lz * lz;
        let lambda = if lx.abs() < 1e-9 * l {
            return EndForces {
                horizontal_n: 0.0,
                vertical_n: (0.5 * w * (lz - l)).max(0.0) + w * l * 1e-3,
            };
        } else if chord2 >= l * l {
            0.2
        } else {
            let f = |lam: f64| -> std::result::Result<f64, ()> {
                Ok(lz * lz + lx * lx * (lam.sinh() / lam).powi(2) - l * l)
            };
            root::brent(f, 1e-8, 50.0, 1e-12, 200).map_or(0.2, |r| r.x)
        };
        // Eq 35: F1 = −w l_x/(2λ); Eq 36: F2 = (w/2)(−l_z coth λ + L); H = −F1, V₀ = −F2.
        EndForces {
            horizontal_n: w * lx / (2.0 * lambda),
            vertical_n: -0.5 * w * (-lz / lambda.tanh() + l),
        }
    }

    /// End forces that make the element span chord (l_x, l_z), by Newton on the flexibility
    /// from `start` (or the catenary estimate), with step halving; returns them and the
    /// iteration count.
    ///
    /// # Errors
    /// [`Error::NoConvergence`] after 100 iterations.
    pub fn solve(&self, lx: f64, lz: f64, start: Option<EndForces>) -> Result<(EndForces, usize)> {
        let mut f = start.unwrap_or_else(|| self.initial_guess(lx, lz));
        // near the f64 resolution of the chord: EA/L_e ≈ 1e5 N/m turns chord error into force
        let tol = 1e-13 * self.length_m.max(1.0);
        // where the line search can no longer reduce the miss, it is round-off in the
        // projections (asinh differences of a short, stiff element: a few hundred ulps of the
        // chord); accepted when that small (EA/L_e ≤ 1e8 N/m keeps the force error ≤ 1 mN)
        let stalled_tol = 1e-11 * self.length_m.max(1.0);
        let miss = |f: EndForces| {
            let (px, pz) = self.projections(f);
            (lx - px, lz - pz)
        };
        let mut r = miss(f);
        for it in 0..100 {
            if !(r.0.is_finite() && r.1.is_finite()) {
                break;
            }
            if norm(r.0, r.1) <= tol {
                return Ok((f, it));
            }
            let k = self.stiffness(f)?;
            let dh = k[0][0] * r.0 + k[0][1] * r.1;
            let dv = k[1][0] * r.0 + k[1][1] * r.1;
            let mut step = 1.0;
            loop {
                let trial = EndForces {
                    horizontal_n: f.horizontal_n + step * dh,
                    vertical_n: f.vertical_n + step * dv,
                };
                let rt = miss(trial);
                let reduced =
                    rt.0.is_finite() && rt.1.is_finite() && norm(rt.0, rt.1) < norm(r.0, r.1);
                if !reduced && step < 1e-6 && norm(r.0, r.1) <= stalled_tol {
                    return Ok((f, it));
                }
                if reduced || step < 1e-6 {
                    f = trial;
                    r = rt;
                    break;
                }
                step *= 0.5;
            }
        }
        Err(Error::NoConvergence {
            what: "catenary element".into(),
            detail: format!(
                "chord ({lx:.4}, {lz:.4}) m: projection missed by {:.3e} m after 100 iterations",
                norm(r.0, r.1)
            ),
        })
    }

    /// Position relative to I, tension and angle from the vertical at unstretched distance `s`
    /// from I.
    pub fn point(&self, f: EndForces, s: f64) -> (f64, f64, f64, f64) {
        let part = Element {
            length_m: s,
            ..*self
        };
        let (x, z) = if s > 0.0 {
            part.projections(f)
        } else {
            (0.0, 0.0)
        };
        let v = f.vertical_n + self.weight_n_per_m * s;
        (x, z, norm(f.horizontal_n, v), f.horizontal_n.atan2(v))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn element() -> Element {
        Element {
            length_m: 165.67,
            axial_stiffness_n: 95e9 * 2.82743e-5,
            weight_n_per_m: 0.268776,
        }
    }

    #[test]
    fn flexibility_matches_finite_differences() {
        let el = element();
        for (h, v0) in [(246.0, 5.0), (118.46, 300.0), (50.0, -20.0), (1e-3, 80.0)] {
            let f = EndForces {
                horizontal_n: h,
                vertical_n: v0,
            };
            let a = el.flexibility(f);
            // For tiny H, l_z is quadratic in H and a 1e-6 step would sit at the rounding
            // floor of l_z (165 m); central differences with a large step are exact there.
            let dh = if h.abs() < 1.0 {
                0.5 * h.abs()
            } else {
                1e-6 * h.abs()
            };
            let dv = 1e-6 * v0.abs().max(1.0);
            let c = |h, v| {
                el.projections(EndForces {
                    horizontal_n: h,
                    vertical_n: v,
                })
            };
            let (px, pz) = (c(h + dh, v0), c(h - dh, v0));
            let (qx, qz) = (c(h, v0 + dv), c(h, v0 - dv));
            let fd = [
                [(px.0 - pz.0) / (2.0 * dh), (qx.0 - qz.0) / (2.0 * dv)],
                [(px.1 - pz.1) / (2.0 * dh), (qx.1 - qz.1) / (2.0 * dv)],
            ];
            for r in 0..2 {
                for k in 0..2 {
                    assert!(
                        (a[r][k] - fd[r][k]).abs() <= 1e-5 * fd[r][k].abs() + 1e-12,
                        "H {h} V0 {v0} [{r}][{k}]: {} vs {}",
                        a[r][k],
                        fd[r][k]
                    );
                }
            }
            assert_eq!(a[0][1], a[1][0]);
        }
    }

    #[test]
    fn element_solve_inverts_the_projections() {
        let el = element();
        let f = EndForces {
            horizontal_n: 246.5,
            vertical_n: 3.0,
        };
        let (lx, lz) = el.projections(f);
        let (g, its) = el.solve(lx, lz, None).unwrap();
        assert_relative_eq!(g.horizontal_n, f.horizontal_n, max_relative = 1e-8);
        assert_relative_eq!(
            g.vertical_n,
            f.vertical_n,
            max_relative = 1e-6,
            epsilon = 1e-8
        );
        assert!(its < 30, "{its}");
    }

    #[test]
    fn deformed_length_is_the_integral_of_the_strain() {
        let el = element();
        let f = EndForces {
            horizontal_n: 100.0,
            vertical_n: 50.0,
        };
        // Simpson on ∫ (1 + T/EA) ds
        let n = 2000;
        let h = el.length_m / n as f64;
        let t = |s: f64| norm(100.0, 50.0 + el.weight_n_per_m * s);
        let mut sum = 0.0;
        for k in 0..=n {
            let wgt = if k == 0 || k == n {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            sum += wgt * (1.0 + t(k as f64 * h) / el.axial_stiffness_n);
        }
        assert_relative_eq!(el.deformed_length_m(f), sum * h / 3.0, max_relative = 1e-12);
    }
}
