//! `aerostat profile`: the equilibrium at one released length, with the tether's nodes.

use anyhow::{bail, Result};
use serde::Serialize;
use std::io::Write;

use aerostat::ascent::{self, Lookup};
use aerostat::{Method, Model};

use super::{args, output, report};

/// Summary of a profile (JSON `summary`).
#[derive(Debug, Serialize)]
pub struct ProfileSummary {
    pub diameter_m: f64,
    pub tether_length_m: f64,
    pub altitude_m: f64,
    pub drift_m: f64,
    pub tension_top_n: f64,
    pub tension_ground_n: f64,
    pub angle_top_rad: f64,
    pub angle_ground_rad: f64,
    pub stress_max_pa: f64,
    pub safety_factor: f64,
    pub deformed_length_m: f64,
    pub net_lift_n: f64,
    pub balloon_drag_n: f64,
    pub method: Method,
    pub model: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wind_profile: Option<aerostat::config::WindRecord>,
}

pub fn run(p: args::ProfileArgs) -> Result<u8> {
    let config = p.design.config()?;
    let model = Model::new(&config)?;
    let method: Method = p.method.into();
    if p.nearest_step && method != Method::Segments {
        bail!("--nearest-step applies to --method segments only (the continuous method solves for the exact length)");
    }
    // nodes every spacing along L: at most a million of them
    let fewest_m = p.length_m / 1e6;
    if !(p.node_spacing_m.is_finite() && p.node_spacing_m > 0.0 && p.node_spacing_m >= fewest_m) {
        bail!(
            "--node-spacing-m = {} is invalid: must be finite, > 0 and ≥ {} m (at most \
             1000000 nodes along --length-m = {} m)",
            aerostat::error::number(p.node_spacing_m),
            aerostat::error::number(fewest_m),
            aerostat::error::number(p.length_m)
        );
    }
    let lookup = if p.nearest_step {
        Lookup::NearestStep
    } else {
        Lookup::Root
    };
    let s = ascent::profile(&model, method, p.length_m, lookup, p.node_spacing_m)?;
    let d = model.design(&s);
    let summary = ProfileSummary {
        diameter_m: d.diameter_m,
        tether_length_m: d.tether_length_m,
        altitude_m: d.altitude_m,
        drift_m: d.drift_m,
        tension_top_n: d.tension_top_n,
        tension_ground_n: d.tension_ground_n,
        angle_top_rad: d.angle_top_rad,
        angle_ground_rad: d.angle_ground_rad,
        stress_max_pa: d.stress_max_pa,
        safety_factor: d.safety_factor,
        deformed_length_m: d.deformed_length_m,
        net_lift_n: d.net_lift_n,
        balloon_drag_n: d.balloon_drag_n,
        method,
        model: model.options.profile.name(),
        wind_profile: config.wind.record(),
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
            stress_pa: model.stress_pa(n.tension_n),
        })
        .collect();
    if let Some(path) = &p.out {
        output::write_csv(path, &rows, &config.wind)?;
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
    write!(
        out,
        "{}",
        report::ProfileReport {
            summary: &summary,
            length_m: p.length_m,
            nodes: rows.len(),
            written: p.out.as_deref(),
            wind_top: config.wind.table().map(|t| t.top_m()),
        }
    )?;
    Ok(0)
}
