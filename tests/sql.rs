//! `aerostat sql` (feature `polars`): its answers against the database as arrow-rs reads it,
//! joins of result files, every output format, and the errors. Run by `make check-polars`.
#![cfg(feature = "polars")]

mod common;

use arrow_array::{Array, Float64Array, StringArray, StringViewArray};
use assert_cmd::Command;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

fn aerostat() -> Command {
    Command::cargo_bin("aerostat").unwrap()
}

fn small_db() -> &'static Path {
    static DB: OnceLock<PathBuf> = OnceLock::new();
    DB.get_or_init(|| common::build_small_db("sql"))
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("sql")
        .join(name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Every column of a Parquet file (or every file of a directory), read with arrow-rs:
/// f64 columns as numbers, string columns as text.
#[derive(Default)]
struct Columns {
    numbers: HashMap<String, Vec<f64>>,
    text: HashMap<String, Vec<String>>,
}

impl Columns {
    fn rows(&self) -> usize {
        self.numbers.values().next().map_or(0, Vec::len)
    }
    fn f(&self, name: &str) -> &[f64] {
        &self.numbers[name]
    }
}

fn read_arrow(path: &Path) -> Columns {
    let mut files: Vec<PathBuf> = if path.is_dir() {
        std::fs::read_dir(path)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "parquet"))
            .collect()
    } else {
        vec![path.to_path_buf()]
    };
    files.sort();
    let mut out = Columns::default();
    for f in files {
        let reader = ParquetRecordBatchReaderBuilder::try_new(std::fs::File::open(f).unwrap())
            .unwrap()
            .build()
            .unwrap();
        for batch in reader {
            let batch = batch.unwrap();
            for (field, column) in batch.schema().fields().iter().zip(batch.columns()) {
                let name = field.name().clone();
                if let Some(a) = column.as_any().downcast_ref::<Float64Array>() {
                    assert_eq!(a.null_count(), 0, "{name}");
                    out.numbers
                        .entry(name)
                        .or_default()
                        .extend(a.values().iter());
                } else if let Some(a) = column.as_any().downcast_ref::<StringArray>() {
                    out.text
                        .entry(name)
                        .or_default()
                        .extend(a.iter().map(|s| s.unwrap().to_owned()));
                } else if let Some(a) = column.as_any().downcast_ref::<StringViewArray>() {
                    // polars writes its strings as views
                    out.text
                        .entry(name)
                        .or_default()
                        .extend(a.iter().map(|s| s.unwrap().to_owned()));
                } else {
                    panic!("column {name}: unexpected type {}", field.data_type());
                }
            }
        }
    }
    out
}

/// `aerostat sql QUERY --json ARGS…`: exit code and the rows as JSON objects.
fn sql_json(query: &str, args: &[&str]) -> (i32, Vec<serde_json::Map<String, serde_json::Value>>) {
    let out = aerostat()
        .args(["sql", query, "--json"])
        .args(args)
        .output()
        .unwrap();
    let code = out.status.code().unwrap();
    assert!(
        code < 2,
        "{query}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| match serde_json::from_str(l).unwrap() {
            serde_json::Value::Object(m) => m,
            other => panic!("not an object: {other}"),
        })
        .collect();
    (code, rows)
}

fn db_arg() -> [&'static str; 2] {
    ["--db", small_db().to_str().unwrap()]
}

fn num(row: &serde_json::Map<String, serde_json::Value>, key: &str) -> f64 {
    row[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} in {row:?}"))
}

