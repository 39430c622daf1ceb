//! Arbitrary bytes through the delimited-text reader, in arbitrary chunks, then into a profile and,
//! when one is accepted (at most 20 000 samples a track, resampled or not), through the whole
//! analysis.
//!
//! Input layout (so that a seed is a profile file with three bytes in front):
//! * byte 0: the table options (spacing, units, start, distance units) — see `options`; bit 7:
//!   the chunked reading is given a size hint, twice the upload's length shifted right by bits
//!   0-1 of byte 1 (too large, exact, too small);
//! * byte 1: the chunking: 0 = one piece, else a seed for chunk lengths 1..=byte1;
//! * byte 2: the reading options (decimal separator, delimiter, missing values, column choice) —
//!   see `read_options`;
//! * the rest: the upload.
//!
//! Asserted: no panic; reading in chunks, with or without a size hint, gives exactly what reading
//! in one piece gives (NaN for NaN: a missing cell kept by `missing=interpolate`); a table without
//! `missing=interpolate` holds only finite numbers; a profile has at most the limit's samples per
//! track, however it was resampled, and only finite elevations; coordinates, when read, are in
//! range at every station; a report has only finite numbers.

#![no_main]

mod common;

use libfuzzer_sys::fuzz_target;
use ridespec::formats::{
    parse_column_list, ColumnRef, Decimal, FieldDelimiter, Missing, ReadOptions, TableOptions,
    TextReader,
};
use ridespec::request::{AnalysisInputs, QueryOptions};
use ridespec::spectral::{DistanceUnits, Units};

/// Rows the reader takes, and samples per track a resampling may make (the fuzz service's limit).
const MAX_SAMPLES: usize = 20_000;

const SPACINGS: [Option<f64>; 8] = [
    None,
    Some(0.25),
    Some(0.1),
    Some(1.0),
    Some(0.05),
    Some(1e-3),
    Some(3.0),
    Some(0.3),
];

fn options(b: u8) -> TableOptions {
    TableOptions {
        spacing_m: SPACINGS[(b & 7) as usize],
        units: if b & 8 == 0 { Units::M } else { Units::Mm },
        start_m: match (b >> 4) & 3 {
            0 => None,
            1 => Some(0.0),
            2 => Some(478.0),
            _ => Some(-1e4),
        },
        distance_units: if b & 64 == 0 {
            DistanceUnits::M
        } else {
            DistanceUnits::Ft
        },
    }
}

const DELIMITERS: [Option<FieldDelimiter>; 8] = [
    None,
    None,
    None,
    None,
    Some(FieldDelimiter::Comma),
    Some(FieldDelimiter::Semicolon),
    Some(FieldDelimiter::Tab),
    Some(FieldDelimiter::Whitespace),
];

/// Byte 2: bits 0-1 the decimal separator, 2-4 the delimiter, 5 missing values, 6-7 the columns
/// (and the coordinates).
fn read_options(b: u8) -> ReadOptions {
    let mut opts = ReadOptions {
        decimal: match b & 3 {
            1 => Decimal::Point,
            2 => Decimal::Comma,
            _ => Decimal::Auto,
        },
        delimiter: DELIMITERS[((b >> 2) & 7) as usize],
        missing: if b & 32 == 0 {
            Missing::Error
        } else {
            Missing::Interpolate
        },
        ..ReadOptions::default()
    };
    match b >> 6 {
        1 => opts.station = Some(ColumnRef::Index(2)),
        // Coordinates named as well (by header name: `lat`, and `lon` by index 4), beside the
        // default detection by header (`lat`, `latitude`, `lon`, `lng`, `longitude`) the other
        // cases take.
        2 => {
            opts.tracks = parse_column_list("tracks", "z").ok();
            opts.lat = Some(ColumnRef::Name("lat".into()));
            opts.lon = Some(ColumnRef::Index(4));
        }
        3 => {
            opts.station = Some(ColumnRef::Name("x".into()));
            opts.tracks = Some(vec![ColumnRef::Index(3)]);
        }
        _ => {}
    }
    opts
}

fuzz_target!(|data: &[u8]| {
    let [opt, split, read, text @ ..] = data else {
        return;
    };
    let opts = options(*opt);
    let read = read_options(*read);
    let Ok(mut r) = TextReader::with_options(MAX_SAMPLES, &read) else {
        return;
    };

    let whole = r.feed(text).and_then(|()| r.finish());
    let chunked = {
        let mut r = TextReader::with_options(MAX_SAMPLES, &read).unwrap();
        if opt & 128 != 0 {
            r.size_hint((text.len() << 1) >> (split & 3));
        }
        common::chunks(text, *split)
            .into_iter()
            .try_for_each(|c| r.feed(c))
            .and_then(|()| r.finish())
    };
    // Debug prints NaN as NaN, so a kept missing cell compares equal to itself.
    assert_eq!(
        format!("{whole:?}"),
        format!("{chunked:?}"),
        "chunking changed the result"
    );

    let Ok(table) = whole else { return };
    if read.missing == Missing::Error {
        assert!(table.columns.iter().flatten().all(|v| v.is_finite()));
    }
    // The request path of a text upload, as the handler and the CLI take it.
    let query = QueryOptions {
        table: opts,
        read,
        ..QueryOptions::default()
    };
    let Ok(inputs) = AnalysisInputs::from_table(table, None, &query, MAX_SAMPLES) else {
        return;
    };
    assert!(
        inputs.profile.samples() <= MAX_SAMPLES,
        "{} samples per track",
        inputs.profile.samples()
    );
    assert!(
        inputs
            .profile
            .tracks()
            .iter()
            .flatten()
            .all(|v| v.is_finite()),
        "a missing value left in the profile"
    );
    if let Some(route) = &inputs.route {
        for &x in route.stations_m() {
            let [lon, lat] = route.at(x);
            assert!((-180.0..=180.0).contains(&lon) && (-90.0..=90.0).contains(&lat));
        }
    }
    if let Ok(report) = inputs.analyze() {
        if let Err(e) = common::check_report(&report) {
            panic!("non-finite output: {e}");
        }
    }
});
