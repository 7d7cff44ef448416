//! Inverse design through the binary and the library, on a small database built once.

mod common;
use assert_cmd::Command;
use predicates::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use aerostat::ascent::{self, Lookup};
use aerostat::design::Column;
use aerostat::query::{Engine, Query, Status, Target};
use aerostat::tether::TetherSolution;
use aerostat::{store, Config, Method, Model};

fn db() -> &'static Path {
    static DB: OnceLock<PathBuf> = OnceLock::new();
    DB.get_or_init(|| common::build_small_db("query-tests"))
}

fn aerostat() -> Command {
    Command::cargo_bin("aerostat").unwrap()
}

fn query_json(args: &[&str]) -> (i32, serde_json::Value) {
    let out = aerostat()
        .arg("query")
        .arg("--db")
        .arg(db())
        .args(args)
        .arg("--json")
        .output()
        .unwrap();
    let v = serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|_| panic!("{}", String::from_utf8_lossy(&out.stderr)));
    (out.status.code().unwrap_or(-1), v)
}

/// The Table 1 balloon with diameter `d`.
fn model(d: f64) -> Model {
    Model::new(&Config::default().with_diameter_m(d)).unwrap()
}

/// Run a design forward: (X, H) at (D, L).
fn forward(d: f64, l: f64) -> (f64, f64) {
    let s = ascent::profile(&model(d), Method::Continuous, l, Lookup::Root, 0.0).unwrap();
    (s.drift_m, s.altitude_m)
}

/// A deterministic uniform generator on [0, 1) (a 64-bit LCG).
fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
    move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The real design of balloon `d` at fraction `u` of its L_max: (L, the equilibrium there).
fn design_at(d: f64, u: f64) -> (f64, TetherSolution) {
    let m = model(d);
    let r = ascent::reach(&m, Method::Continuous, None).unwrap();
    let l = u * r.top.max_length_m;
    (l, ascent::at_length(&m, &r, l, 0.0, 0.0).unwrap().0)
}

#[test]
fn the_first_paper_case_is_exact_and_reproduces_its_targets() {
    let (code, v) = query_json(&["--x-m", "4000", "--h-m", "4000"]);
    assert_eq!(code, 0);
    assert_eq!(v["status"], "exact");
    let s = &v["solutions"][0];
    for key in [
        "diameter_m",
        "tether_length_m",
        "drift_m",
        "altitude_m",
        "distance_m",
        "tension_top_n",
        "stress_max_pa",
        "safety_factor",
        "refine_iterations",
    ] {
        assert!(s.get(key).is_some(), "solution lacks {key}");
    }
    let (d, l) = (
        s["diameter_m"].as_f64().unwrap(),
        s["tether_length_m"].as_f64().unwrap(),
    );
    let (x, h) = forward(d, l);
    assert!(
        (x - 4000.0).abs() < 0.01 && (h - 4000.0).abs() < 0.01,
        "forward ({x}, {h}) at D {d} L {l}"
    );
    assert_eq!(v["target"]["drift_m"], 4000.0);
}

#[test]
fn a_nearest_answer_exits_1_and_is_still_printed() {
    aerostat()
        .args(["query", "--x-m", "2000", "--h-m", "1500", "--db"])
        .arg(db())
        .assert()
        .code(1)
        .stdout(predicate::str::contains(
            "no exact design; nearest feasible design",
        ));
    let (code, v) = query_json(&["--d-m", "8", "--h-m", "4000"]);
    assert_eq!((code, v["status"].as_str()), (1, Some("nearest")));
    // D stays fixed; the nearest is the top of its ascent
    let s = &v["solutions"][0];
    assert_eq!(s["diameter_m"], 8.0);
    let top = ascent::max_altitude(&model(8.0), Method::Continuous).unwrap();
    assert!((s["tether_length_m"].as_f64().unwrap() - top.max_length_m).abs() < 1e-6);
}