#[test]
fn count_and_a_filter_equal_the_arrow_reader_values() {
    let db = read_arrow(small_db());
    let (code, rows) = sql_json("SELECT count(*) AS n FROM design", &db_arg());
    assert_eq!(code, 0);
    assert_eq!(num(&rows[0], "n") as usize, db.rows());
    assert_eq!(db.rows(), 25 * 21, "the small grid");

    // designs under a stress limit above an altitude, smallest balloon first
    let (stress_pa, altitude_m) = (60.0e6, 1500.0);
    let (code, rows) = sql_json(
        "SELECT diameter_m, tether_length_m, altitude_m, stress_max_pa FROM design \
         WHERE stress_max_pa < 60.0e6 AND altitude_m > 1500 AND status = 'ok' \
         ORDER BY diameter_m, tether_length_m",
        &db_arg(),
    );
    assert_eq!(code, 0);
    let mut expected: Vec<[f64; 4]> = (0..db.rows())
        .filter(|&i| {
            db.f("stress_max_pa")[i] < stress_pa
                && db.f("altitude_m")[i] > altitude_m
                && db.text["status"][i] == "ok"
        })
        .map(|i| {
            [
                "diameter_m",
                "tether_length_m",
                "altitude_m",
                "stress_max_pa",
            ]
            .map(|c| db.f(c)[i])
        })
        .collect();
    expected.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    assert!(
        expected.len() > 10 && expected.len() < db.rows() / 2,
        "a filter that keeps some rows and drops some: {}",
        expected.len()
    );
    let got: Vec<[f64; 4]> = rows
        .iter()
        .map(|r| {
            [
                "diameter_m",
                "tether_length_m",
                "altitude_m",
                "stress_max_pa",
            ]
            .map(|c| num(r, c))
        })
        .collect();
    // the same rows, the same values to the last bit (JSON carries the shortest exact text)
    assert_eq!(got, expected);
}

#[test]
fn a_group_by_max_and_min_equal_a_direct_computation() {
    let db = read_arrow(small_db());
    let (code, rows) = sql_json(
        "SELECT diameter_m, max(altitude_m) AS top_m, min(drift_m) AS least_drift_m, \
         count(*) AS n FROM design GROUP BY diameter_m ORDER BY diameter_m",
        &db_arg(),
    );
    assert_eq!(code, 0);
    let mut expected: BTreeMap<u64, (f64, f64, usize)> = BTreeMap::new();
    for i in 0..db.rows() {
        let e = expected.entry(db.f("diameter_m")[i].to_bits()).or_insert((
            f64::NEG_INFINITY,
            f64::INFINITY,
            0,
        ));
        e.0 = e.0.max(db.f("altitude_m")[i]);
        e.1 = e.1.min(db.f("drift_m")[i]);
        e.2 += 1;
    }
    let mut expected: Vec<(f64, (f64, f64, usize))> = expected
        .into_iter()
        .map(|(d, v)| (f64::from_bits(d), v))
        .collect();
    expected.sort_by(|a, b| a.0.total_cmp(&b.0));
    assert_eq!(rows.len(), expected.len());
    assert_eq!(rows.len(), 25);
    for (row, (d, (top, least, n))) in rows.iter().zip(&expected) {
        assert_eq!(num(row, "diameter_m"), *d);
        assert_eq!(num(row, "top_m"), *top, "D = {d}");
        assert_eq!(num(row, "least_drift_m"), *least, "D = {d}");
        assert_eq!(num(row, "n") as usize, *n, "D = {d}");
    }
}

#[test]
fn a_wind_axis_database_gives_each_designs_worst_case_over_the_winds() {
    let dir = scratch("wind-axis");
    let db = dir.join("winds.parquet");
    aerostat()
        .args([
            "build",
            "--d-min-m",
            "5",
            "--d-max-m",
            "7",
            "--d-step-m",
            "0.5",
        ])
        .args([
            "--length-samples",
            "6",
            "--wind-m-per-s",
            "2:5",
            "--wind-samples",
            "4",
        ])
        .arg("-o")
        .arg(&db)
        .assert()
        .success();
    let cols = read_arrow(&db);
    let winds = cols.f("wind_speed_m_per_s");
    let (code, rows) = sql_json(
        "SELECT diameter_m, tether_length_m, min(altitude_m) AS worst_altitude_m, \
         max(drift_m) AS worst_drift_m, count(*) AS winds \
         FROM design WHERE wind_speed_m_per_s BETWEEN 2 AND 5 \
         GROUP BY diameter_m, tether_length_m ORDER BY diameter_m, tether_length_m",
        &["--db", db.to_str().unwrap()],
    );
    assert_eq!(code, 0);
    assert_eq!(rows.len(), 5 * 6, "one row per design (D, L)");
    for row in &rows {
        let (d, l) = (num(row, "diameter_m"), num(row, "tether_length_m"));
        let at: Vec<usize> = (0..cols.rows())
            .filter(|&i| cols.f("diameter_m")[i] == d && cols.f("tether_length_m")[i] == l)
            .filter(|&i| (2.0..=5.0).contains(&winds[i]))
            .collect();
        assert_eq!(num(row, "winds") as usize, at.len());
        assert_eq!(at.len(), 4, "four wind speeds");
        let worst_h = at
            .iter()
            .map(|&i| cols.f("altitude_m")[i])
            .fold(f64::INFINITY, f64::min);
        let worst_x = at
            .iter()
            .map(|&i| cols.f("drift_m")[i])
            .fold(f64::NEG_INFINITY, f64::max);
        assert_eq!(num(row, "worst_altitude_m"), worst_h, "D {d}, L {l}");
        assert_eq!(num(row, "worst_drift_m"), worst_x, "D {d}, L {l}");
    }
}

