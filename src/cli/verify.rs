//! `aerostat verify`: one released length with all three tether models (paper §4).

use anyhow::Result;
use std::io::Write;

use aerostat::Model;

use super::{args, report};

pub fn run(v: args::VerifyArgs) -> Result<u8> {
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
            model: model.options.profile.name(),
        }
    )?;
    Ok(0)
}