#[test]
fn one_dimensional_queries_hit_their_targets() {
    let (_, v) = query_json(&["--l-m", "267", "--x-m", "150"]);
    let s = &v["solutions"][0];
    assert_eq!(v["status"], "exact");
    let (x, _) = forward(s["diameter_m"].as_f64().unwrap(), 267.0);
    assert!((x - 150.0).abs() < 0.01, "{x}");
    let (_, v) = query_json(&["--d-m", "6", "--x-m", "800"]);
    let l = v["solutions"][0]["tether_length_m"].as_f64().unwrap();
    assert!((forward(6.0, l).0 - 800.0).abs() < 0.01);
    let (_, v) = query_json(&["--d-m", "6", "--h-m", "1500"]);
    let l = v["solutions"][0]["tether_length_m"].as_f64().unwrap();
    assert!((forward(6.0, l).1 - 1500.0).abs() < 0.01);
    // D and L given: the forward model's answer; the authors' tool prints H = 863.5 m at
    // L = 1000 m (to 0.1 m), and the continuum differs from the tool's 1 m-step march by ~1 cm
    let (code, v) = query_json(&["--d-m", "5", "--l-m", "1000"]);
    assert_eq!(code, 0);
    let h = v["solutions"][0]["altitude_m"].as_f64().unwrap();
    assert!((h - 863.5).abs() < 0.05 + 0.02, "{h}");
}

/// Random designs inside the feasible set, run forward and queried back: the answer reproduces
/// the targets to 0.01 m, and it is the design they came from unless another one also fits.
#[test]
fn random_feasible_targets_come_back_to_their_design() {
    let table = store::load_columns(db(), &Column::QUERY).unwrap();
    let config = Config::default();
    let engine = Engine::new(&table, &config).unwrap();
    let mut next = uniform(12345);
    for _ in 0..12 {
        let d = 3.2 + 5.6 * next();
        let (l, s) = design_at(d, 0.1 + 0.8 * next());
        let q = Query {
            target: Target {
                drift_m: Some(s.drift_m),
                altitude_m: Some(s.altitude_m),
                ..Default::default()
            },
            ..Default::default()
        };
        let a = engine.answer(&q).unwrap();
        assert_eq!(a.status, Status::Exact, "D {d} L {l}");
        for sol in &a.solutions {
            let (x, h) = forward(sol.diameter_m, sol.tether_length_m);
            assert!((x - s.drift_m).abs() < 0.01 && (h - s.altitude_m).abs() < 0.01);
        }
        assert!(
            a.solutions
                .iter()
                .any(|sol| (sol.diameter_m - d).abs() < 1e-5
                    && (sol.tether_length_m - l).abs() < 1e-3),
            "D {d} L {l} not among {:?}",
            a.solutions
        );
    }
}

/// The nearest feasible design is at least as close as every database cell, and lies on the
/// boundary of the feasible set (here: the maxima curve L = L_max(D) or a diameter bound).
#[test]
fn the_nearest_design_beats_every_grid_point_and_lies_on_the_boundary() {
    let table = store::load(db()).unwrap();
    let config = Config::default();
    let engine = Engine::new(&table, &config).unwrap();
    // three chosen targets, then random ones over [0, 8000]² m (the exact ones are skipped)
    let mut next = uniform(4242);
    let random = (0..40).map(|_| (8000.0 * next(), 8000.0 * next()));
    let mut checked = 0;
    for (k, (x, h)) in [(2000.0, 1500.0), (200.0, 4500.0), (6000.0, 800.0)]
        .into_iter()
        .chain(random)
        .enumerate()
    {
        let q = Query {
            target: Target {
                drift_m: Some(x),
                altitude_m: Some(h),
                ..Default::default()
            },
            ..Default::default()
        };
        let a = engine.answer(&q).unwrap();
        if k >= 3 && a.status == Status::Exact {
            continue;
        }
        assert_eq!(a.status, Status::Nearest, "({x}, {h})");
        checked += 1;
        let s = a.solutions[0];
        let best_grid = (0..table.tether_length_m.len())
            .filter(|&k| table.ok[k])
            .map(|k| {
                (table.column(Column::DriftM).unwrap()[k] - x)
                    .hypot(table.column(Column::AltitudeM).unwrap()[k] - h)
            })
            .fold(f64::INFINITY, f64::min);
        assert!(
            s.distance_m <= best_grid + 1e-9,
            "({x}, {h}): {} vs grid {best_grid}",
            s.distance_m
        );
        let top = ascent::max_altitude(&model(s.diameter_m), Method::Continuous).unwrap();
        let on_max = (s.tether_length_m - top.max_length_m).abs() < 1e-3 * top.max_length_m;
        let on_bound = (s.diameter_m - 3.0).abs() < 1e-9 || (s.diameter_m - 9.0).abs() < 1e-9;
        assert!(
            on_max || on_bound,
            "({x}, {h}): D {} L {} (L_max {})",
            s.diameter_m,
            s.tether_length_m,
            top.max_length_m
        );
    }
    assert!(checked >= 25, "only {checked} targets were out of reach");
}

