//! Shared use and interruption, with real processes: one database build for many queries (a
//! lock, taken over from a killed holder), outputs that a SIGKILL at any moment leaves complete
//! or absent, and a killed batch resumed to the same bytes as one that ran through.

mod common;

use assert_cmd::Command;
use std::path::Path;
use std::time::{Duration, Instant};

fn aerostat() -> Command {
    Command::cargo_bin("aerostat").expect("binary built")
}

/// The names in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut n: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    n.sort();
    n
}

mod concurrency {
    use super::*;

    fn query(dir: &Path) -> std::process::Child {
        std::process::Command::new(env!("CARGO_BIN_EXE_aerostat"))
            .current_dir(dir)
            .args(["query", "--x-m", "4000", "--h-m", "4000", "--json"])
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap()
    }

    #[test]
    fn two_queries_on_a_fresh_clone_run_one_build_and_both_answer() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (query(dir.path()), query(dir.path()));
        let (a, b) = (a.wait_with_output().unwrap(), b.wait_with_output().unwrap());
        assert!(a.status.success() && b.status.success());
        assert_eq!(a.stdout, b.stdout, "the same answer from the one database");
        let said = |o: &std::process::Output, what: &str| {
            String::from_utf8_lossy(&o.stderr).matches(what).count()
        };
        assert_eq!(
            said(&a, "building the design database") + said(&b, "building the design database"),
            1
        );
        assert_eq!(
            said(&a, "waiting for process") + said(&b, "waiting for process"),
            1
        );
        assert_eq!(
            names(&dir.path().join("data")),
            ["design.parquet"],
            "no lock or temporary file left"
        );
    }

    #[test]
    fn a_stale_lock_of_a_killed_build_is_taken_over() {
        let dir = tempfile::tempdir().unwrap();
        let data = dir.path().join("data");
        std::fs::create_dir_all(&data).unwrap();
        // a process id that is not running: a child that has exited
        let mut gone = std::process::Command::new("true").spawn().unwrap();
        let pid = gone.id();
        gone.wait().unwrap();
        std::fs::write(data.join(".design.parquet.lock"), pid.to_string()).unwrap();
        let out = query(dir.path()).wait_with_output().unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(String::from_utf8_lossy(&out.stderr).contains("taking over the stale lock"));
        assert!(!data.join(".design.parquet.lock").exists());
    }
}

mod kill_safety {
    use super::*;

    /// Whether `dir` holds a temporary sibling of an output that process `pid` writes.
    fn temporary(dir: &Path, pid: u32) -> bool {
        let mark = format!(".tmp-{pid}");
        std::fs::read_dir(dir)
            .unwrap()
            .any(|e| e.unwrap().file_name().to_string_lossy().contains(&mark))
    }

    /// Start `aerostat build -o out` in `dir` on a grid whose sweep is short (no wind) and whose
    /// file is large (150,000 rows, ~15 MB: a fifth of a second of writing), and SIGKILL it
    /// *while it writes*: as soon as its temporary sibling exists. Panics unless the kill landed
    /// then (the process still running, the temporary left behind by it).
    fn build_killed_while_writing(dir: &Path, out: &str) {
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_aerostat"))
            .current_dir(dir)
            .args(["build", "--wind-speed-m-per-s", "0", "--d-step-m", "0.25"])
            .args(["--length-samples", "5001", "-o", out])
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        let started = Instant::now();
        let pid = child.id();
        while !temporary(dir, pid) {
            let exited = child.try_wait().unwrap();
            assert!(
                exited.is_none(),
                "the build ended ({exited:?}) without a temporary file seen: not an atomic write"
            );
            assert!(
                started.elapsed() < Duration::from_secs(120),
                "no write began"
            );
            std::thread::sleep(Duration::from_micros(500));
        }
        child.kill().unwrap();
        let status = child.wait().unwrap();
        assert!(!status.success(), "killed, not finished");
        assert!(
            temporary(dir, pid),
            "the kill landed after the write was done"
        );
    }

