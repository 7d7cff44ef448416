//! `aerostat serve`: every endpoint answers with the CLI's `--json` for the same flags, bad input
//! is a 400 with the CLI's message, an oversized body a 413, and the server listens on loopback
//! only. The server is the real binary; the client a few lines of HTTP/1.1 over a TcpStream.

mod common;

use common::server::{get_json, post_multipart, request, request_to, serve};

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Command, Stdio};

/// The CLI's `--json` for `args`.
fn cli_json(args: &[&str]) -> serde_json::Value {
    let out = Command::new(assert_cmd::cargo::cargo_bin("aerostat"))
        .args(args)
        .arg("--json")
        .output()
        .unwrap();
    assert!(
        out.status.code().unwrap() <= 1,
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// The CLI's error message for `args` (after "error: ").
fn cli_error(args: &[&str]) -> String {
    let out = Command::new(assert_cmd::cargo::cargo_bin("aerostat"))
        .args(args)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    err.trim().trim_start_matches("error: ").to_owned()
}

#[test]
fn every_endpoint_answers_as_the_cli() {
    let db = common::build_small_db("serve");
    let dbs = db.to_str().unwrap();
    // seed databases in the folder the CLI run below caches them in (`data/` beside the db)
    let s = serve(&db, &["--seed-cache", "data"]);
    let cases: [(&str, Vec<&str>); 6] = [
        (
            "/api/ascent?diameter_m=6&wind_speed_m_per_s=4",
            vec!["ascent", "--diameter-m", "6", "--wind-speed-m-per-s", "4"],
        ),
        (
            "/api/profile?length_m=1000&method=segments&nearest_step",
            vec![
                "profile",
                "--length-m",
                "1000",
                "--method",
                "segments",
                "--nearest-step",
            ],
        ),
        (
            "/api/verify?length_m=800&elements=20",
            vec!["verify", "--length-m", "800", "--elements", "20"],
        ),
        (
            "/api/envelope?d_m=8.4164&l_m=6027.86&wind_m_per_s=1%3A8&samples=5",
            vec![
                "envelope",
                "--d-m",
                "8.4164",
                "--l-m",
                "6027.86",
                "--wind-m-per-s",
                "1:8",
                "--samples",
                "5",
            ],
        ),
        (
            "/api/query?x_m=2000&h_m=1500&metric=relative",
            vec![
                "query", "--x-m", "2000", "--h-m", "1500", "--metric", "relative", "--db", dbs,
            ],
        ),
        (
            "/api/query?d_m=6&l_m=2000",
            vec!["query", "--d-m", "6", "--l-m", "2000", "--db", dbs],
        ),
    ];
    for (target, args) in cases {
        let (status, doc) = get_json(s.port, target);
        assert_eq!(status, 200, "{target}: {doc}");
        assert_eq!(doc, cli_json(&args), "{target}");
    }
    // a robust design: its wind database is built once, in the server's --seed-cache, and read
    // by the CLI from there
    let (status, doc) = get_json(
        s.port,
        "/api/design?wind_m_per_s=2%3A4&min_altitude_m=3000&max_drift_m=4500",
    );
    assert_eq!(status, 200, "{doc}");
    let out = Command::new(assert_cmd::cargo::cargo_bin("aerostat"))
        .args([
            "design",
            "--wind-m-per-s",
            "2:4",
            "--min-altitude-m",
            "3000",
        ])
        .args(["--max-drift-m", "4500", "--json"])
        .current_dir(db.parent().unwrap())
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        doc,
        serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap()
    );
    assert_eq!(doc["status"], "feasible");
    // a batch: the body is the target list
    let targets = "id,drift_m,altitude_m,diameter_m\na,4000,4000,\nb,x,900,\nc,,3000,7\n";
    let (status, _, body) = request(
        s.port,
        "POST",
        "/api/batch?max_stress_pa=90e6",
        targets.as_bytes(),
    );
    assert_eq!(status, 200);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("t.csv");
    std::fs::write(&path, targets).unwrap();
    let out = Command::new(assert_cmd::cargo::cargo_bin("aerostat"))
        .args([
            "batch",
            path.to_str().unwrap(),
            "--max-stress-pa",
            "90e6",
            "--db",
            dbs,
            "--json",
        ])
        .output()
        .unwrap();
    let cli: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        serde_json::from_slice::<serde_json::Value>(&body).unwrap(),
        cli
    );
    assert_eq!(cli.as_array().unwrap().len(), 3);
    // a measured wind profile as the body of a model request
    let wind = "height_m,speed_m_per_s\n0,1.5\n500,4\n2000,6.5\n";
    let wind_file = dir.path().join("wind.csv");
    std::fs::write(&wind_file, wind).unwrap();
    let (status, _, body) = request(s.port, "POST", "/api/ascent?diameter_m=7", wind.as_bytes());
    assert_eq!(status, 200);
    let served: serde_json::Value = serde_json::from_slice(&body).unwrap();
    let cli = cli_json(&[
        "ascent",
        "--diameter-m",
        "7",
        "--wind-profile",
        wind_file.to_str().unwrap(),
    ]);
    assert_eq!(served["path"], cli["path"]);
    assert_eq!(
        served["summary"]["max_altitude_m"],
        cli["summary"]["max_altitude_m"]
    );
    // a figure
    let (status, content_type, svg) =
        request(s.port, "GET", "/api/plot/query?x_m=4000&h_m=4000", b"");
    assert_eq!(
        (status, content_type.as_str()),
        (200, "image/svg+xml"),
        "{}",
        String::from_utf8_lossy(&svg)
    );
    assert!(String::from_utf8(svg).unwrap().contains("<svg"));
    let (status, content_type, png) = request(s.port, "GET", "/api/plot/ascent?format=png", b"");
    assert_eq!((status, content_type.as_str()), (200, "image/png"));
    assert_eq!(&png[1..4], b"PNG");
    // every uploaded body and drawn figure was removed once answered
    let left: Vec<_> = std::fs::read_dir(s.tmp.path())
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .collect();
    assert!(left.is_empty(), "{left:?}");
}