/// Length-given queries on random designs: (L, X*) and (L, H*) both come back to the design
/// they were made from, including designs just above the edge L = L_max(D), whose root lies
/// between that edge and the first grid column that reaches L.
#[test]
fn length_queries_come_back_to_their_design_up_to_the_edge() {
    let table = store::load_columns(db(), &Column::QUERY).unwrap();
    let config = Config::default();
    let engine = Engine::new(&table, &config).unwrap();
    let mut next = uniform(777);
    for k in 0..10 {
        let d = 3.3 + 5.4 * next();
        // half the cases within 0.2 % of L_max: below the first grid column reaching L
        let u = if k % 2 == 0 {
            0.1 + 0.8 * next()
        } else {
            0.998 + 0.0019 * next()
        };
        let (l, s) = design_at(d, u);
        for (x, h) in [(Some(s.drift_m), None), (None, Some(s.altitude_m))] {
            let q = Query {
                target: Target {
                    tether_length_m: Some(l),
                    drift_m: x,
                    altitude_m: h,
                    ..Default::default()
                },
                ..Default::default()
            };
            let a = engine.answer(&q).unwrap();
            assert_eq!(a.status, Status::Exact, "D {d} L {l} u {u} {x:?} {h:?}");
            let sol = a.solutions[0];
            assert!((sol.diameter_m - d).abs() < 1e-6, "D {d} vs {sol:?}");
            let (xf, hf) = forward(sol.diameter_m, l);
            let miss = x.map_or(hf - s.altitude_m, |_| xf - s.drift_m);
            assert!(miss.abs() < 0.01, "forward misses by {miss} m");
        }
    }
}

/// A drift no design reaches at this length: the nearest is the balloon that only just reaches
/// L (on the edge L = L_max(D), where the drift at L is largest), closer than every grid column.
#[test]
fn an_unreachable_drift_at_a_given_length_is_answered_on_the_edge() {
    let table = store::load_columns(db(), &Column::QUERY).unwrap();
    let config = Config::default();
    let engine = Engine::new(&table, &config).unwrap();
    let (l, x) = (1500.0, 5000.0);
    let q = Query {
        target: Target {
            tether_length_m: Some(l),
            drift_m: Some(x),
            ..Default::default()
        },
        ..Default::default()
    };
    let a = engine.answer(&q).unwrap();
    assert_eq!(a.status, Status::Nearest);
    let s = a.solutions[0];
    let top = ascent::max_altitude(&model(s.diameter_m), Method::Continuous).unwrap();
    assert!(
        (top.max_length_m - l).abs() < 0.01,
        "L_max {} at D {}",
        top.max_length_m,
        s.diameter_m
    );
    assert!((s.tether_length_m - l).abs() < 0.01);
    let miss = (s.drift_m - x).abs();
    for &d in &table.diameters {
        let m = model(d);
        let r = ascent::reach(&m, Method::Continuous, None).unwrap();
        if r.top.max_length_m >= l {
            let xd = ascent::at_length(&m, &r, l, 0.0, 0.0).unwrap().0.drift_m;
            assert!(
                miss <= (xd - x).abs() + 1e-9,
                "column D {d}: {xd} beats {}",
                s.drift_m
            );
        }
    }
}