#[test]
fn a_directory_of_shards_is_one_table() {
    let dir = scratch("shards");
    let shards = dir.join("db");
    std::fs::create_dir_all(&shards).unwrap();
    for k in ["1/2", "2/2"] {
        let name = format!("part-{}.parquet", &k[..1]);
        aerostat()
            .arg("build")
            .args(common::SMALL_GRID)
            .args(["--shard", k, "-o"])
            .arg(shards.join(name))
            .assert()
            .success();
    }
    let query = "SELECT count(*) AS n, sum(altitude_m) AS h FROM design";
    let (_, whole) = sql_json(query, &db_arg());
    let (_, parts) = sql_json(query, &["--db", shards.to_str().unwrap()]);
    assert_eq!(num(&parts[0], "n"), num(&whole[0], "n"));
    let (a, b) = (num(&parts[0], "h"), num(&whole[0], "h"));
    assert!((a - b).abs() <= 1e-9 * b, "{a} vs {b}");
}

/// A target list with ids, its batch results, and a table of the user's own keyed by the same
/// ids (the site of each target).
fn targets_results_and_sites() -> [PathBuf; 3] {
    let dir = scratch("join");
    let targets = dir.join("targets.csv");
    std::fs::write(
        &targets,
        "id,drift_m,altitude_m,diameter_m,tether_length_m\n\
         t1,478,864,,\n\
         t2,900,1200,,\n\
         t3,,1000,6,\n\
         t4,,,5,1000\n\
         t5,2000,1500,,\n\
         t6,100,100,5,\n",
    )
    .unwrap();
    let sites = dir.join("sites.csv");
    std::fs::write(
        &sites,
        "id,site\nt1,north\nt2,north\nt3,south\nt4,south\nt5,east\nt6,east\n",
    )
    .unwrap();
    let results = dir.join("results.csv");
    let out = aerostat()
        .args(["batch"])
        .arg(&targets)
        .args(db_arg())
        .arg("-o")
        .arg(&results)
        .output()
        .unwrap();
    // t6 gives three targets: an error row, and the batch's worst-row exit code 2
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        std::fs::read_to_string(&results).unwrap().lines().count(),
        7
    );
    [targets, results, sites]
}

