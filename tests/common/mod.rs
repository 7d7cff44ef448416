//! Shared by the integration tests: a small design database built once per test binary, and
//! Python with the user's dataframe libraries for the interop checks. (Each test binary uses a
//! part of this module.)
#![allow(dead_code)]

pub mod parquet;
pub mod server;

use assert_cmd::Command;
use std::path::{Path, PathBuf};

/// The grid flags of the small database: D = 3 … 9 m every 0.25 m × 21 lengths.
pub const SMALL_GRID: [&str; 8] = [
    "--d-min-m",
    "3",
    "--d-max-m",
    "9",
    "--d-step-m",
    "0.25",
    "--length-samples",
    "21",
];

/// The [`SMALL_GRID`] database, built into Cargo's scratch folder for integration tests under
/// `name` (rebuilt on every run, never left in /tmp).
pub fn build_small_db(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("small.parquet");
    Command::cargo_bin("aerostat")
        .unwrap()
        .arg("build")
        .args(SMALL_GRID)
        .arg("-o")
        .arg(&out)
        .assert()
        .success();
    out
}

/// Whether python3 with pandas, pyarrow and polars is here. Without them the interop tests
/// skip, unless AEROSTAT_REQUIRE_PYTHON is set (`.ci/run` sets it, so that CI fails instead).
pub fn python_dataframes() -> bool {
    let probe = std::process::Command::new("python3")
        .args(["-c", "import pandas, pyarrow, polars"])
        .stderr(std::process::Stdio::null())
        .status();
    if probe.is_ok_and(|s| s.success()) {
        return true;
    }
    assert!(
        std::env::var_os("AEROSTAT_REQUIRE_PYTHON").is_none(),
        "python3 with pandas, pyarrow and polars is required"
    );
    eprintln!("skipped: python3 lacks pandas/pyarrow/polars");
    false
}

/// Run a Python `script` on `path` (its `sys.argv[1]`); its standard output, or a panic with
/// its standard error.
pub fn python(script: &str, path: &Path) -> String {
    let out = std::process::Command::new("python3")
        .args(["-c", script])
        .arg(path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}