/// The engine intersects the isolines only in windows around the cells where both change
/// sign; the crossings are those of the whole-grid isolines, found here by brute force.
#[test]
fn windowed_isoline_crossings_are_the_whole_grid_crossings() {
    let table = store::load_columns(db(), &Column::QUERY).unwrap();
    let config = Config::default();
    let engine = Engine::new(&table, &config).unwrap();
    let cross = |p1: (f64, f64), p2: (f64, f64), q1: (f64, f64), q2: (f64, f64)| {
        let (r, s) = ((p2.0 - p1.0, p2.1 - p1.1), (q2.0 - q1.0, q2.1 - q1.1));
        let den = r.0 * s.1 - r.1 * s.0;
        let w = (q1.0 - p1.0, q1.1 - p1.1);
        let (t, u) = ((w.0 * s.1 - w.1 * s.0) / den, (w.0 * r.1 - w.1 * r.0) / den);
        (den != 0.0 && (0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u))
            .then_some((p1.0 + t * r.0, p1.1 + t * r.1))
    };
    let mut total = 0;
    for (x, h) in [
        (4000.0, 4000.0),
        (300.0, 600.0),
        (1500.0, 3000.0),
        (2500.0, 900.0),
    ] {
        let xs = engine.isolines(Column::DriftM, x).unwrap();
        let hs = engine.isolines(Column::AltitudeM, h).unwrap();
        let mut brute = Vec::new();
        for a in xs.iter().flat_map(|l| l.windows(2)) {
            for b in hs.iter().flat_map(|l| l.windows(2)) {
                brute.extend(cross(a[0], a[1], b[0], b[1]));
            }
        }
        let fast = engine.isoline_intersections(x, h).unwrap();
        assert!(!fast.is_empty() || brute.is_empty());
        for p in &brute {
            assert!(
                fast.iter()
                    .any(|f| (f.0 - p.0).abs() < 1e-9 && (f.1 - p.1).abs() < 1e-9),
                "({x}, {h}): crossing {p:?} missing from {fast:?}"
            );
        }
        for f in &fast {
            assert!(brute
                .iter()
                .any(|p| (f.0 - p.0).abs() < 1e-9 && (f.1 - p.1).abs() < 1e-9));
        }
        total += brute.len();
    }
    assert!(total >= 3, "the targets should cross somewhere ({total})");
}

#[test]
fn constraints_make_designs_infeasible() {
    let (_, free) = query_json(&["--x-m", "4000", "--h-m", "4000"]);
    let d = free["solutions"][0]["diameter_m"].as_f64().unwrap();
    let (code, v) = query_json(&[
        "--x-m",
        "4000",
        "--h-m",
        "4000",
        "--max-diameter-m",
        &format!("{}", d - 0.5),
    ]);
    assert_eq!((code, v["status"].as_str()), (1, Some("nearest")));
    assert!(v["solutions"][0]["diameter_m"].as_f64().unwrap() <= d - 0.5 + 1e-9);
    let (code, v) = query_json(&["--x-m", "4000", "--h-m", "4000", "--max-stress-pa", "5e7"]);
    assert_eq!(code, 1);
    assert!(v["solutions"][0]["stress_max_pa"].as_f64().unwrap() <= 5e7);
}

/// A D- or L-given query whose free answer overstresses the tether: the answer moves along
/// the line to where the stress meets the limit (nearest), stays exact where the target is
/// reachable within it, and is an error naming the constraints where nothing on the line is.
#[test]
fn a_stress_limit_moves_one_dimensional_answers_along_their_line() {
    let stress = |v: &serde_json::Value| v["solutions"][0]["stress_max_pa"].as_f64().unwrap();
    for line in [
        ["--d-m", "8", "--x-m", "3000"],
        ["--l-m", "3000", "--x-m", "1500"],
    ] {
        let (code, free) = query_json(&line);
        assert_eq!(code, 0);
        let limit = 0.995 * stress(&free);
        let mut args = line.to_vec();
        let text = format!("{limit}");
        args.extend(["--max-stress-pa", &text]);
        let (code, v) = query_json(&args);
        assert_eq!((code, v["status"].as_str()), (1, Some("nearest")), "{v}");
        let s = &v["solutions"][0];
        assert!(
            stress(&v) <= limit && stress(&v) > limit * (1.0 - 1e-6),
            "{s}"
        );
        // the achieved values come from the model at the reported design
        let (x, h) = forward(
            s["diameter_m"].as_f64().unwrap(),
            s["tether_length_m"].as_f64().unwrap(),
        );
        assert!((x - s["drift_m"].as_f64().unwrap()).abs() < 0.01);
        assert!((h - s["altitude_m"].as_f64().unwrap()).abs() < 0.01);
        // the same limit as a safety factor gives the same design
        let sf = free["solutions"][0]["safety_factor"].as_f64().unwrap() / 0.995;
        let mut args = line.to_vec();
        let text = format!("{sf}");
        args.extend(["--min-safety-factor", &text]);
        let (_, w) = query_json(&args);
        assert!(
            (w["solutions"][0]["diameter_m"].as_f64().unwrap() - s["diameter_m"].as_f64().unwrap())
                .abs()
                < 1e-6
        );
        // nothing on the line is that light: a valid question without an answer (exit 1)
        let mut args = line.to_vec();
        args.extend(["--max-stress-pa", "1e5"]);
        aerostat()
            .arg("query")
            .arg("--db")
            .arg(db())
            .args(&args)
            .assert()
            .code(1)
            .stdout(predicate::str::is_empty())
            .stderr(predicate::str::contains(
                "no feasible design: no design with the given D or L keeps the tether stress under 100000 Pa",
            ));
    }
    // a limit met only between the L_max edge (D ≈ 6.14 m for L 3000 m) and the first grid
    // column that reaches L (6.25 m here)
    let (code, v) = query_json(&[
        "--l-m",
        "3000",
        "--x-m",
        "1500",
        "--max-stress-pa",
        "3.44e7",
    ]);
    assert_eq!((code, v["status"].as_str()), (1, Some("nearest")), "{v}");
    let d = v["solutions"][0]["diameter_m"].as_f64().unwrap();
    assert!(d < 6.25 && (stress(&v) - 3.44e7).abs() < 10.0, "D {d}: {v}");
    // within the limit the target is still met exactly (D 8: stress falls as the tether pays out)
    let (code, v) = query_json(&["--d-m", "8", "--x-m", "3500", "--max-stress-pa", "6.7e7"]);
    assert_eq!((code, v["status"].as_str()), (0, Some("exact")));
    assert!(stress(&v) <= 6.7e7);
}

