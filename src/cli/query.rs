//! `aerostat query`: one inverse-design question from the command line.

use anyhow::Result;
use clap::Args;
use std::io::Write;

use aerostat::query::{Answer, Engine, Query, Status, Target};

use super::flags::{ConstraintArgs, DbArgs, DesignArgs};
use super::{database, report};

/// `aerostat query`.
#[derive(Debug, Args)]
pub struct QueryArgs {
    /// Target drift X [m].
    #[arg(long = "x-m", value_name = "M", allow_hyphen_values = true)]
    pub x_m: Option<f64>,
    /// Target altitude H [m above ground].
    #[arg(long = "h-m", value_name = "M", allow_hyphen_values = true)]
    pub h_m: Option<f64>,
    /// Given balloon diameter D [m].
    #[arg(long = "d-m", value_name = "M", allow_hyphen_values = true)]
    pub d_m: Option<f64>,
    /// Given released tether length L [m].
    #[arg(long = "l-m", value_name = "M", allow_hyphen_values = true)]
    pub l_m: Option<f64>,
    /// Limits.
    #[command(flatten)]
    pub constraints: ConstraintArgs,
    /// Database.
    #[command(flatten)]
    pub db: DbArgs,
    /// The design parameters (must match the database's).
    #[command(flatten)]
    pub design: DesignArgs,
    /// Print {"status", "solutions": [...], "target"} as JSON.
    #[arg(long)]
    pub json: bool,
}

/// The answer to `a` (`Err` with the library's `NoFeasibleDesign` when nothing meets the
/// constraints).
fn compute(a: &QueryArgs) -> Result<Answer> {
    let config = a.design.swept_config("query")?;
    let (constraints, metric) = a.constraints.resolve();
    let q = Query {
        target: Target {
            drift_m: a.x_m,
            altitude_m: a.h_m,
            diameter_m: a.d_m,
            tether_length_m: a.l_m,
        },
        constraints,
        metric,
    };
    q.validate().map_err(|e| match e {
        // the CLI's names for the library's
        aerostat::Error::InvalidQuestion(m) => anyhow::anyhow!(
            "{}",
            m.replace("drift_m", "--x-m")
                .replace("altitude_m", "--h-m")
                .replace("diameter_m", "--d-m")
                .replace("tether_length_m", "--l-m")
        ),
        other => other.into(),
    })?;
    let (config, table) =
        database::open_in_wind(&config, &a.db.db, a.db.rebuild, a.design.wind_speed_m_per_s)?;
    Ok(Engine::new(&table, &config)?.answer(&q)?)
}

fn exit_code(answer: &Answer) -> u8 {
    match answer.status {
        Status::Exact => 0,
        Status::Nearest => 1,
    }
}

/// The `--json` document and the exit code (an infeasible question is an error here).
pub fn json(a: &QueryArgs) -> Result<(Vec<u8>, u8)> {
    let answer = compute(a)?;
    Ok((serde_json::to_vec(&answer)?, exit_code(&answer)))
}

pub fn run(a: QueryArgs) -> Result<u8> {
    let answer = match compute(&a) {
        Err(e) => match e.downcast_ref::<aerostat::Error>() {
            Some(no @ aerostat::Error::NoFeasibleDesign { .. }) => {
                eprintln!("aerostat query: {no}");
                return Ok(1);
            }
            _ => return Err(e),
        },
        Ok(answer) => answer,
    };
    let mut out = std::io::stdout().lock();
    if a.json {
        serde_json::to_writer(&mut out, &answer)?;
        writeln!(out)?;
    } else {
        write!(out, "{}", report::AnswerReport(&answer))?;
    }
    Ok(exit_code(&answer))
}
