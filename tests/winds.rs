//! Designing for a range of winds: the envelope, the wind-axis database and robust design,
//! through the real binary and the library.

mod common;

use assert_cmd::Command;
use serde_json::Value;
use std::path::{Path, PathBuf};

use aerostat::config::Config;
use aerostat::limits::Limits;
use aerostat::robust::{self, search::Feasibility, Objective, Requirements};
use aerostat::{ascent, store, Method, Model};

fn aerostat() -> Command {
    Command::cargo_bin("aerostat").unwrap()
}

fn json(args: &[&str]) -> Value {
    let out = aerostat().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

const GRID: [&str; 8] = [
    "--d-min-m",
    "6",
    "--d-max-m",
    "9",
    "--d-step-m",
    "0.25",
    "--length-samples",
    "21",
];

/// A small wind-axis database at 2, 3.5 and 5 m/s.
fn wind_db(name: &str) -> PathBuf {
    let out = scratch(name).join("wind.parquet");
    aerostat()
        .arg("build")
        .args(GRID)
        .args(["--wind-m-per-s", "2:5", "--wind-samples", "3", "-o"])
        .arg(&out)
        .assert()
        .success();
    out
}

#[test]
fn the_envelope_at_the_default_wind_is_the_single_wind_profile() {
    let e = json(&[
        "envelope",
        "--l-m",
        "1000",
        "--wind-m-per-s",
        "1,3,6",
        "--json",
    ]);
    let p = json(&["profile", "--length-m", "1000", "--json"]);
    let row = &e["rows"][1];
    assert_eq!(row["wind_speed_m_per_s"], 3.0);
    assert_eq!(row["status"], "free");
    for key in ["altitude_m", "drift_m", "tension_top_n", "stress_max_pa"] {
        assert_eq!(row[key], p["summary"][key], "{key}");
    }
    assert_eq!(e["worst"]["min_altitude_m"]["wind_speed_m_per_s"], 6.0);
    assert_eq!(e["design"]["diameter_m"], 5.0);
}

#[test]
fn a_tether_longer_than_a_winds_reach_grounds_there_and_is_flagged() {
    // Table 1's balloon reaches 1657.8 m of tether at 3 m/s; 1700 m grounds at 3 m/s
    let e = json(&["envelope", "--l-m", "1700", "--wind-m-per-s", "3", "--json"]);
    let row = &e["rows"][0];
    assert_eq!(row["status"], "grounded");
    assert_eq!(row["altitude_m"], row["max_altitude_m"]);
    assert_eq!(e["worst"]["grounded_at_m_per_s"][0], 3.0);
    let text = aerostat()
        .args(["envelope", "--l-m", "1700", "--wind-m-per-s", "3"])
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&text.stdout).contains("GROUNDED"));
}

#[test]
fn wind_axis_rows_are_the_model_at_each_speed_and_the_same_lengths_at_every_speed() {
    let path = wind_db("axis-rows");
    let t = store::load_axis(&path).unwrap();
    assert_eq!(t.meta.wind_axis_m_per_s, Some(vec![2.0, 3.5, 5.0]));
    let n_u = t.fractions.len();
    let at = |c| store::AxisTable::column_index(c).unwrap();
    for (w, &v) in [2.0, 3.5, 5.0].iter().enumerate() {
        for i in [0, 6, 12] {
            let d = t.diameters[i];
            let m = Model::new(
                &Config::default()
                    .with_diameter_m(d)
                    .at_wind_speed(v)
                    .unwrap(),
            )
            .unwrap();
            let reach = ascent::reach(&m, Method::Continuous, None).unwrap();
            let balloon = ascent::InWind {
                wind_speed_m_per_s: v,
                model: m.clone(),
                reach: reach.clone(),
            };
            for j in [5, 13, 20] {
                let k = i * n_u + j;
                let l = t.tether_length_m[k];
                let row = t.values[w][k].as_ref().unwrap();
                let expect = balloon.at(l, 0.0).unwrap().1;
                // every value column, and the row's reach in that wind
                let design = m.design(&expect);
                for c in aerostat::Column::VALUES {
                    let (got, want) = (row[at(c)], design.value(c).unwrap());
                    let tol = 1e-6 * want.abs().max(1.0);
                    assert!(
                        (got - want).abs() <= tol,
                        "D {d} L {l} v {v} {c:?}: {got} vs {want}"
                    );
                }
                for (c, want) in [
                    (aerostat::Column::MaxLengthM, reach.top.max_length_m),
                    (aerostat::Column::MaxAltitudeM, reach.top.max_altitude_m),
                    (aerostat::Column::MaxDriftM, reach.top.drift_at_max_length_m),
                ] {
                    let got = row[at(c)];
                    assert!(
                        (got - want).abs() <= 1e-6 * want,
                        "D {d} v {v} {c:?}: {got} vs {want}"
                    );
                }
                assert_eq!(t.grounded[w][k], l > reach.top.max_length_m);
            }
        }
    }
}

