//! Delimited uploads as spreadsheets and instruments write them (issue 14): the measured profile
//! examples/profiles/sorel_profile_1.txt rewritten quoted, with decimal commas, with extra
//! columns, with gaps. The reference is the plain file read by the reader's plain path (whose
//! numbers are checked bit for bit against `str::parse` in tests/properties.rs) and the published
//! IRI of the profile, 3.3355 m/km (/work/shared/data/README.md); `missing=interpolate` is checked
//! against numpy.interp (tests/fixtures/csv_missing.json, scripts/gen_csv_fixtures.py).

use ridespec::close::{assert_all_close, assert_close};
use ridespec::formats::{
    parse_column_list, read_text, table_to_upload, ColumnRef, Decimal, Missing, ReadOptions,
    TableOptions, TableProfile, TextReader, MAX_GAP_M,
};
use ridespec::spectral::iri::{track_iri, DEFAULT_SEGMENT_M};
use ridespec::spectral::Units;
use serde::Deserialize;

/// The rows of the plain file: (station, elevation) as written.
fn rows() -> Vec<(String, String)> {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/profiles/sorel_profile_1.txt"
    ))
    .unwrap();
    text.lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let mut f = l.split_whitespace();
            (f.next().unwrap().into(), f.next().unwrap().into())
        })
        .collect()
}

fn read(text: &str, opts: &ReadOptions) -> Result<TableProfile, String> {
    read_in(text, opts, &TableOptions::default())
}

fn read_in(text: &str, opts: &ReadOptions, table: &TableOptions) -> Result<TableProfile, String> {
    let mut r = TextReader::with_options(usize::MAX, opts).map_err(|e| e.to_string())?;
    // In 4 KiB chunks, as a body arrives.
    for chunk in text.as_bytes().chunks(4096) {
        r.feed(chunk).map_err(|e| e.to_string())?;
    }
    let t = r.finish().map_err(|e| e.to_string())?;
    table_to_upload(t, table, opts, usize::MAX).map_err(|e| e.to_string())
}

fn iri(p: &TableProfile, track: usize) -> f64 {
    let z = &p.profile.tracks()[track];
    track_iri(
        z,
        p.profile.spacing_m(),
        p.profile.start_m(),
        DEFAULT_SEGMENT_M,
    )
    .unwrap()
    .m_per_km
}

/// The plain file, read as it stands.
fn plain() -> TableProfile {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/profiles/sorel_profile_1.txt"
    ))
    .unwrap();
    read(&text, &ReadOptions::default()).unwrap()
}

/// `got` has the plain file's stations, spacing, elevations (every track) and IRI.
fn assert_same_as_plain(what: &str, got: &TableProfile) {
    let want = plain();
    assert_close(
        format!("{what}: published IRI"),
        iri(&want, 0),
        3.3355,
        0.0,
        5e-5,
    );
    assert_eq!(got.profile.samples(), want.profile.samples(), "{what}");
    assert_close(
        what,
        got.profile.start_m(),
        want.profile.start_m(),
        1e-12,
        0.0,
    );
    assert_close(
        what,
        got.profile.spacing_m(),
        want.profile.spacing_m(),
        1e-12,
        0.0,
    );
    for (t, z) in got.profile.tracks().iter().enumerate() {
        assert_all_close(
            format!("{what}: track {t}"),
            z,
            &want.profile.tracks()[0],
            1e-12,
            0.0,
        );
        assert_close(
            format!("{what}: IRI of track {t}"),
            iri(got, t),
            iri(&want, 0),
            1e-12,
            0.0,
        );
    }
}

fn write(header: &str, sep: &str, row: impl Fn(&str, &str) -> String) -> String {
    let mut out = format!("{header}\r\n");
    for (x, z) in rows() {
        out.push_str(&row(&x, &z));
        out.push_str(sep);
    }
    out
}

#[test]
fn quoted_fields_read_as_the_plain_file() {
    let text = write(
        "\"station_m\",\"elevation (m), \"\"left\"\"\"",
        "\r\n",
        |x, z| format!("\"{x}\",\"{z}\""),
    );
    let got = read(&text, &ReadOptions::default()).unwrap();
    assert_same_as_plain("quoted", &got);
    assert_eq!(got.columns.station.as_deref(), Some("station_m"));
    assert_eq!(got.columns.tracks, ["elevation (m), \"left\""]);
}

#[test]
fn semicolons_with_decimal_commas_read_as_the_plain_file() {
    let text = write("station_m;elevation_m", "\n", |x, z| {
        format!("{};{}", x.replace('.', ","), z.replace('.', ","))
    });
    let got = read(&text, &ReadOptions::default()).unwrap();
    assert_same_as_plain("semicolon, decimal comma", &got);
    // Asked for, the same.
    let asked = ReadOptions {
        decimal: Decimal::Comma,
        ..ReadOptions::default()
    };
    assert_same_as_plain("decimal=comma", &read(&text, &asked).unwrap());
    // A point where the file has decimal commas is refused, naming line and column.
    let bad = text.replacen("478,2500;583,1337", "478,2500;583.1337", 1);
    let e = read(&bad, &ReadOptions::default()).unwrap_err();
    assert!(
        e.contains("line 3, column 2") && e.contains("decimal=point"),
        "{e}"
    );
}