#[test]
fn bad_queries_and_databases_are_clear_errors() {
    let fails = |args: &[&str], msg: &str| {
        aerostat()
            .arg("query")
            .args(args)
            .assert()
            .code(2)
            .stderr(predicate::str::contains(msg));
    };
    let db = db().to_str().unwrap();
    fails(&["--x-m", "4000", "--db", db], "exactly two of");
    fails(
        &["--x-m", "1", "--h-m", "2", "--d-m", "5", "--db", db],
        "exactly two of",
    );
    fails(
        &["--x-m", "-5", "--h-m", "100", "--db", db],
        "drift_m = -5 is invalid",
    );
    fails(
        &[
            "--x-m",
            "5",
            "--h-m",
            "100",
            "--db",
            "/nonexistent/db.parquet",
        ],
        "no such database",
    );
    fails(
        &[
            "--x-m",
            "5",
            "--h-m",
            "100",
            "--db",
            db,
            "--payload-mass-kg",
            "6",
        ],
        "balloon.payload_mass_kg = 5.0 (database) vs 6.0 (query)",
    );
    let dir = tempfile::tempdir().unwrap();
    let junk = dir.path().join("junk.parquet");
    std::fs::write(&junk, b"PAR1 not really").unwrap();
    fails(
        &["--x-m", "5", "--h-m", "100", "--db", junk.to_str().unwrap()],
        "not a Parquet file or truncated",
    );
    fails(
        &["--d-m", "5", "--l-m", "5000", "--db", db],
        "L_max for this balloon is",
    );
}

