//! Finite-element check of the tether: two-node elastic catenary cable elements
//! (Peyrot & Goulois 1979; paper §4.1, Eqs 27–37) assembled from the anchor to the balloon and
//! solved by Newton–Raphson.
//!
//! # Element
//! An element of unstretched length L, axial stiffness EA and weight w per unstretched length,
//! from its lower node I to its upper node J. With the tension at I taken along the cable
//! towards J, (H, V₀), the vertical component grows by the weight, V(s) = V₀ + w s, H is
//! constant (the drag is lumped to the nodes), T(s) = √(H² + V(s)²), and the chord from I to J
//! is (Eqs 27–28 with F₁ = −H, F₂ = −V₀, F₃ = H, F₄ = V₀ + wL, Eq 30):
//!
//! - l_x = H L/EA + (H/w) [asinh(V_J/|H|) − asinh(V₀/|H|)]
//! - l_z = (T_J² − T_I²)/(2 EA w) + (T_J − T_I)/w
//!
//! and the deformed length is L + (V_J T_J − V₀ T_I + H² A)/(2 EA w) (Eq 29), A the asinh
//! difference. The flexibility matrix (Eq 32), derived by hand and checked against finite
//! differences in the tests:
//!
//! - ∂l_x/∂H = L/EA + A/w − (V_J/T_J − V₀/T_I)/w
//! - ∂l_x/∂V₀ = ∂l_z/∂H = (H/w)(1/T_J − 1/T_I)
//! - ∂l_z/∂V₀ = L/EA + (V_J/T_J − V₀/T_I)/w
//!
//! Its inverse is the tangent stiffness (Eq 33); the 4×4 pattern of Eq 34 follows from the end
//! forces on the nodes, (H, V₀) on I and −(H, V_J) on J. Given the chord, the element's end
//! forces come from a 2×2 Newton iteration on the flexibility, started from the previous
//! solution or, the first time, from the catenary estimate (Eqs 35–36) with λ the root of
//! Eq 37, L² = l_z² + l_x² sinh²λ/λ² (HATASIM takes a small-sag closed form instead).
//!
//! # Global model
//! n elements of equal unstretched length, the anchor node fixed at the origin (x downwind,
//! z up). External nodal loads: the balloon's F_D and F_B − W_bal at the top node, evaluated at
//! the balloon altitude z_top + D/2, and the tether's normal drag, integrated along each
//! element's catenary by Gauss–Legendre quadrature (same drag law, air and wind floor as the
//! other methods) and split to its two nodes with linear shape functions. The loads follow the
//! shape; their derivatives enter the Jacobian by finite differences (per element, and the
//! balloon's with respect to its height), so Newton keeps its quadratic convergence.
//!
//! Start: Newton–Raphson with a backtracking line search, to ‖R‖/‖P‖ below the tolerance, from
//! [`Start::Continuous`] (the continuous method's nodes at the element ends) or from
//! [`Start::Vertical`] (the vertical hanging tether, the wind applied in load steps that halve
//! on failure). The converged equilibrium is the FE model's own and does not depend on the
//! start (tested); the vertical start is slow, because a displacement Newton step on a cable
//! whose axial stiffness (EA/L_e ≈ 10⁵ N/m) dwarfs its geometric stiffness (T/L_e ≈ 20 N/m)
//! must be cut back by the line search while the tether swings through large rotations.
//! A failed continuous start falls back to the vertical one.

use serde::Serialize;

use crate::drag;
use crate::error::{Error, Result};
use crate::model::Model;
use crate::numerics::{linear, root};
use crate::tether::{norm, tether_air, Node};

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
                if (rt.0.is_finite() && rt.1.is_finite() && norm(rt.0, rt.1) < norm(r.0, r.1))
                    || step < 1e-6
                {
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
                "chord ({lx}, {lz}) m: projection miss {:?} m after 100 iterations",
                r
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

/// Where Newton starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Start {
    /// The continuous method's tether at the same length (few iterations).
    #[default]
    Continuous,
    /// The vertical hanging tether, wind applied in load steps (independent, slow).
    Vertical,
}

