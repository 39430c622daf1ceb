//! The documentation's shape and its limits table: README.md is a quickstart of at most
//! [`README_MAX_LINES`] lines linking every page of docs/, every relative link of README.md and
//! docs/ resolves, and the limits table of docs/api.md is held to the constants the code checks:
//! each row is built here from the constants and must stand in docs/api.md as it is. A bound
//! changed in the code and not in the docs (or the reverse) fails here. (The examples of README.md
//! and docs/ are run by tests/api/docs_examples.rs.)

use ridespec::formats::{MAX_COLUMNS, MAX_LINE_BYTES};
use ridespec::http::{Settings, DEFAULT_BODY_LIMIT_BYTES, DEFAULT_MAX_SAMPLES, QUEUE_PER_WORKER};
use ridespec::spectral::comfort::MAX_SEAT_X_M;
use ridespec::spectral::halfcar::{MAX_LENGTH_M, MAX_PARAMETER, MIN_MASS};
use ridespec::spectral::iri::MAX_SEGMENTS;
use ridespec::spectral::profile::{MAX_ABS_COORDINATE, MAX_SPACING_M, MIN_SPACING_M};
use ridespec::spectral::psd::{MAX_SEGMENT_SAMPLES, MIN_PROFILE_SAMPLES, MIN_SEGMENT_SAMPLES};
use ridespec::spectral::response::{
    MAX_FREQUENCY_HZ, MAX_GD_N0_M3, MAX_POINTS, MAX_SPEEDS, MAX_SPEED_KMH, MAX_WAVINESS,
    MIN_FREQUENCY_HZ, MIN_SPEED_KMH,
};
use ridespec::spectral::sweep::MAX_SWEEP_SPEEDS;
use ridespec::spectral::time::drive::{
    MAX_SERIES_POINTS, MAX_TIME_SAMPLES, MIN_SAMPLE_RATE_HZ as MIN_RUN_RATE_HZ,
};
use ridespec::spectral::vehicle::axles::{
    MAX_ANTI_ROLL_N_M_PER_RAD, MAX_AXLES, MAX_TRACK_WIDTH_M, MIN_AXLES,
};

/// The most lines README.md may have: a newcomer reads it in one sitting.
const README_MAX_LINES: usize = 200;

fn page(path: &str) -> String {
    std::fs::read_to_string(format!("{}/{path}", env!("CARGO_MANIFEST_DIR")))
        .unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The pages of docs/ (`docs/api.md`, ...), sorted.
fn doc_pages() -> Vec<String> {
    let mut pages: Vec<String> = std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/docs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.ends_with(".md"))
        .map(|n| format!("docs/{n}"))
        .collect();
    pages.sort();
    pages
}

#[test]
fn the_readme_is_a_quickstart_linking_every_page_of_docs() {
    let readme = page("README.md");
    let lines = readme.lines().count();
    assert!(
        lines <= README_MAX_LINES,
        "README.md has {lines} lines, more than {README_MAX_LINES}"
    );
    // The two commands come first.
    let first = readme.find("cargo run --release").unwrap();
    assert!(
        first < readme.find("## ").unwrap(),
        "the commands are not first"
    );
    assert!(readme[..first + 200].contains("cargo test"));
    let pages = doc_pages();
    for want in ["api", "formats", "vehicles", "performance", "deployment"] {
        assert!(
            pages.contains(&format!("docs/{want}.md")),
            "docs/{want}.md is missing"
        );
    }
    for p in &pages {
        assert!(
            readme.contains(&format!("]({p})")),
            "README.md does not link {p}"
        );
    }
}

#[test]
fn every_relative_link_of_the_docs_resolves() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    for name in std::iter::once("README.md".to_string()).chain(doc_pages()) {
        let text = page(&name);
        let dir = root.join(&name).parent().unwrap().to_path_buf();
        for (i, _) in text.match_indices("](") {
            let target = &text[i + 2..];
            let target = &target[..target.find(')').unwrap()];
            if target.starts_with("http") || target.starts_with('#') {
                continue;
            }
            let (file, anchor) = target.split_once('#').unwrap_or((target, ""));
            let path = dir.join(file);
            assert!(path.exists(), "{name}: link to {target}: no such file");
            if !anchor.is_empty() {
                // GitHub's anchor of a heading: lower case, spaces to '-', punctuation dropped.
                let headings: Vec<String> = std::fs::read_to_string(&path)
                    .unwrap()
                    .lines()
                    .filter_map(|l| l.strip_prefix("## ").or_else(|| l.strip_prefix("# ")))
                    .map(|h| {
                        h.to_lowercase()
                            .chars()
                            .filter_map(|c| match c {
                                ' ' => Some('-'),
                                c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
                                _ => None,
                            })
                            .collect()
                    })
                    .collect();
                assert!(
                    headings.iter().any(|h| h == anchor),
                    "{name}: link to {target}: no such heading"
                );
            }
        }
    }
}