#[test]
fn a_batch_keeps_every_row_in_order_with_its_status() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("targets.csv");
    std::fs::write(
        &input,
        "id,drift_m,altitude_m,diameter_m,tether_length_m,max_stress_pa\n\
         good,4000,4000,,,\n\
         far,2000,1500,,,\n\
         text,abc,1500,,,\n\
         negative,-3,1500,,,\n\
         three,100,200,5,,\n\
         one,100,,,,\n\
         short,100\n\
         length,150,,,267,\n\
         diameter,,4000,8,,\n",
    )
    .unwrap();
    let out = dir.path().join("results.csv");
    aerostat()
        .arg("batch")
        .arg(&input)
        .arg("--db")
        .arg(db())
        .arg("-o")
        .arg(&out)
        .assert()
        // some rows are in error: the worst row's code, every row still written
        .code(2)
        .stdout(predicate::str::contains("9 rows"));
    let mut r = csv::Reader::from_path(&out).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(str::to_owned).collect();
    for col in [
        "id",
        "status",
        "diameter_m",
        "tether_length_m",
        "n_solutions",
        "distance_m",
        "error",
    ] {
        assert!(
            header.contains(&col.to_owned()),
            "{col} missing from {header:?}"
        );
    }
    let rows: Vec<csv::StringRecord> = r.records().map(|x| x.unwrap()).collect();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let got: Vec<(String, String)> = rows
        .iter()
        .map(|x| (x[col("id")].to_owned(), x[col("status")].to_owned()))
        .collect();
    let expect = [
        ("good", "exact"),
        ("far", "nearest"),
        ("text", "error"),
        ("negative", "error"),
        ("three", "error"),
        ("one", "error"),
        ("short", "error"),
        ("length", "exact"),
        ("diameter", "nearest"),
    ];
    assert_eq!(
        got,
        expect.map(|(a, b)| (a.to_owned(), b.to_owned())).to_vec()
    );
    let error = |k: usize| rows[k][col("error")].to_owned();
    assert!(
        error(2).contains("row 3: drift_m = \"abc\" is not a finite number"),
        "{}",
        error(2)
    );
    assert!(error(3).contains("drift_m = -3 is invalid"), "{}", error(3));
    assert!(error(4).contains("exactly two of"), "{}", error(4));
    assert!(
        error(6).contains("has 2 fields, the header 6"),
        "{}",
        error(6)
    );
    // Parquet and JSON outputs of the same batch
    let pq = dir.path().join("results.parquet");
    aerostat()
        .arg("batch")
        .arg(&input)
        .arg("--db")
        .arg(db())
        .arg("-o")
        .arg(&pq)
        .assert()
        .code(2);
    assert!(std::fs::metadata(&pq).unwrap().len() > 0);
    // the results drop into the user's dataframes: same rows, order, statuses and messages
    if common::python_dataframes() {
        let script = r#"
import sys, pandas, polars as pl
p = sys.argv[1]
df = pl.read_parquet(p)
assert df["id"].to_list() == ["good", "far", "text", "negative", "three", "one", "short", "length", "diameter"], df["id"].to_list()
assert df["status"].to_list() == ["exact", "nearest", "error", "error", "error", "error", "error", "exact", "nearest"]
bad = df.filter(pl.col("status") == "error")
assert bad["diameter_m"].null_count() == bad.height == 5
assert all("row " in e for e in bad["error"].to_list())
good = df.filter(pl.col("status") != "error")
assert good["distance_m"].null_count() == 0 and good["n_solutions"].min() >= 1
assert abs(good["drift_m"][0] - 4000.0) < 0.01 and abs(good["altitude_m"][0] - 4000.0) < 0.01
assert list(pandas.read_parquet(p)["status"]) == df["status"].to_list()
print("ok", df.height)
"#;
        assert_eq!(common::python(script, &pq).trim(), "ok 9");
    }
    let out = aerostat()
        .arg("batch")
        .arg(&input)
        .arg("--db")
        .arg(db())
        .arg("--json")
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v.as_array().unwrap().len(), 9);
}

#[test]
fn an_unknown_batch_column_is_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("t.csv");
    std::fs::write(&input, "id,drift,altitude_m\nx,1,2\n").unwrap();
    aerostat()
        .arg("batch")
        .arg(&input)
        .arg("--db")
        .arg(db())
        .assert()
        .code(2)
        .stderr(predicate::str::contains("unknown column \"drift\""));
}

#[test]
fn a_question_without_a_feasible_design_exits_1_with_the_reason() {
    let db = db().to_str().unwrap();
    // no grid cell is that light: the X/H search has nothing to start from
    aerostat()
        .args(["query", "--db", db, "--x-m", "2000", "--h-m", "1500"])
        .args(["--max-stress-pa", "1"])
        .assert()
        .code(1)
        .stdout(predicate::str::is_empty())
        .stderr(predicate::str::contains(
            "no feasible design: no design in the database meets the constraints",
        ));
    // D and L given, nothing to move: the design itself breaks the limit
    aerostat()
        .args(["query", "--db", db, "--d-m", "6", "--l-m", "1000"])
        .args(["--max-stress-pa", "1e6"])
        .assert()
        .code(1)
        .stderr(predicate::str::contains(
            "no feasible design: the given design (D = 6 m, L = 1000",
        ));
}