/// Options of the FE solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FemOptions {
    /// Starting configuration.
    pub start: Start,
    /// Number of elements (equal unstretched lengths).
    pub elements: usize,
    /// Newton iterations allowed per load step.
    pub max_iterations: usize,
    /// Convergence: ‖R‖/‖P‖ below this (or below 1e-7 when the line search stalls on
    /// rounding noise, which grows with the number of elements).
    pub tolerance: f64,
    /// Gauss–Legendre points per element for the drag loads.
    pub gauss_points: usize,
    /// Points per element in the output shape.
    pub samples_per_element: usize,
    /// Force-march (Picard) relaxation before Newton stops once nodes move less than this [m];
    /// ∞ skips it.
    pub relax_tolerance_m: f64,
}

impl Default for FemOptions {
    fn default() -> Self {
        Self {
            start: Start::Continuous,
            elements: 40,
            max_iterations: 50,
            tolerance: 1e-9,
            gauss_points: 8,
            samples_per_element: 8,
            relax_tolerance_m: 1e-3,
        }
    }
}

/// The FE equilibrium.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FemSolution {
    /// Released (unstretched) length [m].
    pub tether_length_m: f64,
    /// Balloon centre height above ground [m].
    pub altitude_m: f64,
    /// Drift of the balloon [m].
    pub drift_m: f64,
    /// Tension at the balloon [N].
    pub tension_top_n: f64,
    /// Tension at the anchor [N].
    pub tension_ground_n: f64,
    /// Deformed length (Eq 29 summed) [m].
    pub deformed_length_m: f64,
    /// Elements.
    pub elements: usize,
    /// Force-march (Picard) iterations before Newton.
    pub relaxation_iterations: usize,
    /// Newton iterations over all load steps.
    pub iterations: usize,
    /// Load steps taken.
    pub load_steps: usize,
    /// Final ‖R‖ [N].
    pub residual_n: f64,
    /// ‖R‖ at each Newton iteration of the last load step [N].
    pub residual_history_n: Vec<f64>,
    /// Shape, balloon to anchor, anchor frame (arc length from the balloon).
    #[serde(skip)]
    pub nodes: Vec<Node>,
}

/// Gauss–Legendre nodes and weights on [0, 1] (Golub–Welsch-free: Newton on P_n).
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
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

struct Problem {
    element: Element,
    n: usize,
    gauss: Vec<(f64, f64)>,
}

/// State of the mesh: free node positions (nodes 1..=n, x then z) and element forces.
#[derive(Clone)]
struct State {
    u: Vec<f64>,
    forces: Vec<EndForces>,
}

impl Problem {
    fn position(&self, u: &[f64], node: usize) -> (f64, f64) {
        if node == 0 {
            (0.0, 0.0)
        } else {
            (u[2 * (node - 1)], u[2 * (node - 1) + 1])
        }
    }

    fn solve_elements(&self, u: &[f64], warm: &[EndForces]) -> Result<Vec<EndForces>> {
        (0..self.n)
            .map(|e| {
                let (xi, zi) = self.position(u, e);
                let (xj, zj) = self.position(u, e + 1);
                self.element
                    .solve(xj - xi, zj - zi, warm.get(e).copied())
                    .map(|r| r.0)
            })
            .collect()
    }

    /// Balloon load at the top node for wind factor `lambda` [N]: (F_D, F_B − W_bal).
    fn balloon_load(&self, model: &Model, z_top: f64) -> Result<(f64, f64, (f64, f64))> {
        let b = model.balloon_at(z_top + 0.5 * model.diameter_m())?;
        Ok((
            b.forces.drag_n,
            b.forces.net_lift_n,
            (b.air.density_kg_per_m3, b.air.viscosity_pa_s),
        ))
    }

    /// Drag loads of element `e` on its nodes I and J.
    fn drag_loads(
        &self,
        model: &Model,
        f: EndForces,
        zi: f64,
        balloon_air: (f64, f64),
    ) -> [f64; 4] {
        let el = &self.element;
        let mut p = [0.0; 4];
        if !model.options.tether_drag {
            return p;
        }
        let d = model.config.tether.diameter_m;
        for &(xi, wt) in &self.gauss {
            let s = xi * el.length_m;
            let (_, z, t, theta) = el.point(f, s);
            let h = zi + z;
            let stretch = 1.0 + t / el.axial_stiffness_n;
            let (rho, mu) = tether_air(model, balloon_air, h);
            let vn = model.tether_wind.speed_m_per_s(h) * theta.cos().max(0.0);
            let q = drag::cylinder_normal_drag_n_per_m(
                rho,
                vn,
                d / stretch.sqrt(),
                mu,
                model.options.cylinder_exponent,
            ) * stretch;
            let (fx, fz) = (
                q * theta.cos() * wt * el.length_m,
                -q * theta.sin() * wt * el.length_m,
            );
            p[0] += fx * (1.0 - xi);
            p[1] += fz * (1.0 - xi);
            p[2] += fx * xi;
            p[3] += fz * xi;
        }
        p
    }

