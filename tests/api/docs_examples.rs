//! Every example of README.md and docs/*.md, run: each line of a ```sh block is read as the shell
//! reads it (quotes, `\` continuations, `|` pipes, `# comments`). A `curl` is sent to the service
//! in process, its body made as the pipe before it makes it (`cat FILE`, `gzip -c FILE`, and the
//! README's Python one-liner, whose profile Rust makes here as golden.rs does); it must answer 200,
//! or the status its comment starts with (`# 422, field ...`). Any other command runs under bash,
//! `cargo run --release --` being the test build's binary, in a scratch directory that sees
//! `examples/`; it must exit 0 (and print no `exit N` but `exit 0`). The few commands that cannot
//! run inside a test (the server itself, the test suite, benchmarks, a container engine) are listed
//! in [`NOT_RUN`] and must each be one of those.
//!
//! The golden files (golden.rs) are the bytes of some of these examples: each golden request must
//! still be an example of the docs, and every `curl` of README.md must have a golden file.

use crate::golden::examples;
use crate::helpers::*;
use axum::body::Body;
use axum::http::Request;
use std::io::Write;

/// Commands that are not run here, by their first words: what they start (a long-running server,
/// the whole test suite, minutes of benchmarks, a container engine) has no place inside a test.
/// Each is exercised elsewhere: the server by every test of this binary, the benchmarks by their
/// own scripts, the Dockerfile by hadolint in .ci/run.
const NOT_RUN: &[&str] = &["cargo test", "cargo bench", "bench/", "docker "];

/// Whether `line` is one of [`NOT_RUN`], or starts the server (`cargo run --release` alone).
fn not_run(line: &str) -> bool {
    let (tokens, _) = tokenize(line);
    let code: Vec<String> = tokens
        .iter()
        .map(|t| match t {
            Token::Word(w) => w.clone(),
            _ => "|".into(),
        })
        .collect();
    let code = code.join(" ");
    code == "cargo run --release" || NOT_RUN.iter().any(|p| code.starts_with(p))
}

