//! The binary as the container runs it: a non-root user (uid 10001) on a read-only root
//! filesystem. Without a container engine here, a private mount namespace (util-linux `unshare`)
//! remounts `/` read-only for the server alone, as `docker run --read-only` does, and `setpriv`
//! drops to the container's uid. The service must start, answer analyses, and stop cleanly on
//! SIGTERM writing nothing.

use std::io::{Read, Write};
use std::net::TcpStream;
use std::process::Command;
use std::time::Duration;

use crate::helpers::serve_json;
use ridespec::close::assert_close;

/// `sh -c` script run in the new mount namespace: remount `/` read-only, prove it, then exec.
const READ_ONLY_THEN_EXEC: &str = r#"mount -o remount,bind,ro / || exit 90
if touch /tmp/ridespec-read-only-probe 2>/dev/null; then exit 91; fi
exec "$@""#;

/// The command prefix that runs a program under a read-only root, or `None` where this machine
/// cannot make mount namespaces (then the test says so and checks nothing).
fn read_only_root() -> Option<Vec<String>> {
    let uid = String::from_utf8(Command::new("id").arg("-u").output().ok()?.stdout).ok()?;
    let root = uid.trim() == "0";
    // As root: a mount namespace only, then the container's user; otherwise a user namespace
    // too (mapped to root inside, so the remount is allowed), keeping this user.
    let mut prefix = vec!["unshare"];
    if !root {
        prefix.push("--map-root-user");
    }
    prefix.extend(["--mount", "--propagation", "private"]);
    prefix.extend(["sh", "-c", READ_ONLY_THEN_EXEC, "sh"]);
    if root {
        prefix.extend([
            "setpriv",
            "--reuid",
            "10001",
            "--regid",
            "10001",
            "--clear-groups",
        ]);
    }
    let probe = Command::new(prefix[0])
        .args(&prefix[1..])
        .arg("true")
        .output()
        .ok()?;
    match probe.status.code() {
        Some(0) => Some(prefix.iter().map(|s| s.to_string()).collect()),
        // The remount took but writes still succeed: the premise is wrong, fail loudly.
        Some(91) => panic!("/ remounted read-only still accepts writes"),
        _ => {
            eprintln!(
                "cannot make a read-only mount namespace here ({}): {}",
                probe.status,
                String::from_utf8_lossy(&probe.stderr).trim()
            );
            None
        }
    }
}

/// [`read_only_root`], or where there is none: a failure in CI (`CI=true`: the test must run
/// there), and elsewhere a "SKIPPED" line written past the test harness's capture, so that a
/// passing run says what it did not check.
fn read_only_root_or_skip(what: &str) -> Option<Vec<String>> {
    use std::io::Write;
    let prefix = read_only_root();
    if prefix.is_none() {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "{what}: no mount namespaces in CI, where this test must run"
        );
        let _ = writeln!(
            std::io::stderr(),
            "SKIPPED {what}: no mount namespaces on this machine (nothing was checked)"
        );
    }
    prefix
}

/// The binary and the WTP-46 bump profile copied to a world-readable directory, so the
/// container's user can reach them wherever the checkout lives; removed on drop.
struct Staged {
    dir: std::path::PathBuf,
}

impl Staged {
    fn new(name: &str) -> Self {
        use std::os::unix::fs::PermissionsExt;
        let dir = std::env::temp_dir().join(format!("ridespec-ro-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o755)).unwrap();
        std::fs::copy(env!("CARGO_BIN_EXE_ridespec"), dir.join("ridespec")).unwrap();
        std::fs::copy(
            concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/tests/fixtures/bump_profile_dx0.25_mm.csv"
            ),
            dir.join("bump.csv"),
        )
        .unwrap();
        for f in ["ridespec", "bump.csv"] {
            std::fs::set_permissions(dir.join(f), std::fs::Permissions::from_mode(0o755)).unwrap();
        }
        Self { dir }
    }
    fn path(&self, file: &str) -> String {
        self.dir.join(file).to_str().unwrap().to_string()
    }
    fn bump(&self) -> Vec<u8> {
        std::fs::read(self.dir.join("bump.csv")).unwrap()
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// The published IRI of the WTP-46 bump profile over its 30 m (ASTM E1926 / Sayers 1986).
const WTP46_IRI_M_PER_KM: f64 = 2.04955;

fn exchange(addr: &str, request: &[u8]) -> String {
    let mut s = TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(20))).unwrap();
    s.write_all(request).unwrap();
    let mut out = String::new();
    s.read_to_string(&mut out).unwrap();
    out
}

#[test]
fn the_service_serves_and_stops_cleanly_as_non_root_on_a_read_only_root() {
    let Some(prefix) = read_only_root_or_skip("read-only root") else {
        return;
    };
    let staged = Staged::new("serve");
    let (mut server, addr) = serve_json(
        Command::new(&prefix[0])
            .args(&prefix[1..])
            .arg(staged.path("ridespec")),
    );

    let ready = exchange(
        &addr,
        b"GET /readyz HTTP/1.1\r\nhost: t\r\nconnection: close\r\n\r\n",
    );
    assert!(ready.starts_with("HTTP/1.1 200"), "{ready}");
    let body = staged.bump();
    let mut request = format!(
        "POST /v1/analyses?units=mm HTTP/1.1\r\nhost: t\r\ncontent-type: text/csv\r\n\
         content-length: {}\r\nconnection: close\r\n\r\n",
        body.len()
    )
    .into_bytes();
    request.extend_from_slice(&body);
    let answer = exchange(&addr, &request);
    assert!(answer.starts_with("HTTP/1.1 200"), "{answer}");
    let json: serde_json::Value =
        serde_json::from_str(answer.split_once("\r\n\r\n").unwrap().1).unwrap();
    let iri = json["iri"]["m_per_km"].as_f64().unwrap();
    assert_close("IRI", iri, WTP46_IRI_M_PER_KM, 0.0, 1e-4);

    let killed = Command::new("kill")
        .args(["-TERM", &server.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let status = server.wait().unwrap();
    assert!(status.success(), "exit after SIGTERM: {status}");
}

#[test]
fn the_cli_analyses_a_file_on_a_read_only_root() {
    let Some(prefix) = read_only_root_or_skip("read-only root") else {
        return;
    };
    let staged = Staged::new("cli");
    let out = Command::new(&prefix[0])
        .args(&prefix[1..])
        .args([
            staged.path("ridespec"),
            "analyze".into(),
            staged.path("bump.csv"),
            "--units".into(),
            "mm".into(),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let iri = json["iri"]["m_per_km"].as_f64().unwrap();
    assert_close("IRI", iri, WTP46_IRI_M_PER_KM, 0.0, 1e-4);
}
