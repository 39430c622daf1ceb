//! The time domain of one speed along the road (SPEC §1.15): the seat's Wk-weighted vertical
//! acceleration with its largest peaks, and each wheel's total tyre force with the stretches
//! where it leaves the road.

use super::plot::{render, Axes, Axis, LegendAt, Mark, Panel, Rendered, Scale, Series};
use super::road::short;
use super::{colour, ChartError, EMPHASIS};
use crate::output::Needs;
use crate::spectral::time::drive::TimeSeries;
use crate::spectral::time::TimeDomain;
use crate::spectral::{vehicle, InvalidInput, Report};

/// The radius of a peak's ring (px).
const PEAK_RADIUS_PX: u32 = 6;
/// The height of a legend entry and of the legend's margins, as parts of a panel's plotting
/// height (about 350 px): the y range leaves this much room so that no legend hides the data.
const LEGEND_ENTRY: f64 = 20.0 / 350.0;
const LEGEND_MARGINS: f64 = 30.0 / 350.0;

/// A y range `[lo, hi]` over the values `lo..hi` with room for a legend of `entries` above
/// (`above`) or below them.
fn room_for_legend(lo: f64, hi: f64, entries: usize, above: bool) -> [f64; 2] {
    let span = if hi > lo { hi - lo } else { 1.0 };
    let (lo, hi) = (lo - 0.04 * span, hi + 0.04 * span);
    let room = (LEGEND_MARGINS + LEGEND_ENTRY * entries as f64).min(0.6);
    let extra = (hi - lo) * room / (1.0 - room);
    if above {
        [lo, hi + extra]
    } else {
        [lo - extra, hi]
    }
}

/// The least and greatest of `values`.
fn extent(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        })
}

/// The speed the chart draws: the first listed one (a panel pair per speed would stack six
/// panels for three speeds; the page's table gives every speed's figures), its time domain and
/// its series.
fn first_run(report: &Report) -> Result<(f64, &TimeDomain, &TimeSeries), ChartError> {
    let Some((speed, td)) = report
        .responses
        .iter()
        .find_map(|r| r.time_domain.as_ref().map(|t| (r.speed_kmh, t)))
    else {
        return Err(ChartError::NoData(Needs::TimeSeries.how().into()));
    };
    let Some(series) = &td.series else {
        return Err(ChartError::NoData(Needs::TimeSeries.how().into()));
    };
    Ok((speed, td, series))
}

/// The wheels' distances behind the front axle (m), by name, from the report's vehicle.
fn behind_front(report: &Report) -> Result<Vec<(String, f64)>, ChartError> {
    let model = vehicle::check(report.vehicle.clone(), "vehicle")?;
    Ok(model
        .system()
        .wheels
        .into_iter()
        .map(|w| (w.name, w.behind_front_m))
        .collect())
}

