//! Shared by the integration tests: a small design database built once per test binary.

use assert_cmd::Command;
use std::path::{Path, PathBuf};

/// D = 3 … 9 m every 0.25 m × 21 lengths, built into Cargo's scratch folder for integration
/// tests under `name` (rebuilt on every run, never left in /tmp).
pub fn build_small_db(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("small.parquet");
    Command::cargo_bin("aerostat")
        .unwrap()
        .args([
            "build",
            "--d-min-m",
            "3",
            "--d-max-m",
            "9",
            "--d-step-m",
            "0.25",
            "--length-samples",
            "21",
            "-o",
        ])
        .arg(&out)
        .assert()
        .success();
    out
}
