//! The survey Job's shard script, run as the kubelet would for each index, against a stand-in of
//! the batch command (which shows the arguments it was given: `--jobs` is the CPU limit) and
//! against the real binary: every survey file lands in exactly one shard's NDJSON, the shards
//! take the files `ridespec analyze DIR` takes from a flat survey, and a bad input fails its index
//! with the exit code the pod failure policy stops on, its error line kept with the others.

use super::{container, cpu_cores, environment, manifests, BIN};
use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::Command;

/// Run the survey Job's container script as the kubelet would for one index, with `ridespec`
/// resolved from `bin_dir` first. Returns the exit code.
fn run_shard(job: &Value, index: usize, survey: &Path, results: &Path, bin_dir: &Path) -> i32 {
    let c = container(job);
    assert_eq!(c["command"], serde_json::json!(["/bin/sh", "-c"]));
    let mut env = environment(c);
    env.insert("SURVEY_DIR".into(), survey.to_str().unwrap().into());
    env.insert("RESULTS_DIR".into(), results.to_str().unwrap().into());
    env.insert("JOB_COMPLETION_INDEX".into(), index.to_string());
    let path = format!("{}:/usr/bin:/bin", bin_dir.display());
    let out = Command::new("/bin/sh")
        .arg("-c")
        .arg(c["args"][0].as_str().unwrap())
        .env_clear()
        .envs(&env)
        .env("PATH", path)
        .output()
        .unwrap();
    out.status.code().expect("the script exits")
}

/// A stand-in for `ridespec analyze --jobs N FILE...` (the batch interface the Job is written
/// against): one JSON line per input with its `source` and the jobs asked for; exit 2 when an
/// input is named `bad.csv`, after writing every line, as the batch does for a bad input.
const BATCH_STAND_IN: &str = r#"#!/bin/sh
[ "$1" = analyze ] && [ "$2" = --jobs ] || { echo "usage: analyze --jobs N FILE..." >&2; exit 64; }
jobs=$3; shift 3; status=0
for f in "$@"; do
  printf '{"source":"%s","jobs":%s}\n' "$f" "$jobs"
  case $f in */bad.csv) status=2 ;; esac
done
exit $status
"#;

struct Scratch(PathBuf);

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A scratch directory `ridespec-<name>-<pid>` under the temporary directory (removed when the
/// `Scratch` is dropped) holding `survey` (with a `subdir`), `results` and `bin`, each made;
/// returned with their paths.
fn scratch_dirs(name: &str) -> (Scratch, PathBuf, PathBuf, PathBuf) {
    let scratch =
        Scratch(std::env::temp_dir().join(format!("ridespec-{name}-{}", std::process::id())));
    let (survey, results, bin) = (
        scratch.0.join("survey"),
        scratch.0.join("results"),
        scratch.0.join("bin"),
    );
    for d in [&survey, &results, &bin, &survey.join("subdir")] {
        std::fs::create_dir_all(d).unwrap();
    }
    (scratch, survey, results, bin)
}

#[test]
fn the_survey_job_puts_every_file_in_exactly_one_shard() {
    use std::os::unix::fs::PermissionsExt;
    let job = &manifests()["Job"];
    assert_eq!(job["spec"]["completionMode"], "Indexed");
    let c = container(job);
    let env = environment(c);
    let shards = job["spec"]["completions"].as_u64().unwrap() as usize;
    assert_eq!(
        env["SHARDS"],
        shards.to_string(),
        "SHARDS is spec.completions"
    );
    let cores = cpu_cores(&c["resources"]["limits"]["cpu"]).ceil();

    let (_scratch, survey, results, bin) = scratch_dirs("job");
    std::fs::write(bin.join("ridespec"), BATCH_STAND_IN).unwrap();
    std::fs::set_permissions(bin.join("ridespec"), std::fs::Permissions::from_mode(0o755)).unwrap();
    // More files than shards, not a multiple of them, with spaces in names; a hidden file and a
    // directory that are not inputs.
    let files: BTreeSet<String> = (0..3 * shards + 5)
        .map(|i| {
            survey
                .join(format!("road {i:03}.csv"))
                .display()
                .to_string()
        })
        .collect();
    for f in &files {
        std::fs::write(f, "0,0\n").unwrap();
    }
    std::fs::write(survey.join(".inventory"), "").unwrap();

    let mut seen = BTreeMap::new();
    for index in 0..shards {
        assert_eq!(
            run_shard(job, index, &survey, &results, &bin),
            0,
            "shard {index}"
        );
        let lines = shard_lines(&results, index);
        let sizes = (files.len() / shards, files.len().div_ceil(shards));
        assert!(
            (sizes.0..=sizes.1).contains(&lines.len()),
            "shard {index}: {} files",
            lines.len()
        );
        for line in lines {
            assert_eq!(line["jobs"], cores as u64, "--jobs is the CPU limit");
            let source = line["source"].as_str().unwrap().to_string();
            assert!(
                seen.insert(source.clone(), index).is_none(),
                "{source} twice"
            );
        }
    }
    assert_eq!(seen.keys().cloned().collect::<BTreeSet<_>>(), files);
    let left: Vec<_> = std::fs::read_dir(&results)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left.len(), shards, "no .partial left: {left:?}");

    // A bad input: the index fails with the batch's exit code, its output kept whole.
    std::fs::write(survey.join("bad.csv"), "x\n").unwrap();
    let statuses: Vec<i32> = (0..shards)
        .map(|i| run_shard(job, i, &survey, &results, &bin))
        .collect();
    assert_eq!(
        statuses.iter().filter(|&&s| s == 2).count(),
        1,
        "{statuses:?}"
    );
    assert!(statuses.iter().all(|&s| s == 0 || s == 2), "{statuses:?}");
    let fail_index = &job["spec"]["podFailurePolicy"]["rules"][0];
    assert_eq!(fail_index["action"], "FailIndex");
    assert_eq!(fail_index["onExitCodes"]["values"], serde_json::json!([2]));
    assert_eq!(fail_index["onExitCodes"]["containerName"], c["name"]);
}

