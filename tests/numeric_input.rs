//! Every numeric command-line flag and config field given values from the whole f64 range
//! (issue 15, part 2): zero of both signs, a subnormal, tiny, negative, huge, infinite and NaN.
//! Property: exit 0 or 1 with finite numbers in every output (JSON on stdout, the database,
//! CSV and SVG files), or exit 2 with a message naming the flag or field; never a panic, a hang
//! or a NaN. The flags are read from each command's `--help`, so a new flag is tested without
//! being listed here.

mod common;

use std::collections::BTreeSet;

use aerostat::config::PARAMETERS;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The values every field is given (`--flag=VALUE`, so that a negative one is a value).
const VALUES: [&str; 14] = [
    "0", "-0", "5e-324", "1e-300", "1e-9", "-1", "0.5", "7", "1e9", "1e300", "-1e300", "inf",
    "-inf", "NaN",
];

/// Value names of numeric flags in the help text (`--diameter-m <M>`).
const NUMERIC: [&str; 20] = [
    "A",
    "DEG",
    "DEG_PER_KM",
    "ALPHA",
    "BYTES",
    "FACTOR",
    "I/N",
    "KG",
    "KG_PER_M3",
    "M",
    "M_PER_S",
    "N",
    "PA",
    "PORT",
    "RTOL",
    "S",
    "SF",
    "SPEC",
    "A:B",
    "M,…",
];

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_aerostat")
}

/// The numeric flags of `command` (words, e.g. `["plot", "query"]`), from its help.
fn numeric_flags(command: &[&str]) -> BTreeSet<String> {
    let out = Command::new(bin())
        .args(command)
        .arg("--help")
        .output()
        .unwrap();
    let help = String::from_utf8(out.stdout).unwrap();
    let mut flags = BTreeSet::new();
    for word in help.split_whitespace().collect::<Vec<_>>().windows(2) {
        if let (Some(flag), Some(value)) = (
            word[0].strip_prefix("--"),
            word[1].strip_prefix('<').and_then(|v| v.strip_suffix('>')),
        ) {
            // a value name of a numeric kind, or a design parameter's flag whatever its value
            // name (the table defines them: a new one is covered without an edit here)
            let parameter = PARAMETERS.iter().any(|p| p.flag() == word[0]);
            if NUMERIC.contains(&value) || parameter {
                flags.insert(flag.to_owned());
            }
        }
    }
    flags
}

/// A set of profiles (an IGRA 2 file with heights) and a lifting body's table, for the commands
/// that need them.
const SET: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/fixtures/climate/igra2-station.txt"
);
const KITE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/queries/bodies/kite-balloon-illustrative.csv"
);

/// The subcommands `aerostat WORDS --help` lists (without `help`).
fn subcommands(words: &[&str]) -> Vec<String> {
    let out = Command::new(bin())
        .args(words)
        .arg("--help")
        .output()
        .unwrap();
    let help = String::from_utf8(out.stdout).unwrap();
    help.split("Commands:")
        .nth(1)
        .unwrap_or("")
        .split("\n\n")
        .next()
        .unwrap_or("")
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .filter(|c| *c != "help")
        .map(str::to_owned)
        .collect()
}

/// What one run gave.
struct Run {
    code: i32,
    stdout: String,
    stderr: String,
}

/// Run `args` in `dir`, killed after `limit` (a hang fails the test). The pipes are drained
/// by threads, so a long output cannot stall the child.
fn run(dir: &Path, args: &[String], limit: Duration) -> Run {
    use std::io::Read;
    let mut child = Command::new(bin())
        .current_dir(dir)
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let drain = |mut pipe: Box<dyn Read + Send>| {
        std::thread::spawn(move || {
            let mut text = Vec::new();
            pipe.read_to_end(&mut text).ok();
            String::from_utf8_lossy(&text).into_owned()
        })
    };
    let stdout = drain(Box::new(child.stdout.take().unwrap()));
    let stderr = drain(Box::new(child.stderr.take().unwrap()));
    let started = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if started.elapsed() > limit {
            child.kill().ok();
            child.wait().ok();
            return Run {
                code: -2,
                stdout: String::new(),
                stderr: format!("hung for {limit:?}"),
            };
        }
        std::thread::sleep(Duration::from_millis(2));
    };
    Run {
        code: status.code().unwrap_or(-1),
        stdout: stdout.join().unwrap(),
        stderr: stderr.join().unwrap(),
    }
}

