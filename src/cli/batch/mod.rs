//! `aerostat batch`: a CSV target list answered row by row (the library's `query::batch`), a
//! chunk at a time — rows read, answered in parallel, written in input order — so memory stays
//! bounded however long the list; written as CSV, Parquet or JSON. A CSV output can be resumed
//! after an interruption ([`resume`]).

mod parquet;
mod resume;
mod sink;

use anyhow::Result;
use clap::Args;
use std::io::BufWriter;
use std::path::PathBuf;

use aerostat::query::batch::{BatchRow, RowStatus, TargetStream};
use aerostat::query::Engine;
use aerostat::request::{self, Names};

use super::database;
use super::flags::{ConstraintArgs, DbArgs, DesignArgs};
use sink::Sink;

/// `aerostat batch`.
#[derive(Debug, Args)]
pub struct BatchArgs {
    /// CSV with a header: id (optional), drift_m, altitude_m, diameter_m, tether_length_m (two
    /// non-empty per row), optional max_stress_pa, min_safety_factor, max_diameter_m,
    /// max_length_m.
    pub targets: PathBuf,
    /// Output: .csv, .parquet or .json (default: CSV on stdout).
    #[arg(long, short = 'o', value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Print the results as a JSON array on stdout.
    #[arg(long)]
    pub json: bool,
    /// Continue an interrupted batch: keep the complete rows of FILE.csv.partial (checked to be
    /// this target list's first rows, made with the same inputs) and answer only the rest.
    #[arg(long)]
    pub resume: bool,
    /// Limits for rows that give none.
    #[command(flatten)]
    pub constraints: ConstraintArgs,
    /// Database.
    #[command(flatten)]
    pub db: DbArgs,
    /// The design parameters (must match the database's).
    #[command(flatten)]
    pub design: DesignArgs,
}

/// Rows answered (and, for a CSV file, flushed) at a time: a few seconds of work at most, a
/// few MB of memory.
pub const CHUNK_ROWS: usize = 8192;

/// The output's format, by its extension (CSV by default).
#[derive(Clone, Copy, PartialEq)]
enum Format {
    Csv,
    Parquet,
    Json,
}

impl Format {
    fn of(path: &std::path::Path) -> Self {
        match path.extension().and_then(|e| e.to_str()) {
            Some("parquet") => Self::Parquet,
            Some("json") => Self::Json,
            _ => Self::Csv,
        }
    }
}

/// How the rows came out.
#[derive(Default)]
struct Tally {
    rows: usize,
    resumed: usize,
    exact: usize,
    nearest: usize,
    infeasible: usize,
    errors: usize,
}

impl Tally {
    fn add(&mut self, rows: &[BatchRow]) {
        for r in rows {
            self.count(r.status);
        }
    }

    /// The worst row's exit code, as the single command would give it: 0 all exact, 1 some only
    /// nearest or infeasible, 2 some rows in error (every row still ran and was written).
    fn exit_code(&self) -> u8 {
        if self.errors > 0 {
            2
        } else if self.nearest + self.infeasible > 0 {
            1
        } else {
            0
        }
    }

    fn count(&mut self, status: RowStatus) {
        self.rows += 1;
        match status {
            RowStatus::Exact => self.exact += 1,
            RowStatus::Nearest => self.nearest += 1,
            RowStatus::Infeasible => self.infeasible += 1,
            RowStatus::Error => self.errors += 1,
        }
    }
}

pub fn run(a: BatchArgs) -> Result<u8> {
    run_into(a, &mut std::io::stdout().lock())
}

