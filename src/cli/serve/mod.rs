//! `aerostat serve`: the CLI over HTTP on this machine. `GET /api/COMMAND?flag=value&…` runs
//! `aerostat COMMAND --flag=value … --json` in-process — the same argument parser, the same
//! code, the same JSON — and answers with its document; `POST /api/batch` takes a target list as
//! the body; `GET /api/plot/KIND?…` returns the figure `aerostat plot KIND` draws (SVG or PNG).
//!
//! What keeps it a local tool (README, "Security"): bound to 127.0.0.1 unless `--host` says
//! otherwise (with a warning); a request whose `Host` is not this server's name is refused (DNS
//! rebinding), and so is an API request that a browser marks as coming from another site
//! (`Sec-Fetch-Site`, `Origin`: any web page can send a GET, so none may start work here); GET
//! and POST only; a parameter becomes one `--name=value` argument (a switch only `--name`), and
//! the parsed command is checked to name no file but the ones the server gave it; request
//! heads, bodies and reading time bounded (`http.rs`); the model's work on `--workers` threads,
//! each request cancelled at `--time-limit-s` (the 503 means its work stopped); a request's
//! files in a private folder of its own, removed with it; seed databases only in
//! `--seed-cache`.

use anyhow::{anyhow, Context, Result};
#[cfg(test)]
use clap::Parser;
use std::io::Write;
use std::net::{TcpListener, TcpStream};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use super::args::ServeArgs;

mod api;
mod endpoints;
mod form;
mod http;
mod scratch;
mod slots;

/// After its answer, what a client still sends is read and dropped for at most this long, so
/// that closing does not reset the connection before the answer is read (and no longer: a
/// client dribbling a byte at a time does not hold its thread).
const DRAIN: Duration = Duration::from_secs(1);
/// ... and at most this much.
const DRAIN_BYTES: u64 = 1 << 20;
/// How long a stopping server waits for the requests in hand to answer.
const STOP_WAIT: Duration = Duration::from_secs(10);

/// What the server holds for its connections.
struct Server {
    db: PathBuf,
    /// The names a request's `Host` may give (without the port): loopback's, and `--host`.
    hosts: Vec<String>,
    /// The port it listens on (an `Origin` must name it).
    port: u16,
    read: http::ReadLimits,
    time_limit: Duration,
    /// The workers, handed out in order of arrival.
    workers: slots::Workers,
    /// The open connections.
    slots: slots::Slots,
    /// The cancel tokens of the work in hand, by request.
    active: Mutex<Vec<(u64, aerostat::cancel::Token)>>,
    next_request: AtomicU64,
    /// Set by SIGTERM or SIGINT: no new work, the work in hand stopped.
    stopping: AtomicBool,
    /// `--seed-cache` and `--seed-cache-entries`.
    seed_cache: Option<(PathBuf, usize)>,
}

/// An HTTP answer.
#[derive(Debug)]
pub struct Reply {
    /// Status code.
    pub status: u16,
    /// Content type.
    pub content_type: &'static str,
    /// Body.
    pub body: Vec<u8>,
}

impl Reply {
    fn json(status: u16, body: Vec<u8>) -> Self {
        Self {
            status,
            content_type: "application/json",
            body,
        }
    }

    /// `{"error": message}` with `status`.
    fn error(status: u16, message: &str) -> Self {
        let body = serde_json::to_vec(&serde_json::json!({ "error": message }))
            .unwrap_or_else(|_| b"{\"error\":\"?\"}".to_vec());
        Self::json(status, body)
    }
}

