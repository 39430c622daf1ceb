//! README's limits table, held to the constants the code checks: each row is built here from the
//! constants and must stand in README.md as it is. A bound changed in the code and not in the README
//! (or the reverse) fails here.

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

fn readme() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap()
}

/// 1e9 as README writes it.
fn e(x: f64) -> String {
    format!("{x:e}")
}

#[test]
fn the_limits_table_states_the_checked_bounds() {
    let readme = readme();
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
            "| model road | G_d(n0) above 0 and at most {MAX_GD_N0_M3} m^3; waviness above 0 and at most {MAX_WAVINESS} | |"
        ),
    ];
    for row in rows {
        assert!(readme.contains(&row), "README.md lacks the row\n{row}");
    }
}