#[test]
fn a_site_s_profiles_posted_answer_as_the_cli() {
    let db = common::build_small_db("serve-climate");
    let s = serve(&db, &[]);
    let fixture = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/climate/igra2-station.txt");
    let igra = std::fs::read(&fixture).unwrap();
    let path = fixture.to_str().unwrap();
    let (status, _, body) = request(
        s.port,
        "POST",
        "/api/climate?d_m=6&l_m=1500&min_altitude_m=1200",
        &igra,
    );
    assert_eq!(status, 200, "{}", String::from_utf8_lossy(&body));
    let doc: serde_json::Value = serde_json::from_slice(&body).unwrap();
    let cli = cli_json(&[
        "climate",
        "--profiles",
        path,
        "--d-m",
        "6",
        "--l-m",
        "1500",
        "--min-altitude-m",
        "1200",
    ]);
    // the same rows and summary; the design names the server's copy of the set, never shown
    assert_eq!(doc["rows"], cli["rows"]);
    assert_eq!(doc["summary"], cli["summary"]);
    assert!(
        !doc["design"]["profiles"]
            .as_str()
            .unwrap()
            .contains("aerostat-serve"),
        "{}",
        doc["design"]
    );
    let (status, _, body) = request(
        s.port,
        "POST",
        "/api/design?availability=0.8&min_altitude_m=1000&max_stress_pa=2e8",
        &igra,
    );
    assert_eq!(status, 200, "{}", String::from_utf8_lossy(&body));
    let doc: serde_json::Value = serde_json::from_slice(&body).unwrap();
    let cli = cli_json(&[
        "design",
        "--profiles",
        path,
        "--availability",
        "0.8",
        "--min-altitude-m",
        "1000",
        "--max-stress-pa",
        "2e8",
    ]);
    assert_eq!(doc["design"], cli["design"]);
    assert_eq!(doc["availability"], cli["availability"]);
    // the long table as Parquet bytes (PAR1): the rows of its CSV, by the CLI
    let long =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/climate/long.csv");
    let parquet = common::parquet::long_table_of_csv(&std::fs::read_to_string(&long).unwrap());
    assert!(parquet.starts_with(b"PAR1"));
    let (status, _, body) = request(
        s.port,
        "POST",
        "/api/climate?d_m=6&l_m=1500&ground_altitude_m=357",
        &parquet,
    );
    assert_eq!(status, 200, "{}", String::from_utf8_lossy(&body));
    let posted: serde_json::Value = serde_json::from_slice(&body).unwrap();
    let cli = cli_json(&[
        "climate",
        "--profiles",
        long.to_str().unwrap(),
        "--ground-altitude-m",
        "357",
        "--d-m",
        "6",
        "--l-m",
        "1500",
    ]);
    assert!(posted["rows"].as_array().unwrap().len() >= 20);
    assert_eq!(posted["rows"], cli["rows"]);
    assert_eq!(posted["summary"], cli["summary"]);
    for target in [
        "/api/plot/windrose?height_m=300",
        "/api/plot/climate?d_m=6&l_m=1500",
    ] {
        let (status, content_type, body) = request(s.port, "POST", target, &igra);
        assert_eq!(status, 200, "{target}: {}", String::from_utf8_lossy(&body));
        assert_eq!(content_type, "image/svg+xml");
    }
    // without a body: what to send
    let (status, doc) = get_json(s.port, "/api/climate?d_m=6&l_m=1500");
    assert_eq!(status, 400);
    assert!(
        doc["error"]
            .as_str()
            .unwrap()
            .contains("as the request's body"),
        "{doc}"
    );
}

#[test]
fn bad_input_is_a_400_with_the_cli_message() {
    let db = common::build_small_db("serve-errors");
    let s = serve(&db, &["--max-body-bytes", "1000"]);
    for (target, args) in [
        (
            "/api/profile?length_m=5000",
            vec!["profile", "--length-m", "5000"],
        ),
        (
            "/api/ascent?diameter_m=-1",
            vec!["ascent", "--diameter-m", "-1"],
        ),
        (
            "/api/envelope?l_m=1000&wind_m_per_s=8%3A1",
            vec!["envelope", "--l-m", "1000", "--wind-m-per-s", "8:1"],
        ),
    ] {
        let (status, doc) = get_json(s.port, target);
        assert_eq!(status, 400, "{target}");
        assert_eq!(doc["error"], cli_error(&args).as_str(), "{target}");
    }
    for (target, part) in [
        ("/api/ascent?diamter_m=5", "diamter_m is not a parameter"),
        (
            "/api/profile?length_m=100&out=/tmp/x.csv",
            "out cannot be given",
        ),
        ("/api/ascent?config=/etc/passwd", "config cannot be given"),
        ("/api/query?x_m=1&h_m=1&db=/etc", "db cannot be given"),
        ("/api/plot/map?format=gif", "format = \"gif\""),
        ("/api/ascent?--x=1", "query parameter"),
    ] {
        let (status, doc) = get_json(s.port, target);
        assert_eq!(status, 400, "{target}");
        assert!(
            doc["error"].as_str().unwrap().contains(part),
            "{target}: {doc}"
        );
    }
    let (status, doc) = get_json(s.port, "/api/query?x_m=4000&h_m=4000&max_diameter_m=2");
    assert_eq!(status, 422);
    assert!(doc["error"]
        .as_str()
        .unwrap()
        .starts_with("no feasible design"));
    let (status, _, body) = request(s.port, "POST", "/api/batch", &vec![b'x'; 5000]);
    assert_eq!(status, 413);
    assert!(String::from_utf8(body).unwrap().contains("at most 1000"));
    let (status, _, _) = request(s.port, "GET", "/nowhere", b"");
    assert_eq!(status, 404);
    // an endpoint that does not exist is a 404 too (README), naming the ones that do
    let (status, doc) = get_json(s.port, "/api/nothing");
    assert_eq!(status, 404);
    assert!(doc["error"]
        .as_str()
        .unwrap()
        .contains("no endpoint /api/nothing"));
    // the server still answers after all that
    let (status, _) = get_json(s.port, "/api/profile?length_m=100");
    assert_eq!(status, 200);
}

#[test]
fn the_server_listens_on_loopback_only() {
    let db = common::build_small_db("serve-loopback");
    let s = serve(&db, &[]);
    // /proc/net/tcp: the listening socket's local address is 127.0.0.1 (0100007F)
    let table = std::fs::read_to_string("/proc/net/tcp").unwrap();
    let port = format!(":{:04X}", s.port);
    let listening: Vec<&str> = table
        .lines()
        .filter(|l| {
            let f: Vec<&str> = l.split_whitespace().collect();
            f.len() > 3 && f[1].ends_with(&port) && f[3] == "0A"
        })
        .collect();
    assert_eq!(listening.len(), 1, "{table}");
    assert!(listening[0]
        .split_whitespace()
        .nth(1)
        .unwrap()
        .starts_with("0100007F:"));
    let (status, content_type, page) = request(s.port, "GET", "/", b"");
    assert_eq!(
        (status, content_type.as_str()),
        (200, "text/html; charset=utf-8")
    );
    assert!(String::from_utf8(page).unwrap().contains("/api/"));
}

