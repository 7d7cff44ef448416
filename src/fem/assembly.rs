//! The FE model assembled: the mesh state (free node positions, element end forces), the
//! external loads (the balloon at the top node, the tether drag by Gauss–Legendre quadrature
//! along each element, split with linear shape functions), the residual R = P + f with its
//! Jacobian (element stiffness blocks plus finite-difference load derivatives), the
//! force-march relaxation, and the Newton [`System`] that [`crate::numerics::newton`] solves.

use crate::error::{Error, Result};
use crate::model::Model;
use crate::numerics::newton::System;

use super::element::{Element, EndForces};

pub(super) struct Problem {
    /// The element every segment of the mesh is.
    pub element: Element,
    /// Number of elements.
    pub n: usize,
    /// Gauss–Legendre points on [0, 1] for the drag loads.
    pub gauss: Vec<(f64, f64)>,
}

/// State of the mesh: free node positions (nodes 1..=n, x then z) and element forces.
#[derive(Clone)]
pub(super) struct State {
    pub u: Vec<f64>,
    pub forces: Vec<EndForces>,
}

impl Problem {
    /// The mesh of `n` equal elements of the design's tether, `length_m` long, with
    /// `gauss_points` Gauss–Legendre points per element for the drag loads.
    pub(super) fn new(model: &Model, length_m: f64, n: usize, gauss_points: usize) -> Self {
        Self {
            element: Element {
                length_m: length_m / n as f64,
                axial_stiffness_n: model.axial_stiffness_n,
                weight_n_per_m: model.tether_weight_n_per_m,
            },
            n,
            gauss: crate::numerics::quadrature::gauss_legendre(gauss_points.max(1)),
        }
    }

    pub(super) fn position(&self, u: &[f64], node: usize) -> (f64, f64) {
        if node == 0 {
            (0.0, 0.0)
        } else {
            (u[2 * (node - 1)], u[2 * (node - 1) + 1])
        }
    }

    pub(super) fn solve_elements(&self, u: &[f64], warm: &[EndForces]) -> Result<Vec<EndForces>> {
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
    pub(super) fn balloon_load(&self, model: &Model, z_top: f64) -> Result<(f64, f64, (f64, f64))> {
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
            let q = model.tether_normal_drag_n(
                h,
                theta.cos().max(0.0),
                d / stretch.sqrt(),
                stretch,
                balloon_air,
            );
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
    pub(super) fn relax(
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
    pub(super) fn residual(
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

/// The mesh under one design's loads, as a Newton system.
pub(super) struct Loaded<'a> {
    pub problem: &'a Problem,
    pub model: &'a Model,
}

impl System for Loaded<'_> {
    type State = State;

    fn residual(&self, st: &State, jacobian: bool) -> Option<(Vec<f64>, f64, Option<Vec<f64>>)> {
        self.problem.residual(self.model, st, jacobian).ok()
    }

    fn moved(&self, st: &State, du: &[f64], alpha: f64) -> Option<State> {
        let u2: Vec<f64> = st.u.iter().zip(du).map(|(u, d)| u + alpha * d).collect();
        let forces = self.problem.solve_elements(&u2, &st.forces).ok()?;
        Some(State { u: u2, forces })
    }
}

#[cfg(test)]
mod jacobian_check {
    use super::*;
    use crate::config::Config;

    /// The entries of the assembled Jacobian that differ from central differences of the
    /// residual by more than 1e-5 relative (with a 1e-5 N/m floor, far below the smallest
    /// entries that matter: the drag and balloon-load derivatives, ~0.05 N/m; the central
    /// difference's own error is ~1e-6 N/m here), as (row, column, analytic, difference).
    fn mismatches(config: &Config) -> Vec<(usize, usize, f64, f64)> {
        let model = Model::new(config).unwrap();
        let (n, length_m) = (20, 1000.0);
        let p = Problem::new(&model, length_m, n, 8);
        let u = super::super::test_start(&model, length_m, n);
        let forces = p.solve_elements(&u, &[]).unwrap();
        let st = State {
            u: u.clone(),
            forces,
        };
        let jac = p.residual(&model, &st, true).unwrap().2.unwrap();
        let m = 2 * n;
        let residual_at = |u: Vec<f64>| {
            let forces = p.solve_elements(&u, &st.forces).unwrap();
            p.residual(&model, &State { forces, u }, false).unwrap().0
        };
        let mut bad = Vec::new();
        for col in 0..m {
            let h = 1e-7;
            let mut up = u.clone();
            up[col] += h;
            let mut um = u.clone();
            um[col] -= h;
            let (rp, rm) = (residual_at(up), residual_at(um));
            for row in 0..m {
                let fd = (rp[row] - rm[row]) / (2.0 * h);
                let an = jac[row * m + col];
                if (fd - an).abs() > 1e-5 + 1e-5 * fd.abs().max(an.abs()) {
                    bad.push((row, col, an, fd));
                }
            }
        }
        bad
    }

    #[test]
    fn assembled_jacobian_matches_finite_differences_of_the_residual() {
        // the printed equations: each element's loads depend on its own nodes only, and every
        // entry is exact
        let paper = Config {
            model: crate::config::ModelSettings {
                profile: crate::config::ModelProfile::Paper,
                ..Default::default()
            },
            ..Config::default()
        };
        let bad = mismatches(&paper);
        assert!(bad.is_empty(), "{bad:?}");
        // HATASIM takes the tether's air at the balloon: every element's drag then depends on
        // the top node's height too, a coupling the Jacobian leaves out (≤ 1e-3 N/m against
        // stiffness entries of ~1e2 N/m; Newton's convergence does not need it). Only that
        // column differs, and only by that little.
        let bad = mismatches(&Config::default());
        let m = 40;
        assert!(!bad.is_empty(), "the omitted coupling is measurable");
        for (row, col, an, fd) in bad {
            assert!(
                col == m - 1 && row < m - 2,
                "row {row} col {col}: {an} vs {fd}"
            );
            assert!(an == 0.0 && fd.abs() < 1e-3, "row {row}: {fd}");
        }
    }
}
