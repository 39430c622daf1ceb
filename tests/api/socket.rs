//! On a real socket: the body limit while streaming, overload, a client that disconnects, slow
//! clients (trickled headers, trickled bodies), and graceful shutdown that lets in-flight requests
//! finish.

use ridespec::http::{serve, Settings};
use std::time::{Duration, Instant};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::TcpStream;
use tokio::sync::oneshot;
use tokio::task::JoinHandle;

struct Server {
    addr: std::net::SocketAddr,
    stop: Option<oneshot::Sender<()>>,
    handle: JoinHandle<std::io::Result<()>>,
}

async fn start(settings: Settings) -> Server {
    start_with(settings, Duration::from_secs(10)).await
}

async fn start_with(settings: Settings, drain_timeout: Duration) -> Server {
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let (stop, rx) = oneshot::channel::<()>();
    let handle = tokio::spawn(async move {
        serve(
            listener,
            &settings,
            async move {
                let _ = rx.await;
            },
            drain_timeout,
        )
        .await
    });
    Server {
        addr,
        stop: Some(stop),
        handle,
    }
}

/// Send raw bytes and read the whole answer (the request asks the server to close).
async fn exchange(addr: std::net::SocketAddr, request: &[u8]) -> String {
    let mut s = TcpStream::connect(addr).await.unwrap();
    s.write_all(request).await.unwrap();
    let mut out = Vec::new();
    let _ = tokio::time::timeout(Duration::from_secs(20), s.read_to_end(&mut out)).await;
    String::from_utf8_lossy(&out).to_string()
}

fn status_of(answer: &str) -> u16 {
    answer
        .split_whitespace()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(0)
}

fn csv(n: usize) -> String {
    ridespec::spectral::synthetic::iso_profile(n, 0.1, 256e-6, 2.0, 1)
        .iter()
        .map(|v| format!("{v}\n"))
        .collect()
}

fn post_head(path: &str, ct: &str, len: Option<usize>) -> String {
    let length = match len {
        Some(n) => format!("content-length: {n}\r\n"),
        None => "transfer-encoding: chunked\r\n".to_string(),
    };
    format!("POST {path} HTTP/1.1\r\nhost: test\r\ncontent-type: {ct}\r\n{length}connection: close\r\n\r\n")
}

/// An analysis upload of a `samples`-sample profile as text/csv, its length declared.
struct Upload {
    head: String,
    body: String,
}

impl Upload {
    fn new(samples: usize) -> Self {
        let body = csv(samples);
        let head = post_head(
            "/v1/analyses?spacing_m=0.1&speeds_kmh=80",
            "text/csv",
            Some(body.len()),
        );
        Self { head, body }
    }

    /// A client that has sent the head and the first `sent` bytes of the body.
    async fn begin(&self, addr: std::net::SocketAddr, sent: usize) -> TcpStream {
        let mut s = TcpStream::connect(addr).await.unwrap();
        s.write_all(self.head.as_bytes()).await.unwrap();
        s.write_all(&self.body.as_bytes()[..sent]).await.unwrap();
        s
    }

    /// The whole request.
    fn bytes(&self) -> Vec<u8> {
        [self.head.as_bytes(), self.body.as_bytes()].concat()
    }
}

/// A server with one worker and no queue, and a client halfway through a 2000-sample upload that
/// holds its only admission slot; also the complete request the holder is sending.
async fn start_with_the_slot_held() -> (Server, TcpStream, Vec<u8>) {
    let server = start(Settings {
        workers: 1,
        queue: 0,
        ..Settings::default()
    })
    .await;
    let upload = Upload::new(2_000);
    let holder = upload.begin(server.addr, upload.body.len() / 2).await;
    tokio::time::sleep(Duration::from_millis(200)).await;
    (server, holder, upload.bytes())
}

