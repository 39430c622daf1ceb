//! Speed sweeps: a range of speeds {from_kmh, to_kmh, step_kmh} and its compact table of figures
//! (no spectra), one row per speed, for the lines a dashboard draws against speed.
//!
//! Every row comes from [`ride::speed_figures`], the computation behind the listed speeds of
//! [`super::response::responses`]: a speed listed and the same speed in a sweep give the same
//! figures, bit for bit.

use super::comfort::Comfort;
use super::response::{FrequencyGrid, Road, MAX_SPEED_KMH, MIN_SPEED_KMH};
use super::ride::{self, FrequencyModel, RoadInput, SpeedFigures};
use super::roadholding::TyreLoad;
use super::vehicle::Model;
use super::InvalidInput;
use serde::Serialize;
use utoipa::ToSchema;

/// Most speeds in one sweep.
pub const MAX_SWEEP_SPEEDS: usize = 500;
/// `to_kmh` is the last speed when it lies within this fraction of a step of from + n step
/// (so 20:120:0.1 ends at 120 despite 0.1's rounding); a speed is never beyond `to_kmh`.
pub const STEP_TOLERANCE: f64 = 1e-9;

/// A range of speeds: from_kmh, from_kmh + step_kmh, ... up to to_kmh (included when it falls on
/// a step, within [`STEP_TOLERANCE`] of a step).
///
/// Checked when made: a `SpeedRange` always holds 1 to [`MAX_SWEEP_SPEEDS`] speeds, each within
/// the listed speeds' bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedRange {
    from_kmh: f64,
    to_kmh: f64,
    step_kmh: f64,
    speeds: Vec<f64>,
}

impl SpeedRange {
    /// The range from `from_kmh` to `to_kmh` by `step_kmh`, checked: each speed in
    /// [[`MIN_SPEED_KMH`], [`MAX_SPEED_KMH`]] km/h, step > 0,
    /// from <= to, at most [`MAX_SWEEP_SPEEDS`] of them. Speed i is from + i step (no summed
    /// rounding); the last is `to_kmh` itself when it falls on a step.
    ///
    /// # Errors
    /// `speeds.from_kmh`, `speeds.to_kmh` or `speeds.step_kmh` for a value out of range (not
    /// finite, not positive, above the speed bound, to below from), `speeds` for too many speeds.
    pub fn new(from_kmh: f64, to_kmh: f64, step_kmh: f64) -> Result<Self, InvalidInput> {
        let bounded = |field: &str, x: f64| -> Result<(), InvalidInput> {
            if !x.is_finite() {
                Err(InvalidInput::new(field, x, "must be a finite number"))
            } else if !(MIN_SPEED_KMH..=MAX_SPEED_KMH).contains(&x) {
                Err(InvalidInput::new(
                    field,
                    x,
                    format!("must be from {MIN_SPEED_KMH} to {MAX_SPEED_KMH} km/h"),
                ))
            } else {
                Ok(())
            }
        };
        let (from, to, step) = (from_kmh, to_kmh, step_kmh);
        bounded("speeds.from_kmh", from)?;
        bounded("speeds.to_kmh", to)?;
        if !step.is_finite() || step <= 0.0 {
            return Err(InvalidInput::new(
                "speeds.step_kmh",
                step,
                "must be a finite number greater than zero",
            ));
        }
        if to < from {
            return Err(InvalidInput::new(
                "speeds.to_kmh",
                to,
                format!("must be at least speeds.from_kmh ({from})"),
            ));
        }
        let steps = ((to - from) / step + STEP_TOLERANCE).floor();
        if steps + 1.0 > MAX_SWEEP_SPEEDS as f64 {
            return Err(InvalidInput::new(
                "speeds",
                format!("{from}:{to}:{step} ({} speeds)", steps + 1.0),
                format!("must give at most {MAX_SWEEP_SPEEDS} speeds"),
            ));
        }
        let n = steps as usize;
        let mut speeds: Vec<f64> = (0..=n).map(|i| from + i as f64 * step).collect();
        let tail = &mut speeds[n];
        if (*tail - to).abs() <= STEP_TOLERANCE * step || *tail > to {
            *tail = to;
        }
        Ok(Self {
            from_kmh,
            to_kmh,
            step_kmh,
            speeds,
        })
    }

    pub fn from_kmh(&self) -> f64 {
        self.from_kmh
    }
    pub fn to_kmh(&self) -> f64 {
        self.to_kmh
    }
    pub fn step_kmh(&self) -> f64 {
        self.step_kmh
    }

    /// The speeds of the range (km/h), in increasing order.
    pub fn speeds(&self) -> &[f64] {
        &self.speeds
    }
}

