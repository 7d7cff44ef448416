//! Cross-module physics checks: the paper's published example, analytic limits, and the
//! agreement of the segment and continuous methods.

use aerostat::ascent::{self, Lookup};
use aerostat::config::{Config, ModelProfile, ModelSettings};
use aerostat::tether::march_continuous;
use aerostat::tether::{march_segments, March};
use aerostat::{Method, Model};
use approx::assert_relative_eq;

fn model(f: impl FnOnce(&mut Config)) -> Model {
    let mut c = Config::default();
    f(&mut c);
    Model::new(&c).expect("valid config")
}

/// Checkpoints of the authors' tool on Table 1 (shared/paper/hatasim-code-notes.md, first
/// section): H_max 1052.18 m, L_max 1657.5 m, at L = 1000 m H 863.5 m, X 477.90 m,
/// T 537.99 N = 19.03 MPa; max tension over the ascent 579.08 N at the first step.
#[test]
fn published_table_1_example_with_the_segment_method() {
    let m = model(|_| {});
    let a = ascent::ascent(&m, Method::Segments).unwrap();
    let s = &a.summary;
    assert!(
        (s.max_altitude_m - 1052.18).abs() <= 0.05,
        "H_max {}",
        s.max_altitude_m
    );
    assert!(
        (s.max_length_m - 1657.5).abs() <= 2.0,
        "L_max {}",
        s.max_length_m
    );
    assert_relative_eq!(s.max_tension_n, 579.08, max_relative = 1e-4);
    assert_eq!(s.max_tension_altitude_m, 3.5);
    assert_relative_eq!(s.max_tension_length_m, 1.0, max_relative = 1e-12);
    // First evaluated altitude is D/2 + 1 m (code notes §4).
    assert_eq!(a.path[0].altitude_m, 3.5);

    let p = ascent::profile(&m, Method::Segments, 1000.0, Lookup::Root, 1.0).unwrap();
    assert_relative_eq!(p.altitude_m, 863.5, max_relative = 1e-3);
    assert_relative_eq!(p.drift_m, 477.90, max_relative = 1e-3);
    assert_relative_eq!(p.tension_top_n, 537.99, max_relative = 1e-3);
    assert_relative_eq!(
        p.tension_top_n / m.tether_area_m2,
        19.03e6,
        max_relative = 1e-3
    );
}

#[test]
fn nearest_step_lookup_picks_a_recorded_step() {
    let m = model(|_| {});
    let p = ascent::profile(&m, Method::Segments, 1500.0, Lookup::NearestStep, 1.0).unwrap();
    // The tool's query lands several metres from the request (code notes §5: 1500 → 1502.2,
    // printed to 0.1 m): the same recorded step.
    assert!(
        (p.released_length_m - 1502.2).abs() < 0.05,
        "{}",
        p.released_length_m
    );
    let exact = ascent::profile(&m, Method::Segments, 1500.0, Lookup::Root, 1.0).unwrap();
    assert!((exact.released_length_m - 1500.0).abs() < 1e-9);
    assert!(
        (p.altitude_m - 0.5).fract().abs() < 1e-9,
        "nearest step altitude {} is on the 1 m grid",
        p.altitude_m
    );
}

#[test]
fn the_continuous_method_meets_the_published_numbers_too() {
    let m = model(|_| {});
    let p = ascent::profile(&m, Method::Continuous, 1000.0, Lookup::Root, 1.0).unwrap();
    assert_relative_eq!(p.altitude_m, 863.5, max_relative = 1e-3);
    assert_relative_eq!(p.drift_m, 477.90, max_relative = 1e-3);
    assert_relative_eq!(p.tension_top_n, 537.99, max_relative = 1e-3);
    let top = ascent::max_altitude(&m, Method::Continuous).unwrap();
    assert!(
        (top.max_altitude_m - 1052.18).abs() < 0.1,
        "{}",
        top.max_altitude_m
    );
    assert!(
        (top.max_length_m - 1657.5).abs() < 2.0,
        "{}",
        top.max_length_m
    );
}

