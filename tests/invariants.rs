//! Property tests (proptest): invariants of the model over random designs.

use aerostat::atmosphere::Atmosphere;
use aerostat::config::{AtmosphereExponents, Config};
use aerostat::tether::march_continuous;
use aerostat::{ascent, Method, Model};
use proptest::prelude::*;

/// Just above the smallest diameter that lifts Table 1's 10 kg at sea level (2.6297 m).
const LIFT_OFF_M: f64 = 2.631;

/// Buoyancy, weight and drag of Table 1's balloon of diameter `d` at centre height `h` in a
/// power-law wind of `v` at 10 m, from the paper's equations written out here (ISA with the
/// derived exponent g/(R L), g = 9.8 as HATASIM; Eqs 1–5, 9–13), not from aerostat's code.
fn by_hand(d: f64, v: f64, h: f64) -> (f64, f64, f64) {
    let g = 9.8;
    let t = 288.15 - 0.0065 * h;
    let n = g / (287.0 * 0.0065);
    let r = t / 288.15;
    let p = 101_325.0 * r.powf(n);
    let rho = 1.225 * r.powf(n - 1.0);
    let rho_he = p / (2077.0 * t);
    let mu = 1.79e-5 * r.powf(1.5) * (288.15 + 110.4) / (t + 110.4);
    let volume = std::f64::consts::PI * d.powi(3) / 6.0;
    let wind = v * (h / 10.0).powf(0.2);
    let re = rho * wind * d / mu;
    let cd = if re <= 1.0 {
        24.0 / re
    } else if re <= 1e3 {
        24.0 / re * (1.0 + 0.15 * re.powf(0.687))
    } else if re <= 2e5 {
        0.47
    } else {
        0.2
    };
    let drag = if wind > 0.0 {
        0.5 * rho * wind * wind * std::f64::consts::PI * d * d / 4.0 * cd
    } else {
        0.0
    };
    (rho * g * volume, (10.0 + rho_he * volume) * g, drag)
}