#[test]
fn the_swept_diameter_is_not_a_query_parameter() {
    let db = db().to_str().unwrap();
    // the flag means nothing where the database sweeps D: refused, pointing to --d-m
    aerostat()
        .args(["query", "--db", db, "--x-m", "1000", "--h-m", "800"])
        .args(["--diameter-m", "6"])
        .assert()
        .code(2)
        .stdout(predicate::str::is_empty())
        .stderr(predicate::str::contains(
            "--diameter-m = 6 does not apply to `aerostat query`: the database sweeps the diameter; give it to the question as --d-m 6",
        ));
    // a config file's own diameter is not a mismatch either, its other fields are
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("seven.toml");
    std::fs::write(&file, "[balloon]\ndiameter_m = 7.0\n").unwrap();
    let (code, v) = query_json(&[
        "--x-m",
        "478",
        "--h-m",
        "864",
        "--config",
        file.to_str().unwrap(),
    ]);
    assert_eq!((code, v["status"].as_str()), (0, Some("exact")), "{v}");
    std::fs::write(
        &file,
        "[balloon]\ndiameter_m = 7.0\npayload_mass_kg = 6.0\n",
    )
    .unwrap();
    aerostat()
        .args([
            "query", "--db", db, "--x-m", "1000", "--h-m", "800", "--config",
        ])
        .arg(&file)
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "balloon.payload_mass_kg = 5.0 (database) vs 6.0 (query)",
        ))
        .stderr(predicate::str::contains("diameter_m").not());
}

#[test]
fn the_library_batch_answers_each_row_as_a_single_query_would() {
    use aerostat::query::batch::{self, Targets};
    use aerostat::query::{Limits, Metric};
    let table = store::load_columns(db(), &Column::QUERY).unwrap();
    let config = Config::default();
    let engine = Engine::new(&table, &config).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("targets.csv");
    std::fs::write(
        &file,
        "id,drift_m,altitude_m,diameter_m,tether_length_m,max_stress_pa\n\
         a,478,864,,,\n\
         b,,900,6,,\n\
         c,2000,1500,,,1\n\
         d,oops,800,,,\n\
         e,,,6,1000,\n",
    )
    .unwrap();
    let targets = Targets::read(&file).unwrap();
    assert_eq!(targets.len(), 5);
    let rows = batch::run(&engine, &targets, Limits::default(), Metric::Euclidean);
    let ids: Vec<&str> = rows.iter().map(|r| r.id.as_str()).collect();
    assert_eq!(ids, ["a", "b", "c", "d", "e"]);
    let statuses: Vec<&str> = rows.iter().map(|r| r.status.name()).collect();
    assert_eq!(statuses, ["exact", "exact", "infeasible", "error", "exact"]);
    assert!(
        rows[2].error.starts_with("row 3: no feasible design"),
        "{}",
        rows[2].error
    );
    assert_eq!(
        rows[3].error,
        "row 4: drift_m = \"oops\" is not a finite number"
    );
    // each answered row is what one query gives
    let single = engine
        .answer(&Query {
            target: Target {
                drift_m: Some(478.0),
                altitude_m: Some(864.0),
                ..Default::default()
            },
            ..Default::default()
        })
        .unwrap();
    let s = single.solutions[0];
    assert_eq!(rows[0].diameter_m, Some(s.diameter_m));
    assert_eq!(rows[0].tether_length_m, Some(s.tether_length_m));
    assert_eq!(rows[0].n_solutions, single.solutions.len());
    // a header the batch does not know is refused before any work
    std::fs::write(&file, "id,drift\n1,2\n").unwrap();
    let e = Targets::read(&file).unwrap_err().to_string();
    assert!(e.contains("unknown column \"drift\""), "{e}");
}

/// A fixture CSV of the tests/fixtures folder as rows of named cells (comment lines skipped).
fn fixture(name: &str) -> Vec<std::collections::HashMap<String, String>> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name);
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    lines
        .map(|l| {
            let mut r = csv::ReaderBuilder::new()
                .has_headers(false)
                .from_reader(l.as_bytes());
            let rec = r.records().next().unwrap().unwrap();
            header
                .iter()
                .cloned()
                .zip(rec.iter().map(str::to_owned))
                .collect()
        })
        .collect()
}

/// The small database's rows as text: L and every value column, shortest round-trip digits
/// (an unsolved cell's values empty), and the status.
fn small_db_rows(table: &aerostat::DesignTable) -> String {
    let mut out = String::from("tether_length_m");
    for c in Column::VALUES {
        out += &format!(",{}", c.name());
    }
    out += ",ok\n";
    for k in 0..table.tether_length_m.len() {
        out += &format!("{:?}", table.tether_length_m[k]);
        for c in Column::VALUES {
            let v = table.column(c).unwrap()[k];
            out += &if v.is_nan() {
                ",".to_owned()
            } else {
                format!(",{v:?}")
            };
        }
        out += &format!(",{}\n", table.ok[k]);
    }
    out
}

