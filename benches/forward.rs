//! `make bench`: wall-clock figures of the forward model on one thread, printed as a table
//! (median of repeated runs). Not a test: nothing here asserts on time.
//!
//! Figures: one tether march at L ≈ 1000 m (H = 863.5 m) with each method and its error
//! against the K → 0 limit (continuous, rtol 1e-13); the full Table 1 ascent with each method;
//! the speed ratio at the defaults and at matched accuracy.

use aerostat::tether::march_continuous;
use aerostat::tether::march_segments;
use aerostat::{ascent, Config, Method, Model};
use std::time::{Duration, Instant};

fn median<T>(runs: usize, mut f: impl FnMut() -> T) -> (Duration, T) {
    let mut times = Vec::with_capacity(runs);
    let mut last = None;
    for _ in 0..runs {
        let t = Instant::now();
        last = Some(f());
        times.push(t.elapsed());
    }
    times.sort();
    (times[runs / 2], last.expect("runs > 0"))
}

fn model(f: impl FnOnce(&mut Config)) -> Model {
    let mut c = Config::default();
    f(&mut c);
    Model::new(&c).expect("valid config")
}

fn main() {
    let h = 863.5;
    let reference = march_continuous(
        &model(|c| c.numerics.ode_relative_tolerance = 1e-13),
        h,
        0.0,
    )
    .ok()
    .and_then(|m| m.grounded())
    .expect("reference march");
    let err = |l: f64, x: f64| {
        ((l - reference.released_length_m) / reference.released_length_m)
            .abs()
            .max(((x - reference.drift_m) / reference.drift_m).abs())
    };
    println!("| what | time | evaluations | max rel. error in L, X vs K → 0 |");
    println!("|---|---|---|---|");
    let seg_model = model(|_| {});
    let (t_seg, s) = median(21, || {
        march_segments(&seg_model, h, false)
            .ok()
            .and_then(|m| m.grounded())
    });
    let s = s.expect("segment march");
    let e_seg = err(s.continuous_length_m, s.drift_m);
    println!(
        "| march, segments K = 0.1 m | {:.3} ms | {} | {:.1e} |",
        t_seg.as_secs_f64() * 1e3,
        s.evaluations,
        e_seg
    );
    let mut matched = None;
    for rtol in [1e-8, 1e-6, 1e-4, 1e-3] {
        let m = model(|c| c.numerics.ode_relative_tolerance = rtol);
        let (t, s) = median(201, || {
            march_continuous(&m, h, 0.0).ok().and_then(|m| m.grounded())
        });
        let s = s.expect("continuous march");
        let e = err(s.released_length_m, s.drift_m);
        println!(
            "| march, continuous rtol {rtol:e} | {:.1} µs | {} | {:.1e} |",
            t.as_secs_f64() * 1e6,
            s.evaluations,
            e
        );
        if e <= e_seg {
            matched = Some((rtol, t));
        }
    }
    let (t_seg_ascent, a) = median(3, || ascent::ascent(&seg_model, Method::Segments).ok());
    let a = a.expect("segment ascent");
    println!(
        "| full ascent, segments K = 0.1 m | {:.1} ms | {} | H_max {:.3} m, L_max {:.2} m |",
        t_seg_ascent.as_secs_f64() * 1e3,
        a.summary.evaluations,
        a.summary.max_altitude_m,
        a.summary.max_length_m
    );
    let (t_cont_ascent, a) = median(51, || ascent::ascent(&seg_model, Method::Continuous).ok());
    let a = a.expect("continuous ascent");
    println!(
        "| full ascent, continuous (defaults) | {:.2} ms | {} | H_max {:.3} m, L_max {:.2} m, {} rows |",
        t_cont_ascent.as_secs_f64() * 1e3,
        a.summary.evaluations,
        a.summary.max_altitude_m,
        a.summary.max_length_m,
        a.path.len()
    );
    // `aerostat profile --length-m 1000` (and the Python API's `aerostat.profile(1000)`): the
    // equilibrium at a given length, by root on the ascent, with its node table
    for spacing_m in [1.0, 1000.0] {
        let (t, p) = median(201, || {
            ascent::profile(
                &seg_model,
                Method::Continuous,
                1000.0,
                ascent::Lookup::Root,
                spacing_m,
            )
            .expect("profile at 1000 m")
        });
        println!(
            "| profile at L = 1000 m, continuous, nodes every {spacing_m} m | {:.1} µs | {} | H {:.3} m, {} nodes |",
            t.as_secs_f64() * 1e6,
            p.evaluations,
            p.altitude_m,
            p.nodes.len()
        );
    }
    println!();
    println!(
        "ascent speed-up at the defaults: {:.0}×",
        t_seg_ascent.as_secs_f64() / t_cont_ascent.as_secs_f64()
    );
    if let Some((rtol, t)) = matched {
        println!(
            "march speed-up at matched accuracy (continuous rtol {rtol:e}, error ≤ segments'): {:.0}×",
            t_seg.as_secs_f64() / t.as_secs_f64()
        );
    }
    let e_default = march_continuous(&seg_model, h, 0.0)
        .ok()
        .and_then(|m| m.grounded())
        .map_or(f64::NAN, |s| err(s.released_length_m, s.drift_m));
    // First order in K: the segment method needs K ≈ 0.1 m × (its error / the continuous one)
    // for the continuous default's accuracy, i.e. that many times the segments.
    println!(
        "segments needed to match the continuous default's accuracy: K ≈ {:.1e} m, ≈ {:.0}× the work of K = 0.1 m",
        0.1 * e_default.max(1e-16) / e_seg,
        e_seg / e_default.max(1e-16)
    );
}
