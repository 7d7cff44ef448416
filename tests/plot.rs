//! `aerostat plot …` through the binary: valid SVG and PNG files, clear errors.

mod common;
use assert_cmd::Command;
use predicates::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

fn db() -> &'static Path {
    static DB: OnceLock<PathBuf> = OnceLock::new();
    DB.get_or_init(|| common::build_small_db("plot-tests"))
}

fn plot(kind: &str, out: &Path, extra: &[&str]) {
    let mut cmd = Command::cargo_bin("aerostat").unwrap();
    cmd.args(["plot", kind, "-o"]).arg(out).args(extra);
    if kind == "map" || kind == "query" {
        cmd.arg("--db").arg(db());
    }
    cmd.assert()
        .success()
        .stdout(predicate::str::contains(format!("aerostat plot {kind}")));
}

fn check_svg(path: &Path) {
    let text = std::fs::read_to_string(path).unwrap();
    let doc =
        roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    assert!(
        doc.descendants().filter(|n| n.has_tag_name("text")).count() > 5,
        "axis labels present"
    );
}

fn check_png(path: &Path, size: (u32, u32)) {
    let img = image::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!((img.width(), img.height()), size);
    // not blank: several distinct colours
    let rgb = img.to_rgb8();
    let mut colours: Vec<[u8; 3]> = rgb.pixels().step_by(97).map(|p| p.0).collect();
    colours.sort();
    colours.dedup();
    assert!(colours.len() > 20, "{} colours", colours.len());
}

#[test]
fn every_figure_is_a_valid_svg_and_png() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &[&str], (u32, u32)); 4] = [
        ("ascent", &[], (1650, 560)),
        ("map", &[], (1600, 620)),
        ("query", &["--x-m", "2000", "--h-m", "1500"], (900, 700)),
        (
            "verify",
            &["--length-m", "600", "--elements", "10"],
            (900, 760),
        ),
    ];
    for (kind, extra, size) in cases {
        let svg = dir.path().join(format!("{kind}.svg"));
        let png = dir.path().join(format!("{kind}.png"));
        // a nearest-only query answer still draws (exit 1)
        let expect_ok = kind != "query";
        for out in [&svg, &png] {
            if expect_ok {
                plot(kind, out, extra);
            } else {
                let mut cmd = Command::cargo_bin("aerostat").unwrap();
                cmd.args(["plot", kind, "-o"])
                    .arg(out)
                    .args(extra)
                    .arg("--db")
                    .arg(db());
                cmd.assert().code(1);
            }
        }
        check_svg(&svg);
        check_png(&png, size);
    }
    // only the figures, no temporary files
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 8);
}

#[test]
fn a_bad_output_path_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    Command::cargo_bin("aerostat")
        .unwrap()
        .args(["plot", "ascent", "-o"])
        .arg(dir.path().join("missing").join("a.svg"))
        .assert()
        .code(2)
        .stderr(predicate::str::contains("no such directory"));
    Command::cargo_bin("aerostat")
        .unwrap()
        .args(["plot", "ascent", "-o"])
        .arg(dir.path().join("a.jpg"))
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "unknown image type \"jpg\" (use .svg or .png)",
        ));
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn the_wind_figures_are_valid_svg_and_png() {
    let dir = tempfile::tempdir().unwrap();
    let seeds = dir.path().join("seeds.parquet");
    Command::cargo_bin("aerostat")
        .unwrap()
        .args([
            "build",
            "--d-min-m",
            "6",
            "--d-max-m",
            "9",
            "--d-step-m",
            "0.25",
        ])
        .args([
            "--length-samples",
            "21",
            "--wind-m-per-s",
            "2:4",
            "--wind-samples",
            "3",
            "-o",
        ])
        .arg(&seeds)
        .assert()
        .success();
    let seeds = seeds.to_string_lossy().into_owned();
    let envelope: &[&str] = &[
        "--d-m",
        "8",
        "--l-m",
        "5000",
        "--wind-m-per-s",
        "1:6",
        "--samples",
        "11",
    ];
    let design: &[&str] = &[
        "--wind-m-per-s",
        "2:4",
        "--min-altitude-m",
        "2500",
        "--db",
        &seeds,
    ];
    for (kind, extra, size) in [
        ("envelope", envelope, (1200, 900)),
        ("design", design, (1000, 760)),
    ] {
        let svg = dir.path().join(format!("{kind}.svg"));
        plot(kind, &svg, extra);
        check_svg(&svg);
        let png = dir.path().join(format!("{kind}.png"));
        plot(kind, &png, extra);
        check_png(&png, size);
    }
    let text = std::fs::read_to_string(dir.path().join("design.svg")).unwrap();
    assert!(text.contains("min_altitude_m boundary") && text.contains("the answer"));
}