#[tokio::test]
async fn body_limit_holds_for_declared_and_streamed_bodies() {
    let server = start(Settings {
        body_limit_bytes: 50_000,
        ..Settings::default()
    })
    .await;
    let body = csv(20_000);
    assert!(body.len() > 50_000);
    // Declared too large: refused before the body is read.
    let head = post_head("/v1/analyses?spacing_m=0.1", "text/csv", Some(body.len()));
    let answer = exchange(server.addr, head.as_bytes()).await;
    assert_eq!(status_of(&answer), 413, "{answer}");
    assert!(answer.contains("application/problem+json"));
    // Chunked, no length: refused once the stream passes the limit.
    let mut req = post_head("/v1/analyses?spacing_m=0.1", "text/csv", None).into_bytes();
    for chunk in body.as_bytes().chunks(8192) {
        req.extend_from_slice(format!("{:x}\r\n", chunk.len()).as_bytes());
        req.extend_from_slice(chunk);
        req.extend_from_slice(b"\r\n");
    }
    req.extend_from_slice(b"0\r\n\r\n");
    let answer = exchange(server.addr, &req).await;
    assert_eq!(status_of(&answer), 413, "{answer}");
    // Within the limit it analyses.
    let small = csv(2_000);
    let mut req = post_head(
        "/v1/analyses?spacing_m=0.1&speeds_kmh=80",
        "text/csv",
        Some(small.len()),
    )
    .into_bytes();
    req.extend_from_slice(small.as_bytes());
    assert_eq!(status_of(&exchange(server.addr, &req).await), 200);
}

#[tokio::test]
async fn saturation_is_503_with_retry_after_and_a_dropped_client_frees_its_slot() {
    // A client that sends half its body holds the only slot.
    let (server, slow, full) = start_with_the_slot_held().await;
    let answer = exchange(server.addr, &full).await;
    assert_eq!(status_of(&answer), 503, "{answer}");
    assert!(
        answer.to_ascii_lowercase().contains("retry-after: 1"),
        "{answer}"
    );
    // Health is not behind the workers.
    let health = exchange(
        server.addr,
        b"GET /healthz HTTP/1.1\r\nhost: t\r\nconnection: close\r\n\r\n",
    )
    .await;
    assert_eq!(status_of(&health), 200);
    // The slow client gives up: its slot comes back.
    drop(slow);
    tokio::time::sleep(Duration::from_millis(200)).await;
    assert_eq!(status_of(&exchange(server.addr, &full).await), 200);
}

#[tokio::test]
async fn sigterm_lets_in_flight_requests_finish_and_refuses_new_connections() {
    let mut server = start(Settings::default()).await;
    let upload = Upload::new(4_000);
    let body = &upload.body;
    let mut in_flight = upload.begin(server.addr, 100).await;
    tokio::time::sleep(Duration::from_millis(200)).await;

    server.stop.take().unwrap().send(()).unwrap();
    tokio::time::sleep(Duration::from_millis(200)).await;
    // The listener is closed to new connections (or they are answered by nothing).
    let refused = match TcpStream::connect(server.addr).await {
        Err(_) => true,
        Ok(mut s) => {
            let _ = s
                .write_all(b"GET /healthz HTTP/1.1\r\nhost: t\r\n\r\n")
                .await;
            let mut buf = [0u8; 64];
            matches!(
                tokio::time::timeout(Duration::from_secs(2), s.read(&mut buf)).await,
                Ok(Ok(0)) | Ok(Err(_)) | Err(_)
            )
        }
    };
    assert!(refused, "a new connection was served after shutdown began");

    // The request already in flight completes.
    in_flight.write_all(&body.as_bytes()[100..]).await.unwrap();
    let mut out = Vec::new();
    in_flight.read_to_end(&mut out).await.unwrap();
    let answer = String::from_utf8_lossy(&out);
    assert_eq!(status_of(&answer), 200, "{answer}");
    assert!(answer.contains("\"iri\""));
    let exit = tokio::time::timeout(Duration::from_secs(10), server.handle)
        .await
        .expect("server stopped");
    assert!(exit.unwrap().is_ok());
}

/// Read until the peer closes (or resets) the connection, for at most `limit`: what arrived, and
/// whether the connection ended within the limit.
async fn read_until_closed(s: &mut TcpStream, limit: Duration) -> (String, bool) {
    let mut out = Vec::new();
    let mut buf = [0u8; 8192];
    let ended = tokio::time::timeout(limit, async {
        loop {
            match s.read(&mut buf).await {
                Ok(0) | Err(_) => return,
                Ok(n) => out.extend_from_slice(&buf[..n]),
            }
        }
    })
    .await
    .is_ok();
    (String::from_utf8_lossy(&out).to_string(), ended)
}

fn analysis_request(body: &str) -> Vec<u8> {
    let mut req = post_head(
        "/v1/analyses?spacing_m=0.1&speeds_kmh=80",
        "text/csv",
        Some(body.len()),
    )
    .into_bytes();
    req.extend_from_slice(body.as_bytes());
    req
}

