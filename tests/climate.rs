//! A site's climate through the real binary: a design in every profile of a set (`climate`),
//! the availability design (`design --profiles --availability`), checked against independent
//! counts — each profile solved on its own by `aerostat profile`, a brute-force grid, the same
//! profiles as an IGRA 2 file and as a long table, a weight against a repeated profile, shards
//! against the whole.

mod common;

use assert_cmd::Command;
use serde_json::Value;
use std::path::{Path, PathBuf};

const IGRA: &str = "tests/fixtures/climate/igra2-station.txt";
const LONG: &str = "tests/fixtures/climate/long.csv";

fn aerostat() -> Command {
    Command::cargo_bin("aerostat").expect("the aerostat binary")
}

fn run(args: &[&str]) -> (i32, Value, String) {
    let out = aerostat().args(args).output().expect("aerostat runs");
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    let code = out.status.code().unwrap_or(-1);
    let doc = serde_json::from_slice(&out.stdout).unwrap_or(Value::Null);
    (code, doc, stderr)
}

fn json(args: &[&str]) -> Value {
    let (code, doc, stderr) = run(args);
    assert!(code == 0 || code == 1, "{args:?}: {stderr}");
    doc
}

/// The availability `climate` gives the design (d, l) over the IGRA fixture, with `extra`.
fn availability_at(d: f64, l: f64, extra: &[&str]) -> f64 {
    let doc = json(
        &[
            &[
                "climate",
                "--profiles",
                IGRA,
                "--json",
                "--d-m",
                &d.to_string(),
                "--l-m",
                &l.to_string(),
            ][..],
            extra,
        ]
        .concat(),
    );
    num(&doc["summary"], "availability")
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::remove_dir_all(&dir).ok();
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

fn num(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is not a number in {v}"))
}

const DESIGN: [&str; 4] = ["--d-m", "6", "--l-m", "1500"];

/// The long table's profiles, each as its own CSV (height_m, speed_m_per_s, direction_deg).
fn profiles_of_long_table(dir: &Path) -> Vec<(String, PathBuf)> {
    let text = std::fs::read_to_string(LONG).expect("the long table");
    let mut out: Vec<(String, String)> = Vec::new();
    for line in text.lines().skip(1) {
        let c: Vec<&str> = line.split(',').collect();
        let row = format!("{},{},{}\n", c[2], c[3], c[4]);
        match out.last_mut() {
            Some((id, body)) if id == c[0] => body.push_str(&row),
            _ => out.push((
                c[0].to_owned(),
                format!("height_m,speed_m_per_s,direction_deg\n{row}"),
            )),
        }
    }
    out.into_iter()
        .enumerate()
        .map(|(k, (id, body))| {
            let p = dir.join(format!("p{k:03}.csv"));
            std::fs::write(&p, body).expect("a profile file");
            (id, p)
        })
        .collect()
}

#[test]
fn the_availability_is_the_count_of_profiles_each_solved_on_its_own() {
    let dir = scratch("climate-count");
    let min_altitude = 1200.0;
    let max_drift = 900.0;
    let doc = json(
        &[
            &["climate", "--profiles", IGRA, "--json"][..],
            &DESIGN,
            &[
                "--min-altitude-m",
                &min_altitude.to_string(),
                "--max-drift-m",
                &max_drift.to_string(),
            ],
        ]
        .concat(),
    );
    let rows = doc["rows"].as_array().expect("rows");
    assert_eq!(
        rows.len(),
        26,
        "every sounding of the file, the unusable one too"
    );
    let skipped: Vec<&Value> = rows.iter().filter(|r| r["status"] == "skipped").collect();
    assert_eq!(skipped.len(), 1);
    assert!(
        skipped[0]["reason"]
            .as_str()
            .is_some_and(|r| r.contains("usable levels")),
        "{}",
        skipped[0]
    );
    // each usable profile on its own through `aerostat profile` (the station at 357 m)
    let mut met = 0;
    let mut used = 0;
    for (k, (id, path)) in profiles_of_long_table(&dir).iter().enumerate() {
        let row = rows
            .iter()
            .find(|r| r["profile_id"] == id.as_str())
            .unwrap_or_else(|| panic!("a row for {id}"));
        if row["status"] == "skipped" {
            continue;
        }
        used += 1;
        let p = json(&[
            "profile",
            "--diameter-m",
            "6",
            "--length-m",
            "1500",
            "--wind-profile",
            path.to_str().expect("a path"),
            "--ground-altitude-m",
            "357",
            "--json",
        ]);
        let s = &p["summary"];
        let (h, x) = (num(s, "altitude_m"), num(s, "drift_m"));
        assert!(
            (h - num(row, "altitude_m")).abs() < 1e-6 * h,
            "profile {k} {id}: H {h} against the climate's {}",
            row["altitude_m"]
        );
        assert!((x - num(row, "drift_m")).abs() < 1e-6 * h.max(x), "{id}: X");
        let free = s["status"] != "grounded";
        if h >= min_altitude && x <= max_drift && free {
            met += 1;
        }
        assert_eq!(
            row["meets"].as_bool(),
            Some(h >= min_altitude && x <= max_drift && free),
            "{id}"
        );
    }
    assert_eq!(used, 25);
    let a = num(&doc["summary"], "availability");
    assert!(
        (a - f64::from(met) / 25.0).abs() < 1e-12,
        "availability {a} against {met} of 25"
    );
    assert!(
        met > 3 && met < 22,
        "a set that tests something: {met} of 25"
    );
}

#[test]
fn an_igra_file_and_the_long_table_of_its_levels_give_the_same_climate() {
    let igra = json(&[&["climate", "--profiles", IGRA, "--json"][..], &DESIGN].concat());
    let long = json(
        &[
            &[
                "climate",
                "--profiles",
                LONG,
                "--ground-altitude-m",
                "357",
                "--json",
            ][..],
            &DESIGN,
        ]
        .concat(),
    );
    let (a, b) = (
        igra["rows"].as_array().expect("rows"),
        long["rows"].as_array().expect("rows"),
    );
    // the table has no row for the sounding whose winds were all removed but the surface's:
    // it is skipped there too (one level)
    let solved = |rows: &[Value]| -> Vec<(String, f64, f64, f64)> {
        rows.iter()
            .filter(|r| r["status"] == "free" || r["status"] == "grounded")
            .map(|r| {
                (
                    r["profile_id"].as_str().unwrap_or("").to_owned(),
                    num(r, "altitude_m"),
                    num(r, "east_m"),
                    num(r, "north_m"),
                )
            })
            .collect()
    };
    let (sa, sb) = (solved(a), solved(b));
    assert_eq!(sa.len(), 25);
    assert_eq!(sa, sb, "the same numbers from the two formats");
    assert_eq!(
        igra["summary"]["availability"],
        long["summary"]["availability"]
    );
}

#[test]
fn a_weight_of_two_is_the_profile_twice() {
    let dir = scratch("climate-weight");
    let text = std::fs::read_to_string(LONG).expect("the long table");
    let lines: Vec<&str> = text.lines().collect();
    let first_id = lines[1].split(',').next().expect("an id");
    // weighted: the first profile weight 2; repeated: its rows again under another id
    let mut weighted =
        String::from("profile_id,time,height_m,speed_m_per_s,direction_deg,weight\n");
    let mut repeated = format!("{}\n", lines[0]);
    let mut again = String::new();
    for l in &lines[1..] {
        let w = if l.starts_with(first_id) { 2 } else { 1 };
        weighted.push_str(&format!("{l},{w}\n"));
        repeated.push_str(&format!("{l}\n"));
        if l.starts_with(first_id) {
            again.push_str(&format!("{}\n", l.replacen(first_id, "copy", 1)));
        }
    }
    repeated.push_str(&again);
    let (w, r) = (dir.join("weighted.csv"), dir.join("repeated.csv"));
    std::fs::write(&w, weighted).expect("a table");
    std::fs::write(&r, repeated).expect("a table");
    let req = ["--min-altitude-m", "1200", "--max-drift-m", "900"];
    let summary = |p: &Path| {
        json(
            &[
                &[
                    "climate",
                    "--profiles",
                    p.to_str().expect("a path"),
                    "--json",
                ][..],
                &DESIGN,
                &req,
            ]
            .concat(),
        )["summary"]
            .clone()
    };
    let (sw, sr) = (summary(&w), summary(&r));
    for key in [
        "availability",
        "weight_total",
        "altitude_m",
        "drift_m",
        "tension_top_n",
        "lost_to",
    ] {
        let (a, b) = (&sw[key], &sr[key]);
        if key == "lost_to" {
            let share = |v: &Value| -> Vec<(String, f64)> {
                v.as_array()
                    .expect("a list")
                    .iter()
                    .map(|l| (l["requirement"].to_string(), num(l, "share")))
                    .collect()
            };
            assert_eq!(share(a), share(b));
        } else {
            assert_eq!(a, b, "{key}");
        }
    }
    assert_ne!(
        sw["availability"],
        json(
            &[
                &["climate", "--profiles", LONG, "--json"][..],
                &DESIGN,
                &req
            ]
            .concat()
        )["summary"]["availability"],
        "the weight changes the availability of this set"
    );
}

#[test]
fn filters_keep_the_profiles_of_their_dates_hours_and_months() {
    let rows = |extra: &[&str]| -> Vec<String> {
        json(
            &[
                &["climate", "--profiles", IGRA, "--json"][..],
                &DESIGN,
                extra,
            ]
            .concat(),
        )["rows"]
            .as_array()
            .expect("rows")
            .iter()
            .map(|r| r["profile_id"].as_str().unwrap_or("").to_owned())
            .collect()
    };
    assert_eq!(
        rows(&["--months", "1"]),
        ["ZZM00099999:2019010100", "ZZM00099999:2019010112"]
    );
    let noon = rows(&["--hours", "12", "--from", "2018-12-30"]);
    assert_eq!(
        noon,
        [
            "ZZM00099999:2018123012",
            "ZZM00099999:2018123112",
            "ZZM00099999:2019010112"
        ]
    );
    assert_eq!(rows(&["--to", "2018-12-20"]).len(), 2);
    let (code, _, stderr) = run(&[
        &["climate", "--profiles", IGRA][..],
        &DESIGN,
        &["--months", "13"],
    ]
    .concat());
    assert_eq!(code, 2);
    assert!(stderr.contains("--months"), "{stderr}");
}

#[test]
fn shards_merged_are_the_whole_set() {
    let dir = scratch("climate-shards");
    // 26 soundings in blocks of 8: three shards of 8, 8 and 10 profiles… of 4: 1/4 gets 2 blocks
    let req = ["--min-altitude-m", "1200"];
    let whole = json(
        &[
            &["climate", "--profiles", IGRA, "--json"][..],
            &DESIGN,
            &req,
        ]
        .concat(),
    );
    let mut parts = Vec::new();
    for i in 1..=3 {
        let part = dir.join(format!("part-{i}.parquet"));
        let shard = format!("{i}/3");
        let args = [
            &["climate", "--profiles", IGRA, "--shard", &shard, "-o"][..],
            &[part.to_str().expect("a path")],
            &DESIGN,
            &req,
        ]
        .concat();
        let (code, _, stderr) = run(&args);
        assert_eq!(code, 0, "{stderr}");
        parts.push(part);
    }
    let merged = json(&[
        "climate",
        "--merge",
        dir.to_str().expect("a path"),
        "--json",
    ]);
    assert_eq!(merged["rows"], whole["rows"]);
    assert_eq!(merged["summary"], whole["summary"]);
    // a part missing, or one of another design, is refused
    let (code, _, stderr) = run(&[
        "climate",
        "--merge",
        parts[0].to_str().expect("a path"),
        parts[1].to_str().expect("a path"),
    ]);
    assert_eq!(code, 2);
    assert!(stderr.contains("every shard 1..=3"), "{stderr}");
    let other = dir.join("other").join("part-3.parquet");
    std::fs::create_dir_all(other.parent().expect("a folder")).expect("a folder");
    let (code, _, stderr) = run(&[
        &["climate", "--profiles", IGRA, "--shard", "3/3", "-o"][..],
        &[other.to_str().expect("a path")],
        &["--d-m", "7", "--l-m", "1500"],
    ]
    .concat());
    assert_eq!(code, 0, "{stderr}");
    let (code, _, stderr) = run(&[
        "climate",
        "--merge",
        parts[0].to_str().expect("a path"),
        parts[1].to_str().expect("a path"),
        other.to_str().expect("a path"),
    ]);
    assert_eq!(code, 2);
    assert!(stderr.contains("another climate"), "{stderr}");
}

#[test]
fn the_availability_design_is_the_smallest_balloon_of_a_brute_force_grid() {
    let target = 0.8;
    let req = ["--min-altitude-m", "1000", "--max-stress-pa", "200e6"];
    let doc = json(
        &[
            &[
                "design",
                "--profiles",
                IGRA,
                "--availability",
                &target.to_string(),
                "--json",
            ][..],
            &req,
        ]
        .concat(),
    );
    assert_eq!(doc["status"], "feasible");
    let (d, l) = (
        num(&doc["design"], "diameter_m"),
        num(&doc["design"], "tether_length_m"),
    );
    assert!(num(&doc, "availability") >= target);
    // the answer's climate, by `climate`
    let at = |d: f64, l: f64| availability_at(d, l, &req);
    assert!(at(d, l) >= target, "the answer meets the target");
    // then the shortest tether: 1 m shorter misses it
    let shorter = at(d, l - 1.0);
    assert!(
        shorter < target,
        "L = {} m reaches {shorter}: not the shortest",
        l - 1.0
    );
    // the smallest balloon: 2 mm smaller reaches the target at no length of a 10 m grid to
    // 3 km (beyond every L_max here)
    let barely = d - 2e-3;
    for k in 1..=300 {
        let l = 10.0 * f64::from(k);
        let a = at(barely, l);
        assert!(
            a < target,
            "D = {barely} m, L = {l} m reaches {a} ≥ {target}: the search missed it"
        );
    }
    // brute force further down: no design of a grid of smaller balloons (0.05 to 1.5 m
    // smaller) and lengths (every 100 m to 3 km) reaches the target
    for smaller in [d - 0.05, d - 0.2, d - 0.5, d - 1.0, d - 1.5] {
        for k in 1..=30 {
            let l = 100.0 * f64::from(k);
            let a = at(smaller, l);
            assert!(
                a < target,
                "D = {smaller} m, L = {l} m reaches {a} ≥ {target}: the search missed it"
            );
        }
    }
    // and the search says what it loses
    let lost = doc["lost_profiles"].as_array().expect("a list").len();
    assert!(((1.0 - num(&doc, "availability")) * 25.0 - lost as f64).abs() < 1e-9);
}

#[test]
fn bad_sets_and_questions_are_refused_naming_the_field() {
    for (args, says) in [
        (
            vec![
                "climate",
                "--profiles",
                "no/such/folder",
                "--d-m",
                "6",
                "--l-m",
                "1000",
            ],
            "no/such/folder",
        ),
        (
            vec!["climate", "--profiles", IGRA, "--d-m", "6", "--l-m", "-5"],
            "--l-m",
        ),
        (
            vec![
                "climate",
                "--profiles",
                IGRA,
                "--d-m",
                "0.5",
                "--l-m",
                "1000",
            ],
            "balloon.diameter_m = 0.5 is too small",
        ),
        (
            vec![
                "climate",
                "--profiles",
                IGRA,
                "--d-m",
                "6",
                "--l-m",
                "1000",
                "--wind-profile",
                "tests/fixtures/wind-turning.csv",
            ],
            "--wind-profile",
        ),
        (
            vec!["design", "--profiles", IGRA, "--availability", "1.5"],
            "--availability",
        ),
        (
            vec![
                "climate",
                "--profiles",
                IGRA,
                "--d-m",
                "6",
                "--l-m",
                "1000",
                "--shard",
                "1/2",
            ],
            "-o PART.parquet",
        ),
    ] {
        let (code, _, stderr) = run(&args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(stderr.contains(says), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
}

#[test]
fn the_climate_figure_draws_a_point_per_profile_and_the_rose_every_sector() {
    let dir = scratch("climate-plot");
    let svg = dir.join("climate.svg");
    let req = ["--min-altitude-m", "1000", "--max-east-m", "800"];
    let args = [
        &["plot", "climate", "--profiles", IGRA, "-o"][..],
        &[svg.to_str().expect("a path")],
        &DESIGN,
        &req,
    ]
    .concat();
    let (code, _, stderr) = run(&args);
    assert_eq!(code, 0, "{stderr}");
    let doc = json(
        &[
            &["climate", "--profiles", IGRA, "--json"][..],
            &DESIGN,
            &req,
        ]
        .concat(),
    );
    let met = doc["rows"]
        .as_array()
        .expect("rows")
        .iter()
        .filter(|r| r["meets"] == true)
        .count();
    let text = std::fs::read_to_string(&svg).expect("the figure");
    let tree = roxmltree::Document::parse(&text).expect("SVG");
    let circles = tree
        .descendants()
        .filter(|n| n.has_tag_name("circle"))
        .count();
    // one per profile that meets every requirement, and the legend's
    assert_eq!(circles, met + 1, "{met} profiles meet");
    assert!(met > 0 && met < 25);
    let rose = dir.join("rose.svg");
    let (code, _, stderr) = run(&[
        "plot",
        "windrose",
        "--profiles",
        IGRA,
        "--height-m",
        "0",
        "-o",
        rose.to_str().expect("a path"),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let text = std::fs::read_to_string(&rose).expect("the rose");
    let tree = roxmltree::Document::parse(&text).expect("SVG");
    // at the ground every sounding blows from 180° + its turn (137.5° apart): wedges in many
    // sectors, one polygon per sector and speed class present
    let polygons = tree
        .descendants()
        .filter(|n| n.has_tag_name("polygon"))
        .count();
    // the (sector, class) pairs the soundings' ground winds fall in, counted here: 16 sectors
    // centred on north, classes from 0, 2, 5, 10 and 15 m/s (the legend's)
    let set = aerostat::measured::profiles::ProfileSet::open(
        Path::new(IGRA),
        aerostat::measured::profiles::Filters::default(),
    )
    .expect("the set");
    let mut pairs = std::collections::BTreeSet::new();
    for item in set.items().expect("items") {
        let aerostat::measured::profiles::Item::Profile(p) = item.expect("an item") else {
            continue;
        };
        let s = &p.sounding;
        assert_eq!(s.heights_m[0], 0.0);
        let (speed, from) = (s.speeds_m_per_s[0], s.directions_deg[0]);
        let sector = ((from / 22.5 + 0.5).floor() as usize) % 16;
        let class = [0.0, 2.0, 5.0, 10.0, 15.0]
            .iter()
            .filter(|&&c| c <= speed)
            .count()
            - 1;
        pairs.insert((sector, class));
    }
    assert!(pairs.len() >= 10, "{pairs:?}");
    assert_eq!(
        polygons,
        pairs.len(),
        "one wedge a (sector, class) pair: {pairs:?}"
    );
}

#[test]
fn the_local_shard_script_gives_the_climate_of_the_whole_set() {
    // deploy/local/climate-shards.sh: the commands a Slurm array or a Kubernetes Indexed Job
    // runs, as N processes at once into one folder, then merged
    let dir = scratch("climate-deploy");
    let parts = dir.join("parts");
    let req = ["--min-altitude-m", "1200", "--max-drift-m", "900"];
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("deploy/local/climate-shards.sh");
    let out = std::process::Command::new("bash")
        .arg(&script)
        .arg("4")
        .arg(&parts)
        .args(["--profiles", IGRA])
        .args(DESIGN)
        .args(req)
        .env("AEROSTAT", env!("CARGO_BIN_EXE_aerostat"))
        .output()
        .expect("the script runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("availability"));
    assert_eq!(std::fs::read_dir(&parts).expect("parts").count(), 4);
    // a temporary sibling of a part being written is not a part
    std::fs::write(parts.join(".part-1-of-4.parquet.tmp-1.parquet"), b"partial")
        .expect("a stray file");
    let merged = json(&[
        "climate",
        "--merge",
        parts.to_str().expect("a path"),
        "--json",
    ]);
    let whole = json(
        &[
            &["climate", "--profiles", IGRA, "--json"][..],
            &DESIGN,
            &req,
        ]
        .concat(),
    );
    assert_eq!(merged["rows"], whole["rows"]);
    assert_eq!(merged["summary"], whole["summary"]);
}

#[test]
fn a_design_batch_row_with_an_availability_is_the_availability_design() {
    let dir = scratch("climate-design-batch");
    let list = dir.join("sets.csv");
    std::fs::write(
        &list,
        "id,availability,min_altitude_m,max_stress_pa\n\
         eighty,0.8,1000,200e6\n\
         too-much,1.5,1000,200e6\n\
         ninety,0.9,1000,\n",
    )
    .expect("a list");
    let out = dir.join("out.csv");
    let (code, _, stderr) = run(&[
        "design-batch",
        list.to_str().expect("a path"),
        "--profiles",
        IGRA,
        "-o",
        out.to_str().expect("a path"),
    ]);
    assert_eq!(code, 2, "one row is bad: {stderr}");
    let text = std::fs::read_to_string(&out).expect("the output");
    let rows: Vec<Vec<String>> = text
        .lines()
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect();
    let col = |name: &str| rows[0].iter().position(|h| h == name).expect(name);
    let (status, d, l, a) = (
        col("status"),
        col("diameter_m"),
        col("tether_length_m"),
        col("availability"),
    );
    assert_eq!(rows.len(), 4);
    assert!(
        rows[2][status].contains("availability = 1.5"),
        "{:?}",
        rows[2]
    );
    for (row, target, req) in [
        (
            &rows[1],
            "0.8",
            vec!["--min-altitude-m", "1000", "--max-stress-pa", "200e6"],
        ),
        (&rows[3], "0.9", vec!["--min-altitude-m", "1000"]),
    ] {
        let doc = json(
            &[
                &[
                    "design",
                    "--profiles",
                    IGRA,
                    "--availability",
                    target,
                    "--json",
                ][..],
                &req,
            ]
            .concat(),
        );
        assert_eq!(row[status], "feasible");
        let same = |cell: &str, v: &Value| {
            let x: f64 = cell.parse().expect("a number");
            (x - v.as_f64().expect("a number")).abs() <= 1e-9 * x.abs()
        };
        assert!(
            same(&row[d], &doc["design"]["diameter_m"]),
            "{row:?} vs {doc}"
        );
        assert!(same(&row[l], &doc["design"]["tether_length_m"]));
        assert!(same(&row[a], &doc["availability"]));
    }
}

/// Each profile's feasible lengths, as the availability design finds them (16 samples and
/// roots), are the lengths a 2,000-length scan finds feasible, to the scan's spacing: at the
/// answer's diameter of the target test above, where one profile is feasible only in the last
/// 60 m below its L_max (there the free requirement's margin is 0 at L_max itself, which a
/// root search took for the boundary: the interval shrank to the point L_max).
#[test]
fn each_profile_s_feasible_lengths_are_those_of_a_dense_scan() {
    use aerostat::climate::availability::feasible_lengths;
    use aerostat::measured::profiles::{Filters, Item, ProfileSet};
    use aerostat::robust::{Quantities, Requirements};
    let set = ProfileSet::open(Path::new(IGRA), Filters::default()).expect("the set");
    let req = Requirements {
        wind_min_m_per_s: 0.0,
        wind_max_m_per_s: 0.0,
        min_altitude_m: Some(1000.0),
        max_altitude_m: None,
        min_drift_m: None,
        max_drift_m: None,
        limits: aerostat::Limits {
            max_stress_pa: Some(200e6),
            ..Default::default()
        },
        place: Default::default(),
        allow_grounded: false,
        objective: Default::default(),
    };
    let base = aerostat::Config::default().with_diameter_m(5.8829296875);
    let mut profiles = 0;
    for item in set.items().expect("items") {
        let Item::Profile(p) = item.expect("an item") else {
            continue;
        };
        let Ok(c) = aerostat::climate::profile_config(&base, &p) else {
            continue;
        };
        let intervals = feasible_lengths(&c, &req, 20_000.0);
        let w = aerostat::ascent::InWind::as_given(&c).expect("flies");
        let top = w.reach.top.max_length_m;
        let spacing = top / 2000.0;
        for k in 1..=2000 {
            let l = top * f64::from(k) / 2000.0;
            let feasible = w.at(l, 0.0).is_ok_and(|(_, s)| {
                let q = Quantities::of(&w.model.design(&s), top);
                aerostat::climate::misses(
                    &req,
                    &Quantities {
                        tether_length_m: l,
                        ..q
                    },
                )
                .is_empty()
            });
            let inside = |slack: f64| {
                intervals
                    .iter()
                    .any(|&(a, b)| l >= a - slack && l <= b + slack)
            };
            // within the scan's spacing of an end either way; never far off
            if feasible {
                assert!(
                    inside(spacing),
                    "{}: L = {l} m feasible, intervals {intervals:?}",
                    p.id
                );
            } else {
                assert!(
                    !inside(-spacing),
                    "{}: L = {l} m infeasible, intervals {intervals:?}",
                    p.id
                );
            }
        }
        profiles += 1;
    }
    assert!(profiles >= 20, "{profiles} profiles");
}

/// The long table as Parquet is the long table: `climate` on long.parquet gives the rows of
/// long.csv, value for value (the Parquet reader, `SetFormat::TableParquet`).
#[test]
fn the_long_table_as_parquet_gives_the_climate_of_its_csv() {
    let dir = scratch("long-parquet");
    let text = std::fs::read_to_string(LONG).expect("the long table");
    let parquet = dir.join("long.parquet");
    std::fs::write(&parquet, common::parquet::long_table_of_csv(&text)).expect("written");
    let run_on = |set: &str| {
        json(
            &[
                &[
                    "climate",
                    "--profiles",
                    set,
                    "--ground-altitude-m",
                    "357",
                    "--json",
                ][..],
                &DESIGN,
            ]
            .concat(),
        )
    };
    let (csv, pq) = (run_on(LONG), run_on(parquet.to_str().expect("a path")));
    let rows = csv["rows"].as_array().expect("rows");
    assert!(rows.len() >= 20, "{} rows", rows.len());
    assert_eq!(csv["rows"], pq["rows"], "the same rows from the two files");
    assert_eq!(csv["summary"], pq["summary"]);
}

/// The availability design's other questions, each checked by the answer's climate: with
/// `--objective length` the shortest tether (1 m shorter misses, and no diameter of a grid
/// around the answer reaches the target 5 m shorter); with `--allow-grounded` the smallest
/// balloon and then its shortest tether, counted with grounding allowed.
#[test]
fn the_availability_design_s_length_objective_and_grounding_are_met_and_minimal() {
    let req = ["--min-altitude-m", "1000", "--max-stress-pa", "200e6"];
    let answer = |extra: &[&str]| {
        let doc = json(
            &[
                &[
                    "design",
                    "--profiles",
                    IGRA,
                    "--availability",
                    "0.8",
                    "--json",
                ][..],
                &req,
                extra,
            ]
            .concat(),
        );
        assert_eq!(doc["status"], "feasible", "{doc}");
        (
            num(&doc["design"], "diameter_m"),
            num(&doc["design"], "tether_length_m"),
        )
    };
    let at = |d: f64, l: f64, extra: &[&str]| availability_at(d, l, &[&req[..], extra].concat());
    let (d, l) = answer(&["--objective", "length"]);
    assert!(at(d, l, &[]) >= 0.8);
    assert!(
        at(d, l - 1.0, &[]) < 0.8,
        "1 m shorter still reaches the target"
    );
    for k in -12..=12 {
        let dk = d + 0.125 * f64::from(k);
        if dk > 0.0 {
            let a = at(dk, l - 5.0, &[]);
            assert!(a < 0.8, "D = {dk} m reaches {a} with L = {} m", l - 5.0);
        }
    }
    // the length objective is a longer balloon's question: a shorter tether than the default's
    let (d0, l0) = answer(&[]);
    assert!(
        l < l0 && d > d0,
        "length objective ({d}, {l}) against the default ({d0}, {l0})"
    );
    let grounded = ["--allow-grounded"];
    let (dg, lg) = answer(&grounded);
    assert!(at(dg, lg, &grounded) >= 0.8);
    assert!(
        at(dg, lg - 1.0, &grounded) < 0.8,
        "1 m shorter still reaches the target"
    );
    assert!(
        dg <= d0 + 1e-9,
        "grounding allowed needs no larger balloon: {dg} against {d0}"
    );
}
