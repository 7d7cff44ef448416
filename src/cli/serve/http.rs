//! The HTTP/1.1 of `aerostat serve`, no more than the page and the API need: one request per
//! connection (`Connection: close`), bodies by `Content-Length`, and every read bounded — the
//! request head in size (URL 414, headers 431) and the head and body together in time (408),
//! so that a client sending a byte a second holds its own connection thread and nothing else.
//! The model's work runs on a bounded set of workers (`mod.rs`); connections are bounded too
//! (503 beyond). Written here rather than taken from a crate: the crate the server started on
//! (tiny_http) read a request line of any length, and its body reads had no deadline.

use std::io::{Read, Write};
use std::net::TcpStream;
use std::time::{Duration, Instant};

/// Longest request line (method, URL, version) [bytes].
pub const MAX_REQUEST_LINE_BYTES: usize = 8 << 10;
/// Longest request head, request line and headers [bytes].
pub const MAX_HEAD_BYTES: usize = 32 << 10;

/// A request as read from the wire.
#[derive(Debug)]
pub struct Request {
    /// `GET`, `POST`, …
    pub method: String,
    /// The request target: path and query.
    pub target: String,
    /// Header names (lower case) and values.
    pub headers: Vec<(String, String)>,
    /// The body (`Content-Length` bytes).
    pub body: Vec<u8>,
}

impl Request {
    /// The value of header `name` (lower case).
    pub fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }
}

/// Why no request was read: the status to answer with and the message, or nothing to answer.
#[derive(Debug)]
pub enum ReadError {
    /// Answer `status` with `message`.
    Reply(u16, String),
    /// The client closed the connection before a request (nothing to answer).
    Closed,
}

/// What a read may take.
#[derive(Debug, Clone, Copy)]
pub struct ReadLimits {
    /// The largest body accepted [bytes].
    pub max_body_bytes: u64,
    /// Time for the whole request, head and body.
    pub timeout: Duration,
}

/// Read one request from `stream` within `limits`.
pub fn read_request(stream: &mut TcpStream, limits: ReadLimits) -> Result<Request, ReadError> {
    let deadline = Instant::now() + limits.timeout;
    let timed_out = || {
        ReadError::Reply(
            408,
            format!(
                "the request was not received within {} s (--read-timeout-s)",
                limits.timeout.as_secs_f64()
            ),
        )
    };
    let mut buf: Vec<u8> = Vec::with_capacity(1024);
    let mut chunk = [0u8; 4096];
    // the head: up to the blank line. Each read's bytes are searched once (from 3 bytes before
    // them, for a terminator split across reads): a client sending a byte at a time must not
    // make the server rescan its whole head on every byte.
    let mut searched: usize = 0;
    let mut line_end = None;
    let head_end = loop {
        let from = searched.saturating_sub(3);
        if let Some(p) = find(&buf[from..], b"\r\n\r\n") {
            break from + p;
        }
        if line_end.is_none() {
            line_end = find(&buf[from..], b"\r\n").map(|p| from + p);
        }
        searched = buf.len();
        if line_end.unwrap_or(buf.len()) > MAX_REQUEST_LINE_BYTES {
            return Err(ReadError::Reply(
                414,
                format!("the request line is over {MAX_REQUEST_LINE_BYTES} bytes: ask with a shorter URL"),
            ));
        }
        if buf.len() > MAX_HEAD_BYTES {
            return Err(ReadError::Reply(
                431,
                format!("the request head is over {MAX_HEAD_BYTES} bytes"),
            ));
        }
        match read_before(stream, &mut chunk, deadline) {
            Ok(0) if buf.is_empty() => return Err(ReadError::Closed),
            Ok(0) => {
                return Err(ReadError::Reply(
                    400,
                    "the request ended in its head".into(),
                ))
            }
            Ok(n) => buf.extend_from_slice(&chunk[..n]),
            Err(Timeout) => return Err(timed_out()),
        }
    };
    let head = std::str::from_utf8(&buf[..head_end])
        .map_err(|_| ReadError::Reply(400, "the request head is not UTF-8".into()))?;
    let mut lines = head.split("\r\n");
    let request_line = lines.next().unwrap_or_default();
    let mut parts = request_line.split(' ');
    let (method, target, version) = match (parts.next(), parts.next(), parts.next(), parts.next()) {
        (Some(m), Some(t), Some(v), None) if !m.is_empty() && t.starts_with('/') => (m, t, v),
        _ => return Err(ReadError::Reply(400, "a malformed request line".into())),
    };
    if !version.starts_with("HTTP/1.") {
        return Err(ReadError::Reply(
            505,
            format!("{version} is not served: HTTP/1.0 or 1.1"),
        ));
    }
    let mut headers = Vec::new();
    for line in lines {
        let Some((name, value)) = line.split_once(':') else {
            return Err(ReadError::Reply(400, "a malformed header line".into()));
        };
        headers.push((name.trim().to_ascii_lowercase(), value.trim().to_owned()));
    }
    let mut request = Request {
        method: method.to_owned(),
        target: target.to_owned(),
        headers,
        body: Vec::new(),
    };
    if request.header("transfer-encoding").is_some() {
        return Err(ReadError::Reply(
            411,
            "a body must come with its Content-Length (no Transfer-Encoding)".into(),
        ));
    }
    let length: u64 = match request.header("content-length") {
        None => 0,
        Some(v) => v
            .parse()
            .map_err(|_| ReadError::Reply(400, format!("Content-Length {v:?} is not a number")))?,
    };
    if length > limits.max_body_bytes {
        return Err(ReadError::Reply(
            413,
            format!(
                "the request body is {length} bytes: at most {} are accepted (--max-body-bytes)",
                limits.max_body_bytes
            ),
        ));
    }
    if length > 0
        && request
            .header("expect")
            .is_some_and(|e| e.eq_ignore_ascii_case("100-continue"))
    {
        stream.write_all(b"HTTP/1.1 100 Continue\r\n\r\n").ok();
    }
    // the body: what came with the head, then the rest
    let length = length as usize;
    let mut body = buf.split_off(head_end + 4);
    while body.len() < length {
        match read_before(stream, &mut chunk, deadline) {
            Ok(0) => {
                return Err(ReadError::Reply(
                    400,
                    format!(
                        "the request body ended after {} of {length} bytes",
                        body.len()
                    ),
                ))
            }
            Ok(n) => body.extend_from_slice(&chunk[..n]),
            Err(Timeout) => return Err(timed_out()),
        }
    }
    body.truncate(length);
    request.body = body;
    Ok(request)
}