/// [`run`] with `stdout` for the standard output (the server's response body).
pub fn run_into(a: BatchArgs, stdout: &mut dyn std::io::Write) -> Result<u8> {
    let (defaults, metric) = a.constraints.resolve();
    let request = request::Batch::new(&a.design.overrides(), defaults, metric, Names::Flags)?;
    let mut stream = TargetStream::open(&a.targets)?;
    // a device (-o /dev/null) is written in place, like any output
    let file_out = a
        .out
        .as_deref()
        .filter(|p| !std::fs::metadata(p).is_ok_and(|m| !m.is_file()));
    if a.resume && file_out.is_none_or(|p| Format::of(p) != Format::Csv) {
        anyhow::bail!(
            "--resume continues a CSV output file: give -o FILE.csv (a Parquet or JSON output is \
             written whole, and an interrupted one is simply run again)"
        );
    }
    let (config, table) = database::open_in_wind(
        &request.config,
        &a.db.db,
        a.db.rebuild,
        a.design.number("wind_speed_m_per_s"),
    )?;
    let engine = Engine::new(&table, &config)?;
    let label = config.wind.record().map(|r| r.label());
    let mut tally = Tally::default();
    let started = std::time::Instant::now();
    let answer = |stream: &mut TargetStream, sink: Box<dyn Sink + '_>, tally: &mut Tally| {
        answer_all(stream, &engine, &request, sink, tally)
    };
    let mut resumed_from = None;
    match &a.out {
        None => {
            let out = BufWriter::new(&mut *stdout);
            let sink: Box<dyn Sink + '_> = if a.json {
                Box::new(sink::Json::new(out, true)?)
            } else {
                Box::new(sink::Csv::new(out, label, true)?)
            };
            answer(&mut stream, sink, &mut tally)?;
        }
        Some(path) if file_out.is_some() && Format::of(path) == Format::Csv => {
            let key = resume::key(
                &a.db.db,
                a.design.number("wind_speed_m_per_s"),
                &config,
                defaults,
                metric,
            );
            let header = sink::csv_header(label.as_deref());
            let (partial, done) =
                resume::Partial::open(path, &key, &header, a.resume, &mut stream, &mut |s| {
                    tally.count(RowStatus::of_name(s))
                })?;
            tally.resumed = done;
            if done > 0 {
                resumed_from = Some(partial.path().to_owned());
            }
            let sink = sink::Csv::new(BufWriter::new(partial.file()?), label, false)?;
            if let Err(e) = answer(&mut stream, Box::new(sink), &mut tally) {
                anyhow::bail!(
                    "{}; the rows answered so far are in {} (run again with --resume to \
                     continue)",
                    crate::cli::message(&e),
                    partial.path().display()
                );
            }
            partial.finish()?;
        }
        Some(path) => {
            let format = Format::of(path);
            aerostat::output::write_atomically_at(path, |tmp| {
                let file = std::fs::File::create(tmp).map_err(|e| format!("cannot create: {e}"))?;
                let out = BufWriter::new(file);
                let sink: Box<dyn Sink> = match format {
                    Format::Parquet => {
                        Box::new(sink::Parquet::new(out).map_err(|e| e.to_string())?)
                    }
                    Format::Json => {
                        Box::new(sink::Json::new(out, false).map_err(|e| e.to_string())?)
                    }
                    Format::Csv => {
                        Box::new(sink::Csv::new(out, label, true).map_err(|e| e.to_string())?)
                    }
                };
                answer(&mut stream, sink, &mut tally).map_err(|e| crate::cli::message(&e))
            })?;
        }
    }
    let answered_s = started.elapsed().as_secs_f64();
    let threads = rayon::current_num_threads();
    if let Some(path) = &a.out {
        let infeasible = match tally.infeasible {
            0 => String::new(),
            n => format!(", {n} infeasible"),
        };
        let resumed = match &resumed_from {
            Some(p) => format!(", {} of them resumed from {}", tally.resumed, p.display()),
            None => String::new(),
        };
        writeln!(
            stdout,
            "aerostat batch: {} rows → {} ({} exact, {} nearest{infeasible}, {} errors; answered in {answered_s:.2} s on {threads} thread{}{resumed})",
            tally.rows,
            path.display(),
            tally.exact,
            tally.nearest,
            tally.errors,
            if threads == 1 { "" } else { "s" }
        )?;
    }
    Ok(tally.exit_code())
}

/// Answer the rest of `stream` a chunk at a time into `sink`, counting the rows in `tally`.
fn answer_all(
    stream: &mut TargetStream,
    engine: &Engine<'_>,
    request: &request::Batch,
    mut sink: Box<dyn Sink + '_>,
    tally: &mut Tally,
) -> Result<()> {
    while let Some(chunk) = stream.next_chunk(CHUNK_ROWS) {
        let rows = request.answer(engine, &chunk);
        // a cancelled batch (the server's time limit) stops here, its rows not written
        aerostat::cancel::check()?;
        tally.add(&rows);
        sink.rows(&rows)?;
        sink.flush()?;
    }
    sink.finish()
}