/// 1e9 as README writes it.
fn e(x: f64) -> String {
    format!("{x:e}")
}

#[test]
fn the_limits_table_states_the_checked_bounds() {
    let api = page("docs/api.md");
    let d = Settings::default();
    let rows = [
        format!(
            "| request body | {} MiB, a gzip body's compressed and inflated bytes alike (413 past it, while streaming) | `RIDESPEC_BODY_LIMIT_BYTES` |",
            DEFAULT_BODY_LIMIT_BYTES >> 20
        ),
        format!(
            "| samples per track | {} 000 000 (413 past it) | `RIDESPEC_MAX_SAMPLES` |",
            DEFAULT_MAX_SAMPLES / 1_000_000
        ),
        format!(
            "| admitted beyond the workers | {QUEUE_PER_WORKER} per worker; past it 503 with `Retry-After: 1` | `RIDESPEC_QUEUE` |"
        ),
        format!(
            "| one request, body and analysis | {} s (503 with `Retry-After`) | `RIDESPEC_REQUEST_TIMEOUT_S` |",
            d.request_timeout.as_secs()
        ),
        format!(
            "| request headers (and idle keep-alive) | {} s, then the connection is closed | `RIDESPEC_HEADER_TIMEOUT_S` |",
            d.header_read_timeout.as_secs()
        ),
        format!(
            "| open connections | {}; past it new clients wait in the listen backlog until one closes | `RIDESPEC_MAX_CONNECTIONS` |",
            d.max_connections
        ),
        format!(
            "| speeds per request | 1 to {MAX_SPEEDS}, each from {MIN_SPEED_KMH} to {MAX_SPEED_KMH} km/h | |"
        ),
        format!(
            "| speed sweep | 1 to {MAX_SWEEP_SPEEDS} speeds, each from {MIN_SPEED_KMH} to {MAX_SPEED_KMH} km/h, step above 0 | |"
        ),
        format!("| seat point | from -{MAX_SEAT_X_M} to {MAX_SEAT_X_M} m ahead of the CG | |"),
        format!(
            "| frequency grid | 2 to {MAX_POINTS} points, from {MIN_FREQUENCY_HZ} Hz to at most {MAX_FREQUENCY_HZ} Hz (f_min < f_max) | |"
        ),
        format!(
            "| Welch segment | {MIN_SEGMENT_SAMPLES} to {MAX_SEGMENT_SAMPLES} samples (a PSD of at most {} bins), within the profile | |",
            MAX_SEGMENT_SAMPLES / 2 + 1
        ),
        format!("| IRI segments | at most {MAX_SEGMENTS} per report | |"),
        format!(
            "| profile | at least {MIN_PROFILE_SAMPLES} samples (four minimum Welch segments); a JSON body's schema says so, a one-row file is told it needs at least 2 | |"
        ),
        format!(
            "| spacing, stations, elevations | spacing from {MIN_SPACING_M} to {MAX_SPACING_M} m; every station, start and elevation (in its units) within ±{} | |",
            e(MAX_ABS_COORDINATE)
        ),
        format!(
            "| columns in an upload | {MAX_COLUMNS} (a station and {} tracks); lines at most {} KiB | |",
            MAX_COLUMNS - 1,
            MAX_LINE_BYTES / 1024
        ),
        format!(
            "| vehicle | masses and pitch inertia from {MIN_MASS} to {p}; stiffnesses above 0 and at most {p}; dampings from 0 to {p}; CG-to-axle distances above 0 and at most {MAX_LENGTH_M} m | |",
            p = e(MAX_PARAMETER)
        ),
        format!(
            "| vehicle on axles | {MIN_AXLES} to {MAX_AXLES} axles, strictly front to rear, each within ±{MAX_LENGTH_M} m of the CG; track widths above 0 and at most {MAX_TRACK_WIDTH_M} m; body mass, pitch and roll inertia and unsprung masses from {MIN_MASS} to {p}; stiffnesses above 0 and at most {p}; dampings from 0 to {p}; anti-roll stiffness from 0 to {} N m/rad per axle | |",
            e(MAX_ANTI_ROLL_N_M_PER_RAD),
            p = e(MAX_PARAMETER)
        ),
        format!(
            "| model road | G_d(n0) above 0 and at most {MAX_GD_N0_M3} m^3; waviness above 0 and at most {MAX_WAVINESS} | |"
        ),
        format!(
            "| time domain | at most {MAX_TIME_SAMPLES} simulated samples per request over the listed speeds (one a profile sample, more below {MIN_RUN_RATE_HZ} samples/s); a series of at most {MAX_SERIES_POINTS} points per speed, step above 0 and at most 1e6 m | |"
        ),
    ];
    for row in rows {
        assert!(api.contains(&row), "docs/api.md lacks the row\n{row}");
    }
}

