//! `aerostat ascent`: the ascent of one balloon as tether is paid out.

use anyhow::Result;
use std::io::Write;

use aerostat::ascent;
use aerostat::{Method, Model};

use super::{args, output, report};

/// The ascent of `a`'s design (and its CSV written, with `--out`).
fn compute(a: &args::AscentArgs) -> Result<(aerostat::Config, ascent::Ascent)> {
    let config = a.design.config()?;
    let model = Model::new(&config)?;
    let method: Method = a.method.into();
    let result = ascent::ascent(&model, method)?;
    if let Some(path) = &a.out {
        output::write_csv(path, &result.path, &config)?;
    }
    Ok((config, result))
}

/// The `--json` document and the exit code.
pub fn json(a: &args::AscentArgs) -> Result<(Vec<u8>, u8)> {
    Ok((serde_json::to_vec(&compute(a)?.1)?, 0))
}

pub fn run(a: args::AscentArgs) -> Result<u8> {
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