    /// External nodal loads (index = node 1..=n; [0] unused) for the shape `st`.
    fn nodal_loads(&self, model: &Model, st: &State) -> Result<Vec<(f64, f64)>> {
        let z_top = st.u[2 * self.n - 1];
        let (fd, lift, air) = self.balloon_load(model, z_top)?;
        let mut p = vec![(0.0, 0.0); self.n + 1];
        p[self.n] = (fd, lift);
        for e in 0..self.n {
            let q = self.drag_loads(model, st.forces[e], self.position(&st.u, e).1, air);
            p[e].0 += q[0];
            p[e].1 += q[1];
            p[e + 1].0 += q[2];
            p[e + 1].1 += q[3];
        }
        Ok(p)
    }

    /// The chain is statically determinate: for fixed nodal loads, equilibrium gives every
    /// element's end forces from the balloon down, and Eqs 27–28 give the geometry from the
    /// anchor up. One such march with the loads of `st` (a Picard step on the loads).
    fn force_march(&self, model: &Model, st: &State) -> Result<State> {
        let p = self.nodal_loads(model, st)?;
        let wl = self.element.weight_n_per_m * self.element.length_m;
        let mut forces = vec![
            EndForces {
                horizontal_n: 0.0,
                vertical_n: 0.0
            };
            self.n
        ];
        // upper-end forces (H, V_J) of the element below node k: P_k + (H, V0) of the one above
        let (mut h, mut vj) = p[self.n];
        for e in (0..self.n).rev() {
            forces[e] = EndForces {
                horizontal_n: h,
                vertical_n: vj - wl,
            };
            h += p[e].0;
            vj = forces[e].vertical_n + p[e].1;
        }
        let mut u = vec![0.0; 2 * self.n];
        let (mut x, mut z) = (0.0, 0.0);
        for e in 0..self.n {
            let (lx, lz) = self.element.projections(forces[e]);
            x += lx;
            z += lz;
            u[2 * e] = x;
            u[2 * e + 1] = z;
        }
        if u.iter().any(|v| !v.is_finite()) {
            return Err(Error::NoConvergence {
                what: "finite-element force march".into(),
                detail: "non-finite geometry".into(),
            });
        }
        Ok(State { u, forces })
    }

    /// Picard iterations of the force march until the geometry moves less than `tol_m`.
    fn relax(
        &self,
        model: &Model,
        mut st: State,
        tol_m: f64,
        max: usize,
    ) -> Result<(State, usize)> {
        for it in 1..=max {
            let next = self.force_march(model, &st)?;
            let moved = next
                .u
                .iter()
                .zip(&st.u)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            st = next;
            if moved < tol_m {
                return Ok((st, it));
            }
        }
        Ok((st, max))
    }

