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
    // and H_max: 1070.6 m against the unturned wind's 1052.1 m (measured at this commit)
    let plain = json(&["ascent", "--json"]);
    let (hv, hp) = (
        num(&veer["summary"], "max_altitude_m"),
        num(&plain["summary"], "max_altitude_m"),
    );
    assert!(hv > hp + 10.0, "veered {hv} m, unturned {hp} m");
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

/// A small wind-axis seed database (2–5 m/s, 3 speeds) for `design`, in `wind`'s design flags.
fn seed_db(name: &str, wind: &[&str]) -> PathBuf {
    let db = scratch(name).join("seeds.parquet");
    aerostat()
        .args([
            "build",
            "--d-min-m",
            "4",
            "--d-max-m",
            "9",
            "--d-step-m",
            "0.25",
        ])
        .args([
            "--length-samples",
            "21",
            "--wind-m-per-s",
            "2:5",
            "--wind-samples",
            "3",
            "-o",
        ])
        .arg(&db)
        .args(wind)
        .assert()
        .success();
    db
}

fn design(db: &Path, args: &[&str]) -> Value {
    let mut all = vec![
        "design",
        "--wind-m-per-s",
        "2:5",
        "--json",
        "--db",
        db.to_str().unwrap(),
    ];
    all.extend_from_slice(args);
    json(&all)
}

/// A cleared box is a requirement like the others: from the west the east bound is the drift
/// bound; from the north the south bound is; the answer is the same design.
#[test]
fn a_cleared_box_binds_the_robust_design_as_the_drift_does_in_a_wind_of_one_direction() {
    let west = seed_db("box-west", &[]);
    let by_drift = design(&west, &["--min-altitude-m", "500", "--max-drift-m", "900"]);
    let by_east = design(&west, &["--min-altitude-m", "500", "--max-east-m", "900"]);
    let north = seed_db("box-north", &["--wind-direction-deg", "0"]);
    let by_south = design(
        &north,
        &[
            "--min-altitude-m",
            "500",
            "--min-north-m",
            "-900",
            "--wind-direction-deg",
            "0",
        ],
    );
    let d = |v: &Value, k: &str| num(&v["design"], k);
    for other in [&by_east, &by_south] {
        assert_eq!(other["status"], "feasible", "{other}");
        for k in ["diameter_m", "tether_length_m"] {
            let (a, b) = (d(&by_drift, k), d(other, k));
            assert!((a - b).abs() <= 1e-6 * a, "{k}: {a} vs {b}");
        }
    }
    let binds = |v: &Value| -> Vec<String> {
        v["binding"]
            .as_array()
            .expect("binding rows")
            .iter()
            .map(|b| b["requirement"].as_str().unwrap_or("").to_owned())
            .collect()
    };
    assert!(
        binds(&by_east).contains(&"max_east_m".to_owned()),
        "{:?}",
        binds(&by_east)
    );
    assert!(
        binds(&by_south).contains(&"min_north_m".to_owned()),
        "{:?}",
        binds(&by_south)
    );
}

/// In a turning wind the design keeps the balloon in the box at every wind of the range: the
/// balloon stays inside it at 401 speeds of an independent envelope, and the box binds.
#[test]
fn a_robust_design_in_a_veering_wind_keeps_the_balloon_in_its_box() {
    let veer = ["--veer-deg-per-km", "40"];
    let db = seed_db("box-veer", &veer);
    let free = design(&db, &["--min-altitude-m", "500", "--veer-deg-per-km", "40"]);
    assert_eq!(free["status"], "feasible", "{free}");
    let at = |doc: &Value| {
        (
            num(&doc["design"], "diameter_m"),
            num(&doc["design"], "tether_length_m"),
        )
    };
    let (d, l) = at(&free);
    // an independent envelope, off the search's 41 speeds
    let southmost = envelope_at(d, l, "2:5", "401", &veer)
        .iter()
        .map(|p| p.1)
        .fold(f64::INFINITY, f64::min);
    assert!(
        southmost < -200.0,
        "the veer takes the balloon south: {southmost}"
    );
    let bound = 0.5 * southmost;
    let boxed = design(
        &db,
        &[
            "--min-altitude-m",
            "500",
            "--min-north-m",
            &bound.to_string(),
            "--veer-deg-per-km",
            "40",
        ],
    );
    assert_eq!(boxed["status"], "feasible", "{boxed}");
    assert!(boxed["binding"]
        .as_array()
        .expect("binding rows")
        .iter()
        .any(|b| b["requirement"] == "min_north_m"));
    let (d, l) = at(&boxed);
    let rows = envelope_at(d, l, "2:5", "401", &veer);
    assert_eq!(rows.len(), 401, "every speed flown");
    for (v, north, altitude) in rows {
        assert!(
            north >= bound - 1e-3,
            "at {v} m/s: north {north} m, bound {bound} m"
        );
        assert!(
            altitude >= 500.0 - 1e-3,
            "at {v} m/s: altitude {altitude} m"
        );
    }
}

