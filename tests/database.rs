//! The design database through the binary: `aerostat build` on tiny grids, read back.

mod common;
use assert_cmd::Command;
use predicates::prelude::*;
use std::path::Path;

use aerostat::ascent::{self, Lookup};
use aerostat::design::Column;
use aerostat::{store, Config, Method, Model};

/// Build D = 3.5 … 6 m in steps of 0.5 m (or `--d-step-m` from `extra`) × 6 lengths.
fn build(dir: &Path, name: &str, extra: &[&str]) -> std::path::PathBuf {
    let out = dir.join(name);
    let step = if extra.contains(&"--d-step-m") {
        vec![]
    } else {
        vec!["--d-step-m", "0.5"]
    };
    Command::cargo_bin("aerostat")
        .unwrap()
        .args([
            "build",
            "--d-min-m",
            "3.5",
            "--d-max-m",
            "6.0",
            "--length-samples",
            "6",
            "-o",
        ])
        .arg(&out)
        .args(step)
        .args(extra)
        .assert()
        .success()
        .stdout(predicate::str::contains("aerostat build: "));
    out
}

#[test]
fn a_tiny_build_reads_back_with_its_schema_metadata_and_rows() {
    let dir = tempfile::tempdir().unwrap();
    let path = build(dir.path(), "db.parquet", &[]);
    let t = store::load(&path).unwrap();
    assert_eq!(t.diameters, vec![3.5, 4.0, 4.5, 5.0, 5.5, 6.0]);
    assert_eq!(t.tether_length_m.len(), 36);
    assert!(t.ok.iter().all(|&ok| ok));
    assert_eq!(t.meta.parameters, Config::default());
    assert_eq!(t.meta.schema_version, store::SCHEMA_VERSION);
    assert_eq!(t.meta.method, "continuous");
    assert_eq!(t.meta.crate_version, env!("CARGO_PKG_VERSION"));
    assert!(t.meta.build_seconds >= 0.0);
    // sorted by diameter then length, u = 1 rows are the maxima
    for i in 0..6 {
        let row = &t.tether_length_m[i * 6..(i + 1) * 6];
        assert!(row.windows(2).all(|w| w[1] > w[0]));
    }
}

#[test]
fn every_row_equals_a_direct_forward_solve() {
    let dir = tempfile::tempdir().unwrap();
    let t = store::load(&build(dir.path(), "db.parquet", &[])).unwrap();
    for (i, &d) in t.diameters.iter().enumerate() {
        let mut c = Config::default();
        c.balloon.diameter_m = d;
        let m = Model::new(&c).unwrap();
        for j in 0..t.n_u() {
            let k = i * t.n_u() + j;
            let s = ascent::profile(
                &m,
                Method::Continuous,
                t.tether_length_m[k],
                Lookup::Root,
                0.0,
            )
            .unwrap();
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-7 * b.abs().max(1.0);
            assert!(
                close(t.column(Column::AltitudeM).unwrap()[k], s.altitude_m),
                "D {d} L {}: H",
                t.tether_length_m[k]
            );
            assert!(
                close(t.column(Column::DriftM).unwrap()[k], s.drift_m),
                "D {d} L {}: X",
                t.tether_length_m[k]
            );
            assert!(
                close(t.column(Column::TensionTopN).unwrap()[k], s.tension_top_n),
                "D {d}: T"
            );
            assert!(
                close(
                    t.column(Column::TensionGroundN).unwrap()[k],
                    s.tension_ground_n
                ),
                "D {d}: T ground"
            );
        }
    }
}

#[test]
fn one_and_two_threads_give_identical_rows() {
    let dir = tempfile::tempdir().unwrap();
    let a = store::load(&build(dir.path(), "a.parquet", &["--threads", "1"])).unwrap();
    let b = store::load(&build(dir.path(), "b.parquet", &["--threads", "2"])).unwrap();
    assert_eq!(a.tether_length_m, b.tether_length_m);
    assert_eq!(a.values, b.values);
}

#[test]
fn three_shards_in_a_directory_equal_the_full_build() {
    let dir = tempfile::tempdir().unwrap();
    let full = store::load(&build(dir.path(), "full.parquet", &["--d-step-m", "0.1"])).unwrap();
    let shards = dir.path().join("shards");
    std::fs::create_dir(&shards).unwrap();
    for i in 1..=3 {
        build(
            &shards,
            &format!("s{i}.parquet"),
            &["--d-step-m", "0.1", "--shard", &format!("{i}/3")],
        );
    }
    let joined = store::load(&shards).unwrap();
    assert_eq!(joined.diameters, full.diameters);
    assert_eq!(joined.tether_length_m, full.tether_length_m);
    assert_eq!(joined.values, full.values);
    // two shards only: a clear error naming the gap
    std::fs::remove_file(shards.join("s2.parquet")).unwrap();
    let e = store::load(&shards).unwrap_err().to_string();
    assert!(
        e.contains("diameters missing") && e.contains("a shard is missing"),
        "{e}"
    );
    // a shard twice (copied under another name): its diameters are named as duplicated
    std::fs::copy(shards.join("s1.parquet"), shards.join("s2.parquet")).unwrap();
    std::fs::copy(shards.join("s3.parquet"), shards.join("s3-copy.parquet")).unwrap();
    let e = store::load(&shards).unwrap_err().to_string();
    assert!(e.contains("appears twice (overlapping shards?)"), "{e}");
}