/// One row of a sweep (JSON `speed_sweep[]`); a figure is `null` where the road covers fewer
/// than two grid points at that speed, or without a road.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct SweepRow {
    pub speed_kmh: f64,
    pub vertical_acceleration_rms_m_s2: Option<f64>,
    pub pitch_acceleration_rms_rad_s2: Option<f64>,
    /// Vehicles on axles only (rad/s^2).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Option<f64>)]
    pub roll_acceleration_rms_rad_s2: Option<Option<f64>>,
    /// a_wz at the requested seat point (m/s^2).
    pub weighted_vertical_rms_m_s2: Option<f64>,
    /// a_v (m/s^2).
    pub vibration_total_value_m_s2: Option<f64>,
    /// The front axle's DLC (on axles, the larger of its two wheels'; the contact-loss
    /// probabilities are that wheel's).
    pub dlc_front: Option<f64>,
    /// The rear axle's DLC (on axles, the last axle's larger).
    pub dlc_rear: Option<f64>,
    pub contact_loss_probability_front: Option<f64>,
    pub contact_loss_probability_rear: Option<f64>,
    /// Per wheel DLC, contact-loss probability and road stress factor; vehicles on axles only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wheels: Option<TyreLoad>,
}

impl SweepRow {
    /// The compact row of one speed's figures; `on_axles` adds the roll RMS and the wheels.
    pub fn new(speed_kmh: f64, f: &SpeedFigures, on_axles: bool) -> Self {
        let comfort = f.comfort.as_ref();
        let load = f.tyre_load.as_ref();
        Self {
            speed_kmh,
            vertical_acceleration_rms_m_s2: f.vertical_acceleration_rms_m_s2,
            pitch_acceleration_rms_rad_s2: f.pitch_acceleration_rms_rad_s2,
            roll_acceleration_rms_rad_s2: on_axles.then_some(f.roll_acceleration_rms_rad_s2),
            weighted_vertical_rms_m_s2: comfort.map(|c| c.weighted_vertical_rms_m_s2),
            vibration_total_value_m_s2: comfort.map(|c| c.vibration_total_value_m_s2),
            dlc_front: load.map(|l| l.front().dlc),
            dlc_rear: load.map(|l| l.rear().dlc),
            contact_loss_probability_front: load.map(|l| l.front().contact_loss_probability),
            contact_loss_probability_rear: load.map(|l| l.rear().contact_loss_probability),
            wheels: if on_axles { f.tyre_load.clone() } else { None },
        }
    }
}

/// The rows at `speeds` (already checked) on a solved model.
pub fn rows(
    model: &FrequencyModel,
    road: &Road,
    speeds: &[f64],
    comfort: &Comfort,
) -> Vec<SweepRow> {
    let input = RoadInput::new(road, model.system());
    let on_axles = model.system().roll;
    speeds
        .iter()
        .map(|&s| {
            let figures = ride::speed_figures(model, &input, s, comfort.seat(), false, |_| {});
            SweepRow::new(s, &figures, on_axles)
        })
        .collect()
}

/// The sweep table of `range` (every input is checked when it is made).
pub fn speed_sweep(
    v: &Model,
    range: &SpeedRange,
    grid: &FrequencyGrid,
    road: &Road,
    comfort: &Comfort,
) -> Vec<SweepRow> {
    let model = FrequencyModel::new(v.system(), &grid.frequencies());
    rows(&model, road, range.speeds(), comfort)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn range(from_kmh: f64, to_kmh: f64, step_kmh: f64) -> Result<SpeedRange, InvalidInput> {
        SpeedRange::new(from_kmh, to_kmh, step_kmh)
    }

    #[test]
    fn a_range_ends_at_to_when_it_falls_on_a_step_and_never_beyond() {
        let s = range(20.0, 120.0, 5.0).unwrap().speeds().to_vec();
        assert_eq!(s.len(), 21);
        assert_eq!((s[0], s[1], s[20]), (20.0, 25.0, 120.0));
        // 40 / 0.1 is 399.99999999999994 in floating point: 60 is still the last speed.
        let s = range(20.0, 60.0, 0.1).unwrap().speeds().to_vec();
        assert_eq!((s.len(), *s.last().unwrap()), (401, 60.0));
        assert!(s.windows(2).all(|w| w[1] > w[0]));
        let s = range(20.0, 118.0, 5.0).unwrap().speeds().to_vec();
        assert_eq!(*s.last().unwrap(), 115.0);
        assert_eq!(range(80.0, 80.0, 1.0).unwrap().speeds().to_vec(), [80.0]);
        assert_eq!(range(1.0, 500.0, 1.0).unwrap().speeds().to_vec().len(), 500);
    }

    #[test]
    fn bad_ranges_name_their_field() {
        let field = |r: Result<SpeedRange, InvalidInput>| r.unwrap_err().field;
        assert_eq!(field(range(20.0, 120.0, 0.0)), "speeds.step_kmh");
        assert_eq!(field(range(20.0, 120.0, -5.0)), "speeds.step_kmh");
        assert_eq!(field(range(20.0, 120.0, f64::NAN)), "speeds.step_kmh");
        assert_eq!(field(range(130.0, 120.0, 5.0)), "speeds.to_kmh");
        assert_eq!(field(range(0.0, 120.0, 5.0)), "speeds.from_kmh");
        assert_eq!(field(range(20.0, 501.0, 5.0)), "speeds.to_kmh");
        assert_eq!(field(range(1.0, 500.0, 0.5)), "speeds");
        assert_eq!(field(range(1.0, 500.0, 1e-300)), "speeds");
    }
}
