//! No in-range value fails to converge: every numeric parameter set, one at a time on Table 1,
//! to both ends of its range and values between, and the FE check over its documented element
//! counts. An answer may be a refusal that names the physics (a balloon
//! too small to lift itself, a tether too heavy, a tropopause in the way), never a solver that
//! did not converge (issue 23, item 10: `verify --elements 1000` and a light, stiff tether).

use aerostat::config::parameters::{Range, PARAMETERS};
use aerostat::fem::FemOptions;
use aerostat::{Config, Error, Method, Model};

/// (field, setter, in-range values) for every numeric parameter: both ends of its range (an open
/// end nudged inside), its default and values between, each valid on Table 1 (a value that
/// another parameter's range refuses, the smallest step above the first, is left out).
type Setter = fn(&mut Config, f64);

fn fields() -> Vec<(&'static str, Setter, Vec<f64>)> {
    PARAMETERS
        .iter()
        .map(|p| {
            let (lo, hi) = p.ends(&Config::default());
            let nudge = |v: f64, toward: f64| v + (toward - v) * 1e-6;
            let (lo, hi) = match p.range {
                Range::AboveTo(..) => (nudge(lo, hi), hi),
                Range::Open(..) => (nudge(lo, hi), nudge(hi, lo)),
                _ => (lo, hi),
            };
            let mut values = vec![lo, p.default_value(), hi, lo + 0.25 * (hi - lo)];
            if lo > 0.0 {
                values.push((lo * hi).sqrt());
            }
            values.retain(|&v| {
                let mut c = Config::default();
                (p.set)(&mut c, v);
                c.validate().is_ok()
            });
            (p.field, p.set, values)
        })
        .collect()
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
