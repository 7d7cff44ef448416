//! Sounding files as real archives carry them (issue 40), on fixtures of our own written to
//! the formats' tables (tests/fixtures/igra2/make.py): IGRA 2 wind levels given by pressure
//! alone get their heights from the hypsometric equation; a surface without a height takes
//! the station list's elevation or the altitude given, never another level's; a ground given
//! is the ground of every command; Wyoming's SPED (m/s) and TEXT:CSV layouts read as the
//! knot page does.

use assert_cmd::Command;
use std::path::{Path, PathBuf};

use aerostat::measured::profiles::{Filters, Item, ProfileSet};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

const DATA: &str = "igra2/ZZM00099998-data.txt";
const STATIONS: &str = "igra2/igra2-station-list.txt";
/// The fictional station's elevation in the list (and the atmosphere's surface).
const ELEVATION_M: f64 = 200.0;

fn aerostat() -> Command {
    Command::cargo_bin("aerostat").expect("the aerostat binary")
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = aerostat().args(args).arg("--json").output().unwrap();
    assert!(
        out.status.success() || out.status.code() == Some(1),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn path(name: &str) -> String {
    fixture(name).to_str().unwrap().to_owned()
}

/// The fixture's soundings, each `(time, exact heights [gpm] of its wind levels below 11 km,
/// from the highest pressure up)`.
fn expected() -> Vec<(String, Vec<f64>)> {
    let text = std::fs::read_to_string(fixture("igra2/expected-heights.csv")).unwrap();
    let mut out: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for line in text.lines().skip(1) {
        let c: Vec<&str> = line.split(',').collect();
        let (s, p, z) = (
            c[0].to_owned(),
            c[1].parse().unwrap(),
            c[2].parse().unwrap(),
        );
        match out.last_mut() {
            Some((t, v)) if *t == s => v.push((p, z)),
            _ => out.push((s, vec![(p, z)])),
        }
    }
    out.into_iter()
        .map(|(s, mut v)| {
            v.sort_by(|a, b| b.0.partial_cmp(&a.0).unwrap());
            (s, v.into_iter().map(|(_, z)| z).collect())
        })
        .collect()
}

/// Every wind level below 11 km is used, the wind-only ones (GPH −9999) at heights from
/// pressure: within 3.5 m of the atmosphere the fixture was integrated from below 5 km
/// (one surface record is 3 m off), 5.5 m above (the file's own heights are rounded to the metre, to decametres from 500 hPa up,
/// its temperatures to 0.1 °C), with the surface record at 0 m above the station list's
/// elevation.
#[test]
fn wind_levels_given_by_pressure_alone_are_used_at_their_hypsometric_heights() {
    let set = ProfileSet::open(&fixture(DATA), Filters::default())
        .unwrap()
        .with_stations(Some(&fixture(STATIONS)))
        .unwrap();
    let items: Vec<Item> = set.items().unwrap().map(|i| i.unwrap()).collect();
    let exact = expected();
    assert_eq!(items.len(), exact.len());
    let mut worst: f64 = 0.0;
    for (item, (stamp, z)) in items.iter().zip(&exact) {
        let Item::Profile(p) = item else {
            panic!("{stamp}: {item:?}")
        };
        let s = &p.sounding;
        assert!(p.id.ends_with(stamp.as_str()), "{} vs {stamp}", p.id);
        assert_eq!(s.source.station_elevation_m, Some(ELEVATION_M), "{stamp}");
        assert_eq!(s.heights_m.len(), z.len(), "{stamp}: every wind level used");
        assert!(
            s.source.heights_from_pressure >= 12,
            "{stamp}: {:?}",
            s.source
        );
        // the spring sounding at 0000 gives its surface 30 m above the list's elevation:
        // reported, and its lowest layers measured from its own surface height
        if stamp == "2015040200" {
            assert_eq!(s.source.surface_offset_m, Some(30.0));
            continue;
        }
        assert_eq!(s.source.surface_offset_m, None, "{stamp}");
        for (h, z) in s.heights_m.iter().zip(z) {
            let d = h + ELEVATION_M - z;
            worst = worst.max(d.abs());
            // the summer surface record says 203 m: 3 m above the truth, decaying upward
            let tolerance = if *z < 5000.0 { 3.5 } else { 5.5 };
            assert!(
                d.abs() < tolerance,
                "{stamp}: {h} m above ground vs {z} gpm exact"
            );
        }
    }
    assert!(worst > 0.0, "the heights were computed, not copied");
}

/// Without a station list or a ground, a surface record without a height and a sounding
/// without a surface record are skipped with how to give the elevation (no `config:`
/// prefix); with the list every sounding flies at the station's ground, the one whose
/// surface is 30 m off reported in its row; nothing is unsolved.
#[test]
fn a_surface_without_a_height_takes_the_station_list_and_never_another_level() {
    let run = |extra: &[&str]| {
        let mut args = vec![
            "climate",
            "--profiles",
            &*Box::leak(path(DATA).into_boxed_str()),
            "--d-m",
            "5",
            "--l-m",
            "1000",
        ];
        args.extend_from_slice(extra);
        json(&args)
    };
    let bare = run(&[]);
    let rows = bare["rows"].as_array().unwrap();
    let status: Vec<&str> = rows.iter().map(|r| r["status"].as_str().unwrap()).collect();
    assert_eq!(status, ["skipped", "free", "free", "skipped"], "{bare}");
    for k in [0, 3] {
        let why = rows[k]["reason"].as_str().unwrap();
        // a row's reason is data, the same from every front end
        assert!(
            why.contains("`stations`") && why.contains("--ground-altitude-m"),
            "{why}"
        );
        assert!(!why.starts_with("config:"), "{why}");
    }
    // each sounding's own surface when nothing is given
    assert_eq!(rows[1]["ground_altitude_m"], 203.0);
    let stations = path(STATIONS);
    let listed = run(&["--stations", &stations]);
    for r in listed["rows"].as_array().unwrap() {
        assert_eq!(r["status"], "free", "{r}");
        assert_eq!(r["ground_altitude_m"], ELEVATION_M, "{r}");
        assert_ne!(r["misses"], "unsolved");
    }
    let offset = listed["rows"][2]["reason"].as_str().unwrap();
    assert!(offset.contains("30 m above the ground used"), "{offset}");
    // a ground given is every sounding's, the station list's notwithstanding
    let given = run(&["--stations", &stations, "--ground-altitude-m", "150"]);
    for r in given["rows"].as_array().unwrap() {
        assert_eq!(r["ground_altitude_m"], 150.0, "{r}");
    }
    // a station list that is not one
    let out = aerostat()
        .args([
            "climate",
            "--profiles",
            &path(DATA),
            "--d-m",
            "5",
            "--l-m",
            "1000",
        ])
        .args(["--stations", &path(DATA)])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("--stations") && e.contains("line 1"), "{e}");
}

/// `--ground-altitude-m 0` (the default's value) is a ground given, in every command: the
/// soundings without a surface height become usable at 0 m, and every row and source says 0.
#[test]
fn a_ground_of_zero_given_is_honoured_by_climate_design_and_profile() {
    let data = path(DATA);
    let climate = json(&[
        "climate",
        "--profiles",
        &data,
        "--d-m",
        "5",
        "--l-m",
        "1000",
        "--ground-altitude-m",
        "0",
    ]);
    for r in climate["rows"].as_array().unwrap() {
        assert_eq!(r["ground_altitude_m"], 0.0, "{r}");
        assert_eq!(r["status"], "free", "{r}");
    }
    let design = |extra: &[&str]| {
        let mut a = vec!["design", "--profiles", &data, "--availability", "0.5"];
        a.extend_from_slice(extra);
        json(&a)
    };
    let skipped = |d: &serde_json::Value| d["skipped_profiles"].as_array().unwrap().len();
    assert_eq!(skipped(&design(&[])), 2);
    assert_eq!(skipped(&design(&["--ground-altitude-m", "0"])), 0);
    // one sounding as the wind of `profile`: the first, whose surface has no height
    let text = std::fs::read_to_string(fixture(DATA)).unwrap();
    let first: Vec<&str> = text.lines().take(26).collect();
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("sounding-files");
    std::fs::create_dir_all(&dir).unwrap();
    let one = dir.join("one-sounding.txt");
    std::fs::write(&one, first.join("\n") + "\n").unwrap();
    let one = one.to_str().unwrap();
    let out = aerostat()
        .args(["profile", "--length-m", "500", "--wind-profile", one])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        e.contains("GPH −9999") && e.contains("--ground-altitude-m"),
        "{e}"
    );
    for ground in ["0", "200"] {
        let p = json(&[
            "profile",
            "--length-m",
            "500",
            "--wind-profile",
            one,
            "--ground-altitude-m",
            ground,
        ]);
        let g: f64 = ground.parse().unwrap();
        let src = &p["summary"]["wind_profile"]["source"];
        assert_eq!(src["station_elevation_m"], g, "{p}");
        assert!(
            src["heights_from_pressure"].as_u64().unwrap() >= 12,
            "{src}"
        );
    }
}

