//! `aerostat query` and `aerostat batch`: inverse design from the command line and from CSV
//! target lists.

use anyhow::{bail, Context, Result};
use rayon::prelude::*;
use serde::Serialize;
use std::io::Write;
use std::path::Path;
use std::sync::Arc;

use aerostat::query::{Answer, Constraints, Engine, Metric, Query, Status, Target};

use super::args::{BatchArgs, ConstraintArgs, MetricArg, QueryArgs};
use super::database;

fn constraints(c: &ConstraintArgs) -> (Constraints, Metric) {
    (
        Constraints {
            max_stress_pa: c.max_stress_pa,
            min_safety_factor: c.min_safety_factor,
            max_diameter_m: c.max_diameter_m,
            max_length_m: c.max_length_m,
        },
        match c.metric {
            MetricArg::Euclidean => Metric::Euclidean,
            MetricArg::Relative => Metric::Relative,
        },
    )
}

pub fn run_query(a: QueryArgs) -> Result<u8> {
    let config = a.design.config()?;
    let (constraints, metric) = constraints(&a.constraints);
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
    q.validate()
        .context("give exactly two of --x-m, --h-m, --d-m, --l-m")?;
    let table = database::open(&config, &a.db.db, a.db.rebuild)?;
    let answer = Engine::new(&table, &config).answer(&q)?;
    let mut out = std::io::stdout().lock();
    if a.json {
        serde_json::to_writer(&mut out, &answer)?;
        writeln!(out)?;
    } else {
        print_answer(&mut out, &answer)?;
    }
    Ok(match answer.status {
        Status::Exact => 0,
        Status::Nearest => 1,
    })
}

fn print_answer(out: &mut impl Write, a: &Answer) -> Result<()> {
    let t = &a.target;
    let fmt = |v: Option<f64>| v.map_or("–".to_owned(), |v| format!("{v}"));
    writeln!(
        out,
        "aerostat query: X = {} m, H = {} m, D = {} m, L = {} m → {}",
        fmt(t.drift_m),
        fmt(t.altitude_m),
        fmt(t.diameter_m),
        fmt(t.tether_length_m),
        match a.status {
            Status::Exact => format!("{} exact design(s)", a.solutions.len()),
            Status::Nearest => "no exact design; nearest feasible design".to_owned(),
        }
    )?;
    writeln!(
        out,
        "  {:>10} {:>12} {:>12} {:>12} {:>11} {:>11} {:>10} {:>8}",
        "D [m]", "L [m]", "X [m]", "H [m]", "dist [m]", "T top [N]", "σ [MPa]", "SF"
    )?;
    for s in &a.solutions {
        writeln!(
            out,
            "  {:>10.4} {:>12.2} {:>12.3} {:>12.3} {:>11.4} {:>11.2} {:>10.3} {:>8.1}",
            s.diameter_m,
            s.tether_length_m,
            s.drift_m,
            s.altitude_m,
            s.distance_m,
            s.tension_top_n,
            s.stress_max_pa / 1e6,
            s.safety_factor
        )?;
    }
    Ok(())
}

/// One output row of a batch (CSV/Parquet/JSON columns).
#[derive(Debug, Clone, Serialize)]
struct BatchRow {
    id: String,
    target_drift_m: Option<f64>,
    target_altitude_m: Option<f64>,
    target_diameter_m: Option<f64>,
    target_tether_length_m: Option<f64>,
    status: String,
    diameter_m: Option<f64>,
    tether_length_m: Option<f64>,
    drift_m: Option<f64>,
    altitude_m: Option<f64>,
    distance_m: Option<f64>,
    tension_top_n: Option<f64>,
    stress_max_pa: Option<f64>,
    safety_factor: Option<f64>,
    refine_iterations: Option<u64>,
    n_solutions: usize,
    error: String,
}

const TARGET_COLUMNS: [&str; 4] = ["drift_m", "altitude_m", "diameter_m", "tether_length_m"];
const CONSTRAINT_COLUMNS: [&str; 4] = [
    "max_stress_pa",
    "min_safety_factor",
    "max_diameter_m",
    "max_length_m",
];

/// A row's id and its target cells (echoed in the output, parsed or not).
struct RowInputs {
    id: String,
    targets: [Option<f64>; 4],
}

