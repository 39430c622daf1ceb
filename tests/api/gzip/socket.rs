//! The binary over a real socket, its peak RSS (`VmHWM`) read before and after a gzip bomb.

use super::*;

/// The server binary, as `ridespec serve` runs, killed when dropped.
struct Served {
    child: std::process::Child,
    addr: String,
}

impl Served {
    fn start(body_limit_bytes: usize) -> Self {
        let (child, addr) = serve_json(
            std::process::Command::new(env!("CARGO_BIN_EXE_ridespec"))
                .env("RIDESPEC_BODY_LIMIT_BYTES", body_limit_bytes.to_string()),
        );
        Self { child, addr }
    }

    /// The process's peak resident set so far (`VmHWM`), in bytes.
    fn peak_rss(&self) -> usize {
        let status = std::fs::read_to_string(format!("/proc/{}/status", self.child.id())).unwrap();
        let kb: usize = status
            .lines()
            .find_map(|l| l.strip_prefix("VmHWM:"))
            .and_then(|v| v.trim().strip_suffix("kB"))
            .and_then(|v| v.trim().parse().ok())
            .expect("VmHWM in /proc/<pid>/status");
        kb << 10
    }

    /// POST `body` as one request on its own connection; the status and the body of the answer.
    fn post(
        &self,
        path: &str,
        content_type: &str,
        coding: Option<&str>,
        body: &[u8],
    ) -> (u16, Vec<u8>) {
        use std::io::Read;
        let mut s = std::net::TcpStream::connect(&self.addr).unwrap();
        s.set_read_timeout(Some(std::time::Duration::from_secs(60)))
            .unwrap();
        let coding = coding.map_or(String::new(), |c| format!("content-encoding: {c}\r\n"));
        let head = format!(
            "POST {path} HTTP/1.1\r\nhost: t\r\ncontent-type: {content_type}\r\n{coding}\
             content-length: {}\r\nconnection: close\r\n\r\n",
            body.len()
        );
        s.write_all(head.as_bytes()).unwrap();
        // The server may answer (and stop reading) before the whole body is sent.
        let _ = s.write_all(body);
        let mut out = Vec::new();
        s.read_to_end(&mut out).unwrap();
        let split = out
            .windows(4)
            .position(|w| w == b"\r\n\r\n")
            .expect("an HTTP answer");
        let status = std::str::from_utf8(&out[9..12]).unwrap().parse().unwrap();
        (status, out[split + 4..].to_vec())
    }

    /// POST the gzip `bomb` to `path` as `content_type`, the peak RSS read before and after (and
    /// shown, `what` the bomb and `against` the limit it meets): the answer must be a 413
    /// body-too-large problem (with `detail`, where one is given), and the peak must have grown by
    /// less than `bound`. The answer's body.
    fn post_bomb(
        &self,
        what: &str,
        against: &str,
        (path, content_type): (&str, &str),
        bomb: &[u8],
        detail: Option<&str>,
        bound: usize,
    ) -> Vec<u8> {
        let before = self.peak_rss();
        let (status, answer) = self.post(path, content_type, Some("gzip"), bomb);
        let after = self.peak_rss();
        eprintln!(
            "{what} ({} bytes, {BOMB_INFLATED} inflated) {against}: peak RSS {} KiB before, {} KiB after (+{} KiB)",
            bomb.len(),
            before >> 10,
            after >> 10,
            (after - before) >> 10
        );
        assert_eq!(status, 413, "{}", String::from_utf8_lossy(&answer));
        let problem: Value = serde_json::from_slice(&answer).unwrap();
        assert_eq!(problem["type"], "urn:ridespec:problem:body-too-large");
        if let Some(detail) = detail {
            assert_eq!(problem["detail"], detail);
        }
        assert!(
            after < before + bound,
            "peak RSS grew by {} KiB for the bomb",
            (after - before) >> 10
        );
        answer
    }
}

impl Drop for Served {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

#[test]
fn over_a_socket_the_bomb_is_413_and_the_servers_peak_rss_stays_bounded() {
    // JSON bodies are read whole up to the limit, so the limit is what a body may cost: 8 MiB
    // here, a twelfth of what the bomb inflates to.
    const LIMIT: usize = 8 << 20;
    const BOUND: usize = 32 << 20;
    const { assert!(BOMB_INFLATED > LIMIT + BOUND) };
    let served = Served::start(LIMIT);
    let bomb = bomb_of(0);
    // Warm up what any request allocates: the runtime's buffers, a gzip decoder, an analysis.
    let (_, path, ct, body) = bodies().swap_remove(0);
    for _ in 0..3 {
        let (status, _) = served.post(&path, &ct, Some("gzip"), &gzip(&body));
        assert_eq!(status, 200);
    }
    let answer = served.post_bomb(
        "gzip bomb",
        &format!("against a {LIMIT}-byte limit"),
        ("/v1/analyses", "application/json"),
        &bomb,
        Some(&format!(
            "the body limit is {LIMIT} bytes (RIDESPEC_BODY_LIMIT_BYTES)"
        )),
        BOUND,
    );
    // The reference answer: the limit's worth and one byte more of zeros sent plain.
    let (status, plain) = served.post(
        "/v1/analyses",
        "application/json",
        None,
        &vec![0; LIMIT + 1],
    );
    assert_eq!((status, plain), (413, answer));
}

#[test]
fn over_a_socket_an_upload_bomb_costs_no_memory_at_the_default_limit() {
    // An upload is parsed as it streams and holds nothing of a blank line: 100 MiB of newlines,
    // gzipped, is a 413 at the default 64 MiB, and what the server holds stays small.
    const BOUND: usize = 32 << 20;
    let bomb = bomb_of(b'\n');
    const { assert!(BOMB_INFLATED > DEFAULT_BODY_LIMIT_BYTES) };
    let served = Served::start(DEFAULT_BODY_LIMIT_BYTES);
    let (_, path, ct, body) = bodies().swap_remove(1);
    for _ in 0..3 {
        let (status, _) = served.post(&path, &ct, Some("gzip"), &gzip(&body));
        assert_eq!(status, 200);
    }
    served.post_bomb(
        "gzip newline bomb",
        "as text/csv against the default limit",
        ("/v1/analyses?spacing_m=0.1", "text/csv"),
        &bomb,
        None,
        BOUND,
    );
}
