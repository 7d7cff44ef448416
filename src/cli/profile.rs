//! `aerostat profile`: the equilibrium at one released length, with the tether's nodes.

use anyhow::Result;
use clap::Args;
use std::io::Write;
use std::path::PathBuf;

use aerostat::ascent::ProfileDoc;
use aerostat::request::{self, Answered, Names};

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

impl TryFrom<&ProfileArgs> for request::Profile {
    type Error = aerostat::Error;

    fn try_from(p: &ProfileArgs) -> aerostat::Result<Self> {
        Self::new(
            p.design.overrides(),
            p.length_m,
            p.method.into(),
            p.nearest_step,
            p.node_spacing_m,
            Names::Flags,
        )
    }
}

/// The profile of `p` (and its CSV written, with `--out`).
fn compute(p: &ProfileArgs) -> Result<(aerostat::Config, ProfileDoc)> {
    let Answered { config, answer } = request::Profile::try_from(p)?.answer()?;
    if let Some(path) = &p.out {
        output::write_csv(path, &answer.nodes, &config)?;
    }
    Ok((config, answer))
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
