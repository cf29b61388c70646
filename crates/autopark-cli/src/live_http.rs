//! The live page's HTTP server (`autopark serve --http ADDR`): a fixed set of read-only
//! routes over the run's [`LiveView`], on threads of its own.
//!
//! | route | what |
//! |---|---|
//! | `GET /` | the page (`assets/live.html`, self-contained: no external script, style or font), with the state at the time of the request inlined, so it draws at once |
//! | `GET /state` | the state as JSON (`LiveView::state`) |
//! | `GET /events` | server-sent events: `pose` (10 Hz), `plan`, `marking`, `spaces`, `event`, `status` as they change |
//!
//! Anything else is 404, another method on a route 405; on loopback (the default), a
//! request whose `Host` is not 127.0.0.1, localhost or [::1] is 403 (DNS rebinding).
//! The request's target is only ever compared with these three strings: no file is
//! read for a request, and nothing a request says reaches the run (the view is read,
//! never written).
//!
//! Why by hand on `std::net` rather than a crate: the server needs the request line and
//! nothing else of HTTP (no bodies, no keep-alive, no headers read), and its one
//! streaming route must flush every event as it is written. `tiny_http` writes a body
//! of unknown length through a chunked encoder that holds back small writes (an event is
//! a few hundred bytes); `axum`/`hyper` would add a second HTTP stack to the build for
//! three routes. What the parser takes is bounded: 8 KiB of request head within 5 s, at
//! most [`MAX_CLIENTS`] connections at once (more get 503), and a stream that cannot be
//! written for 5 s is dropped.
//!
//! Why a snapshot polled at 10 Hz for the stream (not a push from the control loop):
//! see `live_view.rs`; the loop's latency does not depend on any client.

use crate::live_view::{Cursor, LiveView};
use anyhow::{Context, Result};
use std::io::{Read, Write};
use std::net::{IpAddr, Ipv4Addr, Shutdown, SocketAddr, TcpListener, TcpStream};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

const PAGE: &str = include_str!("assets/live.html");

/// Connections served at once (page loads and event streams); more are answered 503.
pub const MAX_CLIENTS: usize = 32;

/// Largest request head read, bytes.
const MAX_HEAD_BYTES: usize = 8192;

/// Time a client has to send its request head, and a stream's writes to go through.
const IO_TIMEOUT: Duration = Duration::from_secs(5);

/// The event stream's period: the snapshot is read and what changed sent, wall time.
const STREAM_PERIOD: Duration = Duration::from_millis(100);

/// How long `serve --exit-when-done` keeps the server up after the run, so that every
/// stream has sent the end: three stream periods.
pub const LAST_WORD: Duration = Duration::from_millis(300);

/// A comment line keeps an idle stream open (and finds closed clients).
const KEEPALIVE: Duration = Duration::from_secs(10);

/// The page's content security policy: scripts and styles inline only, connections to
/// this server only; the page loads nothing from anywhere else.
const CSP: &str = "default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; connect-src 'self'; img-src data:; base-uri 'none'; form-action 'none'; frame-ancestors 'none'";

/// The routes: the only ones there are.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Route {
    Page,
    State,
    Events,
}

impl Route {
    /// The route of a request target (its query string ignored), if it is one.
    fn of(target: &str) -> Option<Route> {
        let path = target.split_once('?').map_or(target, |(p, _)| p);
        match path {
            "/" => Some(Route::Page),
            "/state" => Some(Route::State),
            "/events" => Some(Route::Events),
            _ => None,
        }
    }
}

/// `--http` into an address: a port alone binds 127.0.0.1 (the default: the page is
/// for this machine), an `IP:PORT` binds that address.
pub fn parse_addr(arg: &str) -> Result<SocketAddr> {
    if let Ok(port) = arg.parse::<u16>() {
        return Ok(SocketAddr::new(IpAddr::V4(Ipv4Addr::LOCALHOST), port));
    }
    arg.parse::<SocketAddr>().with_context(|| {
        format!("--http `{arg}`: expected PORT (on 127.0.0.1) or IP:PORT, e.g. 127.0.0.1:8080 or [::1]:8080")
    })
}

/// Binds `addr` and serves `view` on threads of their own until the process ends;
/// returns the address bound (its port chosen by the system when 0).
pub fn start(addr: SocketAddr, view: LiveView) -> Result<SocketAddr> {
    let listener =
        TcpListener::bind(addr).with_context(|| format!("--http {addr}: cannot listen there"))?;
    let bound = listener.local_addr()?;
    let loopback = bound.ip().is_loopback();
    let clients = Arc::new(AtomicUsize::new(0));
    std::thread::Builder::new()
        .name("live-http".into())
        .spawn(move || {
            for stream in listener.incoming() {
                let Ok(stream) = stream else {
                    continue;
                };
                if clients.fetch_add(1, Ordering::SeqCst) >= MAX_CLIENTS {
                    clients.fetch_sub(1, Ordering::SeqCst);
                    // Answered from this thread without reading: it must not wait here.
                    let mut stream = stream;
                    let _ = stream.set_write_timeout(Some(Duration::from_millis(200)));
                    let _ = stream.write_all(head(503, "text/plain", Some(0)).as_bytes());
                    continue;
                }
                let (view, count) = (view.clone(), clients.clone());
                let spawned = std::thread::Builder::new()
                    .name("live-http-client".into())
                    .spawn(move || {
                        let _ = serve_client(stream, &view, loopback);
                        count.fetch_sub(1, Ordering::SeqCst);
                    });
                if spawned.is_err() {
                    // No thread for it: the connection was dropped with the closure.
                    clients.fetch_sub(1, Ordering::SeqCst);
                }
            }
        })
        .context("starting the live page's server thread")?;
    Ok(bound)
}

