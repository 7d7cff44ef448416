//! What no client can make `aerostat serve` do: hold a worker past the time limit (a slow reader,
//! a seed build), write a file after its 503, hold a thread by dribbling after its answer, keep
//! a complete request out with slow heads in every slot; and what a stopped server leaves
//! behind: nothing (SIGTERM), or folders the next server removes (SIGKILL).

mod common;

use common::server::{get_json, request, serve, Served};
use std::io::{Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("serve-bounds")
        .join(name);
    std::fs::remove_dir_all(&d).ok();
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The CPU time the server has used [s] (user + system, from /proc; None elsewhere).
fn cpu_seconds(s: &Served) -> Option<f64> {
    let stat = std::fs::read_to_string(format!("/proc/{}/stat", s.child.id())).ok()?;
    let rest = stat.rsplit_once(')')?.1;
    let fields: Vec<&str> = rest.split_whitespace().collect();
    // after the state: ppid … utime is field 14 of the whole line, the 12th after ')'
    let ticks: f64 = fields.get(11)?.parse::<f64>().ok()? + fields.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

/// The server's scratch folders (in its own temporary folder).
fn scratch_folders(s: &Served) -> Vec<PathBuf> {
    std::fs::read_dir(s.tmp.path())
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("aerostat-serve-"))
        })
        .collect()
}

/// A long table of `n` profiles of two levels (CSV).
fn profiles(n: usize) -> Vec<u8> {
    let mut t = String::from("profile_id,height_m,speed_m_per_s\n");
    for k in 0..n {
        t.push_str(&format!("p{k},0,{}\np{k},2000,{}\n", 2 + k % 5, 6 + k % 7));
    }
    t.into_bytes()
}

/// Whether the server stays idle for a moment: the CPU it uses over half a second is a small
/// part of what work in hand would take on its cores.
fn idle(s: &Served) -> bool {
    let Some(a) = cpu_seconds(s) else {
        return true;
    };
    std::thread::sleep(Duration::from_millis(500));
    cpu_seconds(s).is_some_and(|b| b - a < 0.15)
}

#[test]
fn a_seed_build_stopped_by_the_time_limit_writes_nothing_and_frees_its_worker() {
    let d = dir("seed");
    let cache = d.join("cache");
    let s = serve(
        &d.join("design.parquet"),
        &[
            "--time-limit-s",
            "0.3",
            "--workers",
            "1",
            "--seed-cache",
            cache.to_str().unwrap(),
        ],
    );
    let (status, doc) = get_json(s.port, "/api/design?wind_m_per_s=2:5&min_altitude_m=3000");
    assert_eq!(status, 503, "{doc}");
    // the 503 came once the build had stopped: nothing is written after it, no core is busy
    assert!(idle(&s), "the server still computes after its 503");
    let written: Vec<_> = std::fs::read_dir(&cache)
        .map(|r| r.flatten().map(|e| e.file_name()).collect())
        .unwrap_or_default();
    assert!(written.is_empty(), "{written:?}");
    // the one worker is free again: a quick request gets it
    let (status, doc) = get_json(s.port, "/api/ascent");
    assert_eq!(status, 200, "{doc}");
}

#[test]
fn reading_an_uploaded_set_stops_at_the_time_limit() {
    let d = dir("reader");
    let s = serve(
        &d.join("design.parquet"),
        &["--time-limit-s", "0.3", "--max-body-bytes", "100000000"],
    );
    // an availability design reads the whole set before its search: 150,000 profiles, far
    // longer to read and search than the limit (the reader's checks of the cancel token are
    // tested one by one in measured::profiles)
    let body = profiles(150_000);
    let (status, _, answer) = request(s.port, "POST", "/api/design?availability=0.9", &body);
    assert_eq!(status, 503, "{}", String::from_utf8_lossy(&answer));
    assert!(idle(&s), "the server still reads after its 503");
    assert!(scratch_folders(&s).is_empty(), "{:?}", scratch_folders(&s));
}