/// The pages whose examples are run.
fn pages() -> Vec<(String, String)> {
    let mut names = vec!["README.md".to_string()];
    let mut docs: Vec<String> = std::fs::read_dir(format!("{MANIFEST}/docs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.ends_with(".md"))
        .map(|n| format!("docs/{n}"))
        .collect();
    docs.sort();
    names.extend(docs);
    names
        .into_iter()
        .map(|n| {
            let text = std::fs::read_to_string(format!("{MANIFEST}/{n}")).unwrap();
            (n, text)
        })
        .collect()
}

/// One shell word or operator of a command line.
#[derive(Debug, Clone, PartialEq)]
enum Token {
    Word(String),
    Pipe,
    Redirect,
    Separator,
}

/// A command line as the shell splits it, and its trailing comment (without `#`).
fn tokenize(line: &str) -> (Vec<Token>, String) {
    let mut tokens = Vec::new();
    let mut word: Option<String> = None;
    let mut chars = line.chars().peekable();
    let push = |tokens: &mut Vec<Token>, word: &mut Option<String>| {
        if let Some(w) = word.take() {
            tokens.push(Token::Word(w));
        }
    };
    while let Some(c) = chars.next() {
        match c {
            '\'' => {
                let w = word.get_or_insert_with(String::new);
                for c in chars.by_ref() {
                    if c == '\'' {
                        break;
                    }
                    w.push(c);
                }
            }
            '"' => {
                let w = word.get_or_insert_with(String::new);
                while let Some(c) = chars.next() {
                    match c {
                        '"' => break,
                        '\\' if matches!(chars.peek(), Some('"' | '\\' | '$')) => {
                            w.push(chars.next().unwrap());
                        }
                        c => w.push(c),
                    }
                }
            }
            '#' if word.is_none() => {
                push(&mut tokens, &mut word);
                return (tokens, chars.collect::<String>().trim().to_string());
            }
            '|' => {
                push(&mut tokens, &mut word);
                tokens.push(Token::Pipe);
            }
            '>' => {
                push(&mut tokens, &mut word);
                tokens.push(Token::Redirect);
            }
            ';' | '&' => {
                push(&mut tokens, &mut word);
                tokens.push(Token::Separator);
            }
            c if c.is_whitespace() => push(&mut tokens, &mut word),
            c => word.get_or_insert_with(String::new).push(c),
        }
    }
    push(&mut tokens, &mut word);
    (tokens, String::new())
}

/// The command lines of every ```sh block of `text`: continuations (`\` at the end, or a `|`
/// awaiting its next command) joined, blank and comment-only lines dropped.
fn command_lines(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut in_sh = false;
    let mut pending = String::new();
    for line in text.lines() {
        if line.starts_with("```") {
            in_sh = !in_sh && line.trim() == "```sh";
            continue;
        }
        if !in_sh {
            continue;
        }
        let trimmed = line.trim_end();
        if let Some(head) = trimmed.strip_suffix('\\') {
            pending.push_str(head);
            pending.push(' ');
            continue;
        }
        pending.push_str(trimmed);
        // A quoted word may span lines (a JSON body in '...').
        if open_quote(&pending) {
            pending.push('\n');
            continue;
        }
        // A pipe at the end of the code (before any comment) continues on the next line.
        let (tokens, _) = tokenize(&pending);
        if tokens.last() == Some(&Token::Pipe) {
            pending.push(' ');
            continue;
        }
        let whole = std::mem::take(&mut pending);
        if !whole.trim().is_empty() && !whole.trim_start().starts_with('#') {
            out.push(whole.trim().to_string());
        }
    }
    out
}

/// Whether `text` ends inside a quoted word.
fn open_quote(text: &str) -> bool {
    let mut quote = None;
    let mut chars = text.chars();
    while let Some(c) = chars.next() {
        match (quote, c) {
            (None, '\'' | '"') => quote = Some(c),
            (None, '#') => return false,
            (Some('"'), '\\') => {
                chars.next();
            }
            (Some(q), c) if c == q => quote = None,
            _ => {}
        }
    }
    quote.is_some()
}

/// A request a `curl` example makes: method, path with query, headers, body.
#[derive(Debug)]
struct Curl {
    method: String,
    path: String,
    headers: Vec<(String, String)>,
    body: Vec<u8>,
}

impl Curl {
    fn content_type(&self) -> Option<&str> {
        self.headers
            .iter()
            .find(|(k, _)| k.eq_ignore_ascii_case("content-type"))
            .map(|(_, v)| v.as_str())
    }
}

/// The README's JSON example's producer, `python3 -c '... math.sin ...'`: the same profile made
/// in Rust (golden.rs's argument: the same input every run).
fn python_profile() -> Vec<u8> {
    let elevations: Vec<f64> = (0..4000)
        .map(|i| 0.004 * (0.07 * i as f64).sin() + 0.001 * (1.3 * i as f64).sin())
        .collect();
    serde_json::to_vec(&serde_json::json!({"profile": {"elevations": elevations, "spacing_m": 0.25}, "speeds_kmh": [60]}))
        .unwrap()
}

/// What the command before a `|` writes to curl's standard input.
fn producer(words: &[String], line: &str) -> Vec<u8> {
    match words
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>()
        .as_slice()
    {
        ["cat", file] => read(file),
        ["gzip", "-c", file] => {
            let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
            gz.write_all(&read(file)).unwrap();
            gz.finish().unwrap()
        }
        ["python3", "-c", code] if code.contains("math.sin(0.07*i)+0.001*math.sin(1.3*i)") => {
            python_profile()
        }
        _ => panic!("{line}: no rule here for the producer {words:?}: add one"),
    }
}

/// The request of a `curl` command (its words after `curl`), with `stdin` for `@-`.
fn curl(args: &[String], stdin: Option<Vec<u8>>, line: &str) -> Curl {
    let mut method = None;
    let mut url = None;
    let mut headers = Vec::new();
    let mut body = None;
    let mut parts: Vec<(String, Option<String>, Vec<u8>)> = Vec::new();
    let data = |v: &str| -> Vec<u8> {
        match v {
            "@-" => stdin
                .clone()
                .unwrap_or_else(|| panic!("{line}: @- without a pipe")),
            v if v.starts_with('@') => read(&v[1..]),
            v => v.as_bytes().to_vec(),
        }
    };
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "-s" | "-sS" | "--silent" => {}
            "-X" => method = it.next().cloned(),
            "-H" => {
                let h = it.next().unwrap();
                let (k, v) = h.split_once(':').unwrap();
                headers.push((k.trim().to_string(), v.trim().to_string()));
            }
            "--data-binary" | "-d" | "--data" => body = Some(data(it.next().unwrap())),
            "-F" => {
                let f = it.next().unwrap();
                let (name, value) = f.split_once('=').unwrap();
                match value.strip_prefix('@') {
                    Some(file) => parts.push((
                        name.into(),
                        Some(file.rsplit('/').next().unwrap().into()),
                        read(file),
                    )),
                    None => parts.push((name.into(), None, value.as_bytes().to_vec())),
                }
            }
            u if u.starts_with("http://127.0.0.1:8080") => {
                url = Some(u["http://127.0.0.1:8080".len()..].to_string());
            }
            other => panic!("{line}: no rule here for the curl option {other}: add one"),
        }
    }
    if !parts.is_empty() {
        let parts: Vec<(&str, Option<&str>, &[u8])> = parts
            .iter()
            .map(|(n, f, c)| (n.as_str(), f.as_deref(), c.as_slice()))
            .collect();
        let (content_type, bytes) = multipart(&parts);
        headers.push(("content-type".into(), content_type));
        body = Some(bytes);
    }
    let method = method.unwrap_or_else(|| if body.is_some() { "POST" } else { "GET" }.into());
    Curl {
        method,
        path: url.unwrap_or_else(|| panic!("{line}: no URL")),
        headers,
        body: body.unwrap_or_default(),
    }
}

