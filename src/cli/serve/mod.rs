//! `aerostat serve`: the CLI over HTTP on this machine. `GET /api/COMMAND?flag=value&…` runs
//! `aerostat COMMAND --flag value … --json` in-process — the same argument parser, the same code,
//! the same JSON — and answers with its document; `POST /api/batch` takes a target list as the
//! body; `GET /api/plot/KIND?…` returns the figure `aerostat plot KIND` draws (SVG or PNG).
//!
//! Bound to 127.0.0.1 unless `--host` says otherwise (with a warning); a body size limit; each
//! request's work bounded in time (the worker gives up waiting and answers 503; the computation
//! finishes in the background); flags that would read or write files of the server's machine are
//! refused; a request whose `Host` is not this server's name is refused (a web page elsewhere that
//! rebinds its own name to 127.0.0.1 cannot use the API). tiny_http serves (a few small crates, no
//! async runtime: BENCHMARKS.md "aerostat serve").

use anyhow::{anyhow, bail, Context, Result};
use clap::Args;
#[cfg(test)]
use clap::Parser;
use std::io::{Read, Write};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use super::database::DEFAULT_DB;

mod api;

/// `aerostat serve`.
#[derive(Debug, Args)]
pub struct ServeArgs {
    /// TCP port (0: any free one; the URL printed says which).
    #[arg(long, default_value_t = 8787)]
    pub port: u16,
    /// Interface to listen on. Only this machine can reach the default; anything else exposes
    /// the server to the network and is warned about.
    #[arg(long, default_value = "127.0.0.1")]
    pub host: String,
    /// The design database the queries answer from.
    #[arg(long, value_name = "PATH", default_value = DEFAULT_DB)]
    pub db: PathBuf,
    /// Open the page in the default browser once listening.
    #[arg(long)]
    pub open: bool,
    /// Requests answered at once.
    #[arg(long, value_name = "N", default_value_t = 4)]
    pub workers: usize,
    /// Largest request body [bytes] (a batch's target list, a wind profile).
    #[arg(long, value_name = "BYTES", default_value_t = 8 << 20)]
    pub max_body_bytes: u64,
    /// Longest a request may compute before the answer is 503 [s].
    #[arg(long, value_name = "S", default_value_t = 120.0)]
    pub time_limit_s: f64,
}

/// What the server holds for its workers.
struct Server {
    db: PathBuf,
    /// The names a request's `Host` may give (without the port): loopback's, and `--host`.
    hosts: Vec<String>,
    max_body_bytes: u64,
    time_limit: Duration,
    /// Where uploaded bodies and drawn figures are written for the commands that read files
    /// (`aerostat-serve-PID-N.*`, removed when request N is answered).
    scratch: PathBuf,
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
    if !(a.time_limit_s.is_finite() && a.time_limit_s > 0.0) {
        bail!(
            "--time-limit-s = {} is invalid: must be finite and > 0",
            a.time_limit_s
        );
    }
    anyhow::ensure!(
        (1..=256).contains(&a.workers),
        "--workers = {} is invalid: must be within [1, 256]",
        a.workers
    );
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
    let listener = std::net::TcpListener::bind((a.host.as_str(), a.port))
        .map_err(|e| anyhow!("cannot listen on {}:{}: {e}", a.host, a.port))?;
    #[cfg(unix)]
    if let Err(e) = no_delay(&listener) {
        eprintln!("aerostat serve: cannot set TCP_NODELAY ({e}): small answers may wait 40 ms");
    }
    let http = tiny_http::Server::from_listener(listener, None)
        .map_err(|e| anyhow!("cannot serve on {}:{}: {e}", a.host, a.port))?;
    let addr = http
        .server_addr()
        .to_ip()
        .context("the server has no IP address")?;
    // each request's files are named after this process and the request, and removed after it
    let scratch = std::env::temp_dir();
    let server = Arc::new(Server {
        db: a.db.clone(),
        hosts: ["127.0.0.1", "localhost", "[::1]", a.host.as_str()]
            .iter()
            .map(|h| h.to_ascii_lowercase())
            .collect(),
        max_body_bytes: a.max_body_bytes,
        time_limit: Duration::from_secs_f64(a.time_limit_s),
        scratch,
    });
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
    let http = Arc::new(http);
    let workers: Vec<_> = (0..a.workers)
        .map(|_| {
            let (http, server) = (http.clone(), server.clone());
            std::thread::spawn(move || {
                while let Ok(request) = http.recv() {
                    server.answer(request);
                }
            })
        })
        .collect();
    for w in workers {
        w.join().ok();
    }
    Ok(0)
}

impl Server {
    fn answer(&self, mut request: tiny_http::Request) {
        let started = Instant::now();
        let reply = self.reply(&mut request);
        let status = reply.status;
        let header = tiny_http::Header::from_bytes(&b"Content-Type"[..], reply.content_type)
            .unwrap_or_else(|_| {
                tiny_http::Header::from_bytes(&b"Content-Type"[..], &b"text/plain"[..])
                    .expect("a plain header")
            });
        let response = tiny_http::Response::from_data(reply.body)
            .with_status_code(status)
            .with_header(header);
        let (method, url) = (request.method().to_string(), request.url().to_owned());
        if request.respond(response).is_err() {
            return; // the client went away
        }
        if std::env::var_os("AEROSTAT_SERVE_LOG").is_some() {
            eprintln!(
                "{method} {url} → {status} ({:.1} ms)",
                started.elapsed().as_secs_f64() * 1e3
            );
        }
    }

