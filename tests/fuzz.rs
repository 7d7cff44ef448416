//! Mutated input to every reader (issue 15, part 1): the design database, target lists,
//! TOML configs and wind profiles. Properties: no panic, an `Err` with a message or an answer,
//! and a database that passes the reader's checks holds finite values in every solved cell.
//!
//! The mutations are deterministic (a fixed-seed generator), so a failure reproduces; the
//! count per reader is `AEROSTAT_FUZZ_CASES` (default 300 here; `make fuzz` runs 10,000).

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

mod common;

use aerostat::config::{Config, Wind};
use aerostat::{store, SweepGrid, Targets};

/// Cases per reader.
fn cases() -> usize {
    std::env::var("AEROSTAT_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(300)
}

/// A small deterministic generator (SplitMix64).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// One mutation of `base`: bytes flipped, a slice cut out or repeated, truncation, or text
/// spliced in (numbers at the edges of f64, quotes, separators, a BOM, CRLF, a long line).
fn mutate(base: &[u8], rng: &mut Rng) -> Vec<u8> {
    const SPLICES: [&str; 14] = [
        "1e308",
        "-1e308",
        "1e-320",
        "-0",
        "NaN",
        "inf",
        "-inf",
        "\"",
        ",,,",
        "\r\n",
        "\u{feff}",
        "\0",
        "999999999999999999999999",
        "é",
    ];
    let mut v = base.to_vec();
    for _ in 0..1 + rng.below(3) {
        let at = rng.below(v.len() + 1);
        match rng.below(6) {
            0 if !v.is_empty() => {
                let k = at.min(v.len() - 1);
                v[k] ^= 1 << rng.below(8);
            }
            1 => v.truncate(at),
            2 => {
                let end = (at + rng.below(64)).min(v.len());
                v.drain(at..end);
            }
            3 => {
                let end = (at + rng.below(64)).min(v.len());
                let piece = v[at..end].to_vec();
                v.splice(at..at, piece);
            }
            4 => {
                let s = SPLICES[rng.below(SPLICES.len())].as_bytes();
                v.splice(at..at, s.iter().copied());
            }
            _ => {
                let long = "9".repeat(1 + rng.below(100_000));
                v.splice(at..at, long.bytes());
            }
        }
    }
    v
}

/// Run `read` on `cases()` mutations of `base` written to `path`; panics name the case.
/// `read` says whether the input was accepted. The unmutated `base` must be accepted (a reader
/// that refuses everything fails here), and [`fuzz_with`] checks that some mutants are
/// accepted and some refused.
fn fuzz(name: &str, base: &[u8], path: &Path, seed: u64, read: impl Fn(&Path) -> bool) {
    std::fs::write(path, base).unwrap();
    assert!(read(path), "{name}: the unmutated input is refused");
    fuzz_with(name, path, seed, |rng| mutate(base, rng), read);
}

/// [`fuzz`] with the inputs made by `make` (one per case, from the case's generator).
fn fuzz_with(
    name: &str,
    path: &Path,
    seed: u64,
    make: impl Fn(&mut Rng) -> Vec<u8>,
    read: impl Fn(&Path) -> bool,
) {
    let mut rng = Rng(seed);
    let (start, mut accepted) = (std::time::Instant::now(), 0);
    let mut slowest = (std::time::Duration::ZERO, 0);
    let watch = Watchdog::start(name, std::time::Duration::from_secs(60));
    for case in 0..cases() {
        let bytes = make(&mut rng);
        std::fs::write(path, &bytes).unwrap();
        watch.begin(case);
        let began = std::time::Instant::now();
        let outcome = catch_unwind(AssertUnwindSafe(|| read(path)));
        slowest = slowest.max((began.elapsed(), case));
        match outcome {
            Ok(ok) => accepted += usize::from(ok),
            Err(_) => {
                let keep = path.with_extension(format!("crash-{case}"));
                std::fs::copy(path, &keep).ok();
                panic!(
                    "{name}: case {case} panicked (input kept in {})",
                    keep.display()
                );
            }
        }
    }
    eprintln!(
        "fuzz {name}: {} cases, {accepted} accepted, the rest refused with an error, none panicked, {:.2} s (slowest case {} ms)",
        cases(),
        start.elapsed().as_secs_f64(),
        slowest.0.as_millis()
    );
    drop(watch);
    // the mutations reach both sides of the reader's checks: some inputs still mean
    // something, others are refused (at the default 300 cases and up; fewer may be all one)
    if cases() >= 100 {
        assert!(accepted > 0, "{name}: every mutant refused");
        assert!(accepted < cases(), "{name}: every mutant accepted");
    }
    // no hang: each case is bounded (a case takes ~0.3 ms; 10 s is far beyond any load)
    assert!(
        slowest.0 < std::time::Duration::from_secs(10),
        "{name}: case {} took {:?}",
        slowest.1,
        slowest.0
    );
}

/// Ends the test process, naming the case, if one case runs longer than its limit (a hang in
/// a reader would otherwise stall the suite until CI's own limit).
struct Watchdog {
    case: std::sync::Arc<std::sync::Mutex<(usize, std::time::Instant)>>,
    done: std::sync::Arc<std::sync::atomic::AtomicBool>,
}

impl Watchdog {
    fn start(name: &str, limit: std::time::Duration) -> Self {
        use std::sync::atomic::Ordering;
        let case = std::sync::Arc::new(std::sync::Mutex::new((0, std::time::Instant::now())));
        let done = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        let (c, d, name) = (case.clone(), done.clone(), name.to_owned());
        std::thread::spawn(move || {
            while !d.load(Ordering::Relaxed) {
                let (k, began) = *c.lock().unwrap();
                if began.elapsed() > limit {
                    eprintln!("fuzz {name}: case {k} hung for over {limit:?}");
                    std::process::exit(101);
                }
                std::thread::sleep(std::time::Duration::from_millis(100));
            }
        });
        Self { case, done }
    }

    fn begin(&self, case: usize) {
        *self.case.lock().unwrap() = (case, std::time::Instant::now());
    }
}

impl Drop for Watchdog {
    /// The fuzz loop ended (or panicked on a crash, reported by itself).
    fn drop(&mut self) {
        self.done.store(true, std::sync::atomic::Ordering::Relaxed);
    }
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The bytes of a small real database (3 diameters × 6 lengths) built in `dir`.
fn small_database(dir: &Path) -> Vec<u8> {
    let good = dir.join("good.parquet");
    let grid = SweepGrid {
        d_min_m: 4.0,
        d_max_m: 5.0,
        d_step_m: 0.5,
        length_samples: 6,
    };
    aerostat::build_database(&Config::default(), &grid, None, &good, &|| {}).unwrap();
    std::fs::read(&good).unwrap()
}

/// Read a (mutated) database: accepted only with as many rows as its grid says and finite
/// values in every solved cell, else refused with a message.
fn read_database(p: &Path) -> bool {
    match store::load(p) {
        Ok(t) => {
            assert_eq!(
                t.tether_length_m.len(),
                t.meta.grid.diameter_count() * t.meta.grid.length_samples,
                "rows and grid disagree"
            );
            for (c, v) in &t.values {
                for (k, x) in v.iter().enumerate() {
                    assert!(
                        !t.ok[k] || x.is_finite(),
                        "{c} row {k} = {x} in a solved cell"
                    );
                }
            }
            true
        }
        Err(e) => {
            assert!(!e.to_string().is_empty());
            false
        }
    }
}

#[test]
fn the_database_reader_survives_mutated_files() {
    let dir = scratch("fuzz-db");
    let base = small_database(&dir);
    fuzz(
        "database",
        &base,
        &dir.join("mutated.parquet"),
        1,
        read_database,
    );
}

/// The footer's key-value metadata edited in place: digits of the JSON values (the grid, the
/// parameters, the schema version) changed to other digits, which keeps the Thrift footer
/// well formed, so that the reader's own consistency checks are what stands between an edited
/// file and a wrong answer. A file that still loads must hold the rows its grid says, with
/// finite values in its solved cells.
#[test]
fn the_database_reader_checks_edited_footer_metadata() {
    let dir = scratch("fuzz-footer");
    let base = small_database(&dir);
    let n = base.len();
    let footer_len = u32::from_le_bytes(base[n - 8..n - 4].try_into().unwrap()) as usize;
    let footer = n - 8 - footer_len..n - 8;
    // the digits inside aerostat's metadata values (after the first "aerostat." key)
    let first_key = base[footer.clone()]
        .windows(9)
        .position(|w| w == b"aerostat.")
        .unwrap()
        + footer.start;
    let digits: Vec<usize> = (first_key..footer.end)
        .filter(|&i| base[i].is_ascii_digit())
        .collect();
    assert!(digits.len() > 50, "{} digits", digits.len());
    let edit = |rng: &mut Rng| {
        let mut bytes = base.clone();
        for _ in 0..1 + rng.below(3) {
            let at = digits[rng.below(digits.len())];
            bytes[at] = b'0' + ((bytes[at] - b'0' + 1 + rng.below(9) as u8) % 10);
        }
        bytes
    };
    fuzz_with(
        "footer metadata",
        &dir.join("edited.parquet"),
        5,
        edit,
        read_database,
    );
}

#[test]
fn the_target_reader_survives_mutated_lists() {
    let dir = scratch("fuzz-targets");
    let base =
        std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("queries/example.csv")).unwrap();
    let base = &base[..base.len().min(4000)];
    fuzz(
        "targets",
        base,
        &dir.join("t.csv"),
        2,
        |p| match Targets::read(p) {
            Ok(t) => {
                check_target_values(p, &t);
                true
            }
            Err(_) => false,
        },
    );
}

/// An accepted target list holds what its text says: where the text is plain (UTF-8, no
/// quotes, no BOM, lines ending in LF or CRLF) the same number of rows as its non-empty lines
/// after the header, and each row's target cells the finite numbers written there (a cell
/// that is not one echoed empty), read here independently of the CSV reader.
fn check_target_values(p: &Path, t: &Targets) {
    let Ok(text) = std::fs::read_to_string(p) else {
        return;
    };
    let lone_cr = text.replace("\r\n", "").contains('\r');
    if text.contains('"') || text.starts_with('\u{feff}') || lone_cr {
        return;
    }
    let mut lines = text
        .split('\n')
        .map(|l| l.strip_suffix('\r').unwrap_or(l))
        .filter(|l| !l.is_empty());
    let Some(header) = lines.next() else {
        return;
    };
    let header: Vec<&str> = header.split(',').map(str::trim).collect();
    let rows: Vec<&str> = lines.collect();
    assert_eq!(t.len(), rows.len(), "rows of {}", p.display());
    for (k, line) in rows.iter().enumerate() {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let (_, echoed) = t.echo(k);
        for (c, name) in aerostat::query::batch::TARGET_COLUMNS.iter().enumerate() {
            let written = header
                .iter()
                .position(|h| h == name)
                .and_then(|i| cells.get(i))
                .and_then(|v| v.parse::<f64>().ok())
                .filter(|v| v.is_finite());
            assert_eq!(echoed[c], written, "row {k} {name}: {line:?}");
        }
    }
}

#[test]
fn the_config_reader_survives_mutated_toml() {
    let dir = scratch("fuzz-toml");
    let base = toml::to_string(&Config::default()).unwrap();
    fuzz(
        "config",
        base.as_bytes(),
        &dir.join("c.toml"),
        3,
        |p| match Config::from_toml_file(p) {
            Ok(c) => c.validate().is_ok() && aerostat::Model::new(&c).is_ok(),
            Err(_) => false,
        },
    );
}

/// Whether the wind profile file `p` is read, valid, and gives a finite maximum altitude (an
/// error is a refusal; a panic or a non-finite answer fails the fuzz test).
fn wind_file_flies(p: &Path) -> bool {
    let mut w = Wind::default();
    if w.load_profile_file(p, None).is_err() {
        return false;
    }
    flies(&Config {
        wind: w,
        ..Config::default()
    })
}

/// Whether the design `c` is valid and gives a finite maximum altitude (an error — the checks',
/// a balloon that cannot fly, no stable trim — is a refusal; a non-finite answer fails).
fn flies(c: &Config) -> bool {
    if c.validate().is_err() {
        return false;
    }
    let Ok(m) = aerostat::Model::new(c) else {
        return false;
    };
    match aerostat::ascent::max_altitude(&m, aerostat::Method::Continuous) {
        Ok(top) => {
            assert!(top.max_altitude_m.is_finite() && top.max_length_m.is_finite());
            true
        }
        Err(_) => false,
    }
}

#[test]
fn the_wind_profile_reader_survives_mutated_tables() {
    let dir = scratch("fuzz-wind");
    let base = "height_m,speed_m_per_s\n0,2\n10,3\n100,4.5\n1000,7\n5000,9.5\n";
    fuzz(
        "wind profile",
        base.as_bytes(),
        &dir.join("w.csv"),
        4,
        wind_file_flies,
    );
}

/// A profile with directions (three columns): the mutants that read fly the 3-D march.
#[test]
fn the_wind_profile_reader_survives_mutated_tables_with_directions() {
    let dir = scratch("fuzz-wind-directions");
    let base = "height_m,speed_m_per_s,direction_deg\n0,2,270\n100,4.5,290\n1000,7,330\n\
                5000,9.5,20\n";
    fuzz(
        "wind profile with directions",
        base.as_bytes(),
        &dir.join("w.csv"),
        5,
        wind_file_flies,
    );
}

/// Whether the lifting body's coefficient table `p` is read, valid, and gives a finite maximum
/// altitude (an error — the reader's, the checks', no stable trim — is a refusal).
fn body_table_flies(p: &Path) -> bool {
    let mut c = Config::default();
    c.body.shape = aerostat::body::Shape::Table;
    c.body.load_coefficients_file(p, p).is_ok() && flies(&c)
}

#[test]
fn the_body_table_reader_survives_mutated_tables() {
    let dir = scratch("fuzz-body");
    let base = std::fs::read(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("queries/bodies/kite-balloon-illustrative.csv"),
    )
    .unwrap();
    fuzz("body table", &base, &dir.join("b.csv"), 6, body_table_flies);
}

#[test]
fn the_sounding_readers_survive_mutated_wyoming_and_spc_files() {
    let dir = scratch("fuzz-sounding");
    let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures");
    for (k, name) in ["sounding-wyoming.html", "sounding-spc.txt"]
        .iter()
        .enumerate()
    {
        let base = std::fs::read(fixtures.join(name)).unwrap();
        let path = dir.join(name);
        fuzz(name, &base, &path, 40 + k as u64, wind_file_flies);
    }
}

/// A set of profiles read to its end: accepted when it yields at least one usable profile and
/// no error (every profile an item, usable or skipped with its reason).
fn profile_set_reads(p: &Path) -> bool {
    use aerostat::measured::profiles::{Filters, Item, ProfileSet};
    let Ok(set) = ProfileSet::open(p, Filters::default()) else {
        return false;
    };
    let Ok(items) = set.items() else {
        return false;
    };
    let mut usable = 0;
    for item in items {
        match item {
            Ok(Item::Profile(profile)) => {
                let s = &profile.sounding;
                // what a usable profile promises the model
                assert!(s.heights_m.len() >= 2, "{}", profile.id);
                assert!(
                    s.heights_m.windows(2).all(|w| w[1] > w[0]),
                    "{}",
                    profile.id
                );
                assert!(s.speeds_m_per_s.iter().all(|v| v.is_finite() && *v >= 0.0));
                assert!(s.directions_deg.iter().all(|d| (0.0..=360.0).contains(d)));
                usable += 1;
            }
            Ok(Item::Skipped { reason, .. }) => assert!(!reason.is_empty()),
            Err(_) => return false,
        }
    }
    usable > 0
}

#[test]
fn the_profile_set_readers_survive_mutated_igra_files_and_long_tables() {
    let dir = scratch("fuzz-profiles");
    let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/climate");
    for (k, name) in ["igra2-station.txt", "long.csv"].iter().enumerate() {
        let base = std::fs::read(fixtures.join(name)).unwrap();
        let path = dir.join(name);
        fuzz(name, &base, &path, 60 + k as u64, profile_set_reads);
    }
}

/// A long table in Parquet (zstd and snappy), mutated: the footer walk, the page-header scan and
/// the crate's reader behind them meet flipped bytes, cut slices and truncation.
#[test]
fn the_parquet_long_table_reader_survives_mutated_files() {
    use parquet::basic::Compression;
    let dir = scratch("fuzz-parquet-profiles");
    for (k, codec) in [Compression::ZSTD(Default::default()), Compression::SNAPPY]
        .into_iter()
        .enumerate()
    {
        let base = common::parquet::long_table(6, 5, codec);
        let path = dir.join(format!("long{k}.parquet"));
        fuzz(
            "long.parquet",
            &base,
            &path,
            70 + k as u64,
            profile_set_reads,
        );
    }
}