/// The time domain at the first listed speed along the road: above, the seat's Wk-weighted
/// vertical acceleration a_wz at the front axle's station, its largest peaks (found on every
/// simulated sample, so a ring may stand above the line drawn every `step_m`) ringed; below,
/// each wheel's total tyre force at the wheel's own station (the front axle's minus its
/// distance behind it), the intervals where it is <= 0 shaded in its colour (from half a
/// simulated sample's spacing before the first sample to half one after the last, at least a
/// pixel), and the zero line. The y ranges leave room for the legends beside the data.
///
/// # Errors
/// [`ChartError::NoData`] when no speed has a time domain with its series (the message names
/// the option to set); [`ChartError::Invalid`] when the series' lengths differ.
pub fn time_domain_chart(report: &Report, source: &str) -> Result<Rendered, ChartError> {
    let (speed, td, s) = first_run(report)?;
    let n = s.station_m.len();
    if s.seat_weighted_m_s2.len() != n {
        return Err(InvalidInput::new(
            "time_domain.series.seat_weighted_m_s2",
            s.seat_weighted_m_s2.len(),
            format!("values for {n} stations"),
        )
        .into());
    }
    let (Some(&first), Some(&last)) = (s.station_m.first(), s.station_m.last()) else {
        return Err(ChartError::NoData("the time-domain series is empty".into()));
    };
    let x_range =
        |label: &str| Axis::new(label, Scale::Linear).with_range(first, last.max(first + 1e-9));

    let seat = &td.seat;
    let mut seat_series = vec![Series {
        name: Some(format!("a_wz, a point every {} m", short(s.step_m))),
        colour: colour(0),
        mark: Mark::Line {
            points: s
                .station_m
                .iter()
                .copied()
                .zip(s.seat_weighted_m_s2.iter().copied())
                .collect(),
            width: 1,
        },
    }];
    if let Some(top) = seat.peaks.first() {
        seat_series.push(Series {
            name: Some(format!(
                "{} largest |a_wz| peaks, of every sample (largest {:.2} m/s² at {} m)",
                seat.peaks.len(),
                top.weighted_m_s2,
                short(top.station_m)
            )),
            colour: colour(1),
            mark: Mark::Points {
                points: seat
                    .peaks
                    .iter()
                    .map(|p| (p.station_m, p.weighted_m_s2))
                    .collect(),
                radius: PEAK_RADIUS_PX,
            },
        });
    }
    let seat_entries = seat_series.len();
    let ratio = |v: Option<f64>| v.map_or("–".to_string(), |v| format!("{v:.2}"));
    let seat_panel = Panel {
        axes: Axes {
            caption: format!(
                "Seat, Wk-weighted (ISO 2631-1): a_w {:.3} m/s², MTVV {:.3} m/s², VDV {:.3} \
                 m/s¹·⁷⁵, crest factor {}",
                seat.weighted_rms_m_s2,
                seat.mtvv_m_s2,
                seat.vdv_m_s1_75,
                ratio(seat.crest_factor)
            ),
            x: x_range("Station of the front axle (m)"),
            y: {
                let m = s
                    .seat_weighted_m_s2
                    .iter()
                    .chain(seat.peaks.iter().map(|p| &p.weighted_m_s2))
                    .fold(
                        0.0f64,
                        |m, v| if v.is_finite() { m.max(v.abs()) } else { m },
                    );
                let m = if m > 0.0 { m } else { 1.0 };
                let [lo, hi] = room_for_legend(-m, m, seat_entries, true);
                Axis::new("Weighted acceleration a_wz (m/s²)", Scale::Linear).with_range(lo, hi)
            },
            legend: LegendAt::UpperRight,
        },
        series: seat_series,
    };

    let behind = behind_front(report)?;
    // Half a simulated sample's spacing: an interval covers its samples, each this either side.
    let half = speed / 3.6 / td.sample_rate_hz / 2.0;
    let mut force_series = Vec::new();
    let (mut lost_listed, mut lost_total) = (0, 0);
    let (mut f_lo, mut f_hi) = (0.0f64, 0.0f64);
    for (i, (name, force)) in s.tyre_force_n.iter().enumerate() {
        if force.len() != n {
            return Err(InvalidInput::new(
                format!("time_domain.series.tyre_force_n.{name}"),
                force.len(),
                format!("values for {n} stations"),
            )
            .into());
        }
        let d = behind
            .iter()
            .find(|(w, _)| w == name)
            .map_or(0.0, |(_, d)| *d);
        let mut label = name.replace('_', " ");
        if let Some(w) = td.wheels.get(name) {
            label = format!(
                "{label}: min {} N, max {} N",
                w.min_force_n.round(),
                w.max_force_n.round()
            );
            if w.contact_lost_count > 0 {
                label = format!(
                    "{label}, off the road {}× ({} m)",
                    w.contact_lost_count,
                    short(w.contact_lost_length_m)
                );
            }
            lost_listed += w.contact_lost.len();
            lost_total += w.contact_lost_count;
            if !w.contact_lost.is_empty() {
                force_series.push(Series {
                    name: None,
                    colour: colour(i),
                    mark: Mark::Spans(
                        w.contact_lost
                            .iter()
                            .map(|c| [c.start_m - half, c.end_m + half])
                            .collect(),
                    ),
                });
            }
        }
        // The wheel's own station; before the profile it is on the level lead-in, not drawn.
        let points: Vec<(f64, f64)> = s
            .station_m
            .iter()
            .zip(force)
            .map(|(x, f)| (x - d, *f))
            .filter(|(x, _)| *x >= first)
            .collect();
        let (a, b) = extent(points.iter().map(|p| p.1));
        (f_lo, f_hi) = (f_lo.min(a), f_hi.max(b));
        force_series.push(Series {
            name: Some(label),
            colour: colour(i),
            mark: Mark::Line { points, width: 1 },
        });
    }
    force_series.push(Series {
        name: Some("0 N: below it the wheel leaves the road".into()),
        colour: EMPHASIS,
        mark: Mark::Line {
            points: vec![(first, 0.0), (last, 0.0)],
            width: 1,
        },
    });
    let entries = force_series.iter().filter(|s| s.name.is_some()).count();
    let [lo, hi] = room_for_legend(f_lo, f_hi, entries, false);
    let force_panel = Panel {
        axes: Axes {
            caption: if lost_total == 0 {
                "Total tyre force per wheel (static load + dynamic): the wheels stay on the road"
                    .into()
            } else if lost_listed == lost_total {
                format!(
                    "Total tyre force per wheel (static load + dynamic); ≤ 0 N (off the road) \
                     shaded: {lost_total} intervals"
                )
            } else {
                format!(
                    "Total tyre force per wheel; ≤ 0 N (off the road) shaded: the first {} \
                     of each wheel, {lost_listed} of {lost_total} intervals",
                    crate::spectral::time::drive::MAX_CONTACT_INTERVALS
                )
            },
            x: x_range("Station of the wheel (m)"),
            y: Axis::new("Tyre force (N)", Scale::Linear).with_range(lo, hi),
            legend: LegendAt::LowerRight,
        },
        series: force_series,
    };
    let listed = report.responses.len();
    let of = if listed > 1 {
        format!(" (the first of {listed} listed speeds)")
    } else {
        String::new()
    };
    render(
        &format!("Time domain at {} km/h{of} — {source}", short(speed)),
        &[seat_panel, force_panel],
    )
}
