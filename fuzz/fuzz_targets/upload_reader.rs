//! Arbitrary bytes through the upload reader (format detected from the content: ERD, OpenCRG text
//! or binary, or delimited text), in arbitrary chunks, then, when a profile is accepted, through
//! the whole analysis.
//!
//! Input layout (so that a seed is a profile file with two bytes in front):
//! * byte 0: the options — bits 0-1 `crg_v_m` (none, [0], [-0.75, 0.75], [0.3]), bit 2 units mm,
//!   bit 3 distance units ft, bits 4-5 spacing for one-column text (none, 0.25, 0.01, 1), bit 6
//!   `missing=interpolate` (a text option, refused for ERD and OpenCRG);
//! * byte 1: the chunking: 0 = one piece, else a seed for chunk lengths 1..=byte1;
//! * the rest: the upload.
//!
//! Asserted: no panic; reading in chunks gives exactly what reading in one piece gives; a profile
//! has at most the limit's samples per track and only finite elevations; through the request path
//! (`AnalysisInputs::from_upload`, as the handler and the CLI take it) a report has only finite
//! numbers.

#![no_main]

mod common;

use libfuzzer_sys::fuzz_target;
use ridespec::formats::upload::{UploadOptions, UploadReader};
use ridespec::formats::{Missing, ReadOptions, TableOptions};
use ridespec::request::{AnalysisInputs, QueryOptions};
use ridespec::spectral::{DistanceUnits, Units};

/// Samples per track the reader takes (the fuzz service's limit).
const MAX_SAMPLES: usize = 20_000;

fn options(b: u8) -> UploadOptions {
    UploadOptions {
        table: TableOptions {
            spacing_m: [None, Some(0.25), Some(0.01), Some(1.0)][((b >> 4) & 3) as usize],
            units: if b & 4 == 0 { Units::M } else { Units::Mm },
            start_m: None,
            distance_units: if b & 8 == 0 {
                DistanceUnits::M
            } else {
                DistanceUnits::Ft
            },
        },
        crg_v_m: match b & 3 {
            0 => None,
            1 => Some(vec![0.0]),
            2 => Some(vec![-0.75, 0.75]),
            _ => Some(vec![0.3]),
        },
        read: ReadOptions {
            missing: if b & 64 == 0 {
                Missing::Error
            } else {
                Missing::Interpolate
            },
            ..ReadOptions::default()
        },
    }
}

fuzz_target!(|data: &[u8]| {
    let [opt, split, body @ ..] = data else {
        return;
    };
    let opts = options(*opt);
    let whole = {
        let mut r = UploadReader::with_options(MAX_SAMPLES, opts.clone()).expect("default reading");
        r.feed(body).map_err(Into::into).and_then(|()| r.finish())
    };
    let chunked = {
        let mut r = UploadReader::with_options(MAX_SAMPLES, opts.clone()).expect("default reading");
        common::chunks(body, *split)
            .into_iter()
            .try_for_each(|c| r.feed(c))
            .map_err(Into::into)
            .and_then(|()| r.finish())
    };
    assert_eq!(whole, chunked, "chunking changed the result");
    let Ok(upload) = whole else { return };
    let profile = upload.profile;
    assert!(
        profile.samples() <= MAX_SAMPLES,
        "{} samples",
        profile.samples()
    );
    assert!(profile.tracks().iter().flatten().all(|z| z.is_finite()));
    let query = QueryOptions {
        table: opts.table,
        crg_v_m: opts.crg_v_m.clone(),
        read: opts.read.clone(),
        ..QueryOptions::default()
    };
    let mut r = UploadReader::with_options(MAX_SAMPLES, query.upload_options()).expect("as above");
    r.feed(body).expect("fed whole above");
    let Ok(inputs) = AnalysisInputs::from_upload(r, None, &query, MAX_SAMPLES) else {
        return;
    };
    if let Ok(report) = inputs.analyze() {
        if let Err(e) = common::check_report(&report) {
            panic!("non-finite output: {e}");
        }
    }
});
