//! A running `aerostat serve` for the integration tests (the real binary in a temporary folder
//! of its own) and a few lines of HTTP/1.1 over a TcpStream as its client.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};

/// A running server, stopped when dropped.
pub struct Served {
    pub child: Child,
    pub port: u16,
    /// The server's temporary folder (its TMPDIR), where its requests' scratch folders go.
    pub tmp: tempfile::TempDir,
    /// Its standard error (AEROSTAT_SERVE_LOG is set: a line per request).
    pub log: tempfile::NamedTempFile,
}

impl Served {
    /// What the server has written to its standard error so far.
    pub fn log(&self) -> String {
        std::fs::read_to_string(self.log.path()).unwrap()
    }
}

impl Drop for Served {
    fn drop(&mut self) {
        self.child.kill().ok();
        self.child.wait().ok();
    }
}

pub fn serve(db: &std::path::Path, extra: &[&str]) -> Served {
    let tmp = tempfile::tempdir().unwrap();
    let at = tmp.path().to_path_buf();
    started(db, extra, &at, tmp)
}

/// [`serve`] with `tmpdir` as the server's temporary folder.
pub fn serve_in(db: &std::path::Path, extra: &[&str], tmpdir: &std::path::Path) -> Served {
    started(db, extra, tmpdir, tempfile::tempdir().unwrap())
}

fn started(
    db: &std::path::Path,
    extra: &[&str],
    tmpdir: &std::path::Path,
    tmp: tempfile::TempDir,
) -> Served {
    let log = tempfile::NamedTempFile::new().unwrap();
    let mut child = Command::new(assert_cmd::cargo::cargo_bin("aerostat"))
        .env("TMPDIR", tmpdir)
        .env("AEROSTAT_SERVE_LOG", "1")
        .args(["serve", "--port", "0", "--db"])
        .arg(db)
        .args(extra)
        // the test's own folder (a relative --seed-cache is there)
        .current_dir(db.parent().unwrap())
        .stdout(Stdio::piped())
        .stderr(log.reopen().unwrap())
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
        tmp,
        log,
    }
}

/// (status, content type, body) of one request (HTTP/1.0: the body in one piece, where tiny_http
/// would chunk a large HTTP/1.1 one).
pub fn request(port: u16, method: &str, target: &str, body: &[u8]) -> (u16, String, Vec<u8>) {
    request_to(port, &format!("localhost:{port}"), method, target, body)
}

/// [`request`] with this `Host` header.
pub fn request_to(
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

/// POST `body`, a `multipart/form-data` body whose parts are delimited by `boundary`, to
/// `target`: the status and the answer's body.
pub fn post_multipart(port: u16, target: &str, boundary: &str, body: &str) -> (u16, Vec<u8>) {
    let mut s = TcpStream::connect(("127.0.0.1", port)).unwrap();
    write!(
        s,
        "POST {target} HTTP/1.0\r\nHost: localhost\r\nContent-Type: multipart/form-data; \
         boundary={boundary}\r\nContent-Length: {}\r\n\r\n{body}",
        body.len()
    )
    .unwrap();
    let mut raw = Vec::new();
    s.read_to_end(&mut raw).unwrap();
    let split = raw.windows(4).position(|w| w == b"\r\n\r\n").unwrap();
    let head = String::from_utf8_lossy(&raw[..split]).to_string();
    let status = head.split(' ').nth(1).unwrap().parse().unwrap();
    (status, raw[split + 4..].to_vec())
}

pub fn get_json(port: u16, target: &str) -> (u16, serde_json::Value) {
    let (status, content_type, body) = request(port, "GET", target, b"");
    assert_eq!(content_type, "application/json", "{target}");
    (status, serde_json::from_slice(&body).unwrap())
}
