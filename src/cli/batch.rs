//! The batch of `ridespec analyze`: many inputs, one NDJSON line each, in input order.
//!
//! * The inputs: every argument in order; a directory is its regular files (and links to them),
//!   recursively, hidden (dot) files and directories skipped, in byte order of their paths (what
//!   `find DIR -type f | LC_ALL=C sort` lists), the order the survey Job's shards take their files in.
//! * Each input is analysed by [`Analysis::report`], the one file's path, on `--jobs` threads,
//!   each report on its worker alone (no PSD thread beside it), so that `--jobs N` is N cores.
//! * A line is `{"source": <path>, ...the report}` (or `...the summary` with `--summary`), or
//!   `{"source": <path>, "error": <problem>}` with the problem document `POST /v1/analyses` answers
//!   for the same bytes ([`AppError::problem`], the one map from failure to problem). The batch goes
//!   on past a bad input and ends with [`CliError::Batch`] (exit 2).
//!
//! * With `--format geojson` the output is one RFC 7946 FeatureCollection for the whole batch,
//!   written by the `geojson` crate's `FeatureWriter` as each input's features arrive (in input
//!   order, never collected), every feature with its input's `source`; a failed input (one
//!   without coordinates among them) writes its error line to stderr instead, and the batch ends
//!   with [`CliError::Batch`] as above.
//!
//! The pool is `std::thread::scope` and two channels rather than rayon: the lines must leave in
//! input order as they complete, with at most 2 x jobs inputs handed out past the last line written
//! (jobs being analysed, the others' lines waiting in the reorder buffer: memory bounded by jobs x
//! the largest input, never by the batch), and that window is the whole scheduler; rayon's
//! parallel iterators would need it all the same, plus a dependency.

use super::analyze::{open, Analysis, AnalyzeArgs, CliError};
use crate::http::error::{AppError, Problem};
use crate::summary::summary;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde::Serialize;
use std::collections::BTreeMap;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{channel, Receiver, Sender};
use std::sync::Mutex;

/// One input of a batch.
#[derive(Debug)]
enum Input {
    /// A file as given or found (`-` is standard input).
    File(PathBuf),
    /// A directory of the walk that could not be listed: an error line in its place.
    Unlisted(PathBuf, std::io::Error),
}

impl Input {
    fn path(&self) -> &Path {
        match self {
            Input::File(p) | Input::Unlisted(p, _) => p,
        }
    }
}

/// A report's (or summary's) line: `source` first, then its members.
#[derive(Serialize)]
struct Line<'a, T: Serialize> {
    source: &'a str,
    #[serde(flatten)]
    body: T,
}

/// A failed input's line.
#[derive(Serialize)]
struct ErrorLine<'a> {
    source: &'a str,
    error: &'a Problem,
}

