//! Tests of src/spectral/profile.rs.

use super::*;
use crate::close::assert_close;

#[test]
fn irregular_stations_are_interpolated_linearly() {
    // z = 2 x + 1 is reproduced exactly by linear interpolation at any station.
    let s = [0.0, 0.1, 0.35, 0.4, 0.9, 1.0];
    let z: Vec<f64> = s.iter().map(|x| 2.0 * x + 1.0).collect();
    let p = Profile::from_stations(&s, vec![z], Some(0.25), Units::M, 5).unwrap();
    assert!(p.resampled());
    assert_eq!(p.samples(), 5);
    for (i, v) in p.tracks()[0].iter().enumerate() {
        assert_close(
            format_args!("sample {i}"),
            *v,
            2.0 * 0.25 * i as f64 + 1.0,
            0.0,
            1e-12,
        );
    }
}

#[test]
fn median_of_even_and_odd_counts() {
    assert_eq!(median_spacing(&[0.0, 1.0, 3.0, 6.0]), 2.0);
    assert_eq!(median_spacing(&[0.0, 1.0, 3.0, 6.0, 10.0]), 2.5);
}

#[test]
fn rejections_name_the_field() {
    let e = Profile::uniform(vec![vec![0.0, f64::NAN]], 0.25, 0.0, Units::M).unwrap_err();
    assert_eq!(e.field, "profile.elevations[1]");
    let e = Profile::uniform(vec![vec![0.0, 1.0]], -0.25, 0.0, Units::M).unwrap_err();
    assert_eq!(e.field, "profile.spacing_m");
    // A station out of order, or (before the order is looked at) not a coordinate, is named by
    // its index.
    for (bad, why) in [
        (1.0, "must increase strictly"),
        (f64::NAN, "must be a finite number"),
        (2e9, "must be from"),
    ] {
        let e = Profile::from_stations(
            &[0.0, 1.0, bad, 0.5],
            vec![vec![0.0; 4]],
            None,
            Units::M,
            usize::MAX,
        )
        .unwrap_err();
        assert_eq!(e.field(), "profile.stations_m[2]");
        assert!(e.to_string().contains(why), "{e}");
    }
}

#[test]
fn resampling_is_held_to_the_callers_limit_per_track() {
    let s = [0.0, 0.1, 0.35, 0.4, 0.9, 1.0];
    let z = || vec![0.0; s.len()];
    // 1 m at 0.25 m is 5 samples a track: at the limit, taken; one over it, refused.
    let p = Profile::from_stations(&s, vec![z(), z(), z()], Some(0.25), Units::M, 5).unwrap();
    assert_eq!(p.samples(), 5);
    let e = Profile::from_stations(&s, vec![z(), z(), z()], Some(0.25), Units::M, 4).unwrap_err();
    assert_eq!(
        e,
        ProfileError::TooManySamples(TooManySamples {
            field: "profile.spacing_m".into(),
            spacing_m: 0.25,
            median: false,
            span_m: 1.0,
            samples: 5.0,
            limit: 4,
        })
    );
    assert_eq!(
        e.to_string(),
        "profile.spacing_m: resampling 1 m at 0.25 m makes 5 samples per track, at most 4"
    );
    // At the median spacing, and far beyond any usize.
    let e = Profile::from_stations(
        &[0.0, 1e-300, 2e-300, 1.0],
        vec![vec![0.0; 4]],
        None,
        Units::M,
        100,
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "profile.spacing_m: resampling 1 m at 1e-300 m (the stations' median spacing) makes \
             1.000e300 samples per track, at most 100"
    );
    // Stations taken as they are make no new samples: no limit applies.
    let uniform = [0.0, 1.0, 2.0, 3.0];
    assert!(Profile::from_stations(&uniform, vec![vec![0.0; 4]], None, Units::M, 2).is_ok());
}

#[test]
fn resampling_is_held_to_max_resampled_samples_in_all_tracks_whatever_the_limit() {
    // 15 tracks of 2 M samples: each under any per-track limit, 30 M together.
    let s = [0.0, 1e-3, 2e-3, 1999.999];
    let tracks = vec![vec![0.0; 4]; 15];
    let e = Profile::from_stations(&s, tracks, None, Units::M, usize::MAX).unwrap_err();
    assert!(
        matches!(e, ProfileError::Invalid(ref i) if i.field == "profile.spacing_m"),
        "{e}"
    );
}