#[test]
fn a_query_in_one_wind_of_the_axis_answers_as_a_database_built_in_that_wind() {
    let axis = wind_db("axis-query");
    let single = scratch("axis-query").join("single.parquet");
    aerostat()
        .arg("build")
        .args(GRID)
        .args(["--wind-speed-m-per-s", "3.5", "-o"])
        .arg(&single)
        .assert()
        .success();
    let ask = |db: &Path| {
        let out = aerostat()
            .args(["query", "--x-m", "3000", "--h-m", "3500", "--json"])
            .args(["--wind-speed-m-per-s", "3.5", "--db"])
            .arg(db)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        let s = &v["solutions"][0];
        (
            v["status"].as_str().unwrap().to_owned(),
            s["diameter_m"].as_f64().unwrap(),
            s["tether_length_m"].as_f64().unwrap(),
        )
    };
    let (a, b) = (ask(&axis), ask(&single));
    assert_eq!(a.0, b.0);
    assert!(
        (a.1 - b.1).abs() < 1e-4 && (a.2 - b.2).abs() < 0.05,
        "{a:?} vs {b:?}"
    );
    // a speed that is not on the axis, and none at all: errors listing the speeds
    for extra in [&["--wind-speed-m-per-s", "3"][..], &[][..]] {
        let out = aerostat()
            .args(["query", "--x-m", "3000", "--h-m", "3500"])
            .args(extra)
            .arg("--db")
            .arg(&axis)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&out.stderr).contains("2, 3.5, 5"));
    }
}

#[test]
fn python_polars_groups_the_wind_axis_by_design() {
    if !common::python_dataframes() {
        return;
    }
    let path = wind_db("axis-polars");
    let script = "import sys, polars as pl
df = pl.read_parquet(sys.argv[1])
g = df.group_by(['diameter_m', 'tether_length_m']).agg(
    pl.len().alias('n'), pl.col('altitude_m').min().alias('worst_altitude_m'),
    (pl.col('status') == 'grounded').any().alias('grounds'))
print(len(g), g['n'].min(), g['n'].max(), int(g['grounds'].sum()), df['wind_speed_m_per_s'].n_unique())";
    let out = common::python(script, &path);
    let f: Vec<&str> = out.split_whitespace().collect();
    assert_eq!(f[0], (13 * 21).to_string(), "{out}");
    assert_eq!((f[1], f[2], f[4]), ("3", "3", "3"), "{out}");
    assert!(
        f[3].parse::<usize>().unwrap() > 0,
        "some designs ground in some wind: {out}"
    );
}

/// Seeds for the robust tests: D 5–10 m every 0.1 m × 31 lengths at 7 speeds over 2:5.
fn seed_db(name: &str) -> PathBuf {
    let path = scratch(name).join("seeds.parquet");
    aerostat()
        .arg("build")
        .args(["--d-min-m", "5", "--d-max-m", "10", "--d-step-m", "0.1"])
        .args([
            "--length-samples",
            "31",
            "--wind-m-per-s",
            "2:5",
            "--wind-samples",
            "7",
            "-o",
        ])
        .arg(&path)
        .assert()
        .success();
    path
}

fn requirements() -> Requirements {
    Requirements {
        wind_min_m_per_s: 2.0,
        wind_max_m_per_s: 5.0,
        min_altitude_m: Some(2000.0),
        max_altitude_m: None,
        min_drift_m: None,
        max_drift_m: Some(3000.0),
        limits: Limits {
            max_stress_pa: Some(120e6),
            ..Limits::default()
        },
        place: Default::default(),
        allow_grounded: false,
        objective: Objective::Diameter,
    }
}