#[test]
fn joining_batch_results_to_their_targets_by_id_gives_each_row_once() {
    let [targets, results, sites] = targets_results_and_sites();
    let t = format!("t={}", targets.display());
    let r = format!("r={}", results.display());
    let s = format!("s={}", sites.display());
    let (code, rows) = sql_json(
        "SELECT t.id, t.drift_m AS asked_drift_m, r.target_drift_m, r.status, r.diameter_m \
         FROM r JOIN t ON r.id = t.id ORDER BY t.id",
        &["--table", &t, "--table", &r],
    );
    assert_eq!(code, 0);
    let ids: Vec<&str> = rows.iter().map(|r| r["id"].as_str().unwrap()).collect();
    assert_eq!(ids, ["t1", "t2", "t3", "t4", "t5", "t6"]);
    for row in &rows {
        // the results echo the targets they answer (a whole number in the CSV is read as an
        // integer, the results' as a float: equal as numbers)
        assert_eq!(
            row["asked_drift_m"].as_f64(),
            row["target_drift_m"].as_f64(),
            "{row:?}"
        );
    }
    // t4 asks for D and L themselves: the design is the one given
    assert_eq!(num(&rows[3], "diameter_m"), 5.0);
    // the error row is joined too, with no design
    assert_eq!(
        rows[5]["diameter_m"],
        serde_json::Value::Null,
        "{:?}",
        rows[5]
    );
    // three tables: the user's own sites, one count per site
    let (_, per_site) = sql_json(
        "SELECT s.site, count(*) AS n, sum(CASE WHEN r.status = 'error' THEN 1 ELSE 0 END) AS errors \
         FROM r JOIN t ON r.id = t.id JOIN s ON s.id = t.id GROUP BY s.site ORDER BY s.site",
        &["--table", &t, "--table", &r, "--table", &s],
    );
    let counts: Vec<(String, f64, f64)> = per_site
        .iter()
        .map(|s| {
            (
                s["site"].as_str().unwrap().to_owned(),
                num(s, "n"),
                num(s, "errors"),
            )
        })
        .collect();
    assert_eq!(
        counts,
        [
            ("east".into(), 2.0, 1.0),
            ("north".into(), 2.0, 0.0),
            ("south".into(), 2.0, 0.0)
        ]
    );
}

#[test]
fn every_output_format_carries_the_same_rows() {
    let dir = scratch("formats");
    let query = "SELECT diameter_m, tether_length_m, altitude_m, status FROM design \
                 WHERE diameter_m = 5 ORDER BY tether_length_m";
    let (_, json_rows) = sql_json(query, &db_arg());
    assert_eq!(json_rows.len(), 21);
    for ext in ["csv", "parquet", "json", "ndjson"] {
        let out = dir.join(format!("out.{ext}"));
        aerostat()
            .args(["sql", query])
            .args(db_arg())
            .arg("-o")
            .arg(&out)
            .assert()
            .code(0)
            .stderr(predicates::str::contains("21 rows × 4 columns"));
        let altitudes: Vec<f64> = match ext {
            "csv" => {
                let mut r = csv::Reader::from_path(&out).unwrap();
                assert_eq!(
                    r.headers().unwrap(),
                    vec!["diameter_m", "tether_length_m", "altitude_m", "status"]
                );
                r.records()
                    .map(|rec| rec.unwrap()[2].parse().unwrap())
                    .collect()
            }
            "parquet" => read_arrow(&out).f("altitude_m").to_vec(),
            "json" => {
                let v: Vec<serde_json::Value> =
                    serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
                v.iter()
                    .map(|r| r["altitude_m"].as_f64().unwrap())
                    .collect()
            }
            _ => std::fs::read_to_string(&out)
                .unwrap()
                .lines()
                .map(|l| {
                    serde_json::from_str::<serde_json::Value>(l).unwrap()["altitude_m"]
                        .as_f64()
                        .unwrap()
                })
                .collect(),
        };
        let expected: Vec<f64> = json_rows.iter().map(|r| num(r, "altitude_m")).collect();
        assert_eq!(altitudes, expected, "{ext}");
        // nothing left beside the output
        let leftovers: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().starts_with('.'))
            .collect();
        assert!(leftovers.is_empty(), "{leftovers:?}");
    }
    // CSV on stdout, and polars' table with its shape and every column
    let csv_out = aerostat()
        .args(["sql", query, "--csv"])
        .args(db_arg())
        .output()
        .unwrap();
    let text = String::from_utf8(csv_out.stdout).unwrap();
    assert_eq!(text.lines().count(), 22, "{text}");
    assert!(text.starts_with("diameter_m,tether_length_m,altitude_m,status\n"));
    let table = aerostat()
        .args(["sql", query, "--max-rows", "6"])
        .args(db_arg())
        .output()
        .unwrap();
    let table = String::from_utf8(table.stdout).unwrap();
    assert!(table.starts_with("shape: (21, 4)"), "{table}");
    for c in ["diameter_m", "tether_length_m", "altitude_m", "status", "…"] {
        assert!(table.contains(c), "{c} in\n{table}");
    }
    let body_rows = table.lines().filter(|l| l.starts_with('│')).count();
    // header lines (name, ---, type) + 6 rows + the ellipsis row
    assert_eq!(body_rows, 3 + 6 + 1, "{table}");
}