/// The status a `curl` example's comment says it answers (`# 422, field ...`), else 200.
fn expected_status(comment: &str) -> u16 {
    comment
        .get(..3)
        .and_then(|s| s.parse().ok())
        .filter(|s| (100..600).contains(s))
        .unwrap_or(200)
}

enum Example {
    Curl(Curl, u16),
    Shell(String),
    NotRun,
}

fn example(line: &str) -> Example {
    if not_run(line) {
        return Example::NotRun;
    }
    let (tokens, comment) = tokenize(line);
    let Some(at) = tokens.iter().position(|t| *t == Token::Word("curl".into())) else {
        return Example::Shell(line.to_string());
    };
    let words = |ts: &[Token]| -> Vec<String> {
        ts.iter()
            .map_while(|t| match t {
                Token::Word(w) => Some(w.clone()),
                _ => None,
            })
            .collect()
    };
    let stdin = (at > 0).then(|| {
        assert_eq!(tokens[at - 1], Token::Pipe, "{line}");
        producer(&words(&tokens[..at - 1]), line)
    });
    let args = words(&tokens[at + 1..]);
    Example::Curl(curl(&args, stdin, line), expected_status(&comment))
}

/// Every example of every page: (page, command line).
fn all_examples() -> Vec<(String, String)> {
    pages()
        .into_iter()
        .flat_map(|(page, text)| {
            command_lines(&text)
                .into_iter()
                .map(move |l| (page.clone(), l))
        })
        .collect()
}

#[tokio::test]
async fn every_curl_example_of_the_docs_answers_as_it_says() {
    let app = spawn_app();
    let mut sent = 0;
    for (page, line) in all_examples() {
        let Example::Curl(c, status) = example(&line) else {
            continue;
        };
        let mut req = Request::builder().method(c.method.as_str()).uri(&c.path);
        for (k, v) in &c.headers {
            req = req.header(k, v);
        }
        let reply = app.send(req.body(Body::from(c.body)).unwrap()).await;
        assert_eq!(
            reply.status.as_u16(),
            status,
            "{page}: {line}\n{}",
            String::from_utf8_lossy(&reply.body[..reply.body.len().min(400)])
        );
        sent += 1;
    }
    assert!(
        sent >= 15,
        "only {sent} curl examples found: the reader is broken"
    );
}

