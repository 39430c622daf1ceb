//! The Kubernetes manifests (deploy/base) held to the binary they run: the container port and the
//! probe paths to what `ridespec` serves (a real process, its routes fetched), every `RIDESPEC_*`
//! variable to the ones `ridespec serve --help` documents, the drain timings to the readiness
//! probe, and the survey Job's shard script to its promise (every file in exactly one shard).
//! The YAML is read with serde_norway (the maintained serde_yaml fork) into `serde_json::Value`.

mod survey_job;

use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::io::{Read, Write};
use std::net::TcpStream;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_ridespec");
const BASE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/deploy/base");

/// Every document of every resource the kustomization lists, by kind (one of each kind here).
pub fn manifests() -> BTreeMap<String, Value> {
    let kustomization: Value = read_yaml(&Path::new(BASE).join("kustomization.yaml"))
        .pop()
        .expect("a kustomization");
    let mut by_kind = BTreeMap::new();
    for name in kustomization["resources"].as_array().expect("resources") {
        for doc in read_yaml(&Path::new(BASE).join(name.as_str().unwrap())) {
            let kind = doc["kind"].as_str().expect("a kind").to_string();
            assert!(
                by_kind.insert(kind.clone(), doc).is_none(),
                "two {kind}s: this test reads one of each"
            );
        }
    }
    by_kind
}

fn read_yaml(path: &Path) -> Vec<Value> {
    use serde::Deserialize;
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    serde_norway::Deserializer::from_str(&text)
        .map(|doc| Value::deserialize(doc).unwrap_or_else(|e| panic!("{path:?}: {e}")))
        .filter(|v| !v.is_null())
        .collect()
}

/// The first container of a pod template.
pub fn container(workload: &Value) -> &Value {
    &workload["spec"]["template"]["spec"]["containers"][0]
}

/// A container's environment as the kubelet resolves it: literal values, and
/// `resourceFieldRef: limits.cpu` (divisor 1) as the limit in whole cores, rounded up.
pub fn environment(c: &Value) -> BTreeMap<String, String> {
    c["env"]
        .as_array()
        .expect("env")
        .iter()
        .map(|e| {
            let name = e["name"].as_str().unwrap().to_string();
            let value = match (&e["value"], &e["valueFrom"]["resourceFieldRef"]) {
                (Value::String(v), _) => v.clone(),
                (Value::Null, field) if field["resource"] == "limits.cpu" => {
                    assert_eq!(field["divisor"], "1", "{name}: cores, not millicores");
                    cpu_cores(&c["resources"]["limits"]["cpu"])
                        .ceil()
                        .to_string()
                }
                _ => panic!("{name}: neither a string value nor limits.cpu: {e}"),
            };
            (name, value)
        })
        .collect()
}

/// A Kubernetes CPU quantity (`"2"`, `"1500m"`) in cores.
pub fn cpu_cores(q: &Value) -> f64 {
    let q = q.as_str().expect("a CPU quantity as a string");
    match q.strip_suffix('m') {
        Some(milli) => milli.parse::<f64>().unwrap() / 1000.0,
        None => q.parse().unwrap(),
    }
}

/// The environment variables `ridespec serve --help` documents (`[env: NAME=...]`).
fn documented_variables() -> BTreeSet<String> {
    let out = Command::new(BIN)
        .args(["serve", "--help"])
        .output()
        .unwrap();
    assert!(out.status.success(), "serve --help: {}", out.status);
    let help = String::from_utf8(out.stdout).unwrap();
    let names: BTreeSet<String> = help
        .split("[env: ")
        .skip(1)
        .map(|rest| rest.split(['=', ']']).next().unwrap().to_string())
        .collect();
    assert!(names.contains("RIDESPEC_ADDR"), "{help}");
    names
}

#[test]
fn every_ridespec_variable_of_the_manifests_is_one_the_binary_reads() {
    let documented = documented_variables();
    let m = manifests();
    for kind in ["Deployment", "Job"] {
        for name in environment(container(&m[kind])).keys() {
            if name.starts_with("RIDESPEC_") {
                assert!(
                    documented.contains(name),
                    "{kind} sets {name}, which `ridespec serve --help` does not know: {documented:?}"
                );
            }
        }
    }
}

