//! `aerostat envelope`: one design (D, L) across a range of wind speeds.

use anyhow::{bail, Result};
use clap::Args;
use std::io::Write;
use std::path::PathBuf;

use aerostat::config::{parse_wind_speeds, Config};
use aerostat::envelope::{self, Envelope, EnvelopeDoc};

use super::{flags::DesignArgs, output, report};

/// `aerostat envelope`.
#[derive(Debug, Args)]
pub struct EnvelopeArgs {
    /// Balloon diameter D [m] (default: the config's, Table 1: 5).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub d_m: Option<f64>,
    /// Released tether length L [m].
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub l_m: f64,
    /// Reference wind speeds [m/s] at the wind's reference height: A:B (--samples evenly
    /// spaced speeds) or a list such as 1,2,5,8.
    #[arg(long, value_name = "SPEC", allow_hyphen_values = true)]
    pub wind_m_per_s: String,
    /// Speeds in an A:B range.
    #[arg(
        long,
        value_name = "N",
        allow_hyphen_values = true,
        default_value_t = 21
    )]
    pub samples: usize,
    /// Write the rows as CSV to this file.
    #[arg(long, short = 'o', value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Print JSON ({"design", "rows", "worst"}) instead of the report.
    #[arg(long)]
    pub json: bool,
    /// The design (its wind sets the profile's shape; the speeds replace its reference speed).
    #[command(flatten)]
    pub design: DesignArgs,
}

/// The design's config: `--d-m` or the config's diameter (not both ways at once).
pub fn config_with_diameter(design: &DesignArgs, d_m: Option<f64>) -> Result<Config> {
    if let (Some(a), Some(b)) = (d_m, design.diameter_m) {
        bail!("--d-m = {a} and --diameter-m = {b}: give the diameter once");
    }
    let config = design.config()?;
    Ok(match d_m {
        Some(d) => {
            let c = config.with_diameter_m(d);
            c.validate()?;
            c
        }
        None => config,
    })
}

/// The envelope of `a` (and its CSV written, with `--out`).
fn compute(a: &EnvelopeArgs) -> Result<EnvelopeDoc> {
    let config = config_with_diameter(&a.design, a.d_m)?;
    let speeds = parse_wind_speeds("--wind-m-per-s", &a.wind_m_per_s, a.samples)?;
    let e: Envelope = envelope::envelope(&config, a.l_m, &speeds, 0.0)?;
    e.check_solved()
        .map_err(|err| anyhow::anyhow!("--wind-m-per-s {}: {err}", a.wind_m_per_s))?;
    let doc = EnvelopeDoc::of(&config, &e);
    if let Some(path) = &a.out {
        output::write_csv(path, &doc.rows, &config)?;
    }
    Ok(doc)
}

/// The `--json` document and the exit code (2 when no speed was solved).
pub fn json(a: &EnvelopeArgs) -> Result<(Vec<u8>, u8)> {
    let doc = compute(a)?;
    Ok((
        serde_json::to_vec(&doc)?,
        if doc.worst.is_some() { 0 } else { 2 },
    ))
}

pub fn run(a: EnvelopeArgs) -> Result<u8> {
    let doc = compute(&a)?;
    let (design, rows, worst) = (&doc.design, &doc.rows, &doc.worst);
    let mut out = std::io::stdout().lock();
    if a.json {
        serde_json::to_writer(&mut out, &doc)?;
        writeln!(out)?;
    } else {
        write!(
            out,
            "{}",
            report::EnvelopeReport {
                design,
                rows,
                worst: worst.as_ref(),
                written: a.out.as_deref(),
            }
        )?;
    }
    Ok(if worst.is_some() { 0 } else { 2 })
}