/// One connection: reads the request line, answers, closes.
fn serve_client(mut stream: TcpStream, view: &LiveView, loopback: bool) -> Result<()> {
    stream.set_read_timeout(Some(IO_TIMEOUT))?;
    stream.set_write_timeout(Some(IO_TIMEOUT))?;
    let head = match read_head(&mut stream) {
        Ok(h) => h,
        Err(HeadError::TooLarge) => {
            return reply_and_close(stream, 431, "text/plain", b"request head too large\n")
        }
        Err(HeadError::Io) => return Ok(()),
    };
    let Some((method, target)) = request_line(&head) else {
        return reply_and_close(stream, 400, "text/plain", b"bad request\n");
    };
    if loopback && !host_is_loopback(&head) {
        return reply_and_close(
            stream,
            403,
            "text/plain",
            b"this server answers to 127.0.0.1, localhost or [::1] only\n",
        );
    }
    let Some(route) = Route::of(target) else {
        return reply_and_close(stream, 404, "text/plain", b"not found\n");
    };
    if method != "GET" {
        return reply_and_close(stream, 405, "text/plain", b"only GET\n");
    }
    match route {
        Route::Page => {
            let html = crate::report::inline(PAGE, &view.state())?;
            reply_and_close(stream, 200, "text/html; charset=utf-8", html.as_bytes())
        }
        Route::State => {
            let body = serde_json::to_vec(&view.state())?;
            reply_and_close(stream, 200, "application/json", &body)
        }
        Route::Events => stream_events(stream, view),
    }
}

enum HeadError {
    TooLarge,
    Io,
}

/// The request head (up to the blank line), at most [`MAX_HEAD_BYTES`].
fn read_head(stream: &mut TcpStream) -> Result<Vec<u8>, HeadError> {
    let mut head = Vec::with_capacity(512);
    let mut buf = [0u8; 1024];
    let deadline = Instant::now() + IO_TIMEOUT;
    loop {
        if head.windows(4).any(|w| w == b"\r\n\r\n") || head.windows(2).any(|w| w == b"\n\n") {
            return Ok(head);
        }
        if head.len() > MAX_HEAD_BYTES {
            return Err(HeadError::TooLarge);
        }
        if Instant::now() > deadline {
            return Err(HeadError::Io);
        }
        match stream.read(&mut buf) {
            Ok(0) | Err(_) => return Err(HeadError::Io),
            Ok(n) => head.extend_from_slice(&buf[..n]),
        }
    }
}

/// Whether the request's `Host` names this machine's loopback (or is absent, as from an
/// HTTP/1.0 client). A server on loopback refuses other names: a page elsewhere whose
/// name is made to resolve to 127.0.0.1 (DNS rebinding) sends its own name, and must
/// not read the state.
fn host_is_loopback(head: &[u8]) -> bool {
    let text = String::from_utf8_lossy(head);
    let mut headers = text.lines().skip(1).take_while(|l| !l.trim().is_empty());
    let Some(value) = headers.find_map(|l| {
        let (name, value) = l.split_once(':')?;
        name.trim()
            .eq_ignore_ascii_case("host")
            .then(|| value.trim().to_ascii_lowercase())
    }) else {
        return true;
    };
    let name = match value.strip_prefix('[') {
        Some(v6) => v6.split(']').next().unwrap_or(""),
        None => value.split(':').next().unwrap_or(""),
    };
    matches!(name, "127.0.0.1" | "localhost" | "::1")
}

/// `METHOD TARGET HTTP/x.y` of the head's first line.
fn request_line(head: &[u8]) -> Option<(&str, &str)> {
    let end = head.iter().position(|&b| b == b'\n')?;
    let line = std::str::from_utf8(&head[..end])
        .ok()?
        .trim_end_matches('\r');
    let mut parts = line.split(' ');
    let (method, target, version) = (parts.next()?, parts.next()?, parts.next()?);
    if parts.next().is_some() || !version.starts_with("HTTP/1.") || method.is_empty() {
        return None;
    }
    Some((method, target))
}

fn reason(code: u16) -> &'static str {
    match code {
        200 => "OK",
        400 => "Bad Request",
        403 => "Forbidden",
        404 => "Not Found",
        405 => "Method Not Allowed",
        431 => "Request Header Fields Too Large",
        503 => "Service Unavailable",
        _ => "Error",
    }
}

