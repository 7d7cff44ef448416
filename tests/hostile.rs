//! Files made to hurt, through every door that takes one (the CLI, `aerostat serve`; Python's in
//! python/tests/test_hostile.py): a Parquet footer nested deep, row bombs, negative sizes,
//! devices, weights that overflow, pages cut short, a ragged row. Each is refused with a message
//! naming what is wrong — never a crash, a hang, a wrong answer or gigabytes — and the server
//! answers the next request.

mod common;

use common::parquet;
use common::server::{get_json, request, serve, Served};
use parquet_codec::Compression;
use std::path::{Path, PathBuf};
use std::time::Duration;

// the codecs of the parquet crate, under a name that is not the helper module's
use ::parquet::basic as parquet_codec;

/// A folder for this test's files.
fn dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("hostile")
        .join(name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The exit code and standard error of `aerostat args`, stopped after 60 s (a hang fails).
fn cli(args: &[&str]) -> (Option<i32>, String) {
    let out = assert_cmd::Command::cargo_bin("aerostat")
        .unwrap()
        .args(args)
        .timeout(Duration::from_secs(60))
        .output()
        .unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A climate over `set` by the CLI: its exit code and standard error.
fn climate(set: &Path) -> (Option<i32>, String) {
    cli(&[
        "climate",
        "--profiles",
        set.to_str().unwrap(),
        "--d-m",
        "5",
        "--l-m",
        "1000",
    ])
}

/// The server's peak resident memory so far [bytes] (Linux's VmHWM).
fn peak_rss(s: &Served) -> Option<u64> {
    let status = std::fs::read_to_string(format!("/proc/{}/status", s.child.id())).ok()?;
    let kb: u64 = status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))?
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()?;
    Some(kb * 1024)
}

/// The endpoints that take a site's profiles as their body.
const PROFILE_ENDPOINTS: [&str; 4] = [
    "/api/climate?d_m=5&l_m=1000",
    "/api/plot/climate?d_m=5&l_m=1000",
    "/api/plot/windrose",
    "/api/design?availability=0.5",
];

/// POST `body` to every endpoint that takes profiles: each a 400 whose message holds `says`;
/// the server alive after.
fn refused_by_every_endpoint(s: &Served, body: &[u8], says: &str) {
    for e in PROFILE_ENDPOINTS {
        let (status, _, answer) = request(s.port, "POST", e, body);
        let text = String::from_utf8_lossy(&answer);
        assert_eq!(status, 400, "{e}: {text}");
        assert!(text.contains(says), "{e}: {text}");
    }
    let (status, _) = get_json(s.port, "/api/flags");
    assert_eq!(status, 200, "the server answers after the refusals");
}

/// A server for profile uploads (no database needed).
fn server(name: &str, extra: &[&str]) -> Served {
    serve(&dir(name).join("design.parquet"), extra)
}

#[test]
fn a_schema_nested_deep_is_refused_before_the_parquet_crate_builds_it() {
    let d = dir("deep");
    let s = server("deep-serve", &[]);
    // 500 deep overflowed a server worker's 2 MiB stack, 1,500 the CLI's 8 MiB
    for depth in [500, 1500] {
        let bytes = parquet::deep(depth);
        let file = d.join(format!("deep{depth}.parquet"));
        std::fs::write(&file, &bytes).unwrap();
        let (code, err) = climate(&file);
        assert_eq!(code, Some(2), "{err}");
        assert!(
            err.contains("its schema is nested deeper than 8 levels"),
            "{err}"
        );
        refused_by_every_endpoint(&s, &bytes, "nested deeper than 8 levels");
    }
    // the same walk passes an honest flat table
    let ok = d.join("flat.parquet");
    std::fs::write(
        &ok,
        parquet::long_table(3, 4, Compression::ZSTD(Default::default())),
    )
    .unwrap();
    assert_eq!(climate(&ok).0, Some(0));
}