/// Parse one CSV record into a query; the message names the row's bad cell.
fn parse_row(
    header: &[String],
    record: &csv::StringRecord,
    defaults: Constraints,
    metric: Metric,
) -> std::result::Result<(RowInputs, Query), (RowInputs, String)> {
    let cell = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .and_then(|k| record.get(k))
            .map(str::trim)
    };
    let id = cell("id").unwrap_or("").to_owned();
    let mut targets = [None; 4];
    let mut problems = Vec::new();
    if record.len() != header.len() {
        problems.push(format!(
            "has {} fields, the header {}",
            record.len(),
            header.len()
        ));
    }
    let mut number = |name: &str| -> Option<f64> {
        match cell(name) {
            None | Some("") => None,
            Some(text) => match text.parse::<f64>() {
                Ok(v) if v.is_finite() => Some(v),
                _ => {
                    problems.push(format!("{name} = \"{text}\" is not a finite number"));
                    None
                }
            },
        }
    };
    for (k, name) in TARGET_COLUMNS.iter().enumerate() {
        targets[k] = number(name);
    }
    let c = [
        number(CONSTRAINT_COLUMNS[0]),
        number(CONSTRAINT_COLUMNS[1]),
        number(CONSTRAINT_COLUMNS[2]),
        number(CONSTRAINT_COLUMNS[3]),
    ];
    if !problems.is_empty() {
        return Err((RowInputs { id, targets }, problems.join("; ")));
    }
    let q = Query {
        target: Target {
            drift_m: targets[0],
            altitude_m: targets[1],
            diameter_m: targets[2],
            tether_length_m: targets[3],
        },
        constraints: Constraints {
            max_stress_pa: c[0].or(defaults.max_stress_pa),
            min_safety_factor: c[1].or(defaults.min_safety_factor),
            max_diameter_m: c[2].or(defaults.max_diameter_m),
            max_length_m: c[3].or(defaults.max_length_m),
        },
        metric,
    };
    if let Err(e) = q.validate() {
        return Err((RowInputs { id, targets }, e.to_string()));
    }
    Ok((RowInputs { id, targets }, q))
}

fn batch_row(
    id: String,
    t: [Option<f64>; 4],
    result: std::result::Result<Answer, String>,
) -> BatchRow {
    let mut row = BatchRow {
        id,
        target_drift_m: t[0],
        target_altitude_m: t[1],
        target_diameter_m: t[2],
        target_tether_length_m: t[3],
        status: "error".into(),
        diameter_m: None,
        tether_length_m: None,
        drift_m: None,
        altitude_m: None,
        distance_m: None,
        tension_top_n: None,
        stress_max_pa: None,
        safety_factor: None,
        refine_iterations: None,
        n_solutions: 0,
        error: String::new(),
    };
    match result {
        Ok(a) => {
            row.status = match a.status {
                Status::Exact => "exact".into(),
                Status::Nearest => "nearest".into(),
            };
            row.n_solutions = a.solutions.len();
            if let Some(s) = a.solutions.first() {
                row.diameter_m = Some(s.diameter_m);
                row.tether_length_m = Some(s.tether_length_m);
                row.drift_m = Some(s.drift_m);
                row.altitude_m = Some(s.altitude_m);
                row.distance_m = Some(s.distance_m);
                row.tension_top_n = Some(s.tension_top_n);
                row.stress_max_pa = Some(s.stress_max_pa);
                row.safety_factor = Some(s.safety_factor);
                row.refine_iterations = Some(s.refine_iterations);
            }
        }
        Err(e) => row.error = e,
    }
    row
}

