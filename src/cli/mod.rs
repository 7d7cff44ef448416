//! The command-line edge: turns arguments into library calls and prints the results. The only
//! module that prints.

mod args;
mod database;
mod inverse;
mod output;
mod plot;

use anyhow::{bail, Result};
use clap::Parser;
use serde::Serialize;
use std::io::Write;

use aerostat::ascent::{self, AscentLimit, Lookup};
use aerostat::{Method, Model};
use args::{Cli, Command};

/// Parse the command line and run it; the exit code on success.
pub fn run() -> Result<u8> {
    let cli = Cli::parse();
    match cli.command {
        Command::Ascent(a) => run_ascent(a),
        Command::Profile(p) => run_profile(p),
        Command::Verify(v) => run_verify(v),
        Command::Build(b) => run_build(b),
        Command::Query(q) => inverse::run_query(q),
        Command::Batch(b) => inverse::run_batch(b),
        Command::Plot(p) => match p {
            args::PlotCommand::Ascent(a) => plot::ascent(a),
            args::PlotCommand::Map(a) => plot::map(a),
            args::PlotCommand::Query(a) => plot::query(a),
            args::PlotCommand::Verify(a) => plot::verify(a),
        },
        Command::Config(d) => {
            let c = d.config()?;
            let text = toml::to_string(&c)?;
            std::io::stdout().write_all(text.as_bytes())?;
            Ok(0)
        }
    }
}

fn limit_text(limit: AscentLimit) -> &'static str {
    match limit {
        AscentLimit::TetherOnGround => {
            "tether meets the ground tangentially (anchor vertical force → 0)"
        }
        AscentLimit::Overweight => "buoyancy no longer carries balloon and tether (Eq 26)",
        AscentLimit::Tropopause => "top of the troposphere model (11 km above sea level)",
    }
}

fn run_ascent(a: args::AscentArgs) -> Result<u8> {
    let config = a.design.config()?;
    let model = Model::new(&config)?;
    let method: Method = a.method.into();
    let result = ascent::ascent(&model, method)?;
    if let Some(path) = &a.out {
        output::write_csv(path, &result.path)?;
    }
    let mut out = std::io::stdout().lock();
    if a.json {
        serde_json::to_writer(&mut out, &result)?;
        writeln!(out)?;
        return Ok(0);
    }
    let s = &result.summary;
    writeln!(
        out,
        "aerostat ascent: D = {} m, model {}, method {}",
        s.diameter_m,
        s.model,
        s.method.name()
    )?;
    writeln!(
        out,
        "  maximum altitude H_max       {:>12.3} m",
        s.max_altitude_m
    )?;
    writeln!(
        out,
        "  released length L_max        {:>12.2} m",
        s.max_length_m
    )?;
    writeln!(
        out,
        "  drift at L_max               {:>12.2} m",
        s.drift_at_max_length_m
    )?;
    writeln!(
        out,
        "  max tension                  {:>12.2} N   (at the balloon, H = {:.2} m, L = {:.2} m)",
        s.max_tension_n, s.max_tension_altitude_m, s.max_tension_length_m
    )?;
    writeln!(
        out,
        "  max stress                   {:>12.4} MPa",
        s.max_stress_pa / 1e6
    )?;
    writeln!(
        out,
        "  min safety factor            {:>12.1}",
        s.min_safety_factor
    )?;
    writeln!(
        out,
        "  no-wind maximum altitude     {:>12.3} m",
        s.no_wind_max_altitude_m
    )?;
    writeln!(out, "  limit: {}", limit_text(s.limit))?;
    writeln!(
        out,
        "  path: {} rows, {} marches, {} evaluations",
        result.path.len(),
        s.marches,
        s.evaluations
    )?;
    if let Some(path) = &a.out {
        writeln!(out, "  path written to {}", path.display())?;
    }
    Ok(0)
}