#[test]
fn a_robust_design_holds_at_41_winds_and_a_smaller_balloon_fails() {
    let path = seed_db("robust");
    let config = Config::default();
    let seeds = robust::Seeds::from_axis(&store::load_axis(&path).unwrap());
    let req = requirements();
    let a = robust::design(&config, &req, &seeds).unwrap();
    assert_eq!(a.status, Feasibility::Feasible);
    let (d, l) = (a.diameter_m, a.tether_length_m);
    let active = req.active();
    // off the search's own 41 speeds: 400 speeds, none of them one of its
    let worst_at = |d: f64, l: f64| {
        (0..400)
            .map(|k| {
                let v = 2.0 + 3.0 * (k as f64 + 0.5) / 400.0;
                let q = robust::quantities_at(&config, d, l, v).unwrap();
                req.min_margin(&active, &q)
            })
            .fold(f64::INFINITY, f64::min)
    };
    assert!(worst_at(d, l) >= -1e-6, "{}", worst_at(d, l));
    let binding = a.binding();
    assert!(!binding.is_empty());
    assert!(binding
        .iter()
        .all(|b| (2.0..=5.0).contains(&b.wind_speed_m_per_s)));
    // a balloon 1 mm smaller meets the requirements with no tether length: scanned from
    // zero to past its longest reach over the winds (beyond a wind's reach the tether grounds,
    // which the requirements refuse), 2001 lengths
    let small_d = d - 1e-3;
    let smaller = robust::BalloonInWinds::new(&config, small_d, &a.winds_m_per_s);
    let reach_m = a
        .winds_m_per_s
        .iter()
        .map(|&v| {
            let m = Model::new(&config.with_diameter_m(small_d).at_wind_speed(v).unwrap()).unwrap();
            ascent::reach(&m, Method::Continuous, None)
                .unwrap()
                .top
                .max_length_m
        })
        .fold(0.0, f64::max);
    let best = (0..=2000)
        .map(|k| smaller.margin(&req, &active, 1.05 * reach_m * k as f64 / 2000.0))
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(best < 0.0, "{best}");
    // impossible: 6 km up at 5 m/s under 60 MPa
    let hard = Requirements {
        min_altitude_m: Some(6000.0),
        limits: Limits {
            max_stress_pa: Some(60e6),
            ..req.limits
        },
        ..req
    };
    let b = robust::design(&config, &hard, &seeds).unwrap();
    assert_eq!(b.status, Feasibility::Infeasible);
    assert!(b.requirements.iter().any(|r| r.margin < 0.0));
}

/// The smallest margin of `req` at (d, l) over 400 winds of the range, on the model, none of
/// them one of the 41 the search checks its answer at (those would re-check its own grid),
/// with both ends.
fn worst_off_the_search_grid(config: &Config, req: &Requirements, d: f64, l: f64) -> f64 {
    let active = req.active();
    let (a, b) = (req.wind_min_m_per_s, req.wind_max_m_per_s);
    (0..400)
        .map(|k| a + (b - a) * (k as f64 + 0.5) / 400.0)
        .chain([a, b])
        .map(|v| {
            robust::quantities_at(config, d, l, v)
                .map_or(f64::NEG_INFINITY, |q| req.min_margin(&active, &q))
        })
        .fold(f64::INFINITY, f64::min)
}