#[tokio::test]
async fn clients_that_trickle_or_stall_their_headers_are_disconnected() {
    let timeout = Duration::from_millis(400);
    let server = start(Settings {
        header_read_timeout: timeout,
        ..Settings::default()
    })
    .await;

    // Half the headers, then nothing.
    let started = Instant::now();
    let mut stalled = TcpStream::connect(server.addr).await.unwrap();
    stalled
        .write_all(b"POST /v1/analyses?spacing_m=0.1 HTTP/1.1\r\nhost: t\r\ncontent-ty")
        .await
        .unwrap();
    let (answer, closed) = read_until_closed(&mut stalled, Duration::from_secs(10)).await;
    let took = started.elapsed();
    assert!(closed, "a stalled client still holds its connection");
    assert!(answer.is_empty(), "{answer}");
    assert!(
        took >= timeout - Duration::from_millis(50),
        "closed early: {took:?}"
    );

    // One byte every 50 ms: each byte does not buy more time; the deadline is for the whole head.
    let started = Instant::now();
    let mut trickle = TcpStream::connect(server.addr).await.unwrap();
    let head = b"GET /healthz HTTP/1.1\r\nhost: t\r\nx-padding: aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa\r\n\r\n";
    let mut cut_off = false;
    for byte in head.iter() {
        if trickle.write_all(&[*byte]).await.is_err() {
            cut_off = true;
            break;
        }
        // The server closing shows as a readable EOF (or a reset) before a write fails.
        let mut probe = [0u8; 64];
        match tokio::time::timeout(Duration::from_millis(50), trickle.read(&mut probe)).await {
            Err(_) => {}
            Ok(Ok(0)) | Ok(Err(_)) => {
                cut_off = true;
                break;
            }
            Ok(Ok(n)) => panic!("answered a trickled head: {:?}", &probe[..n]),
        }
    }
    let took = started.elapsed();
    assert!(cut_off, "a trickled head was read to the end ({took:?})");
    assert!(
        took >= timeout - Duration::from_millis(50),
        "closed early: {took:?}"
    );
    assert!(took < Duration::from_secs(5), "closed late: {took:?}");

    // A prompt client is served as before, on a keep-alive connection too.
    let mut prompt = TcpStream::connect(server.addr).await.unwrap();
    for _ in 0..2 {
        prompt
            .write_all(b"GET /healthz HTTP/1.1\r\nhost: t\r\n\r\n")
            .await
            .unwrap();
        let mut buf = [0u8; 1024];
        let n = prompt.read(&mut buf).await.unwrap();
        assert_eq!(status_of(&String::from_utf8_lossy(&buf[..n])), 200);
    }
}