/// Run the batch: see the module's documentation.
pub(super) fn run(args: &AnalyzeArgs, out: &mut impl Write) -> Result<(), CliError> {
    if args.pretty {
        return Err(CliError::Usage(
            "--pretty is for one report; NDJSON is one line per input".into(),
        ));
    }
    if args.files.iter().filter(|f| f.as_os_str() == "-").count() > 1 {
        return Err(CliError::Usage(
            "`-` (standard input) may be given once".into(),
        ));
    }
    // Every input's flags are the same: a bad flag is refused once, before any input is read.
    let analysis = Analysis::new(args, false)?;
    if analysis.geo_step_m.is_some() && (args.summary || args.ndjson) {
        return Err(CliError::Usage(
            "--format geojson writes one FeatureCollection; --summary and --ndjson are for NDJSON"
                .into(),
        ));
    }
    let inputs = inputs(&args.files);
    let jobs = match args.jobs {
        Some(j) => j as usize,
        None => std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get),
    }
    .clamp(1, inputs.len().max(1));
    let progress = if std::io::stderr().is_terminal() {
        let bar =
            ProgressBar::with_draw_target(Some(inputs.len() as u64), ProgressDrawTarget::stderr());
        bar.set_style(
            ProgressStyle::with_template(
                "{bar:40} {pos}/{len} inputs, {msg} [{elapsed_precise}, eta {eta}]",
            )
            .expect("a valid template"),
        );
        bar.set_message("0 failed");
        bar
    } else {
        ProgressBar::hidden()
    };

    let (work_tx, work_rx) = channel::<usize>();
    let (done_tx, done_rx) = channel::<(usize, Piece, bool)>();
    let geo = analysis.geo_step_m;
    let work_rx = Mutex::new(work_rx);
    let written = std::thread::scope(|scope| {
        for _ in 0..jobs {
            let (work_rx, done_tx, analysis, inputs) =
                (&work_rx, done_tx.clone(), &analysis, &inputs);
            scope.spawn(move || loop {
                // The lock is held while waiting, so one idle worker waits on the channel and the
                // others on the lock: the same thing.
                let next = work_rx.lock().map(|rx| rx.recv());
                let Ok(Ok(i)) = next else { break };
                let (piece, ok) = match geo {
                    Some(step_m) => features(analysis, &inputs[i], step_m),
                    None => {
                        let (line, ok) = line(analysis, &inputs[i], args.summary);
                        (Piece::Line(line), ok)
                    }
                };
                if done_tx.send((i, piece, ok)).is_err() {
                    break;
                }
            });
        }
        drop(done_tx);
        // Owns `work_tx`: on any return (the end, or an output error) the workers' channel
        // closes, so they finish their input and stop, and the scope ends.
        match geo {
            None => write_in_order(
                work_tx,
                &done_rx,
                inputs.len(),
                2 * jobs,
                &progress,
                |p, _| match p {
                    Piece::Line(line) => out.write_all(&line),
                    Piece::Features(_) => unreachable!("NDJSON workers send lines"),
                },
            ),
            Some(_) => {
                let mut collection = crate::geo::Collection::new(&mut *out);
                let failed = write_in_order(
                    work_tx,
                    &done_rx,
                    inputs.len(),
                    2 * jobs,
                    &progress,
                    |p, _| {
                        match p {
                            Piece::Features(f) => collection.write(&f),
                            // A failed input: its error line on stderr, the collection goes on.
                            Piece::Line(line) => std::io::stderr().write_all(&line),
                        }
                    },
                )?;
                collection.finish()?;
                out.write_all(b"\n")?;
                Ok(failed)
            }
        }
    });
    progress.finish_and_clear();
    let failed = written?;
    out.flush()?;
    if failed > 0 {
        return Err(CliError::Batch {
            failed,
            total: inputs.len(),
        });
    }
    if inputs.is_empty() {
        eprintln!("ridespec analyze: no input files");
    }
    Ok(())
}

/// Hand out input indices and write the lines in input order as they complete: an input is handed
/// out only within `window` of the next line to write, so at most `window` inputs are being
/// analysed or waiting in the reorder buffer. A window of twice the workers lets a worker that
/// finished ahead of a slow input take the next ones rather than wait for it. Returns the count of
/// failed inputs.
fn write_in_order(
    work: Sender<usize>,
    done: &Receiver<(usize, Piece, bool)>,
    n: usize,
    window: usize,
    progress: &ProgressBar,
    mut write: impl FnMut(Piece, bool) -> std::io::Result<()>,
) -> Result<usize, CliError> {
    let (mut sent, mut next, mut failed) = (0, 0, 0);
    let mut waiting = BTreeMap::new();
    while next < n {
        while sent < n && sent < next + window {
            work.send(sent).expect("the workers wait for work");
            sent += 1;
        }
        let (i, line, ok) = done.recv().expect("every input handed out is answered");
        waiting.insert(i, (line, ok));
        while let Some((piece, ok)) = waiting.remove(&next) {
            write(piece, ok)?;
            if !ok {
                failed += 1;
                progress.set_message(format!("{failed} failed"));
            }
            progress.inc(1);
            next += 1;
        }
    }
    Ok(failed)
}

/// What a worker hands the writer: an NDJSON line (a report's, or an error's), or an input's
/// GeoJSON features.
enum Piece {
    Line(Vec<u8>),
    Features(Vec<geojson::Feature>),
}

/// One input's GeoJSON features, or its error line (for stderr) and `false`.
fn features(analysis: &Analysis, input: &Input, step_m: f64) -> (Piece, bool) {
    let source = input.path().to_string_lossy();
    let got = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| match input {
        Input::Unlisted(_, e) => Err(AppError::BadRequest(format!("could not be listed: {e}"))),
        Input::File(path) => open(path)
            .and_then(|(mut i, len)| analysis.features(&mut i, len, step_m, &source))
            .map_err(|e| match e {
                CliError::Request(e) => AppError::from(e),
                e => AppError::BadRequest(format!("could not be read: {e}")),
            }),
    }))
    .unwrap_or_else(|_| Err(AppError::Internal("the analysis panicked".into())));
    match got {
        Ok(f) => (Piece::Features(f), true),
        Err(e) => {
            let mut line = serde_json::to_vec(&ErrorLine {
                source: &source,
                error: &e.problem(),
            })
            .expect("a problem serialises");
            line.push(b'\n');
            (Piece::Line(line), false)
        }
    }
}