#[test]
fn another_interface_is_warned_about() {
    let out = Command::new(assert_cmd::cargo::cargo_bin("aerostat"))
        .args([
            "serve",
            "--host",
            "0.0.0.0",
            "--port",
            "0",
            "--time-limit-s",
            "0",
        ])
        .output()
        .unwrap();
    // a bad flag stops it before it listens; the warning is for a valid start only
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--time-limit-s") && err.contains("must be within (0, 86400] s"),
        "{err}"
    );
    let mut child = Command::new(assert_cmd::cargo::cargo_bin("aerostat"))
        .args(["serve", "--host", "0.0.0.0", "--port", "0"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stderr.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    child.kill().ok();
    child.wait().ok();
    assert!(line.contains("WARNING: listening on 0.0.0.0"), "{line}");
}

#[test]
fn the_page_and_its_helpers() {
    let db = common::build_small_db("serve-page");
    let dbs = db.to_str().unwrap();
    let s = serve(&db, &[]);
    // the page and its assets, embedded, with nothing fetched from elsewhere
    for (path, kind) in [
        ("/", "text/html"),
        ("/page.js", "text/javascript"),
        ("/charts.js", "text/javascript"),
        ("/map.js", "text/javascript"),
        ("/exports.js", "text/javascript"),
        ("/page.css", "text/css"),
        ("/api.html", "text/html"),
    ] {
        let (status, content_type, body) = request(s.port, "GET", path, b"");
        assert_eq!(status, 200, "{path}");
        assert!(content_type.starts_with(kind), "{path}: {content_type}");
        let text = String::from_utf8(body).unwrap();
        let external: Vec<&str> = text
            .match_indices("http")
            .map(|(i, _)| &text[i..(i + 40).min(text.len())])
            .filter(|t| !t.starts_with("http://www.w3.org/2000/svg"))
            .collect();
        assert!(external.is_empty(), "{path} refers elsewhere: {external:?}");
    }
    let (_, _, html) = request(s.port, "GET", "/", b"");
    let html = String::from_utf8(html).unwrap();
    assert!(html.contains(r#"src="/page.js""#));
    // every script the page loads is served
    for src in html.split(r#"<script src=""#).skip(1) {
        let path = src.split('"').next().unwrap();
        let (status, content_type, _) = request(s.port, "GET", path, b"");
        assert_eq!(status, 200, "{path}");
        assert!(content_type.starts_with("text/javascript"), "{path}");
    }

    // /api/flags: exactly the design flags `aerostat ascent --help` lists, with their defaults
    let (status, flags) = get_json(s.port, "/api/flags");
    assert_eq!(status, 200);
    let flags = flags.as_array().unwrap();
    let help = Command::new(assert_cmd::cargo::cargo_bin("aerostat"))
        .args(["ascent", "--help"])
        .output()
        .unwrap();
    let help = String::from_utf8(help.stdout).unwrap();
    let mut listed: Vec<String> = help
        .lines()
        .map(str::trim_start)
        .filter(|l| l.starts_with('-'))
        .filter_map(|l| l.split_whitespace().find(|w| w.starts_with("--")))
        .map(|w| w.trim_end_matches(',').to_owned())
        .filter(|f| {
            ![
                "--out",
                "--json",
                "--help",
                "--config",
                "--wind-profile",
                "--body",
            ]
            .contains(&f.as_str())
        })
        .collect();
    let mut served: Vec<String> = flags
        .iter()
        .map(|f| f["flag"].as_str().unwrap().to_owned())
        .collect();
    listed.sort();
    served.sort();
    assert_eq!(served, listed);
    // each flag's table is the configuration table it sets: the page's panel groups by it
    for f in flags {
        let table = f["table"]
            .as_str()
            .unwrap_or_else(|| panic!("no table: {f}"));
        if let Some(field) = f["config_field"].as_str() {
            assert_eq!(field.split('.').next(), Some(table), "{f}");
        }
        let known = ["balloon", "tether", "wind", "site", "numerics", "model"];
        assert!(known.contains(&table), "{f}");
    }
    let default = |name: &str| {
        flags
            .iter()
            .find(|f| f["name"] == name)
            .and_then(|f| f["default"].as_str())
            .unwrap_or_else(|| panic!("{name} has no default"))
            .to_owned()
    };
    for (name, want) in [
        ("diameter_m", "5"),
        ("wind_speed_m_per_s", "3"),
        ("tether_density_kg_per_m3", "970"),
        ("elastic_modulus_pa", "9.5e10"),
        ("model", "hatasim"),
        ("method", "continuous"),
    ] {
        assert_eq!(default(name), want, "{name}");
    }
    for f in flags
        .iter()
        .filter(|f| f["choices"].as_array().unwrap().is_empty())
    {
        let d = f["default"].as_str().unwrap_or_else(|| panic!("{f}"));
        assert!(d.parse::<f64>().is_ok(), "{f}");
    }

    // /api/map: the database's grid, and isolines of the targets that pass through the answer
    // (targets an exact design meets: those of D = 6 m, L = 1500 m)
    let design = cli_json(&["query", "--d-m", "6", "--l-m", "1500", "--db", dbs]);
    let (tx, th) = (
        design["solutions"][0]["drift_m"].as_f64().unwrap(),
        design["solutions"][0]["altitude_m"].as_f64().unwrap(),
    );
    let (status, map) = get_json(s.port, &format!("/api/map?x_m={tx}&h_m={th}"));
    assert_eq!(status, 200, "{map}");
    let d: Vec<f64> = serde_json::from_value(map["diameters_m"].clone()).unwrap();
    let nu = map["length_fractions"].as_array().unwrap().len();
    for key in ["tether_length_m", "drift_m", "altitude_m"] {
        let grid = map[key].as_array().unwrap();
        assert_eq!(grid.len(), d.len(), "{key}");
        assert!(
            grid.iter().all(|c| c.as_array().unwrap().len() == nu),
            "{key}"
        );
    }
    assert!(d.windows(2).all(|w| w[1] > w[0]));
    // a grid value is the model's: the forward solve at that cell's (D, L)
    let (i, j) = (d.len() / 2, nu / 2);
    let (l, h, x) = (
        map["tether_length_m"][i][j].as_f64().unwrap(),
        map["altitude_m"][i][j].as_f64().unwrap(),
        map["drift_m"][i][j].as_f64().unwrap(),
    );
    let forward = cli_json(&[
        "query",
        "--d-m",
        &d[i].to_string(),
        "--l-m",
        &l.to_string(),
        "--db",
        dbs,
    ]);
    // (the database agrees with the model to 1e-7, tests/database.rs; the map sends its cells
    // unrounded)
    let h_model = forward["solutions"][0]["altitude_m"].as_f64().unwrap();
    let x_model = forward["solutions"][0]["drift_m"].as_f64().unwrap();
    assert!(
        (h - h_model).abs() < 1e-7 * h,
        "H {h} on the grid, {h_model} on the model"
    );
    assert!(
        (x - x_model).abs() < 1e-7 * x.max(1.0),
        "X {x} on the grid, {x_model} on the model"
    );
    let answer = cli_json(&[
        "query",
        "--x-m",
        &tx.to_string(),
        "--h-m",
        &th.to_string(),
        "--db",
        dbs,
    ]);
    assert_eq!(answer["status"], "exact");
    let (ad, al) = (
        answer["solutions"][0]["diameter_m"].as_f64().unwrap(),
        answer["solutions"][0]["tether_length_m"].as_f64().unwrap(),
    );
    let l_top = map["max_length_m"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|v| v.as_f64())
        .fold(0.0, f64::max);
    let span = d[d.len() - 1] - d[0];
    for key in ["drift_isolines", "altitude_isolines"] {
        let nearest = map["target"][key]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|line| line.as_array().unwrap().iter())
            .map(|p| {
                let (pd, pl) = (p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
                ((pd - ad) / span).hypot((pl - al) / l_top)
            })
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest < 0.02,
            "{key} passes {nearest} (of the map) from the answer"
        );
    }
    // bad input to the helpers
    let (status, doc) = get_json(s.port, "/api/map?x_m=2000");
    assert_eq!(status, 400);
    assert!(
        doc["error"]
            .as_str()
            .unwrap()
            .contains("give both x_m and h_m"),
        "{doc}"
    );
    let (status, doc) = get_json(s.port, "/api/map?diameter_m=6");
    assert_eq!(status, 400);
    assert!(doc["error"].as_str().unwrap().contains("--d-m"), "{doc}");
}

#[test]
fn work_is_bounded_in_time() {
    let db = common::build_small_db("serve-time");
    let s = serve(&db, &["--time-limit-s", "0.001", "--workers", "1"]);
    let (status, doc) = get_json(s.port, "/api/verify?length_m=800&elements=40");
    assert_eq!(status, 503, "{doc}");
    assert!(
        doc["error"].as_str().unwrap().contains("--time-limit-s"),
        "{doc}"
    );
    // the one worker is free again for the next request
    let (status, _, _) = request(s.port, "GET", "/api/flags", b"");
    assert_eq!(status, 200);
}

// ------------------------------------------------------------------- security (issue 23)

/// (status, head, body) of a request written as `head` (the request line and headers, without
/// the blank line) and `body`.
fn raw_request(port: u16, head: &str, body: &[u8]) -> (u16, String, Vec<u8>) {
    let mut s = TcpStream::connect(("127.0.0.1", port)).unwrap();
    write!(s, "{head}\r\n\r\n").unwrap();
    s.write_all(body).ok();
    let mut raw = Vec::new();
    s.read_to_end(&mut raw).ok();
    let split = raw.windows(4).position(|w| w == b"\r\n\r\n").unwrap();
    let head = String::from_utf8_lossy(&raw[..split]).to_string();
    let status = head.split(' ').nth(1).unwrap().parse().unwrap();
    (status, head, raw[split + 4..].to_vec())
}

/// The help of `aerostat WORDS`.
fn help_of(words: &[&str]) -> String {
    let out = Command::new(assert_cmd::cargo::cargo_bin("aerostat"))
        .args(words)
        .arg("--help")
        .output()
        .unwrap();
    String::from_utf8(out.stdout).unwrap()
}

/// The switches (flags without a value) of `aerostat WORDS`, from its help, as parameter names.
fn switches(words: &[&str]) -> Vec<String> {
    help_of(words)
        .lines()
        .filter_map(|l| {
            let flag = l.trim().rsplit(", ").next()?.strip_prefix("--")?;
            (!flag.contains(' ') && !["help", "json"].contains(&flag))
                .then(|| flag.replace('-', "_"))
        })
        .collect()
}

/// The file flags of `aerostat WORDS` (long names, and the short one if any), from its help.
fn file_flags(words: &[&str]) -> Vec<(String, Option<char>)> {
    help_of(words)
        .lines()
        .filter_map(|l| {
            let l = l.trim();
            let (flags, value) = l.split_once(" <")?;
            if !["FILE", "FILE.csv", "PATH", "DIR"].contains(&value.trim_end_matches('>')) {
                return None;
            }
            let long = flags.rsplit("--").next()?.to_owned();
            let short = flags
                .strip_prefix('-')
                .and_then(|f| f.chars().next())
                .filter(|c| *c != '-');
            Some((long, short))
        })
        .collect()
}

/// Percent-encode everything but unreserved characters.
fn encode(v: &str) -> String {
    v.bytes()
        .map(|b| {
            if b.is_ascii_alphanumeric() || b"-_.~".contains(&b) {
                (b as char).to_string()
            } else {
                format!("%{b:02X}")
            }
        })
        .collect()
}

#[test]
fn no_parameter_reaches_a_file_in_any_spelling() {
    let db = common::build_small_db("serve-injection");
    let s = serve(&db, &[]);
    let dir = tempfile::tempdir().unwrap();
    let victim = dir.path().join("victim");
    std::fs::write(&victim, "SECRET-FIRST-LINE\nsecond\n").unwrap();
    let v = victim.to_str().unwrap();
    // (endpoint, the command's words, the parameters it needs, a value-taking parameter)
    let endpoints: [(&str, &[&str], &str, &str); 14] = [
        ("ascent", &["ascent"], "", "method"),
        ("map", &["plot", "map"], "", "wind_speed_m_per_s"),
        (
            "plot/query",
            &["plot", "query"],
            "x_m=4000&h_m=4000&",
            "wind_speed_m_per_s",
        ),
        (
            "plot/verify",
            &["plot", "verify"],
            "length_m=800&elements=4&",
            "elements",
        ),
        (
            "plot/envelope",
            &["plot", "envelope"],
            "l_m=1000&wind_m_per_s=1%3A3&samples=3&",
            "samples",
        ),
        (
            "plot/design",
            &["plot", "design"],
            "wind_m_per_s=2%3A3&",
            "shear_exponent",
        ),
        ("plot/trim", &["plot", "trim"], "", "height_m"),
        ("profile", &["profile"], "length_m=1000&", "method"),
        (
            "verify",
            &["verify"],
            "length_m=800&elements=4&",
            "elements",
        ),
        (
            "envelope",
            &["envelope"],
            "l_m=1000&wind_m_per_s=1%3A3&samples=3&",
            "samples",
        ),
        ("query", &["query"], "x_m=4000&h_m=4000&", "metric"),
        ("design", &["design"], "wind_m_per_s=2%3A3&", "objective"),
        ("plot/map", &["plot", "map"], "", "wind_speed_m_per_s"),
        ("plot/ascent", &["plot", "ascent"], "", "method"),
    ];
    let mut tried = 0;
    for (endpoint, words, needed, valued) in endpoints {
        let files = file_flags(words);
        assert!(files.len() >= 2, "{endpoint}: {files:?}");
        // every spelling of every file flag
        let mut spellings = Vec::new();
        for (long, short) in &files {
            spellings.extend([
                format!("--{long}={v}"),
                format!("--{long} {v}"),
                format!("--{long}"),
            ]);
            if let Some(c) = short {
                spellings.extend([format!("-{c}{v}"), format!("-{c}={v}"), format!("-{c} {v}")]);
            }
        }
        // as the value of every switch and of a value-taking parameter, and as a name
        let mut holders = switches(words);
        holders.push(valued.to_owned());
        let mut targets = Vec::new();
        for h in &holders {
            for sp in &spellings {
                targets.push(format!("/api/{endpoint}?{needed}{h}={}", encode(sp)));
            }
        }
        for (long, _) in &files {
            let name = long.replace('-', "_");
            targets.push(format!("/api/{endpoint}?{needed}{name}={}", encode(v)));
        }
        targets.push(format!("/api/{endpoint}?{needed}o={}", encode(v)));
        for t in targets {
            let (status, _, body) = request(s.port, "GET", &t, b"");
            let body = String::from_utf8_lossy(&body);
            assert_eq!(status, 400, "{t}: {body}");
            assert!(!body.contains("SECRET"), "{t} leaked the file: {body}");
            tried += 1;
        }
    }
    // the climate, whose profiles are the body: every file flag (--profiles, --merge, -o) in
    // every spelling, with a real set posted, is refused
    let igra = std::fs::read(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/fixtures/climate/igra2-station.txt"),
    )
    .unwrap();
    let files = file_flags(&["climate"]);
    assert!(files.len() >= 3, "{files:?}");
    for h in switches(&["climate"]).iter().chain(&["hours".to_owned()]) {
        for (long, short) in &files {
            let mut spellings = vec![format!("--{long}={v}"), format!("--{long}")];
            if let Some(c) = short {
                spellings.push(format!("-{c}{v}"));
            }
            for sp in spellings {
                let t = format!("/api/climate?d_m=6&l_m=1000&{h}={}", encode(&sp));
                let (status, _, body) = request(s.port, "POST", &t, &igra);
                let body = String::from_utf8_lossy(&body);
                assert_eq!(status, 400, "{t}: {body}");
                assert!(!body.contains("SECRET"), "{t} leaked the file: {body}");
                tried += 1;
            }
        }
    }
    for (long, _) in &files {
        let t = format!(
            "/api/climate?d_m=6&l_m=1000&{}={}",
            long.replace('-', "_"),
            encode(v)
        );
        let (status, _, _) = request(s.port, "POST", &t, &igra);
        assert_eq!(status, 400, "{t}");
        tried += 1;
    }
    // the other endpoints whose body is a set of profiles: the climate's figures and the
    // availability design, every file flag in the value of a switch and of a parameter
    for (endpoint, words, needed) in [
        ("plot/climate", &["plot", "climate"][..], "d_m=6&l_m=1000&"),
        ("plot/windrose", &["plot", "windrose"][..], ""),
        (
            "design",
            &["design"][..],
            "availability=0.8&min_altitude_m=500&",
        ),
    ] {
        let files = file_flags(words);
        for h in switches(words).iter().chain(&["shear_exponent".to_owned()]) {
            for (long, short) in &files {
                let mut spellings = vec![format!("--{long}={v}"), format!("--{long}")];
                if let Some(c) = short {
                    spellings.push(format!("-{c}{v}"));
                }
                for sp in spellings {
                    let t = format!("/api/{endpoint}?{needed}{h}={}", encode(&sp));
                    let (status, _, body) = request(s.port, "POST", &t, &igra);
                    let body = String::from_utf8_lossy(&body);
                    assert_eq!(status, 400, "{t}: {body}");
                    assert!(!body.contains("SECRET"), "{t} leaked the file: {body}");
                    tried += 1;
                }
            }
        }
    }
    // a body table carrying flag text is a table (a file of the server's), never arguments
    for text in [
        format!("--out={v}"),
        format!("alpha_deg\n-o{v}\n"),
        format!("--config {v}"),
    ] {
        let t = format!("/api/ascent?body_table={}", encode(&text));
        let (status, _, body) = request(s.port, "GET", &t, b"");
        let body = String::from_utf8_lossy(&body);
        assert_eq!(status, 400, "{t}: {body}");
        assert!(!body.contains("SECRET"), "{t} leaked the file: {body}");
        tried += 1;
    }
    // and the batch, whose target list is the body
    for h in switches(&["batch"]) {
        for sp in [format!("--out={v}"), format!("-o{v}"), format!("--db={v}")] {
            let t = format!("/api/batch?{h}={}", encode(&sp));
            let (status, _, body) = request(s.port, "POST", &t, b"id,drift_m,altitude_m\na,1,1\n");
            assert_eq!(status, 400, "{t}: {}", String::from_utf8_lossy(&body));
            tried += 1;
        }
    }
    assert_eq!(
        std::fs::read_to_string(&victim).unwrap(),
        "SECRET-FIRST-LINE\nsecond\n",
        "the file was written"
    );
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "a file appeared"
    );
    assert!(tried > 150, "{tried} requests");
    // a switch is true, false or empty: false is the switch not given
    let (status, doc) = get_json(s.port, "/api/profile?length_m=1000&nearest_step=false");
    assert_eq!(status, 200, "{doc}");
    assert_eq!(doc, cli_json(&["profile", "--length-m", "1000"]));
    let (status, doc) = get_json(
        s.port,
        "/api/profile?length_m=1000&method=segments&nearest_step=true",
    );
    assert_eq!(status, 200, "{doc}");
    assert_eq!(
        doc,
        cli_json(&[
            "profile",
            "--length-m",
            "1000",
            "--method",
            "segments",
            "--nearest-step"
        ])
    );
    let (status, doc) = get_json(s.port, "/api/profile?length_m=1000&nearest_step=yes");
    assert_eq!(status, 400);
    assert!(
        doc["error"]
            .as_str()
            .unwrap()
            .contains("true, false or empty"),
        "{doc}"
    );
}

#[test]
fn only_get_and_post_and_only_from_this_server_s_own_page() {
    let db = common::build_small_db("serve-origin");
    let s = serve(&db, &[]);
    let port = s.port;
    for method in ["PUT", "DELETE", "OPTIONS", "PATCH"] {
        let (status, head, _) = raw_request(
            port,
            &format!("{method} /api/profile?length_m=1000 HTTP/1.1\r\nHost: localhost:{port}"),
            b"",
        );
        assert_eq!(status, 405, "{method}");
        assert!(head.contains("Allow: GET, POST"), "{head}");
    }
    let profile = format!("GET /api/profile?length_m=1000 HTTP/1.1\r\nHost: 127.0.0.1:{port}");
    let batch = |extra: &str| {
        let body = b"id,drift_m,altitude_m\na,1000,900\n";
        raw_request(
            port,
            &format!(
                "POST /api/batch HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nContent-Type: text/plain\
                 \r\nContent-Length: {}{extra}",
                body.len()
            ),
            body,
        )
        .0
    };
    // what Chromium sends for a fetch or a form from another site, and for its own page
    for (headers, want) in [
        (
            "\r\nSec-Fetch-Site: cross-site\r\nOrigin: https://evil.example",
            403,
        ),
        ("\r\nSec-Fetch-Site: same-site", 403),
        ("\r\nOrigin: http://evil.example", 403),
        ("\r\nOrigin: null", 403),
        (
            &format!("\r\nOrigin: http://127.0.0.1:{}", port + 1) as &str,
            403,
        ),
        (
            &format!("\r\nSec-Fetch-Site: same-origin\r\nOrigin: http://127.0.0.1:{port}"),
            200,
        ),
        ("\r\nSec-Fetch-Site: none", 200),
        ("", 200),
    ] {
        assert_eq!(
            raw_request(port, &format!("{profile}{headers}"), b"").0,
            want,
            "{headers}"
        );
        assert_eq!(batch(headers), want, "batch {headers}");
    }
    // the page itself may be opened from a link elsewhere
    let (status, _, _) = raw_request(
        port,
        &format!("GET / HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nSec-Fetch-Site: cross-site"),
        b"",
    );
    assert_eq!(status, 200);
    // the foreign Host of a rebound name
    let (status, body) = {
        let (st, _, b) = request_to(
            port,
            "evil.example:80",
            "GET",
            "/api/profile?length_m=1000",
            b"",
        );
        (st, String::from_utf8(b).unwrap())
    };
    assert_eq!(status, 403);
    assert!(body.contains("is not this server's"), "{body}");
}

#[test]
fn slow_and_oversized_requests_hold_no_worker() {
    let db = common::build_small_db("serve-slow");
    let s = serve(&db, &["--read-timeout-s", "3", "--workers", "2"]);
    let port = s.port;
    // six clients that send a byte a second of a body they announce as 100 kB
    let slow: Vec<_> = (0..6)
        .map(|_| {
            std::thread::spawn(move || {
                let mut c = TcpStream::connect(("127.0.0.1", port)).unwrap();
                write!(
                    c,
                    "POST /api/batch HTTP/1.1\r\nHost: localhost\r\nContent-Length: 100000\r\n\r\n"
                )
                .unwrap();
                let started = std::time::Instant::now();
                c.set_read_timeout(Some(std::time::Duration::from_millis(10)))
                    .unwrap();
                let mut got = Vec::new();
                while started.elapsed() < std::time::Duration::from_secs(20) {
                    if c.write_all(b"a").is_err() {
                        break;
                    }
                    let mut buf = [0u8; 512];
                    match c.read(&mut buf) {
                        Ok(0) => break,
                        Ok(n) => {
                            got.extend_from_slice(&buf[..n]);
                            break;
                        }
                        Err(_) => std::thread::sleep(std::time::Duration::from_millis(990)),
                    }
                }
                (String::from_utf8_lossy(&got).to_string(), started.elapsed())
            })
        })
        .collect();
    let begun = std::time::Instant::now();
    std::thread::sleep(std::time::Duration::from_millis(500));
    // meanwhile every other request is answered, each before any slow client is let go: the
    // six hold no worker
    let mut answered = Vec::new();
    for _ in 0..5 {
        let (status, _) = get_json(port, "/api/profile?length_m=1000");
        assert_eq!(status, 200);
        answered.push(begun.elapsed());
        std::thread::sleep(std::time::Duration::from_millis(200));
    }
    let last_answer = answered.iter().max().copied().unwrap_or_default();
    for t in slow {
        let (answer, took) = t.join().unwrap();
        assert!(answer.starts_with("HTTP/1.1 408"), "{answer}");
        // let go by the read timeout (3 s), not before it, and after the fast answers
        assert!(took.as_secs_f64() >= 3.0 - 0.05, "let go after {took:?}");
        assert!(
            took + std::time::Duration::from_millis(500) > last_answer,
            "a 408 ({took:?}) before the last fast answer ({last_answer:?})"
        );
    }
    // a URL and a head beyond their limits
    let long = format!("/api/profile?length_m=1000&x={}", "9".repeat(40 << 10));
    let (status, _, body) = raw_request(
        port,
        &format!("GET {long} HTTP/1.1\r\nHost: localhost"),
        b"",
    );
    assert_eq!(status, 414);
    assert!(body.len() < 1000, "the URL was echoed back");
    let fat = format!(
        "GET / HTTP/1.1\r\nHost: localhost\r\nX-Pad: {}",
        "p".repeat(40 << 10)
    );
    assert_eq!(raw_request(port, &fat, b"").0, 431);
    // the server still answers
    assert_eq!(get_json(port, "/api/profile?length_m=10").0, 200);
}

/// [`get_json`] of `target` sent `n` times at once (a thread each), the answers in order.
fn get_json_at_once(port: u16, target: &str, n: usize) -> Vec<(u16, serde_json::Value)> {
    let threads: Vec<_> = (0..n)
        .map(|_| {
            let target = target.to_owned();
            std::thread::spawn(move || get_json(port, &target))
        })
        .collect();
    threads.into_iter().map(|t| t.join().unwrap()).collect()
}

/// CPU time the process `pid` has used [s] (/proc/PID/stat: utime + stime).
fn cpu_seconds(pid: u32) -> f64 {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap();
    let after = stat.rsplit(')').next().unwrap();
    let f: Vec<&str> = after.split_whitespace().collect();
    let ticks: f64 = f[11].parse::<f64>().unwrap() + f[12].parse::<f64>().unwrap();
    ticks / 100.0
}

#[test]
fn the_time_limit_stops_the_work() {
    let db = common::build_small_db("serve-cancel");
    let s = serve(&db, &["--time-limit-s", "1"]);
    let pid = s.child.id();
    let (cpu_start, started) = (cpu_seconds(pid), std::time::Instant::now());
    // minutes of segment marching, three at once
    let long = get_json_at_once(
        s.port,
        "/api/ascent?method=segments&segment_length_m=0.0001",
        3,
    );
    for (status, doc) in long {
        assert_eq!(status, 503, "{doc}");
        assert!(doc["error"].as_str().unwrap().contains("stopped"), "{doc}");
    }
    // stopped at the limit, not before it
    assert!(
        started.elapsed().as_secs_f64() >= 1.0,
        "{:?}",
        started.elapsed()
    );
    // the work stopped with the answer: the CPU after it is a small part of the CPU during it
    let during = cpu_seconds(pid) - cpu_start;
    let before = cpu_seconds(pid);
    std::thread::sleep(std::time::Duration::from_secs(2));
    let after = cpu_seconds(pid) - before;
    assert!(during > 0.1, "{during} s of CPU during the limit");
    assert!(
        after < 0.1 * during,
        "{after} s of CPU after the 503s, {during} s during"
    );
    // a batch over the limit stops as well, sized from the rate measured here: a small batch
    // timed by the command line on the same database (no limit; its start-up counts as work,
    // so the rate is if anything too low), then one that would take ten limits at that rate
    let batch = |n: usize| {
        let mut t = String::from("id,drift_m,altitude_m\n");
        for k in 0..n {
            t.push_str(&format!("r{k},{},{}\n", 1000 + k % 2000, 900 + k % 1500));
        }
        t
    };
    let small = 2_000;
    let scratch = tempfile::tempdir().unwrap();
    let list = scratch.path().join("targets.csv");
    std::fs::write(&list, batch(small)).unwrap();
    let timed = std::time::Instant::now();
    let out = Command::new(assert_cmd::cargo::cargo_bin("aerostat"))
        .arg("batch")
        .arg(&list)
        .arg("--db")
        .arg(&db)
        .arg("-o")
        .arg(scratch.path().join("out.csv"))
        .output()
        .unwrap();
    assert!(out.status.code().is_some_and(|c| c <= 1), "{out:?}");
    let per_row = timed.elapsed().as_secs_f64() / small as f64;
    let rows = ((10.0 / per_row) as usize).clamp(small, 2_000_000);
    let (cpu_start, timed) = (cpu_seconds(pid), std::time::Instant::now());
    let (status, _, body) = request(s.port, "POST", "/api/batch", batch(rows).as_bytes());
    assert_eq!(
        status,
        503,
        "{rows} rows: {}",
        String::from_utf8_lossy(&body)
    );
    assert!(timed.elapsed().as_secs_f64() >= 1.0);
    let during = cpu_seconds(pid) - cpu_start;
    let before = cpu_seconds(pid);
    std::thread::sleep(std::time::Duration::from_secs(1));
    let after = cpu_seconds(pid) - before;
    assert!(
        after < 0.1 * during.max(0.5),
        "the batch went on after its 503: {after} s of CPU, {during} s during"
    );
}

#[test]
fn seed_databases_only_where_allowed_one_build_at_a_time_and_bounded() {
    let db = common::build_small_db("serve-seeds");
    let folder = db.parent().unwrap().to_path_buf();
    std::fs::remove_dir_all(folder.join("data")).ok();
    let s = serve(&db, &[]);
    let (status, doc) = get_json(s.port, "/api/design?wind_m_per_s=2%3A3&min_altitude_m=2000");
    assert_eq!(status, 400, "{doc}");
    assert!(
        doc["error"].as_str().unwrap().contains("--seed-cache DIR"),
        "{doc}"
    );
    assert!(!folder.join("data").exists(), "a seed database was written");
    drop(s);
    let cache = folder.join("seeds");
    std::fs::remove_dir_all(&cache).ok();
    let s = serve(
        &db,
        &[
            "--seed-cache",
            cache.to_str().unwrap(),
            "--seed-cache-entries",
            "1",
        ],
    );
    // two requests for one range at once: one build, both answered
    let both = get_json_at_once(
        s.port,
        "/api/design?wind_m_per_s=2%3A3&min_altitude_m=2000",
        2,
    );
    for (status, doc) in both {
        assert_eq!(status, 200, "{doc}");
    }
    assert_eq!(
        s.log().matches("building the seed database").count(),
        1,
        "{}",
        s.log()
    );
    // another range: still one database kept
    let (status, doc) = get_json(s.port, "/api/design?wind_m_per_s=3%3A4&min_altitude_m=2000");
    assert_eq!(status, 200, "{doc}");
    let kept: Vec<_> = std::fs::read_dir(&cache)
        .unwrap()
        .flatten()
        .map(|e| e.file_name())
        .collect();
    assert_eq!(kept.len(), 1, "{kept:?}");
}

#[test]
fn the_server_s_files_are_private_and_never_named() {
    let db = common::build_small_db("serve-scratch");
    let s = serve(&db, &[]);
    // a target list the batch refuses: the message speaks of the body, not of a file
    let (status, _, body) = request(s.port, "POST", "/api/batch", b"id,nonsense\na,1\n");
    assert_eq!(status, 400);
    let text = String::from_utf8(body).unwrap();
    assert!(text.contains("the request body"), "{text}");
    let tmp = s.tmp.path().to_str().unwrap();
    assert!(
        !text.contains(tmp) && !text.contains("aerostat-serve"),
        "{text}"
    );
    let (status, _, body) = request(
        s.port,
        "POST",
        "/api/ascent",
        b"height_m,speed_m_per_s\n0,x\n",
    );
    assert_eq!(status, 400);
    let text = String::from_utf8(body).unwrap();
    assert!(
        !text.contains(tmp) && text.contains("wind profile"),
        "{text}"
    );
    // nothing left behind
    assert_eq!(std::fs::read_dir(s.tmp.path()).unwrap().count(), 0);
}

#[test]
fn the_server_s_own_limits_are_bounded() {
    for (args, part) in [
        (
            ["--max-body-bytes", "18446744073709551615"],
            "--max-body-bytes",
        ),
        (["--max-body-bytes", "0"], "--max-body-bytes"),
        (["--time-limit-s", "1e20"], "must be within (0, 86400] s"),
        (["--time-limit-s", "NaN"], "must be within (0, 86400] s"),
        (["--read-timeout-s", "-1"], "--read-timeout-s"),
        (["--workers", "0"], "--workers"),
    ] {
        let out = Command::new(assert_cmd::cargo::cargo_bin("aerostat"))
            .args(["serve", "--port", "0"])
            .args(args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(part) && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
    // a wind speed no sounding has is refused with its range, not computed into a 500
    let db = common::build_small_db("serve-limits");
    let s = serve(&db, &[]);
    let (status, _, body) = request(
        s.port,
        "POST",
        "/api/ascent",
        b"height_m,speed_m_per_s\n0,1\n100,1e308\n",
    );
    let text = String::from_utf8(body).unwrap();
    assert_eq!(status, 400, "{text}");
    assert!(
        text.contains(
            "wind.speeds_m_per_s[1] = 1e308 is invalid: must be finite and within [0, 150]"
        ),
        "{text}"
    );
}

/// The isolines `/api/map` returns (the lines `plot map` and `plot query` draw) lie on the
/// model: a sample of 12 vertices (or all) of each kind — the labelled drift and altitude levels and
/// the two target isolines — evaluated by a forward solve at the vertex's (D, L) misses its
/// level by at most 2 cm (the secant that places a vertex stops at 1 cm; 2.3 mm is measured).
/// The largest misses are printed (`--nocapture`).
#[test]
fn the_map_isolines_lie_on_the_model() {
    use aerostat::{ascent, config::Config, Method, Model};
    let db = common::build_small_db("serve-isolines");
    let s = serve(&db, &[]);
    let (status, map) = get_json(s.port, "/api/map?x_m=4000&h_m=3000");
    assert_eq!(status, 200, "{map}");
    let vertices = |lines: &serde_json::Value, level: f64| -> Vec<(f64, f64, f64)> {
        let mut out = Vec::new();
        for line in lines.as_array().unwrap() {
            for p in line.as_array().unwrap() {
                out.push((level, p[0].as_f64().unwrap(), p[1].as_f64().unwrap()));
            }
        }
        out
    };
    let labelled = |key: &str| -> Vec<(f64, f64, f64)> {
        let mut out = Vec::new();
        for entry in map["isolines"][key].as_array().unwrap() {
            out.extend(vertices(&entry["lines"], entry["level"].as_f64().unwrap()));
        }
        out
    };
    let kinds = [
        ("drift levels", "drift_m", labelled("drift_m")),
        ("altitude levels", "altitude_m", labelled("altitude_m")),
        (
            "target drift",
            "drift_m",
            vertices(&map["target"]["drift_isolines"], 4000.0),
        ),
        (
            "target altitude",
            "altitude_m",
            vertices(&map["target"]["altitude_isolines"], 3000.0),
        ),
    ];
    // (kind, miss, level, D, L) of each kind's largest miss relative to its tolerance
    let tolerance = |_level: f64| 0.02;
    let mut worst = Vec::new();
    for (kind, key, all) in kinds {
        assert!(all.len() >= 5, "{kind}: {} vertices", all.len());
        let mut w = (kind, 0.0, 1.0, 0.0, 0.0);
        let n = all.len().min(12);
        for k in 0..n {
            let (level, d, l) = all[k * (all.len() - 1) / (n - 1)];
            let m = Model::new(&Config::default().with_diameter_m(d)).unwrap();
            // a vertex the model has no equilibrium at (beyond L_max) misses without bound
            let miss = ascent::profile(&m, Method::Continuous, l, ascent::Lookup::Root, 0.0)
                .map_or(f64::INFINITY, |p| {
                    let value = if key == "drift_m" {
                        p.drift_m
                    } else {
                        p.altitude_m
                    };
                    (value - level).abs()
                });
            if miss.is_infinite() {
                eprintln!("{kind}: vertex D {d} m, L {l} m beyond the model's reach");
            }
            if miss / tolerance(level) > w.1 / tolerance(w.2) {
                w = (kind, miss, level, d, l);
            }
        }
        eprintln!(
            "{}: largest miss {:.4} m (level {} m at D {:.4} m, L {:.2} m) of {n} vertices",
            w.0, w.1, w.2, w.3, w.4
        );
        worst.push(w);
    }
    let failing: Vec<_> = worst.iter().filter(|w| w.1 > tolerance(w.2)).collect();
    assert!(failing.is_empty(), "{failing:?}");
}

/// A lifting body's table given as the text of `body_table` (the page's upload): the model
/// endpoints fly it as the CLI's `--body` does, the answer never names the server's copy, and
/// the sphere's database refuses a body's question.
#[test]
fn a_body_table_given_as_text_flies_as_the_cli_s_body() {
    let db = common::build_small_db("serve-body");
    let s = serve(&db, &[]);
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("queries/bodies/kite-balloon-illustrative.csv");
    let table = std::fs::read_to_string(&file).unwrap();
    let (status, doc) = get_json(
        s.port,
        &format!(
            "/api/profile?length_m=1000&wind_speed_m_per_s=8&body_table={}",
            encode(&table)
        ),
    );
    assert_eq!(status, 200, "{doc}");
    let cli = cli_json(&[
        "profile",
        "--length-m",
        "1000",
        "--wind-speed-m-per-s",
        "8",
        "--body",
        file.to_str().unwrap(),
    ]);
    for key in [
        "altitude_m",
        "drift_m",
        "trim_alpha_deg",
        "lift_n",
        "tension_top_n",
    ] {
        assert_eq!(doc["summary"][key], cli["summary"][key], "{key}");
    }
    let named = doc["summary"]["body"]["coefficients_file"]
        .as_str()
        .unwrap();
    assert_eq!(named, "the body_table parameter", "{doc}");
    let (status, doc) = get_json(
        s.port,
        &format!("/api/query?x_m=300&h_m=900&body_table={}", encode(&table)),
    );
    // the server's database is the sphere's: a body's question is the user's to change (400),
    // naming the body
    assert_eq!(status, 400, "{doc}");
    assert!(
        doc["error"].as_str().unwrap().contains("body.shape"),
        "{doc}"
    );
}

#[test]
fn a_body_table_longer_than_a_url_goes_as_a_part_of_a_multipart_body() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("serve-body-part");
    std::fs::create_dir_all(&dir).unwrap();
    let s = serve(&dir.join("design.parquet"), &[]);
    // 401 rows (~14 kB): beyond the 8 KiB a request line may hold
    let mut table = String::from("alpha_deg,lift_coefficient,moment_coefficient\n");
    for k in 0..=400 {
        let a = -10.0 + 0.1 * f64::from(k);
        table.push_str(&format!("{a:.1},{},{}\n", 0.02 * a, -0.004 * (a - 5.0)));
    }
    assert!(table.len() > 8 << 10);
    let file = dir.join("long-body.csv");
    std::fs::write(&file, &table).unwrap();
    let wind = "height_m,speed_m_per_s\n0,3\n500,6\n3000,9\n";
    let body = format!(
        "--b0undary\r\nContent-Disposition: form-data; name=\"body_table\"; filename=\"b.csv\"\r\n\
         Content-Type: text/csv\r\n\r\n{table}\r\n--b0undary\r\nContent-Disposition: form-data; \
         name=\"wind_profile\"\r\n\r\n{wind}\r\n--b0undary--\r\n"
    );
    let (status, answer) = post_multipart(s.port, "/api/profile?length_m=800", "b0undary", &body);
    assert_eq!(status, 200, "{}", String::from_utf8_lossy(&answer));
    let doc: serde_json::Value = serde_json::from_slice(&answer).unwrap();
    let wind_file = dir.join("wind.csv");
    std::fs::write(&wind_file, wind).unwrap();
    let cli = cli_json(&[
        "profile",
        "--length-m",
        "800",
        "--body",
        file.to_str().unwrap(),
        "--wind-profile",
        wind_file.to_str().unwrap(),
    ]);
    for key in ["altitude_m", "drift_m", "trim_alpha_deg", "tension_top_n"] {
        assert_eq!(doc["summary"][key], cli["summary"][key], "{key}");
    }
    assert_eq!(doc["summary"]["body"]["rows"], 401);
    // a part the endpoint does not take, and a part of no known name
    for (name, says) in [
        ("profiles", "/api/profile takes no profiles"),
        ("config", "the parts are wind_profile"),
    ] {
        let body =
            format!("--B\r\nContent-Disposition: form-data; name=\"{name}\"\r\n\r\nx\r\n--B--\r\n");
        let mut c = TcpStream::connect(("127.0.0.1", s.port)).unwrap();
        write!(
            c,
            "POST /api/profile?length_m=800 HTTP/1.0\r\nHost: localhost\r\nContent-Type: \
             multipart/form-data; boundary=B\r\nContent-Length: {}\r\n\r\n{body}",
            body.len()
        )
        .unwrap();
        let mut raw = Vec::new();
        c.read_to_end(&mut raw).unwrap();
        let text = String::from_utf8_lossy(&raw);
        assert!(text.starts_with("HTTP/1.1 400"), "{text}");
        assert!(text.contains(says), "{text}");
    }
}

/// NOAA's station list as a part beside the profiles: the soundings whose surface has no
/// height fly at the station's elevation, as the CLI's `--stations`.
#[test]
fn a_station_list_goes_as_a_part_beside_the_profiles() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("serve-stations");
    std::fs::create_dir_all(&dir).unwrap();
    let s = serve(&dir.join("design.parquet"), &[]);
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/igra2");
    let (data, list) = (
        root.join("ZZM00099998-data.txt"),
        root.join("igra2-station-list.txt"),
    );
    let part = |name: &str, path: &std::path::Path| {
        format!(
            "--B\r\nContent-Disposition: form-data; name=\"{name}\"; filename=\"f.txt\"\r\n\r\n{}\r\n",
            std::fs::read_to_string(path).unwrap()
        )
    };
    let body = format!(
        "{}{}--B--\r\n",
        part("profiles", &data),
        part("stations", &list)
    );
    let (status, answer) = post_multipart(s.port, "/api/climate?d_m=5&l_m=1000", "B", &body);
    assert_eq!(status, 200, "{}", String::from_utf8_lossy(&answer));
    let doc: serde_json::Value = serde_json::from_slice(&answer).unwrap();
    let cli = cli_json(&[
        "climate",
        "--profiles",
        data.to_str().unwrap(),
        "--stations",
        list.to_str().unwrap(),
        "--d-m",
        "5",
        "--l-m",
        "1000",
    ]);
    assert_eq!(doc["rows"], cli["rows"]);
    for r in doc["rows"].as_array().unwrap() {
        assert_eq!(r["ground_altitude_m"], 200.0, "{r}");
    }
}