/// No published number exists for the printed equations (the paper's figures are HATASIM's),
/// so the profile gap is checked across the two methods instead: the segment march and the
/// continuum ODE must find the same gap, to the segment method's discretisation (K = 0.1 m:
/// a few cm in H_max, code notes §3), and the gap must be one the switches explain (the paper
/// lower: g = 9.80665 and the printed exponents give less lift per m³).
#[test]
fn the_paper_profile_gap_is_the_same_by_both_methods() {
    let gap = |method| {
        let h = ascent::max_altitude(&model(|_| {}), method).unwrap();
        let p = ascent::max_altitude(
            &model(|c| c.model = ModelSettings::of(ModelProfile::Paper)),
            method,
        )
        .unwrap();
        h.max_altitude_m - p.max_altitude_m
    };
    let (continuous, segments) = (gap(Method::Continuous), gap(Method::Segments));
    assert!(continuous > 0.0, "{continuous}");
    assert!(
        (continuous - segments).abs() < 0.05,
        "continuous {continuous} vs segments {segments}"
    );
}

#[test]
fn no_wind_ascent_reaches_the_no_wind_maximum_altitude() {
    let m = model(|c| c.wind.reference_speed_m_per_s = 0.0);
    let nw = m.no_wind_max_altitude_m().unwrap();
    for method in [Method::Continuous, Method::Segments] {
        let a = ascent::ascent(&m, method).unwrap();
        assert!(a.path.iter().all(|p| p.drift_m == 0.0));
        // The tether stretches (≈ 0.2 m over 1.7 km), so the elastic ascent goes a little higher.
        let gap = a.summary.max_altitude_m - nw;
        assert!(
            gap > -0.02 && gap < 0.5,
            "{method:?}: {} vs {nw}",
            a.summary.max_altitude_m
        );
    }
}

/// Without tether drag and with an inextensible tether, the tether is a catenary with constant
/// horizontal force H_f = F_D: x(s) = a [asinh(V₀/H_f) − asinh((V₀ − w s)/H_f)],
/// z(s) = z₀ − a [√(1 + (V₀/H_f)²) − √(1 + ((V₀ − w s)/H_f)²)], a = H_f / w.
#[test]
fn without_tether_drag_the_inextensible_tether_is_a_catenary() {
    let m = model(|c| {
        c.model.tether_drag = Some(false);
        c.tether.elastic_modulus_pa = 1e18;
        // compared to 10 µm below: integrate well below that
        c.numerics.ode_relative_tolerance = 1e-11;
    });
    let h = 800.0;
    let s = march_continuous(&m, h, 5.0).unwrap().grounded().unwrap();
    let (hf, v0, w) = (s.balloon_drag_n, s.net_lift_n, m.tether_weight_n_per_m);
    let a = hf / w;
    let z0 = h - 2.5;
    for n in &s.nodes {
        let v = v0 - w * n.arc_length_m;
        let x = a * ((v0 / hf).asinh() - (v / hf).asinh());
        let z = z0 - a * ((1.0 + (v0 / hf).powi(2)).sqrt() - (1.0 + (v / hf).powi(2)).sqrt());
        assert!(
            (s.drift_m - n.drift_m - x).abs() < 1e-5 && (n.altitude_m - z).abs() < 1e-5,
            "s = {}",
            n.arc_length_m
        );
        assert_relative_eq!(n.tension_n, hf.hypot(v), max_relative = 1e-9);
    }
    // Ground end: the released length is where the catenary reaches z = 0.
    assert!(s.nodes.last().unwrap().altitude_m.abs() < 1e-6);
    let seg = march_segments(&m, h, false).unwrap().grounded().unwrap();
    assert_relative_eq!(
        seg.continuous_length_m,
        s.released_length_m,
        max_relative = 2e-4
    );
}

/// The three balloons of the convergence study (BENCHMARKS.md).
fn study_balloons() -> Vec<(&'static str, Model)> {
    vec![
        ("Table 1", model(|_| {})),
        (
            "D 3.5 m, v 1 m/s",
            model(|c| {
                c.balloon.diameter_m = 3.5;
                c.wind.reference_speed_m_per_s = 1.0;
            }),
        ),
        (
            "D 9 m, v 5 m/s",
            model(|c| {
                c.balloon.diameter_m = 9.0;
                c.wind.reference_speed_m_per_s = 5.0;
            }),
        ),
    ]
}

