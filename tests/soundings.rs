//! Measured winds as they come (issue 24): Wyoming and SPC soundings read into the same
//! profile as a CSV worked out by hand, the station elevation as the ground, the source in
//! every output; and random measured profiles that the model always answers on.

use assert_cmd::Command;
use std::path::{Path, PathBuf};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = Command::cargo_bin("aerostat")
        .unwrap()
        .args(args)
        .arg("--json")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn wyoming_and_spc_soundings_are_the_profile_worked_out_by_hand() {
    let by_hand = fixture("sounding-expected.csv");
    let csv = json(&[
        "ascent",
        "--wind-profile",
        by_hand.to_str().unwrap(),
        "--ground-altitude-m",
        "300",
    ]);
    for (file, format) in [
        ("sounding-wyoming.html", "wyoming"),
        ("sounding-spc.txt", "spc"),
    ] {
        let path = fixture(file);
        let s = json(&["ascent", "--wind-profile", path.to_str().unwrap()]);
        let (a, b) = (&s["summary"], &csv["summary"]);
        for key in [
            "max_altitude_m",
            "max_length_m",
            "drift_at_max_length_m",
            "max_tension_n",
        ] {
            assert_eq!(a[key], b[key], "{file}: {key}");
        }
        let (w, h) = (&a["wind_profile"], &b["wind_profile"]);
        assert_eq!(w["heights_m"], h["heights_m"], "{file}");
        assert_eq!(w["speeds_m_per_s"], h["speeds_m_per_s"], "{file}");
        assert_eq!(w["directions_deg"], h["directions_deg"], "{file}");
        let src = &w["source"];
        assert_eq!(src["format"], format);
        assert_eq!(src["station_elevation_m"], 300.0);
        assert_eq!(src["time"], "200101/0000");
        assert_eq!(src["levels_used"], 18);
        assert!(src["cut_above_m"].as_f64().is_some(), "{src}");
        assert_eq!(h["source"]["format"], "csv");
        // the station elevation is the ground unless one is given
        let other = json(&[
            "ascent",
            "--wind-profile",
            path.to_str().unwrap(),
            "--ground-altitude-m",
            "0",
        ]);
        assert_ne!(
            other["summary"]["max_altitude_m"], a["max_altitude_m"],
            "{file}"
        );
    }
}

#[test]
fn a_forced_format_is_read_as_that_format() {
    let spc = fixture("sounding-spc.txt");
    let out = Command::cargo_bin("aerostat")
        .unwrap()
        .args(["ascent", "--wind-format", "csv", "--wind-profile"])
        .arg(&spc)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("no column height_m"), "{e}");
    let out = Command::cargo_bin("aerostat")
        .unwrap()
        .args(["ascent", "--wind-format", "wyoming", "--wind-profile"])
        .arg(&spc)
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("no Wyoming TEXT:LIST header"), "{e}");
    let report = Command::cargo_bin("aerostat")
        .unwrap()
        .args(["ascent", "--wind-format", "spc", "--wind-profile"])
        .arg(&spc)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&report.stdout);
    assert!(
        text.contains("wind: spc profile TST 200101/0000, 18 levels (2 skipped"),
        "{text}"
    );
}

/// A deterministic generator (xorshift), so a failing profile reproduces.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A random measured profile: 5–60 levels up to 8 km, speeds 0–40 m/s, with a jet or a calm
/// layer in some.
fn random_profile(rng: &mut Rng) -> (Vec<f64>, Vec<f64>) {
    let n = 5 + (rng.next() * 56.0) as usize;
    let mut h = vec![0.0];
    for _ in 1..n {
        let last = *h.last().unwrap();
        h.push(last + 5.0 + rng.next() * 16_000.0 / n as f64);
    }
    let (jet_at, jet, calm) = (rng.next() * 3000.0, rng.next() * 30.0, rng.next() < 0.3);
    let v = h
        .iter()
        .map(|&z| {
            let base = rng.next() * 10.0 + z / 1000.0;
            let j = jet * (-((z - jet_at) / 300.0).powi(2)).exp();
            let c = if calm && z > 200.0 && z < 1200.0 {
                0.1
            } else {
                1.0
            };
            ((base + j) * c).clamp(0.0, 40.0)
        })
        .collect();
    (h, v)
}

