//! Drag curves: smooth sphere C_D(Re) (paper Eq 12) and circular cylinder in cross-flow
//! C_dn(Re) (paper Eq 21), with their Reynolds numbers (Eqs 13, 22).
//!
//! Both curves are piecewise and jump at their breakpoints (the sphere's drag crisis at
//! Re = 2·10⁵; the cylinder at Re = 1, 100 and 2·10⁵). A Reynolds number of 0 (no wind) has no
//! drag coefficient: callers must give zero drag directly (see [`sphere_drag_n`]); HATASIM
//! computes 24/0 there and fails.

/// Reynolds number Re = ρ v ℓ / μ (paper Eqs 13, 22) [-].
pub fn reynolds(
    density_kg_per_m3: f64,
    speed_m_per_s: f64,
    length_m: f64,
    viscosity_pa_s: f64,
) -> f64 {
    density_kg_per_m3 * speed_m_per_s * length_m / viscosity_pa_s
}

/// Drag coefficient of a smooth sphere (paper Eq 12) [-]:
/// 24/Re (Re ≤ 1); 24/Re (1 + 0.15 Re^0.687) (Re ≤ 10³, Schiller–Naumann); 0.47 (Re ≤ 2·10⁵);
/// 0.2 above (drag crisis). `re` must be > 0.
pub fn sphere_drag_coefficient(re: f64) -> f64 {
    if re <= 1.0 {
        24.0 / re
    } else if re <= 1e3 {
        24.0 / re * (1.0 + 0.15 * re.powf(0.687))
    } else if re <= 2e5 {
        0.47
    } else {
        0.2
    }
}

/// Normal drag coefficient of a circular cylinder (paper Eq 21) [-]:
/// 8π/(Re (2 − ln Re)) (Re ≤ 1); 1 + 10/Re^e (Re ≤ 100; e = 2/3 printed, 0.667 in HATASIM);
/// 1.2 (Re ≤ 2·10⁵); 0.3 above. `re` must be > 0.
pub fn cylinder_normal_drag_coefficient(re: f64, exponent: f64) -> f64 {
    if re <= 1.0 {
        8.0 * std::f64::consts::PI / (re * (2.0 - re.ln()))
    } else if re <= 100.0 {
        1.0 + 10.0 / re.powf(exponent)
    } else if re <= 2e5 {
        1.2
    } else {
        0.3
    }
}

/// Drag force of a sphere F_D = ½ ρ v² (π D²/4) C_D(Re_D) (paper Eq 11) [N]; 0 when v = 0.
pub fn sphere_drag_n(
    density_kg_per_m3: f64,
    speed_m_per_s: f64,
    diameter_m: f64,
    viscosity_pa_s: f64,
) -> f64 {
    if speed_m_per_s <= 0.0 {
        return 0.0;
    }
    let re = reynolds(density_kg_per_m3, speed_m_per_s, diameter_m, viscosity_pa_s);
    if re <= 1.0 {
        // Stokes: ½ ρ v² (π D²/4)·24/Re = 3π μ D v, written so that a vanishing speed (Re
        // underflowing to 0) gives a vanishing force, not ∞·0
        return 3.0 * std::f64::consts::PI * viscosity_pa_s * diameter_m * speed_m_per_s;
    }
    let area_m2 = std::f64::consts::PI * diameter_m * diameter_m / 4.0;
    0.5 * density_kg_per_m3 * speed_m_per_s * speed_m_per_s * area_m2 * sphere_drag_coefficient(re)
}

/// The Reynolds numbers where the cylinder curve of Eq 21 changes formula: its pieces are
/// 0 (Re ≤ 1), 1 (≤ 100), 2 (≤ 2·10⁵) and 3 (above).
pub const CYLINDER_BREAKS: [f64; 3] = [1.0, 100.0, 2e5];

/// The piece of the cylinder curve (Eq 21) that holds Reynolds number `re` (see
/// [`CYLINDER_BREAKS`]).
pub fn cylinder_piece(re: f64) -> usize {
    CYLINDER_BREAKS.iter().filter(|&&b| re > b).count()
}

/// The Reynolds numbers that bound piece `piece` of the cylinder curve (below, above).
pub fn cylinder_piece_bounds(piece: usize) -> (f64, f64) {
    let lo = piece
        .checked_sub(1)
        .and_then(|k| CYLINDER_BREAKS.get(k))
        .copied()
        .unwrap_or(f64::NEG_INFINITY);
    let hi = CYLINDER_BREAKS.get(piece).copied().unwrap_or(f64::INFINITY);
    (lo, hi)
}