#[test]
fn tabs_with_decimal_commas_read_as_the_plain_file() {
    let text = write("station_m\televation_m", "\n", |x, z| {
        format!("{}\t{}", x.replace('.', ","), z.replace('.', ","))
    });
    let got = read(&text, &ReadOptions::default()).unwrap();
    assert_same_as_plain("tab, decimal comma", &got);
    // Without a header too: the first line has a tab and commas and reads only one way.
    let bare = text.split_once("\r\n").unwrap().1;
    assert_same_as_plain(
        "tab, decimal comma, no header",
        &read(bare, &ReadOptions::default()).unwrap(),
    );
}

#[test]
fn a_line_that_reads_two_ways_is_refused_naming_the_options() {
    // `1,\t2,5`: comma-separated 1 | 2 | 5, or tab-separated 1 | 2.5 with decimal commas.
    let e = read("0,\t2,5\n1,\t3,5\n", &ReadOptions::default()).unwrap_err();
    assert!(
        e.contains("line 1") && e.contains("delimiter=") && e.contains("decimal="),
        "{e}"
    );
    // Never a decimal comma where `,` is the delimiter: two columns.
    let t = read_text(b"478,5\n479,6\n", 10).unwrap();
    assert_eq!(t.columns, vec![vec![478.0, 479.0], vec![5.0, 6.0]]);
}

/// `distance_m,speed_kmh,left_m,gps_lat,right_m`: the elevations (the plain file's, twice) among
/// columns that are not.
fn extra_columns() -> String {
    write(
        "distance_m,speed_kmh,left_m,gps_lat,right_m",
        "\n",
        |x, z| format!("{x},61.5,{z},46.0512,{z}"),
    )
}

#[test]
fn extra_columns_chosen_by_name_or_index_read_as_the_plain_file() {
    let text = extra_columns();
    for (station, tracks) in [
        (None, "left_m,right_m"),
        (Some("distance_m"), "LEFT_M, right_m"),
        (Some("1"), "3,5"),
        (None, "3,right_m"),
    ] {
        let opts = ReadOptions {
            station: station.map(ColumnRef::parse),
            tracks: Some(parse_column_list("tracks", tracks).unwrap()),
            ..ReadOptions::default()
        };
        let got = read(&text, &opts).unwrap();
        assert_same_as_plain(&format!("station={station:?} tracks={tracks}"), &got);
        assert_eq!(got.columns.station.as_deref(), Some("distance_m"));
        assert_eq!(got.columns.tracks, ["left_m", "right_m"]);
    }
    // Without a header, by index only.
    let bare = text.split_once("\r\n").unwrap().1;
    let opts = ReadOptions {
        tracks: Some(parse_column_list("tracks", "3").unwrap()),
        ..ReadOptions::default()
    };
    let got = read(bare, &opts).unwrap();
    assert_same_as_plain("no header, tracks=3", &got);
    assert_eq!(got.columns.tracks, ["column 3"]);
    let by_name = ReadOptions {
        tracks: Some(vec![ColumnRef::parse("left_m")]),
        ..ReadOptions::default()
    };
    assert!(read(bare, &by_name).unwrap_err().contains("no header"));
    // Names that are not columns, indices out of range, the station as a track: refused.
    for (station, tracks, field) in [
        (None, "left_mm", "tracks[0]"),
        (None, "6", "tracks[0]"),
        (None, "0", "tracks[0]"),
        (None, "1", "tracks[0]"),
        (Some("gps"), "3", "station"),
        (None, "3,left_m", "tracks[1]"),
    ] {
        let opts = ReadOptions {
            station: station.map(ColumnRef::parse),
            tracks: Some(parse_column_list("tracks", tracks).unwrap()),
            ..ReadOptions::default()
        };
        let e = read(&text, &opts).unwrap_err();
        assert!(e.starts_with(field), "{tracks}: {e}");
    }
}

#[test]
fn columns_that_are_not_elevations_are_refused_by_default() {
    // The profiler export: every column after the first was analysed as a track.
    let text = write(
        "distance_m,left_mm,right_mm,speed_kmh,gps_lat",
        "\n",
        |x, z| {
            // The same digits in mm: the point moved three places (`583.1370` is `583137.0`).
            let (int, frac) = z.split_once('.').unwrap();
            let mm = format!("{int}{}.{}0", &frac[..3], &frac[3..]);
            format!("{x},{mm},{mm},61.5,46.0512")
        },
    );
    let e = read(&text, &ReadOptions::default()).unwrap_err();
    assert!(
        e.starts_with("tracks") && e.contains("speed_kmh") && e.contains("tracks=left_mm,right_mm"),
        "{e}"
    );
    // Chosen, read in mm: the plain file's elevations (to rounding of the x1000 spelling).
    let opts = ReadOptions {
        tracks: Some(parse_column_list("tracks", "left_mm,right_mm").unwrap()),
        ..ReadOptions::default()
    };
    let mm = TableOptions {
        units: Units::Mm,
        ..TableOptions::default()
    };
    let got = read_in(&text, &opts, &mm).unwrap();
    for z in got.profile.tracks() {
        assert_all_close("mm tracks", z, &plain().profile.tracks()[0], 1e-12, 0.0);
    }
    assert_eq!(got.columns.tracks, ["left_mm", "right_mm"]);
}