/// The small test database is the one pinned in `small-db-pinned.csv`, every value to 1e-9
/// relative (the last digits a platform's libm may move), every status exactly: a change of
/// the forward model that moves a cell shows here. `AEROSTAT_BLESS=1 cargo test --test query
/// pinned` records it anew, naming the commit — for a change meant to move the numbers.
#[test]
fn the_small_database_is_its_pinned_build() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/small-db-pinned.csv");
    let table = store::load(db()).unwrap();
    let now = small_db_rows(&table);
    if std::env::var_os("AEROSTAT_BLESS").is_some() {
        let commit = std::process::Command::new("git")
            .args(["rev-parse", "--short", "HEAD"])
            .output()
            .ok()
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_owned())
            .unwrap_or_default();
        let note = format!(
            "# rows of the small test database (tests/common: D 3-9 m every 0.25 m x 21 \
             lengths) as built at commit {commit}; tests/query.rs holds today's build to them\n"
        );
        std::fs::write(&path, note + &now).unwrap();
    }
    let pinned = std::fs::read_to_string(&path).unwrap();
    let pinned: Vec<&str> = pinned.lines().filter(|l| !l.starts_with('#')).collect();
    let now: Vec<&str> = now.lines().collect();
    assert_eq!(now.len(), pinned.len(), "rows");
    assert_eq!(now[0], pinned[0], "columns");
    let mut worst = 0.0f64;
    for (k, (a, b)) in now.iter().zip(&pinned).enumerate().skip(1) {
        let (a, b): (Vec<&str>, Vec<&str>) = (a.split(',').collect(), b.split(',').collect());
        assert_eq!(a.len(), b.len(), "row {k}");
        assert_eq!(a.last(), b.last(), "row {k}: status");
        for (c, (x, y)) in a.iter().zip(&b).enumerate() {
            match (x.parse::<f64>(), y.parse::<f64>()) {
                (Ok(x), Ok(y)) => {
                    let rel = (x - y).abs() / x.abs().max(y.abs()).max(1e-300);
                    worst = worst.max(rel);
                    assert!(rel <= 1e-9, "row {k} column {c}: {x} vs {y} pinned");
                }
                _ => assert_eq!(x, y, "row {k} column {c}"),
            }
        }
    }
    println!("largest relative change from the pin: {worst:.2e}");
}

#[test]
fn the_small_database_s_batch_matches_the_one_before_the_performance_work() {
    // batch: the same statuses and solution counts; exact answers still exact and the same
    // design, nearest ones within 1 cm of the distance they had (the maxima curve's noise)
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.csv");
    let example = Path::new(env!("CARGO_MANIFEST_DIR")).join("queries/example.csv");
    aerostat()
        .arg("batch")
        .arg(&example)
        .arg("--db")
        .arg(db())
        .arg("-o")
        .arg(&out)
        .assert()
        .code(1);
    let now = {
        let mut r = csv::Reader::from_path(&out).unwrap();
        let header: Vec<String> = r.headers().unwrap().iter().map(str::to_owned).collect();
        r.records()
            .map(|rec| {
                let rec = rec.unwrap();
                header
                    .iter()
                    .cloned()
                    .zip(rec.iter().map(str::to_owned))
                    .collect::<std::collections::HashMap<_, _>>()
            })
            .collect::<Vec<_>>()
    };
    let then = fixture("example-small-before.csv");
    assert_eq!(now.len(), then.len());
    for (k, (a, b)) in now.iter().zip(&then).enumerate() {
        assert_eq!(
            (&a["id"], &a["status"], &a["n_solutions"]),
            (&b["id"], &b["status"], &b["n_solutions"]),
            "row {k}"
        );
        let num = |r: &std::collections::HashMap<String, String>, c: &str| {
            r[c].parse::<f64>().unwrap_or(f64::NAN)
        };
        let (da, db) = (num(a, "distance_m"), num(b, "distance_m"));
        if a["status"] == "exact" {
            assert!(da <= aerostat::query::EXACT_TOLERANCE_M, "row {k}: {da}");
            let rel = (num(a, "diameter_m") - num(b, "diameter_m")).abs() / num(b, "diameter_m");
            assert!(rel <= 1e-6, "row {k}: D moved by {rel} relative");
        } else if a["status"] == "nearest" {
            assert!(
                (da - db).abs() <= 0.01,
                "row {k}: {da} m now, {db} m before"
            );
        }
    }
}
