//! Known answers of the time-domain weighting and figures: ISO 8041-1 Table 8, the analogue |H|
//! of SPEC §1.7, and closed forms on a sine.

use super::metrics::{figures, running_rms_exponential, running_rms_linear};
use super::weighting::{Filter, WeightingName, MAX_SAMPLE_RATE_HZ};
use crate::close::assert_close;
use std::f64::consts::PI;

/// The test signal of ISO 8041-1:2017 5.9 Table 8: a bipolar saw-tooth of amplitude 1 m/s^2
/// and angular frequency 100 rad/s (a linear rise from 0 to 1 over half a period, a vertical fall
/// to -1, a linear rise back to 0), `cycles` whole cycles from an upward zero crossing to one,
/// in bursts starting at 1 s and every 10 s, over 60 s; `None` is the continuous signal from
/// t = 0. Sampled at `fs` (each sample the signal's value at k / fs).
fn saw_tooth(cycles: Option<u32>, fs: f64) -> Vec<f64> {
    let period = 2.0 * PI / 100.0;
    let n = (60.0 * fs).round() as usize;
    let tooth = |t: f64| {
        let phase = t / period + 0.5;
        2.0 * (phase - phase.floor()) - 1.0
    };
    (0..n)
        .map(|k| {
            let t = k as f64 / fs;
            match cycles {
                None => tooth(t),
                Some(c) => {
                    let since = (t - 1.0).rem_euclid(10.0);
                    if t >= 1.0 && since < f64::from(c) * period {
                        tooth(since)
                    } else {
                        0.0
                    }
                }
            }
        })
        .collect()
}

/// The rate the Table 8 signals are sampled at: 20 kHz, 314 samples per period, so that the
/// aliases of the saw-tooth's harmonics above the Nyquist frequency are below 1e-3 of it.
const TABLE_8_FS: f64 = 20_000.0;

#[test]
fn iso_8041_table_8_rows_are_met_within_3_percent() {
    // (weighting, cycles, rms, VDV, MTVV linear, MTVV exponential), SPEC §1.15.
    let rows = [
        (WeightingName::Wk, Some(1), 0.0299, 0.323, 0.0944, 0.0922),
        (WeightingName::Wk, Some(16), 0.115, 0.648, 0.363, 0.289),
        (WeightingName::Wk, None, 0.362, 1.15, 0.364, 0.363),
        (WeightingName::We, Some(1), 0.00342, 0.0409, 0.0108, 0.00992),
    ];
    for (w, cycles, rms, vdv, lin, exp) in rows {
        let x = saw_tooth(cycles, TABLE_8_FS);
        let mut f = Filter::new(w, TABLE_8_FS).unwrap();
        let a = f.apply(&x);
        let got = figures(&a, 1.0 / TABLE_8_FS);
        let what = |q: &str| format!("{} {cycles:?} cycles {q}", w.as_str());
        eprintln!(
            "{} {cycles:?}: rms {:.5} VDV {:.5} MTVV linear {:.5} exponential {:.5}",
            w.as_str(),
            got.weighted_rms,
            got.vdv,
            got.mtvv_linear,
            got.mtvv_exponential
        );
        assert_close(what("rms"), got.weighted_rms, rms, 0.03, 0.0);
        assert_close(what("VDV"), got.vdv, vdv, 0.03, 0.0);
        assert_close(what("MTVV linear"), got.mtvv_linear, lin, 0.03, 0.0);
        assert_close(
            what("MTVV exponential"),
            got.mtvv_exponential,
            exp,
            0.03,
            0.0,
        );
        assert_close(what("duration"), got.duration_s, 60.0, 1e-12, 0.0);
    }
}

/// Log-spaced frequencies from `lo` to `hi`.
fn frequencies(lo: f64, hi: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64))
}