#[derive(Deserialize)]
struct MissingFixture {
    blank_rows: Vec<usize>,
    nan_rows: Vec<usize>,
    stations_m: Vec<f64>,
    expected_elevation_m: Vec<f64>,
    gaps: usize,
}

fn with_gaps(blank: &[usize], nan: &[usize]) -> String {
    let mut out = String::from("station_m,elevation_m\n");
    for (i, (x, z)) in rows().iter().enumerate() {
        let z = if blank.contains(&i) {
            ""
        } else if nan.contains(&i) {
            "NaN"
        } else {
            z
        };
        out.push_str(&format!("{x},{z}\n"));
    }
    out
}

#[test]
fn missing_values_interpolate_as_numpy_does() {
    let f: MissingFixture =
        serde_json::from_str(include_str!("fixtures/csv_missing.json")).unwrap();
    let text = with_gaps(&f.blank_rows, &f.nan_rows);
    // Refused by default, naming the first blank cell (row 100 is line 102).
    let e = read(&text, &ReadOptions::default()).unwrap_err();
    assert!(
        e.starts_with("line 102, column 2") && e.contains("missing=interpolate"),
        "{e}"
    );
    let opts = ReadOptions {
        missing: Missing::Interpolate,
        ..ReadOptions::default()
    };
    let got = read(&text, &opts).unwrap();
    let plain = plain();
    let z = &got.profile.tracks()[0];
    let mut lost: Vec<usize> = f.blank_rows.iter().chain(&f.nan_rows).copied().collect();
    lost.sort_unstable();
    for (k, &row) in lost.iter().enumerate() {
        let x = got.profile.start_m() + row as f64 * got.profile.spacing_m();
        assert_close(
            format!("station of row {row}"),
            x,
            f.stations_m[k],
            1e-12,
            0.0,
        );
        assert_close(
            format!("row {row}"),
            z[row],
            f.expected_elevation_m[k],
            1e-12,
            0.0,
        );
    }
    for (i, (a, b)) in z.iter().zip(&plain.profile.tracks()[0]).enumerate() {
        if !lost.contains(&i) {
            assert_eq!(a.to_bits(), b.to_bits(), "row {i} is measured");
        }
    }
    assert_eq!(got.warnings.len(), 1);
    let count = format!("{} missing values in {} gaps", lost.len(), f.gaps);
    assert!(got.warnings[0].starts_with(&count), "{:?}", got.warnings);
}

#[test]
fn gaps_over_a_metre_or_at_the_ends_are_refused_naming_the_line() {
    let opts = ReadOptions {
        missing: Missing::Interpolate,
        ..ReadOptions::default()
    };
    // Four samples at 0.25 m: 1.25 m between the measured neighbours (rows 1799 and 1804).
    const { assert!(1.25 > MAX_GAP_M) };
    let e = read(&with_gaps(&[1800, 1801, 1802, 1803], &[]), &opts).unwrap_err();
    assert!(
        e.starts_with("line 1802, column 2") && e.contains("1.25 m"),
        "{e}"
    );
    for ends in [[0], [2176]] {
        let e = read(&with_gaps(&ends, &[]), &opts).unwrap_err();
        assert!(
            e.starts_with(&format!("line {}, column 2", ends[0] + 2)),
            "{e}"
        );
    }
    // A missing station is not interpolated.
    let text = "x,z\n0,1\n,2\n0.5,3\n";
    let e = read(text, &opts).unwrap_err();
    assert!(e.starts_with("line 3, column 1"), "{e}");
}

#[test]
fn the_report_names_the_columns_of_a_table_and_not_of_a_json_body() {
    let upload = read(
        &extra_columns(),
        &ReadOptions {
            tracks: Some(parse_column_list("tracks", "left_m,right_m").unwrap()),
            ..ReadOptions::default()
        },
    )
    .unwrap();
    let (vehicle, options) = ridespec::request::AnalysisSettings::default()
        .resolve()
        .unwrap();
    let mut report = ridespec::spectral::analyze(&upload.profile, &vehicle, &options).unwrap();
    let json = serde_json::to_value(&report).unwrap();
    assert!(
        json["profile"].get("columns").is_none(),
        "{}",
        json["profile"]
    );
    report.profile.columns = Some(upload.columns);
    let json = serde_json::to_value(&report).unwrap();
    assert_eq!(
        json["profile"]["columns"],
        serde_json::json!({"station": "distance_m", "tracks": ["left_m", "right_m"]})
    );
}
