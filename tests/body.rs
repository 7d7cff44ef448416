//! Beyond the sphere: a lifting body from its coefficient table, through the library and the
//! real binary — the sphere written as a table against the built-in sphere, a body's forces
//! in closed form, a body that loses its trim in strong wind, the design database and inverse
//! design of a body, and the refusal of bad tables.

use assert_cmd::Command;
use serde_json::Value;
use std::path::{Path, PathBuf};

use aerostat::{Config, Model};

const SPHERE: &str = "queries/bodies/sphere.csv";
const KITE: &str = "queries/bodies/kite-balloon-illustrative.csv";
const KITE_TOML: &str = "queries/bodies/kite-balloon.toml";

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
    assert_eq!(code, 0, "{args:?}: {stderr}");
    doc
}

fn num(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is not a number in {v}"))
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::remove_dir_all(&dir).ok();
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

/// A body with no aerodynamic stability (C_M = +0.02 everywhere, no lift, the sphere's drag)
/// hung 0.5 D below its confluence point: buoyancy restores it, drag pitches it up, and past
/// some wind speed the trim leaves the table's ±20°: it dives.
fn diving_body(dir: &Path) -> PathBuf {
    std::fs::write(
        dir.join("dives.csv"),
        "alpha_deg,lift_coefficient,moment_coefficient\n-20,0,0.02\n20,0,0.02\n",
    )
    .expect("table written");
    let toml = dir.join("dives.toml");
    std::fs::write(
        &toml,
        "[body]\nshape = \"table\"\ncoefficients_file = \"dives.csv\"\nconfluence_point = [0.0, -0.5]\n",
    )
    .expect("config written");
    toml
}

fn close(a: f64, b: f64, rtol: f64) -> bool {
    (a - b).abs() <= rtol * a.abs().max(b.abs()).max(1e-300)
}

#[test]
fn the_sphere_as_a_table_reproduces_the_sphere_to_1e_9() {
    for extra in [
        &[][..],
        &["--diameter-m", "7", "--wind-speed-m-per-s", "6"][..],
    ] {
        let plain = json(&[&["ascent", "--json"][..], extra].concat());
        let table = json(&[&["ascent", "--json", "--body", SPHERE][..], extra].concat());
        let (p, t) = (&plain["summary"], &table["summary"]);
        for key in [
            "max_altitude_m",
            "max_length_m",
            "drift_at_max_length_m",
            "max_tension_n",
            "max_stress_pa",
        ] {
            assert!(close(num(p, key), num(t, key), 1e-9), "{key}: {p} vs {t}");
        }
        assert!(p.get("body").is_none() && t["body"]["rows"] == 2, "{t}");
        assert_eq!(
            plain["path"].as_array().map(Vec::len),
            table["path"].as_array().map(Vec::len)
        );
        assert!(plain["path"][5].get("trim_alpha_deg").is_none());
        assert!(num(&table["path"][5], "trim_alpha_deg").abs() < 1e-9);
    }
    for method in ["continuous", "segments"] {
        let args = ["profile", "--length-m", "800", "--json", "--method", method];
        let plain = json(&args);
        let table = json(&[&args[..], &["--body", SPHERE]].concat());
        let (p, t) = (&plain["summary"], &table["summary"]);
        for key in ["altitude_m", "drift_m", "tension_top_n", "tension_ground_n"] {
            assert!(close(num(p, key), num(t, key), 1e-9), "{method} {key}");
        }
        assert_eq!(num(t, "lift_n"), 0.0);
        assert!(p.get("trim_alpha_deg").is_none());
    }
}

/// Constant C_L = 0.4, C_D = 0.1 and a moment-free harness: the balloon's forces are
/// q V^(2/3) C in closed form, the lift added to the vertical force of Eq 8.
#[test]
fn a_body_of_constant_coefficients_has_its_forces_in_closed_form() {
    let dir = scratch("body-constant");
    let csv = dir.join("constant.csv");
    std::fs::write(
        &csv,
        "alpha_deg,lift_coefficient,moment_coefficient,drag_coefficient\n-20,0.4,0.25,0.1\n0,0.4,0.05,0.1\n30,0.4,-0.25,0.1\n",
    )
    .unwrap();
    let mut config = Config::default();
    config.wind.reference_speed_m_per_s = 6.0;
    config.body.shape = aerostat::body::Shape::Table;
    config.body.load_coefficients_file(&csv, &csv).unwrap();
    let model = Model::new(&config).unwrap();
    let sphere = Model::new(&Config {
        body: aerostat::body::Body::default(),
        ..config.clone()
    })
    .unwrap();
    for h in [10.0, 300.0, 900.0] {
        let b = model.balloon_at(h).unwrap();
        let s = sphere.balloon_at(h).unwrap().forces;
        let v = model.balloon_wind.speed_m_per_s(h);
        let q = 0.5 * b.air.density_kg_per_m3 * v * v;
        let area = (std::f64::consts::PI * 125.0 / 6.0_f64).powf(2.0 / 3.0);
        let f = b.forces;
        assert!(close(f.lift_n, 0.4 * q * area, 1e-12), "{f:?}");
        assert!(close(f.drag_n, 0.1 * q * area, 1e-12), "{f:?}");
        assert!(close(f.net_lift_n, s.net_lift_n + f.lift_n, 1e-12));
        assert!(close(f.tension_n, f.net_lift_n.hypot(f.drag_n), 1e-12));
        let alpha = f.trim_alpha_deg.expect("a body's trim");
        assert!((alpha - 5.0).abs() < 1e-8, "{alpha}");
        assert_eq!(s.trim_alpha_deg, None);
    }
}

#[test]
fn a_kite_balloon_holds_its_altitude_where_the_sphere_is_blown_down() {
    let at = |v: &str, body: &[&str]| {
        let doc = json(
            &[
                &[
                    "profile",
                    "--length-m",
                    "1000",
                    "--json",
                    "--wind-speed-m-per-s",
                    v,
                ][..],
                body,
            ]
            .concat(),
        );
        doc["summary"].clone()
    };
    let calm = (at("1", &[]), at("1", &["--body", KITE]));
    assert!((num(&calm.0, "altitude_m") - num(&calm.1, "altitude_m")).abs() < 5.0);
    let sphere = at("8", &[]);
    for body in [&["--body", KITE][..], &["--config", KITE_TOML][..]] {
        let kite = at("8", body);
        assert!(
            num(&kite, "altitude_m") > num(&sphere, "altitude_m") + 300.0,
            "{kite} vs {sphere}"
        );
        assert!(num(&kite, "drift_m") < num(&sphere, "drift_m"));
        assert!(num(&kite, "lift_n") > 500.0);
        let alpha = num(&kite, "trim_alpha_deg");
        assert!((-10.0..=30.0).contains(&alpha) && alpha == num(&kite, "pitch_deg"));
    }
}

#[test]
fn a_body_that_dives_in_strong_wind_has_no_stable_trim_everywhere() {
    let dir = scratch("body-dives");
    let toml = diving_body(&dir);
    let t = toml.to_str().unwrap();
    // the ascent stops where the trim is lost, lower than the sphere's top
    let doc = json(&[
        "ascent",
        "--json",
        "--config",
        t,
        "--wind-speed-m-per-s",
        "5",
    ]);
    let s = &doc["summary"];
    assert_eq!(s["limit"], "no_stable_trim", "{s}");
    let top = num(s, "max_altitude_m");
    let sphere = json(&["ascent", "--json", "--wind-speed-m-per-s", "5"]);
    assert!(top < num(&sphere["summary"], "max_altitude_m") - 100.0);
    let config = aerostat::config::Overrides {
        config_file: Some(toml.clone()),
        ..Default::default()
    }
    .with("wind_speed_m_per_s", 5.0)
    .and_then(|o| o.resolve())
    .unwrap();
    let model = Model::new(&config).unwrap();
    assert!(model.trim_at(top - 0.01).unwrap().is_some());
    assert!(matches!(
        model.trim_at(top + 0.01),
        Err(aerostat::Error::NoStableTrim { .. })
    ));
    // the stepped ascent stops there too
    let stepped = json(&[
        "ascent",
        "--json",
        "--config",
        t,
        "--wind-speed-m-per-s",
        "5",
        "--method",
        "segments",
    ]);
    assert_eq!(stepped["summary"]["limit"], "no_stable_trim");
    assert!((num(&stepped["summary"], "max_altitude_m") - top).abs() < 0.05);
    // no trim at the ground: a clear error, exit 2
    let (code, _, stderr) = run(&[
        "profile",
        "--config",
        t,
        "--wind-speed-m-per-s",
        "12",
        "--length-m",
        "300",
    ]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("no_stable_trim") && stderr.contains("[-20, 20]"),
        "{stderr}"
    );
    // envelope rows: the status, never a number
    let out = dir.join("envelope.csv");
    let (code, _, stderr) = run(&[
        "envelope",
        "--config",
        t,
        "--l-m",
        "300",
        "--wind-m-per-s",
        "1,4,8,12",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(code == 0 || code == 1, "{stderr}");
    let text = std::fs::read_to_string(&out).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert!(
        rows[0].ends_with("trim_alpha_deg,lift_n,drag_n"),
        "{}",
        rows[0]
    );
    assert!(rows[1].starts_with("1.0,free,"));
    assert!(rows[4].starts_with("12.0,no_stable_trim,,"), "{}", rows[4]);
    // beyond L_max the body does not lie grounded at H_max: it has lost its trim
    let (code, doc, stderr) = run(&[
        "envelope",
        "--config",
        t,
        "--l-m",
        "1500",
        "--wind-m-per-s",
        "5",
        "--json",
    ]);
    // the one speed asked is not flown: an error (exit 2, no document) that says why
    assert_eq!(code, 2, "{stderr}");
    assert!(doc.is_null(), "{doc}");
    assert!(
        stderr.contains("no wind speed could be solved")
            && stderr.contains("at 5 m/s: no_stable_trim"),
        "{stderr}"
    );
    // database cells: the 4 m balloon has no trim at the ground in 12 m/s, the larger ones
    // (more buoyancy against their drag) fly
    let db = dir.join("dives.parquet");
    let (code, _, stderr) = run(&[
        "build",
        "--config",
        t,
        "--wind-speed-m-per-s",
        "12",
        "--d-min-m",
        "4",
        "--d-max-m",
        "8",
        "--d-step-m",
        "2",
        "--length-samples",
        "4",
        "-o",
        db.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let file = std::fs::File::open(&db).unwrap();
    let reader = parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder::try_new(file)
        .unwrap()
        .build()
        .unwrap();
    let mut statuses = Vec::new();
    for batch in reader {
        let batch = batch.unwrap();
        let col = batch.column_by_name("status").expect("a status column");
        let col = col
            .as_any()
            .downcast_ref::<arrow_array::StringArray>()
            .expect("status as strings");
        statuses.extend(col.iter().map(|s| s.unwrap_or("").to_owned()));
    }
    assert!(
        statuses.iter().any(|s| s == "no_stable_trim"),
        "{statuses:?}"
    );
    assert!(statuses.iter().any(|s| s == "ok"), "{statuses:?}");
    assert!(
        statuses.iter().all(|s| s == "ok" || s == "no_stable_trim"),
        "{statuses:?}"
    );
}

#[test]
fn a_body_has_its_database_and_inverse_design() {
    let dir = scratch("body-database");
    let db = dir.join("kite.parquet");
    let d = db.to_str().unwrap();
    let (code, _, stderr) = run(&[
        "build",
        "--config",
        KITE_TOML,
        "--d-min-m",
        "4",
        "--d-max-m",
        "6",
        "--d-step-m",
        "0.5",
        "--length-samples",
        "24",
        "-o",
        d,
    ]);
    assert_eq!(code, 0, "{stderr}");
    let answer = json(&[
        "query", "--db", d, "--config", KITE_TOML, "--x-m", "300", "--h-m", "900", "--json",
    ]);
    assert_eq!(answer["status"], "exact", "{answer}");
    let a = answer["solutions"][0].clone();
    let (dm, lm) = (num(&a, "diameter_m"), num(&a, "tether_length_m"));
    let p = json(&[
        "profile",
        "--config",
        KITE_TOML,
        "--diameter-m",
        &dm.to_string(),
        "--length-m",
        &lm.to_string(),
        "--json",
    ]);
    let s = &p["summary"];
    assert!((num(s, "altitude_m") - 900.0).abs() < 1e-3, "{s}");
    assert!((num(s, "drift_m") - 300.0).abs() < 1e-3, "{s}");
    assert!(s["trim_alpha_deg"].is_number());
    // the sphere's question of a body's database is refused, naming the body
    let (code, _, stderr) = run(&["query", "--db", d, "--x-m", "300", "--h-m", "900"]);
    assert_ne!(code, 0);
    assert!(stderr.contains("body.shape"), "{stderr}");
}

#[test]
fn bad_tables_are_refused_naming_the_file_row_and_field() {
    let dir = scratch("body-bad");
    let case = |name: &str, text: &str, says: &str| {
        let f = dir.join(name);
        std::fs::write(&f, text).unwrap();
        let (code, _, stderr) = run(&["ascent", "--body", f.to_str().unwrap()]);
        assert_eq!(code, 2, "{name}: {stderr}");
        assert!(
            stderr.contains(name) && stderr.contains(says),
            "{name}: {stderr}"
        );
    };
    case(
        "decreasing.csv",
        "alpha_deg,lift_coefficient,moment_coefficient\n0,0,0.1\n-5,0,-0.1\n",
        "row 2: body.alpha_deg = -5 is invalid",
    );
    case(
        "text.csv",
        "alpha_deg,lift_coefficient,moment_coefficient\n0,zero,0.1\n5,0,-0.1\n",
        "row 1: lift_coefficient = \"zero\" is not a number",
    );
    case(
        "nocolumn.csv",
        "alpha_deg,lift_coefficient\n0,0\n",
        "no column moment_coefficient",
    );
    case(
        "onerow.csv",
        "alpha_deg,lift_coefficient,moment_coefficient\n0,0,0.1\n",
        "at least 2",
    );
    let (code, _, stderr) = run(&["ascent", "--body", "no/such/table.csv"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("no/such/table.csv"), "{stderr}");
    let toml = dir.join("sphere-with-table.toml");
    std::fs::write(&toml, "[body]\nalpha_deg = [0, 1]\n").unwrap();
    let (code, _, stderr) = run(&["ascent", "--config", toml.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(stderr.contains("shape = \"table\""), "{stderr}");
}

#[test]
fn plot_trim_draws_a_body_and_refuses_the_sphere() {
    let dir = scratch("body-plot");
    let out = dir.join("trim.svg");
    let (code, _, stderr) = run(&[
        "plot",
        "trim",
        "--config",
        KITE_TOML,
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(svg.contains("Trim angle") && svg.contains("Pitching moment"));
    let (code, _, stderr) = run(&["plot", "trim", "-o", out.to_str().unwrap()]);
    assert_ne!(code, 0);
    assert!(stderr.contains("--body"), "{stderr}");
}

#[test]
fn a_profile_without_trim_is_a_no_stable_trim_row_of_a_climate() {
    let dir = scratch("body-climate");
    let toml = diving_body(&dir);
    let set = dir.join("profiles");
    std::fs::create_dir_all(&set).unwrap();
    std::fs::write(
        set.join("a-calm.csv"),
        "height_m,speed_m_per_s\n0,1\n2000,3\n",
    )
    .unwrap();
    std::fs::write(
        set.join("b-gale.csv"),
        "height_m,speed_m_per_s\n0,14\n2000,20\n",
    )
    .unwrap();
    let doc = json(&[
        "climate",
        "--config",
        toml.to_str().unwrap(),
        "--profiles",
        set.to_str().unwrap(),
        "--d-m",
        "5",
        "--l-m",
        "300",
        "--json",
    ]);
    let rows = doc["rows"].as_array().expect("rows");
    assert_eq!(rows[0]["status"], "free", "{}", rows[0]);
    assert_eq!(rows[1]["status"], "no_stable_trim", "{}", rows[1]);
    assert!(rows[1]["altitude_m"].is_null());
}

/// The three tether models cross-check for a body as for the sphere: the segments, the
/// continuum and the finite elements under the same trimmed balloon forces.
#[test]
fn the_three_tether_models_agree_for_a_kite_balloon() {
    let doc = json(&[
        "verify",
        "--length-m",
        "800",
        "--config",
        KITE_TOML,
        "--wind-speed-m-per-s",
        "6",
        "--json",
    ]);
    assert!(num(&doc, "max_shape_gap_m") < 0.1, "{doc}");
    assert!(num(&doc, "max_tension_gap_percent") < 0.01, "{doc}");
    // and the body matters: the sphere's tether at the same length is elsewhere
    let sphere = json(&[
        "verify",
        "--length-m",
        "800",
        "--wind-speed-m-per-s",
        "6",
        "--json",
    ]);
    let altitude = |d: &Value| num(&d["methods"]["continuous"], "altitude_m");
    // the kite's lift carries it well above the sphere (738 m against 482 m)
    assert!(
        altitude(&doc) > altitude(&sphere) + 50.0,
        "kite {} m, sphere {} m",
        altitude(&doc),
        altitude(&sphere)
    );
}

/// What `aerostat config` writes (a starting point for --config) reads back as the same design:
/// a body's rows with their file and checksum, a measured wind's levels with their file and
/// [wind.source].
#[test]
fn the_parameters_aerostat_config_writes_read_back() {
    let dir = scratch("body-config");
    for flags in [
        &["--config", KITE_TOML][..],
        &["--wind-profile", "tests/fixtures/wind-turning.csv"][..],
    ] {
        let out = aerostat()
            .arg("config")
            .args(flags)
            .output()
            .expect("aerostat runs");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let toml = dir.join("written.toml");
        std::fs::write(&toml, &out.stdout).unwrap();
        let direct = json(&[&["ascent", "--json"][..], flags].concat());
        let again = json(&["ascent", "--json", "--config", toml.to_str().unwrap()]);
        assert_eq!(
            direct["summary"]["max_altitude_m"],
            again["summary"]["max_altitude_m"]
        );
        assert_eq!(direct["path"], again["path"], "{flags:?}");
    }
}

/// A kite-balloon's lift in the wind carries more tether than its buoyancy alone: it flies
/// above the no-wind maximum altitude (the sphere's bound on H_max, not a body's), up to where
/// the anchor's vertical force vanishes; the stepped ascent of the segment method agrees (in
/// L_max to its step's conditioning, as for the sphere: 5 m of 1510 m at 8 m/s).
#[test]
fn a_kite_balloon_in_wind_flies_above_its_no_wind_maximum() {
    let args = [
        "ascent",
        "--json",
        "--body",
        KITE,
        "--wind-speed-m-per-s",
        "8",
    ];
    let doc = json(&args);
    let s = &doc["summary"];
    assert_eq!(s["limit"], "tether_on_ground", "{s}");
    assert!(
        num(s, "max_altitude_m") > num(s, "no_wind_max_altitude_m") + 200.0,
        "{s}"
    );
    let stepped = json(&[&args[..], &["--method", "segments"]].concat());
    let t = &stepped["summary"];
    assert!(
        (num(s, "max_altitude_m") - num(t, "max_altitude_m")).abs() < 1.0,
        "{s} {t}"
    );
    assert!(
        (num(s, "max_length_m") - num(t, "max_length_m")).abs() / num(s, "max_length_m") < 5e-3
    );
}

/// A small kite-balloon touches down low: its H_max is the first touchdown, the one paying out
/// tether reaches — as the stepped ascent, which climbs from the ground, finds. Above it there
/// is no equilibrium at all (measured to 2 km: the tether marched down from a higher balloon
/// goes flat ever higher above the ground, its lift's growth with the wind never carrying the
/// longer tether), so nothing higher up is reachable either.
#[test]
fn a_kite_balloon_whose_path_folds_stops_at_its_first_touchdown() {
    let args = ["ascent", "--json", "--body", KITE, "--diameter-m", "2.75"];
    let continuous = json(&args);
    let stepped = json(&[&args[..], &["--method", "segments"]].concat());
    let (c, s) = (&continuous["summary"], &stepped["summary"]);
    assert!(num(c, "max_altitude_m") < 200.0, "{c}");
    assert!(
        (num(c, "max_altitude_m") - num(s, "max_altitude_m")).abs() < 0.1,
        "{c} {s}"
    );
    assert_eq!(c["limit"], "tether_on_ground");
    // and the fold itself: no equilibrium just above H_max, one again higher up
    let config = aerostat::config::Overrides {
        body: Some(KITE.into()),
        ..Default::default()
    }
    .with("diameter_m", 2.75)
    .and_then(|o| o.resolve())
    .unwrap();
    let model = Model::new(&config).unwrap();
    let top = num(c, "max_altitude_m");
    // a march that answers (an error is neither answer)
    let flies = |h: f64| match aerostat::tether::march_continuous(&model, h, 0.0) {
        Ok(m) => m.grounded().is_some(),
        Err(e) => panic!("at {h} m: {e}"),
    };
    assert!(flies(top - 1.0) && !flies(top + 1.0), "H_max {top} m");
    let again = (1..400)
        .map(|k| top + 5.0 * f64::from(k))
        .find(|&h| flies(h));
    assert_eq!(
        again, None,
        "an equilibrium above the first touchdown at {top} m"
    );
}

/// A lifting body in a wind that turns with height flies the 3-D march trimmed at its own
/// wind: the segment and continuous methods agree on its place (to their O(K) error), it is
/// carried out of the plane as the sphere is, and its lift holds it ~100 m above the sphere.
#[test]
fn a_kite_balloon_in_a_turning_wind_flies_in_three_dimensions() {
    let at = |extra: &[&str]| {
        let doc = json(
            &[
                &[
                    "profile",
                    "--veer-deg-per-km",
                    "60",
                    "--length-m",
                    "1000",
                    "--json",
                ][..],
                extra,
            ]
            .concat(),
        );
        doc["summary"].clone()
    };
    let (c, s) = (
        at(&["--body", KITE]),
        at(&["--body", KITE, "--method", "segments"]),
    );
    for key in ["altitude_m", "east_m", "north_m"] {
        assert!((num(&c, key) - num(&s, key)).abs() < 0.05, "{key}: {c} {s}");
    }
    assert!(c["trim_alpha_deg"].is_number(), "{c}");
    assert!(
        num(&c, "north_m") < -100.0,
        "carried south by the veer: {c}"
    );
    let sphere = at(&[]);
    assert!(
        num(&c, "altitude_m") > num(&sphere, "altitude_m") + 50.0,
        "kite {c}, sphere {sphere}"
    );
    // the same body in the unturned wind stays in its plane
    let planar = json(&["profile", "--body", KITE, "--length-m", "1000", "--json"]);
    assert_eq!(num(&planar["summary"], "north_m"), 0.0);
}

/// A lifting body's availability design: the answer's climate (by `climate`, each profile
/// solved afresh) meets the target, and a balloon 5 cm smaller misses it at every length of a
/// 50 m grid.
#[test]
fn a_kite_balloon_s_availability_design_is_met_and_minimal() {
    let set = "tests/fixtures/climate/igra2-station.txt";
    let req = ["--min-altitude-m", "1000", "--max-stress-pa", "200e6"];
    let doc = json(
        &[
            &[
                "design",
                "--profiles",
                set,
                "--availability",
                "0.8",
                "--body",
                KITE,
                "--json",
            ][..],
            &req,
        ]
        .concat(),
    );
    assert_eq!(doc["status"], "feasible", "{doc}");
    let (d, l) = (
        num(&doc["design"], "diameter_m"),
        num(&doc["design"], "tether_length_m"),
    );
    let availability = |d: f64, l: f64| {
        let c = json(
            &[
                &[
                    "climate",
                    "--profiles",
                    set,
                    "--body",
                    KITE,
                    "--d-m",
                    &d.to_string(),
                    "--l-m",
                    &l.to_string(),
                    "--json",
                ][..],
                &req,
            ]
            .concat(),
        );
        num(&c["summary"], "availability")
    };
    assert!(availability(d, l) >= 0.8);
    for k in 1..=60 {
        let l = 50.0 * f64::from(k);
        let a = availability(d - 0.05, l);
        assert!(a < 0.8, "D = {} m, L = {l} m reaches {a}", d - 0.05);
    }
    // and the body matters: the sphere's answer is another balloon
    let sphere = json(
        &[
            &[
                "design",
                "--profiles",
                set,
                "--availability",
                "0.8",
                "--json",
            ][..],
            &req,
        ]
        .concat(),
    );
    assert!(
        (num(&sphere["design"], "diameter_m") - d).abs() > 0.05,
        "{sphere}"
    );
}
