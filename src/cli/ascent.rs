//! `aerostat ascent`: the ascent of one balloon as tether is paid out.

use anyhow::Result;
use clap::Args;
use std::io::Write;
use std::path::PathBuf;

use aerostat::ascent;
use aerostat::request::{self, Answered};

use super::flags::{DesignArgs, MethodArg};
use super::{output, report};

/// `aerostat ascent`.
#[derive(Debug, Args)]
pub struct AscentArgs {
    /// The design.
    #[command(flatten)]
    pub design: DesignArgs,
    /// Tether solver.
    #[arg(long, value_enum, default_value = "continuous")]
    pub method: MethodArg,
    /// Write the path as CSV to this file.
    #[arg(long, short = 'o', value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Print {"summary": …, "path": […]} as JSON instead of the table.
    #[arg(long)]
    pub json: bool,
}

impl From<&AscentArgs> for request::Ascent {
    fn from(a: &AscentArgs) -> Self {
        Self {
            design: a.design.overrides(),
            method: a.method.into(),
        }
    }
}

/// The ascent of `a`'s design (and its CSV written, with `--out`).
fn compute(a: &AscentArgs) -> Result<(aerostat::Config, ascent::Ascent)> {
    let Answered { config, answer } = request::Ascent::from(a).answer()?;
    if let Some(path) = &a.out {
        output::write_csv(path, &answer.path, &config)?;
    }
    Ok((config, answer))
}

/// The `--json` document and the exit code.
pub fn json(a: &AscentArgs) -> Result<(Vec<u8>, u8)> {
    Ok((serde_json::to_vec(&compute(a)?.1)?, 0))
}

pub fn run(a: AscentArgs) -> Result<u8> {
    let (config, result) = compute(&a)?;
    let mut out = std::io::stdout().lock();
    if a.json {
        serde_json::to_writer(&mut out, &result)?;
        writeln!(out)?;
        return Ok(0);
    }
    let wind_top = config.wind.table().map(|t| t.top_m());
    write!(
        out,
        "{}",
        report::AscentReport(&result, a.out.as_deref(), wind_top)
    )?;
    Ok(0)
}