#[test]
fn shards_built_with_other_parameters_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let shards = dir.path().join("shards");
    std::fs::create_dir(&shards).unwrap();
    build(&shards, "s1.parquet", &["--shard", "1/2"]);
    build(
        &shards,
        "s2.parquet",
        &["--shard", "2/2", "--payload-mass-kg", "6"],
    );
    let e = store::load(&shards).unwrap_err().to_string();
    assert!(
        e.contains("shards disagree") && e.contains("balloon.payload_mass_kg"),
        "{e}"
    );
}

#[test]
fn bad_grids_and_shards_are_usage_errors() {
    let run = |args: &[&str], msg: &str| {
        Command::cargo_bin("aerostat")
            .unwrap()
            .args(args)
            .assert()
            .code(2)
            .stderr(predicate::str::contains(msg));
    };
    run(
        &["build", "--d-step-m", "0", "-o", "/tmp/never.parquet"],
        "d_step_m = 0 is invalid",
    );
    run(
        &[
            "build",
            "--d-min-m",
            "6",
            "--d-max-m",
            "5",
            "-o",
            "/tmp/never.parquet",
        ],
        "d_max_m = 5 is invalid",
    );
    run(
        &["build", "--shard", "4/3", "-o", "/tmp/never.parquet"],
        "I/N with integers 1 ≤ I ≤ N",
    );
    run(
        &["build", "--length-samples", "1", "-o", "/tmp/never.parquet"],
        "length_samples = 1 is invalid",
    );
    assert!(!Path::new("/tmp/never.parquet").exists());
}

/// The file is the interop point: pandas, pyarrow and polars read it, metadata included.
/// Runs when Python has them; `.ci/run` installs them and sets AEROSTAT_REQUIRE_PYTHON=1 so
/// that CI fails rather than skips.
#[test]
fn pandas_pyarrow_and_polars_read_the_database() {
    if !common::python_dataframes() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let path = build(dir.path(), "db.parquet", &[]);
    let script = r#"
import sys, json, pandas, pyarrow.parquet as pq, polars as pl
p = sys.argv[1]
df = pandas.read_parquet(p)
assert len(df) == 36, len(df)
assert list(df.columns)[:4] == ["diameter_m", "tether_length_m", "length_fraction", "altitude_m"], list(df.columns)
meta = pq.read_metadata(p).metadata
params = json.loads(meta[b"aerostat.parameters"])
assert params["balloon"]["payload_mass_kg"] == 5.0
top = pl.read_parquet(p).filter(pl.col("length_fraction") == 1.0).sort("diameter_m")
assert top.height == 6 and top["altitude_m"].is_sorted()
print("ok", len(df), top["altitude_m"][0])
"#;
    assert!(common::python(script, &path).starts_with("ok 36"));
}

#[test]
fn the_local_shard_script_runs_shards_in_parallel_and_queries_match_the_one_file_build() {
    // deploy/local/build-shards.sh: the same commands a Slurm array or a Kubernetes Indexed
    // Job runs, as N processes at once into one directory
    let dir = tempfile::tempdir().unwrap();
    let grid = [
        "--d-min-m",
        "4",
        "--d-max-m",
        "7",
        "--d-step-m",
        "0.1",
        "--length-samples",
        "11",
    ];
    let one = dir.path().join("one.parquet");
    Command::cargo_bin("aerostat")
        .unwrap()
        .arg("build")
        .args(grid)
        .arg("-o")
        .arg(&one)
        .assert()
        .success();
    let shards = dir.path().join("shards");
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("deploy/local/build-shards.sh");
    let status = std::process::Command::new("bash")
        .arg(&script)
        .arg("4")
        .arg(&shards)
        .args(grid)
        .env("AEROSTAT", env!("CARGO_BIN_EXE_aerostat"))
        .status()
        .unwrap();
    assert!(status.success());
    let files = std::fs::read_dir(&shards).unwrap().count();
    assert_eq!(files, 4, "one file per shard, no temporary file left");
    let (a, b) = (store::load(&one).unwrap(), store::load(&shards).unwrap());
    assert_eq!((a.tether_length_m, a.values), (b.tether_length_m, b.values));
    // a stray temporary file of a write in progress is not part of the database
    std::fs::write(
        shards.join(".shard-1-of-4.parquet.tmp-1.parquet"),
        b"partial",
    )
    .unwrap();
    for target in [
        ["--x-m", "900", "--h-m", "1000"],
        ["--l-m", "1500", "--x-m", "700"],
    ] {
        let answer = |db: &Path| {
            Command::cargo_bin("aerostat")
                .unwrap()
                .args(["query", "--json"])
                .args(target)
                .arg("--db")
                .arg(db)
                .output()
                .unwrap()
        };
        let (x, y) = (answer(&one), answer(&shards));
        assert_eq!(x.status.code(), y.status.code());
        assert!(!x.stdout.is_empty());
        assert_eq!(x.stdout, y.stdout, "{target:?}");
    }
}