/// The balloon's places at `winds` (an `envelope` spec) and `samples` speeds for the design
/// (d, l) in `wind`: (speed, north, altitude) of every row flown, solved afresh by `envelope`.
fn envelope_at(d: f64, l: f64, winds: &str, samples: &str, wind: &[&str]) -> Vec<(f64, f64, f64)> {
    let doc = json(
        &[
            &[
                "envelope",
                "--d-m",
                &d.to_string(),
                "--l-m",
                &l.to_string(),
                "--wind-m-per-s",
                winds,
                "--samples",
                samples,
                "--json",
            ][..],
            wind,
        ]
        .concat(),
    );
    doc["rows"]
        .as_array()
        .expect("rows")
        .iter()
        .filter(|r| r["altitude_m"].is_number())
        .map(|r| {
            (
                num(r, "wind_speed_m_per_s"),
                num(r, "north_m"),
                num(r, "altitude_m"),
            )
        })
        .collect()
}

/// Where the balloon's place jumps with the wind (the fixture's light air swinging round: a
/// fold of the path between 4.25 and 4.4 m/s moves it 2 km), a design said to meet a box meets
/// it at every speed: the box is half the southmost place of the unboxed design, the boxed
/// design is feasible and binds on it, and an independent envelope — 401 speeds over the range
/// and 251 across the fold, none of them the search's own 41 — stays inside.
#[test]
fn a_design_said_to_meet_a_box_in_a_swinging_wind_meets_it_at_every_speed() {
    let wind = ["--wind-profile", TURNING];
    let db = seed_db("box-turning", &wind);
    let at = |doc: &Value| {
        (
            num(&doc["design"], "diameter_m"),
            num(&doc["design"], "tether_length_m"),
        )
    };
    let free = design(&db, &[&["--min-altitude-m", "400"][..], &wind].concat());
    assert_eq!(free["status"], "feasible", "{free}");
    let (d, l) = at(&free);
    let southmost = envelope_at(d, l, "2:5", "401", &wind)
        .iter()
        .map(|p| p.1)
        .fold(f64::INFINITY, f64::min);
    assert!(
        southmost < -100.0,
        "the swing takes it south: {southmost} m"
    );
    let bound = 0.5 * southmost;
    let boxed = design(
        &db,
        &[
            &[
                "--min-altitude-m",
                "400",
                "--min-north-m",
                &bound.to_string(),
            ][..],
            &wind,
        ]
        .concat(),
    );
    assert_eq!(boxed["status"], "feasible", "{boxed}");
    assert!(
        boxed["binding"]
            .as_array()
            .expect("binding rows")
            .iter()
            .any(|b| b["requirement"] == "min_north_m"),
        "{boxed}"
    );
    let (d, l) = at(&boxed);
    let rows: Vec<(f64, f64, f64)> = [("2:5", "401"), ("4.2:4.45", "251")]
        .iter()
        .flat_map(|(w, n)| envelope_at(d, l, w, n, &wind))
        .collect();
    assert!(rows.len() > 600, "{} speeds flown", rows.len());
    for (v, north, altitude) in rows {
        assert!(
            north >= bound - 1e-3,
            "at {v} m/s: north {north} m, bound {bound} m"
        );
        assert!(
            altitude >= 400.0 - 1e-3,
            "at {v} m/s: altitude {altitude} m"
        );
    }
}

/// A near-calm wind whose direction reverses twice below 3 km (written to the shape of a real
/// IGRA 2 sounding that aerostat refused, tests/fixtures/wind-near-calm-reversing.csv): near
/// H_max the tether meets the ground tangentially with its lowest point rising ~2 m per metre
/// of balloon altitude, and the default tolerance's ~1e-6 error in that point's height had
/// the marches just below the root end above the ground. The ascent, a profile well below
/// L_max and the segment method all answer, and agree.
#[test]
fn a_near_calm_reversing_wind_has_its_maximum_altitude_and_every_profile_below_it() {
    let fixture = "tests/fixtures/wind-near-calm-reversing.csv";
    let design = [
        "--wind-profile",
        fixture,
        "--ground-altitude-m",
        "311",
        "--diameter-m",
        "10",
        "--json",
    ];
    let cont = json(&[&["ascent"][..], &design].concat());
    let (h, l) = (
        num(&cont["summary"], "max_altitude_m"),
        num(&cont["summary"], "max_length_m"),
    );
    // the same at a tolerance 1000 times tighter: H_max to 0.1 mm; L_max (ill-conditioned
    // at a tangency: ΔL ≈ √(2 ΔH T_h / w)) to half a metre
    let tight = json(
        &[
            &["ascent", "--ode-relative-tolerance", "1e-11"][..],
            &design,
        ]
        .concat(),
    );
    assert!(
        (num(&tight["summary"], "max_altitude_m") - h).abs() < 1e-3,
        "{h}"
    );
    assert!(
        (num(&tight["summary"], "max_length_m") - l).abs() < 0.6,
        "{l}"
    );
    // the segment method (1 m segments: O(K) from the continuous) steps from the ground
    let seg = json(
        &[
            &["ascent", "--method", "segments", "--segment-length-m", "1"][..],
            &design,
        ]
        .concat(),
    );
    assert!(
        (num(&seg["summary"], "max_altitude_m") - h).abs() < 0.5,
        "{seg}"
    );
    // a state well below the top exists and is the one the path passes
    let p = json(&[&["profile", "--length-m", "2000"][..], &design].concat());
    let at = num(&p["summary"], "altitude_m");
    let path = cont["path"].as_array().unwrap();
    let below = path
        .windows(2)
        .find(|w| num(&w[1], "tether_length_m") >= 2000.0)
        .unwrap();
    assert!(
        num(&below[0], "altitude_m") <= at && at <= num(&below[1], "altitude_m"),
        "{at}"
    );
}

