//! `aerostat query`: one inverse-design question from the command line.

use anyhow::Result;
use clap::Args;
use std::io::Write;

use aerostat::query::{Answer, Status, Target};
use aerostat::request::{self, Names};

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

impl TryFrom<&QueryArgs> for request::Query {
    type Error = aerostat::Error;

    fn try_from(a: &QueryArgs) -> aerostat::Result<Self> {
        let (limits, metric) = a.constraints.resolve();
        let target = Target {
            drift_m: a.x_m,
            altitude_m: a.h_m,
            diameter_m: a.d_m,
            tether_length_m: a.l_m,
        };
        Self::new(&a.design.overrides(), target, limits, metric, Names::Flags)
    }
}

/// The answer to `a`, from its database (the default one built first if missing); `Err`
/// with the library's `NoFeasibleDesign` when nothing meets the constraints.
fn compute(a: &QueryArgs) -> Result<Answer> {
    let request = request::Query::try_from(a)?;
    let (config, table) = database::open_in_wind(
        &request.config,
        &a.db.db,
        a.db.rebuild,
        a.design.number("wind_speed_m_per_s"),
    )?;
    Ok(request.answer(&config, &table)?)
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