/// Continuous vs the segment method (K = 0.1 m) at the same released length, including L_max:
/// within 0.05 % in H, X and the top tension.
#[test]
fn continuous_and_segment_methods_agree_within_0_05_percent() {
    for (name, m) in study_balloons() {
        let top = ascent::max_altitude(&m, Method::Continuous).unwrap();
        let rel = |a: f64, b: f64| ((a - b) / b).abs();
        // HATASIM's stepped maximum: H_max agrees; its L_max and X_max are ill-conditioned
        // (a 0.01 m step in H moves L by ~1 m), so those are compared on the root-found maxima.
        let stepped = ascent::max_altitude(&m, Method::Segments).unwrap();
        assert!(
            rel(stepped.max_altitude_m, top.max_altitude_m) < 5e-4,
            "{name}: stepped H_max"
        );
        let seg_top = ascent::reach(&m, Method::Segments, None)
            .map(|r| r.top)
            .unwrap();
        assert!(
            rel(seg_top.max_altitude_m, top.max_altitude_m) < 5e-4,
            "{name}: H_max"
        );
        assert!(
            rel(seg_top.max_length_m, top.max_length_m) < 5e-4,
            "{name}: L_max {} vs {}",
            seg_top.max_length_m,
            top.max_length_m
        );
        // At L_max the bottom of the tether lies along the ground, so X moves with L one for
        // one and the segment method's O(K) length error shows directly in X: for the 3.5 m
        // balloon (X_max 113 m) one segment is 0.09 %. Require 0.05 % or two segments.
        let gap_x = (seg_top.drift_at_max_length_m - top.drift_at_max_length_m).abs();
        assert!(
            gap_x
                < (5e-4 * top.drift_at_max_length_m).max(2.0 * m.config.numerics.segment_length_m),
            "{name}: X at L_max {} vs {}",
            seg_top.drift_at_max_length_m,
            top.drift_at_max_length_m
        );
        for frac in [0.25, 0.6, 0.9, 0.999] {
            let l = frac * top.max_length_m;
            let c = ascent::profile(&m, Method::Continuous, l, Lookup::Root, 0.0).unwrap();
            let s = ascent::profile(&m, Method::Segments, l, Lookup::Root, 0.0).unwrap();
            assert!(
                rel(s.altitude_m, c.altitude_m) < 5e-4,
                "{name} L {l}: H {} vs {}",
                s.altitude_m,
                c.altitude_m
            );
            // HATASIM's X counts the whole last segment, up to K sin θ_ground past the anchor.
            let tol_x =
                5e-4 * c.drift_m + m.config.numerics.segment_length_m * c.angle_ground_rad.sin();
            assert!(
                (s.drift_m - c.drift_m).abs() < tol_x,
                "{name} L {l}: X {} vs {}",
                s.drift_m,
                c.drift_m
            );
            assert!(
                rel(s.tension_top_n, c.tension_top_n) < 5e-4,
                "{name} L {l}: T"
            );
        }
    }
}

/// The segment method converges to the continuous one as K → 0 at a fixed balloon altitude:
/// the released length at first order (whole-segment stop and upper-node values), the drift
/// at least as fast (observed: second order). The ground threshold ε is set to 0 here, since
/// the continuum stops exactly at h = 0 and ε = 1 mm would add a K-independent bias
/// ε / cos θ_ground to L.
#[test]
fn segment_method_converges_at_first_order_in_k() {
    for (name, base) in study_balloons() {
        let h = 0.8
            * ascent::max_altitude(&base, Method::Continuous)
                .unwrap()
                .max_altitude_m;
        let c = march_continuous(&base, h, 0.0).unwrap().grounded().unwrap();
        let errors: Vec<(f64, f64)> = [0.1, 0.05, 0.025]
            .iter()
            .map(|&k| {
                let mut cfg = base.config.clone();
                cfg.numerics.segment_length_m = k;
                cfg.numerics.ground_tolerance_m = 0.0;
                let s = match march_segments(&Model::new(&cfg).unwrap(), h, true).unwrap() {
                    March::Grounded(s) => s,
                    other => panic!("{name}: {other:?}"),
                };
                // HATASIM's X counts the whole last segment, part of which is below ground;
                // interpolate to the ground crossing instead, as the length is.
                let (a, b) = (s.nodes[s.nodes.len() - 2], s.nodes[s.nodes.len() - 1]);
                // Nodes are in the anchor frame: the drift at the ground crossing is X minus
                // the interpolated position there.
                let at_ground = a.drift_m
                    + (b.drift_m - a.drift_m) * a.altitude_m / (a.altitude_m - b.altitude_m);
                let x = s.drift_m - at_ground;
                (
                    (s.continuous_length_m - c.released_length_m).abs(),
                    (x - c.drift_m).abs(),
                )
            })
            .collect();
        for w in errors.windows(2) {
            let order_l = (w[0].0 / w[1].0).log2();
            let order_x = (w[0].1 / w[1].1).log2();
            assert!(
                (0.8..1.25).contains(&order_l),
                "{name}: order in L {order_l} ({errors:?})"
            );
            assert!(order_x > 0.8, "{name}: order in X {order_x} ({errors:?})");
        }
    }
}