/// Random near-calm winds (0.3–6 m/s) whose direction wanders and reverses, on balloons of
/// 6–11 m over ground at 0–600 m: every reach, ascent and profile answers, and the segment
/// method agrees on H_max (1 m segments, within their O(K) error: 5e-3 relative, as the
/// planar check in tests/soundings.rs), as does the continuous method 1000 times tighter (1e-5).
#[test]
fn random_near_calm_turning_winds_always_answer_and_agree_with_the_segments() {
    use aerostat::{ascent, config::WindProfileKind, Config, Method, Model};
    // xorshift: a failing wind reproduces
    let mut state: u64 = 0x5eed_ca1a;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut failures = Vec::new();
    let cases = 10;
    for case in 0..cases {
        let n = 5 + (next() * 8.0) as usize;
        let mut c = Config::default();
        c.balloon.diameter_m = 6.0 + next() * 5.0;
        c.site.ground_altitude_m = next() * 600.0;
        c.wind.profile = WindProfileKind::Table;
        let (mut h, mut d) = (0.0, next() * 360.0);
        for k in 0..n {
            c.wind.heights_m.push(h);
            c.wind.speeds_m_per_s.push(0.3 + next() * 5.7);
            c.wind.directions_deg.push(d);
            h += 300.0 + next() * 10_000.0 / n as f64;
            // wander, and now and then reverse
            d = (d + if next() < 0.4 {
                150.0 + next() * 60.0
            } else {
                next() * 80.0 - 40.0
            })
            .rem_euclid(360.0);
            if k + 1 == n || h > 10_000.0 {
                break;
            }
        }
        let m = Model::new(&c).unwrap();
        let r = match ascent::reach(&m, Method::Continuous, None) {
            Ok(r) => r,
            Err(e) => {
                failures.push(format!("case {case}: reach: {e}"));
                continue;
            }
        };
        if let Err(e) = ascent::ascent(&m, Method::Continuous) {
            failures.push(format!("case {case}: ascent: {e}"));
        }
        for f in [0.3, 0.9, 0.999] {
            let l = f * r.top.max_length_m;
            if let Err(e) = ascent::profile(&m, Method::Continuous, l, ascent::Lookup::Root, 0.0) {
                failures.push(format!("case {case}: profile at {l} m: {e}"));
            }
        }
        let mut coarse = c.clone();
        coarse.numerics.segment_length_m = 1.0;
        match ascent::max_altitude(&Model::new(&coarse).unwrap(), Method::Segments) {
            Ok(seg) => {
                let rel = (seg.max_altitude_m - r.top.max_altitude_m).abs() / r.top.max_altitude_m;
                if rel > 5e-3 {
                    failures.push(format!(
                        "case {case}: H_max {} (continuous) vs {} (segments)",
                        r.top.max_altitude_m, seg.max_altitude_m
                    ));
                }
            }
            Err(e) => failures.push(format!("case {case}: segments: {e}")),
        }
        // and the continuous method at a tolerance 1000 times tighter: H_max to 1e-5 relative
        // (9e-7 measured, 2.7 mm at 3 km: the top is a root where the tether meets the ground
        // tangentially, src/ascent/top.rs, known less well than L or X)
        let mut tight = c.clone();
        tight.numerics.ode_relative_tolerance = 1e-11;
        match ascent::reach(&Model::new(&tight).unwrap(), Method::Continuous, None) {
            Ok(t) => {
                let gap = (t.top.max_altitude_m - r.top.max_altitude_m).abs();
                if gap > 1e-5 * t.top.max_altitude_m {
                    failures.push(format!(
                        "case {case}: H_max {} (rtol 1e-8) vs {} (rtol 1e-11)",
                        r.top.max_altitude_m, t.top.max_altitude_m
                    ));
                }
            }
            Err(e) => failures.push(format!("case {case}: tight reach: {e}")),
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