#[test]
fn random_measured_profiles_always_answer_and_agree_with_the_segments_and_a_tight_run() {
    use aerostat::{ascent, config::WindProfileKind, Config, Method, Model};
    let mut rng = Rng(0x2024_0824);
    let mut failures = Vec::new();
    let cases = 16;
    for case in 0..cases {
        let (heights, speeds) = random_profile(&mut rng);
        let mut c = Config::default();
        c.balloon.diameter_m = 3.0 + rng.next() * 12.0;
        c.wind.profile = WindProfileKind::Table;
        c.wind.heights_m = heights;
        c.wind.speeds_m_per_s = speeds;
        let m = Model::new(&c).unwrap();
        let r = match ascent::reach(&m, Method::Continuous, None) {
            Ok(r) => r,
            Err(e) => {
                failures.push(format!("case {case}: reach: {e}"));
                continue;
            }
        };
        let l = rng.next() * r.top.max_length_m;
        if let Err(e) = ascent::profile(&m, Method::Continuous, l, ascent::Lookup::Root, 0.0) {
            failures.push(format!("case {case}: profile at {l} m: {e}"));
        }
        if let Err(e) = ascent::ascent(&m, Method::Continuous) {
            failures.push(format!("case {case}: ascent: {e}"));
        }
        // the same H_max with the segments (stepped from the ground: the first tangency, as
        // the continuous root on a folded path; O(K) apart) and at a tight tolerance
        // (1 m segments, not Table 1's 0.1 m, to keep the test's time: within 5e-3 as they are)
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
        let mut tight = c.clone();
        tight.numerics.ode_relative_tolerance = 1e-11;
        match ascent::max_altitude(&Model::new(&tight).unwrap(), Method::Continuous) {
            Ok(t) => {
                let rel = (t.max_altitude_m - r.top.max_altitude_m).abs() / t.max_altitude_m;
                if rel > 1e-7 {
                    failures.push(format!(
                        "case {case}: H_max {} vs {} at rtol 1e-11",
                        r.top.max_altitude_m, t.max_altitude_m
                    ));
                }
            }
            Err(e) => failures.push(format!("case {case}: tight reach: {e}")),
        }
    }
    eprintln!("{cases} random profiles, {} failures", failures.len());
    assert!(failures.is_empty(), "{failures:#?}");
}

/// The released length at which the path (rows in ascending altitude) first reaches `l`, and
/// the altitude there (linear between rows): the branch that paying out tether reaches.
fn first_on_path(path: &[serde_json::Value], l: f64) -> f64 {
    let row = |r: &serde_json::Value| {
        (
            r["tether_length_m"].as_f64().unwrap(),
            r["altitude_m"].as_f64().unwrap(),
        )
    };
    for w in path.windows(2) {
        let ((l0, h0), (l1, h1)) = (row(&w[0]), row(&w[1]));
        if l0 < l && l1 >= l {
            return h0 + (h1 - h0) * (l - l0) / (l1 - l0);
        }
    }
    panic!("the path never reaches {l} m");
}

