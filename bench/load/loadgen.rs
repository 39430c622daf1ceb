//! A small HTTP/1.1 load generator for bench/load/*.sh, standard library only (built with
//! `rustc -O`, no crates): fixed-rate (open loop) or as-fast-as-possible (closed loop) POSTs of one
//! body over keep-alive connections, recording for every answer its status, its latency and
//! whether a 503 carried Retry-After -- which wrk and oha do not report per status.
//!
//!     loadgen --addr 127.0.0.1:8080 --path '/v1/analyses?spacing_m=0.1' --body profile.csv \
//!             --content-type text/csv --connections 16 --duration 30 [--rate 400]
//!
//! With --rate, request i is due at start + i/rate and its latency is counted from when it was
//! due, not from when a connection was free to send it (no coordinated omission); `late` counts
//! requests sent more than 10 ms after they were due (too few connections, or a busy generator).
//! Only 127.0.0.1 / localhost / ::1 are accepted as --addr. A JSON summary goes to stdout.

use std::io::{ErrorKind, Read, Write};
use std::net::{Shutdown, SocketAddr, TcpStream, ToSocketAddrs};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

struct Args {
    addr: SocketAddr,
    path: String,
    body: Vec<u8>,
    content_type: String,
    connections: usize,
    duration: Duration,
    rate: f64,
    timeout: Duration,
}

fn parse_args() -> Args {
    let mut a: Vec<String> = std::env::args().skip(1).collect();
    let mut take = |name: &str| -> Option<String> {
        let i = a.iter().position(|x| x == name)?;
        let v = a
            .get(i + 1)
            .cloned()
            .unwrap_or_else(|| die(&format!("{name} needs a value")));
        a.drain(i..=i + 1);
        Some(v)
    };
    let addr_text = take("--addr").unwrap_or_else(|| "127.0.0.1:8080".into());
    let addr = addr_text
        .to_socket_addrs()
        .unwrap_or_else(|e| die(&format!("--addr {addr_text}: {e}")))
        .next()
        .unwrap_or_else(|| die("--addr resolves to nothing"));
    if !addr.ip().is_loopback() {
        die("loadgen only talks to loopback addresses");
    }
    let body = match take("--body") {
        Some(p) => std::fs::read(&p).unwrap_or_else(|e| die(&format!("--body {p}: {e}"))),
        None => Vec::new(),
    };
    let num = |v: Option<String>, d: f64, name: &str| -> f64 {
        v.map(|s| {
            s.parse()
                .unwrap_or_else(|_| die(&format!("{name}: not a number")))
        })
        .unwrap_or(d)
    };
    let args = Args {
        addr,
        path: take("--path").unwrap_or_else(|| "/v1/analyses".into()),
        content_type: take("--content-type").unwrap_or_else(|| "text/csv".into()),
        connections: num(take("--connections"), 16.0, "--connections") as usize,
        duration: Duration::from_secs_f64(num(take("--duration"), 10.0, "--duration")),
        rate: num(take("--rate"), 0.0, "--rate"),
        timeout: Duration::from_secs_f64(num(take("--timeout"), 60.0, "--timeout")),
        body,
    };
    if !a.is_empty() {
        die(&format!("unknown arguments: {a:?}"));
    }
    if args.connections == 0 || args.connections > 4096 {
        die("--connections must be 1..=4096");
    }
    if args.duration.is_zero() || args.duration > Duration::from_secs(600) {
        die("--duration must be in (0, 600] s");
    }
    args
}

fn die(msg: &str) -> ! {
    eprintln!("loadgen: {msg}");
    std::process::exit(2)
}

#[derive(Clone, Copy)]
struct Sample {
    status: u16,
    retry_after: bool,
    /// Microseconds from sending (closed loop) or from being due (open loop) to the whole answer.
    latency_us: u64,
}

#[derive(Default)]
struct Tally {
    samples: Vec<Sample>,
    /// Connection errors: refused, reset before an answer, timeouts, malformed answers.
    errors: u64,
    error_kinds: std::collections::BTreeMap<String, u64>,
    connects: u64,
    late: u64,
}

impl Tally {
    fn error(&mut self, kind: &str) {
        self.errors += 1;
        *self.error_kinds.entry(kind.to_string()).or_default() += 1;
    }
}

/// One answer read off the connection: status, Retry-After present, connection to be closed.
struct Answer {
    status: u16,
    retry_after: bool,
    close: bool,
}

fn find(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}