#[tokio::test]
async fn a_trickled_body_times_out_503_and_frees_its_admission_slot() {
    let request_timeout = Duration::from_millis(800);
    let server = start(Settings {
        workers: 1,
        queue: 0,
        request_timeout,
        // The header timeout does not apply once the head is in.
        header_read_timeout: Duration::from_millis(200),
        ..Settings::default()
    })
    .await;
    let Upload { head, body } = Upload::new(2_000);
    let started = Instant::now();
    let slow = TcpStream::connect(server.addr).await.unwrap();
    let (mut rx, mut tx) = slow.into_split();
    tx.write_all(head.as_bytes()).await.unwrap();
    // Ten bytes every 50 ms: the 2000 lines would take minutes.
    let writer = tokio::spawn(async move {
        for chunk in body.as_bytes().chunks(10).take(200) {
            if tx.write_all(chunk).await.is_err() {
                return;
            }
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
    });
    let mut out = Vec::new();
    let mut buf = [0u8; 4096];
    let ended = tokio::time::timeout(Duration::from_secs(8), async {
        loop {
            match rx.read(&mut buf).await {
                Ok(0) | Err(_) => return,
                Ok(n) => {
                    out.extend_from_slice(&buf[..n]);
                    // The whole problem document is in once the body of its declared length is.
                    let text = String::from_utf8_lossy(&out);
                    if let Some((head, body)) = text.split_once("\r\n\r\n") {
                        let len = head
                            .lines()
                            .find_map(|l| {
                                l.to_ascii_lowercase()
                                    .strip_prefix("content-length:")
                                    .map(|v| v.trim().parse::<usize>().unwrap())
                            })
                            .unwrap_or(0);
                        if body.len() >= len {
                            return;
                        }
                    }
                }
            }
        }
    })
    .await
    .is_ok();
    let took = started.elapsed();
    writer.abort();
    assert!(ended, "a trickled body held its request past the timeout");
    assert!(
        took >= request_timeout - Duration::from_millis(50),
        "{took:?}"
    );
    let answer = String::from_utf8_lossy(&out).to_string();
    // A 503 problem with Retry-After, or (the only other acceptable end) a closed connection.
    if !answer.is_empty() {
        assert_eq!(status_of(&answer), 503, "{answer}");
        let lower = answer.to_ascii_lowercase();
        assert!(lower.contains("retry-after: 1"), "{answer}");
        assert!(lower.contains("application/problem+json"), "{answer}");
        assert!(answer.contains("urn:ridespec:problem:timeout"), "{answer}");
    }
    // The only admission slot is free again: a prompt request is analysed, not refused.
    let answer = exchange(server.addr, &analysis_request(&csv(2_000))).await;
    assert_eq!(status_of(&answer), 200, "{answer}");
}

#[tokio::test]
async fn sigterm_under_load_drains_then_finishes_every_in_flight_request() {
    let drain_delay = Duration::from_secs(1);
    let drain_timeout = Duration::from_secs(20);
    let mut server = start_with(
        Settings {
            workers: 2,
            queue: 6,
            drain_delay,
            ..Settings::default()
        },
        drain_timeout,
    )
    .await;
    let upload = Upload::new(4_000);
    let body = &upload.body;
    // Six requests in flight: admitted, their bodies half sent.
    let mut in_flight = Vec::new();
    for _ in 0..6 {
        in_flight.push(upload.begin(server.addr, body.len() / 2).await);
    }
    tokio::time::sleep(Duration::from_millis(200)).await;

    let stopped = Instant::now();
    server.stop.take().unwrap().send(()).unwrap();
    // During the drain delay the listener still answers, and /readyz says draining.
    let mut draining = String::new();
    for _ in 0..50 {
        draining = exchange(
            server.addr,
            b"GET /readyz HTTP/1.1\r\nhost: t\r\nconnection: close\r\n\r\n",
        )
        .await;
        if status_of(&draining) == 503 {
            break;
        }
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    assert!(
        stopped.elapsed() < drain_delay,
        "the drain delay ended before /readyz was asked"
    );
    assert_eq!(status_of(&draining), 503, "{draining}");
    assert!(draining.contains(r#""status":"draining""#), "{draining}");

    // Half the in-flight requests finish within the delay, half after the listener closed.
    let mut answers = Vec::new();
    let late = in_flight.split_off(3);
    for mut s in in_flight {
        s.write_all(&body.as_bytes()[body.len() / 2..])
            .await
            .unwrap();
        answers.push(tokio::spawn(async move {
            read_until_closed(&mut s, Duration::from_secs(15)).await
        }));
    }

    // After the delay: new connections are refused.
    tokio::time::sleep(drain_delay.saturating_sub(stopped.elapsed())).await;
    let mut refused = false;
    for _ in 0..40 {
        match TcpStream::connect(server.addr).await {
            Err(_) => {
                refused = true;
                break;
            }
            Ok(_) => tokio::time::sleep(Duration::from_millis(50)).await,
        }
    }
    assert!(
        refused,
        "new connections still accepted after the drain delay"
    );

    for mut s in late {
        s.write_all(&body.as_bytes()[body.len() / 2..])
            .await
            .unwrap();
        answers.push(tokio::spawn(async move {
            read_until_closed(&mut s, Duration::from_secs(15)).await
        }));
    }
    for a in answers {
        let (answer, closed) = a.await.unwrap();
        assert!(
            closed,
            "an in-flight connection was not closed after its answer"
        );
        assert_eq!(status_of(&answer), 200, "{answer}");
        assert!(answer.contains("\"iri\""));
    }
    let exit = tokio::time::timeout(drain_delay + drain_timeout, server.handle)
        .await
        .expect("serve returned within the drain timeout");
    assert!(exit.unwrap().is_ok());
}

#[tokio::test]
async fn the_drain_timeout_bounds_shutdown_when_a_client_never_finishes() {
    let drain_timeout = Duration::from_millis(500);
    let mut server = start_with(Settings::default(), drain_timeout).await;
    let mut stuck = Upload::new(2_000).begin(server.addr, 100).await;
    tokio::time::sleep(Duration::from_millis(200)).await;

    let stopped = Instant::now();
    server.stop.take().unwrap().send(()).unwrap();
    let exit = tokio::time::timeout(Duration::from_secs(10), server.handle)
        .await
        .expect("serve returned");
    assert!(exit.unwrap().is_ok());
    let took = stopped.elapsed();
    assert!(
        took >= drain_timeout - Duration::from_millis(50),
        "{took:?}"
    );
    // The stuck connection is closed, not left running.
    let (_, closed) = read_until_closed(&mut stuck, Duration::from_secs(5)).await;
    assert!(closed, "the stuck connection outlived serve");
}

#[tokio::test]
async fn a_request_refused_before_its_body_is_read_gets_its_answer_and_connection_close() {
    // The only slot is held by a client halfway through its body.
    let (server, holder, _) = start_with_the_slot_held().await;
    let body = csv(2_000);

    // A keep-alive client with a 2 MB body is refused at admission, before its body is read. The
    // server reads and discards the body (rather than closing on it, which would reset the
    // connection under the answer), and says the connection closes.
    let big: Vec<u8> = body.as_bytes().repeat(2_000_000 / body.len() + 1);
    let head = format!(
        "POST /v1/analyses?spacing_m=0.1 HTTP/1.1\r\nhost: t\r\ncontent-type: text/csv\r\ncontent-length: {}\r\n\r\n",
        big.len()
    );
    // A small send buffer, so that the upload cannot hide in the kernel's buffers.
    let socket = tokio::net::TcpSocket::new_v4().unwrap();
    socket.set_send_buffer_size(64 * 1024).unwrap();
    let s = socket.connect(server.addr).await.unwrap();
    let (mut rx, mut tx) = s.into_split();
    let writer = tokio::spawn(async move {
        tx.write_all(head.as_bytes()).await?;
        tx.write_all(&big).await?;
        tx.flush().await
    });
    let mut out = Vec::new();
    let read = tokio::time::timeout(Duration::from_secs(10), rx.read_to_end(&mut out)).await;
    assert!(
        matches!(read, Ok(Ok(_))),
        "the connection ended in {read:?}"
    );
    let answer = String::from_utf8_lossy(&out).to_string();
    assert_eq!(status_of(&answer), 503, "{answer}");
    let lower = answer.to_ascii_lowercase();
    assert!(lower.contains("retry-after: 1"), "{answer}");
    assert!(lower.contains("connection: close"), "{answer}");
    assert!(
        answer.ends_with('}'),
        "the problem document was cut: {answer}"
    );
    let wrote = tokio::time::timeout(Duration::from_secs(10), writer)
        .await
        .expect("the upload ended")
        .unwrap();
    assert!(wrote.is_ok(), "the upload was cut: {wrote:?}");
    drop(holder);
}

#[tokio::test]
async fn past_the_connection_limit_new_clients_wait_until_one_closes() {
    let server = start(Settings {
        max_connections: 2,
        ..Settings::default()
    })
    .await;
    let health = b"GET /healthz HTTP/1.1\r\nhost: t\r\n\r\n";
    // Two keep-alive clients, each answered once, hold both connections.
    let mut held = Vec::new();
    for _ in 0..2 {
        let mut s = TcpStream::connect(server.addr).await.unwrap();
        s.write_all(health).await.unwrap();
        let mut buf = [0u8; 512];
        let n = tokio::time::timeout(Duration::from_secs(5), s.read(&mut buf))
            .await
            .expect("an answer within the limit")
            .unwrap();
        assert_eq!(status_of(&String::from_utf8_lossy(&buf[..n])), 200);
        held.push(s);
    }
    // A third connects (the kernel's backlog takes it) but is not served while both are open.
    let mut third = TcpStream::connect(server.addr).await.unwrap();
    third
        .write_all(b"GET /healthz HTTP/1.1\r\nhost: t\r\nconnection: close\r\n\r\n")
        .await
        .unwrap();
    let mut out = Vec::new();
    let waited =
        tokio::time::timeout(Duration::from_millis(500), third.read_to_end(&mut out)).await;
    assert!(
        waited.is_err() && out.is_empty(),
        "served past the limit: {:?}",
        String::from_utf8_lossy(&out)
    );
    // One closes: the third is accepted and answered.
    drop(held.pop());
    tokio::time::timeout(Duration::from_secs(5), third.read_to_end(&mut out))
        .await
        .expect("served once a connection closed")
        .unwrap();
    assert_eq!(status_of(&String::from_utf8_lossy(&out)), 200);
}
