//! Charts of the vehicle on the road: inertance and acceleration PSD per speed, speed sweeps.

use super::plot::{render, Axes, Axis, LegendAt, Mark, Panel, Rendered, Scale, Series};
use super::road::short;
use super::{colour, ChartError};
use crate::spectral::response::SpeedResponse;
use crate::spectral::sweep::SweepRow;
use crate::spectral::Report;

const FREQUENCY: &str = "Frequency f (Hz)";

fn speed_name(r: &SpeedResponse) -> String {
    format!("{} km/h", short(r.speed_kmh))
}

/// One line per speed of `values(response)` against the response's frequencies.
fn per_speed(
    report: &Report,
    name: impl Fn(&SpeedResponse) -> String,
    values: impl Fn(&SpeedResponse) -> Option<Vec<f64>>,
) -> Vec<Series> {
    report
        .responses
        .iter()
        .enumerate()
        .filter_map(|(i, r)| {
            let v = values(r)?;
            Some(Series {
                name: Some(name(r)),
                colour: colour(i),
                mark: Mark::Line {
                    points: r.frequency_hz.iter().copied().zip(v).collect(),
                    width: 2,
                },
            })
        })
        .collect()
}

/// The magnitude of the vertical (body bounce) and pitch inertance per unit front-wheel input,
/// one line per speed (the wheelbase delay makes it depend on speed), log-log.
///
/// # Errors
/// [`ChartError::NoData`] when the report has no speed.
pub fn inertance_chart(report: &Report, source: &str) -> Result<Rendered, ChartError> {
    if report.responses.is_empty() {
        return Err(ChartError::NoData("the report has no speed".into()));
    }
    let vertical = per_speed(report, speed_name, |r| {
        Some(r.vertical_inertance.magnitude.clone())
    });
    let pitch = per_speed(report, speed_name, |r| {
        Some(r.pitch_inertance.magnitude.clone())
    });
    let roll = per_speed(report, speed_name, |r| {
        r.roll_inertance.as_ref().map(|i| i.magnitude.clone())
    });
    let panel = |caption: &str, unit: &str, series| Panel {
        axes: Axes {
            caption: caption.into(),
            x: Axis::new(FREQUENCY, Scale::Log),
            y: Axis::new(unit, Scale::Log),
            legend: LegendAt::LowerRight,
        },
        series,
    };
    if roll.is_empty() {
        return render(
            &format!("Half-car inertance per speed — {source}"),
            &[
                panel("Body bounce", "|I_z| ((m/s²)/m)", vertical),
                panel("Body pitch", "|I_θ| ((rad/s²)/m)", pitch),
            ],
        );
    }
    render(
        &format!("Vehicle inertance per speed — {source}"),
        &[
            panel("Body heave (in-phase input)", "|I_z| ((m/s²)/m)", vertical),
            panel("Body pitch (in-phase input)", "|I_θ| ((rad/s²)/m)", pitch),
            panel("Body roll (anti-phase input)", "|I_φ| ((rad/s²)/m)", roll),
        ],
    )
}

fn gaps(v: &Option<Vec<Option<f64>>>) -> Option<Vec<f64>> {
    v.as_ref()
        .map(|v| v.iter().map(|x| x.unwrap_or(f64::NAN)).collect())
}

