//! Charts of a report as SVG documents: pure functions of the report (or of a small series
//! struct), no HTTP types. Every chart is drawn by one renderer ([`plot`]) from panels of
//! series, so a chart of a new report field is a new function building [`plot::Panel`]s.
//!
//! * [`road`] — the road: PSD with the ISO 8608 class bounds, segment IRI bars, continuous IRI.
//! * [`ride`] — the vehicle: inertance and acceleration PSD per speed, speed-sweep lines.
//! * [`time`] — the vehicle driven along the road: weighted seat acceleration with its peaks,
//!   tyre force with the contact-loss intervals.
//! * [`plot`] — the renderer: panels of lines, bars, spans, markers and labels, as SVG.
//! * `ticks` — the renderer's axis ranges, ticks and tick labels (no drawing).

pub mod plot;
pub mod ride;
pub mod road;
mod ticks;
pub mod time;

pub use plot::{render, Axes, Axis, Frame, LegendAt, Mark, Panel, Rendered, Scale, Series};
pub use ride::{acceleration_chart, inertance_chart, speed_sweep_chart};
pub use road::{continuous_iri_chart, iri_chart, psd_chart, ContinuousIriSeries};
pub use time::time_domain_chart;

use crate::output::Needs;
use crate::spectral::Report;
use plotters::style::RGBColor;

/// The Okabe-Ito palette (distinguishable with the common colour-vision deficiencies), in the
/// order series take it: blue, vermillion, bluish green, reddish purple, orange, sky blue.
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
];
/// Reference lines (ISO 8608 class bounds).
pub const REFERENCE: RGBColor = RGBColor(150, 150, 150);
/// The reference lines' labels (the class letters): darker than the lines, for a text contrast
/// of about 7:1 on white (the lines' grey gives text under 3:1).
pub const REFERENCE_TEXT: RGBColor = RGBColor(85, 85, 85);
/// Fitted and overall lines.
pub const EMPHASIS: RGBColor = RGBColor(0, 0, 0);

/// The condition colours, lowest IRI first: Okabe-Ito bluish green, orange, vermillion.
pub const CONDITION_STOPS: [RGBColor; 3] = [
    RGBColor(0, 158, 115),
    RGBColor(230, 159, 0),
    RGBColor(213, 94, 0),
];

/// The colour of condition category `i` of `n`: [`CONDITION_STOPS`] for three (good, fair,
/// poor), else evenly along the ramp through them (the page's route uses the same rule).
pub fn condition_colour(i: usize, n: usize) -> RGBColor {
    if n < 2 {
        return CONDITION_STOPS[0];
    }
    let t = i.min(n - 1) as f64 / (n - 1) as f64 * (CONDITION_STOPS.len() - 1) as f64;
    let k = (t.floor() as usize).min(CONDITION_STOPS.len() - 2);
    let f = t - k as f64;
    let (a, b) = (CONDITION_STOPS[k], CONDITION_STOPS[k + 1]);
    let mix = |x: u8, y: u8| (x as f64 + f * (y as f64 - x as f64)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The colour of the `i`-th series.
pub fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// Why a chart could not be drawn.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ChartError {
    /// The report has nothing this chart draws (e.g. no road PSD at any speed).
    #[error("nothing to draw: {0}")]
    NoData(String),
    /// Series that do not fit together (e.g. stations and values of different lengths).
    #[error(transparent)]
    Invalid(#[from] crate::spectral::InvalidInput),
    /// The plotting library failed (not expected with the SVG backend writing to a string).
    #[error("drawing the chart failed: {0}")]
    Draw(String),
}

/// The charts a report has, by their names in `POST /v1/charts/{kind}`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChartKind {
    Psd,
    Iri,
    ContinuousIri,
    Inertance,
    Acceleration,
    SpeedSweep,
    TimeDomain,
}

impl ChartKind {
    /// Every kind, in the order a page shows them.
    pub const ALL: [ChartKind; 7] = [
        ChartKind::Psd,
        ChartKind::Iri,
        ChartKind::ContinuousIri,
        ChartKind::Inertance,
        ChartKind::Acceleration,
        ChartKind::SpeedSweep,
        ChartKind::TimeDomain,
    ];

    pub fn name(self) -> &'static str {
        match self {
            ChartKind::Psd => "psd",
            ChartKind::Iri => "iri",
            ChartKind::ContinuousIri => "continuous_iri",
            ChartKind::Inertance => "inertance",
            ChartKind::Acceleration => "acceleration",
            ChartKind::SpeedSweep => "speed_sweep",
            ChartKind::TimeDomain => "time_domain",
        }
    }

    /// The report field this chart needs that an analysis computes only when asked.
    pub fn needs(self) -> Option<Needs> {
        match self {
            ChartKind::ContinuousIri => Some(Needs::ContinuousIri),
            ChartKind::SpeedSweep => Some(Needs::SpeedSweep),
            ChartKind::TimeDomain => Some(Needs::TimeSeries),
            _ => None,
        }
    }

    /// The kind named `name`, or an error naming the kinds.
    ///
    /// # Errors
    /// An [`InvalidInput`](crate::spectral::InvalidInput) for field `kind` when no kind has that name.
    pub fn parse(name: &str) -> Result<Self, crate::spectral::InvalidInput> {
        Self::ALL
            .into_iter()
            .find(|k| k.name() == name)
            .ok_or_else(|| {
                let names: Vec<_> = Self::ALL.iter().map(|k| k.name()).collect();
                crate::spectral::InvalidInput::new(
                    "kind",
                    name,
                    format!("is not a chart (charts: {})", names.join(", ")),
                )
            })
    }
}

/// The chart `kind` of `report`, titled with `source` (the input's name).
///
/// # Errors
/// [`ChartError::NoData`] when the report has nothing the chart draws: for the continuous IRI,
/// the speed sweep and the time domain's series, when the request did not ask for them ([`ChartKind::needs`] says which
/// option to set).
pub fn chart(kind: ChartKind, report: &Report, source: &str) -> Result<Rendered, ChartError> {
    match kind {
        ChartKind::Psd => psd_chart(report, source),
        ChartKind::Iri => iri_chart(report, source),
        ChartKind::Inertance => inertance_chart(report, source),
        ChartKind::Acceleration => acceleration_chart(report, source),
        ChartKind::ContinuousIri => road::report_continuous_iri_chart(report, source),
        ChartKind::SpeedSweep => match &report.speed_sweep {
            Some(rows) => speed_sweep_chart(rows, source),
            None => Err(ChartError::NoData(Needs::SpeedSweep.how().into())),
        },
        ChartKind::TimeDomain => time_domain_chart(report, source),
    }
}