    /// Residual R = P + f (free DOFs) and, if asked, the Jacobian ∂R/∂u.
    fn residual(
        &self,
        model: &Model,
        st: &State,
        jacobian: bool,
    ) -> Result<(Vec<f64>, f64, Option<Vec<f64>>)> {
        let m = 2 * self.n;
        let mut r = vec![0.0; m];
        let mut jac = if jacobian {
            Some(vec![0.0; m * m])
        } else {
            None
        };
        let z_top = st.u[m - 1];
        let (fd, lift, air) = self.balloon_load(model, z_top)?;
        r[m - 2] += fd;
        r[m - 1] += lift;
        let mut load_norm2 = fd * fd + lift * lift;
        let wl = self.element.weight_n_per_m * self.element.length_m;
        // Node-to-DOF index (None for the anchor).
        let dof = |node: usize| {
            if node == 0 {
                None
            } else {
                Some(2 * (node - 1))
            }
        };
        for e in 0..self.n {
            let f = st.forces[e];
            let (i, j) = (dof(e), dof(e + 1));
            // Element end forces on its nodes: (H, V0) on I, −(H, V0 + wL) on J.
            if let Some(i) = i {
                r[i] += f.horizontal_n;
                r[i + 1] += f.vertical_n;
            }
            if let Some(j) = j {
                r[j] -= f.horizontal_n;
                r[j + 1] -= f.vertical_n + wl;
            }
            let zi = self.position(&st.u, e).1;
            let p = self.drag_loads(model, f, zi, air);
            if let Some(i) = i {
                r[i] += p[0];
                r[i + 1] += p[1];
            }
            if let Some(j) = j {
                r[j] += p[2];
                r[j + 1] += p[3];
            }
            load_norm2 += p.iter().map(|v| v * v).sum::<f64>();
            if let Some(jac) = jac.as_mut() {
                let k = self.element.stiffness(f)?;
                // ∂(H, V0)/∂u_J = K, ∂/∂u_I = −K.
                let blocks: [(Option<usize>, Option<usize>, f64); 4] =
                    [(i, i, -1.0), (i, j, 1.0), (j, i, 1.0), (j, j, -1.0)];
                for (row, col, sign) in blocks {
                    if let (Some(a), Some(b)) = (row, col) {
                        for (p_, q_) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
                            jac[(a + p_) * m + b + q_] += sign * k[p_][q_];
                        }
                    }
                }
                // Drag-load derivatives by forward differences over the element's free DOFs.
                let delta = 1e-6 * self.element.length_m.max(1.0);
                for col in [i, j] {
                    let Some(col) = col else { continue };
                    for c in 0..2 {
                        let mut u2 = st.u.clone();
                        u2[col + c] += delta;
                        let (xi2, zi2) = self.position(&u2, e);
                        let (xj2, zj2) = self.position(&u2, e + 1);
                        let f2 = self.element.solve(xj2 - xi2, zj2 - zi2, Some(f))?.0;
                        let p2 = self.drag_loads(model, f2, zi2, air);
                        for (rowdof, off) in [(i, 0usize), (j, 2usize)] {
                            if let Some(rd) = rowdof {
                                jac[rd * m + col + c] += (p2[off] - p[off]) / delta;
                                jac[(rd + 1) * m + col + c] += (p2[off + 1] - p[off + 1]) / delta;
                            }
                        }
                    }
                }
            }
        }
        if let Some(jac) = jac.as_mut() {
            // Balloon load follows the top node's height.
            let dz = 1e-4;
            let (fd2, lift2, _) = self.balloon_load(model, z_top + dz)?;
            jac[(m - 2) * m + m - 1] += (fd2 - fd) / dz;
            jac[(m - 1) * m + m - 1] += (lift2 - lift) / dz;
        }
        Ok((r, load_norm2.sqrt(), jac))
    }
}