/// Summary of a profile (JSON `summary`).
#[derive(Debug, Serialize)]
struct ProfileSummary {
    diameter_m: f64,
    tether_length_m: f64,
    altitude_m: f64,
    drift_m: f64,
    tension_top_n: f64,
    tension_ground_n: f64,
    angle_top_rad: f64,
    angle_ground_rad: f64,
    stress_max_pa: f64,
    safety_factor: f64,
    deformed_length_m: f64,
    net_lift_n: f64,
    balloon_drag_n: f64,
    method: Method,
    model: &'static str,
}

fn run_profile(p: args::ProfileArgs) -> Result<u8> {
    let config = p.design.config()?;
    let model = Model::new(&config)?;
    let method: Method = p.method.into();
    if p.nearest_step && method != Method::Segments {
        bail!("--nearest-step applies to --method segments only (the continuous method solves for the exact length)");
    }
    if !(p.node_spacing_m.is_finite() && p.node_spacing_m > 0.0) {
        bail!(
            "--node-spacing-m = {} is invalid: must be finite and > 0",
            p.node_spacing_m
        );
    }
    let lookup = if p.nearest_step {
        Lookup::NearestStep
    } else {
        Lookup::Root
    };
    let s = ascent::profile(&model, method, p.length_m, lookup, p.node_spacing_m)?;
    let stress = s.tension_max_n / model.tether_area_m2;
    let summary = ProfileSummary {
        diameter_m: model.diameter_m(),
        tether_length_m: s.released_length_m,
        altitude_m: s.altitude_m,
        drift_m: s.drift_m,
        tension_top_n: s.tension_top_n,
        tension_ground_n: s.tension_ground_n,
        angle_top_rad: s.angle_top_rad,
        angle_ground_rad: s.angle_ground_rad,
        stress_max_pa: stress,
        safety_factor: config.tether.failure_strength_pa / stress,
        deformed_length_m: s.deformed_length_m,
        net_lift_n: s.net_lift_n,
        balloon_drag_n: s.balloon_drag_n,
        method,
        model: model.options.profile.name(),
    };
    #[derive(Serialize)]
    struct NodeRow {
        arc_length_m: f64,
        drift_m: f64,
        altitude_m: f64,
        tension_n: f64,
        angle_rad: f64,
        stress_pa: f64,
    }
    let rows: Vec<NodeRow> = s
        .nodes
        .iter()
        .map(|n| NodeRow {
            arc_length_m: n.arc_length_m,
            drift_m: n.drift_m,
            altitude_m: n.altitude_m,
            tension_n: n.tension_n,
            angle_rad: n.angle_rad,
            stress_pa: n.tension_n / model.tether_area_m2,
        })
        .collect();
    if let Some(path) = &p.out {
        output::write_csv(path, &rows)?;
    }
    let mut out = std::io::stdout().lock();
    if p.json {
        #[derive(Serialize)]
        struct Doc<'a> {
            summary: &'a ProfileSummary,
            nodes: &'a [NodeRow],
        }
        serde_json::to_writer(
            &mut out,
            &Doc {
                summary: &summary,
                nodes: &rows,
            },
        )?;
        writeln!(out)?;
        return Ok(0);
    }
    let m = &summary;
    writeln!(
        out,
        "aerostat profile: D = {} m, L = {} m, model {}, method {}",
        m.diameter_m,
        p.length_m,
        m.model,
        m.method.name()
    )?;
    writeln!(
        out,
        "  released length L            {:>12.3} m",
        m.tether_length_m
    )?;
    writeln!(
        out,
        "  altitude H                   {:>12.3} m",
        m.altitude_m
    )?;
    writeln!(out, "  drift X                      {:>12.3} m", m.drift_m)?;
    writeln!(
        out,
        "  tension at balloon           {:>12.3} N   ({:.2}° from vertical)",
        m.tension_top_n,
        m.angle_top_rad.to_degrees()
    )?;
    writeln!(
        out,
        "  tension at anchor            {:>12.3} N   ({:.2}° from vertical)",
        m.tension_ground_n,
        m.angle_ground_rad.to_degrees()
    )?;
    writeln!(
        out,
        "  max stress                   {:>12.4} MPa (safety factor {:.1})",
        m.stress_max_pa / 1e6,
        m.safety_factor
    )?;
    writeln!(
        out,
        "  deformed length              {:>12.3} m",
        m.deformed_length_m
    )?;
    writeln!(
        out,
        "  net lift / balloon drag      {:>12.3} N / {:.3} N",
        m.net_lift_n, m.balloon_drag_n
    )?;
    writeln!(out, "  nodes: {}", rows.len())?;
    if let Some(path) = &p.out {
        writeln!(out, "  nodes written to {}", path.display())?;
    }
    Ok(0)
}