/// The deadline passed (or the connection failed: either way no request).
struct Timeout;

/// One read that returns by `deadline`.
fn read_before(
    stream: &mut TcpStream,
    buf: &mut [u8],
    deadline: Instant,
) -> Result<usize, Timeout> {
    loop {
        let left = deadline.saturating_duration_since(Instant::now());
        if left.is_zero() {
            return Err(Timeout);
        }
        stream.set_read_timeout(Some(left)).map_err(|_| Timeout)?;
        match stream.read(buf) {
            Ok(n) => return Ok(n),
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(_) => return Err(Timeout),
        }
    }
}

fn find(haystack: &[u8], needle: &[u8]) -> Option<usize> {
    haystack.windows(needle.len()).position(|w| w == needle)
}

/// The reason phrase of `status`.
fn reason(status: u16) -> &'static str {
    match status {
        100 => "Continue",
        200 => "OK",
        400 => "Bad Request",
        403 => "Forbidden",
        404 => "Not Found",
        405 => "Method Not Allowed",
        408 => "Request Timeout",
        411 => "Length Required",
        413 => "Content Too Large",
        414 => "URI Too Long",
        422 => "Unprocessable Content",
        431 => "Request Header Fields Too Large",
        500 => "Internal Server Error",
        503 => "Service Unavailable",
        505 => "HTTP Version Not Supported",
        _ => "",
    }
}

/// Write a whole response and close the connection's sending side.
pub fn write_response(
    stream: &mut TcpStream,
    status: u16,
    content_type: &str,
    extra_headers: &[(&str, &str)],
    body: &[u8],
) -> std::io::Result<()> {
    let mut head = format!(
        "HTTP/1.1 {status} {}\r\nContent-Type: {content_type}\r\nContent-Length: {}\r\n\
         Connection: close\r\nCache-Control: no-store\r\nX-Content-Type-Options: nosniff\r\n\
         Content-Security-Policy: frame-ancestors 'none'\r\nReferrer-Policy: no-referrer\r\n",
        reason(status),
        body.len()
    );
    for (name, value) in extra_headers {
        head.push_str(&format!("{name}: {value}\r\n"));
    }
    head.push_str("\r\n");
    // one write for a small answer (no Nagle wait between head and body)
    let mut all = head.into_bytes();
    all.extend_from_slice(body);
    stream.write_all(&all)?;
    stream.flush()?;
    stream.shutdown(std::net::Shutdown::Write).ok();
    Ok(())
}