pub fn run_batch(a: BatchArgs) -> Result<u8> {
    let config = a.design.config()?;
    let (defaults, metric) = constraints(&a.constraints);
    let mut reader = csv::ReaderBuilder::new()
        .flexible(true)
        .trim(csv::Trim::All)
        .from_path(&a.targets)
        .with_context(|| format!("cannot read {}", a.targets.display()))?;
    let header: Vec<String> = reader
        .headers()
        .with_context(|| format!("{}: no header", a.targets.display()))?
        .iter()
        .map(str::to_owned)
        .collect();
    let known: Vec<&str> = ["id"]
        .iter()
        .chain(TARGET_COLUMNS.iter())
        .chain(CONSTRAINT_COLUMNS.iter())
        .copied()
        .collect();
    for h in &header {
        if !known.contains(&h.as_str()) {
            bail!(
                "{}: unknown column \"{h}\" (known: {})",
                a.targets.display(),
                known.join(", ")
            );
        }
    }
    let records: Vec<std::result::Result<csv::StringRecord, String>> = reader
        .records()
        .map(|r| r.map_err(|e| e.to_string()))
        .collect();
    let table = database::open(&config, &a.db.db, a.db.rebuild)?;
    let engine = Engine::new(&table, &config);
    let started = std::time::Instant::now();
    let rows: Vec<BatchRow> = records
        .par_iter()
        .enumerate()
        .map(|(k, rec)| match rec {
            Err(e) => batch_row(
                String::new(),
                [None; 4],
                Err(format!("row {}: unreadable CSV ({e})", k + 1)),
            ),
            Ok(rec) => match parse_row(&header, rec, defaults, metric) {
                Err((RowInputs { id, targets }, msg)) => {
                    batch_row(id, targets, Err(format!("row {}: {msg}", k + 1)))
                }
                Ok((RowInputs { id, targets }, q)) => batch_row(
                    id,
                    targets,
                    engine.answer(&q).map_err(|e| format!("row {}: {e}", k + 1)),
                ),
            },
        })
        .collect();
    let answered_s = started.elapsed().as_secs_f64();
    match &a.out {
        Some(path) if path.extension().is_some_and(|e| e == "parquet") => {
            write_parquet(path, &rows)?
        }
        Some(path) if path.extension().is_some_and(|e| e == "json") => {
            aerostat::store::write_atomically(path, |f| {
                serde_json::to_writer(f, &rows).map_err(|e| e.to_string())
            })?
        }
        Some(path) => super::output::write_csv(path, &rows)?,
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
        println!(
            "aerostat batch: {} rows → {} ({} exact, {} nearest, {} errors; answered in {answered_s:.2} s on {threads} thread{})",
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

fn write_parquet(path: &Path, rows: &[BatchRow]) -> Result<()> {
    use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray, UInt64Array};
    use arrow_schema::{DataType, Field, Schema};
    let f = |name: &str, get: fn(&BatchRow) -> Option<f64>| -> (Field, ArrayRef) {
        (
            Field::new(name, DataType::Float64, true),
            Arc::new(rows.iter().map(get).collect::<Float64Array>()),
        )
    };
    let s = |name: &str, get: fn(&BatchRow) -> &str| -> (Field, ArrayRef) {
        (
            Field::new(name, DataType::Utf8, false),
            Arc::new(rows.iter().map(|r| Some(get(r))).collect::<StringArray>()),
        )
    };
    let columns: Vec<(Field, ArrayRef)> = vec![
        s("id", |r| &r.id),
        f("target_drift_m", |r| r.target_drift_m),
        f("target_altitude_m", |r| r.target_altitude_m),
        f("target_diameter_m", |r| r.target_diameter_m),
        f("target_tether_length_m", |r| r.target_tether_length_m),
        s("status", |r| &r.status),
        f("diameter_m", |r| r.diameter_m),
        f("tether_length_m", |r| r.tether_length_m),
        f("drift_m", |r| r.drift_m),
        f("altitude_m", |r| r.altitude_m),
        f("distance_m", |r| r.distance_m),
        f("tension_top_n", |r| r.tension_top_n),
        f("stress_max_pa", |r| r.stress_max_pa),
        f("safety_factor", |r| r.safety_factor),
        (
            Field::new("refine_iterations", DataType::UInt64, true),
            Arc::new(
                rows.iter()
                    .map(|r| r.refine_iterations)
                    .collect::<UInt64Array>(),
            ),
        ),
        (
            Field::new("n_solutions", DataType::UInt64, false),
            Arc::new(
                rows.iter()
                    .map(|r| Some(r.n_solutions as u64))
                    .collect::<UInt64Array>(),
            ),
        ),
        s("error", |r| &r.error),
    ];
    let (fields, arrays): (Vec<Field>, Vec<ArrayRef>) = columns.into_iter().unzip();
    let schema = Arc::new(Schema::new(fields));
    let batch = RecordBatch::try_new(schema.clone(), arrays)?;
    aerostat::store::write_atomically(path, |file| {
        let mut w =
            parquet::arrow::ArrowWriter::try_new(file, schema, None).map_err(|e| e.to_string())?;
        w.write(&batch).map_err(|e| e.to_string())?;
        w.close().map_err(|e| e.to_string())?;
        Ok(())
    })?;
    Ok(())
}
