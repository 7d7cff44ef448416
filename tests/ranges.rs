//! No in-range value fails to converge: every field of `Config::validate` set, one at a time
//! on Table 1, to both ends of its documented range and values between, and the FE check over
//! its documented element counts. An answer may be a refusal that names the physics (a balloon
//! too small to lift itself, a tether too heavy, a tropopause in the way), never a solver that
//! did not converge (issue 23, item 10: `verify --elements 1000` and a light, stiff tether).

use aerostat::fem::FemOptions;
use aerostat::{Config, Error, Method, Model};

/// (field, setter, in-range values) for every numeric range `Config::validate` checks.
type Setter = fn(&mut Config, f64);

fn fields() -> Vec<(&'static str, Setter, Vec<f64>)> {
    vec![
        (
            "balloon.diameter_m",
            |c, v| c.balloon.diameter_m = v,
            vec![3.0, 5.0, 15.0, 100.0, 1000.0],
        ),
        (
            "balloon.envelope_mass_kg",
            |c, v| c.balloon.envelope_mass_kg = v,
            vec![0.0, 1.0, 30.0],
        ),
        (
            "balloon.payload_mass_kg",
            |c, v| c.balloon.payload_mass_kg = v,
            vec![0.0, 1.0, 20.0],
        ),
        (
            "tether.diameter_m",
            |c, v| c.tether.diameter_m = v,
            vec![1e-4, 1e-3, 6e-3, 2e-2],
        ),
        (
            "tether.density_kg_per_m3",
            |c, v| c.tether.density_kg_per_m3 = v,
            vec![1.0, 10.0, 100.0, 1000.0, 25_000.0],
        ),
        (
            "tether.elastic_modulus_pa",
            |c, v| c.tether.elastic_modulus_pa = v,
            vec![1e6, 1e8, 1e10, 1e12, 1e16, 1e20],
        ),
        (
            "wind.reference_speed_m_per_s",
            |c, v| c.wind.reference_speed_m_per_s = v,
            vec![0.0, 0.5, 5.0, 20.0, 40.0],
        ),
        (
            "wind.reference_height_m",
            |c, v| c.wind.reference_height_m = v,
            vec![0.01, 1.0, 10.0, 1000.0],
        ),
        (
            "wind.shear_exponent",
            |c, v| c.wind.shear_exponent = v,
            vec![0.0, 0.1, 0.5, 1.0],
        ),
        (
            "site.ground_altitude_m",
            |c, v| c.site.ground_altitude_m = v,
            vec![-500.0, 0.0, 3000.0, 8000.0],
        ),
        (
            "numerics.ode_relative_tolerance",
            |c, v| c.numerics.ode_relative_tolerance = v,
            vec![1e-14, 1e-12, 1e-8, 1e-5, 1e-3],
        ),
        (
            "numerics.path_tolerance_m",
            |c, v| c.numerics.path_tolerance_m = v,
            vec![1e-3, 0.05, 10.0, 1000.0],
        ),
    ]
}

/// Err only for a solver that failed; a refusal naming the physics is an answer.
fn converged<T>(what: &str, r: aerostat::Result<T>) -> Result<(), String> {
    match r {
        Err(e @ Error::NoConvergence { .. }) => Err(format!("{what}: {e}")),
        _ => Ok(()),
    }
}

#[test]
fn the_ascent_converges_for_every_in_range_value_of_every_field() {
    let mut failures = Vec::new();
    let mut answered = 0;
    for (field, set, values) in fields() {
        for v in values {
            let mut c = Config::default();
            set(&mut c, v);
            assert!(c.validate().is_ok(), "{field} = {v} should be in range");
            let Ok(model) = Model::new(&c) else { continue };
            let what = format!("{field} = {v}");
            let ascent = aerostat::ascent(&model, Method::Continuous);
            if let Ok(a) = &ascent {
                answered += 1;
                // and the profile halfway up the tether
                let l = 0.5 * a.summary.max_length_m;
                let p = aerostat::profile(&model, Method::Continuous, l, Default::default(), 0.0);
                if let Err(e) = converged(&format!("{what}, profile at {l} m"), p) {
                    failures.push(e);
                }
            }
            if let Err(e) = converged(&what, ascent) {
                failures.push(e);
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // the test must not pass by every case refusing
    assert!(answered > 40, "only {answered} ascents answered");
}

#[test]
fn the_finite_element_check_converges_over_its_documented_element_counts() {
    let model = Model::new(&Config::default()).unwrap();
    let mut failures = Vec::new();
    for elements in [1, 2, 40, 200, 500, 1000, 2000] {
        for length_m in [10.0, 1000.0, 1600.0] {
            let options = FemOptions {
                elements,
                ..Default::default()
            };
            match aerostat::verify(&model, length_m, &options) {
                Ok(c) => {
                    // an answer that agrees with the continuous method (to the mesh's error
                    // once there are elements enough to bend with the drag), not merely one
                    let gap = c.verification.gaps.fem_vs_continuous.shape_m;
                    let allowed = if elements >= 40 { 1.0 } else { 0.1 * length_m };
                    assert!(
                        gap.is_finite() && gap < allowed,
                        "{elements} elements at {length_m} m: gap {gap} m"
                    );
                }
                Err(e) => failures.push(format!("{elements} elements at {length_m} m: {e}")),
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