/// Every kind of requirement, each made to bind, the length objective and grounding allowed:
/// a feasible answer holds at 41 winds and what binds is the requirement made to bind; an
/// infeasible one misses somewhere between them too.
#[test]
fn every_kind_of_requirement_and_both_objectives_hold_at_41_winds() {
    let path = seed_db("robust-kinds");
    let config = Config::default();
    let seeds = robust::Seeds::from_axis(&store::load_axis(&path).unwrap());
    let base = Requirements {
        min_altitude_m: Some(1500.0),
        max_drift_m: None,
        limits: Limits {
            max_stress_pa: None,
            ..requirements().limits
        },
        ..requirements()
    };
    let solve = |req: &Requirements| robust::design(&config, req, &seeds).unwrap();
    let binds = |a: &robust::RobustDesign, name: &str| {
        a.binding().iter().any(|b| b.requirement.name() == name)
    };
    for (req, name) in [
        (
            Requirements {
                max_altitude_m: Some(2700.0),
                ..base.clone()
            },
            "max_altitude_m",
        ),
        (
            Requirements {
                min_drift_m: Some(1800.0),
                ..base.clone()
            },
            "min_drift_m",
        ),
        // feasible on the model only between the seeds' lengths (no seed cell meets it):
        // once answered "no design" with a design that met every requirement
        (
            Requirements {
                limits: Limits {
                    min_safety_factor: Some(21.0),
                    ..base.limits
                },
                ..base.clone()
            },
            "min_altitude_m",
        ),
    ] {
        let a = solve(&req);
        assert_eq!(a.status, Feasibility::Feasible, "{name}");
        let worst = worst_off_the_search_grid(&config, &req, a.diameter_m, a.tether_length_m);
        assert!(worst >= -1e-6, "{name}: worst margin {worst}");
        assert!(binds(&a, name), "{name} does not bind: {:?}", a.binding());
    }
    // just out of reach: the least-violating design misses at the 41 winds too
    let hard = Requirements {
        limits: Limits {
            min_safety_factor: Some(21.2),
            ..base.limits
        },
        ..base.clone()
    };
    let a = solve(&hard);
    assert_eq!(a.status, Feasibility::Infeasible);
    assert!(worst_off_the_search_grid(&config, &hard, a.diameter_m, a.tether_length_m) < 0.0);

    // the shortest tether: no shorter one flies any balloon of the seeds' range
    let req = requirements();
    let by_diameter = solve(&req);
    let by_length = solve(&Requirements {
        objective: Objective::Length,
        ..req.clone()
    });
    assert_eq!(by_length.status, Feasibility::Feasible);
    let (d, l) = (by_length.diameter_m, by_length.tether_length_m);
    assert!(worst_off_the_search_grid(&config, &req, d, l) >= -1e-6);
    assert!(l <= by_diameter.tether_length_m && d >= by_diameter.diameter_m);
    let active = req.active();
    let shorter = l * (1.0 - 1e-3);
    let best = (0..=50)
        .map(|k| 5.0 + 5.0 * k as f64 / 50.0)
        .map(|d| {
            robust::BalloonInWinds::new(&config, d, &by_length.winds_m_per_s)
                .margin(&req, &active, shorter)
        })
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(best < 0.0, "L {shorter} m flies: margin {best}");

    // grounding allowed drops one requirement: never a larger balloon, the rest still held
    let free = solve(&base);
    let grounded_req = Requirements {
        allow_grounded: true,
        ..base.clone()
    };
    let grounded = solve(&grounded_req);
    assert_eq!(grounded.status, Feasibility::Feasible);
    assert!(grounded.diameter_m <= free.diameter_m + 1e-5);
    assert!(grounded
        .requirements
        .iter()
        .all(|b| b.requirement.name() != "free"));
    let worst = worst_off_the_search_grid(
        &config,
        &grounded_req,
        grounded.diameter_m,
        grounded.tether_length_m,
    );
    assert!(worst >= -1e-6, "{worst}");
}

/// The boundaries `plot design` draws lie on the model: at a sample of each requirement's
/// boundary points the requirement's margin at its worst seed wind, evaluated afresh, is zero
/// to 1e-4 (1e-4 of the limit: 0.2 m of a 2000 m altitude).
#[test]
fn the_design_boundaries_lie_on_the_model() {
    let path = seed_db("robust-boundaries");
    let config = Config::default();
    let seeds = robust::Seeds::from_axis(&store::load_axis(&path).unwrap());
    let req = requirements();
    let boundaries = robust::boundaries(&config, &req, &seeds);
    assert_eq!(boundaries.len(), req.active().len());
    for b in &boundaries {
        let n = b.points.len();
        assert!(n >= 5, "{}: {n} points", b.requirement.name());
        let mut worst = 0.0f64;
        for k in 0..12.min(n) {
            let (d, l) = b.points[k * (n - 1) / (12.min(n) - 1)];
            let m = seeds
                .winds_m_per_s
                .iter()
                .map(|&v| {
                    robust::quantities_at(&config, d, l, v).map_or(f64::NEG_INFINITY, |q| {
                        Requirements::margin(b.requirement, b.limit, &q)
                    })
                })
                .fold(f64::INFINITY, f64::min);
            worst = worst.max(m.abs());
        }
        assert!(
            worst <= 1e-4,
            "{}: margin {worst} at a boundary point",
            b.requirement.name()
        );
    }
}

