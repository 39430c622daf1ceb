//! On a real socket: the body limit while streaming, overload, a client that disconnects, and
//! graceful shutdown that lets an in-flight request finish.

use ridespec::http::{serve, Settings};
use std::time::Duration;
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
            Duration::from_secs(10),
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
    let server = start(Settings {
        workers: 1,
        queue: 0,
        ..Settings::default()
    })
    .await;
    let body = csv(2_000);
    let head = post_head(
        "/v1/analyses?spacing_m=0.1&speeds_kmh=80",
        "text/csv",
        Some(body.len()),
    );
    // A client that sends half its body holds the only slot.
    let mut slow = TcpStream::connect(server.addr).await.unwrap();
    slow.write_all(head.as_bytes()).await.unwrap();
    slow.write_all(&body.as_bytes()[..body.len() / 2])
        .await
        .unwrap();
    tokio::time::sleep(Duration::from_millis(200)).await;
    let mut full = head.clone().into_bytes();
    full.extend_from_slice(body.as_bytes());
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
    let body = csv(4_000);
    let head = post_head(
        "/v1/analyses?spacing_m=0.1&speeds_kmh=80",
        "text/csv",
        Some(body.len()),
    );
    let mut in_flight = TcpStream::connect(server.addr).await.unwrap();
    in_flight.write_all(head.as_bytes()).await.unwrap();
    in_flight.write_all(&body.as_bytes()[..100]).await.unwrap();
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
