//! `aerostat profile`: the equilibrium at one released length, with the tether's nodes.

use anyhow::{bail, Result};
use clap::Args;
use std::io::Write;
use std::path::PathBuf;

use aerostat::ascent::{self, Lookup, ProfileDoc};
use aerostat::{Method, Model};

use super::flags::{DesignArgs, MethodArg};
use super::{output, report};

/// `aerostat profile`.
#[derive(Debug, Args)]
pub struct ProfileArgs {
    /// Released (unstretched) tether length L [m], within [0, L_max].
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub length_m: f64,
    /// The design.
    #[command(flatten)]
    pub design: DesignArgs,
    /// Tether solver.
    #[arg(long, value_enum, default_value = "continuous")]
    pub method: MethodArg,
    /// HATASIM compatibility: take the stepped-ascent step whose length is nearest instead of
    /// solving for the exact length (segments only).
    #[arg(long)]
    pub nearest_step: bool,
    /// Node spacing of the continuous method's node table [m] (segments: every segment).
    #[arg(
        long,
        value_name = "M",
        allow_hyphen_values = true,
        default_value_t = 1.0
    )]
    pub node_spacing_m: f64,
    /// Write the node table as CSV to this file.
    #[arg(long, short = 'o', value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Print {"summary": …, "nodes": […]} as JSON instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// The profile of `p` (and its CSV written, with `--out`).
fn compute(p: &ProfileArgs) -> Result<(aerostat::Config, ProfileDoc)> {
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
pub fn json(p: &ProfileArgs) -> Result<(Vec<u8>, u8)> {
    Ok((serde_json::to_vec(&compute(p)?.1)?, 0))
}

pub fn run(p: ProfileArgs) -> Result<u8> {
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
