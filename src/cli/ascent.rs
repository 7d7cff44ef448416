//! `aerostat ascent`: the ascent of one balloon as tether is paid out.

use anyhow::Result;
use std::io::Write;

use aerostat::ascent;
use aerostat::{Method, Model};

use super::{args, output, report};

pub fn run(a: args::AscentArgs) -> Result<u8> {
    let config = a.design.config()?;
    let model = Model::new(&config)?;
    let method: Method = a.method.into();
    let result = ascent::ascent(&model, method)?;
    if let Some(path) = &a.out {
        output::write_csv(path, &result.path, &config.wind)?;
    }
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