#[test]
fn a_jet_that_folds_the_path_is_reported_and_answered_on_the_ascents_branch() {
    let jet = fixture("wind-jet-fold.csv");
    let jet = jet.to_str().unwrap();
    let ascent = json(&["ascent", "--diameter-m", "8", "--wind-profile", jet]);
    let folds = ascent["summary"]["multiple_equilibria_m"]
        .as_array()
        .unwrap()
        .clone();
    assert!(!folds.is_empty(), "{}", ascent["summary"]);
    let [from, to] = [folds[0][0].as_f64().unwrap(), folds[0][1].as_f64().unwrap()];
    assert!(from < to, "{from} {to}");
    let path = ascent["path"].as_array().unwrap();
    // a length inside the fold: several equilibria, and the one on the ascent's branch
    let l = 0.5 * (from + to);
    let p = json(&[
        "profile",
        "--diameter-m",
        "8",
        "--length-m",
        &l.to_string(),
        "--wind-profile",
        jet,
    ]);
    assert_eq!(
        p["summary"]["multiple_equilibria"], true,
        "{}",
        p["summary"]
    );
    let h = p["summary"]["altitude_m"].as_f64().unwrap();
    let on_path = first_on_path(path, l);
    assert!(
        (h - on_path).abs() < 1.0,
        "profile H {h} vs the path's first crossing {on_path}"
    );
    // and the database's row at that length is the same equilibrium
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("jet.parquet");
    let out = Command::cargo_bin("aerostat")
        .unwrap()
        .args([
            "build",
            "--d-min-m",
            "8",
            "--d-max-m",
            "8",
            "--wind-profile",
            jet,
            "-o",
        ])
        .arg(&db)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = aerostat::store::load(&db).unwrap();
    let mut checked = 0;
    for (k, &lk) in table.tether_length_m.iter().enumerate() {
        if lk > from && lk < to {
            let p = json(&[
                "profile",
                "--diameter-m",
                "8",
                "--length-m",
                &lk.to_string(),
                "--wind-profile",
                jet,
            ]);
            let hp = p["summary"]["altitude_m"].as_f64().unwrap();
            let hd = table.column(aerostat::Column::AltitudeM).unwrap()[k];
            assert!(
                (hd - hp).abs() <= 1e-6 * hp,
                "L {lk}: database H {hd}, profile H {hp}"
            );
            checked += 1;
        }
    }
    assert!(checked > 5, "{checked} rows in the fold");
    // outside any fold the flag is absent
    let p = json(&[
        "profile",
        "--diameter-m",
        "8",
        "--length-m",
        &(0.5 * from).to_string(),
        "--wind-profile",
        jet,
    ]);
    assert!(
        p["summary"].get("multiple_equilibria").is_none(),
        "{}",
        p["summary"]
    );
}

#[test]
fn how_a_profile_was_read_is_not_a_parameter_of_the_database() {
    // a database built from the Wyoming page answers a query given the same levels as a CSV
    // (another file, format and checksum; the same points and ground), and a power-law
    // database a query that names a format it does not use
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.parquet");
    let wyoming = fixture("sounding-wyoming.html");
    let build = Command::cargo_bin("aerostat")
        .unwrap()
        .args([
            "build",
            "--d-min-m",
            "5",
            "--d-max-m",
            "6",
            "--length-samples",
            "11",
        ])
        .arg("--wind-profile")
        .arg(&wyoming)
        .arg("-o")
        .arg(&db)
        .output()
        .unwrap();
    assert!(
        build.status.success(),
        "{}",
        String::from_utf8_lossy(&build.stderr)
    );
    let query = |extra: &[&str]| {
        Command::cargo_bin("aerostat")
            .unwrap()
            .args(["query", "--x-m", "300", "--h-m", "500", "--db"])
            .arg(&db)
            .args(extra)
            .output()
            .unwrap()
    };
    let by_hand = fixture("sounding-expected.csv");
    let same = query(&[
        "--wind-profile",
        by_hand.to_str().unwrap(),
        "--ground-altitude-m",
        "300",
        "--json",
    ]);
    let page = query(&["--wind-profile", wyoming.to_str().unwrap(), "--json"]);
    for (what, out) in [("the CSV", &same), ("the page", &page)] {
        assert!(
            matches!(out.status.code(), Some(0 | 1)),
            "{what}: {:?} {}",
            out.status.code(),
            String::from_utf8_lossy(&out.stderr)
        );
    }
    // the same levels give the same answer, whichever file they were read from
    let doc = |o: &std::process::Output| -> serde_json::Value {
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let (a, b) = (doc(&same), doc(&page));
    assert_eq!(a["status"], b["status"]);
    assert_eq!(a["solutions"], b["solutions"]);
    assert!(!a["solutions"].as_array().unwrap().is_empty(), "{a}");
    // another ground is another wind: refused, naming it
    let other = query(&["--wind-profile", by_hand.to_str().unwrap()]);
    assert_eq!(other.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&other.stderr).contains("site.ground_altitude_m"),
        "{}",
        String::from_utf8_lossy(&other.stderr)
    );
}
