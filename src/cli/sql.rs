//! `aerostat sql`: SQL over the design database and result files (the library's `explore`,
//! feature `polars`). A build without the feature keeps the command and its help, and says in
//! one line how to get it.

use clap::Args;
use std::path::PathBuf;

/// `aerostat sql`.
#[derive(Debug, Args)]
#[command(
    after_help = "Exit status: 0 with rows, 1 with an empty result, 2 on any error.\n\n\
Examples:\n  \
aerostat sql \"SELECT diameter_m, tether_length_m, altitude_m FROM design WHERE stress_max_pa < 60000000 AND altitude_m > 3000 ORDER BY diameter_m LIMIT 5\"\n  \
aerostat sql \"SELECT * FROM r JOIN t ON r.id = t.id\" --table r=results.csv --table t=queries/paper.csv -o joined.csv\n  \
aerostat sql --file queries/sql/worst-wind.sql --db data/wind.parquet"
)]
pub struct SqlArgs {
    /// One SQL statement (polars' dialect: SELECT … FROM … WHERE, GROUP BY, JOIN, ORDER BY,
    /// LIMIT, WITH, window functions).
    #[arg(required_unless_present = "file", conflicts_with = "file")]
    pub query: Option<String>,
    /// Read the statement from FILE instead (`--` comments allowed), e.g. queries/sql/*.sql.
    #[arg(long, short = 'f', value_name = "FILE")]
    pub file: Option<PathBuf>,
    /// The design database, table `design`: one Parquet file or a directory of shards [default:
    /// data/design.parquet, built on first use as `aerostat query` does].
    #[arg(long, value_name = "PATH")]
    pub db: Option<PathBuf>,
    /// Another table, NAME=PATH: a CSV or Parquet file (batch or design-batch results, a
    /// target list) or a directory of Parquet files. Repeatable.
    #[arg(long = "table", value_name = "NAME=PATH")]
    pub tables: Vec<String>,
    /// Write the result to FILE instead of printing it: .csv, .parquet, .json (one array),
    /// .ndjson or .jsonl (one object per line).
    #[arg(long, short = 'o', value_name = "FILE", conflicts_with_all = ["json", "csv"])]
    pub out: Option<PathBuf>,
    /// Print one JSON object per row (NDJSON) instead of the table.
    #[arg(long, conflicts_with = "csv")]
    pub json: bool,
    /// Print the result as CSV instead of the table.
    #[arg(long)]
    pub csv: bool,
    /// Rows shown in the table; a longer result shows its first and last rows.
    #[arg(
        long,
        value_name = "N",
        allow_hyphen_values = true,
        default_value_t = 25
    )]
    pub max_rows: usize,
}

/// Run `aerostat sql`.
#[cfg(not(feature = "polars"))]
pub fn run(_: SqlArgs) -> anyhow::Result<u8> {
    anyhow::bail!(
        "aerostat sql needs the `polars` feature, which this build was made without: install with \
         `cargo install --path . --features polars`, or run `cargo run --release --features polars -- sql …`"
    )
}

#[cfg(feature = "polars")]
pub use with_polars::run;

#[cfg(feature = "polars")]
mod with_polars {
    use super::SqlArgs;
    use aerostat::explore::{self, DataFrame, Session};
    use anyhow::{bail, Result};
    use std::io::{IsTerminal, Write};
    use std::path::{Path, PathBuf};

    use crate::cli::database;