/// The response head every route shares.
fn head(code: u16, content_type: &str, length: Option<usize>) -> String {
    let mut h = format!(
        "HTTP/1.1 {code} {}\r\nContent-Type: {content_type}\r\nCache-Control: no-store\r\nX-Content-Type-Options: nosniff\r\nContent-Security-Policy: {CSP}\r\nConnection: close\r\n",
        reason(code)
    );
    if let Some(n) = length {
        h.push_str(&format!("Content-Length: {n}\r\n"));
    }
    if code == 405 {
        h.push_str("Allow: GET\r\n");
    }
    h.push_str("\r\n");
    h
}

/// Writes a whole response and closes the connection. What the client still sends
/// (a body we never read) is drained briefly first, so the close does not reset the
/// connection before the client has read the answer.
fn reply_and_close(
    mut stream: TcpStream,
    code: u16,
    content_type: &str,
    body: &[u8],
) -> Result<()> {
    stream.write_all(head(code, content_type, Some(body.len())).as_bytes())?;
    stream.write_all(body)?;
    stream.flush()?;
    let _ = stream.shutdown(Shutdown::Write);
    let _ = stream.set_read_timeout(Some(Duration::from_millis(500)));
    let mut sink = [0u8; 4096];
    let mut drained = 0usize;
    while drained < 1 << 20 {
        match stream.read(&mut sink) {
            Ok(0) | Err(_) => break,
            Ok(n) => drained += n,
        }
    }
    Ok(())
}

/// `GET /events`: what changed, every [`STREAM_PERIOD`], until the client goes away.
fn stream_events(mut stream: TcpStream, view: &LiveView) -> Result<()> {
    stream.write_all(head(200, "text/event-stream", None).as_bytes())?;
    stream.write_all(b"retry: 1000\n\n")?;
    stream.flush()?;
    let mut cursor = Cursor::default();
    let mut last_write = Instant::now();
    loop {
        let mut out = String::new();
        for (name, data) in view.changes(&mut cursor) {
            out.push_str("event: ");
            out.push_str(name);
            out.push_str("\ndata: ");
            // JSON has no raw newline, so one data line holds the event.
            out.push_str(&data.to_string());
            out.push_str("\n\n");
        }
        if out.is_empty() && last_write.elapsed() >= KEEPALIVE {
            out.push_str(": keep-alive\n\n");
        }
        if !out.is_empty() {
            stream.write_all(out.as_bytes())?;
            stream.flush()?;
            last_write = Instant::now();
        }
        std::thread::sleep(STREAM_PERIOD);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_three_routes_are_routes() {
        assert_eq!(Route::of("/"), Some(Route::Page));
        assert_eq!(Route::of("/state"), Some(Route::State));
        assert_eq!(Route::of("/state?x=1"), Some(Route::State));
        assert_eq!(Route::of("/events"), Some(Route::Events));
        for other in [
            "",
            "/index.html",
            "/../../etc/passwd",
            "/state/",
            "//state",
            "/%2e%2e/etc/passwd",
            "/assets/report.html",
            "http://127.0.0.1/state",
            "*",
        ] {
            assert_eq!(Route::of(other), None, "{other}");
        }
    }

    #[test]
    fn the_request_line_is_three_words_of_http_1() {
        assert_eq!(
            request_line(b"GET /state HTTP/1.1\r\nHost: x\r\n\r\n"),
            Some(("GET", "/state"))
        );
        assert_eq!(request_line(b"GET /state\r\n\r\n"), None);
        assert_eq!(request_line(b"GET / HTTP/2\r\n\r\n"), None);
        assert_eq!(request_line(b"GET  / HTTP/1.1\r\n\r\n"), None);
        assert_eq!(request_line(b"\xff / HTTP/1.1\r\n\r\n"), None);
    }

    #[test]
    fn on_loopback_only_loopback_names_are_answered() {
        let head = |host: &str| format!("GET / HTTP/1.1\r\nHost: {host}\r\n\r\n");
        for ok in [
            "127.0.0.1:8080",
            "localhost:8080",
            "LOCALHOST",
            "[::1]:8080",
            "127.0.0.1",
        ] {
            assert!(host_is_loopback(head(ok).as_bytes()), "{ok}");
        }
        for bad in [
            "evil.example:8080",
            "127.0.0.1.evil.example",
            "[::2]:80",
            "localhost.evil",
            "",
        ] {
            assert!(!host_is_loopback(head(bad).as_bytes()), "{bad}");
        }
        assert!(
            host_is_loopback(b"GET / HTTP/1.0\r\n\r\n"),
            "no Host: HTTP/1.0"
        );
    }

    #[test]
    fn a_port_alone_binds_loopback() {
        assert_eq!(
            parse_addr("8080").unwrap(),
            "127.0.0.1:8080".parse::<SocketAddr>().unwrap()
        );
        assert_eq!(
            parse_addr("0.0.0.0:9000").unwrap(),
            "0.0.0.0:9000".parse::<SocketAddr>().unwrap()
        );
        assert!(parse_addr("localhost:80").is_err());
        assert!(parse_addr("127.0.0.1").is_err());
    }
}