#[test]
fn the_digital_filters_match_the_analogue_weightings() {
    // The largest |20 log10(|H_digital| / |H_analogue|)| (dB) allowed from 0.5 Hz to `top`
    // (`top` = 80 Hz at 1 and 10 kHz, fs / 10 below 200 Hz), with the analogue H of SPEC §1.7
    // (comfort.rs), at 400 log-spaced frequencies. These bounds are the figures measured for
    // docs/time-domain.md, rounded up.
    let cases = [
        (10_000.0, 80.0, 0.002),
        (1_000.0, 80.0, 0.13),
        (44.0, 4.4, 0.3),
    ];
    for w in WeightingName::ALL {
        let t = w.weighting();
        for (fs, top, db) in cases {
            if fs <= t.min_sample_rate_hz() {
                continue;
            }
            let f = Filter::new(w, fs).unwrap();
            assert_eq!(f.band_high_left_out(), fs <= 200.0);
            for hz in frequencies(0.5, top, 400) {
                let err = 20.0 * (f.magnitude(hz) / t.analogue_magnitude(hz)).log10();
                assert!(
                    err.abs() <= db,
                    "{} at fs {fs}: {err} dB at {hz} Hz (allowed {db})",
                    w.as_str()
                );
            }
        }
    }
    // The analogue form as written here is comfort.rs's Wk and We with K = 1, and Wb has K.
    let wk = WeightingName::Wk.weighting();
    for hz in [1.0, 3.981, 7.943, 15.85] {
        let direct = crate::spectral::comfort::WK.at(hz).norm();
        assert_close("Wk", wk.analogue_magnitude(hz), direct, 1e-15, 0.0);
        let direct = crate::spectral::comfort::WE.at(hz).norm();
        assert_close(
            "We",
            WeightingName::We.weighting().analogue_magnitude(hz),
            direct,
            1e-15,
            0.0,
        );
    }
    assert_eq!(WeightingName::Wb.weighting().gain, 1.024);
}

#[test]
fn a_filter_output_has_the_analogue_gain_on_a_sine() {
    // The steady state of the filtered sine has amplitude |H(f)|: from the record itself, not
    // from the filter's own response formula.
    let fs = 2_000.0;
    for (w, hz) in [
        (WeightingName::Wk, 5.0),
        (WeightingName::Wd, 1.0),
        (WeightingName::Wb, 20.0),
    ] {
        let n = (40.0 * fs) as usize;
        let x: Vec<f64> = (0..n)
            .map(|k| (2.0 * PI * hz * k as f64 / fs).sin())
            .collect();
        let y = Filter::new(w, fs).unwrap().apply(&x);
        // The last 10 s, a whole number of periods: RMS = |H| / sqrt 2.
        let tail = &y[n - (10.0 * fs) as usize..];
        let amp = super::metrics::rms(tail) * 2f64.sqrt();
        let want = w.weighting().analogue_magnitude(hz);
        assert_close(
            format_args!("{} at {hz} Hz", w.as_str()),
            amp,
            want,
            0.002,
            0.0,
        );
    }
}

#[test]
fn at_or_below_200_hz_the_100_hz_corner_is_left_out_and_said() {
    for fs in [44.0, 100.0, 200.0] {
        let f = Filter::new(WeightingName::Wk, fs).unwrap();
        assert!(f.band_high_left_out());
        let warning = f.warning().unwrap();
        assert!(
            warning.contains("sample_rate_hz") && warning.contains("left out"),
            "{warning}"
        );
    }
    for fs in [200.5, 1000.0] {
        let f = Filter::new(WeightingName::Wk, fs).unwrap();
        assert!(!f.band_high_left_out() && f.warning().is_none());
    }
    // Below the Nyquist frequency the left-out Hl costs at most its own gain: at 44 Hz the
    // digital filter is within 0.3 dB of the full analogue Wk up to 11 Hz (fs / 4).
    let f = Filter::new(WeightingName::Wk, 44.0).unwrap();
    for hz in frequencies(0.5, 11.0, 100) {
        let err =
            20.0 * (f.magnitude(hz) / WeightingName::Wk.weighting().analogue_magnitude(hz)).log10();
        assert!(err.abs() < 0.3, "{err} dB at {hz} Hz");
    }
}

#[test]
fn sample_rates_that_cannot_hold_a_corner_are_refused_by_name() {
    // Wk's highest corner but the band limit is 12.5 Hz: 25 Hz is refused, 25.1 Hz accepted.
    for fs in [
        25.0,
        10.0,
        0.5,
        0.0,
        -1.0,
        f64::NAN,
        f64::INFINITY,
        MAX_SAMPLE_RATE_HZ * 1.01,
    ] {
        let e = Filter::new(WeightingName::Wk, fs).unwrap_err();
        assert_eq!(e.field, "sample_rate_hz");
    }
    Filter::new(WeightingName::Wk, 25.1).unwrap();
    Filter::new(WeightingName::Wk, MAX_SAMPLE_RATE_HZ).unwrap();
    assert_eq!(WeightingName::Wb.weighting().min_sample_rate_hz(), 32.0);
    assert_eq!(
        WeightingName::BandLimiting.weighting().min_sample_rate_hz(),
        1.0
    );
    for w in WeightingName::ALL {
        assert_eq!(WeightingName::parse(w.as_str()), Some(w));
    }
    assert_eq!(WeightingName::parse("wk"), None);
}