    #[test]
    fn a_build_killed_while_it_writes_leaves_the_previous_file_or_none() {
        let dir = tempfile::tempdir().unwrap();
        build_killed_while_writing(dir.path(), "db.parquet");
        assert!(
            !dir.path().join("db.parquet").exists(),
            "no partial file under the name"
        );
        // a complete small database, then a rebuild killed while it writes: the old file
        // survives
        let small = [
            "build",
            "--d-min-m",
            "4",
            "--d-max-m",
            "5",
            "--length-samples",
            "11",
        ];
        aerostat()
            .current_dir(dir.path())
            .args(small)
            .args(["-o", "db.parquet"])
            .assert()
            .success();
        let before = std::fs::read(dir.path().join("db.parquet")).unwrap();
        build_killed_while_writing(dir.path(), "db.parquet");
        assert_eq!(
            std::fs::read(dir.path().join("db.parquet")).unwrap(),
            before
        );
        // the killed writer's temporary file is cleaned by the next write
        aerostat()
            .current_dir(dir.path())
            .args(small)
            .args(["-o", "db.parquet"])
            .assert()
            .success();
        assert_eq!(names(dir.path()), ["db.parquet"]);
    }
}

mod batch {
    use super::*;

    /// `n` targets spread over X, H = 300 … 5000 m (most answered exact or nearest on the
    /// small database), with ids.
    fn targets(dir: &Path, name: &str, n: usize) -> std::path::PathBuf {
        let mut text = String::from("id,drift_m,altitude_m\n");
        for k in 0..n {
            let x = 300 + (k * 7919) % 4700;
            let h = 300 + (k * 104_729) % 4200;
            text.push_str(&format!("t{k},{x},{h}\n"));
        }
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path
    }

    /// The small database (built under `name`) and a scratch folder holding `rows` targets
    /// as `targets.csv`.
    fn setup(name: &str, rows: usize) -> (std::path::PathBuf, tempfile::TempDir) {
        let db = common::build_small_db(name);
        let dir = tempfile::tempdir().unwrap();
        targets(dir.path(), "targets.csv", rows);
        (db, dir)
    }