fn vec_norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Solve the FE tether of released length `length_m` under the design's balloon and wind.
///
/// # Errors
/// [`Error::InvalidParameter`] for a non-positive length or fewer than one element;
/// [`Error::NoConvergence`] with the residual history when Newton fails even with small load
/// steps (never a hang: every loop is bounded).
pub fn solve(model: &Model, length_m: f64, options: &FemOptions) -> Result<FemSolution> {
    crate::error::positive("tether_length_m", length_m)?;
    if options.elements == 0 || options.elements > 2000 {
        return Err(Error::InvalidParameter {
            field: "elements".into(),
            value: options.elements as f64,
            expected: "an integer within [1, 2000]".into(),
        });
    }
    crate::ascent::check_flies(model)?;
    let n = options.elements;
    let element = Element {
        length_m: length_m / n as f64,
        axial_stiffness_n: model.axial_stiffness_n,
        weight_n_per_m: model.tether_weight_n_per_m,
    };
    let problem = Problem {
        element,
        n,
        gauss: gauss_legendre(options.gauss_points.max(1)),
    };
    // Start, relax by force marches (cheap, robust), then Newton to quadratic convergence.
    let start = match options.start {
        Start::Continuous => continuous_start(model, length_m, n)?,
        Start::Vertical => None,
    };
    let u0 = match start {
        Some(u) => u,
        None => vertical_shape(model, element, length_m, n)?,
    };
    let forces = problem.solve_elements(&u0, &[])?;
    // An infinite relaxation tolerance skips the force marches (Newton from the start itself).
    let relaxed = if options.relax_tolerance_m.is_finite() {
        problem.relax(
            model,
            State { u: u0, forces },
            options.relax_tolerance_m,
            200,
        )
    } else {
        Ok((State { u: u0, forces }, 0))
    };
    let newton_result = relaxed
        .as_ref()
        .ok()
        .map(|(st, _)| newton(&problem, model, st.clone(), options));
    let (state, iterations, load_steps, history, picard) = match (relaxed, newton_result) {
        (Ok((_, picard)), Some(Ok((st, its, hist)))) => (st, its, 1, hist, picard),
        _ => {
            let (st, its, steps, hist) = vertical_start(&problem, model, length_m, options)?;
            (st, its, steps, hist, 0)
        }
    };
    let (r, _, _) = problem.residual(model, &state, false)?;
    let (x_top, z_top) = problem.position(&state.u, n);
    let top = state.forces[n - 1];
    let mut nodes = Vec::new();
    let samples = options.samples_per_element.max(1);
    for e in (0..n).rev() {
        let (xi, zi) = problem.position(&state.u, e);
        for k in (0..=samples).rev() {
            if e != n - 1 && k == samples {
                continue; // shared with the element above
            }
            let s = element.length_m * k as f64 / samples as f64;
            let (x, z, t, theta) = element.point(state.forces[e], s);
            nodes.push(Node {
                arc_length_m: length_m - (e as f64 * element.length_m + s),
                drift_m: xi + x,
                altitude_m: zi + z,
                tension_n: t,
                angle_rad: theta,
            });
        }
    }
    let wl = element.weight_n_per_m * element.length_m;
    Ok(FemSolution {
        tether_length_m: length_m,
        altitude_m: z_top + 0.5 * model.diameter_m(),
        drift_m: x_top,
        tension_top_n: norm(top.horizontal_n, top.vertical_n + wl),
        tension_ground_n: norm(state.forces[0].horizontal_n, state.forces[0].vertical_n),
        deformed_length_m: state
            .forces
            .iter()
            .map(|f| element.deformed_length_m(*f))
            .sum(),
        elements: n,
        relaxation_iterations: picard,
        iterations,
        load_steps,
        residual_n: vec_norm(&r),
        residual_history_n: history,
        nodes,
    })
}

/// The continuous method's nodes at the element ends, anchor first (None if it has no
/// equilibrium at this length).
fn continuous_start(model: &Model, length_m: f64, n: usize) -> Result<Option<Vec<f64>>> {
    let spacing = length_m / n as f64;
    let s = match crate::ascent::profile(
        model,
        crate::Method::Continuous,
        length_m,
        crate::ascent::Lookup::Root,
        spacing,
    ) {
        Ok(s) => s,
        Err(Error::LengthBeyondMax { .. }) => return Ok(None),
        Err(e) => return Err(e),
    };
    if s.nodes.len() != n + 1 {
        return Ok(None);
    }
    // nodes run balloon → anchor; FE free nodes are 1..=n from the anchor up
    Ok(Some(
        s.nodes
            .iter()
            .rev()
            .skip(1)
            .flat_map(|p| [p.drift_m, p.altitude_m])
            .collect(),
    ))
}

/// The vertical hanging tether under the net lift at the balloon altitude ≈ L + D/2.
fn vertical_shape(model: &Model, element: Element, length_m: f64, n: usize) -> Result<Vec<f64>> {
    let w = model.tether_weight_n_per_m;
    let lift = model
        .balloon_at(length_m + 0.5 * model.diameter_m())
        .map(|b| b.forces.net_lift_n)
        .unwrap_or(0.0);
    if lift - w * length_m <= 0.0 {
        return Err(Error::NoConvergence {
            what: "finite-element tether".into(),
            detail: format!(
                "no vertical start: net lift {lift:.1} N cannot hold {length_m} m of tether"
            ),
        });
    }
    let mut u = vec![0.0; 2 * n];
    let mut z = 0.0;
    for k in 1..=n {
        // tension at the element's middle, from the ground up: T = lift − w (L − s)
        let s_mid = (k as f64 - 0.5) * element.length_m;
        let t = lift - w * (length_m - s_mid);
        z += element.length_m * (1.0 + t / element.axial_stiffness_n);
        u[2 * (k - 1) + 1] = z;
    }
    Ok(u)
}