    /// Register the tables, run the statement, print or write the answer; exit 1 when empty.
    /// A panic inside polars (a statement its planner does not expect) is an error naming it,
    /// not a crash.
    pub fn run(args: SqlArgs) -> Result<u8> {
        let message = std::sync::Arc::new(std::sync::Mutex::new(String::new()));
        let seen = message.clone();
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if let Ok(mut m) = seen.lock() {
                let payload = info.payload();
                *m = payload
                    .downcast_ref::<&str>()
                    .map(|s| (*s).to_owned())
                    .or_else(|| payload.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "an internal error".to_owned());
            }
        }));
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| answer(args)));
        std::panic::set_hook(previous);
        result.unwrap_or_else(|_| {
            let m = message.lock().map(|m| m.clone()).unwrap_or_default();
            bail!(
                "sql: polars failed on this statement ({}); try another form of it",
                m.replace('\n', " ")
            )
        })
    }

    fn answer(args: SqlArgs) -> Result<u8> {
        if let Some(out) = &args.out {
            // before any work: an output that cannot be written is not worth a query
            explore::Format::of(out)?;
        }
        let query = match (&args.query, &args.file) {
            (Some(q), _) => q.clone(),
            (None, Some(f)) => std::fs::read_to_string(f)
                .map_err(|e| anyhow::anyhow!("--file {}: {e}", f.display()))?,
            (None, None) => bail!("give the SQL statement, or --file FILE"),
        };
        let mut session = Session::new();
        let tables = args
            .tables
            .iter()
            .map(|t| table_arg(t))
            .collect::<Result<Vec<_>>>()?;
        // the default database is built (as `aerostat query` does) only for a statement that
        // reads `design`; one that reads result files alone needs none
        let wanted = explore::referenced_tables(&query)?;
        let is_design = |t: &String| t.eq_ignore_ascii_case("design");
        let design_is_a_file = tables.iter().any(|(n, _)| is_design(n));
        if let Some(db) = &args.db {
            register_db(&mut session, db)?;
        } else if !design_is_a_file {
            let default = Path::new(database::DEFAULT_DB);
            if wanted.iter().any(is_design) {
                if !default.exists() {
                    database::open(&aerostat::Config::default(), default, false)?;
                }
                register_db(&mut session, default)?;
            } else if default.exists() {
                // listed among the tables an unknown-table message offers, if it reads
                session.register_database("design", default).ok();
            }
        }
        for (name, path) in &tables {
            session.register_file(name, path)?;
        }
        let mut frame = session.query(&query)?;
        let code = u8::from(frame.height() == 0);
        if let Some(out) = &args.out {
            explore::write(&mut frame, out)?;
            eprintln!(
                "aerostat sql: {} rows × {} columns → {}",
                frame.height(),
                frame.width(),
                out.display()
            );
        } else if args.json {
            explore::write_ndjson(&frame, std::io::stdout().lock())?;
        } else if args.csv {
            write_csv(&mut frame)?;
        } else {
            print_table(&frame, args.max_rows)?;
        }
        Ok(code)
    }

    fn register_db(session: &mut Session, path: &Path) -> Result<()> {
        session
            .register_database("design", path)
            .map_err(|e| anyhow::anyhow!("--db {}: {e}", path.display()))
    }

    /// `NAME=PATH` of `--table`.
    fn table_arg(arg: &str) -> Result<(String, PathBuf)> {
        match arg.split_once('=') {
            Some((name, path)) if !name.is_empty() && !path.is_empty() => {
                Ok((name.to_owned(), PathBuf::from(path)))
            }
            _ => bail!("--table {arg:?} is invalid: must be NAME=PATH, e.g. results=results.csv"),
        }
    }

    fn write_csv(frame: &mut DataFrame) -> Result<()> {
        use polars::prelude::{CsvWriter, SerWriter};
        let mut out = std::io::stdout().lock();
        CsvWriter::new(&mut out)
            .include_header(true)
            // polars' error keeps the io::Error as its source: a closed pipe exits 0 (main.rs)
            .finish(frame)?;
        out.flush()?;
        Ok(())
    }

    /// polars' table, at most `max_rows` rows, every column, the shape below.
    fn print_table(frame: &DataFrame, max_rows: usize) -> Result<()> {
        // polars reads its display options from the environment, once per table
        std::env::set_var("POLARS_FMT_MAX_ROWS", max_rows.max(1).to_string());
        std::env::set_var("POLARS_FMT_MAX_COLS", "-1");
        if !std::io::stdout().is_terminal() {
            // piped or redirected: one line per row, however wide (polars would wrap at 100)
            std::env::set_var("POLARS_TABLE_WIDTH", "-1");
        } else if std::env::var("POLARS_TABLE_WIDTH")
            .is_ok_and(|w| w.parse::<i64>().map_or(true, |n| n > i64::from(u16::MAX)))
        {
            // polars panics on a width it cannot read: the terminal's own width instead
            std::env::remove_var("POLARS_TABLE_WIDTH");
        }
        writeln!(std::io::stdout().lock(), "{frame}")?;
        Ok(())
    }
}
