//! `ridespec analyze FILE... | DIR`, the batch, held to its two references: each NDJSON line is
//! the single-file report of its input (the JSON `ridespec analyze FILE` prints) with a leading
//! `source`, and a bad input's error is the problem `POST /v1/analyses` answers for the same bytes.
//! The binary is run as a user runs it, for its exit codes.

use crate::helpers::*;
use ridespec::cli::AnalyzeArgs;
use ridespec::formats::upload::UploadReader;
use ridespec::request::{AnalysisInputs, UploadQuery};
use serde_json::{json, Value};
use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Stdio};

/// A directory of this test's files, removed when it ends.
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Self {
        let dir =
            std::env::temp_dir().join(format!("ridespec-batch-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Self(dir)
    }

    /// Write `bytes` at `name` (directories made as needed) and return its path as text.
    fn write(&self, name: &str, bytes: &[u8]) -> String {
        let path = self.0.join(name);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, bytes).unwrap();
        path.display().to_string()
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A synthetic class-C profile of `n` samples at 0.1 m, as station and elevation text.
fn profile_text(n: usize) -> Vec<u8> {
    let mut text = String::with_capacity(n * 20);
    for (i, z) in class_c(n).iter().enumerate() {
        text.push_str(&format!("{:.1} {z:.6}\n", i as f64 * 0.1));
    }
    text.into_bytes()
}

/// `ridespec analyze ARGS...`: (exit code, stdout, stderr).
fn cli(args: &[&str], stdin: Option<&[u8]>) -> (i32, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_ridespec"))
        .arg("analyze")
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Fed from a thread while the output is read (neither pipe can fill and stall the other); a
    // batch refused before it reads stdin closes it early.
    let mut input = child.stdin.take().unwrap();
    let bytes = stdin.unwrap_or_default().to_vec();
    let feeder = std::thread::spawn(move || match input.write_all(&bytes) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => panic!("stdin: {e}"),
        _ => {}
    });
    let out = child.wait_with_output().unwrap();
    feeder.join().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

fn lines(stdout: &str) -> Vec<Value> {
    stdout
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("not JSON ({e}): {l}")))
        .collect()
}

/// The single-file path's report of `path`, as JSON: what `ridespec analyze PATH` prints.
fn single_file_report(path: &str, speeds_kmh: Option<&str>) -> Value {
    let args = AnalyzeArgs {
        files: vec![path.into()],
        speeds_kmh: speeds_kmh.map(str::to_string),
        ..AnalyzeArgs::default()
    };
    let mut out = Vec::new();
    ridespec::cli::analyze(&args, &mut out).unwrap();
    serde_json::from_slice(&out).unwrap()
}

/// `value` as JSON text parsed back, as a line is: serde_json's parse may differ from the f64 it
/// printed in the last bit, and the same text always parses the same.
fn parsed<T: serde::Serialize>(value: &T) -> Value {
    serde_json::from_slice(&serde_json::to_vec(value).unwrap()).unwrap()
}

/// `value` with a leading `source` member.
fn with_source(source: &str, value: Value) -> Value {
    let mut line = serde_json::Map::new();
    line.insert("source".into(), json!(source));
    line.extend(value.as_object().unwrap().clone());
    Value::Object(line)
}

/// The first member's name of a line as written (serde_json's `Value` keeps no order).
fn first_member(text: &str) -> &str {
    text.strip_prefix("{\"")
        .and_then(|t| t.split('"').next())
        .unwrap_or("")
}

#[test]
fn each_line_is_the_single_file_report_plus_its_source_in_input_order() {
    let scratch = Scratch::new("order");
    // A tiny file first and a large one next, so that with 4 jobs the later ones finish first.
    let files = [
        scratch.write("tiny.txt", &profile_text(200)),
        scratch.write("large.txt", &profile_text(400_000)),
        scratch.write("medium.txt", &profile_text(20_000)),
        format!("{MANIFEST}/examples/profiles/sorel_profile_2_irregular.txt"),
        format!("{MANIFEST}/examples/profiles/synthetic_class_c.csv"),
        scratch.write("small.txt", &profile_text(1000)),
    ];
    let want: Vec<Value> = files
        .iter()
        .map(|f| with_source(f, single_file_report(f, Some("40,90"))))
        .collect();
    for jobs in ["1", "4"] {
        let mut args = vec!["--jobs", jobs, "--speeds-kmh", "40,90"];
        args.extend(files.iter().map(String::as_str));
        let (code, out, err) = cli(&args, None);
        assert_eq!(code, 0, "--jobs {jobs}: {err}");
        assert_eq!(err, "", "quiet when stderr is not a terminal");
        let got = lines(&out);
        let sources: Vec<_> = got.iter().map(|l| l["source"].clone()).collect();
        assert_eq!(
            sources,
            json!(files).as_array().unwrap().clone(),
            "--jobs {jobs}"
        );
        assert_eq!(got, want, "--jobs {jobs}");
        assert!(
            out.lines().all(|l| first_member(l) == "source"),
            "source leads"
        );
    }
}

