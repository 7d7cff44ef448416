//! Property tests (proptest): invariants of the model over random designs.

use aerostat::atmosphere::Atmosphere;
use aerostat::config::{AtmosphereExponents, Config};
use aerostat::continuum::march_continuous;
use aerostat::{ascent, Method, Model};
use proptest::prelude::*;

fn design(d: f64, v: f64) -> Model {
    let mut c = Config::default();
    c.balloon.diameter_m = d;
    c.wind.reference_speed_m_per_s = v;
    Model::new(&c).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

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
    fn balloon_force_balance_closes(d in 2.8..10.0f64, v in 0.0..8.0f64, h in 3.0..4000.0f64) {
        let m = design(d, v);
        let f = m.balloon_at(h).unwrap().forces;
        let scale = f.buoyancy_n;
        let vertical = f.buoyancy_n - f.weight_n - f.tension_n * f.angle_rad.cos();
        let horizontal = f.drag_n - f.tension_n * f.angle_rad.sin();
        prop_assert!(vertical.abs() < 1e-9 * scale && horizontal.abs() < 1e-9 * scale);
    }

    #[test]
    fn tension_increases_from_the_ground_to_the_balloon(d in 3.0..10.0f64, v in 0.5..6.0f64, u in 0.05..0.95f64) {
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
    #![proptest_config(ProptestConfig::with_cases(12))]

    #[test]
    fn altitude_and_drift_increase_with_released_length(d in 3.0..10.0f64, v in 0.5..6.0f64) {
        let a = ascent::ascent(&design(d, v), Method::Continuous).unwrap();
        prop_assert!(a.path.len() > 10);
        for pair in a.path.windows(2) {
            prop_assert!(pair[1].tether_length_m > pair[0].tether_length_m);
            prop_assert!(pair[1].altitude_m > pair[0].altitude_m);
            prop_assert!(pair[1].drift_m >= pair[0].drift_m);
        }
        for p in &a.path {
            prop_assert!(p.tether_length_m.is_finite() && p.drift_m.is_finite() && p.stress_max_pa.is_finite());
        }
    }
}
