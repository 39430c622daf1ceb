//! ERD and OpenCRG uploads through the upload reader, against independent references: the
//! measured profile's text file (read here with `str::parse`) and its published IRI, numpy's
//! reading of the CRG files and scipy's Welch PSD (tests/fixtures/crg.json, from
//! scripts/gen_crg_fixtures.py), and the handmade CRG file's values as written.

use ridespec::close::{assert_all_close, assert_close};
use ridespec::formats::upload::{read_upload, Format, ReadError, UploadOptions, UploadReader};
use ridespec::formats::UploadError;
use ridespec::spectral::{iri, psd};
use serde::Deserialize;

const LIMIT: usize = 1_000_000;

fn read(path: &str) -> Vec<u8> {
    std::fs::read(format!("{}/{path}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

/// sorel_profile_1.txt's elevations relative to the first (m), parsed here on its own.
fn sorel_relative() -> Vec<f64> {
    let text = String::from_utf8(read("examples/profiles/sorel_profile_1.txt")).unwrap();
    let z: Vec<f64> = text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.split_whitespace().nth(1).unwrap().parse().unwrap())
        .collect();
    z.iter().map(|v| v - z[0]).collect()
}

fn field_of(e: ReadError) -> String {
    match e {
        ReadError::Upload(UploadError::Invalid(i)) => i.field,
        ReadError::Profile(p) => p.field().to_string(),
        other => panic!("not an invalid input: {other:?}"),
    }
}

fn upload(
    bytes: &[u8],
    options: &UploadOptions,
) -> Result<ridespec::formats::upload::Upload, ReadError> {
    read_upload(bytes, options, LIMIT)
}

/// Published: the IRI of sorel_profile_1 is 3.3355 m/km (tests/fixtures/README.md's source).
const SOREL_IRI: f64 = 3.3355;

#[test]
fn erd_in_mm_is_the_text_profile_and_gives_its_published_iri() {
    let u = upload(
        &read("tests/fixtures/sorel_profile_1_mm.erd"),
        &UploadOptions::default(),
    )
    .unwrap();
    assert_eq!(u.format, Format::Erd);
    let p = &u.profile;
    assert_eq!(
        (p.tracks().len(), p.samples(), p.spacing_m(), p.start_m()),
        (1, 2177, 0.25, 0.0)
    );
    // mm to m; the reference's first difference is exact, later ones carry its 1e-13 m rounding.
    assert_all_close("elevation", &p.tracks()[0], &sorel_relative(), 1e-9, 1e-15);
    let got = iri::track_iri(&p.tracks()[0], p.spacing_m(), 0.0, 100.0)
        .unwrap()
        .m_per_km;
    assert_close("IRI", got, SOREL_IRI, 0.0, 5e-5);
}

#[test]
fn erd_in_inches_and_feet_gives_the_metric_answer() {
    let u = upload(
        &read("tests/fixtures/sorel_profile_1_two_tracks_in_ft.erd"),
        &UploadOptions::default(),
    )
    .unwrap();
    let p = &u.profile;
    assert_eq!((p.tracks().len(), p.samples()), (2, 2177));
    assert_eq!(p.tracks()[0], p.tracks()[1]);
    // 0.82020997 ft, 0.3048 m each: 0.249999998856 m, 4.6e-9 below 0.25.
    assert_close("spacing", p.spacing_m(), 0.249_999_998_856, 1e-15, 0.0);
    // The file holds inches to 6 decimals: the text profile so rounded, converted back, to 1e-9;
    // and within half a unit of the 6th decimal (1.27e-8 m) of the text profile itself.
    let reference = sorel_relative();
    let rounded: Vec<f64> = reference
        .iter()
        .map(|z| (z / 0.0254 * 1e6).round() / 1e6 * 0.0254)
        .collect();
    assert_all_close("elevation", &p.tracks()[0], &rounded, 1e-9, 1e-15);
    assert_all_close(
        "elevation",
        &p.tracks()[0],
        &reference,
        0.0,
        0.5e-6 * 0.0254 + 1e-15,
    );
    let got = iri::track_iri(&p.tracks()[0], p.spacing_m(), 0.0, 100.0)
        .unwrap()
        .m_per_km;
    assert_close("IRI", got, SOREL_IRI, 0.0, 5e-5);
    // Against the mm file's IRI: the spacing 4.6e-9 short and the inch rounding move it by
    // about 1.5e-7 relative, not more than 3e-7.
    let mm = upload(
        &read("tests/fixtures/sorel_profile_1_mm.erd"),
        &UploadOptions::default(),
    )
    .unwrap();
    let metric = iri::track_iri(&mm.profile.tracks()[0], 0.25, 0.0, 100.0)
        .unwrap()
        .m_per_km;
    assert_close("IRI against the mm file", got, metric, 3e-7, 0.0);
}

#[derive(Deserialize)]
struct Crg {
    belgian_block: Belgian,
    handmade_straight: Handmade,
}

#[derive(Deserialize)]
struct Belgian {
    rows: usize,
    start_u_m: f64,
    spacing_m: f64,
    v0_elevations_m: Vec<f64>,
    v0p5_elevations_m: Vec<f64>,
    v_minus_1p54_elevations_m: Vec<Option<f64>>,
    nperseg: usize,
    spatial_frequency_cpm: Vec<f64>,
    gd_m3: Vec<f64>,
}

#[derive(Deserialize)]
struct Handmade {
    spacing_m: f64,
    sections: Vec<Vec<Option<f64>>>,
}

fn crg_fixture() -> Crg {
    serde_json::from_slice(&read("tests/fixtures/crg.json")).unwrap()
}

fn at(v: &[f64]) -> UploadOptions {
    UploadOptions {
        crg_v_m: Some(v.to_vec()),
        ..UploadOptions::default()
    }
}

#[test]
fn belgian_block_centre_section_psd_equals_scipy() {
    let f = crg_fixture().belgian_block;
    let bytes = read("tests/fixtures/belgian_block.crg");
    let u = upload(&bytes, &UploadOptions::default()).unwrap();
    assert_eq!(u.format, Format::OpenCrg);
    assert!(u.warnings.is_empty(), "{:?}", u.warnings);
    let p = &u.profile;
    assert_eq!((p.samples(), p.tracks().len()), (f.rows, 1));
    assert_close("spacing", p.spacing_m(), f.spacing_m, 1e-15, 0.0);
    assert_close("start", p.start_m(), f.start_u_m, 1e-15, 0.0);
    // float32 to float64 is exact: numpy's values (to the ulp serde_json reads decimals within).
    assert_all_close("v = 0", &p.tracks()[0], &f.v0_elevations_m, 1e-15, 0.0);
    assert_eq!(
        psd::default_segment_samples(p.samples(), p.spacing_m()),
        f.nperseg
    );
    let w = psd::welch(&p.tracks()[0], p.spacing_m(), f.nperseg);
    let (freq, gd) = (w.spatial_frequency_cpm, w.gd_m3);
    assert_all_close("frequency", &freq, &f.spatial_frequency_cpm, 1e-12, 0.0);
    let peak = f.gd_m3.iter().copied().fold(0.0, f64::max);
    assert_all_close("G_d", &gd, &f.gd_m3, 1e-9, 1e-12 * 1e-9 * peak);
    // A position on a section is that section, whatever else is asked.
    let u = upload(&bytes, &at(&[0.5, 0.0])).unwrap();
    assert_all_close(
        "v = 0.5",
        &u.profile.tracks()[0],
        &f.v0p5_elevations_m,
        1e-15,
        0.0,
    );
    assert_all_close(
        "v = 0",
        &u.profile.tracks()[1],
        &f.v0_elevations_m,
        1e-15,
        0.0,
    );
}

#[test]
fn belgian_block_sections_with_nan_ends_are_trimmed_with_a_warning() {
    let f = crg_fixture().belgian_block;
    let bytes = read("tests/fixtures/belgian_block.crg");
    let u = upload(&bytes, &at(&[-1.54, 0.0])).unwrap();
    let first = f
        .v_minus_1p54_elevations_m
        .iter()
        .position(Option::is_some)
        .unwrap();
    let edge: Vec<f64> = f.v_minus_1p54_elevations_m[first..]
        .iter()
        .map(|v| v.unwrap())
        .collect();
    assert_all_close("v = -1.54", &u.profile.tracks()[0], &edge, 1e-15, 0.0);
    assert_all_close(
        "v = 0",
        &u.profile.tracks()[1],
        &f.v0_elevations_m[first..],
        1e-15,
        0.0,
    );
    assert_close(
        "start",
        u.profile.start_m(),
        f.start_u_m + first as f64 * f.spacing_m,
        1e-12,
        0.0,
    );
    assert_eq!(u.warnings.len(), 1, "{:?}", u.warnings);
    assert!(u.warnings[0].contains("trimmed"), "{}", u.warnings[0]);
    // v = -1.38 m has NaN between finite values; -1.7 m none at all; 1.8 m is off the surface.
    for (v, what) in [
        (-1.38, "between finite"),
        (-1.7, "every value is NaN"),
        (1.8, "within the long sections"),
    ] {
        let e = upload(&bytes, &at(&[0.0, v])).unwrap_err();
        let ReadError::Upload(UploadError::Invalid(i)) = e else {
            panic!("{e:?}")
        };
        assert_eq!(i.field, "crg_v_m[1]", "{v}");
        assert!(i.message.contains(what), "{v}: {}", i.message);
    }
}

#[test]
fn handmade_crg_reads_as_written_and_interpolates_linearly_between_sections() {
    let f = crg_fixture().handmade_straight;
    let bytes = read("tests/fixtures/handmade_straight.crg");
    let column = |k: usize| -> Vec<f64> { f.sections[k].iter().map(|v| v.unwrap()).collect() };
    // Default: the section nearest v = 0, the 4th; written by hand in the file, e.g. row 2 is 0.0111111.
    let u = upload(&bytes, &UploadOptions::default()).unwrap();
    assert_eq!(u.profile.tracks()[0], column(3));
    assert_eq!(u.profile.tracks()[0][1], 0.0111111);
    assert_eq!(
        (u.profile.spacing_m(), u.profile.samples()),
        (f.spacing_m, 23)
    );
    // Between v = 0 and v = 0.5, a quarter of the way: 3/4 of one, 1/4 of the other.
    let u = upload(&bytes, &at(&[0.125])).unwrap();
    let want: Vec<f64> = column(3)
        .iter()
        .zip(column(4))
        .map(|(a, b)| 0.75 * a + 0.25 * b)
        .collect();
    assert_all_close("interpolated", &u.profile.tracks()[0], &want, 1e-15, 1e-17);
    // v = -1.25 m leans on v = -1.5 m, whose rows 8 and 9 (u = 7, 8 m) are `*missing*`.
    let e = upload(&bytes, &at(&[-1.25])).unwrap_err();
    let ReadError::Upload(UploadError::Invalid(i)) = e else {
        panic!("{e:?}")
    };
    assert_eq!(
        (i.field.as_str(), i.value.as_str()),
        ("crg_v_m[0]", "-1.25 m")
    );
    assert!(i.message.contains("u = 7 m"), "{}", i.message);
    for bad in [vec![], vec![f64::NAN], vec![0.0; 17]] {
        assert!(field_of(upload(&bytes, &at(&bad)).unwrap_err()).starts_with("crg_v_m"));
    }
}

#[test]
fn the_content_decides_the_format_in_any_chunking() {
    let erd = read("tests/fixtures/sorel_profile_1_mm.erd");
    let crg = read("tests/fixtures/handmade_straight.crg");
    let text = read("examples/profiles/sorel_profile_1.txt");
    let bom_erd = [b"\xEF\xBB\xBF\n".as_slice(), &erd].concat();
    for (bytes, format) in [
        (&erd, Format::Erd),
        (&bom_erd, Format::Erd),
        (&crg, Format::OpenCrg),
        (&text, Format::Text),
    ] {
        let whole = upload(bytes, &UploadOptions::default()).unwrap();
        assert_eq!(whole.format, format);
        for size in [1, 2, 7, 4096] {
            let mut r = UploadReader::new(LIMIT);
            for chunk in bytes.chunks(size) {
                r.feed(chunk).unwrap();
            }
            assert_eq!(r.finish().unwrap(), whole, "chunks of {size}");
        }
    }
}

#[test]
fn malformed_erd_is_refused_naming_the_line() {
    let good = String::from_utf8(read("tests/fixtures/sorel_profile_1_mm.erd")).unwrap();
    let lines: Vec<&str> = good.lines().collect();
    let join = |v: &[&str]| v.join("\n");
    let cases: Vec<(String, &str)> = vec![
        // Header cut before END.
        (join(&lines[..4]), "line 5"),
        // Line 2 without the spacing, with a word, with a zero count.
        (
            good.replacen("     -1,      1,      5,   0.25000000,     -1,", "", 1),
            "line 2",
        ),
        (good.replacen("   2177,", "   many,", 1), "line 2, field 2"),
        (
            good.replacen("      1,   2177,", "      0,   2177,", 1),
            "line 2, field 1",
        ),
        // Fewer rows than declared (the last one gone), more rows, a row of two values.
        (join(&lines[..lines.len() - 1]), "line 2183"),
        (format!("{good}1.0\n"), "line 2184"),
        (
            good.replacen("   -3.300000\n", "   -3.300000 1.0\n", 1),
            "line 8",
        ),
        (
            good.replacen("   -3.300000\n", "   -3.3x\n", 1),
            "line 8, column 1",
        ),
        (
            good.replacen("UNITSNAMmm", "UNITSNAMyd", 1),
            "line 4 (UNITSNAM)",
        ),
    ];
    for (text, field) in cases {
        let e = upload(text.as_bytes(), &UploadOptions::default()).unwrap_err();
        assert_eq!(field_of(e), field, "{}", &text[..80.min(text.len())]);
    }
    let over = good.replacen("   2177,", "   9999,", 1);
    assert_eq!(
        read_upload(over.as_bytes(), &UploadOptions::default(), 5000).unwrap_err(),
        ReadError::Upload(UploadError::TooManySamples { limit: 5000 })
    );
}

#[test]
fn malformed_crg_is_refused_naming_the_line_or_the_data() {
    let bin = read("tests/fixtures/belgian_block.crg");
    let sep = bin.windows(5).position(|w| w == b"\n$$$$").unwrap();
    // The header without its $$$$ line; the data 4 bytes short, 80 bytes long.
    assert!(
        field_of(upload(&bin[..sep], &UploadOptions::default()).unwrap_err()).starts_with("line ")
    );
    let short = &bin[..bin.len() - 72 - 4];
    assert!(
        field_of(upload(short, &UploadOptions::default()).unwrap_err()).contains("binary data")
    );
    let long = [bin.as_slice(), &[0u8; 80]].concat();
    assert!(
        field_of(upload(&long, &UploadOptions::default()).unwrap_err()).contains("binary data")
    );
    assert_eq!(
        read_upload(&bin, &UploadOptions::default(), 1000).unwrap_err(),
        ReadError::Upload(UploadError::TooManySamples { limit: 1000 })
    );
    let text = String::from_utf8(read("tests/fixtures/handmade_straight.crg")).unwrap();
    let cases = [
        // One row short of u = 0..22 m, a cell that is no number, a row of 8 values, no format.
        (
            text.replacen(
                " 0.0000000 0.0000000 0.0000000 0.0000000 0.0000000 0.0000000 0.0000000\n",
                "",
                1,
            ),
            "line",
        ),
        (
            text.replacen(
                " 0.0111111 0.0000000 0.0000000 0.0111111",
                " 0.0111111 0.00x0000 0.0000000 0.0111111",
                1,
            ),
            "line 82, column 2",
        ),
        (
            text.replacen(
                "REFERENCE_LINE_END_U     = 22.0",
                "REFERENCE_LINE_END_U     = 23.0",
                1,
            ),
            "line",
        ),
        (text.replacen("#:LRFI", "", 1), "line"),
        (
            text.replacen("D:long section 7,m", "D:long section 9,m", 1),
            "$KD_DEFINITION",
        ),
        (
            text.replacen(
                "LONG_SECTION_V_LEFT      = 1.50",
                "LONG_SECTION_V_LEFT      = 2.50",
                1,
            ),
            "$ROAD_CRG.long_section_v_left",
        ),
    ];
    for (t, field) in cases {
        let got = field_of(upload(t.as_bytes(), &UploadOptions::default()).unwrap_err());
        assert!(got.starts_with(field), "{got} vs {field}");
    }
}

/// The options of delimited text (`station`, `tracks`, `decimal`, `delimiter`, `missing`) are
/// refused, naming the option, for files that name their own channels rather than silently
/// ignored; without them both files read.
#[test]
fn text_options_beside_an_erd_or_crg_file_are_refused_naming_the_option() {
    use ridespec::formats::{ColumnRef, Missing, ReadOptions};
    let cases: [(&str, ReadOptions); 3] = [
        (
            "tracks",
            ReadOptions {
                tracks: Some(vec![ColumnRef::Index(2)]),
                ..ReadOptions::default()
            },
        ),
        (
            "station",
            ReadOptions {
                station: Some(ColumnRef::Index(1)),
                ..ReadOptions::default()
            },
        ),
        (
            "missing",
            ReadOptions {
                missing: Missing::Interpolate,
                ..ReadOptions::default()
            },
        ),
    ];
    for file in [
        "tests/fixtures/sorel_profile_1_mm.erd",
        "tests/fixtures/handmade_straight.crg",
    ] {
        let bytes = read(file);
        assert!(upload(&bytes, &UploadOptions::default()).is_ok(), "{file}");
        for (field, read) in &cases {
            let options = UploadOptions {
                read: read.clone(),
                ..UploadOptions::default()
            };
            assert_eq!(
                field_of(upload(&bytes, &options).unwrap_err()),
                *field,
                "{file}"
            );
        }
    }
}