    fn batch(dir: &Path, db: &Path, extra: &[&str]) -> std::process::Command {
        let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_aerostat"));
        c.current_dir(dir)
            .arg("batch")
            .arg("targets.csv")
            .arg("--db")
            .arg(db)
            .args(extra)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null());
        c
    }

    /// Start the batch, wait until `ready` says so (or 20 s), then SIGKILL it; whether it had
    /// already finished.
    fn killed_when(mut c: std::process::Command, ready: impl Fn() -> bool) -> bool {
        let mut child = c.spawn().unwrap();
        let started = Instant::now();
        while !ready() && started.elapsed() < Duration::from_secs(20) {
            if child.try_wait().unwrap().is_some() {
                return true;
            }
            std::thread::sleep(Duration::from_millis(2));
        }
        child.kill().unwrap();
        child.wait().unwrap();
        false
    }

    /// `aerostat batch targets.csv --db DB EXTRA…` in `d`, run to its end.
    fn answered(d: &Path, db: &Path, extra: &[&str]) -> assert_cmd::assert::Assert {
        aerostat()
            .current_dir(d)
            .args(["batch", "targets.csv", "--db"])
            .arg(db)
            .args(extra)
            .assert()
    }

    fn size(p: &Path) -> u64 {
        std::fs::metadata(p).map_or(0, |m| m.len())
    }

    #[test]
    fn a_killed_csv_batch_leaves_the_old_output_and_resumes_to_the_same_bytes() {
        // 3.5 chunks of 8192 rows
        let (db, dir) = setup("interruption-batch", 28_000);
        let d = dir.path();
        let out = d.join("out.csv");
        let partial = d.join("out.csv.partial");
        assert_eq!(
            batch(d, &db, &["-o", "whole.csv"]).status().unwrap().code(),
            Some(1),
            "nearest rows: exit 1"
        );
        let whole = std::fs::read(d.join("whole.csv")).unwrap();
        assert_eq!(whole.iter().filter(|&&b| b == b'\n').count(), 28_001);
        std::fs::copy(d.join("whole.csv"), &out).unwrap();
        // killed after its first chunk: the old output stands, the rows so far are in the
        // partial file
        let header = 300;
        let finished = killed_when(batch(d, &db, &["-o", "out.csv"]), || {
            size(&partial) > header
        });
        assert!(!finished, "the batch ran through before it could be killed");
        assert_eq!(
            std::fs::read(&out).unwrap(),
            whole,
            "the previous output is untouched"
        );
        // (the rows reach the file in the writer's 8 kB blocks: the kill may cut one)
        let first = size(&partial);
        assert!(first > header, "{first} bytes written before the kill");
        // killed again at other moments, each resuming where the last stopped: early (loading
        // the database or checking the kept rows) and once the partial file has grown
        for ready_after in [Duration::from_millis(40), Duration::from_millis(0)] {
            let at = size(&partial);
            let started = Instant::now();
            killed_when(batch(d, &db, &["-o", "out.csv", "--resume"]), || {
                started.elapsed() >= ready_after
                    && (!ready_after.is_zero() || size(&partial) > at + 1000)
            });
            assert_eq!(std::fs::read(&out).unwrap(), whole);
        }
        // a row cut in half by the kill is answered again
        let cut = size(&partial) - 37;
        std::fs::OpenOptions::new()
            .write(true)
            .open(&partial)
            .unwrap()
            .set_len(cut)
            .unwrap();
        let done = answered(d, &db, &["-o", "out.csv", "--resume"])
            .get_output()
            .clone();
        assert_eq!(
            done.status.code(),
            Some(1),
            "{}",
            String::from_utf8_lossy(&done.stderr)
        );
        let said = String::from_utf8_lossy(&done.stdout);
        assert!(
            said.contains("28000 rows") && said.contains("resumed from"),
            "{said}"
        );
        assert_eq!(
            std::fs::read(&out).unwrap(),
            whole,
            "resumed = run through, byte for byte"
        );
        assert_eq!(
            names(d),
            ["out.csv", "targets.csv", "whole.csv"],
            "nothing left behind"
        );
    }

    #[test]
    fn a_partial_output_of_other_inputs_is_not_resumed_and_a_new_run_starts_over() {
        let (db, dir) = setup("interruption-mismatch", 20_000);
        let d = dir.path();
        let partial = d.join("out.csv.partial");
        killed_when(batch(d, &db, &["-o", "out.csv"]), || size(&partial) > 300);
        let resume = |extra: &[&str]| {
            answered(
                d,
                &db,
                &[&["-o", "out.csv", "--resume"][..], extra].concat(),
            )
            .code(2)
        };
        // other limits: the options the rows depend on are recorded
        resume(&["--max-stress-pa", "5e7"]).stderr(predicates::str::contains(
            "made with other inputs (constraints = ",
        ));
        // another target list under the same name: its first rows differ
        let mut other = std::fs::read_to_string(d.join("targets.csv")).unwrap();
        other = other.replacen("t0,300,300", "t0,301,300", 1);
        std::fs::write(d.join("targets.csv"), other).unwrap();
        resume(&[]).stderr(predicates::str::contains(
            "its row 1 (id \"t0\") is not row 1 of the target list",
        ));
        assert!(partial.exists(), "a refused resume keeps the partial file");
        // resuming needs a CSV file
        answered(d, &db, &["-o", "out.parquet", "--resume"])
            .code(2)
            .stderr(predicates::str::contains(
                "--resume continues a CSV output file",
            ));
        // without --resume the partial file is removed and the batch starts over
        answered(d, &db, &["-o", "out.csv"])
            .code(1)
            .stderr(predicates::str::contains("removing"));
        assert_eq!(names(d), ["out.csv", "targets.csv"]);
    }

    #[test]
    fn two_batches_into_one_output_the_second_is_refused() {
        let (db, dir) = setup("interruption-lock", 20_000);
        let d = dir.path();
        let mut first = batch(d, &db, &["-o", "out.csv"]).spawn().unwrap();
        let lock = d.join(".out.csv.lock");
        let started = Instant::now();
        while !lock.exists() && started.elapsed() < Duration::from_secs(20) {
            std::thread::sleep(Duration::from_millis(2));
        }
        answered(d, &db, &["-o", "out.csv"])
            .code(2)
            .stderr(predicates::str::contains(
                "out.csv is being written by process",
            ));
        assert_eq!(first.wait().unwrap().code(), Some(1));
        assert_eq!(names(d), ["out.csv", "targets.csv"]);
    }

    #[test]
    fn killed_parquet_and_json_batches_leave_nothing_and_the_next_run_no_stray_files() {
        let (db, dir) = setup("interruption-formats", 20_000);
        let d = dir.path();
        for out in ["out.parquet", "out.json"] {
            let temporary = || names(d).iter().any(|n| n.contains(".tmp-"));
            let finished = killed_when(batch(d, &db, &["-o", out]), temporary);
            assert!(!finished);
            assert!(!d.join(out).exists(), "no partial {out}");
            assert_eq!(
                batch(d, &db, &["-o", out]).status().unwrap().code(),
                Some(1)
            );
        }
        assert_eq!(names(d), ["out.json", "out.parquet", "targets.csv"]);
    }
}

