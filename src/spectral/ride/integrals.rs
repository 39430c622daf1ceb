//! The trapezoid integrals of the ride figures' integrands over the covered grid points, and
//! the figures (RMS, comfort, tyre load, travel) they give.

use super::{Layout, Seat, SpeedFigures};
use crate::spectral::comfort::ComfortFigures;
use crate::spectral::roadholding::{AxleLoad, SuspensionTravel, TyreLoad};
use crate::spectral::vehicle::{Kind, System};

/// The trapezoid integrals over the covered points, in order.
pub(super) struct Trapezoid {
    area: Vec<f64>,
    previous: Option<(f64, Vec<f64>)>,
    first: f64,
    last: f64,
    covered: usize,
}

impl Trapezoid {
    pub(super) fn new(integrands: usize) -> Self {
        Self {
            area: vec![0.0; integrands],
            previous: None,
            first: f64::NAN,
            last: f64::NAN,
            covered: 0,
        }
    }

    /// A point the road does not cover: the next covered one starts a new piece.
    pub(super) fn gap(&mut self) {
        self.previous = None;
    }

    /// A covered point at `f_hz` with integrands `g`.
    pub(super) fn add(&mut self, f_hz: f64, g: &[f64]) {
        if let Some((f0, g0)) = &self.previous {
            for ((area, g0), g) in self.area.iter_mut().zip(g0).zip(g) {
                *area += 0.5 * (f_hz - f0) * (g0 + g);
            }
        }
        if self.covered == 0 {
            self.first = f_hz;
        }
        self.last = f_hz;
        self.covered += 1;
        match &mut self.previous {
            Some((f0, g0)) => {
                *f0 = f_hz;
                g0.copy_from_slice(g);
            }
            None => self.previous = Some((f_hz, g.to_vec())),
        }
    }
}

/// The figures of the integrals in `sum`: every RMS `None` with fewer than two covered points.
pub(super) fn figures(
    system: &System,
    layout: &Layout,
    seat: Seat,
    sum: &Trapezoid,
) -> SpeedFigures {
    let mut out = SpeedFigures {
        covered_band_hz: (sum.covered > 0).then_some([sum.first, sum.last]),
        vertical_acceleration_rms_m_s2: None,
        pitch_acceleration_rms_rad_s2: None,
        roll_acceleration_rms_rad_s2: None,
        comfort: None,
        tyre_load: None,
        suspension_travel_rms_m: None,
    };
    if sum.covered < 2 {
        return out;
    }
    let rms: Vec<f64> = sum.area.iter().map(|a| a.sqrt()).collect();
    let roll = system.roll;
    out.vertical_acceleration_rms_m_s2 = Some(rms[Layout::VERTICAL]);
    out.pitch_acceleration_rms_rad_s2 = Some(rms[Layout::PITCH]);
    let axles = system.kind == Kind::Axles;
    if roll {
        out.roll_acceleration_rms_rad_s2 = Some(rms[Layout::ROLL]);
    }
    out.comfort = Some(if roll {
        ComfortFigures::with_roll(
            seat,
            rms[Layout::WEIGHTED_SEAT],
            rms[Layout::WEIGHTED_PITCH],
            rms[Layout::WEIGHTED_ROLL],
        )
    } else {
        ComfortFigures::new(
            seat.x_m,
            rms[Layout::WEIGHTED_SEAT],
            rms[Layout::WEIGHTED_PITCH],
        )
    });
    out.tyre_load = Some(TyreLoad(
        system
            .wheels
            .iter()
            .enumerate()
            .map(|(w, wheel)| {
                let load = AxleLoad::new(rms[layout.force(w)], wheel.static_load_n);
                (
                    wheel.name.clone(),
                    if axles { load.with_road_stress() } else { load },
                )
            })
            .collect(),
    ));
    out.suspension_travel_rms_m = Some(SuspensionTravel(
        system
            .wheels
            .iter()
            .enumerate()
            .map(|(w, wheel)| (wheel.name.clone(), rms[layout.travel(w)]))
            .collect(),
    ));
    out
}
