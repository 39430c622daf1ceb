//! One measured acceleration record, or several axes of one, through the weighting and the
//! ISO 2631-1 figures: what `POST /v1/vibration` and `ridespec vibration` answer.
//!
//! Several translational axes give the vibration total value of ISO 2631-1 8.2 (comfort, eq. 9)
//! a_v = sqrt(k_x^2 a_wx^2 + k_y^2 a_wy^2 + k_z^2 a_wz^2), with the multiplying factors of
//! Table 1 for a seated person's seat surface, comfort: k_x = k_y = k_z = 1, weightings Wd, Wd,
//! Wk ([`DEFAULT_AXES`]); a request may name other factors (ISO 2631-1 7.2.3 for health uses
//! 1.4, 1.4, 1). The comfort reactions are those of Annex C for a_v (a single translational
//! record: k a_w); none for a rotational record, whose unit is not the Annex's.

use super::metrics::{self, figures, Ratios, RUNNING_RMS_TAU_S};
use super::weighting::{Filter, WeightingName};
use crate::spectral::comfort::{reactions, ComfortReaction};
use crate::spectral::InvalidInput;
use serde::Serialize;
use std::collections::BTreeMap;
use utoipa::ToSchema;

/// Most samples in a record (per axis): an hour at 1 kHz fits.
pub const MAX_RECORD_SAMPLES: usize = 4_000_000;
/// Largest accepted magnitude of a sample (m/s^2 or rad/s^2): 10^5 g, far beyond any vehicle or
/// seat record, and small enough that a_w^4 summed over [`MAX_RECORD_SAMPLES`] stays finite.
pub const MAX_ACCELERATION: f64 = 1e6;
/// Fewest samples in a record.
pub const MIN_RECORD_SAMPLES: usize = 2;
/// Largest accepted multiplying factor k of an axis (ISO 2631-1 uses 0.2 to 1.4).
pub const MAX_AXIS_FACTOR: f64 = 100.0;

/// A translational axis of ISO 2631-1 Figure 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, ToSchema)]
#[serde(rename_all = "lowercase")]
pub enum Axis {
    X,
    Y,
    Z,
}

impl Axis {
    /// The axis's name (`x`, `y`, `z`).
    pub fn as_str(self) -> &'static str {
        match self {
            Axis::X => "x",
            Axis::Y => "y",
            Axis::Z => "z",
        }
    }

    /// `x`, `y` or `z` (any case, trimmed).
    pub fn parse(s: &str) -> Option<Self> {
        match s.trim().to_ascii_lowercase().as_str() {
            "x" => Some(Axis::X),
            "y" => Some(Axis::Y),
            "z" => Some(Axis::Z),
            _ => None,
        }
    }
}

/// ISO 2631-1 Table 1, seated, seat surface, comfort (8.2): each axis's weighting and factor k.
pub const DEFAULT_AXES: [(Axis, WeightingName, f64); 3] = [
    (Axis::X, WeightingName::Wd, 1.0),
    (Axis::Y, WeightingName::Wd, 1.0),
    (Axis::Z, WeightingName::Wk, 1.0),
];

/// What a record holds.
#[derive(Debug, Clone, PartialEq)]
pub enum Samples {
    /// One acceleration (m/s^2), weighted by `weighting`.
    Translational(Vec<f64>),
    /// One angular acceleration (rad/s^2), weighted by `weighting`.
    Rotational(Vec<f64>),
    /// Several translational axes (m/s^2), each with its factor k; weighted as [`DEFAULT_AXES`].
    Axes(Vec<(Axis, f64, Vec<f64>)>),
}

/// A record as a request gives it (checked by [`evaluate`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Samples per second (Hz).
    pub sample_rate_hz: f64,
    /// The weighting of a single record (ignored for axes).
    pub weighting: WeightingName,
    pub samples: Samples,
    /// The field that names the samples in errors (`acceleration_m_s2`, ...).
    pub field: String,
}