/// Cases per property: `default`, or PROPTEST_CASES when set (`make proptest-long`: 2,000).
/// (An explicit `with_cases` would otherwise ignore the variable.)
fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn design(d: f64, v: f64) -> Model {
    let mut c = Config::default();
    c.balloon.diameter_m = d;
    c.wind.reference_speed_m_per_s = v;
    Model::new(&c).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(48)))]

    #[test]
    fn density_pressure_and_temperature_fall_with_altitude(h in 0.0..10_000.0f64, dh in 1.0..900.0f64) {
        let atm = Atmosphere::new(0.0, AtmosphereExponents::Derived, 9.8);
        let (a, b) = (atm.at(h).unwrap(), atm.at(h + dh).unwrap());
        prop_assert!(b.density_kg_per_m3 < a.density_kg_per_m3);
        prop_assert!(b.pressure_pa < a.pressure_pa);
        prop_assert!(b.helium_density_kg_per_m3 < a.helium_density_kg_per_m3);
        prop_assert!(b.temperature_k < a.temperature_k);
    }

    #[test]
    fn balloon_forces_equal_the_papers_equations_by_hand_and_balance(d in LIFT_OFF_M..10.0f64, v in 0.0..15.0f64, h in 3.0..4000.0f64) {
        let f = design(d, v).balloon_at(h).unwrap().forces;
        let (buoyancy, weight, drag) = by_hand(d, v, h);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1e-300);
        prop_assert!(close(f.buoyancy_n, buoyancy), "F_B {} vs {buoyancy}", f.buoyancy_n);
        prop_assert!(close(f.weight_n, weight), "W {} vs {weight}", f.weight_n);
        prop_assert!(close(f.drag_n, drag) || drag == 0.0 && f.drag_n == 0.0, "F_D {} vs {drag}", f.drag_n);
        // Eq 7–8 with the hand forces: T cos θ = F_B − W, T sin θ = F_D
        let scale = buoyancy;
        prop_assert!((f.tension_n * f.angle_rad.cos() - (buoyancy - weight)).abs() < 1e-9 * scale);
        prop_assert!((f.tension_n * f.angle_rad.sin() - drag).abs() < 1e-9 * scale);
    }

    #[test]
    fn tension_increases_from_the_ground_to_the_balloon(d in LIFT_OFF_M..10.0f64, v in 0.5..15.0f64, u in 0.05..0.95f64) {
        let m = design(d, v);
        let top = ascent::max_altitude(&m, Method::Continuous).unwrap();
        let h = 0.5 * d + u * (top.max_altitude_m - 0.5 * d);
        let s = march_continuous(&m, h, 5.0).unwrap().grounded().unwrap();
        for pair in s.nodes.windows(2) {
            prop_assert!(pair[0].tension_n > pair[1].tension_n, "at s = {}", pair[1].arc_length_m);
        }
        prop_assert!(s.tension_ground_n < s.tension_top_n);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(48)))]

    /// Why the ascent never ends with the `overweight` limit (Eq 26, the net lift no longer
    /// carrying the released tether's weight), which no design can reach: a march that meets
    /// the ground keeps the vertical anchor force F_z = T_g cos θ_g ≥ 0, and the tether drag
    /// only takes vertical force away on the way down, so the margin F_B − W − L w is at least
    /// F_z. Both methods, heights up to H_max.
    #[test]
    fn a_march_that_meets_the_ground_is_never_overweight(d in LIFT_OFF_M..10.0f64, v in 0.0..15.0f64, u in 0.0..1.0f64) {
        let m = design(d, v);
        let top = ascent::max_altitude(&m, Method::Continuous).unwrap();
        let h = 0.5 * d + u * (top.max_altitude_m - 0.5 * d);
        for method in [Method::Continuous, Method::Segments] {
            let aerostat::tether::March::Grounded(s) = ascent::march(&m, method, h, false, 0.0).unwrap() else {
                continue; // above this method's own H_max
            };
            let lift = m.balloon_at(h).unwrap().forces.net_lift_n;
            let margin = lift - s.released_length_m * m.tether_weight_n_per_m;
            let f_z = s.tension_ground_n * s.angle_ground_rad.cos();
            prop_assert!(f_z >= -1e-9 * lift, "{method:?}: F_z {f_z} N at the anchor");
            prop_assert!(margin >= f_z - 1e-9 * lift, "{method:?}: margin {margin} N < F_z {f_z} N");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(12)))]

    #[test]
    fn altitude_and_drift_increase_with_released_length(d in LIFT_OFF_M..10.0f64, v in 0.5..15.0f64) {
        let m = design(d, v);
        let a = ascent::ascent(&m, Method::Continuous).unwrap();
        prop_assert!(a.path.len() > 10);
        // the balloon's Reynolds number at a height (Eq 13)
        let re = |h: f64| {
            let b = m.balloon_at(h).unwrap();
            b.air.density_kg_per_m3 * b.forces.wind_speed_m_per_s * d / b.air.viscosity_pa_s
        };
        for pair in a.path.windows(2) {
            prop_assert!(pair[1].altitude_m > pair[0].altitude_m);
            if pair[1].tether_length_m <= pair[0].tether_length_m {
                // Only where the sphere's drag crisis (Eq 12: C_D 0.47 → 0.2 at Re = 2·10⁵)
                // lies between the two heights: the drag drops, the tether stands up, and a
                // slightly shorter tether holds the balloon just above (found by this test at
                // D = 2.87 m, 0.86 m/s: L falls by 4.6 cm of 22 m). The fall is the chord's:
                // at one height, L² − X² stays about the same, so L₀ − L₁ ≈ (X₀² − X₁²)/(2 L₁).
                let (lo, hi) = (re(pair[0].altitude_m), re(pair[1].altitude_m));
                prop_assert!(lo <= 2e5 && hi > 2e5, "L falls at Re {lo}–{hi}, not at the drag crisis");
                let (l0, l1) = (pair[0].tether_length_m, pair[1].tether_length_m);
                let (x0, x1) = (pair[0].drift_m, pair[1].drift_m);
                prop_assert!(x1 < x0, "the drift falls with the drag");
                prop_assert!(l0 - l1 <= 1.5 * (x0 * x0 - x1 * x1) / (2.0 * l1) + 1e-9 * l0, "L {l0} → {l1}, X {x0} → {x1}");
            }
            let crisis = re(pair[0].altitude_m) <= 2e5 && re(pair[1].altitude_m) > 2e5;
            prop_assert!(pair[1].drift_m >= pair[0].drift_m || crisis);
        }
        for p in &a.path {
            prop_assert!(p.tether_length_m.is_finite() && p.drift_m.is_finite() && p.stress_max_pa.is_finite());
        }
    }
}