/// One input's NDJSON line (with its newline), and whether it is a report rather than an error.
fn line(analysis: &Analysis, input: &Input, summarise: bool) -> (Vec<u8>, bool) {
    let source = input.path().to_string_lossy();
    let report = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let report = match input {
            Input::Unlisted(_, e) => {
                return Err(AppError::BadRequest(format!("could not be listed: {e}")))
            }
            Input::File(path) => open(path).and_then(|(mut i, len)| analysis.report(&mut i, len)),
        };
        let report = report.map_err(|e| match e {
            CliError::Request(e) => AppError::from(e),
            e => AppError::BadRequest(format!("could not be read: {e}")),
        })?;
        let source = &source;
        if summarise {
            serde_json::to_vec(&Line {
                source,
                body: summary(&report),
            })
        } else {
            serde_json::to_vec(&Line {
                source,
                body: &report,
            })
        }
        .map_err(|e| AppError::Internal(e.to_string()))
    }))
    // As over HTTP, where a panicked analysis task is a 500 (the panic itself is on stderr).
    .unwrap_or_else(|_| Err(AppError::Internal("the analysis panicked".into())));
    let (mut line, ok) = match report {
        Ok(line) => (line, true),
        Err(e) => {
            let line = serde_json::to_vec(&ErrorLine {
                source: &source,
                error: &e.problem(),
            })
            .expect("a problem serialises");
            (line, false)
        }
    };
    line.push(b'\n');
    (line, ok)
}

/// The arguments as inputs, in order: a directory expands in place to its files.
fn inputs(args: &[PathBuf]) -> Vec<Input> {
    let mut inputs = Vec::new();
    for path in args {
        if path.as_os_str() != "-" && path.is_dir() {
            let mut found = Vec::new();
            walk(path, &mut found);
            found.sort_by(|a, b| path_bytes(a).cmp(path_bytes(b)));
            inputs.extend(found);
        } else {
            inputs.push(Input::File(path.clone()));
        }
    }
    inputs
}

fn path_bytes(input: &Input) -> &[u8] {
    input.path().as_os_str().as_encoded_bytes()
}

/// The regular files under `dir` (and links to regular files; links to directories are not
/// followed, so a walk always ends), less the hidden ones and those under hidden directories.
fn walk(dir: &Path, found: &mut Vec<Input>) {
    let entries = match std::fs::read_dir(dir) {
        Ok(entries) => entries,
        Err(e) => return found.push(Input::Unlisted(dir.to_path_buf(), e)),
    };
    for entry in entries {
        let entry = match entry {
            Ok(entry) => entry,
            Err(e) => return found.push(Input::Unlisted(dir.to_path_buf(), e)),
        };
        if entry.file_name().as_encoded_bytes().starts_with(b".") {
            continue;
        }
        let path = entry.path();
        match entry.file_type() {
            Ok(t) if t.is_dir() => walk(&path, found),
            Ok(t) if t.is_file() => found.push(Input::File(path)),
            Ok(t) if t.is_symlink() && path.is_file() => found.push(Input::File(path)),
            Ok(_) => {}
            Err(e) => found.push(Input::Unlisted(path, e)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    /// Workers that hold every input they are handed until no more come, then answer them last
    /// first: the writer must hand out at most `window` beyond the next line to write, and still
    /// write in input order.
    #[test]
    fn at_most_window_inputs_are_out_at_once_and_lines_leave_in_order() {
        for (n, window) in [(10, 1), (10, 3), (7, 4), (3, 8)] {
            let (work_tx, work_rx) = channel::<usize>();
            let (done_tx, done_rx) = channel();
            let worker = std::thread::spawn(move || {
                let mut most = 0;
                while let Ok(first) = work_rx.recv() {
                    let mut held = vec![first];
                    while let Ok(i) = work_rx.recv_timeout(Duration::from_millis(20)) {
                        held.push(i);
                    }
                    most = most.max(held.len());
                    for i in held.into_iter().rev() {
                        done_tx
                            .send((i, Piece::Line(format!("{i}\n").into_bytes()), i % 2 == 0))
                            .unwrap();
                    }
                }
                most
            });
            let mut out = Vec::new();
            let failed = write_in_order(
                work_tx,
                &done_rx,
                n,
                window,
                &ProgressBar::hidden(),
                |p, _| match p {
                    Piece::Line(l) => out.write_all(&l),
                    Piece::Features(_) => unreachable!(),
                },
            )
            .unwrap();
            let most = worker.join().unwrap();
            assert_eq!(most, window.min(n), "n {n}, window {window}");
            let want: String = (0..n).map(|i| format!("{i}\n")).collect();
            assert_eq!(String::from_utf8(out).unwrap(), want);
            assert_eq!(failed, n / 2, "the odd ones");
        }
    }
}
