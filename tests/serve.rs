//! `aerostat serve`: every endpoint answers with the CLI's `--json` for the same flags, bad input
//! is a 400 with the CLI's message, an oversized body a 413, and the server listens on loopback
//! only. The server is the real binary; the client a few lines of HTTP/1.1 over a TcpStream.

mod common;

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};

/// A running server, stopped when dropped.
struct Served {
    child: Child,
    port: u16,
}

impl Drop for Served {
    fn drop(&mut self) {
        self.child.kill().ok();
        self.child.wait().ok();
    }
}

fn serve(db: &std::path::Path, extra: &[&str]) -> Served {
    let mut child = Command::new(assert_cmd::cargo::cargo_bin("aerostat"))
        .args(["serve", "--port", "0", "--db"])
        .arg(db)
        .args(extra)
        // where `design` builds its wind database: the test's own folder
        .current_dir(db.parent().unwrap())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    // "aerostat serve: http://127.0.0.1:PORT/ (…)"
    let addr = line
        .split("http://")
        .nth(1)
        .unwrap()
        .split('/')
        .next()
        .unwrap();
    assert!(addr.starts_with("127.0.0.1:"), "{line}");
    Served {
        child,
        port: addr.rsplit(':').next().unwrap().parse().unwrap(),
    }
}

/// (status, content type, body) of one request (HTTP/1.0: the body in one piece, where tiny_http
/// would chunk a large HTTP/1.1 one).
fn request(port: u16, method: &str, target: &str, body: &[u8]) -> (u16, String, Vec<u8>) {
    request_to(port, &format!("localhost:{port}"), method, target, body)
}

/// [`request`] with this `Host` header.
fn request_to(
    port: u16,
    host: &str,
    method: &str,
    target: &str,
    body: &[u8],
) -> (u16, String, Vec<u8>) {
    let mut s = TcpStream::connect(("127.0.0.1", port)).unwrap();
    write!(
        s,
        "{method} {target} HTTP/1.0\r\nHost: {host}\r\nContent-Length: {}\r\n\r\n",
        body.len()
    )
    .unwrap();
    s.write_all(body).ok();
    let mut raw = Vec::new();
    s.read_to_end(&mut raw).unwrap();
    let split = raw.windows(4).position(|w| w == b"\r\n\r\n").unwrap();
    let head = String::from_utf8_lossy(&raw[..split]).to_string();
    let status = head.split(' ').nth(1).unwrap().parse().unwrap();
    let content_type = head
        .lines()
        .find_map(|l| l.strip_prefix("Content-Type: "))
        .unwrap_or("")
        .to_owned();
    (status, content_type, raw[split + 4..].to_vec())
}

fn get_json(port: u16, target: &str) -> (u16, serde_json::Value) {
    let (status, content_type, body) = request(port, "GET", target, b"");
    assert_eq!(content_type, "application/json", "{target}");
    (status, serde_json::from_slice(&body).unwrap())
}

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
    let s = serve(&db, &[]);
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
    // a robust design: its wind database is built once, in the server's folder, and read by the
    // CLI there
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
    let mine = format!("aerostat-serve-{}-", s.child.id());
    let left: Vec<_> = std::fs::read_dir(std::env::temp_dir())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with(&mine))
        .collect();
    assert!(left.is_empty(), "{left:?}");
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
        ("/api/ascent?diamter_m=5", "'--diamter-m'"),
        (
            "/api/profile?length_m=100&out=/tmp/x.csv",
            "out cannot be given",
        ),
        ("/api/ascent?config=/etc/passwd", "config cannot be given"),
        ("/api/query?x_m=1&h_m=1&db=/etc", "db cannot be given"),
        ("/api/plot/map?format=gif", "format = \"gif\""),
        ("/api/ascent?--x=1", "query parameter"),
        ("/api/nothing", "no endpoint /api/nothing"),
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
    assert!(String::from_utf8_lossy(&out.stderr).contains("--time-limit-s = 0 is invalid"));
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
    assert!(String::from_utf8(html)
        .unwrap()
        .contains(r#"src="/page.js""#));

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
            !["--out", "--json", "--help", "--config", "--wind-profile"].contains(&f.as_str())
        })
        .collect();
    let mut served: Vec<String> = flags
        .iter()
        .map(|f| f["flag"].as_str().unwrap().to_owned())
        .collect();
    listed.sort();
    served.sort();
    assert_eq!(served, listed);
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
        ("elastic_modulus_pa", "95e9"),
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
    let (l, h) = (
        map["tether_length_m"][i][j].as_f64().unwrap(),
        map["altitude_m"][i][j].as_f64().unwrap(),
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
    let h_model = forward["solutions"][0]["altitude_m"].as_f64().unwrap();
    assert!(
        (h - h_model).abs() < 1e-3 * h,
        "H {h} on the grid, {h_model} on the model"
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
