//! `aerostat verify`: one released length with all three tether models (paper §4).

use anyhow::Result;
use std::io::Write;

use aerostat::Model;

use super::{args, report};

/// The comparison of `v`'s length.
fn compute(v: &args::VerifyArgs) -> Result<(Model, aerostat::Comparison)> {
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
    Ok((model, c))
}

/// The `--json` document and the exit code.
pub fn json(v: &args::VerifyArgs) -> Result<(Vec<u8>, u8)> {
    Ok((serde_json::to_vec(&compute(v)?.1.verification)?, 0))
}

pub fn run(v: args::VerifyArgs) -> Result<u8> {
    let (model, c) = compute(&v)?;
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
            diameter_m: model.diameter_m(),
            length_m: v.length_m,
            model: &model.options.label(),
        }
    )?;
    Ok(0)
}