/// Normal drag per unit *stretched* length of a cylinder of (deformed) diameter d in a cross-flow
/// of normal speed v_n = v cos θ: q = ½ ρ v_n² d C_dn(Re_d) (paper Eq 18 divided by K + ΔL) [N/m];
/// 0 when v_n = 0.
pub fn cylinder_normal_drag_n_per_m(
    density_kg_per_m3: f64,
    normal_speed_m_per_s: f64,
    diameter_m: f64,
    viscosity_pa_s: f64,
    exponent: f64,
) -> f64 {
    let re = reynolds(
        density_kg_per_m3,
        normal_speed_m_per_s,
        diameter_m,
        viscosity_pa_s,
    );
    cylinder_normal_drag_on_piece_n_per_m(
        cylinder_piece(re),
        density_kg_per_m3,
        normal_speed_m_per_s,
        diameter_m,
        viscosity_pa_s,
        exponent,
    )
}

/// [`cylinder_normal_drag_n_per_m`] with the formula of piece `piece` of Eq 21 whatever the
/// Reynolds number: each piece extended smoothly past its ends, as an integrator that keeps to
/// one piece per step needs (the Stokes piece only up to Re = e², where it is singular: NaN
/// beyond, which the integrator answers with a shorter step).
pub fn cylinder_normal_drag_on_piece_n_per_m(
    piece: usize,
    density_kg_per_m3: f64,
    normal_speed_m_per_s: f64,
    diameter_m: f64,
    viscosity_pa_s: f64,
    exponent: f64,
) -> f64 {
    if normal_speed_m_per_s <= 0.0 {
        return 0.0;
    }
    let re = reynolds(
        density_kg_per_m3,
        normal_speed_m_per_s,
        diameter_m,
        viscosity_pa_s,
    );
    let dynamic =
        0.5 * density_kg_per_m3 * normal_speed_m_per_s * normal_speed_m_per_s * diameter_m;
    match piece {
        0 => {
            // ½ ρ v² d·8π/(Re (2 − ln Re)) = 4π μ v/(2 − ln Re): finite (→ 0) as Re → 0
            let denominator = 2.0 - re.ln();
            if denominator <= 0.0 {
                return f64::NAN;
            }
            4.0 * std::f64::consts::PI * viscosity_pa_s * normal_speed_m_per_s / denominator
        }
        1 => dynamic * (1.0 + 10.0 / re.powf(exponent)),
        2 => dynamic * 1.2,
        _ => dynamic * 0.3,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn the_stokes_forms_equal_the_curves_and_vanish_with_the_speed() {
        let (rho, mu, d) = (1.2, 1.8e-5, 0.006);
        let v = 1e-3; // Re = 0.4
        let re = reynolds(rho, v, d, mu);
        assert!(re < 1.0);
        let curve =
            0.5 * rho * v * v * std::f64::consts::PI * d * d / 4.0 * sphere_drag_coefficient(re);
        assert_relative_eq!(sphere_drag_n(rho, v, d, mu), curve, max_relative = 1e-12);
        let curve = 0.5 * rho * v * v * d * cylinder_normal_drag_coefficient(re, 2.0 / 3.0);
        assert_relative_eq!(
            cylinder_normal_drag_n_per_m(rho, v, d, mu, 2.0 / 3.0),
            curve,
            max_relative = 1e-12
        );
        // a subnormal speed: Re underflows, the force is tiny and finite (was ∞·0 = NaN)
        for f in [
            sphere_drag_n(rho, 5e-324, d, mu),
            cylinder_normal_drag_n_per_m(rho, 5e-324, d, mu, 2.0 / 3.0),
        ] {
            assert!(f.is_finite() && (0.0..1e-300).contains(&f), "{f}");
        }
    }

    #[test]
    fn sphere_pieces_at_their_breakpoints() {
        assert_eq!(sphere_drag_coefficient(1.0), 24.0);
        assert_eq!(sphere_drag_coefficient(0.5), 48.0);
        assert_relative_eq!(
            sphere_drag_coefficient(1000.0),
            0.024 * (1.0 + 0.15 * 1000f64.powf(0.687)),
            max_relative = 1e-14
        );
        assert_eq!(sphere_drag_coefficient(1000.0 + 1e-9), 0.47);
        assert_eq!(sphere_drag_coefficient(2e5), 0.47);
        assert_eq!(sphere_drag_coefficient(2e5 * (1.0 + 1e-12)), 0.2);
        // Schiller–Naumann just above 1 continues from 24·1.15
        assert_relative_eq!(
            sphere_drag_coefficient(1.0 + 1e-12),
            24.0 * 1.15,
            max_relative = 1e-9
        );
    }

    #[test]
    fn cylinder_pieces_at_their_breakpoints() {
        let e = 2.0 / 3.0;
        assert_relative_eq!(
            cylinder_normal_drag_coefficient(1.0, e),
            4.0 * std::f64::consts::PI,
            max_relative = 1e-14
        );
        assert_relative_eq!(
            cylinder_normal_drag_coefficient(1.0 + 1e-12, e),
            11.0,
            max_relative = 1e-9
        );
        assert_relative_eq!(
            cylinder_normal_drag_coefficient(100.0, e),
            1.0 + 10.0 / 100f64.powf(e),
            max_relative = 1e-14
        );
        assert_eq!(cylinder_normal_drag_coefficient(100.0 + 1e-9, e), 1.2);
        assert_eq!(cylinder_normal_drag_coefficient(2e5, e), 1.2);
        assert_eq!(cylinder_normal_drag_coefficient(2.1e5, e), 0.3);
        // HATASIM's 0.667 differs from 2/3 by 0.05 % at Re = 50
        let r = cylinder_normal_drag_coefficient(50.0, 0.667)
            / cylinder_normal_drag_coefficient(50.0, e);
        assert!((r - 1.0).abs() < 1e-3 && r != 1.0);
    }

    #[test]
    fn no_wind_means_no_drag_not_nan() {
        assert_eq!(sphere_drag_n(1.2, 0.0, 5.0, 1.8e-5), 0.0);
        assert_eq!(
            cylinder_normal_drag_n_per_m(1.2, 0.0, 0.006, 1.8e-5, 0.667),
            0.0
        );
    }

    #[test]
    fn sphere_drag_is_half_rho_v2_a_cd() {
        let f = sphere_drag_n(1.2, 5.0, 5.0, 1.8e-5);
        let re = 1.2 * 5.0 * 5.0 / 1.8e-5;
        assert!(re > 2e5);
        assert_relative_eq!(
            f,
            0.5 * 1.2 * 25.0 * std::f64::consts::PI * 25.0 / 4.0 * 0.2,
            max_relative = 1e-14
        );
    }

    #[test]
    fn each_cylinder_piece_is_the_curve_inside_it_and_smooth_past_its_ends() {
        let (rho, d, mu) = (1.2, 0.004, 1.8e-5);
        for v in [1e-4, 3e-3, 0.05, 0.3, 1.0, 5.0, 40.0, 900.0] {
            let re = reynolds(rho, v, d, mu);
            let p = cylinder_piece(re);
            let (lo, hi) = cylinder_piece_bounds(p);
            assert!(lo < re && re <= hi, "Re {re} in piece {p}");
            assert_eq!(
                cylinder_normal_drag_on_piece_n_per_m(p, rho, v, d, mu, 2.0 / 3.0),
                cylinder_normal_drag_n_per_m(rho, v, d, mu, 2.0 / 3.0),
                "v {v}"
            );
        }
        // piece 1 at Re = 150 is 1 + 10/150^(2/3), not the 1.2 of piece 2
        let v = 150.0 * mu / (rho * d);
        let q1 = cylinder_normal_drag_on_piece_n_per_m(1, rho, v, d, mu, 2.0 / 3.0);
        let q2 = cylinder_normal_drag_on_piece_n_per_m(2, rho, v, d, mu, 2.0 / 3.0);
        assert_relative_eq!(
            q1 / q2,
            (1.0 + 10.0 / 150f64.powf(2.0 / 3.0)) / 1.2,
            max_relative = 1e-12
        );
        // the Stokes piece past Re = e² has no value
        assert!(
            cylinder_normal_drag_on_piece_n_per_m(0, rho, 10.0 * mu / (rho * d), d, mu, 0.667)
                .is_nan()
        );
    }
}