fn run_build(b: args::BuildArgs) -> Result<u8> {
    let config = b.design.config()?;
    let shard = b
        .shard
        .as_deref()
        .map(aerostat::sweep::Shard::parse)
        .transpose()?;
    let out = b.out.clone().unwrap_or_else(|| match shard {
        Some(s) => std::path::PathBuf::from(format!(
            "data/design.shard-{}-of-{}.parquet",
            s.index, s.count
        )),
        None => std::path::PathBuf::from(database::DEFAULT_DB),
    });
    let summary = database::build(&config, &b.grid, shard, b.threads, &out)?;
    println!("{summary}");
    Ok(0)
}

fn run_verify(v: args::VerifyArgs) -> Result<u8> {
    let config = v.design.config()?;
    let model = Model::new(&config)?;
    let options = aerostat::fem::FemOptions {
        elements: v.elements,
        start: if v.vertical_start {
            aerostat::fem::Start::Vertical
        } else {
            aerostat::fem::Start::Continuous
        },
        ..Default::default()
    };
    let c = aerostat::verify::compare(&model, v.length_m, &options)?;
    let r = &c.verification;
    let mut out = std::io::stdout().lock();
    if v.json {
        serde_json::to_writer(&mut out, r)?;
        writeln!(out)?;
        return Ok(0);
    }
    let m = &r.methods;
    writeln!(
        out,
        "aerostat verify: D = {} m, L = {} m, model {}",
        model.diameter_m(),
        v.length_m,
        model.options.profile.name()
    )?;
    writeln!(
        out,
        "  {:<22}{:>14}{:>14}{:>14}",
        "", "segments", "continuous", "fem"
    )?;
    let row = |out: &mut std::io::StdoutLock,
               name: &str,
               f: fn(&aerostat::verify::MethodResult) -> f64| {
        writeln!(
            out,
            "  {:<22}{:>14.3}{:>14.3}{:>14.3}",
            name,
            f(&m.segments),
            f(&m.continuous),
            f(&m.fem)
        )
    };
    row(&mut out, "altitude [m]", |x| x.altitude_m)?;
    row(&mut out, "drift [m]", |x| x.drift_m)?;
    row(&mut out, "tension at top [N]", |x| x.tension_top_n)?;
    row(&mut out, "tension at ground [N]", |x| x.tension_ground_n)?;
    row(&mut out, "released length [m]", |x| x.tether_length_m)?;
    writeln!(
        out,
        "  fem: {} elements, {} Newton iterations, residual {:.2e} N",
        c.fem.elements, c.fem.iterations, c.fem.residual_n
    )?;
    let g = &r.gaps;
    for (name, gap) in [
        ("fem vs continuous", g.fem_vs_continuous),
        ("fem vs segments", g.fem_vs_segments),
        ("segments vs continuous", g.segments_vs_continuous),
    ] {
        writeln!(
            out,
            "  {name:<24} shape gap {:>8.4} m   tension gap {:>8.4} %",
            gap.shape_m, gap.tension_percent
        )?;
    }
    writeln!(
        out,
        "  largest: shape {:.4} m, tension {:.4} %",
        r.max_shape_gap_m, r.max_tension_gap_percent
    )?;
    Ok(0)
}