#[test]
fn every_command_example_of_the_docs_runs() {
    let scratch =
        std::env::temp_dir().join(format!("ridespec-docs-examples-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).unwrap();
    let examples_link = scratch.join("examples");
    if !examples_link.exists() {
        std::os::unix::fs::symlink(format!("{MANIFEST}/examples"), &examples_link).unwrap();
    }
    let bin = env!("CARGO_BIN_EXE_ridespec");
    let mut ran = 0;
    for (page, line) in all_examples() {
        let Example::Shell(command) = example(&line) else {
            continue;
        };
        let script = format!(
            "cargo() {{ [ \"$1 $2 $3\" = 'run --release --' ] || {{ echo \"cargo $*: not run here\" >&2; return 99; }}; shift 3; '{bin}' \"$@\"; }}\n{command}\n"
        );
        let out = std::process::Command::new("bash")
            .args(["-o", "pipefail", "-c", &script])
            .current_dir(&scratch)
            .stdin(std::process::Stdio::null())
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success(),
            "{page}: {line}\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
        for l in stdout.lines().filter(|l| l.starts_with("exit ")) {
            assert_eq!(l, "exit 0", "{page}: {line}");
        }
        ran += 1;
    }
    std::fs::remove_dir_all(&scratch).ok();
    assert!(
        ran >= 6,
        "only {ran} command examples found: the reader is broken"
    );
}

/// The golden files are of the docs' examples, and the README's requests all have one.
#[test]
fn the_golden_files_are_the_docs_examples() {
    let same = |c: &Curl, path: &str, content_type: &str, body: &[u8]| {
        c.path == path
            && c.content_type().unwrap_or("application/json") == content_type
            && (c.body == body
                || (content_type == "application/json"
                    && !body.is_empty()
                    && serde_json::from_slice::<serde_json::Value>(&c.body).ok()
                        == serde_json::from_slice::<serde_json::Value>(body).ok()))
    };
    let curls: Vec<(String, String, Curl)> = all_examples()
        .into_iter()
        .filter_map(|(page, line)| match example(&line) {
            Example::Curl(c, _) => Some((page, line, c)),
            _ => None,
        })
        .collect();
    let golden = examples();
    for (name, path, content_type, body) in &golden {
        assert!(
            curls
                .iter()
                .any(|(_, _, c)| same(c, path, content_type, body)),
            "golden file {name} is of no example in README.md or docs/"
        );
    }
    for (page, line, c) in curls.iter().filter(|(p, _, _)| p == "README.md") {
        assert!(
            golden.iter().any(|(_, p, t, b)| same(c, p, t, b)),
            "{page}: {line}\nhas no golden file: add it to golden.rs's examples"
        );
    }
}

#[test]
fn the_shell_reader_reads_quotes_pipes_and_comments() {
    let (t, comment) = tokenize(
        r#"gzip -c a.txt | curl -d '{"a": 1}' -H "x: \"y\"" > o.svg; echo "exit $?"  # 422, field"#,
    );
    let w = |s: &str| Token::Word(s.into());
    assert_eq!(
        t,
        vec![
            w("gzip"),
            w("-c"),
            w("a.txt"),
            Token::Pipe,
            w("curl"),
            w("-d"),
            w(r#"{"a": 1}"#),
            w("-H"),
            w(r#"x: "y""#),
            Token::Redirect,
            w("o.svg"),
            Token::Separator,
            w("echo"),
            w("exit $?"),
        ]
    );
    assert_eq!(comment, "422, field");
    assert_eq!(expected_status(&comment), 422);
    assert_eq!(expected_status("the same sweep"), 200);
    let lines = command_lines(
        "```sh\n# c\ncurl a \\\n  b\nx |\n  y\ncurl -d '{\n  \"a\": 1}'\n```\n```json\n{}\n```\n",
    );
    assert_eq!(
        lines,
        vec!["curl a    b", "x |   y", "curl -d '{\n  \"a\": 1}'"]
    );
}