#[test]
fn one_file_with_a_batch_flag_is_one_line_and_without_one_the_report_as_before() {
    let file = format!("{MANIFEST}/examples/profiles/sorel_profile_1.txt");
    let report = single_file_report(&file, None);
    let (code, out, err) = cli(&[&file], None);
    assert_eq!(code, 0, "{err}");
    assert_eq!(serde_json::from_str::<Value>(&out).unwrap(), report);
    assert!(report.get("source").is_none());
    // --jobs alone (a survey shard of one file) and --ndjson make it a line with its source.
    for flag in ["--ndjson", "--jobs=2"] {
        let (code, out, err) = cli(&[flag, &file], None);
        assert_eq!(code, 0, "{flag}: {err}");
        assert_eq!(lines(&out), [with_source(&file, report.clone())], "{flag}");
    }
    // NDJSON is never pretty-printed: refused before any input is read.
    let (code, out, err) = cli(&["--pretty", &file, &file], None);
    assert_eq!((code, out.as_str()), (2, ""), "{err}");
    assert!(err.contains("--pretty"), "{err}");
}

#[test]
fn stdin_is_still_read_for_dash() {
    let file = format!("{MANIFEST}/examples/profiles/sorel_profile_1.txt");
    let bytes = read("examples/profiles/sorel_profile_1.txt");
    let report = single_file_report(&file, None);
    let (code, out, err) = cli(&["-"], Some(&bytes));
    assert_eq!(code, 0, "{err}");
    assert_eq!(serde_json::from_str::<Value>(&out).unwrap(), report);
    // Among files, as a source named `-`.
    let (code, out, err) = cli(&[&file, "-"], Some(&bytes));
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        lines(&out),
        [with_source(&file, report.clone()), with_source("-", report)]
    );
    let (code, _, err) = cli(&["-", "-"], Some(&bytes));
    assert_eq!(code, 2, "{err}");
}