mod finite_elements {
    use super::*;
    use aerostat::fem::{FemOptions, Start};
    use aerostat::verify;

    /// The largest length every method reaches (the segment method's L_max is up to one
    /// segment shorter).
    fn common_max_length(m: &Model) -> f64 {
        let c = ascent::reach(m, Method::Continuous, None)
            .map(|r| r.top)
            .unwrap()
            .max_length_m;
        let s = ascent::reach(m, Method::Segments, None)
            .map(|r| r.top)
            .unwrap()
            .max_length_m;
        c.min(s)
    }

    /// Paper §4.2: FE and the force-balance methods agree. Table 1 at L = 1000 m and at L_max:
    /// H, X and the top tension to 0.1 %, the shapes to 0.5 m everywhere.
    #[test]
    fn fem_agrees_with_the_segment_and_continuous_methods() {
        let m = model(|_| {});
        for l in [1000.0, common_max_length(&m)] {
            let c = verify::compare(&m, l, &FemOptions::default()).unwrap();
            let v = &c.verification;
            for (name, other) in [
                ("continuous", &v.methods.continuous),
                ("segments", &v.methods.segments),
            ] {
                let f = &v.methods.fem;
                let rel = |a: f64, b: f64| ((a - b) / b).abs();
                assert!(
                    rel(f.altitude_m, other.altitude_m) < 1e-3,
                    "L {l} {name}: H"
                );
                assert!(rel(f.drift_m, other.drift_m) < 1e-3, "L {l} {name}: X");
                assert!(
                    rel(f.tension_top_n, other.tension_top_n) < 1e-3,
                    "L {l} {name}: T"
                );
            }
            assert!(
                v.max_shape_gap_m < 0.5,
                "L {l}: shape gap {}",
                v.max_shape_gap_m
            );
            assert!(
                v.max_tension_gap_percent < 0.1,
                "L {l}: tension gap {}",
                v.max_tension_gap_percent
            );
            assert!(c.fem.residual_n < 1e-6, "residual {}", c.fem.residual_n);
        }
    }

    /// More elements converge on the continuum at second order (the drag is lumped to nodes
    /// with linear shape functions).
    #[test]
    fn more_elements_converge_at_second_order() {
        let m = model(|_| {});
        let c = ascent::profile(&m, Method::Continuous, 1000.0, Lookup::Root, 0.0).unwrap();
        let gaps: Vec<f64> = [10, 20, 40]
            .iter()
            .map(|&n| {
                let f = aerostat::verify::solve_fem(
                    &m,
                    1000.0,
                    &FemOptions {
                        elements: n,
                        ..FemOptions::default()
                    },
                )
                .unwrap();
                (f.altitude_m - c.altitude_m).abs()
            })
            .collect();
        for w in gaps.windows(2) {
            let order = (w[0] / w[1]).log2();
            assert!((1.7..2.3).contains(&order), "order {order} ({gaps:?})");
        }
    }

    /// The FE equilibrium is the model's own: started from the vertical tether (wind in load
    /// steps if needed) it is the same as from the continuous solution.
    #[test]
    fn the_fem_answer_does_not_depend_on_the_start() {
        let m = model(|_| {});
        let opts = |start| FemOptions {
            elements: 20,
            start,
            ..FemOptions::default()
        };
        let a = aerostat::verify::solve_fem(&m, 1200.0, &opts(Start::Continuous)).unwrap();
        let b = aerostat::verify::solve_fem(&m, 1200.0, &opts(Start::Vertical)).unwrap();
        assert_relative_eq!(a.altitude_m, b.altitude_m, max_relative = 1e-9);
        assert_relative_eq!(a.drift_m, b.drift_m, max_relative = 1e-9);
        assert_relative_eq!(a.tension_ground_n, b.tension_ground_n, max_relative = 1e-8);
    }

