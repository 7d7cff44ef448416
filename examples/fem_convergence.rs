//! Mesh convergence of the finite-element tether (BENCHMARKS.md):
//! `cargo run --release --example fem_convergence`.
//!
//! Table 1 at L = 1000 m and at the largest length all methods reach: the FE model with 5 to
//! 160 elements against the continuous method (relative gaps in H, X, top tension; largest
//! shape and tension gaps), Newton iterations and final residual; then Newton residual
//! sequences without the force-march relaxation.

use aerostat::ascent::reach;
use aerostat::fem::FemOptions;
use aerostat::{verify, Config, Method, Model};
use std::time::Instant;

fn main() -> Result<(), aerostat::Error> {
    let m = Model::new(&Config::default())?;
    let l_max = reach(&m, Method::Continuous, None)?
        .top
        .max_length_m
        .min(reach(&m, Method::Segments, None)?.top.max_length_m);
    println!("| L [m] | elements | ΔH/H | ΔX/X | ΔT_top/T_top | shape gap [m] | tension gap [%] | Newton its | ‖R‖ [N] | time |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for l in [1000.0, l_max] {
        for n in [5, 10, 20, 40, 80, 160] {
            let t = Instant::now();
            let c = verify::compare(
                &m,
                l,
                &FemOptions {
                    elements: n,
                    ..FemOptions::default()
                },
            )?;
            let dt = t.elapsed();
            let v = &c.verification;
            let (f, k) = (&v.methods.fem, &v.methods.continuous);
            println!(
                "| {l:.1} | {n} | {:+.1e} | {:+.1e} | {:+.1e} | {:.3} | {:.4} | {} | {:.1e} | {:.1} ms |",
                f.altitude_m / k.altitude_m - 1.0,
                f.drift_m / k.drift_m - 1.0,
                f.tension_top_n / k.tension_top_n - 1.0,
                v.gaps.fem_vs_continuous.shape_m,
                v.gaps.fem_vs_continuous.tension_percent,
                c.fem.iterations,
                c.fem.residual_n,
                dt.as_secs_f64() * 1e3
            );
        }
    }
    println!();
    for n in [5, 40] {
        let f = aerostat::verify::solve_fem(
            &m,
            1000.0,
            &FemOptions {
                elements: n,
                relax_tolerance_m: f64::INFINITY,
                ..FemOptions::default()
            },
        )?;
        let seq: Vec<String> = f
            .residual_history_n
            .iter()
            .map(|r| format!("{r:.2e}"))
            .collect();
        println!(
            "Newton without relaxation, {n} elements, L = 1000 m: ‖R‖ = {} N",
            seq.join(" → ")
        );
    }
    Ok(())
}