#[test]
fn a_directory_gives_its_regular_files_recursively_in_byte_order_hidden_ones_skipped() {
    let scratch = Scratch::new("dir");
    let survey = scratch.0.join("survey");
    let text = profile_text(300);
    for name in [
        "b.txt",
        "a.txt",
        "A.txt",
        "sub/c.txt",
        "sub.txt",
        "sub/deeper/d.txt",
        ".hidden.txt",
        ".git/e.txt",
        "sub/.f.txt",
    ] {
        scratch.write(&format!("survey/{name}"), &text);
    }
    std::fs::create_dir_all(survey.join("empty")).unwrap();
    std::os::unix::fs::symlink(survey.join("a.txt"), survey.join("link.txt")).unwrap();
    std::os::unix::fs::symlink(survey.join("sub"), survey.join("sublink")).unwrap();
    // Byte order of the whole path: `sub.txt` ('.' is 0x2e) before `sub/` ('/' is 0x2f), capitals
    // before small letters; a link to a file is its file, a link to a directory is not followed.
    let want: Vec<String> = [
        "A.txt",
        "a.txt",
        "b.txt",
        "link.txt",
        "sub.txt",
        "sub/c.txt",
        "sub/deeper/d.txt",
    ]
    .iter()
    .map(|n| survey.join(n).display().to_string())
    .collect();
    let dir = survey.display().to_string();
    let (code, out, err) = cli(&[&dir], None);
    assert_eq!(code, 0, "{err}");
    let got = lines(&out);
    let sources: Vec<&str> = got.iter().map(|l| l["source"].as_str().unwrap()).collect();
    assert_eq!(sources, want);
    let report = single_file_report(&want[0], None);
    for (line, source) in got.iter().zip(&want) {
        assert_eq!(*line, with_source(source, report.clone()));
    }
    // A directory among files expands in place.
    let first = format!("{MANIFEST}/examples/profiles/sorel_profile_1.txt");
    let (code, out, err) = cli(&[&first, &survey.join("sub").display().to_string()], None);
    assert_eq!(code, 0, "{err}");
    let sources: Vec<String> = lines(&out)
        .iter()
        .map(|l| l["source"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(sources, [first, want[5].clone(), want[6].clone()]);
}

#[tokio::test]
async fn a_bad_input_is_the_apis_problem_for_the_same_bytes_and_the_batch_goes_on_to_exit_2() {
    let app = spawn_app();
    let scratch = Scratch::new("bad");
    let good = format!("{MANIFEST}/examples/profiles/sorel_profile_1.txt");
    let spacing =
        json!({"profile": {"elevations": [0.0, 0.001, 0.003], "spacing_m": 0}}).to_string();
    // (file name, bytes, the content type the API reads them as)
    let bad: [(&str, &[u8], &str); 4] = [
        ("cell.txt", b"0 0\n0.25 abc\n", "text/plain"),
        ("short.csv", b"0,0\n", "text/csv"),
        ("spacing.json", spacing.as_bytes(), "application/json"),
        (
            "truncated.json",
            b"{\"profile\": {\"elevations\": [1, 2",
            "application/json",
        ),
    ];
    // good, bad, good, bad, ..., good, then a file that does not exist.
    let mut files = vec![good.clone()];
    let mut problems = Vec::new();
    for (name, bytes, content_type) in bad {
        files.push(scratch.write(name, bytes));
        files.push(good.clone());
        // The CLI's flags are the query string.
        let reply = app
            .post(
                "/v1/analyses?speeds_kmh=40,90",
                content_type,
                bytes.to_vec(),
            )
            .await;
        assert!(reply.status.is_client_error(), "{name}: {}", reply.status);
        problems.push(reply.problem(reply.status.as_u16()));
    }
    let missing = scratch.0.join("missing.txt").display().to_string();
    files.push(missing.clone());
    let mut args = vec!["--speeds-kmh", "40,90"];
    args.extend(files.iter().map(String::as_str));
    let (code, out, err) = cli(&args, None);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("5 of 10 inputs failed"), "{err}");
    let got = lines(&out);
    assert_eq!(got.len(), files.len(), "every input has its line");
    let report = with_source(&good, single_file_report(&good, Some("40,90")));
    for i in (0..files.len() - 1).step_by(2) {
        assert_eq!(got[i], report, "line {i}");
    }
    for (k, (problem, (name, ..))) in problems.iter().zip(bad).enumerate() {
        let line = &got[2 * k + 1];
        assert_eq!(line["source"], files[2 * k + 1], "{name}");
        assert_eq!(
            line["error"], *problem,
            "{name}: the API's problem, every member"
        );
        assert_eq!(
            line.as_object().unwrap().len(),
            2,
            "{name}: source and error only"
        );
    }
    assert_eq!(problems[0]["status"], 422);
    assert_eq!(problems[0]["field"], "line 2, column 2");
    assert_eq!(problems[3]["type"], "urn:ridespec:problem:malformed-json");
    // A file that cannot be read: as a body that cannot be read over HTTP, a bad request (400).
    let unreadable = &got[files.len() - 1];
    assert_eq!(unreadable["source"], missing.as_str());
    assert_eq!(
        unreadable["error"]["type"],
        "urn:ridespec:problem:bad-request"
    );
    assert_eq!(unreadable["error"]["status"], 400);
    let detail = unreadable["error"]["detail"].as_str().unwrap();
    assert!(detail.starts_with("could not be read: "), "{detail}");
}

#[tokio::test]
async fn a_profile_over_max_samples_is_the_apis_413_and_the_others_are_analysed() {
    let app = spawn_app_with(ridespec::http::Settings {
        max_samples: 1500,
        ..Default::default()
    });
    let scratch = Scratch::new("limit");
    let (small, large) = (profile_text(1000), profile_text(2000));
    let files = [
        scratch.write("small.txt", &small),
        scratch.write("large.txt", &large),
    ];
    let problem = app
        .post("/v1/analyses", "text/plain", large)
        .await
        .problem(413);
    let (code, out, err) = cli(&["--max-samples", "1500", &files[0], &files[1]], None);
    assert_eq!(code, 2, "{err}");
    let got = lines(&out);
    assert_eq!(got[0]["source"], files[0].as_str());
    assert!(got[0]["iri"]["m_per_km"].is_number(), "{}", got[0]);
    assert_eq!(got[1], json!({"source": files[1], "error": problem}));
}

#[test]
fn a_flag_refused_for_every_input_is_refused_once_before_any_is_read() {
    let good = format!("{MANIFEST}/examples/profiles/sorel_profile_1.txt");
    let (code, out, err) = cli(&["--units", "furlong", &good, &good], None);
    assert_eq!((code, out.as_str()), (2, ""), "{err}");
    assert!(err.starts_with("ridespec analyze: units: "), "{err}");
}

#[test]
fn summary_lines_are_the_summary_of_the_single_file_report() {
    let files = [
        format!("{MANIFEST}/examples/profiles/sorel_profile_1.txt"),
        format!("{MANIFEST}/examples/profiles/synthetic_class_c.csv"),
    ];
    let (code, out, err) = cli(&["--summary", &files[0], &files[1]], None);
    assert_eq!(code, 0, "{err}");
    let got = lines(&out);
    assert_eq!(got.len(), 2);
    for (line, file) in got.iter().zip(&files) {
        // The report of the request path, held first to the single-file CLI's output.
        let query = UploadQuery::default().options().unwrap();
        let mut reader =
            UploadReader::with_options(ridespec::http::DEFAULT_MAX_SAMPLES, query.upload_options())
                .unwrap();
        reader.feed(&std::fs::read(file).unwrap()).unwrap();
        let report =
            AnalysisInputs::from_upload(reader, None, &query, ridespec::http::DEFAULT_MAX_SAMPLES)
                .unwrap()
                .analyze()
                .unwrap();
        assert_eq!(parsed(&report), single_file_report(file, None));
        let summary = parsed(&ridespec::summary::summary(&report));
        assert_eq!(*line, with_source(file, summary));
        assert!(line.get("psd").is_none() && line.get("iri").is_some());
    }
}

#[test]
fn an_empty_directory_is_no_lines_and_exit_0() {
    let scratch = Scratch::new("empty");
    let (code, out, err) = cli(&[&scratch.0.display().to_string()], None);
    assert_eq!((code, out.as_str()), (0, ""), "{err}");
}