#[test]
fn row_bombs_are_refused_from_their_footer_and_the_server_stays_small() {
    let d = dir("bombs");
    let s = server("bombs-serve", &[]);
    // 10^7 rows in ~90 kB and 5·10^7 in ~450 kB (one profile of one dictionary id): 1.7 GB
    // and an abort before
    for rows in [10_000_000usize, 50_000_000] {
        let bytes = parquet::bomb(rows);
        let file = d.join(format!("bomb{rows}.parquet"));
        std::fs::write(&file, &bytes).unwrap();
        let (code, err) = climate(&file);
        assert_eq!(code, Some(2), "{err}");
        let says = format!("{rows} rows in a file of {} bytes", bytes.len());
        assert!(err.contains(&says), "{err}");
        refused_by_every_endpoint(&s, &bytes, &says);
    }
    // a profile of more levels than one may have, in a file that may hold its rows: counted,
    // not held, and reported
    let many = d.join("many-levels.parquet");
    std::fs::write(&many, parquet::bomb(150_000)).unwrap();
    let out = assert_cmd::Command::cargo_bin("aerostat")
        .unwrap()
        .args(["climate", "--profiles", many.to_str().unwrap()])
        .args(["--d-m", "5", "--l-m", "1000", "--json"])
        .output()
        .unwrap();
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        doc["rows"][0]["reason"],
        "150000 levels: a profile may have at most 100000"
    );
    // the bound stated in the README: the server never held a decoded bomb (its own code and
    // heap are ~20 MB; 10^7 rows of one profile took 1.74 GB)
    if let Some(peak) = peak_rss(&s) {
        assert!(peak < 256 << 20, "peak RSS {} MB", peak >> 20);
    }
}

#[test]
fn a_footer_with_sizes_outside_the_file_is_refused_not_a_panic() {
    let d = dir("footers");
    let s = server("footers-serve", &[]);
    for (offset, size, says) in [
        (4, -1, "(negative)"),
        (-8, 16, "(negative)"),
        (4, 1 << 40, "lies outside the data"),
        (2, 8, "lies outside the data"),
    ] {
        let bytes = parquet::chunk_at(offset, size);
        let file = d.join("chunk.parquet");
        std::fs::write(&file, &bytes).unwrap();
        let (code, err) = climate(&file);
        assert_eq!(code, Some(2), "({offset}, {size}): {err}");
        assert!(err.contains(says), "({offset}, {size}): {err}");
        refused_by_every_endpoint(&s, &bytes, says);
    }
    // and a file that is not Parquet at all, or cut short
    let cut = parquet::long_table(2, 3, Compression::SNAPPY);
    let file = d.join("cut.parquet");
    std::fs::write(&file, &cut[..cut.len() - 10]).unwrap();
    let (code, err) = climate(&file);
    assert_eq!(code, Some(2));
    assert!(err.contains("not a Parquet file or truncated"), "{err}");
}

