//! Convergence of the segment method to the continuous one as K → 0 (BENCHMARKS.md):
//! `cargo run --release --example convergence`.
//!
//! For three balloons, at released lengths 25 %, 60 %, 90 % of L_max and at L_max itself,
//! the relative gap between the segment method (K = 0.1, 0.05, 0.025 m) and the continuous
//! method in H, X and the top tension, and the observed order log2(gap(K)/gap(K/2)) of each.
//! Profiles use the root on L(H); the maxima are root-found for both methods. The ground
//! threshold ε is 0 here: the continuum stops at h = 0 exactly, and ε = 1 mm would add a
//! K-independent bias of about ε/H to H.

use aerostat::ascent::{self, Lookup};
use aerostat::{Config, Method, Model};

fn main() -> Result<(), aerostat::Error> {
    let cases: [(&str, f64, f64); 3] = [
        ("Table 1 (D 5 m, v 3 m/s)", 5.0, 3.0),
        ("D 3.5 m, v 1 m/s", 3.5, 1.0),
        ("D 9 m, v 5 m/s", 9.0, 5.0),
    ];
    println!("| balloon | L | K [m] | ΔH/H | ΔX/X | ΔT_top/T_top | order H | order X | order T |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for (name, d, v) in cases {
        let mut base = Config::default();
        base.balloon.diameter_m = d;
        base.wind.reference_speed_m_per_s = v;
        base.numerics.ground_tolerance_m = 0.0;
        let cont = Model::new(&base)?;
        let top = ascent::reach(&cont, Method::Continuous, None).map(|r| r.top)?;
        for frac in [0.25, 0.6, 0.9, 1.0] {
            let mut previous: Option<[f64; 3]> = None;
            for k in [0.1, 0.05, 0.025] {
                let mut c = base.clone();
                c.numerics.segment_length_m = k;
                let seg = Model::new(&c)?;
                let (gh, gx, gt, label) = if frac < 1.0 {
                    let l = frac * top.max_length_m;
                    let a = ascent::profile(&cont, Method::Continuous, l, Lookup::Root, 0.0)?;
                    let b = ascent::profile(&seg, Method::Segments, l, Lookup::Root, 0.0)?;
                    (
                        (b.altitude_m - a.altitude_m) / a.altitude_m,
                        (b.drift_m - a.drift_m) / a.drift_m,
                        (b.tension_top_n - a.tension_top_n) / a.tension_top_n,
                        format!("{l:.1} m"),
                    )
                } else {
                    let b = ascent::reach(&seg, Method::Segments, None).map(|r| r.top)?;
                    (
                        (b.max_altitude_m - top.max_altitude_m) / top.max_altitude_m,
                        (b.drift_at_max_length_m - top.drift_at_max_length_m)
                            / top.drift_at_max_length_m,
                        f64::NAN,
                        format!(
                            "L_max {:.1} m (ΔL/L {:.1e})",
                            top.max_length_m,
                            (b.max_length_m - top.max_length_m) / top.max_length_m
                        ),
                    )
                };
                let gaps = [gh.abs(), gx.abs(), gt.abs()];
                let order = |i: usize| match previous {
                    Some(p) if gaps[i].is_finite() => format!("{:.2}", (p[i] / gaps[i]).log2()),
                    _ => String::new(),
                };
                let t = if gt.is_nan() {
                    "–".to_owned()
                } else {
                    format!("{gt:.1e}")
                };
                println!(
                    "| {name} | {label} | {k} | {gh:.1e} | {gx:.1e} | {t} | {} | {} | {} |",
                    order(0),
                    order(1),
                    order(2)
                );
                previous = Some(gaps);
            }
        }
    }
    Ok(())
}
