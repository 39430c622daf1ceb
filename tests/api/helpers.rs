use axum::body::{Body, Bytes};
use axum::http::{header, HeaderMap, Request, StatusCode};
use axum::Router;
use http_body_util::BodyExt;
use ridespec::http::{app, Settings};
use serde_json::Value;
use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use tower::ServiceExt;

pub const MANIFEST: &str = env!("CARGO_MANIFEST_DIR");

pub fn read(path: &str) -> Vec<u8> {
    std::fs::read(format!("{MANIFEST}/{path}")).unwrap()
}

/// The service in process, driven through `oneshot`.
pub struct TestApp {
    router: Router,
}

pub struct Reply {
    pub status: StatusCode,
    pub headers: HeaderMap,
    pub body: Bytes,
}

impl Reply {
    pub fn json(&self) -> Value {
        serde_json::from_slice(&self.body)
            .unwrap_or_else(|e| panic!("not JSON ({e}): {}", String::from_utf8_lossy(&self.body)))
    }
    pub fn content_type(&self) -> &str {
        self.headers
            .get(header::CONTENT_TYPE)
            .and_then(|v| v.to_str().ok())
            .unwrap_or("")
    }
    /// Assert a problem document with this status, and return it.
    pub fn problem(&self, status: u16) -> Value {
        assert_eq!(
            self.status.as_u16(),
            status,
            "{}",
            String::from_utf8_lossy(&self.body)
        );
        assert_eq!(self.content_type(), "application/problem+json");
        let p = self.json();
        assert_eq!(p["status"], status);
        for key in ["type", "title", "detail"] {
            assert!(
                p[key].as_str().is_some_and(|s| !s.is_empty()),
                "problem without {key}: {p}"
            );
        }
        p
    }
}

pub fn spawn_app() -> TestApp {
    spawn_app_with(Settings::default())
}

pub fn spawn_app_with(settings: Settings) -> TestApp {
    TestApp {
        router: app(&settings),
    }
}

impl TestApp {
    /// A router made otherwise (with a state the test keeps a handle on).
    pub fn from_router(router: Router) -> Self {
        Self { router }
    }

    pub async fn send(&self, req: Request<Body>) -> Reply {
        let res = self.router.clone().oneshot(req).await.unwrap();
        let (parts, body) = res.into_parts();
        Reply {
            status: parts.status,
            headers: parts.headers,
            body: body.collect().await.unwrap().to_bytes(),
        }
    }

    pub async fn get(&self, path: &str) -> Reply {
        self.send(Request::get(path).body(Body::empty()).unwrap())
            .await
    }

    pub async fn post(&self, path: &str, content_type: &str, body: impl Into<Body>) -> Reply {
        self.send(
            Request::post(path)
                .header(header::CONTENT_TYPE, content_type)
                .body(body.into())
                .unwrap(),
        )
        .await
    }

    pub async fn post_json(&self, path: &str, value: &Value) -> Reply {
        self.post(path, "application/json", serde_json::to_vec(value).unwrap())
            .await
    }
}

/// A multipart/form-data body with the given (name, filename, content) parts.
pub fn multipart(parts: &[(&str, Option<&str>, &[u8])]) -> (String, Vec<u8>) {
    let boundary = "ridespec-test-boundary-7d1f";
    let mut body = Vec::new();
    for (name, filename, content) in parts {
        body.extend_from_slice(format!("--{boundary}\r\n").as_bytes());
        match filename {
            Some(f) => body.extend_from_slice(
                format!("Content-Disposition: form-data; name=\"{name}\"; filename=\"{f}\"\r\nContent-Type: text/plain\r\n\r\n")
                    .as_bytes(),
            ),
            None => body.extend_from_slice(format!("Content-Disposition: form-data; name=\"{name}\"\r\n\r\n").as_bytes()),
        }
        body.extend_from_slice(content);
        body.extend_from_slice(b"\r\n");
    }
    body.extend_from_slice(format!("--{boundary}--\r\n").as_bytes());
    (format!("multipart/form-data; boundary={boundary}"), body)
}

/// A synthetic class-C profile of `n` samples at 0.1 m, as elevations (m).
pub fn class_c(n: usize) -> Vec<f64> {
    ridespec::spectral::synthetic::iso_profile(n, 0.1, 256e-6, 2.0, 42)
}

/// Spawn `cmd` (the binary, or a prefix that runs it) with `serve --addr 127.0.0.1:0
/// --log-format json` appended, `RUST_LOG` unset, stdin and stdout null and stderr piped; the
/// child and the address it bound ([`bound_address`]).
pub fn serve_json(cmd: &mut Command) -> (Child, String) {
    let mut server = cmd
        .args(["serve", "--addr", "127.0.0.1:0", "--log-format", "json"])
        .env_remove("RUST_LOG")
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let addr = bound_address(&mut server);
    (server, addr)
}

/// Read the JSON log lines on the server's stderr until the "serving" one, and return its address.
pub fn bound_address(server: &mut Child) -> String {
    let stderr = server.stderr.take().unwrap();
    let mut lines = BufReader::new(stderr).lines();
    for line in lines.by_ref() {
        let line = line.unwrap();
        let Ok(v) = serde_json::from_str::<serde_json::Value>(&line) else {
            continue;
        };
        if v["fields"]["message"] == "serving" {
            let addr = v["fields"]["addr"].as_str().unwrap().to_string();
            // Keep draining the log so the server never blocks on a full pipe.
            std::thread::spawn(move || for _ in lines {});
            return addr;
        }
    }
    panic!("the server exited before serving: {:?}", server.wait());
}
