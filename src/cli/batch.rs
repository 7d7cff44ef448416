//! `aerostat batch`: a CSV target list answered row by row (the library's `query::batch`),
//! written as CSV, Parquet or JSON.

use anyhow::Result;
use std::io::Write;

use aerostat::query::batch::{self, Targets};
use aerostat::query::Engine;

use super::args::BatchArgs;
use super::{database, output};

pub fn run(a: BatchArgs) -> Result<u8> {
    let config = a.design.swept_config("batch")?;
    let (defaults, metric) = a.constraints.resolve();
    let targets = Targets::read(&a.targets)?;
    let (config, table) =
        database::open_in_wind(&config, &a.db.db, a.db.rebuild, a.design.wind_speed_m_per_s)?;
    let engine = Engine::new(&table, &config)?;
    let started = std::time::Instant::now();
    let rows = batch::run(&engine, &targets, defaults, metric);
    let answered_s = started.elapsed().as_secs_f64();
    match &a.out {
        Some(path) if path.extension().is_some_and(|e| e == "parquet") => {
            aerostat::output::write_batch_parquet(path, &rows)?
        }
        Some(path) if path.extension().is_some_and(|e| e == "json") => {
            aerostat::output::write_atomically(path, |f| {
                serde_json::to_writer(f, &rows).map_err(|e| e.to_string())
            })?
        }
        Some(path) => output::write_csv(path, &rows, &config.wind)?,
        None if a.json => {
            let mut out = std::io::stdout().lock();
            serde_json::to_writer(&mut out, &rows)?;
            writeln!(out)?;
        }
        None => {
            let mut w = csv::Writer::from_writer(std::io::stdout().lock());
            for r in &rows {
                w.serialize(r)?;
            }
            w.flush()?;
        }
    }
    let count = |s: &str| rows.iter().filter(|r| r.status == s).count();
    let threads = rayon::current_num_threads();
    if let Some(path) = &a.out {
        let infeasible = match count("infeasible") {
            0 => String::new(),
            n => format!(", {n} infeasible"),
        };
        println!(
            "aerostat batch: {} rows → {} ({} exact, {} nearest{infeasible}, {} errors; answered in {answered_s:.2} s on {threads} thread{})",
            rows.len(),
            path.display(),
            count("exact"),
            count("nearest"),
            count("error"),
            if threads == 1 { "" } else { "s" }
        );
    }
    Ok(0)
}