/// Fallback: from the vertical hanging tether, the wind in load steps halved on failure, each
/// solved by Newton with line search.
fn vertical_start(
    problem: &Problem,
    model: &Model,
    length_m: f64,
    options: &FemOptions,
) -> Result<(State, usize, usize, Vec<f64>)> {
    let n = problem.n;
    let element = problem.element;
    let scaled = |lambda: f64| -> Result<Model> {
        let mut c = model.config.clone();
        c.wind.reference_speed_m_per_s *= lambda;
        Model::new(&c)
    };
    let u = vertical_shape(model, element, length_m, n)?;
    let forces = problem.solve_elements(&u, &[])?;
    let mut state = State { u, forces };
    let (mut done, mut step) = (0.0f64, 1.0f64);
    let (mut iterations, mut load_steps) = (0usize, 0usize);
    let mut history = Vec::new();
    let mut failures = Vec::new();
    while done < 1.0 {
        let target = (done + step).min(1.0);
        let m = scaled(target)?;
        match newton(problem, &m, state.clone(), options) {
            Ok((st, its, hist)) => {
                state = st;
                iterations += its;
                load_steps += 1;
                history = hist;
                done = target;
                step = (2.0 * step).min(1.0);
            }
            Err(hist) => {
                failures.push(format!(
                    "wind factor {target:.4}: ‖R‖ {}",
                    hist.iter()
                        .map(|r| format!("{r:.2e}"))
                        .collect::<Vec<_>>()
                        .join(" ")
                ));
                step *= 0.5;
                if step < 1.0 / 256.0 {
                    return Err(Error::NoConvergence {
                        what: format!("finite-element tether ({n} elements, L = {length_m} m)"),
                        detail: failures.join("; "),
                    });
                }
            }
        }
    }
    Ok((state, iterations, load_steps, history))
}

/// Relative residual at which the line search may stall on rounding noise.
const ROUND_OFF_FLOOR: f64 = 1e-7;

type NewtonResult = std::result::Result<(State, usize, Vec<f64>), Vec<f64>>;

/// Newton–Raphson with backtracking line search at one load level; Err carries the history.
fn newton(p: &Problem, model: &Model, mut st: State, opt: &FemOptions) -> NewtonResult {
    let mut history = Vec::new();
    for it in 0..=opt.max_iterations {
        let Ok((r, load, jac)) = p.residual(model, &st, true) else {
            return Err(history);
        };
        let rn = vec_norm(&r);
        history.push(rn);
        if !rn.is_finite() {
            return Err(history);
        }
        if rn <= opt.tolerance * load.max(1e-300) {
            return Ok((st, it, history));
        }
        if it == opt.max_iterations {
            break;
        }
        let Some(mut jac) = jac else {
            return Err(history);
        };
        let mut du: Vec<f64> = r.iter().map(|v| -v).collect();
        if linear::solve_in_place(&mut jac, &mut du).is_err() {
            return Err(history);
        }
        let mut alpha = 1.0;
        let accepted = loop {
            let u2: Vec<f64> = st.u.iter().zip(&du).map(|(u, d)| u + alpha * d).collect();
            let trial = p.solve_elements(&u2, &st.forces).ok().and_then(|forces| {
                let s2 = State { u: u2, forces };
                let rn2 = p
                    .residual(model, &s2, false)
                    .ok()
                    .map(|(r2, _, _)| vec_norm(&r2))?;
                (rn2.is_finite() && rn2 < (1.0 - 1e-4 * alpha) * rn).then_some(s2)
            });
            match trial {
                Some(s2) => break Some(s2),
                None if alpha > 1.0 / 1024.0 => alpha *= 0.5,
                None => break None,
            }
        };
        match accepted {
            Some(s2) => st = s2,
            // No decrease possible: converged if already at the round-off floor (chord
            // differences of absolute positions times EA/L_e), failed otherwise.
            None if rn <= ROUND_OFF_FLOOR * load => return Ok((st, it, history)),
            None => return Err(history),
        }
    }
    Err(history)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;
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

    #[test]
    fn single_element_without_tether_drag_is_the_closed_form_elastic_catenary() {
        // Wind on the balloon only: the top force (F_D, F_B − W_bal) at the converged altitude,
        // the chord must equal Eqs 27–28 for H = F_D, V₀ = lift − wL.
        let mut c = Config::default();
        c.model.tether_drag = Some(false);
        let m = Model::new(&c).unwrap();
        let l = 900.0;
        let s = solve(
            &m,
            l,
            &FemOptions {
                elements: 1,
                ..FemOptions::default()
            },
        )
        .unwrap();
        let b = m.balloon_at(s.altitude_m).unwrap().forces;
        let el = Element {
            length_m: l,
            axial_stiffness_n: m.axial_stiffness_n,
            weight_n_per_m: m.tether_weight_n_per_m,
        };
        let (lx, lz) = el.projections(EndForces {
            horizontal_n: b.drag_n,
            vertical_n: b.net_lift_n - m.tether_weight_n_per_m * l,
        });
        assert_relative_eq!(s.drift_m, lx, max_relative = 1e-8);
        assert_relative_eq!(s.altitude_m - 2.5, lz, max_relative = 1e-8);
        assert_relative_eq!(s.tension_top_n, b.tension_n, max_relative = 1e-8);
    }

    #[test]
    fn no_wind_single_element_is_the_elastic_hanging_tether() {
        let mut c = Config::default();
        c.wind.reference_speed_m_per_s = 0.0;
        let m = Model::new(&c).unwrap();
        let s = solve(
            &m,
            800.0,
            &FemOptions {
                elements: 1,
                ..FemOptions::default()
            },
        )
        .unwrap();
        // Closed form: top height z = L + (T_g L + w L²/2)/EA with T_g = lift(H) − w L.
        let w = m.tether_weight_n_per_m;
        let top = s.altitude_m - 2.5;
        let lift = m.balloon_at(s.altitude_m).unwrap().forces.net_lift_n;
        let tg = lift - w * 800.0;
        let z = 800.0 + (tg * 800.0 + 0.5 * w * 800.0 * 800.0) / m.axial_stiffness_n;
        assert_relative_eq!(top, z, max_relative = 1e-10);
        assert_eq!(s.drift_m, 0.0);
        assert_relative_eq!(s.tension_ground_n, tg, max_relative = 1e-8);
    }
}