#[test]
fn an_empty_result_exits_1_with_a_header_only_csv() {
    let out = scratch("empty").join("none.csv");
    aerostat()
        .args([
            "sql",
            "SELECT diameter_m, altitude_m FROM design WHERE altitude_m > 1.0e9",
        ])
        .args(db_arg())
        .arg("-o")
        .arg(&out)
        .assert()
        .code(1);
    assert_eq!(
        std::fs::read_to_string(&out).unwrap(),
        "diameter_m,altitude_m\n"
    );
    let (code, rows) = sql_json("SELECT * FROM design WHERE diameter_m < 0", &db_arg());
    assert_eq!((code, rows.len()), (1, 0));
}

#[test]
fn bad_sql_unknown_names_and_missing_files_exit_2_naming_them() {
    let results = scratch("errors").join("r.csv");
    std::fs::write(&results, "id,drift_m\na,1\n").unwrap();
    let r = format!("r={}", results.display());
    let cases: [(&str, &[&str], &[&str]); 9] = [
        ("SELEC * FROM design", &[], &["sql parser error", "SELEC"]),
        (
            "SELECT foo_m FROM design",
            &[],
            &["foo_m", "valid columns", "altitude_m"],
        ),
        ("SELECT * FROM nowhere", &[], &["nowhere", "tables: design"]),
        (
            "SELECT * FROM r JOIN nowhere USING (id)",
            &["--table", &r],
            &["nowhere", "design, r"],
        ),
        (
            "SELECT * FROM design WHERE stress_max_pa < 60e6",
            &[],
            &["60e6", "60.0e6"],
        ),
        (
            "SELECT * FROM m",
            &["--table", "m=/no/such/file.csv"],
            &["table m", "/no/such/file.csv", "no such file"],
        ),
        (
            "SELECT * FROM m",
            &["--table", "m"],
            &["--table", "NAME=PATH"],
        ),
        (
            "SELECT * FROM m",
            &["--table", "m=notes.txt"],
            &["notes.txt", ".csv or .parquet"],
        ),
        (
            "SELECT 1",
            &["--table", "2m=x.csv"],
            &["\"2m\"", "is invalid"],
        ),
    ];
    for (query, extra, words) in cases {
        let out = aerostat()
            .args(["sql", query])
            .args(db_arg())
            .args(extra)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{query} {extra:?}: {err}");
        assert!(out.stdout.is_empty(), "{query}");
        assert_eq!(err.lines().count(), 1, "one line: {err}");
        for w in words {
            assert!(err.contains(w), "{query} {extra:?}: {w:?} in {err}");
        }
    }
    // the database itself: missing, or not an aerostat database
    for (db, word) in [
        ("/no/such/db.parquet", "no such database"),
        ("Cargo.toml", "not a Parquet file"),
    ] {
        aerostat()
            .args(["sql", "SELECT count(*) FROM design", "--db", db])
            .assert()
            .code(2)
            .stderr(predicates::str::contains(format!("--db {db}")))
            .stderr(predicates::str::contains(word));
    }
    // an unknown output extension is refused before anything is written
    let out = scratch("errors").join("out.xlsx");
    aerostat()
        .args(["sql", "SELECT 1 AS one"])
        .arg("-o")
        .arg(&out)
        .assert()
        .code(2)
        .stderr(predicates::str::contains(".csv, .parquet, .json"));
    assert!(!out.exists());
}

#[test]
fn a_query_of_result_files_alone_needs_no_database() {
    let dir = scratch("no-db");
    let r = dir.join("r.csv");
    std::fs::write(&r, "id,drift_m\na,1\nb,2.5\n").unwrap();
    // run where there is no data/design.parquet: nothing is built
    let out = aerostat()
        .current_dir(&dir)
        .args([
            "sql",
            "SELECT sum(drift_m) AS x FROM r",
            "--json",
            "--table",
            "r=r.csv",
        ])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(String::from_utf8(out.stdout).unwrap(), "{\"x\":3.5}\n");
    assert!(!dir.join("data").exists(), "no database was built");
}

