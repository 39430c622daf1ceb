//! Charts of the road: its PSD against the ISO 8608 classes, segment IRI, continuous IRI.

use super::plot::{render, Axes, Axis, LegendAt, Mark, Panel, Rendered, Scale, Series};
use super::ticks::superscript;
use super::{colour, condition_colour, ChartError, EMPHASIS, REFERENCE, REFERENCE_TEXT};
use crate::output::Needs;
use crate::spectral::iso8608;
use crate::spectral::psd::N0_CPM;
use crate::spectral::{InvalidInput, Report};

/// The PSD bins drawn: those inside the resolved band with a positive value, as (n, G_d).
pub fn psd_points(report: &Report) -> Vec<(f64, f64)> {
    let [lo, hi] = report.psd.resolved_band_cpm;
    report
        .psd
        .spatial_frequency_cpm
        .iter()
        .zip(&report.psd.gd_m3)
        .filter(|(n, g)| **n >= lo && **n <= hi && **g > 0.0)
        .map(|(n, g)| (*n, *g))
        .collect()
}

/// The road PSD (log-log) over its resolved band, with the ISO 8608 class bounds
/// G(n) = G_b (n/n0)^-2 at each bound G_b between classes A..H, the class letters between them,
/// and the fixed-waviness fit over its band.
///
/// # Errors
/// [`ChartError::NoData`] when no bin of the resolved band is positive.
pub fn psd_chart(report: &Report, source: &str) -> Result<Rendered, ChartError> {
    let points = psd_points(report);
    if points.is_empty() {
        return Err(ChartError::NoData(
            "no positive PSD bin in the resolved band".into(),
        ));
    }
    let lg = |v: f64| v.log10();
    let (x0, x1) = (
        lg(points[0].0),
        lg(points[points.len() - 1].0).max(lg(points[0].0) + 0.1),
    );
    let (ymin, ymax) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(lg(p.1)), b.max(lg(p.1)))
        });
    let (y0, y1) = (ymin.floor(), ymax.ceil().max(ymin.floor() + 1.0));
    let frame = LogBox { x0, x1, y0, y1 };

    let mut series = Vec::new();
    let classes = iso8608::classes();
    for (i, class) in classes.iter().enumerate() {
        if let Some(upper) = class.upper_m3 {
            if let Some(line) = frame.class_line(upper) {
                series.push(Series {
                    name: (i == 0).then(|| "ISO 8608 class bounds".to_string()),
                    colour: REFERENCE,
                    mark: Mark::Line {
                        points: line,
                        width: 1,
                    },
                });
            }
        }
        if let Some(at) = frame.letter_at(class.geometric_mean_m3) {
            series.push(Series {
                name: None,
                colour: REFERENCE_TEXT,
                mark: Mark::Text {
                    at,
                    text: class.class.to_string(),
                },
            });
        }
    }
    series.push(Series {
        name: Some("Welch PSD".into()),
        colour: colour(0),
        mark: Mark::Line { points, width: 2 },
    });
    if let Some(iso) = &report.iso8608 {
        let [a, b] = iso.fit_band_cpm;
        let g = |n: f64| iso.gd_n0_m3 * (n / iso.n0_cpm).powf(-iso.waviness);
        series.push(Series {
            name: Some(format!(
                "ISO 8608 fit: G_d(n0) = {} m³, class {}",
                sci(iso.gd_n0_m3),
                iso.class
            )),
            colour: EMPHASIS,
            mark: Mark::Line {
                points: vec![(a, g(a)), (b, g(b))],
                width: 3,
            },
        });
    }
    let axes = Axes {
        caption: format!(
            "Welch, {} m segments ({} averaged), resolved band {}–{} cycles/m",
            short(report.psd.segment_length_m),
            report.psd.segments,
            short(report.psd.resolved_band_cpm[0]),
            short(report.psd.resolved_band_cpm[1])
        ),
        x: Axis::new("Spatial frequency n (cycles/m)", Scale::Log)
            .with_range(10f64.powf(x0), 10f64.powf(x1)),
        y: Axis::new("Displacement PSD G_d(n) (m³)", Scale::Log)
            .with_range(10f64.powf(y0), 10f64.powf(y1)),
        legend: LegendAt::LowerLeft,
    };
    render(
        &format!("Road PSD and ISO 8608 class — {source}"),
        &[Panel { axes, series }],
    )
}

/// A log-log box in log10 units, for lines of slope -2 through it.
struct LogBox {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
}

impl LogBox {
    /// log10 G at log10 n on the line G_b (n/n0)^-2.
    fn at(g_b: f64, x: f64) -> f64 {
        g_b.log10() - 2.0 * (x - N0_CPM.log10())
    }