/// The paths of JSON nulls in `v` (array indices as `[]`).
fn nulls(v: &serde_json::Value, at: &str, found: &mut BTreeSet<String>) {
    match v {
        serde_json::Value::Null => {
            found.insert(at.to_owned());
        }
        serde_json::Value::Array(a) => a.iter().for_each(|x| nulls(x, &format!("{at}[]"), found)),
        serde_json::Value::Object(o) => o
            .iter()
            .for_each(|(k, x)| nulls(x, &format!("{at}.{k}"), found)),
        _ => {}
    }
}

/// No NaN or infinity written as text (CSV cells, SVG coordinates, a report).
fn assert_no_nan_text(text: &str, what: &str) {
    for bad in ["NaN", "inf", "Infinity"] {
        let hit = text.match_indices(bad).any(|(i, _)| {
            let before = text[..i].chars().next_back();
            let after = text[i + bad.len()..].chars().next();
            !before.is_some_and(char::is_alphanumeric) && !after.is_some_and(char::is_alphanumeric)
        });
        assert!(!hit, "{what} holds {bad}");
    }
}

/// One command under test: its words, the arguments that make a valid run of it, the files it
/// writes, and which flags to vary.
struct Case {
    command: Vec<&'static str>,
    base: Vec<String>,
    files: Vec<&'static str>,
    flags: BTreeSet<String>,
}

/// Check every flag × value of `case` in `dir` against the property: the number of runs, and
/// what broke it (one line per run).
fn check(case: &Case, dir: &Path, failures: &mut Vec<String>) -> usize {
    let words: Vec<String> = case.command.iter().map(|w| (*w).to_owned()).collect();
    let with = |extra: &[String]| -> Vec<String> {
        let mut a = words.clone();
        // the varied flag replaces the base's own value for it
        let skip: BTreeSet<&str> = extra
            .iter()
            .filter_map(|e| e.split_once('=').map(|(f, _)| f))
            .collect();
        let mut base = case.base.iter();
        while let Some(b) = base.next() {
            if skip.contains(b.as_str()) {
                base.next();
            } else {
                a.push(b.clone());
            }
        }
        a.extend_from_slice(extra);
        a
    };
    let limit = Duration::from_secs(60);
    let baseline = run(dir, &with(&[]), limit);
    assert!(
        baseline.code == 0 || baseline.code == 1,
        "the base run fails: {}",
        baseline.stderr
    );
    let json = |r: &Run| serde_json::from_str::<serde_json::Value>(&r.stdout).ok();
    let mut allowed = BTreeSet::new();
    if let Some(v) = json(&baseline) {
        nulls(&v, "", &mut allowed);
    }
    let mut runs = 0;
    for flag in &case.flags {
        for value in VALUES {
            let args = with(&[format!("--{flag}={value}")]);
            for f in &case.files {
                std::fs::remove_file(dir.join(f)).ok();
            }
            let r = run(dir, &args, limit);
            runs += 1;
            let what = format!("aerostat {}", args.join(" "));
            let outcome = std::panic::catch_unwind(|| match r.code {
                0 | 1 => {
                    if let Some(v) = json(&r) {
                        let mut found = BTreeSet::new();
                        nulls(&v, "", &mut found);
                        let new: Vec<_> = found.difference(&allowed).collect();
                        assert!(new.is_empty(), "null (NaN) at {new:?}");
                    } else {
                        assert_no_nan_text(&r.stdout, "stdout");
                    }
                    for f in &case.files {
                        check_file(&dir.join(f));
                    }
                }
                2 => {
                    let named = names(flag).iter().any(|n| r.stderr.contains(n.as_str()));
                    assert!(named, "exit 2 without naming {flag}: {}", r.stderr.trim());
                    assert!(!r.stderr.contains("panicked"), "{}", r.stderr.trim());
                }
                c => panic!(
                    "exit {c} (a panic, a signal or a hang): {}",
                    r.stderr.trim()
                ),
            });
            if let Err(e) = outcome {
                failures.push(format!("{what}: {}", panic_text(&e)));
            }
        }
    }
    runs
}