/// The figures of one weighted record (every acceleration in the record's unit: m/s^2, or
/// rad/s^2 for a rotational one; VDV in m/s^1.75 or rad/s^1.75).
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct RecordFigures {
    /// The weighting applied.
    #[schema(value_type = String, example = "Wk")]
    pub weighting: &'static str,
    /// RMS of the record as given (unweighted).
    pub rms: f64,
    /// a_w: RMS of the weighted record (ISO 2631-1 6.4.2).
    pub weighted_rms: f64,
    /// Largest linear running RMS, tau = 1 s (ISO 2631-1 6.3.2 eq. 2).
    pub mtvv_linear: f64,
    /// Largest exponential running RMS, tau = 1 s (ISO 2631-1 6.3.2 eq. 3).
    pub mtvv_exponential: f64,
    /// Vibration dose value (int a_w^4 dt)^(1/4) (ISO 2631-1 6.3.3 eq. 4).
    pub vdv: f64,
    /// Largest |a_w|.
    pub peak: f64,
    /// max |a_w| / a_w (ISO 2631-1 6.2.2); null for a record whose a_w is zero.
    pub crest_factor: Option<f64>,
    /// MTVV (linear) / a_w and VDV / (a_w T^(1/4)) (ISO 2631-1 6.3.3).
    pub ratios: Ratios,
    /// Crest factor <= 9, MTVV / a_w <= 1.5 and VDV / (a_w T^(1/4)) <= 1.75 (ISO 2631-1 6.2.2,
    /// 6.3.3): the basic (RMS) method describes the record.
    pub basic_method_sufficient: bool,
}

/// One axis of a several-axis record.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct AxisFigures {
    /// The multiplying factor k of the vibration total value.
    pub factor: f64,
    #[serde(flatten)]
    pub figures: RecordFigures,
}

/// The answer for a record (its OpenAPI schema is written out in `src/http/vibration.rs` as the
/// two forms it takes, one record or several axes, which a test holds to this serialisation).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VibrationReport {
    /// Samples per second (Hz).
    pub sample_rate_hz: f64,
    /// Samples per axis.
    pub samples: usize,
    /// T = samples / sample_rate_hz (s).
    pub duration_s: f64,
    /// The running RMS integration time (s).
    pub running_rms_tau_s: f64,
    /// `m/s^2`, or `rad/s^2` for a rotational record.
    pub unit: &'static str,
    /// The figures of a single record (absent for several axes).
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub record: Option<RecordFigures>,
    /// The figures per axis (several axes only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub axes: Option<BTreeMap<Axis, AxisFigures>>,
    /// a_v = sqrt(sum k^2 a_w^2) over the axes (ISO 2631-1 8.2 eq. 9; m/s^2); for one
    /// translational record a_w itself; absent for a rotational record.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vibration_total_value_m_s2: Option<f64>,
    /// Every ISO 2631-1 Annex C reaction whose range holds a_v, mildest first (empty for a
    /// rotational record).
    pub reactions: Vec<ComfortReaction>,
    /// What the figures should be read with (a 100 Hz corner left out, say).
    pub warnings: Vec<String>,
}

fn check_samples(field: &str, x: &[f64]) -> Result<(), InvalidInput> {
    if x.len() < MIN_RECORD_SAMPLES {
        return Err(InvalidInput::new(
            field,
            format!("{} samples", x.len()),
            format!("must hold at least {MIN_RECORD_SAMPLES} samples"),
        ));
    }
    if x.len() > MAX_RECORD_SAMPLES {
        return Err(InvalidInput::new(
            field,
            format!("{} samples", x.len()),
            format!("must hold at most {MAX_RECORD_SAMPLES} samples"),
        ));
    }
    if let Some(i) = x.iter().position(|v| !v.is_finite()) {
        return Err(InvalidInput::new(
            format!("{field}[{i}]"),
            x[i],
            "must be a finite number",
        ));
    }
    if let Some(i) = x.iter().position(|v| v.abs() > MAX_ACCELERATION) {
        return Err(InvalidInput::new(
            format!("{field}[{i}]"),
            x[i],
            format!("must be within {MAX_ACCELERATION:e} in magnitude"),
        ));
    }
    Ok(())
}

fn one(
    weighting: WeightingName,
    fs: f64,
    x: &[f64],
    warnings: &mut Vec<String>,
) -> Result<RecordFigures, InvalidInput> {
    let mut filter = Filter::new(weighting, fs)?;
    if let Some(w) = filter.warning() {
        if !warnings.contains(&w) {
            warnings.push(w);
        }
    }
    let a_w = filter.apply(x);
    let f = figures(&a_w, 1.0 / fs);
    Ok(RecordFigures {
        weighting: weighting.as_str(),
        rms: metrics::rms(x),
        weighted_rms: f.weighted_rms,
        mtvv_linear: f.mtvv_linear,
        mtvv_exponential: f.mtvv_exponential,
        vdv: f.vdv,
        peak: f.peak,
        crest_factor: f.crest_factor,
        ratios: f.ratios,
        basic_method_sufficient: f.basic_method_sufficient,
    })
}