/// Read one response (Content-Length or chunked body) from `s`; `buf` keeps bytes past it.
fn read_answer(s: &mut TcpStream, buf: &mut Vec<u8>) -> std::io::Result<Answer> {
    let mut chunk = [0u8; 65536];
    let head_end = loop {
        if let Some(i) = find(buf, b"\r\n\r\n") {
            break i + 4;
        }
        let n = s.read(&mut chunk)?;
        if n == 0 {
            return Err(std::io::Error::new(
                ErrorKind::UnexpectedEof,
                "closed before an answer",
            ));
        }
        buf.extend_from_slice(&chunk[..n]);
    };
    let head = String::from_utf8_lossy(&buf[..head_end]).to_ascii_lowercase();
    let bad = |m: &str| std::io::Error::new(ErrorKind::InvalidData, m.to_string());
    let status: u16 = head
        .split_whitespace()
        .nth(1)
        .and_then(|v| v.parse().ok())
        .ok_or_else(|| bad("no status"))?;
    let header = |name: &str| {
        head.lines()
            .find_map(|l| l.strip_prefix(name).and_then(|r| r.strip_prefix(':')))
            .map(|v| v.trim().to_string())
    };
    let retry_after = header("retry-after").is_some_and(|v| !v.is_empty());
    let close = header("connection").is_some_and(|v| v.contains("close"));
    let chunked = header("transfer-encoding").is_some_and(|v| v.contains("chunked"));
    buf.drain(..head_end);
    if chunked {
        loop {
            let line_end = loop {
                if let Some(i) = find(buf, b"\r\n") {
                    break i;
                }
                let n = s.read(&mut chunk)?;
                if n == 0 {
                    return Err(bad("closed inside a chunked body"));
                }
                buf.extend_from_slice(&chunk[..n]);
            };
            let size_text = String::from_utf8_lossy(&buf[..line_end]).to_string();
            let size = usize::from_str_radix(size_text.split(';').next().unwrap_or("").trim(), 16)
                .map_err(|_| bad("bad chunk size"))?;
            let need = line_end + 2 + size + 2;
            while buf.len() < need {
                let n = s.read(&mut chunk)?;
                if n == 0 {
                    return Err(bad("closed inside a chunk"));
                }
                buf.extend_from_slice(&chunk[..n]);
            }
            buf.drain(..need);
            if size == 0 {
                break;
            }
        }
    } else {
        let len: usize = match header("content-length") {
            Some(v) => v.parse().map_err(|_| bad("bad content-length"))?,
            None if close => usize::MAX,
            None => 0,
        };
        while buf.len() < len {
            let n = s.read(&mut chunk)?;
            if n == 0 {
                if len == usize::MAX {
                    break;
                }
                return Err(bad("closed inside the body"));
            }
            buf.extend_from_slice(&chunk[..n]);
        }
        let len = len.min(buf.len());
        buf.drain(..len);
    }
    Ok(Answer {
        status,
        retry_after,
        close,
    })
}

fn worker(args: Arc<Args>, request: Arc<Vec<u8>>, next: Arc<AtomicU64>, start: Instant) -> Tally {
    let mut t = Tally::default();
    let end = start + args.duration;
    let mut conn: Option<TcpStream> = None;
    let mut buf = Vec::new();
    loop {
        let i = next.fetch_add(1, Ordering::Relaxed);
        let due = if args.rate > 0.0 {
            let due = start + Duration::from_secs_f64(i as f64 / args.rate);
            if due >= end {
                break;
            }
            let now = Instant::now();
            if due > now {
                std::thread::sleep(due - now);
            } else if now - due > Duration::from_millis(10) {
                t.late += 1;
            }
            due
        } else {
            let now = Instant::now();
            if now >= end {
                break;
            }
            now
        };
        if conn.is_none() {
            match TcpStream::connect_timeout(&args.addr, Duration::from_secs(5)) {
                Ok(s) => {
                    let _ = s.set_nodelay(true);
                    let _ = s.set_read_timeout(Some(args.timeout));
                    let _ = s.set_write_timeout(Some(args.timeout));
                    t.connects += 1;
                    buf.clear();
                    conn = Some(s);
                }
                Err(e) => {
                    t.error(&format!("connect: {:?}", e.kind()));
                    std::thread::sleep(Duration::from_millis(10));
                    continue;
                }
            }
        }
        let s = conn.as_mut().expect("connected");
        // The server may answer (503, 413) before it has read the body, and close: a failed write
        // is not yet a failed request, the answer may be waiting to be read.
        let wrote = s.write_all(&request);
        let answer = read_answer(s, &mut buf);
        let done = Instant::now();
        match answer {
            Ok(a) => {
                t.samples.push(Sample {
                    status: a.status,
                    retry_after: a.retry_after,
                    latency_us: (done - due).as_micros() as u64,
                });
                if a.close || wrote.is_err() {
                    if let Some(s) = conn.take() {
                        let _ = s.shutdown(Shutdown::Both);
                    }
                }
            }
            Err(e) => {
                let kind = match &wrote {
                    Err(w) => format!("write {:?} / read {:?}", w.kind(), e.kind()),
                    Ok(()) => format!("read {:?}", e.kind()),
                };
                t.error(&kind);
                conn = None;
            }
        }
    }
    t
}