pub fn run(a: ServeArgs) -> Result<u8> {
    let loopback = a
        .host
        .parse::<std::net::IpAddr>()
        .map(|ip| ip.is_loopback())
        .unwrap_or(a.host == "localhost");
    if !loopback {
        eprintln!(
            "aerostat serve: WARNING: listening on {} — anyone who can reach this machine can run \
             the model here; the default, 127.0.0.1, is this machine only",
            a.host
        );
    }
    if let Some(dir) = &a.seed_cache {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("--seed-cache {}: cannot create it", dir.display()))?;
    }
    let listener = TcpListener::bind((a.host.as_str(), a.port))
        .map_err(|e| anyhow!("cannot listen on {}:{}: {e}", a.host, a.port))?;
    let addr = listener.local_addr().context("the server has no address")?;
    // the scratch folders a killed server left behind
    scratch::sweep_dead();
    let server = Arc::new(Server {
        db: a.db.clone(),
        hosts: ["127.0.0.1", "localhost", "[::1]", a.host.as_str()]
            .iter()
            .map(|h| h.to_ascii_lowercase())
            .collect(),
        port: addr.port(),
        read: http::ReadLimits {
            max_body_bytes: a.max_body_bytes,
            timeout: Duration::from_secs_f64(a.read_timeout_s),
        },
        time_limit: Duration::from_secs_f64(a.time_limit_s),
        workers: slots::Workers::new(usize::from(a.workers)),
        slots: slots::Slots::new(usize::from(a.max_connections)),
        active: Mutex::new(Vec::new()),
        next_request: AtomicU64::new(0),
        stopping: AtomicBool::new(false),
        seed_cache: a
            .seed_cache
            .clone()
            .map(|d| (d, usize::from(a.seed_cache_entries))),
    });
    stop_on_signals(&server)?;
    let url = format!("http://{addr}/");
    println!(
        "aerostat serve: {url} (database {}; Ctrl-C stops)",
        a.db.display()
    );
    std::io::stdout().flush()?;
    if a.open {
        let opener = if cfg!(target_os = "macos") {
            "open"
        } else {
            "xdg-open"
        };
        if let Err(e) = std::process::Command::new(opener).arg(&url).spawn() {
            eprintln!("aerostat serve: cannot open a browser ({e}); open {url}");
        }
    }
    let max_connections = usize::from(a.max_connections);
    for stream in listener.incoming() {
        let Ok(mut stream) = stream else { continue };
        // each write goes at once: a small answer is one write (http::write_response)
        stream.set_nodelay(true).ok();
        stream.set_write_timeout(Some(server.read.timeout)).ok();
        let admitted = if server.stopping.load(Ordering::SeqCst) {
            None
        } else {
            server.slots.admit(&stream)
        };
        let Some(slot) = admitted else {
            let why = if server.stopping.load(Ordering::SeqCst) {
                "the server is stopping".to_owned()
            } else {
                format!(
                    "{max_connections} requests are being answered (--max-connections): try again"
                )
            };
            let reply = Reply::error(503, &why);
            http::write_response(&mut stream, 503, reply.content_type, &[], &reply.body).ok();
            continue;
        };
        let server = server.clone();
        std::thread::spawn(move || {
            server.connection(stream, slot);
            server.slots.leave(slot);
        });
    }
    Ok(0)
}

/// On SIGTERM or SIGINT: stop taking requests, stop the work in hand (its requests answered
/// 503), wait for the answers to go out, remove this server's scratch folders, exit 0.
#[cfg(unix)]
fn stop_on_signals(server: &Arc<Server>) -> Result<()> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let mut signals = signal_hook::iterator::Signals::new([SIGTERM, SIGINT])
        .context("cannot watch for SIGTERM and SIGINT")?;
    let server = server.clone();
    std::thread::spawn(move || {
        let Some(signal) = signals.forever().next() else {
            return;
        };
        server.stopping.store(true, Ordering::SeqCst);
        server.slots.shut_readers();
        for (_, token) in server
            .active
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .iter()
        {
            token.cancel();
        }
        let answered = server.slots.wait_empty(STOP_WAIT);
        scratch::sweep_own();
        let name = if signal == SIGINT {
            "SIGINT"
        } else {
            "SIGTERM"
        };
        eprintln!(
            "aerostat serve: stopped on {name}{}",
            if answered {
                ""
            } else {
                " (some requests were still being answered)"
            }
        );
        std::process::exit(0);
    });
    Ok(())
}

#[cfg(not(unix))]
fn stop_on_signals(_: &Arc<Server>) -> Result<()> {
    Ok(())
}

impl Server {
    /// Read one request from `stream` (in connection slot `slot`), answer it, close.
    fn connection(&self, mut stream: TcpStream, slot: u64) {
        let started = Instant::now();
        let (reply, line) = match http::read_request(&mut stream, self.read) {
            Ok(request) => {
                self.slots.set_reading(slot, false);
                let line = format!("{} {}", request.method, request.target);
                (self.reply(&request), line)
            }
            Err(http::ReadError::Closed) => return,
            Err(http::ReadError::Reply(status, message)) => {
                (Reply::error(status, &message), "(unread)".to_owned())
            }
        };
        let allow: &[(&str, &str)] = if reply.status == 405 {
            &[("Allow", "GET, POST")]
        } else {
            &[]
        };
        if http::write_response(
            &mut stream,
            reply.status,
            reply.content_type,
            allow,
            &reply.body,
        )
        .is_err()
        {
            return; // the client went away
        }
        // what the client still sends (a refused body) is read and dropped for a moment, so
        // that closing does not reset the connection before the answer is read
        self.slots.set_reading(slot, true);
        drain(&mut stream, Instant::now() + DRAIN);
        if std::env::var_os("AEROSTAT_SERVE_LOG").is_some() {
            eprintln!(
                "{line} → {} ({:.1} ms)",
                reply.status,
                started.elapsed().as_secs_f64() * 1e3
            );
        }
    }