#[test]
fn design_from_the_command_line_answers_and_reports_what_binds() {
    let dir = scratch("design-cli");
    let db = seed_db("design-cli");
    let out = aerostat()
        .args([
            "design",
            "--wind-m-per-s",
            "2:5",
            "--min-altitude-m",
            "2000",
        ])
        .args(["--max-drift-m", "3000", "--json", "--db"])
        .arg(&db)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["status"], "feasible");
    // the library's answer on the same seeds and requirements
    let library = robust::design(
        &Config::default(),
        &Requirements {
            limits: Limits {
                max_stress_pa: None,
                ..requirements().limits
            },
            ..requirements()
        },
        &robust::Seeds::from_axis(&store::load_axis(&db).unwrap()),
    )
    .unwrap();
    for (key, want) in [
        ("diameter_m", library.diameter_m),
        ("tether_length_m", library.tether_length_m),
    ] {
        let got = v["design"][key].as_f64().unwrap();
        assert!(
            (got - want).abs() <= 1e-12 * want,
            "{key}: CLI {got}, library {want}"
        );
    }
    assert_eq!(v["envelope"].as_array().unwrap().len(), 21);
    assert!(v["binding"]
        .as_array()
        .unwrap()
        .iter()
        .any(|b| b["requirement"] == "min_altitude_m"));
    let impossible = aerostat()
        .args([
            "design",
            "--wind-m-per-s",
            "2:5",
            "--min-altitude-m",
            "6000",
        ])
        .args(["--max-stress-pa", "60e6", "--db"])
        .arg(&db)
        .output()
        .unwrap();
    assert_eq!(impossible.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&impossible.stdout).contains("MISSED"));
    // a batch: one good row, one reversed range, one bad number, in place
    let csv = dir.join("req.csv");
    std::fs::write(
        &csv,
        "id,wind_min_m_per_s,wind_max_m_per_s,min_altitude_m,max_drift_m\n\
         a,2,5,2000,3000\nb,5,2,2000,\nc,2,5,lots,\n",
    )
    .unwrap();
    let res = dir.join("out.csv");
    // the seeds of 2:5 from the command line's default cache would be built in data/; point
    // the batch at a folder of its own
    let batch = aerostat()
        .current_dir(&dir)
        .args(["design-batch"])
        .arg(&csv)
        .arg("-o")
        .arg(&res)
        .output()
        .unwrap();
    assert_eq!(
        batch.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&batch.stderr)
    );
    let text = std::fs::read_to_string(&res).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 4, "{text}");
    assert!(lines[1].starts_with("a,2.0,5.0,feasible"), "{text}");
    assert!(
        lines[2].contains("error") && lines[2].contains("wind_max_m_per_s"),
        "{text}"
    );
    assert!(
        lines[3].contains("min_altitude_m") && lines[3].contains("lots"),
        "{text}"
    );
}

#[test]
fn bad_wind_ranges_and_requirement_files_are_clear_errors() {
    let dir = scratch("design-bad");
    for (args, says) in [
        (
            &["envelope", "--l-m", "1000", "--wind-m-per-s", "5:2"][..],
            "B > A",
        ),
        (
            &["envelope", "--l-m", "1000", "--wind-m-per-s", ""][..],
            "wind-m-per-s",
        ),
        (
            &["envelope", "--l-m", "1000", "--wind-m-per-s", "1,nan"][..],
            "wind-m-per-s",
        ),
        (
            &["envelope", "--l-m", "1000", "--wind-m-per-s", "-1,2"][..],
            "--wind-m-per-s = -1 is invalid: must be finite and within [0, 100]",
        ),
        (
            &["design", "--wind-m-per-s", "4", "--min-altitude-m", "100"][..],
            "A:B",
        ),
        (
            &["design", "--wind-m-per-s", "5:2", "--min-altitude-m", "100"][..],
            "B > A",
        ),
        (
            &["build", "--wind-m-per-s", "3:1", "-o", "x.parquet"][..],
            "B > A",
        ),
    ] {
        let out = aerostat().current_dir(&dir).args(args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(says), "{args:?}: {err}");
    }
    let csv = dir.join("unknown.csv");
    std::fs::write(
        &csv,
        "wind_min_m_per_s,wind_max_m_per_s,max_height\n1,2,3\n",
    )
    .unwrap();
    let out = aerostat()
        .current_dir(&dir)
        .arg("design-batch")
        .arg(&csv)
        .args(["-o", "r.csv"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown column \"max_height\""));
}

#[test]
fn wind_axis_shards_split_winds_and_diameters_and_read_back_as_one() {
    let dir = scratch("axis-shards");
    let one = wind_db("axis-shards-one");
    let shards = dir.join("shards");
    std::fs::create_dir_all(&shards).unwrap();
    for i in 1..=3 {
        aerostat()
            .arg("build")
            .args(GRID)
            .args(["--wind-m-per-s", "2:5", "--wind-samples", "3"])
            .args(["--shard", &format!("{i}/3"), "-o"])
            .arg(shards.join(format!("shard-{i}-of-3.parquet")))
            .assert()
            .success();
    }
    let (a, b) = (
        store::load_axis(&one).unwrap(),
        store::load_axis(&shards).unwrap(),
    );
    assert_eq!(a.tether_length_m, b.tether_length_m);
    assert_eq!(a.values, b.values);
    assert_eq!(a.grounded, b.grounded);
    // one shard alone is an incomplete database
    let err = store::load_axis(&shards.join("shard-2-of-3.parquet")).unwrap_err();
    assert!(err.to_string().contains("a shard is missing"), "{err}");
}
