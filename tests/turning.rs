//! Winds that turn with height, through the real binary: where the balloon is in three
//! dimensions from `profile`, `ascent`, `build` and `query`, the planar special case, the
//! symmetry of a rotated wind, and the finite-element check's refusal.

use assert_cmd::Command;
use serde_json::Value;
use std::path::{Path, PathBuf};

const TURNING: &str = "tests/fixtures/wind-turning.csv";

fn aerostat() -> Command {
    Command::cargo_bin("aerostat").expect("the aerostat binary")
}

fn json(args: &[&str]) -> Value {
    let out = aerostat().args(args).output().expect("aerostat runs");
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

fn num(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is not a number in {v}"))
}

/// The fixture with every direction turned by `by_deg` (clockwise).
fn rotated(by_deg: f64, name: &str) -> PathBuf {
    let text = std::fs::read_to_string(TURNING).expect("the fixture");
    let mut out = String::new();
    for line in text.lines() {
        let cells: Vec<&str> = line.split(',').collect();
        match cells[..] {
            [h, s, d] if d.parse::<f64>().is_ok() => {
                let d: f64 = d.parse().expect("a direction");
                out.push_str(&format!("{h},{s},{}\n", (d + by_deg).rem_euclid(360.0)));
            }
            _ => out.push_str(&format!("{line}\n")),
        }
    }
    let path = scratch(name).join("rotated.csv");
    std::fs::write(&path, out).expect("a rotated profile");
    path
}

#[test]
fn a_profile_in_a_turning_wind_says_where_the_balloon_is() {
    let doc = json(&[
        "profile",
        "--length-m",
        "1000",
        "--wind-profile",
        TURNING,
        "--json",
    ]);
    let s = &doc["summary"];
    let (e, n, x) = (num(s, "east_m"), num(s, "north_m"), num(s, "drift_m"));
    assert!((e.hypot(n) - x).abs() < 1e-9 * x.max(1.0), "{e} {n} {x}");
    let bearing = e.atan2(n).to_degrees().rem_euclid(360.0);
    assert!((num(s, "bearing_deg") - bearing).abs() < 1e-9);
    // the light, swinging wind leaves the balloon far closer to its anchor than its speeds
    // alone would (the planar model with the same speeds)
    let speeds = scratch("turning-speeds").join("speeds.csv");
    let text = std::fs::read_to_string(TURNING).expect("the fixture");
    let planar: String = text
        .lines()
        .map(|l| match l.rsplit_once(',') {
            Some((front, _)) if !l.starts_with('#') => format!("{front}\n"),
            _ => format!("{l}\n"),
        })
        .collect();
    std::fs::write(&speeds, planar).expect("a speed-only profile");
    let flat = json(&[
        "profile",
        "--length-m",
        "1000",
        "--wind-profile",
        speeds.to_str().unwrap(),
        "--json",
    ]);
    let x_planar = num(&flat["summary"], "drift_m");
    assert!(x_planar > 2.0 * x, "planar {x_planar} m vs 3-D {x} m");
    // a speed-only profile blows from the west: the drift is all east
    assert_eq!(num(&flat["summary"], "east_m"), x_planar);
    assert_eq!(num(&flat["summary"], "north_m"), 0.0);
    // the nodes run from the balloon to the anchor, each placed east and north
    let nodes = doc["nodes"].as_array().expect("nodes");
    let (top, anchor) = (&nodes[0], &nodes[nodes.len() - 1]);
    assert!((num(top, "east_m") - e).abs() < 1e-9 && (num(top, "north_m") - n).abs() < 1e-9);
    assert!(num(anchor, "east_m").abs() < 1e-9 && num(anchor, "north_m").abs() < 1e-9);
    assert!(num(anchor, "altitude_m").abs() < 1e-6);
    // the tether leaves the vertical plane: its nodes do not all lie on the anchor–balloon line
    let off_line = nodes
        .iter()
        .map(|p| (num(p, "east_m") * n - num(p, "north_m") * e).abs() / x)
        .fold(0.0, f64::max);
    assert!(
        off_line > 5.0,
        "the tether stays within {off_line} m of the vertical plane"
    );
}

#[test]
fn a_wind_turned_by_an_angle_turns_the_balloon_by_it() {
    let base = json(&[
        "profile",
        "--length-m",
        "800",
        "--wind-profile",
        TURNING,
        "--json",
    ]);
    let turned_file = rotated(90.0, "turning-rotated");
    let turned = json(&[
        "profile",
        "--length-m",
        "800",
        "--wind-profile",
        turned_file.to_str().unwrap(),
        "--json",
    ]);
    let (a, b) = (&base["summary"], &turned["summary"]);
    for key in ["altitude_m", "drift_m", "tension_top_n", "tension_ground_n"] {
        let (p, q) = (num(a, key), num(b, key));
        assert!(
            (p - q).abs() <= 1e-6 * p.abs().max(1.0),
            "{key}: {p} vs {q}"
        );
    }
    // every wind vector turned 90° clockwise turns the balloon 90° clockwise about its
    // anchor: (e, n) → (n, −e), the bearing 90° more
    let (e, n) = (num(a, "east_m"), num(a, "north_m"));
    let x = num(a, "drift_m");
    assert!(
        (num(b, "east_m") - n).abs() < 1e-6 * x,
        "{} vs {n}",
        num(b, "east_m")
    );
    assert!(
        (num(b, "north_m") + e).abs() < 1e-6 * x,
        "{} vs {}",
        num(b, "north_m"),
        -e
    );
    let turn = (num(b, "bearing_deg") - num(a, "bearing_deg")).rem_euclid(360.0);
    assert!((turn - 90.0).abs() < 1e-4, "{turn}");
}

#[test]
fn the_power_law_blows_from_its_direction_and_a_veer_turns_it() {
    let south = json(&[
        "profile",
        "--length-m",
        "600",
        "--wind-direction-deg",
        "180",
        "--json",
    ]);
    let west = json(&["profile", "--length-m", "600", "--json"]);
    let (s, w) = (&south["summary"], &west["summary"]);
    assert_eq!(num(s, "drift_m"), num(w, "drift_m"));
    assert!((num(s, "north_m") - num(w, "drift_m")).abs() < 1e-9);
    assert!(num(s, "east_m").abs() < 1e-9);
    // veering 90°/km from the west: the wind aloft comes from the north-west, the balloon
    // drifts south of east; H_max changes too, and the ascent's ground track says so
    let veer = json(&["ascent", "--veer-deg-per-km", "90", "--json"]);
    let path = veer["path"].as_array().expect("a path");
    let last = &path[path.len() - 1];
    assert!(num(last, "north_m") < -10.0, "{last}");
    assert!(num(last, "east_m") > 0.0);
    // a veer with a profile that gives its own directions is refused, naming the field
    let out = aerostat()
        .args([
            "profile",
            "--length-m",
            "600",
            "--veer-deg-per-km",
            "10",
            "--wind-profile",
            TURNING,
        ])
        .output()
        .expect("aerostat runs");
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("wind.veer_deg_per_km = 10"), "{err}");
    let out = aerostat()
        .args([
            "profile",
            "--length-m",
            "600",
            "--wind-direction-deg",
            "400",
        ])
        .output()
        .expect("aerostat runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("wind.direction_deg = 400"));
}

#[test]
fn the_finite_element_check_refuses_a_turning_wind() {
    let out = aerostat()
        .args(["verify", "--length-m", "800", "--wind-profile", TURNING])
        .output()
        .expect("aerostat runs");
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("planar") && err.contains("wind.directions_deg"),
        "{err}"
    );
}

