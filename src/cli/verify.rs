//! `aerostat verify`: one released length with all three tether models (paper §4).

use anyhow::Result;
use clap::Args;
use std::io::Write;

use aerostat::request::{self, Answered};

use super::flags::DesignArgs;
use super::report;

/// `aerostat verify`.
#[derive(Debug, Args)]
pub struct VerifyArgs {
    /// Released (unstretched) tether length L [m], within (0, L_max].
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub length_m: f64,
    /// The design.
    #[command(flatten)]
    pub design: DesignArgs,
    /// Finite elements (equal unstretched lengths), 1–2000.
    #[arg(
        long,
        value_name = "N",
        allow_hyphen_values = true,
        default_value_t = 40
    )]
    pub elements: usize,
    /// Start the FE Newton iteration from the vertical hanging tether instead of the continuous
    /// solution (slower; the same equilibrium).
    #[arg(long)]
    pub vertical_start: bool,
    /// Print {"methods": {...}, "max_shape_gap_m": …, "max_tension_gap_percent": …} as JSON.
    #[arg(long)]
    pub json: bool,
}

impl From<&VerifyArgs> for request::Verify {
    fn from(v: &VerifyArgs) -> Self {
        Self {
            design: v.design.overrides(),
            length_m: v.length_m,
            elements: v.elements,
            vertical_start: v.vertical_start,
        }
    }
}

/// The comparison of `v`'s length.
fn compute(v: &VerifyArgs) -> Result<(aerostat::Config, aerostat::Comparison)> {
    let Answered { config, answer } = request::Verify::from(v).answer()?;
    Ok((config, answer))
}

/// The `--json` document and the exit code.
pub fn json(v: &VerifyArgs) -> Result<(Vec<u8>, u8)> {
    Ok((serde_json::to_vec(&compute(v)?.1.verification)?, 0))
}

pub fn run(v: VerifyArgs) -> Result<u8> {
    let (config, c) = compute(&v)?;
    let r = &c.verification;
    let mut out = std::io::stdout().lock();
    if v.json {
        serde_json::to_writer(&mut out, r)?;
        writeln!(out)?;
        return Ok(0);
    }
    write!(
        out,
        "{}",
        report::VerifyReport {
            comparison: &c,
            diameter_m: config.balloon.diameter_m,
            length_m: v.length_m,
            model: &config.model.resolve().label(),
        }
    )?;
    Ok(0)
}