/// Wyoming's TEXT:LIST with SPED in m/s and its TEXT:CSV answer read the same levels as the
/// knot page (speeds to the 0.1 m/s they are written in), detected from their content; a
/// speed in another unit is refused by name; the hint lists every format.
#[test]
fn wyoming_sped_and_text_csv_read_as_the_knot_page() {
    let config = |file: &str| -> toml::Table {
        let out = aerostat()
            .args(["config", "--wind-profile", &path(file)])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        toml::from_str(&String::from_utf8_lossy(&out.stdout)).unwrap()
    };
    let numbers = |t: &toml::Table, key: &str| -> Vec<f64> {
        t["wind"][key]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_float().unwrap())
            .collect()
    };
    let knots = config("sounding-wyoming.html");
    for (file, format) in [
        ("sounding-wyoming-sped.html", "wyoming"),
        ("sounding-wyoming.csv", "wyoming-csv"),
    ] {
        let t = config(file);
        assert_eq!(
            t["wind"]["source"]["format"].as_str(),
            Some(format),
            "{file}"
        );
        assert_eq!(
            numbers(&t, "heights_m"),
            numbers(&knots, "heights_m"),
            "{file}"
        );
        assert_eq!(
            numbers(&t, "directions_deg"),
            numbers(&knots, "directions_deg")
        );
        for (a, b) in numbers(&t, "speeds_m_per_s")
            .iter()
            .zip(numbers(&knots, "speeds_m_per_s"))
        {
            assert!((a - b).abs() <= 0.05 + 1e-9, "{file}: {a} vs {b}");
        }
        assert_eq!(t["site"]["ground_altitude_m"].as_float(), Some(300.0));
    }
    // a units line in km/h
    let page = std::fs::read_to_string(fixture("sounding-wyoming-sped.html")).unwrap();
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("sounding-files");
    std::fs::create_dir_all(&dir).unwrap();
    let kmh = dir.join("kmh.html");
    std::fs::write(&kmh, page.replace("    m/s     K", "   km/h     K")).unwrap();
    let out = aerostat()
        .args(["config", "--wind-profile", kmh.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("\"km/h\"") && e.contains("m/s"), "{e}");
    // forced as a plain CSV: the hint names every format
    let out = aerostat()
        .args(["config", "--wind-format", "csv", "--wind-profile"])
        .arg(fixture("sounding-spc.txt"))
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("wyoming-csv") && e.contains("igra"), "{e}");
}