#[test]
fn running_rms_and_vdv_meet_their_closed_forms_on_a_sine() {
    // a(t) = A sin(w t) from t = 0, sampled at 10 kHz for 20 s.
    let (amp, hz, fs, secs) = (1.7, 0.35, 10_000.0, 20.0);
    let w = 2.0 * PI * hz;
    let dt = 1.0 / fs;
    let n = (secs * fs) as usize;
    let a: Vec<f64> = (0..n).map(|k| amp * (w * k as f64 * dt).sin()).collect();
    let lin = running_rms_linear(&a, dt, 1.0);
    for k in [(2.0 * fs) as usize, (7.3 * fs) as usize, n - 1] {
        let t = k as f64 * dt;
        // (1/tau) int_{t - tau}^{t} A^2 sin^2(w s) ds, tau = 1.
        let ms = amp * amp / 2.0
            * (1.0 - ((2.0 * w * t).sin() - (2.0 * w * (t - 1.0)).sin()) / (2.0 * w));
        assert_close(
            format_args!("linear running RMS at {t} s"),
            lin[k],
            ms.sqrt(),
            2e-4,
            0.0,
        );
    }
    // Exponential, from rest: m' = (a^2 - m) / tau, tau = 1, m(0) = 0.
    let exp = running_rms_exponential(&a, dt, 1.0);
    let c = 1.0 / (1.0 + 4.0 * w * w); // 1 / (1 + (2 w tau)^2)
    let m = |t: f64| {
        let e = (-t).exp();
        let steady = |t: f64| ((2.0 * w * t).cos() + 2.0 * w * (2.0 * w * t).sin()) * c;
        amp * amp / 2.0 * ((1.0 - e) - (steady(t) - e * steady(0.0)))
    };
    for k in [(0.5 * fs) as usize, (3.3 * fs) as usize, n - 1] {
        let t = k as f64 * dt;
        assert_close(
            format_args!("exponential running RMS at {t} s"),
            exp[k],
            m(t).sqrt(),
            2e-4,
            0.0,
        );
    }
    // Figures: a_w = A / sqrt 2; VDV = A (3 T / 8)^(1/4) over whole periods (T = 20 s is 7);
    // crest factor sqrt 2; the MTVV of the steady exponential mean square is
    // A^2/2 (1 + 1/sqrt(1 + (2 w tau)^2)).
    let f = figures(&a, dt);
    assert_close("a_w", f.weighted_rms, amp / 2f64.sqrt(), 1e-9, 0.0);
    assert_close("VDV", f.vdv, amp * (3.0 * secs / 8.0).powf(0.25), 1e-9, 0.0);
    assert_close("crest", f.crest_factor.unwrap(), 2f64.sqrt(), 1e-6, 0.0);
    let mtvv_exp = (amp * amp / 2.0 * (1.0 + c.sqrt())).sqrt();
    assert_close("MTVV exponential", f.mtvv_exponential, mtvv_exp, 2e-4, 0.0);
    // Linear: the mean square over [t - 1, t] is A^2/2 (1 - cos(2 w t - w) sin(w) / w), whose
    // largest value is A^2/2 (1 + |sin w| / w).
    let mtvv_lin = (amp * amp / 2.0 * (1.0 + w.sin().abs() / w)).sqrt();
    assert_close("MTVV linear", f.mtvv_linear, mtvv_lin, 2e-4, 0.0);
    assert_close(
        "MTVV ratio",
        f.ratios.mtvv.unwrap(),
        mtvv_lin / f.weighted_rms,
        2e-4,
        0.0,
    );
    assert_close(
        "VDV ratio",
        f.ratios.vdv.unwrap(),
        (1.5f64).powf(0.25),
        1e-9,
        0.0,
    );
    assert!(f.basic_method_sufficient);
}

#[test]
fn the_basic_method_flag_follows_the_three_thresholds() {
    let dt = 0.001;
    // A lone spike in a long quiet record: crest factor sqrt(n) far above 9.
    let mut a = vec![0.0; 100_000];
    a[50_000] = 1.0;
    let f = figures(&a, dt);
    assert_close(
        "crest",
        f.crest_factor.unwrap(),
        (a.len() as f64).sqrt(),
        1e-12,
        0.0,
    );
    assert!(!f.basic_method_sufficient);
    // A constant record: crest 1, MTVV ratio 1, VDV ratio 1.
    let a = vec![0.3; 10_000];
    let f = figures(&a, dt);
    assert_close("crest", f.crest_factor.unwrap(), 1.0, 1e-12, 0.0);
    assert_close("MTVV ratio", f.ratios.mtvv.unwrap(), 1.0, 1e-12, 0.0);
    assert_close("VDV ratio", f.ratios.vdv.unwrap(), 1.0, 1e-12, 0.0);
    assert!(f.basic_method_sufficient);
    // A record of zeros has no ratio and nothing to flag.
    let f = figures(&[0.0; 100], dt);
    assert_eq!(f.crest_factor, None);
    assert!(f.basic_method_sufficient);
}