/// The figures of `record`.
///
/// # Errors
/// The samples' field when a record has fewer than [`MIN_RECORD_SAMPLES`] or more than
/// [`MAX_RECORD_SAMPLES`] samples or a non-finite one; `axes` when several axes differ in length
/// or none is given; `factors.<axis>` for a factor that is not finite, negative or over
/// [`MAX_AXIS_FACTOR`]; `sample_rate_hz` as [`Filter::new`] refuses it.
pub fn evaluate(record: &Record) -> Result<VibrationReport, InvalidInput> {
    let fs = record.sample_rate_hz;
    let mut warnings = Vec::new();
    let (samples, unit, single, axes, a_v) = match &record.samples {
        Samples::Translational(x) | Samples::Rotational(x) => {
            check_samples(&record.field, x)?;
            let f = one(record.weighting, fs, x, &mut warnings)?;
            let rotational = matches!(record.samples, Samples::Rotational(_));
            let a_v = (!rotational).then_some(f.weighted_rms);
            let unit = if rotational { "rad/s^2" } else { "m/s^2" };
            (x.len(), unit, Some(f), None, a_v)
        }
        Samples::Axes(list) => {
            let Some((_, _, first)) = list.first() else {
                return Err(InvalidInput::new("axes", "none", "must name x, y or z"));
            };
            let n = first.len();
            let mut out = BTreeMap::new();
            let mut sum = 0.0;
            for (axis, k, x) in list {
                let field = format!("{}.{}", record.field, axis.as_str());
                check_samples(&field, x)?;
                if x.len() != n {
                    return Err(InvalidInput::new(
                        field,
                        format!("{} samples", x.len()),
                        format!("must hold as many samples as the first axis ({n})"),
                    ));
                }
                if !k.is_finite() || *k < 0.0 || *k > MAX_AXIS_FACTOR {
                    return Err(InvalidInput::new(
                        format!("factors.{}", axis.as_str()),
                        k,
                        format!("must be a number from 0 to {MAX_AXIS_FACTOR}"),
                    ));
                }
                let weighting = DEFAULT_AXES
                    .iter()
                    .find(|(a, _, _)| a == axis)
                    .map_or(WeightingName::Wk, |d| d.1);
                let f = one(weighting, fs, x, &mut warnings)?;
                sum += (k * f.weighted_rms).powi(2);
                if out
                    .insert(
                        *axis,
                        AxisFigures {
                            factor: *k,
                            figures: f,
                        },
                    )
                    .is_some()
                {
                    return Err(InvalidInput::new(
                        format!("{}.{}", record.field, axis.as_str()),
                        axis.as_str(),
                        "is given twice",
                    ));
                }
            }
            (n, "m/s^2", None, Some(out), Some(sum.sqrt()))
        }
    };
    Ok(VibrationReport {
        sample_rate_hz: fs,
        samples,
        duration_s: samples as f64 / fs,
        running_rms_tau_s: RUNNING_RMS_TAU_S,
        unit,
        record: single,
        axes,
        vibration_total_value_m_s2: a_v,
        reactions: a_v.map(reactions).unwrap_or_default(),
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::close::assert_close;
    use std::f64::consts::PI;

    fn sine(hz: f64, amp: f64, fs: f64, secs: f64) -> Vec<f64> {
        (0..(fs * secs) as usize)
            .map(|k| amp * (2.0 * PI * hz * k as f64 / fs).sin())
            .collect()
    }

    #[test]
    fn three_axes_give_the_vibration_total_value_with_their_factors() {
        // Sines well inside each weighting's flat part: a_w = |W(f)| A / sqrt 2 (from the
        // analogue |W| of SPEC §1.7) within the transient of the first seconds.
        let fs = 1000.0;
        let (x, y, z) = (
            sine(1.0, 1.0, fs, 60.0),
            sine(1.5, 0.5, fs, 60.0),
            sine(6.0, 2.0, fs, 60.0),
        );
        let rec = Record {
            sample_rate_hz: fs,
            weighting: WeightingName::Wk,
            samples: Samples::Axes(vec![
                (Axis::X, 1.4, x),
                (Axis::Y, 1.4, y),
                (Axis::Z, 1.0, z),
            ]),
            field: "axes".into(),
        };
        let r = evaluate(&rec).unwrap();
        let aw = |w: WeightingName, hz: f64, amp: f64| {
            w.weighting().analogue_magnitude(hz) * amp / 2f64.sqrt()
        };
        let (ax, ay, az) = (
            aw(WeightingName::Wd, 1.0, 1.0),
            aw(WeightingName::Wd, 1.5, 0.5),
            aw(WeightingName::Wk, 6.0, 2.0),
        );
        let axes = r.axes.as_ref().unwrap();
        assert_close("a_wx", axes[&Axis::X].figures.weighted_rms, ax, 0.01, 0.0);
        assert_close("a_wz", axes[&Axis::Z].figures.weighted_rms, az, 0.01, 0.0);
        let a_v = ((1.4 * ax).powi(2) + (1.4 * ay).powi(2) + az.powi(2)).sqrt();
        assert_close("a_v", r.vibration_total_value_m_s2.unwrap(), a_v, 0.01, 0.0);
        assert_eq!(
            r.reactions,
            reactions(r.vibration_total_value_m_s2.unwrap())
        );
        assert_eq!(axes[&Axis::X].figures.weighting, "Wd");
        assert_eq!(r.samples, 60_000);
        assert_close("T", r.duration_s, 60.0, 1e-12, 0.0);
        assert!(r.warnings.is_empty());
    }

    #[test]
    fn limits_are_refused_by_field() {
        let rec = |x: Vec<f64>, fs: f64| Record {
            sample_rate_hz: fs,
            weighting: WeightingName::Wk,
            samples: Samples::Translational(x),
            field: "acceleration_m_s2".into(),
        };
        let e = evaluate(&rec(vec![1.0], 1000.0)).unwrap_err();
        assert_eq!(e.field, "acceleration_m_s2");
        let e = evaluate(&rec(vec![0.0; MAX_RECORD_SAMPLES + 1], 1000.0)).unwrap_err();
        assert_eq!(e.field, "acceleration_m_s2");
        let e = evaluate(&rec(vec![0.0, f64::NAN, 1.0], 1000.0)).unwrap_err();
        assert_eq!(e.field, "acceleration_m_s2[1]");
        // The largest magnitude is accepted, the next float above it is not (a^4 of 10^5 g
        // summed over the longest record is still finite).
        let big = MAX_ACCELERATION;
        let r = evaluate(&rec(vec![0.0, -big, big, 0.0], 1000.0)).unwrap();
        let f = r.record.as_ref().unwrap();
        assert!(f.vdv.is_finite() && f.weighted_rms.is_finite() && f.mtvv_linear.is_finite());
        let e = evaluate(&rec(
            vec![0.0, 0.0, f64::from_bits(big.to_bits() + 1)],
            1000.0,
        ))
        .unwrap_err();
        assert_eq!(e.field, "acceleration_m_s2[2]");
        let e = evaluate(&rec(vec![0.0; 10], 20.0)).unwrap_err();
        assert_eq!(e.field, "sample_rate_hz");
        // At 100 Hz: figures, and the warning that the 100 Hz corner was left out.
        let r = evaluate(&rec(sine(2.0, 1.0, 100.0, 10.0), 100.0)).unwrap();
        assert_eq!(r.warnings.len(), 1);
        let axes = |k: f64, n2: usize| Record {
            sample_rate_hz: 500.0,
            weighting: WeightingName::Wk,
            samples: Samples::Axes(vec![
                (Axis::X, 1.0, vec![0.0; 10]),
                (Axis::Z, k, vec![0.0; n2]),
            ]),
            field: "axes".into(),
        };
        assert_eq!(evaluate(&axes(1.0, 9)).unwrap_err().field, "axes.z");
        assert_eq!(evaluate(&axes(-1.0, 10)).unwrap_err().field, "factors.z");
        assert_eq!(
            evaluate(&axes(f64::NAN, 10)).unwrap_err().field,
            "factors.z"
        );
        let rot = Record {
            sample_rate_hz: 500.0,
            weighting: WeightingName::We,
            samples: Samples::Rotational(sine(1.0, 1.0, 500.0, 5.0)),
            field: "angular_acceleration_rad_s2".into(),
        };
        let r = evaluate(&rot).unwrap();
        assert_eq!(r.unit, "rad/s^2");
        assert!(r.reactions.is_empty() && r.vibration_total_value_m_s2.is_none());
    }
}