    /// Newton without the force-march relaxation, from the continuous start: converges, and
    /// quadratically at the end (each residual below a constant times the previous squared).
    #[test]
    fn newton_converges_quadratically_near_the_solution() {
        let m = model(|_| {});
        let f = aerostat::verify::solve_fem(
            &m,
            1000.0,
            &FemOptions {
                elements: 5,
                relax_tolerance_m: f64::INFINITY,
                ..FemOptions::default()
            },
        )
        .unwrap();
        let h = &f.residual_history_n;
        assert!(h.len() >= 4, "{h:?}");
        // the last steps above the round-off floor (1e-6 N)
        let tail: Vec<f64> = h.iter().copied().filter(|r| *r > 1e-6).collect();
        let k = tail.len();
        assert!(k >= 3, "{h:?}");
        let (r0, r1, r2) = (tail[k - 3], tail[k - 2], tail[k - 1]);
        // Quadratic: r_{k+1} ≈ C r_k² with C not growing, so the contraction accelerates.
        let (c1, c2) = (r1 / (r0 * r0), r2 / (r1 * r1));
        assert!(c2 < 10.0 * c1, "C grew from {c1} to {c2}: {h:?}");
        assert!(
            r2 / r1 < 0.2 * (r1 / r0),
            "contraction did not accelerate: {h:?}"
        );
    }
}

mod measured_wind {
    use super::*;
    use aerostat::config::WindProfileKind;

    /// (H_max, L_max, X at L_max) and (H, X) at L = 1000 m of the Table 1 balloon.
    fn answers(c: &Config) -> [f64; 5] {
        let m = Model::new(c).unwrap();
        let r = ascent::reach(&m, Method::Continuous, None).unwrap();
        let p = ascent::profile(&m, Method::Continuous, 1000.0, Lookup::Root, 0.0).unwrap();
        [
            r.top.max_altitude_m,
            r.top.max_length_m,
            r.top.drift_at_max_length_m,
            p.altitude_m,
            p.drift_m,
        ]
    }

    #[test]
    fn a_table_sampling_the_power_law_every_metre_gives_the_power_laws_answers() {
        let base = Config::default();
        let w = &base.wind;
        let mut c = base.clone();
        c.wind.profile = WindProfileKind::Table;
        c.wind.heights_m = (0..=3000).map(f64::from).collect();
        c.wind.speeds_m_per_s = c
            .wind
            .heights_m
            .iter()
            .map(|&h| w.reference_speed_m_per_s * (h / w.reference_height_m).powf(w.shear_exponent))
            .collect();
        let (p, t) = (answers(&base), answers(&c));
        for (k, (a, b)) in p.iter().zip(&t).enumerate() {
            // linear between metres: the chord of h^0.2 is off by < 1e-4 relative above ~2 m
            assert_relative_eq!(*a, *b, max_relative = 1e-4);
            assert!(
                a != b || k == 0,
                "answer {k}: identical, the table cannot be in use"
            );
        }
    }

    #[test]
    fn a_uniform_two_point_table_is_the_power_law_without_shear() {
        // Tight tolerance: the continuum march restarts at the table's level (100 m), so the
        // two runs differ by the integrator's error, and L_max (where the tether meets the
        // ground tangentially) amplifies it to ~4e-7 at the default 1e-8.
        let mut flat = Config::default();
        flat.wind.shear_exponent = 0.0;
        flat.numerics.ode_relative_tolerance = 1e-12;
        let mut table = flat.clone();
        table.wind.shear_exponent = 0.2;
        table.wind.profile = WindProfileKind::Table;
        table.wind.heights_m = vec![0.0, 100.0];
        table.wind.speeds_m_per_s = vec![3.0, 3.0];
        let (a, b) = (answers(&flat), answers(&table));
        for (x, y) in a.iter().zip(&b) {
            assert_relative_eq!(*x, *y, max_relative = 1e-9);
        }
        // and a table is not the power law: the sheared wind drifts the balloon farther
        assert!(answers(&Config::default())[4] > a[4]);
    }
}