#[test]
fn the_ports_selectors_and_drain_timings_agree() {
    let m = manifests();
    let deployment = &m["Deployment"];
    let c = container(deployment);
    let env = environment(c);
    let port = &c["ports"][0];
    let addr: std::net::SocketAddr = env["RIDESPEC_ADDR"].parse().unwrap();
    assert_eq!(
        port["containerPort"],
        u64::from(addr.port()),
        "the server's port"
    );
    assert!(addr.ip().is_unspecified(), "reachable from outside the pod");
    for probe in ["livenessProbe", "readinessProbe"] {
        assert_eq!(c[probe]["httpGet"]["port"], port["name"], "{probe}");
    }
    assert_eq!(m["Service"]["spec"]["ports"][0]["targetPort"], port["name"]);
    let dockerfile =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/Dockerfile")).unwrap();
    assert!(dockerfile.contains(&format!("EXPOSE {}", addr.port())));
    assert!(dockerfile.contains(&format!("RIDESPEC_ADDR=0.0.0.0:{}", addr.port())));

    // One set of pod labels, selected by the Deployment, the Service and the budget.
    let labels = &deployment["spec"]["template"]["metadata"]["labels"];
    assert_eq!(&deployment["spec"]["selector"]["matchLabels"], labels);
    assert_eq!(&m["Service"]["spec"]["selector"], labels);
    assert_eq!(
        &m["PodDisruptionBudget"]["spec"]["selector"]["matchLabels"],
        labels
    );
    let target = &m["HorizontalPodAutoscaler"]["spec"]["scaleTargetRef"];
    assert_eq!(target["kind"], "Deployment");
    assert_eq!(target["name"], deployment["metadata"]["name"]);

    // Workers: the CPU limit's cores.
    let limit = cpu_cores(&c["resources"]["limits"]["cpu"]);
    assert_eq!(env["RIDESPEC_WORKERS"], limit.ceil().to_string());

    // Draining: /readyz 503 for as long as the readiness probe takes to see it, and the grace
    // period covers the delay and the in-flight requests' timeout.
    let seconds = |name: &str| env[name].parse::<f64>().unwrap();
    let readiness = &c["readinessProbe"];
    let noticed = readiness["periodSeconds"].as_f64().unwrap()
        * readiness["failureThreshold"].as_f64().unwrap();
    assert_eq!(seconds("RIDESPEC_DRAIN_DELAY_S"), noticed);
    let grace = deployment["spec"]["template"]["spec"]["terminationGracePeriodSeconds"]
        .as_f64()
        .unwrap();
    let drain = seconds("RIDESPEC_DRAIN_DELAY_S") + seconds("RIDESPEC_DRAIN_TIMEOUT_S");
    assert!(grace > drain, "grace {grace} s, drain {drain} s");
}

/// A GET over a fresh connection: the status code and the body.
fn get(addr: &str, path: &str) -> (u16, Value) {
    let mut s = TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
    write!(
        s,
        "GET {path} HTTP/1.1\r\nhost: deploy-test\r\nconnection: close\r\n\r\n"
    )
    .unwrap();
    let mut answer = String::new();
    s.read_to_string(&mut answer).unwrap();
    let (head, body) = answer.split_once("\r\n\r\n").expect("a full answer");
    let status = head[9..12].parse().unwrap();
    (status, serde_json::from_str(body).unwrap_or(Value::Null))
}
/// The drain delay of the test's server: long enough to see the drain on a busy machine.
const DRAIN_DELAY_S: f64 = 4.0;

#[test]
fn the_binary_with_the_deployments_environment_serves_the_probe_paths_and_drains() {
    let c = container(&manifests()["Deployment"]).clone();
    let mut env = environment(&c);
    // Any free loopback port rather than the pod's 0.0.0.0:8080; a short drain for the test.
    env.insert("RIDESPEC_ADDR".into(), "127.0.0.1:0".into());
    env.insert("RIDESPEC_DRAIN_DELAY_S".into(), DRAIN_DELAY_S.to_string());
    assert_eq!(
        env["RIDESPEC_LOG_FORMAT"], "json",
        "the address is read from it"
    );
    let mut server = Command::new(BIN)
        .args(
            c["args"]
                .as_array()
                .unwrap()
                .iter()
                .map(|a| a.as_str().unwrap()),
        )
        .env_clear()
        .envs(&env)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let addr = crate::helpers::bound_address(&mut server);
    let path = |probe: &str| c[probe]["httpGet"]["path"].as_str().unwrap().to_string();
    let (live, ready) = (path("livenessProbe"), path("readinessProbe"));

    let (status, body) = get(&addr, &live);
    assert_eq!(
        (status, &body["status"]),
        (200, &Value::from("ok")),
        "{live}"
    );
    let (status, body) = get(&addr, &ready);
    assert_eq!(
        (status, &body["status"]),
        (200, &Value::from("ready")),
        "{ready}"
    );

    let term = Command::new("kill")
        .args(["-TERM", &server.id().to_string()])
        .status()
        .unwrap();
    assert!(term.success());
    let began = Instant::now();
    // Draining: not ready, still alive and answering, until the delay is over. The signal is
    // handled asynchronously, so poll for the first 503 (bounded well inside the delay).
    let draining = loop {
        let (status, body) = get(&addr, &ready);
        if status == 503 {
            break body;
        }
        assert_eq!(status, 200, "{ready} before the drain");
        assert!(
            began.elapsed() < Duration::from_secs(2),
            "{ready} still 200 after SIGTERM"
        );
        std::thread::sleep(Duration::from_millis(20));
    };
    assert_eq!(draining["status"], "draining");
    let (status, _) = get(&addr, &live);
    assert_eq!(status, 200, "{live} while draining");
    assert!(
        began.elapsed() < Duration::from_secs_f64(DRAIN_DELAY_S),
        "the checks outlasted the drain delay"
    );
    let exit = server.wait().unwrap();
    assert!(exit.success(), "after SIGTERM: {exit}");
}