    fn reply(&self, request: &http::Request) -> Reply {
        if let Some(refusal) = self.foreign_host(request) {
            return refusal;
        }
        if self.stopping.load(Ordering::SeqCst) {
            return Reply::error(503, "the server is stopping");
        }
        let get = request.method == "GET";
        let post = request.method == "POST";
        if !(get || post) {
            return Reply::error(
                405,
                &format!("{} is not served: GET or POST", request.method),
            );
        }
        let (path, query) = request
            .target
            .split_once('?')
            .unwrap_or((request.target.as_str(), ""));
        let path = if path == "/index.html" { "/" } else { path };
        if let Some(&(_, content_type, text)) = PAGE.iter().find(|(at, ..)| *at == path) {
            if !get {
                return Reply::error(405, &format!("{path} is a page: GET it"));
            }
            return Reply {
                status: 200,
                content_type,
                body: text.as_bytes().to_vec(),
            };
        }
        let Some(name) = path
            .strip_prefix("/api/")
            .or((path == "/api").then_some(""))
        else {
            return Reply::error(
                404,
                &format!("no page {path} (the page is /, the API under /api/)"),
            );
        };
        if let Some(refusal) = self.cross_site(request) {
            return refusal;
        }
        match name {
            "" if get => return Reply::json(200, api::api_index()),
            "flags" if get => return Reply::json(200, api::flags_doc()),
            "" | "flags" => return Reply::error(405, &format!("{path}: GET it")),
            _ => {}
        }
        if !api::is_endpoint(name) {
            return Reply::error(404, &api::no_endpoint(name));
        }
        let pairs = match api::parse_query(query) {
            Ok(p) => p,
            Err(e) => return Reply::error(400, &e),
        };
        let body = match request.header("content-type") {
            _ if !post => api::Body::None,
            Some(ct) if ct.to_ascii_lowercase().starts_with("multipart/form-data") => {
                match form::parts(ct, &request.body) {
                    Ok(parts) => api::Body::Parts(parts),
                    Err(e) => return Reply::error(400, &e),
                }
            }
            _ => api::Body::Raw(&request.body),
        };
        let job = match self.job(name, &pairs, body) {
            Ok(job) => job,
            Err(e) => return Reply::error(400, &super::message(&e)),
        };
        self.within_time_limit(job)
    }

    /// 403 for a `Host` that is not this server's name (a page elsewhere whose name was
    /// rebound to 127.0.0.1).
    fn foreign_host(&self, request: &http::Request) -> Option<Reply> {
        let host = request.header("host")?.to_ascii_lowercase();
        // "name:port" or "[v6]:port" → the name
        let name = match host.rsplit_once(':') {
            Some((n, port)) if port.bytes().all(|b| b.is_ascii_digit()) => n,
            _ => host.as_str(),
        };
        (!self.hosts.iter().any(|h| h == name)).then(|| {
            Reply::error(
                403,
                &format!(
                    "Host {host:?} is not this server's (it answers to {}, --host)",
                    self.hosts.join(", ")
                ),
            )
        })
    }

    /// 403 for an API request a browser sent from another site: `Sec-Fetch-Site` other than
    /// `same-origin` or `none` (typed by the user), or an `Origin` that is not this server.
    /// Clients that are no browser (curl, Python) send neither and are served.
    fn cross_site(&self, request: &http::Request) -> Option<Reply> {
        let refuse = |what: String| {
            Some(Reply::error(
                403,
                &format!(
                    "{what}: the API answers this server's own page and programs on this \
                     machine, not other web sites"
                ),
            ))
        };
        if let Some(site) = request.header("sec-fetch-site") {
            if !matches!(site, "same-origin" | "none") {
                return refuse(format!("Sec-Fetch-Site: {site}"));
            }
        }
        if let Some(origin) = request.header("origin") {
            let own = origin
                .strip_prefix("http://")
                .and_then(|rest| rest.rsplit_once(':'))
                .is_some_and(|(host, port)| {
                    port.parse() == Ok(self.port)
                        && self.hosts.iter().any(|h| *h == host.to_ascii_lowercase())
                });
            if !own {
                return refuse(format!("Origin: {origin}"));
            }
        }
        None
    }