    /// The part of the line G_b (n/n0)^-2 inside the box, as two (n, G) points.
    fn class_line(&self, g_b: f64) -> Option<Vec<(f64, f64)>> {
        let c = g_b.log10() + 2.0 * N0_CPM.log10();
        let xa = self.x0.max((c - self.y1) / 2.0);
        let xb = self.x1.min((c - self.y0) / 2.0);
        (xb > xa).then(|| {
            [xa, xb]
                .iter()
                .map(|&x| (10f64.powf(x), 10f64.powf(Self::at(g_b, x))))
                .collect()
        })
    }

    /// Where a class letter goes: just right of the plotting area, level with its geometric-mean
    /// line where that leaves the box (so no letter sits on the data or on the fitted line), or
    /// near the bottom edge when the line leaves the box through it; `None` when the line
    /// misses the box. (Text is drawn with its top-left corner at the point: the letter is
    /// raised by about half its height.)
    fn letter_at(&self, g_m: f64) -> Option<(f64, f64)> {
        let (dx, dy) = (self.x1 - self.x0, self.y1 - self.y0);
        let y = Self::at(g_m, self.x1);
        if y > self.y0 + 0.02 * dy && y < self.y1 - 0.02 * dy {
            return Some((10f64.powf(self.x1 + 0.008 * dx), 10f64.powf(y + 0.022 * dy)));
        }
        let y = self.y0 + 0.05 * dy;
        let x = N0_CPM.log10() + (g_m.log10() - y) / 2.0;
        (x > self.x0 + 0.3 * dx && x < self.x1 - 0.03 * dx).then(|| (10f64.powf(x), 10f64.powf(y)))
    }
}

/// Segment IRI as bars from each segment's start to its end, coloured by condition (one legend
/// entry per category that has a segment, with its range), and the overall IRI as a line.
///
/// # Errors
/// [`ChartError::NoData`] when the report has no segment.
pub fn iri_chart(report: &Report, source: &str) -> Result<Rendered, ChartError> {
    let iri = &report.iri;
    let (Some(first), Some(last)) = (iri.segments.first(), iri.segments.last()) else {
        return Err(ChartError::NoData("the report has no IRI segment".into()));
    };
    let which = if iri.tracks.len() > 1 { "MRI" } else { "IRI" };
    let scheme = &iri.conditions.scheme;
    let n = scheme.names.len();
    let mut bars = vec![Vec::new(); n];
    for s in &iri.segments {
        let gap = 0.04 * (s.end_m - s.start_m);
        bars[scheme.category(s.m_per_km)].push([s.start_m + gap, s.end_m - gap, s.m_per_km]);
    }
    let unit = match scheme.unit {
        crate::spectral::iri::IriUnits::MPerKm => "m/km",
        crate::spectral::iri::IriUnits::InPerMi => "in/mi",
    };
    let t = &scheme.thresholds;
    let mut series: Vec<Series> = bars
        .into_iter()
        .enumerate()
        .filter(|(_, b)| !b.is_empty())
        .map(|(i, b)| {
            let range = if i == 0 {
                format!("< {} {unit}", short(t[0]))
            } else if i == n - 1 {
                format!("> {} {unit}", short(t[n - 2]))
            } else {
                format!("{}–{} {unit}", short(t[i - 1]), short(t[i]))
            };
            Series {
                name: Some(format!("{} ({range})", scheme.names[i])),
                colour: condition_colour(i, n),
                mark: Mark::Bars(b),
            }
        })
        .collect();
    series.push(Series {
        name: Some(format!("Overall {which} {:.2} m/km", iri.m_per_km)),
        colour: EMPHASIS,
        mark: Mark::Line {
            points: vec![(first.start_m, iri.m_per_km), (last.end_m, iri.m_per_km)],
            width: 2,
        },
    });
    let axes = Axes {
        caption: format!(
            "{} segments of {} m, segment {which} coloured by condition ({})",
            iri.segments.len(),
            short(iri.segment_length_m),
            scheme.source
        ),
        x: Axis::new("Station (m)", Scale::Linear).with_range(first.start_m, last.end_m),
        y: Axis::new(format!("{which} (m/km)"), Scale::Linear),
        legend: LegendAt::UpperRight,
    };
    render(
        &format!("International Roughness Index — {source}"),
        &[Panel { axes, series }],
    )
}

