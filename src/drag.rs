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
    if normal_speed_m_per_s <= 0.0 {
        return 0.0;
    }
    let re = reynolds(
        density_kg_per_m3,
        normal_speed_m_per_s,
        diameter_m,
        viscosity_pa_s,
    );
    if re <= 1.0 {
        // ½ ρ v² d·8π/(Re (2 − ln Re)) = 4π μ v/(2 − ln Re): finite (→ 0) as Re → 0
        return 4.0 * std::f64::consts::PI * viscosity_pa_s * normal_speed_m_per_s
            / (2.0 - re.ln());
    }
    0.5 * density_kg_per_m3
        * normal_speed_m_per_s
        * normal_speed_m_per_s
        * diameter_m
        * cylinder_normal_drag_coefficient(re, exponent)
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
}