#[test]
fn a_client_dribbling_after_its_answer_is_let_go() {
    let d = dir("dribble");
    let s = serve(&d.join("design.parquet"), &[]);
    let mut c = TcpStream::connect(("127.0.0.1", s.port)).unwrap();
    // a body announced longer than it is sent: the answer (400) comes after the read timeout
    // is not waited for, as the server refuses the unknown endpoint at once
    write!(
        c,
        "POST /api/nope HTTP/1.1\r\nHost: localhost:{}\r\nContent-Length: 5\r\n\r\n12345",
        s.port
    )
    .unwrap();
    let mut head = [0u8; 12];
    c.read_exact(&mut head).unwrap();
    assert_eq!(&head[9..12], b"404");
    // a byte every 100 ms after the answer: the server stops reading within its drain
    // deadline (1 s) and closes the connection, so that a write fails (the end of the
    // answer's stream alone is not it: the server shuts its sending side after answering)
    let started = Instant::now();
    let mut ended = false;
    while started.elapsed() < Duration::from_secs(6) {
        if c.write_all(b"x").is_err() {
            ended = true;
            break;
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    assert!(ended, "the server held the connection for 6 s");
    assert!(
        started.elapsed() < Duration::from_secs(4),
        "let go after {:?} (the drain's deadline is 1 s)",
        started.elapsed()
    );
}

#[test]
fn slow_heads_in_every_slot_give_way_to_a_complete_request() {
    let d = dir("slow-heads");
    let s = serve(
        &d.join("design.parquet"),
        &["--max-connections", "8", "--read-timeout-s", "60"],
    );
    // every slot held by a head that never ends
    let mut slow: Vec<TcpStream> = (0..8)
        .map(|_| {
            let mut c = TcpStream::connect(("127.0.0.1", s.port)).unwrap();
            c.write_all(b"GET /api/flags HTTP/1.1\r\nHost: localhost\r\n")
                .unwrap();
            c
        })
        .collect();
    std::thread::sleep(Duration::from_millis(200));
    for _ in 0..3 {
        let (status, _) = get_json(s.port, "/api/flags");
        assert_eq!(status, 200);
    }
    // the oldest slow heads were let go (their connection ended), not the newest
    slow[0]
        .set_read_timeout(Some(Duration::from_secs(5)))
        .unwrap();
    let mut buf = Vec::new();
    let n = slow[0].read_to_end(&mut buf).unwrap_or(0);
    assert_eq!(n, 0, "{}", String::from_utf8_lossy(&buf));
}

#[test]
fn sigterm_answers_503_and_leaves_no_scratch_folder() {
    let d = dir("sigterm");
    let mut s = serve(
        &d.join("design.parquet"),
        &["--max-body-bytes", "100000000"],
    );
    let port = s.port;
    let body = profiles(60_000);
    let client =
        std::thread::spawn(move || request(port, "POST", "/api/climate?d_m=5&l_m=1000", &body));
    // the request's folder exists while it is read
    let started = Instant::now();
    while scratch_folders(&s).is_empty() && started.elapsed() < Duration::from_secs(30) {
        std::thread::sleep(Duration::from_millis(10));
    }
    assert!(
        !scratch_folders(&s).is_empty(),
        "no scratch folder appeared"
    );
    let kill = std::process::Command::new("kill")
        .args(["-TERM", &s.child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let (status, _, answer) = client.join().unwrap();
    assert_eq!(status, 503, "{}", String::from_utf8_lossy(&answer));
    let exit = s.child.wait().unwrap();
    assert_eq!(exit.code(), Some(0), "{}", s.log());
    assert!(s.log().contains("stopped on SIGTERM"), "{}", s.log());
    assert!(scratch_folders(&s).is_empty(), "{:?}", scratch_folders(&s));
}

#[test]
fn a_starting_server_removes_the_scratch_folders_of_servers_that_are_gone() {
    let d = dir("sweep");
    let tmp = tempfile::tempdir().unwrap();
    // a process that has ended: its id is no one's
    let mut gone = std::process::Command::new("true").spawn().unwrap();
    let gone_pid = gone.id();
    gone.wait().unwrap();
    let dead = tmp.path().join(format!("aerostat-serve-{gone_pid}-abc"));
    std::fs::create_dir(&dead).unwrap();
    std::fs::write(dead.join("profiles.txt"), "x").unwrap();
    // a living one's (this test's) stays
    let alive = tmp
        .path()
        .join(format!("aerostat-serve-{}-def", std::process::id()));
    std::fs::create_dir(&alive).unwrap();
    let s = common::server::serve_in(&d.join("design.parquet"), &[], tmp.path());
    let (status, _) = get_json(s.port, "/api/flags");
    assert_eq!(status, 200);
    assert!(!dead.exists(), "the dead server's folder is still there");
    assert!(alive.exists(), "a living server's folder was removed");
}