    fn reply(&self, request: &mut tiny_http::Request) -> Reply {
        if let Some(host) = request
            .headers()
            .iter()
            .find(|h| h.field.equiv("Host"))
            .map(|h| h.value.as_str().to_ascii_lowercase())
        {
            // "name:port" or "[v6]:port" → the name
            let name = match host.rsplit_once(':') {
                Some((n, port)) if port.bytes().all(|b| b.is_ascii_digit()) => n,
                _ => host.as_str(),
            };
            if !self.hosts.iter().any(|h| h == name) {
                return Reply::error(
                    403,
                    &format!(
                        "Host {host:?} is not this server's (it answers to {}, --host)",
                        self.hosts.join(", ")
                    ),
                );
            }
        }
        let url = request.url().to_owned();
        let (path, query) = url.split_once('?').unwrap_or((url.as_str(), ""));
        let body = match self.body(request) {
            Ok(b) => b,
            Err(reply) => return reply,
        };
        let pairs = match api::parse_query(query) {
            Ok(p) => p,
            Err(e) => return Reply::error(400, &e),
        };
        let post = *request.method() == tiny_http::Method::Post;
        let get = *request.method() == tiny_http::Method::Get;
        let path = if path == "/index.html" { "/" } else { path };
        if let Some(&(_, content_type, text)) = PAGE.iter().find(|(at, ..)| get && *at == path) {
            return Reply {
                status: 200,
                content_type,
                body: text.as_bytes().to_vec(),
            };
        }
        match path {
            "/api" | "/api/" if get => Reply::json(200, api::api_index()),
            "/api/flags" if get => Reply::json(200, api::flags_doc()),
            p if p.starts_with("/api/") => {
                let name = &p["/api/".len()..];
                let job = match self.job(name, &pairs, post.then_some(body)) {
                    Ok(job) => job,
                    Err(e) => return Reply::error(400, &format!("{e:#}")),
                };
                self.within_time_limit(job)
            }
            _ => Reply::error(
                404,
                &format!("no page {path} (the page is /, the API under /api/)"),
            ),
        }
    }

    /// The request's body, refused beyond the limit.
    fn body(&self, request: &mut tiny_http::Request) -> std::result::Result<Vec<u8>, Reply> {
        let limit = self.max_body_bytes;
        let too_big = |n: u64| {
            Reply::error(
                413,
                &format!("the request body is {n} bytes: at most {limit} are accepted (--max-body-bytes)"),
            )
        };
        if let Some(n) = request.body_length() {
            if n as u64 > limit {
                return Err(too_big(n as u64));
            }
        }
        let mut body = Vec::new();
        let read = request.as_reader().take(limit + 1).read_to_end(&mut body);
        match read {
            Ok(n) if n as u64 > limit => Err(too_big(n as u64)),
            Ok(_) => Ok(body),
            Err(e) => Err(Reply::error(
                400,
                &format!("cannot read the request body: {e}"),
            )),
        }
    }

    /// Run `job` on its own thread and wait for it at most the time limit.
    fn within_time_limit(&self, job: Box<dyn FnOnce() -> Reply + Send>) -> Reply {
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let reply =
                std::panic::catch_unwind(std::panic::AssertUnwindSafe(job)).unwrap_or_else(|_| {
                    Reply::error(500, "internal error (a panic; please report it)")
                });
            tx.send(reply).ok();
        });
        rx.recv_timeout(self.time_limit).unwrap_or_else(|_| {
            Reply::error(
                503,
                &format!(
                    "the request took longer than {} s (--time-limit-s); ask for less work",
                    self.time_limit.as_secs_f64()
                ),
            )
        })
    }
}

/// Send each write at once (TCP_NODELAY; Linux's accepted connections inherit it from the
/// listening socket). tiny_http writes a response's head and its body separately, and with
/// Nagle's algorithm the body waits for the client's ACK of the head, which a client that has
/// nothing more to send delays by 40 ms: every call took 44 ms from Python's http.client
/// (BENCHMARKS.md "aerostat serve").
#[cfg(unix)]
fn no_delay(listener: &std::net::TcpListener) -> std::io::Result<()> {
    use std::os::fd::AsRawFd;
    let one: libc::c_int = 1;
    // SAFETY: a valid socket descriptor (borrowed for the call), a pointer to a c_int that
    // lives across it and that int's size: setsockopt's contract for TCP_NODELAY.
    let r = unsafe {
        libc::setsockopt(
            listener.as_raw_fd(),
            libc::IPPROTO_TCP,
            libc::TCP_NODELAY,
            (&one as *const libc::c_int).cast(),
            std::mem::size_of::<libc::c_int>() as libc::socklen_t,
        )
    };
    if r == 0 {
        Ok(())
    } else {
        Err(std::io::Error::last_os_error())
    }
}

/// The page and its assets (embedded in the binary: no network at run time).
const PAGE: [(&str, &str, &str); 4] = [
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