/// The names a message may give `flag` by: the flag itself, its field (dashes as
/// underscores, with or without a section prefix such as `tether_`), and the library's name of
/// the short question flags (`--d-m` is `diameter_m`).
fn names(flag: &str) -> Vec<String> {
    let field = flag.replace('-', "_");
    let mut n = vec![format!("--{flag}"), field.clone()];
    if let Some((_, rest)) = field.split_once('_').filter(|(_, r)| r.contains('_')) {
        n.push(rest.to_owned());
    }
    let alias = match flag {
        "d-m" => "diameter_m",
        "l-m" => "length_m",
        "x-m" => "drift_m",
        "h-m" => "altitude_m",
        "wind-speed-m-per-s" => "speed_m_per_s",
        _ => "",
    };
    if !alias.is_empty() {
        n.push(alias.to_owned());
    }
    n
}

/// A written output holds finite values only.
fn check_file(path: &Path) {
    let Some(ext) = path.extension().and_then(|e| e.to_str()) else {
        return;
    };
    if !path.exists() {
        panic!("answered but wrote no {}", path.display());
    }
    match ext {
        "parquet" => {
            let meta = aerostat::store::read_metadata(path).unwrap_or_else(|e| panic!("{e}"));
            if meta.wind_axis_m_per_s.is_some() {
                let t = aerostat::store::load_axis(path).unwrap_or_else(|e| panic!("{e}"));
                for (w, rows) in t.values.iter().enumerate() {
                    for (k, row) in rows.iter().enumerate() {
                        if let Some(row) = row {
                            assert!(
                                row.iter().all(|x| x.is_finite()),
                                "wind {w} row {k}: {row:?}"
                            );
                        }
                    }
                }
                return;
            }
            let t = aerostat::store::load(path).unwrap_or_else(|e| panic!("{e}"));
            for (c, v) in &t.values {
                for (k, x) in v.iter().enumerate() {
                    assert!(!t.ok[k] || x.is_finite(), "{c} row {k} = {x}");
                }
            }
        }
        _ => assert_no_nan_text(
            &std::fs::read_to_string(path).unwrap(),
            &path.display().to_string(),
        ),
    }
}

fn panic_text(e: &Box<dyn std::any::Any + Send>) -> String {
    e.downcast_ref::<String>()
        .cloned()
        .or_else(|| e.downcast_ref::<&str>().map(|s| (*s).to_owned()))
        .unwrap_or_default()
}