mod design_batch {
    use super::*;

    /// `design-batch` killed while it builds its seed database and again while it answers:
    /// no output under the name, nothing half-written in data/, and the next run completes
    /// with nothing stray left.
    #[test]
    fn a_killed_design_batch_leaves_nothing_and_the_next_run_completes() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        let shipped = std::fs::read_to_string(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("queries/robust.csv"),
        )
        .unwrap();
        let mut lines = shipped.lines();
        let mut text = format!("{}\n", lines.next().unwrap());
        let rows: Vec<&str> = lines.filter(|l| l.contains(",2,4,")).collect();
        assert!(!rows.is_empty());
        for k in 0..12 {
            let row = rows[k % rows.len()];
            let (_, rest) = row.split_once(',').unwrap();
            text.push_str(&format!("r{k},{rest}\n"));
        }
        std::fs::write(d.join("req.csv"), text).unwrap();
        let run = || {
            let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_aerostat"));
            c.current_dir(d)
                .args(["design-batch", "req.csv", "-o", "out.csv"])
                .stdout(std::process::Stdio::null())
                .stderr(std::process::Stdio::null());
            c
        };
        let stray = |dir: &Path| {
            dir.is_dir()
                && names(dir)
                    .iter()
                    .any(|n| n.contains(".tmp-") || n.ends_with(".lock"))
        };
        // how long a whole cold run takes here, in a scratch copy: the kills below come at
        // fractions of it, so each lands inside the run on any machine
        let copy = tempfile::tempdir().unwrap();
        std::fs::copy(d.join("req.csv"), copy.path().join("req.csv")).unwrap();
        let start = std::time::Instant::now();
        let whole = run().current_dir(copy.path()).status().unwrap();
        let cold = start.elapsed();
        assert!(whole.code().is_some_and(|c| c <= 1), "{whole:?}");
        for fraction in [0.1, 0.4] {
            let wait = cold.mul_f64(fraction);
            let mut child = run().spawn().unwrap();
            std::thread::sleep(wait);
            let finished = child.try_wait().unwrap().is_some();
            child.kill().ok();
            child.wait().unwrap();
            assert!(!finished, "the run ended within {wait:?} of its {cold:?}");
            assert!(
                !d.join("out.csv").exists(),
                "no partial output after {wait:?}"
            );
        }
        let status = run().status().unwrap();
        assert!(status.code().is_some_and(|c| c <= 1), "{status:?}");
        let out = std::fs::read_to_string(d.join("out.csv")).unwrap();
        assert_eq!(out.lines().count(), 13, "{out}");
        assert!(
            !stray(d) && !stray(&d.join("data")),
            "{:?}",
            names(&d.join("data"))
        );
    }
}