#[test]
fn a_database_of_a_turning_wind_places_every_design_and_queries_answer_on_it() {
    let dir = scratch("turning-db");
    let db = dir.join("turning.parquet");
    let grid = [
        "--d-min-m",
        "4",
        "--d-max-m",
        "7",
        "--d-step-m",
        "0.5",
        "--length-samples",
        "21",
    ];
    aerostat()
        .args([
            "build",
            "--wind-profile",
            TURNING,
            "-o",
            db.to_str().unwrap(),
        ])
        .args(grid)
        .assert()
        .success();
    let plain = dir.join("plain.parquet");
    aerostat()
        .args(["build", "-o", plain.to_str().unwrap()])
        .args(grid)
        .assert()
        .success();
    let turning_cols = parquet_columns(&db);
    assert!(
        turning_cols.iter().any(|c| c == "east_m") && turning_cols.iter().any(|c| c == "north_m")
    );
    let plain_cols = parquet_columns(&plain);
    assert!(!plain_cols.iter().any(|c| c == "east_m"), "{plain_cols:?}");
    // an exact answer's place is the forward model's at its D and L
    let answer = json(&[
        "query",
        "--x-m",
        "150",
        "--h-m",
        "700",
        "--db",
        db.to_str().unwrap(),
        "--wind-profile",
        TURNING,
        "--json",
    ]);
    assert_eq!(answer["status"], "exact", "{answer}");
    let s = &answer["solutions"][0];
    let (d, l) = (num(s, "diameter_m"), num(s, "tether_length_m"));
    let forward = json(&[
        "profile",
        "--diameter-m",
        &d.to_string(),
        "--length-m",
        &l.to_string(),
        "--wind-profile",
        TURNING,
        "--json",
    ]);
    let f = &forward["summary"];
    for key in ["east_m", "north_m", "drift_m", "altitude_m"] {
        assert!(
            (num(f, key) - num(s, key)).abs() < 1e-3,
            "{key}: {} vs {}",
            num(f, key),
            num(s, key)
        );
    }
    assert!(
        (num(s, "drift_m") - 150.0).abs() < 1e-3,
        "X is the horizontal distance"
    );
}

/// The column names in the file's own schema.
fn parquet_columns(path: &Path) -> Vec<String> {
    use parquet::file::reader::FileReader;
    let file = std::fs::File::open(path).expect("the database file");
    let reader = parquet::file::reader::SerializedFileReader::new(file).expect("a Parquet file");
    reader
        .metadata()
        .file_metadata()
        .schema_descr()
        .columns()
        .iter()
        .map(|c| c.name().to_owned())
        .collect()
}