#[test]
fn the_time_domain_page_states_the_constants_the_code_uses() {
    use ridespec::spectral::time::drive::{
        MAX_CONTACT_INTERVALS, MIN_SAMPLE_RATE_HZ, PEAKS, PEAK_HALF_WINDOW_S,
    };
    use ridespec::summary::SUMMARY_TIME_DOMAIN_MAX_BYTES;
    let text = page("docs/time-domain.md")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    for phrase in [
        format!("below {MIN_SAMPLE_RATE_HZ} samples per second"),
        format!("the {PEAKS} largest peaks"),
        format!("within {PEAK_HALF_WINDOW_S} s either side"),
        format!("the first {MAX_CONTACT_INTERVALS} intervals"),
        format!("more than {} samples in all", spaced(MAX_TIME_SAMPLES)),
        format!("at most {} points per speed", spaced(MAX_SERIES_POINTS)),
        format!("under {} KB", SUMMARY_TIME_DOMAIN_MAX_BYTES / 1024),
    ] {
        assert!(
            text.contains(&phrase),
            "docs/time-domain.md lacks {phrase:?}"
        );
    }
}

#[test]
fn the_compression_page_states_the_levels_and_sizes_the_code_uses() {
    use ridespec::http::compress::{
        gzip::BLOCK_BYTES, BROTLI_QUALITY, GZIP_LEVEL, GZIP_LITERALS_FROM_BYTES,
        MIN_COMPRESS_BYTES, STATIC_ENTRIES, ZSTD_HASH_LOG, ZSTD_LARGE_LEVEL, ZSTD_LEVEL,
    };
    let text = page("docs/compression.md")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    for phrase in [
        format!("`MIN_COMPRESS_BYTES` = {} KiB", MIN_COMPRESS_BYTES / 1024),
        format!("`STATIC_ENTRIES` = {STATIC_ENTRIES} entries"),
        format!("(`ZSTD_LEVEL` = {ZSTD_LEVEL},"),
        format!("(`ZSTD_LARGE_LEVEL` = {ZSTD_LARGE_LEVEL},"),
        format!("2^{ZSTD_HASH_LOG} entries (`ZSTD_HASH_LOG` = {ZSTD_HASH_LOG},"),
        format!("**br {BROTLI_QUALITY}**"),
        format!(
            "**gzip {GZIP_LEVEL} below {} KiB",
            GZIP_LITERALS_FROM_BYTES / 1024
        ),
        format!(
            "**gzip: literals only from {} KiB**",
            GZIP_LITERALS_FROM_BYTES / 1024
        ),
        format!("each block of {} KiB (`BLOCK_BYTES`)", BLOCK_BYTES / 1024),
        format!(
            "`KEPT_MODELS` = {} (vehicle, grid) pairs",
            ridespec::spectral::models::KEPT_MODELS
        ),
        format!(
            "`KEPT_SPECTRA_POINTS` = {} points times speeds a model",
            spaced(ridespec::spectral::ride::KEPT_SPECTRA_POINTS)
        ),
        format!(
            "`MIN_SPAN_BYTES` = {} KiB",
            ridespec::json_out::MIN_SPAN_BYTES / 1024
        ),
        format!(
            "the last `KEPT_BIN_GRIDS` = {} grids",
            ridespec::spectral::psd::KEPT_BIN_GRIDS
        ),
        format!(
            "`MAX_SEGMENT_SAMPLES` / 2 + 1 = {} bins a grid",
            spaced(ridespec::spectral::psd::MAX_SEGMENT_SAMPLES / 2 + 1)
        ),
    ] {
        assert!(
            text.contains(&phrase),
            "docs/compression.md lacks {phrase:?}"
        );
    }
}

/// `n` with its thousands set apart by spaces, as the docs write them (6 400).
fn spaced(n: usize) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push(' ');
        }
        out.push(c);
    }
    out
}