#[test]
fn every_codec_pandas_and_polars_write_is_read_and_reads_the_same() {
    let d = dir("codecs");
    let mut summaries = Vec::new();
    for (name, codec) in [
        ("none", Compression::UNCOMPRESSED),
        ("snappy", Compression::SNAPPY),
        ("gzip", Compression::GZIP(Default::default())),
        ("lz4", Compression::LZ4_RAW),
        ("zstd", Compression::ZSTD(Default::default())),
    ] {
        let file = d.join(format!("{name}.parquet"));
        std::fs::write(&file, parquet::long_table(4, 12, codec)).unwrap();
        let out = assert_cmd::Command::cargo_bin("aerostat")
            .unwrap()
            .args(["climate", "--profiles", file.to_str().unwrap()])
            .args(["--d-m", "5", "--l-m", "1000", "--json"])
            .output()
            .unwrap();
        assert_eq!(
            out.status.code(),
            Some(0),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(doc["summary"]["profiles"], 4, "{name}");
        summaries.push(doc["summary"].clone());
    }
    assert!(summaries.windows(2).all(|w| w[0] == w[1]), "{summaries:?}");
}

#[test]
fn devices_and_files_without_line_ends_are_refused_before_they_are_read() {
    let d = dir("devices");
    if Path::new("/dev/zero").exists() {
        for args in [
            &[
                "climate",
                "--profiles",
                "/dev/zero",
                "--d-m",
                "5",
                "--l-m",
                "1000",
            ][..],
            &["ascent", "--wind-profile", "/dev/zero"],
            &["ascent", "--body", "/dev/zero"],
            &["ascent", "--config", "/dev/zero"],
        ] {
            let (code, err) = cli(args);
            assert_eq!(code, Some(2), "{args:?}: {err}");
            assert!(err.contains("not a regular file"), "{args:?}: {err}");
        }
    }
    let zeros = d.join("zeros.csv");
    std::fs::write(&zeros, vec![b'0'; 3 << 20]).unwrap();
    let (code, err) = climate(&zeros);
    assert_eq!(code, Some(2));
    assert!(err.contains("a line is longer than 1048576 bytes"), "{err}");
}

#[test]
fn weights_whose_sum_overflows_are_refused_per_profile() {
    let d = dir("weights");
    let set = d.join("heavy.csv");
    std::fs::write(
        &set,
        "profile_id,height_m,speed_m_per_s,weight\n\
         a,0,3,1e308\na,1000,8,1e308\nb,0,3,1e308\nb,1000,8,1e308\nc,0,3,1\nc,1000,8,1\n",
    )
    .unwrap();
    let out = assert_cmd::Command::cargo_bin("aerostat")
        .unwrap()
        .args(["climate", "--profiles", set.to_str().unwrap()])
        .args(["--d-m", "5", "--l-m", "1000", "--json"])
        .output()
        .unwrap();
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(doc["summary"]["weight_total"], 1.0);
    assert_eq!(
        doc["rows"][0]["reason"],
        "weight = 1e308 is invalid: must be within [0, 1e9]"
    );
    // the figure ends (the endless tick search of an infinite range), the design answers for
    // the one profile it may use
    let svg = d.join("climate.svg");
    let (code, err) = cli(&[
        "plot",
        "climate",
        "--profiles",
        set.to_str().unwrap(),
        "--d-m",
        "5",
        "--l-m",
        "1000",
        "-o",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(0), "{err}");
    let out = assert_cmd::Command::cargo_bin("aerostat")
        .unwrap()
        .args(["design", "--profiles", set.to_str().unwrap()])
        .args(["--availability", "0.5", "--min-altitude-m", "500", "--json"])
        .timeout(Duration::from_secs(120))
        .output()
        .unwrap();
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(doc["status"], "feasible", "{doc}");
    assert_eq!(doc["availability"], 1.0, "{doc}");
    assert!(
        doc["design"]["tether_length_m"].as_f64().unwrap() > 500.0,
        "{doc}"
    );
    assert_eq!(
        doc["skipped_profiles"].as_array().unwrap().len(),
        2,
        "{doc}"
    );
}

#[test]
fn a_page_cut_short_is_refused_not_read_as_a_shorter_sounding() {
    let d = dir("cut");
    let page = std::fs::read_to_string("tests/fixtures/sounding-wyoming.html").unwrap();
    let third = d.join("third.html");
    std::fs::write(&third, &page[..page.len() / 3]).unwrap();
    let (code, err) = cli(&["ascent", "--wind-profile", third.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("the page ends inside its table"), "{err}");
    let spc = std::fs::read_to_string("tests/fixtures/sounding-spc.txt").unwrap();
    let cut = d.join("cut.txt");
    std::fs::write(&cut, spc.replace("%END%", "")).unwrap();
    let (code, err) = cli(&["ascent", "--wind-profile", cut.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("has no %END%"), "{err}");
    // the whole page still reads
    assert_eq!(
        cli(&[
            "ascent",
            "--wind-profile",
            "tests/fixtures/sounding-wyoming.html"
        ])
        .0,
        Some(0)
    );
}

#[test]
fn a_ragged_row_skips_its_profile_and_the_others_fly() {
    let d = dir("ragged");
    let set = d.join("ragged.csv");
    std::fs::write(
        &set,
        "profile_id,height_m,speed_m_per_s\na,0,3\na,1000,8\nb,0,3,7\nb,1000,8\nc,0,3\nc,1000,8\n",
    )
    .unwrap();
    let out = assert_cmd::Command::cargo_bin("aerostat")
        .unwrap()
        .args(["climate", "--profiles", set.to_str().unwrap()])
        .args(["--d-m", "5", "--l-m", "1000", "--json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let status: Vec<&str> = doc["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["status"].as_str().unwrap())
        .collect();
    assert_eq!(status, ["free", "skipped", "free"], "{doc}");
    assert_eq!(
        doc["rows"][1]["reason"],
        "row 3: 4 fields where the header has 3"
    );
}