#[cfg(test)]
mod jacobian_check {
    use super::*;
    use crate::config::Config;

    #[test]
    fn assembled_jacobian_matches_finite_differences_of_the_residual() {
        let model = Model::new(&Config::default()).unwrap();
        let (n, length_m) = (20, 1000.0);
        let element = Element {
            length_m: length_m / n as f64,
            axial_stiffness_n: model.axial_stiffness_n,
            weight_n_per_m: model.tether_weight_n_per_m,
        };
        let p = Problem {
            element,
            n,
            gauss: gauss_legendre(8),
        };
        let u = continuous_start(&model, length_m, n).unwrap().unwrap();
        let forces = p.solve_elements(&u, &[]).unwrap();
        let st = State {
            u: u.clone(),
            forces,
        };
        let (r0, _, jac) = p.residual(&model, &st, true).unwrap();
        let jac = jac.unwrap();
        let m = 2 * n;
        let mut worst: (f64, usize, usize, f64, f64) = (0.0, 0, 0, 0.0, 0.0);
        for col in 0..m {
            let h = 1e-7;
            let mut up = u.clone();
            up[col] += h;
            let mut um = u.clone();
            um[col] -= h;
            let rp = p
                .residual(
                    &model,
                    &State {
                        forces: p.solve_elements(&up, &st.forces).unwrap(),
                        u: up,
                    },
                    false,
                )
                .unwrap()
                .0;
            let rm = p
                .residual(
                    &model,
                    &State {
                        forces: p.solve_elements(&um, &st.forces).unwrap(),
                        u: um,
                    },
                    false,
                )
                .unwrap()
                .0;
            for row in 0..m {
                let fd = (rp[row] - rm[row]) / (2.0 * h);
                let an = jac[row * m + col];
                let err = (fd - an).abs() / (1.0 + fd.abs().max(an.abs()) * 1e-3);
                if err > worst.0 {
                    worst = (err, row, col, an, fd);
                }
            }
        }
        let _ = r0;
        assert!(
            worst.0 < 1.0,
            "worst entry row {} col {}: analytic {} vs fd {}",
            worst.1,
            worst.2,
            worst.3,
            worst.4
        );
    }
}