#[test]
fn the_library_session_answers_as_the_command_does() {
    use aerostat::explore::Session;
    let mut session = Session::new();
    session.register_database("design", small_db()).unwrap();
    let sql = "SELECT diameter_m, altitude_m FROM design WHERE tether_length_m = 0 \
               ORDER BY diameter_m";
    let frame = session.query(sql).unwrap();
    assert_eq!(frame.height(), 25, "one zero-length row per diameter");
    // the command on the same database prints the frame's rows, byte for byte
    let mut library = Vec::new();
    aerostat::explore::write_ndjson(&frame, &mut library).unwrap();
    let out = aerostat()
        .args(["sql", sql, "--json"])
        .args(db_arg())
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(library).unwrap()
    );
    let e = session.register_database("design", small_db()).unwrap_err();
    assert!(e.to_string().contains("registered twice"), "{e}");
    let e = session
        .register_database("other", Path::new("Cargo.toml"))
        .unwrap_err();
    assert!(matches!(e, aerostat::Error::Database(..)), "{e}");
}

#[test]
fn hostile_statements_are_errors_or_answers_never_a_crash() {
    // each: an error (exit 2, one line) or an answer (exit 0/1), never a panic or a hang
    let statements = [
        "",
        ";",
        "SELECT * FROM design; SELECT 1",
        "SELECT * FROM design LIMIT -1",
        "SELECT * FROM design ORDER BY 100",
        "WITH RECURSIVE t AS (SELECT 1) SELECT * FROM t",
        "SELECT 1 AS a, 2 AS a",
        "SELECT CAST(status AS DOUBLE) FROM design",
        "SELECT count(*) FROM design d1 CROSS JOIN design d2 CROSS JOIN design d3",
        // integer overflow inside polars: a panic in a build with overflow checks
        "SELECT POW(10, 400) AS x",
        "SELECT -9223372036854775808 - 1 AS x",
        "SELECT * FROM read_parquet('Cargo.toml')",
        &format!("SELECT {}1{} AS x", "(".repeat(5000), ")".repeat(5000)),
    ];
    for q in statements {
        let out = aerostat()
            .args(["sql", q, "--json"])
            .args(db_arg())
            .timeout(std::time::Duration::from_secs(60))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        let code = out.status.code();
        let shown = &q[..q.len().min(60)];
        assert!(matches!(code, Some(0..=2)), "{shown}: {code:?} {err}");
        assert!(!err.contains("panicked"), "{shown}: {err}");
        if code == Some(2) {
            assert!(err.starts_with("error: "), "{shown}: {err}");
            assert_eq!(err.lines().count(), 1, "{shown}: {err}");
        }
    }
    // the exponent hint only where an exponent is the trouble
    let out = aerostat()
        .args(["sql", "SELECT 9223372036854775808 AS x"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("cannot parse literal") && !err.contains("60.0e6"),
        "{err}"
    );
}

#[test]
fn lists_are_json_arrays_and_a_bad_output_is_refused_before_the_query_runs() {
    let (_, rows) = sql_json(
        "SELECT diameter_m, array_agg(tether_length_m) AS lengths_m FROM design \
         WHERE diameter_m = 5 GROUP BY diameter_m",
        &db_arg(),
    );
    let lengths = rows[0]["lengths_m"].as_array().unwrap();
    assert_eq!(lengths.len(), 21);
    let db = read_arrow(small_db());
    let expected: Vec<f64> = (0..db.rows())
        .filter(|&i| db.f("diameter_m")[i] == 5.0)
        .map(|i| db.f("tether_length_m")[i])
        .collect();
    let got: Vec<f64> = lengths.iter().map(|v| v.as_f64().unwrap()).collect();
    assert_eq!(got, expected);
    // a missing file behind a bad extension: the extension is the error, nothing is run
    aerostat()
        .args(["sql", "SELECT * FROM nowhere", "-o", "out.txt"])
        .args(db_arg())
        .assert()
        .code(2)
        .stderr(predicates::str::contains("--out out.txt"));
}