    /// Run `job` on a worker, and stop it at the time limit (503). Waiting for a free worker
    /// counts toward the limit; the worker is held until the work has stopped.
    fn within_time_limit(&self, job: api::Job) -> Reply {
        let deadline = Instant::now() + self.time_limit;
        let over = |what: &str| {
            Reply::error(
                503,
                &format!(
                    "{what} {} s (--time-limit-s); ask for less work",
                    self.time_limit.as_secs_f64()
                ),
            )
        };
        if !self.workers.acquire_before(deadline) {
            return over("every worker was busy for");
        }
        let token = aerostat::cancel::Token::new();
        let id = self.next_request.fetch_add(1, Ordering::SeqCst);
        let active = || self.active.lock().unwrap_or_else(|e| e.into_inner());
        active().push((id, token.clone()));
        if self.stopping.load(Ordering::SeqCst) {
            token.cancel();
        }
        let (tx, rx) = std::sync::mpsc::channel();
        let work_token = token.clone();
        let reply = std::thread::scope(|scope| {
            scope.spawn(move || {
                let reply = aerostat::cancel::scope(&work_token, || {
                    std::panic::catch_unwind(std::panic::AssertUnwindSafe(job)).unwrap_or_else(
                        |_| Reply::error(500, "internal error (a panic; please report it)"),
                    )
                });
                tx.send(reply).ok();
            });
            rx.recv_timeout(deadline.saturating_duration_since(Instant::now()))
                .unwrap_or_else(|_| {
                    // the work stops at its next check (the scope waits for it to end)
                    token.cancel();
                    over("the request was stopped after")
                })
        });
        // the work has stopped (the scope joined it): its worker is free again
        active().retain(|(k, _)| *k != id);
        self.workers.release();
        if self.stopping.load(Ordering::SeqCst) {
            return Reply::error(503, "the server is stopping: its work was stopped");
        }
        reply
    }
}

/// Read and drop what `stream` still sends, until `until`, the end of the stream, or
/// [`DRAIN_BYTES`].
fn drain(stream: &mut TcpStream, until: Instant) {
    use std::io::Read;
    let mut buf = [0u8; 4096];
    let mut left = DRAIN_BYTES;
    while left > 0 {
        let wait = until.saturating_duration_since(Instant::now());
        if wait.is_zero() || stream.set_read_timeout(Some(wait)).is_err() {
            return;
        }
        match stream.read(&mut buf) {
            Ok(0) | Err(_) => return,
            Ok(n) => left = left.saturating_sub(n as u64),
        }
    }
}

/// The page and its assets (embedded in the binary: no network at run time).
const PAGE: [(&str, &str, &str); 7] = [
    ("/", "text/html; charset=utf-8", include_str!("index.html")),
    (
        "/page.css",
        "text/css; charset=utf-8",
        include_str!("page.css"),
    ),
    (
        "/page.js",
        "text/javascript; charset=utf-8",
        include_str!("page.js"),
    ),
    (
        "/charts.js",
        "text/javascript; charset=utf-8",
        include_str!("charts.js"),
    ),
    (
        "/map.js",
        "text/javascript; charset=utf-8",
        include_str!("map.js"),
    ),
    (
        "/exports.js",
        "text/javascript; charset=utf-8",
        include_str!("exports.js"),
    ),
    (
        "/api.html",
        "text/html; charset=utf-8",
        include_str!("api.html"),
    ),
];

/// Parse `aerostat serve` flags from an argument list (tests).
#[cfg(test)]
fn parse(args: &[&str]) -> ServeArgs {
    #[derive(Parser)]
    struct T {
        #[command(flatten)]
        a: ServeArgs,
    }
    T::parse_from(std::iter::once("t").chain(args.iter().copied())).a
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_interface_is_loopback() {
        let a = parse(&[]);
        assert_eq!(a.host, "127.0.0.1");
        assert_eq!(a.port, 8787);
    }

    #[test]
    fn queries_decode_and_odd_names_are_refused() {
        assert_eq!(
            api::parse_query("diameter_m=6.5&wind_m_per_s=1%3A8&nearest_step").unwrap(),
            [
                ("diameter_m".into(), "6.5".into()),
                ("wind_m_per_s".into(), "1:8".into()),
                ("nearest_step".into(), String::new())
            ]
        );
        assert!(api::parse_query("--out=x").is_err());
        assert!(api::parse_query("a=%zz").is_err());
    }
}