/// The vertical and pitch acceleration PSD of the body per speed, over each speed's covered band
/// (gaps where the road input is not known), log-log, with each speed's RMS in the legend.
///
/// # Errors
/// [`ChartError::NoData`] when no speed has a road input (no covered band).
pub fn acceleration_chart(report: &Report, source: &str) -> Result<Rendered, ChartError> {
    let with_rms = |rms: fn(&SpeedResponse) -> Option<f64>, unit: &'static str| {
        move |r: &SpeedResponse| match rms(r) {
            Some(v) => format!("{}, RMS {v:.3} {unit}", speed_name(r)),
            None => speed_name(r),
        }
    };
    let vertical = per_speed(
        report,
        with_rms(|r| r.vertical_acceleration_rms_m_s2, "m/s²"),
        |r| gaps(&r.vertical_acceleration_psd),
    );
    let pitch = per_speed(
        report,
        with_rms(|r| r.pitch_acceleration_rms_rad_s2, "rad/s²"),
        |r| gaps(&r.pitch_acceleration_psd),
    );
    let roll = per_speed(
        report,
        with_rms(|r| r.roll_acceleration_rms_rad_s2.flatten(), "rad/s²"),
        |r| r.roll_acceleration_psd.as_ref().and_then(gaps),
    );
    if vertical.is_empty() {
        return Err(ChartError::NoData(
            "no speed has a road input, so no acceleration PSD".into(),
        ));
    }
    let panel = |caption: &str, unit: &str, legend, series| Panel {
        axes: Axes {
            caption: caption.into(),
            x: Axis::new(FREQUENCY, Scale::Log),
            y: Axis::new(unit, Scale::Log),
            legend,
        },
        series,
    };
    let mut panels = vec![
        panel(
            "Vertical (bounce)",
            "PSD ((m/s²)²/Hz)",
            LegendAt::LowerLeft,
            vertical,
        ),
        panel("Pitch", "PSD ((rad/s²)²/Hz)", LegendAt::UpperLeft, pitch),
    ];
    if !roll.is_empty() {
        panels.push(panel(
            "Roll",
            "PSD ((rad/s²)²/Hz)",
            LegendAt::UpperLeft,
            roll,
        ));
    }
    render(
        &format!("Body acceleration PSD per speed — {source}"),
        &panels,
    )
}

/// Comfort (a_v and a_wz) and the dynamic load coefficients, front and rear, against speed: the
/// rows of the report's `speed_sweep`.
///
/// # Errors
/// [`ChartError::NoData`] when the sweep is empty.
pub fn speed_sweep_chart(sweep: &[SweepRow], source: &str) -> Result<Rendered, ChartError> {
    if sweep.is_empty() {
        return Err(ChartError::NoData("the speed sweep is empty".into()));
    }
    // A `null` figure (a speed the road's band does not cover) breaks the line there.
    let line = |i: usize, name: &str, f: fn(&SweepRow) -> Option<f64>| Series {
        name: Some(name.into()),
        colour: colour(i),
        mark: Mark::Line {
            points: sweep
                .iter()
                .map(|p| (p.speed_kmh, f(p).unwrap_or(f64::NAN)))
                .collect(),
            width: 2,
        },
    };
    let speed = || Axis::new("Speed (km/h)", Scale::Linear);
    let comfort = Panel {
        axes: Axes {
            caption: "Ride comfort (ISO 2631-1, seated)".into(),
            x: speed(),
            y: Axis::new("Acceleration (m/s²)", Scale::Linear),
            legend: LegendAt::LowerRight,
        },
        series: vec![
            line(0, "Vibration total value a_v", |p| {
                p.vibration_total_value_m_s2
            }),
            line(1, "Weighted vertical RMS a_wz", |p| {
                p.weighted_vertical_rms_m_s2
            }),
        ],
    };
    let dlc = Panel {
        axes: Axes {
            caption: "Road holding: dynamic load coefficient σ_F / W".into(),
            x: speed(),
            y: Axis::new("DLC (–)", Scale::Linear),
            legend: LegendAt::LowerRight,
        },
        series: match sweep.iter().find_map(|r| r.wheels.as_ref()) {
            // A vehicle on axles: one line per wheel.
            Some(wheels) => wheels
                .0
                .iter()
                .enumerate()
                .map(|(i, (name, _))| Series {
                    name: Some(name.replace('_', " ")),
                    colour: colour(2 + i),
                    mark: Mark::Line {
                        points: sweep
                            .iter()
                            .map(|p| {
                                let dlc = p.wheels.as_ref().and_then(|w| w.get(name));
                                (p.speed_kmh, dlc.map_or(f64::NAN, |l| l.dlc))
                            })
                            .collect(),
                        width: 2,
                    },
                })
                .collect(),
            None => vec![
                line(2, "Front axle", |p| p.dlc_front),
                line(3, "Rear axle", |p| p.dlc_rear),
            ],
        },
    };
    render(&format!("Speed sweep — {source}"), &[comfort, dlc])
}