/// Fail with every line of `failures`.
fn assert_none(failures: &[String], runs: usize) {
    eprintln!("{runs} runs, {} failures", failures.len());
    assert!(
        failures.is_empty(),
        "{} of {runs} runs broke the property:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

fn strings(a: &[&str]) -> Vec<String> {
    a.iter().map(|s| (*s).to_owned()).collect()
}

/// The design flags (the config's fields as flags), shared by every command that runs a model.
fn design_flags() -> BTreeSet<String> {
    let flags = numeric_flags(&["config"]);
    assert!(flags.len() >= 15, "{flags:?}");
    flags
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn every_design_flag_on_the_forward_commands() {
    let dir = scratch("numeric-forward");
    let design = design_flags();
    let mut runs = 0;
    let mut failures = Vec::new();
    for (command, base) in [
        (vec!["profile"], strings(&["--length-m", "1000", "--json"])),
        (vec!["ascent"], strings(&["--json"])),
    ] {
        let mut flags = numeric_flags(&command);
        assert!(design.is_subset(&flags));
        if command == ["ascent"] {
            flags = design.clone();
        }
        let case = Case {
            command,
            base,
            files: vec![],
            flags,
        };
        runs += check(&case, &dir, &mut failures);
    }
    assert_none(&failures, runs);
}

#[test]
fn every_own_flag_of_the_other_commands() {
    let db = common::build_small_db("numeric-own");
    let dir = scratch("numeric-own");
    std::fs::write(
        dir.join("targets.csv"),
        "id,drift_m,altitude_m\na,4000,4000\nb,2000,1500\n",
    )
    .unwrap();
    let db = db.to_string_lossy().into_owned();
    let design = design_flags();
    let mut runs = 0;
    let mut failures = Vec::new();
    let cases = [
        (
            vec!["verify"],
            vec!["--length-m", "1000", "--elements", "20", "--json"],
            vec![],
        ),
        (
            vec!["envelope"],
            vec![
                "--d-m",
                "8",
                "--l-m",
                "1000",
                "--wind-m-per-s",
                "1:3",
                "--samples",
                "3",
                "--json",
            ],
            vec![],
        ),
        (
            vec!["query"],
            vec!["--x-m", "4000", "--h-m", "4000", "--db", &db, "--json"],
            vec![],
        ),
        (
            vec!["batch"],
            vec!["targets.csv", "--db", &db, "-o", "results.csv"],
            vec!["results.csv"],
        ),
        (
            vec!["build"],
            vec![
                "--d-min-m",
                "4",
                "--d-max-m",
                "5",
                "--length-samples",
                "5",
                "-o",
                "db.parquet",
            ],
            vec!["db.parquet"],
        ),
        (
            vec!["plot", "query"],
            vec!["--x-m", "4000", "--h-m", "4000", "--db", &db, "-o", "q.svg"],
            vec!["q.svg"],
        ),
        (
            vec!["plot", "ascent"],
            vec!["--lengths-m", "1000", "-o", "a.svg"],
            vec!["a.svg"],
        ),
        (
            vec!["plot", "verify"],
            vec!["--length-m", "1000", "--elements", "20", "-o", "v.svg"],
            vec!["v.svg"],
        ),
        (
            vec!["plot", "envelope"],
            vec![
                "--d-m",
                "8",
                "--l-m",
                "1000",
                "--wind-m-per-s",
                "1:3",
                "--samples",
                "3",
                "-o",
                "e.svg",
            ],
            vec!["e.svg"],
        ),
        (
            vec!["climate"],
            vec!["--profiles", SET, "--d-m", "6", "--l-m", "1000", "--json"],
            vec![],
        ),
        (
            vec!["plot", "climate"],
            vec![
                "--profiles",
                SET,
                "--d-m",
                "6",
                "--l-m",
                "1000",
                "-o",
                "c.svg",
            ],
            vec!["c.svg"],
        ),
        (
            vec!["plot", "windrose"],
            vec!["--profiles", SET, "-o", "r.svg"],
            vec!["r.svg"],
        ),
        (
            vec!["plot", "trim"],
            vec!["--body", KITE, "-o", "t.svg"],
            vec!["t.svg"],
        ),
    ];
    for (command, base, files) in cases {
        let flags: BTreeSet<String> = numeric_flags(&command)
            .difference(&design)
            .cloned()
            .collect();
        assert!(
            !flags.is_empty(),
            "{command:?} has no numeric flags of its own"
        );
        let case = Case {
            command,
            base: strings(&base),
            files,
            flags,
        };
        runs += check(&case, &dir, &mut failures);
    }
    assert_none(&failures, runs);
}

/// `design`'s own flags (the requirements and the wind range; `plot design` parses the same
/// arguments). Its seed database for 2–4 m/s is built once, in this test's folder.
#[test]
fn every_requirement_flag_of_the_robust_design() {
    let dir = scratch("numeric-design");
    let design = design_flags();
    let flags: BTreeSet<String> = numeric_flags(&["design"])
        .difference(&design)
        .cloned()
        .collect();
    assert!(flags.len() >= 9, "{flags:?}");
    let case = Case {
        command: vec!["design"],
        base: strings(&[
            "--wind-m-per-s",
            "2:4",
            "--min-altitude-m",
            "1000",
            "--json",
        ]),
        files: vec![],
        flags,
    };
    let mut failures = Vec::new();
    let runs = check(&case, &dir, &mut failures);
    assert_none(&failures, runs);
}

#[test]
fn every_numeric_config_field() {
    let dir = scratch("numeric-config");
    let out = Command::new(bin()).arg("config").output().unwrap();
    let defaults: toml::Table = toml::from_str(&String::from_utf8(out.stdout).unwrap()).unwrap();
    let mut fields = Vec::new();
    for (section, table) in &defaults {
        let Some(table) = table.as_table() else {
            continue;
        };
        for (key, v) in table {
            if v.is_float() || v.is_integer() {
                fields.push((section.clone(), key.clone()));
            }
        }
    }
    assert!(fields.len() >= 15, "{fields:?}");
    let toml_value = |v: &str| match v {
        "NaN" => "nan".to_owned(),
        "inf" | "-inf" => v.to_owned(),
        v if v.contains('e') || v.contains('.') => v.to_owned(),
        v => format!("{v}.0"),
    };
    let mut runs = 0;
    let mut failures = Vec::new();
    for (section, key) in &fields {
        for value in VALUES {
            let mut t = defaults.clone();
            let text = format!("[{section}]\n{key} = {}\n", toml_value(value));
            let patch: toml::Table = toml::from_str(&text).unwrap();
            t[section.as_str()][key.as_str()] = patch[section.as_str()][key.as_str()].clone();
            let file = dir.join("site.toml");
            std::fs::write(&file, toml::to_string(&t).unwrap()).unwrap();
            let args = strings(&[
                "profile",
                "--config",
                "site.toml",
                "--length-m",
                "1000",
                "--json",
            ]);
            let r = run(&dir, &args, Duration::from_secs(60));
            runs += 1;
            let what = format!("{section}.{key} = {value}");
            let outcome = std::panic::catch_unwind(|| match r.code {
                0 | 1 => {
                    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
                    let mut found = BTreeSet::new();
                    nulls(&v, "", &mut found);
                    assert!(found.is_empty(), "null (NaN) at {found:?}");
                }
                2 => assert!(
                    r.stderr.contains(key.as_str()),
                    "exit 2 without naming {key}: {}",
                    r.stderr.trim()
                ),
                c => panic!("exit {c}: {}", r.stderr.trim()),
            });
            if let Err(e) = outcome {
                failures.push(format!("{what}: {}", panic_text(&e)));
            }
        }
    }
    assert_none(&failures, runs);
}

/// A negative number after a numeric flag, written the usual way (`--diameter-m -1e-9`, a
/// space, not `=`), is that flag's value: the same exit code and answer or message as the `=`
/// form (stderr's progress lines aside: a seed database is built on the first run only), and
/// an error names the flag or its field (never clap's "unexpected argument '-1'"). Every
/// numeric flag of every command, from the commands' `--help`, given `-1e-9` and `-inf`.
#[test]
fn a_negative_value_after_a_space_is_the_flags_value() {
    let db = common::build_small_db("numeric-negative");
    let dir = scratch("numeric-negative");
    std::fs::write(
        dir.join("targets.csv"),
        "id,drift_m,altitude_m\na,4000,4000\n",
    )
    .unwrap();
    // a flag whose range takes a negative value (--veer-deg-per-km) runs the command itself
    std::fs::write(
        dir.join("design-targets.csv"),
        "id,wind_min_m_per_s,wind_max_m_per_s,min_altitude_m\na,2,4,1000\n",
    )
    .unwrap();
    let db = db.to_string_lossy().into_owned();
    let cases: Vec<(Vec<&str>, Vec<&str>)> = vec![
        (vec!["ascent"], vec!["--json"]),
        (vec!["profile"], vec!["--length-m", "1000", "--json"]),
        (
            vec!["verify"],
            vec!["--length-m", "1000", "--elements", "20", "--json"],
        ),
        (vec!["config"], vec![]),
        (
            vec!["build"],
            vec!["--d-min-m", "4", "--d-max-m", "5", "-o", "db.parquet"],
        ),
        (
            vec!["query"],
            vec!["--x-m", "4000", "--h-m", "4000", "--db", &db, "--json"],
        ),
        (
            vec!["batch"],
            vec!["targets.csv", "--db", &db, "-o", "out.csv"],
        ),
        (
            vec!["envelope"],
            vec![
                "--d-m",
                "8",
                "--l-m",
                "1000",
                "--wind-m-per-s",
                "1:3",
                "--samples",
                "3",
            ],
        ),
        (
            vec!["design"],
            vec!["--wind-m-per-s", "2:4", "--min-altitude-m", "1000"],
        ),
        (
            vec!["design-batch"],
            vec!["design-targets.csv", "-o", "d.csv"],
        ),
        (vec!["sql"], vec!["--db", &db, "SELECT 1"]),
        (vec!["serve"], vec!["--db", &db]),
        (
            vec!["plot", "ascent"],
            vec!["--lengths-m", "1000", "-o", "a.svg"],
        ),
        (vec!["plot", "map"], vec!["--db", &db, "-o", "m.svg"]),
        (
            vec!["plot", "query"],
            vec!["--x-m", "4000", "--h-m", "4000", "--db", &db, "-o", "q.svg"],
        ),
        (
            vec!["plot", "verify"],
            vec!["--length-m", "1000", "--elements", "20", "-o", "v.svg"],
        ),
        (
            vec!["plot", "envelope"],
            vec![
                "--d-m",
                "8",
                "--l-m",
                "1000",
                "--wind-m-per-s",
                "1:3",
                "--samples",
                "3",
                "-o",
                "e.svg",
            ],
        ),
        (
            vec!["plot", "design"],
            vec![
                "--wind-m-per-s",
                "2:4",
                "--min-altitude-m",
                "1000",
                "-o",
                "d.svg",
            ],
        ),
        (
            vec!["climate"],
            vec!["--profiles", SET, "--d-m", "6", "--l-m", "1000", "--json"],
        ),
        (
            vec!["plot", "climate"],
            vec![
                "--profiles",
                SET,
                "--d-m",
                "6",
                "--l-m",
                "1000",
                "-o",
                "c.svg",
            ],
        ),
        (
            vec!["plot", "windrose"],
            vec!["--profiles", SET, "-o", "r.svg"],
        ),
        (vec!["plot", "trim"], vec!["--body", KITE, "-o", "t.svg"]),
    ];
    // every command of the CLI is tried (its --help lists them; `plot`'s kinds each)
    let tried: BTreeSet<String> = cases.iter().map(|(c, _)| c.join(" ")).collect();
    let mut commands = subcommands(&[]);
    commands.retain(|c| c != "plot");
    commands.extend(
        subcommands(&["plot"])
            .into_iter()
            .map(|k| format!("plot {k}")),
    );
    let untried: Vec<&String> = commands.iter().filter(|c| !tried.contains(*c)).collect();
    assert!(untried.is_empty(), "commands no case tries: {untried:?}");
    let limit = Duration::from_secs(60);
    let mut failures = Vec::new();
    let mut runs = 0;
    let mut flags_seen = 0;
    for (command, base) in &cases {
        let flags = numeric_flags(command);
        flags_seen += flags.len();
        for flag in &flags {
            // the two spellings clap's own number check misread (an exponent's sign, a word);
            // each is refused by the flag's range wherever it has one, so no model runs
            for value in ["-1e-9", "-inf"] {
                let mut spaced = strings(command);
                let mut joined = spaced.clone();
                // the base's own value of the flag gives way to the varied one
                let mut rest = base.iter();
                while let Some(b) = rest.next() {
                    if b.strip_prefix("--") == Some(flag.as_str()) {
                        rest.next();
                    } else {
                        spaced.push((*b).to_owned());
                        joined.push((*b).to_owned());
                    }
                }
                spaced.extend([format!("--{flag}"), value.to_owned()]);
                joined.push(format!("--{flag}={value}"));
                let (a, b) = (run(&dir, &spaced, limit), run(&dir, &joined, limit));
                runs += 2;
                let what = format!("aerostat {}", spaced.join(" "));
                if a.stderr.contains("unexpected argument") || a.stderr.contains("to pass '-") {
                    failures.push(format!("{what}: read as a flag: {}", a.stderr.trim()));
                } else if a.code != b.code
                    || (a.code == 2 && a.stderr != b.stderr)
                    || (a.code != 2 && without_timings(&a.stdout) != without_timings(&b.stdout))
                {
                    failures.push(format!(
                        "{what}: exit {} ({}) where the = form gives exit {} ({})",
                        a.code,
                        a.stderr.trim(),
                        b.code,
                        b.stderr.trim()
                    ));
                } else if a.code == 2 && !names(flag).iter().any(|n| a.stderr.contains(n.as_str()))
                {
                    failures.push(format!(
                        "{what}: exit 2 without naming it: {}",
                        a.stderr.trim()
                    ));
                } else if a.code != 0 && a.code != 1 && a.code != 2 {
                    failures.push(format!("{what}: exit {}: {}", a.code, a.stderr.trim()));
                }
            }
        }
    }
    // the flags were found (the help's value names), the design flags on every model command
    assert!(flags_seen >= 150, "{flags_seen} numeric flags");
    assert_none(&failures, runs);
}

/// `text` without the times it reports (a number followed by `s` or `ms`: `0.1 s →`), which
/// differ between two runs of the same command.
fn without_timings(text: &str) -> String {
    let words: Vec<&str> = text.split_whitespace().collect();
    let unit = |w: Option<&&str>| w.is_some_and(|w| matches!(w.trim_end_matches(','), "s" | "ms"));
    words
        .iter()
        .enumerate()
        .filter(|&(k, w)| !(w.parse::<f64>().is_ok() && unit(words.get(k + 1))))
        .map(|(_, w)| *w)
        .collect::<Vec<_>>()
        .join(" ")
}