fn percentile(sorted: &[u64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let rank = ((p / 100.0) * sorted.len() as f64).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1] as f64 / 1000.0
}

fn stats(mut lat: Vec<u64>) -> String {
    lat.sort_unstable();
    let mean = if lat.is_empty() {
        f64::NAN
    } else {
        lat.iter().sum::<u64>() as f64 / lat.len() as f64 / 1000.0
    };
    let f = |v: f64| {
        if v.is_finite() {
            format!("{v:.3}")
        } else {
            "null".into()
        }
    };
    format!(
        r#"{{"count": {}, "mean_ms": {}, "p50_ms": {}, "p90_ms": {}, "p99_ms": {}, "max_ms": {}}}"#,
        lat.len(),
        f(mean),
        f(percentile(&lat, 50.0)),
        f(percentile(&lat, 90.0)),
        f(percentile(&lat, 99.0)),
        f(lat.last().map_or(f64::NAN, |&v| v as f64 / 1000.0)),
    )
}

fn main() {
    let args = Arc::new(parse_args());
    let host = args.addr.to_string();
    let mut request = format!(
        "POST {} HTTP/1.1\r\nhost: {host}\r\nuser-agent: ridespec-loadgen\r\ncontent-type: {}\r\ncontent-length: {}\r\n\r\n",
        args.path,
        args.content_type,
        args.body.len()
    )
    .into_bytes();
    request.extend_from_slice(&args.body);
    let request = Arc::new(request);
    let next = Arc::new(AtomicU64::new(0));
    let start = Instant::now() + Duration::from_millis(50);
    let threads: Vec<_> = (0..args.connections)
        .map(|_| {
            let (a, r, n) = (args.clone(), request.clone(), next.clone());
            std::thread::Builder::new()
                .stack_size(256 * 1024)
                .spawn(move || worker(a, r, n, start))
                .expect("a thread")
        })
        .collect();
    let mut all = Tally::default();
    for th in threads {
        let t = th.join().expect("a worker");
        all.samples.extend(t.samples);
        all.errors += t.errors;
        for (k, v) in t.error_kinds {
            *all.error_kinds.entry(k).or_default() += v;
        }
        all.connects += t.connects;
        all.late += t.late;
    }
    let elapsed = start.elapsed().as_secs_f64();
    let mut by_status = std::collections::BTreeMap::<u16, u64>::new();
    for s in &all.samples {
        *by_status.entry(s.status).or_default() += 1;
    }
    let ok: Vec<u64> = all
        .samples
        .iter()
        .filter(|s| (200..300).contains(&s.status))
        .map(|s| s.latency_us)
        .collect();
    let refused: Vec<u64> = all
        .samples
        .iter()
        .filter(|s| s.status == 503)
        .map(|s| s.latency_us)
        .collect();
    let without_retry_after = all
        .samples
        .iter()
        .filter(|s| s.status == 503 && !s.retry_after)
        .count();
    let statuses: Vec<String> = by_status
        .iter()
        .map(|(k, v)| format!(r#""{k}": {v}"#))
        .collect();
    let kinds: Vec<String> = all
        .error_kinds
        .iter()
        .map(|(k, v)| format!(r#""{}": {v}"#, k.replace('"', "'")))
        .collect();
    println!(
        r#"{{"elapsed_s": {elapsed:.3}, "rate_target": {}, "connections": {}, "body_bytes": {}, "answers": {}, "answers_per_s": {:.1}, "ok_per_s": {:.1}, "statuses": {{{}}}, "errors": {}, "error_kinds": {{{}}}, "connects": {}, "late": {}, "503_without_retry_after": {}, "latency_2xx": {}, "latency_503": {}}}"#,
        args.rate,
        args.connections,
        args.body.len(),
        all.samples.len(),
        all.samples.len() as f64 / elapsed,
        ok.len() as f64 / elapsed,
        statuses.join(", "),
        all.errors,
        kinds.join(", "),
        all.connects,
        all.late,
        without_retry_after,
        stats(ok),
        stats(refused),
    );
}