/// What the continuous IRI chart draws: the series at its stations, the threshold and the rough
/// areas (from the report's `iri.continuous` and `iri.localized_roughness`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuousIriSeries<'a> {
    pub base_length_m: f64,
    pub station_m: &'a [f64],
    pub m_per_km: &'a [f64],
    pub threshold_m_per_km: f64,
    /// The base length of the continuous IRI the areas were found on (m): localized roughness
    /// may be asked on another base than the series drawn.
    pub areas_base_length_m: f64,
    /// `[start_m, end_m]` of each area above the threshold.
    pub areas: &'a [[f64; 2]],
}

/// The continuous IRI chart of a report: [`continuous_iri_chart`] of its `iri.continuous` and
/// `iri.localized_roughness`.
///
/// # Errors
/// [`ChartError::NoData`] when the report has no continuous IRI (the request did not ask for
/// it; the message names the option) or no value; [`ChartError::Invalid`] as
/// [`continuous_iri_chart`].
pub(super) fn report_continuous_iri_chart(
    report: &Report,
    source: &str,
) -> Result<Rendered, ChartError> {
    let Some(c) = &report.iri.continuous else {
        return Err(ChartError::NoData(Needs::ContinuousIri.how().into()));
    };
    let lr = &report.iri.localized_roughness;
    let areas: Vec<[f64; 2]> = lr.areas.iter().map(|a| [a.start_m, a.end_m]).collect();
    continuous_iri_chart(
        &ContinuousIriSeries {
            base_length_m: c.base_length_m,
            station_m: &c.station_m,
            m_per_km: &c.m_per_km,
            threshold_m_per_km: lr.threshold_m_per_km,
            areas_base_length_m: lr.base_length_m,
            areas: &areas,
        },
        source,
    )
}

/// Continuous IRI against station, the threshold as a line and the rough areas shaded.
///
/// # Errors
/// [`ChartError::Invalid`] when the stations and values differ in length;
/// [`ChartError::NoData`] when there is no value.
pub fn continuous_iri_chart(c: &ContinuousIriSeries, source: &str) -> Result<Rendered, ChartError> {
    if c.station_m.len() != c.m_per_km.len() {
        return Err(InvalidInput::new(
            "iri.continuous.m_per_km",
            c.m_per_km.len(),
            format!("values for {} stations", c.station_m.len()),
        )
        .into());
    }
    let (Some(&first), Some(&last)) = (c.station_m.first(), c.station_m.last()) else {
        return Err(ChartError::NoData("no continuous IRI value".into()));
    };
    let points: Vec<(f64, f64)> = c
        .station_m
        .iter()
        .copied()
        .zip(c.m_per_km.iter().copied())
        .collect();
    let series = vec![
        Series {
            name: Some(format!("Rough areas ({})", c.areas.len())),
            colour: colour(1),
            mark: Mark::Spans(c.areas.to_vec()),
        },
        Series {
            name: Some(format!("Continuous IRI, {} m base", short(c.base_length_m))),
            colour: colour(0),
            mark: Mark::Line { points, width: 1 },
        },
        Series {
            name: Some(format!("Threshold {} m/km", short(c.threshold_m_per_km))),
            colour: colour(1),
            mark: Mark::Line {
                points: vec![(first, c.threshold_m_per_km), (last, c.threshold_m_per_km)],
                width: 2,
            },
        },
    ];
    let areas_base = if c.areas_base_length_m == c.base_length_m {
        String::new()
    } else {
        format!(" (on a {} m base)", short(c.areas_base_length_m))
    };
    let axes = Axes {
        caption: format!(
            "{} m base length, areas above {} m/km shaded{areas_base}",
            short(c.base_length_m),
            short(c.threshold_m_per_km)
        ),
        x: Axis::new("Station (m)", Scale::Linear).with_range(first, last.max(first + 1e-9)),
        y: Axis::new("Continuous IRI (m/km)", Scale::Linear),
        legend: LegendAt::UpperRight,
    };
    render(
        &format!("Continuous IRI and localized roughness — {source}"),
        &[Panel { axes, series }],
    )
}

/// A number in at most four significant digits, without trailing zeros.
pub(crate) fn short(v: f64) -> String {
    let s = format!("{}", (v * 1e4).round() / 1e4);
    if s.len() > 8 {
        sci(v)
    } else {
        s
    }
}

/// `4.1×10⁻⁵`: two significant digits and a superscript exponent.
pub(crate) fn sci(v: f64) -> String {
    let s = format!("{v:.1e}");
    match s.split_once('e') {
        Some((m, e)) => {
            let e: i64 = e.parse().unwrap_or(0);
            format!("{m}×10{}", superscript(e))
        }
        None => s,
    }
}
