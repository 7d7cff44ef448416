//! `aerostat envelope`: one design (D, L) across a range of wind speeds.

use anyhow::Result;
use clap::Args;
use std::io::Write;
use std::path::PathBuf;

use aerostat::config::WindSpec;
use aerostat::envelope::EnvelopeDoc;
use aerostat::request::{self, Names};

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

impl TryFrom<&EnvelopeArgs> for request::Envelope {
    type Error = aerostat::Error;

    fn try_from(a: &EnvelopeArgs) -> aerostat::Result<Self> {
        let winds = WindSpec::parse("--wind-m-per-s", &a.wind_m_per_s)?;
        Self::new(
            a.design.overrides(),
            a.d_m,
            a.l_m,
            winds,
            a.samples,
            Names::Flags,
        )
    }
}

/// The envelope of `a` (and its CSV written, with `--out`).
fn compute(a: &EnvelopeArgs) -> Result<EnvelopeDoc> {
    let answer = request::Envelope::try_from(a)?.answer()?;
    if let Some(path) = &a.out {
        output::write_csv(path, &answer.doc.rows, &answer.config)?;
    }
    Ok(answer.doc)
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