/// The lines of `shard-<index>.ndjson`.
fn shard_lines(results: &Path, index: usize) -> Vec<Value> {
    let out = results.join(format!("shard-{index}.ndjson"));
    let text = std::fs::read_to_string(&out).unwrap_or_else(|e| panic!("{out:?}: {e}"));
    text.lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

#[test]
fn the_survey_job_runs_the_real_batch_over_every_file_once() {
    let job = &manifests()["Job"];
    let shards = job["spec"]["completions"].as_u64().unwrap() as usize;
    let (_scratch, survey, results, bin) = scratch_dirs("job-real");
    std::os::unix::fs::symlink(BIN, bin.join("ridespec")).unwrap();
    let example = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/profiles/sorel_profile_1.txt"
    );
    let profile = std::fs::read(example).unwrap();
    let files: BTreeSet<String> = (0..2 * shards + 3)
        .map(|i| {
            survey
                .join(format!("road {i:02}.txt"))
                .display()
                .to_string()
        })
        .collect();
    for f in &files {
        std::fs::write(f, &profile).unwrap();
    }
    // Not inputs, and not profiles: an error line if either were analysed.
    std::fs::write(survey.join(".inventory"), "not a profile\n").unwrap();
    std::fs::write(survey.join("subdir/README"), "not a profile\n").unwrap();
    // What every line holds beside its source: the single-file report.
    let report: Value = {
        let out = Command::new(BIN)
            .args(["analyze", example])
            .output()
            .unwrap();
        assert!(out.status.success());
        serde_json::from_slice(&out.stdout).unwrap()
    };

    let mut seen = BTreeMap::new();
    for index in 0..shards {
        assert_eq!(
            run_shard(job, index, &survey, &results, &bin),
            0,
            "shard {index}"
        );
        for mut line in shard_lines(&results, index) {
            let source = line["source"].as_str().unwrap().to_string();
            line.as_object_mut().unwrap().remove("source");
            assert_eq!(line, report, "{source}");
            assert!(
                seen.insert(source.clone(), index).is_none(),
                "{source} twice"
            );
        }
    }
    assert_eq!(seen.keys().cloned().collect::<BTreeSet<_>>(), files);

    // The files the shards take, in their order, are those `ridespec analyze DIR` takes from a
    // flat survey (subdir/README is the directory's own, deeper: the Job takes the top level).
    std::fs::remove_file(survey.join("subdir/README")).unwrap();
    let out = Command::new(BIN)
        .args(["analyze", "--summary", survey.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let dir_sources: Vec<String> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| {
            serde_json::from_str::<Value>(l).unwrap()["source"]
                .as_str()
                .unwrap()
                .to_string()
        })
        .collect();
    let mut by_shard: Vec<(usize, usize, &String)> = Vec::new();
    for (k, source) in dir_sources.iter().enumerate() {
        by_shard.push((k % shards, k / shards, source));
    }
    by_shard.sort();
    let shard_order: Vec<String> = (0..shards)
        .flat_map(|i| shard_lines(&results, i))
        .map(|l| l["source"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(
        shard_order,
        by_shard
            .iter()
            .map(|(.., s)| (*s).clone())
            .collect::<Vec<_>>(),
        "shard i holds files i, i + SHARDS, ... of the directory's order"
    );

    // A bad input: its index exits 2 with the bad file's error line and every other line.
    let bad = survey.join("bad.csv");
    std::fs::write(&bad, "x\n").unwrap();
    let statuses: Vec<i32> = (0..shards)
        .map(|i| run_shard(job, i, &survey, &results, &bin))
        .collect();
    let failed: Vec<usize> = (0..shards).filter(|&i| statuses[i] == 2).collect();
    assert_eq!(failed.len(), 1, "{statuses:?}");
    assert!(statuses.iter().all(|&s| s == 0 || s == 2), "{statuses:?}");
    let lines: Vec<Value> = (0..shards).flat_map(|i| shard_lines(&results, i)).collect();
    assert_eq!(lines.len(), files.len() + 1, "every file has its line");
    let errors: Vec<&Value> = lines.iter().filter(|l| l.get("error").is_some()).collect();
    assert_eq!(errors.len(), 1);
    assert_eq!(errors[0]["source"], bad.display().to_string());
    assert_eq!(errors[0]["error"]["status"], 422);
    assert!(shard_lines(&results, failed[0])
        .iter()
        .any(|l| l["source"] == bad.display().to_string()));
}
