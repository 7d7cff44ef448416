//! `aerostat profile`: the equilibrium at one released length, with the tether's nodes.

use anyhow::{bail, Result};
use std::io::Write;

use aerostat::ascent::{self, Lookup, ProfileDoc};
use aerostat::{Method, Model};

use super::{args, output, report};

/// The profile of `p` (and its CSV written, with `--out`).
fn compute(p: &args::ProfileArgs) -> Result<(aerostat::Config, ProfileDoc)> {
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
    let doc = ProfileDoc::new(&config, &model, method, &s);
    if let Some(path) = &p.out {
        output::write_csv(path, &doc.nodes, &config)?;
    }
    Ok((config, doc))
}

/// The `--json` document and the exit code.
pub fn json(p: &args::ProfileArgs) -> Result<(Vec<u8>, u8)> {
    Ok((serde_json::to_vec(&compute(p)?.1)?, 0))
}

pub fn run(p: args::ProfileArgs) -> Result<u8> {
    let (config, doc) = compute(&p)?;
    let (summary, rows) = (&doc.summary, &doc.nodes);
    let mut out = std::io::stdout().lock();
    if p.json {
        serde_json::to_writer(&mut out, &doc)?;
        writeln!(out)?;
        return Ok(0);
    }
    write!(
        out,
        "{}",
        report::ProfileReport {
            summary,
            length_m: p.length_m,
            nodes: rows.len(),
            written: p.out.as_deref(),
            wind_top: config.wind.table().map(|t| t.top_m()),
        }
    )?;
    Ok(0)
}
