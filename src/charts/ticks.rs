//! The axes' coordinate ranges and ticks: which values an axis spans, where its ticks go (few,
//! and never overlapping) and how they are labelled. No drawing and no plotters here: the
//! renderer ([`super::plot`]) draws what this module chooses.

use super::plot::{Mark, Panel, Scale};
use super::ChartError;

/// Most ticks on a linear axis.
const MAX_LINEAR_TICKS: usize = 7;
/// Most decades labelled on a log axis (beyond it every second or third decade is labelled).
const MAX_DECADE_TICKS: usize = 8;

/// Every drawable coordinate of a panel on one axis (x when `along_x`).
fn coords(panel: &Panel, along_x: bool) -> Vec<f64> {
    let scale = if along_x {
        panel.axes.x.scale
    } else {
        panel.axes.y.scale
    };
    let mut v = Vec::new();
    for s in &panel.series {
        match &s.mark {
            Mark::Line { points, .. } | Mark::Points { points, .. } => {
                v.extend(points.iter().map(|p| if along_x { p.0 } else { p.1 }))
            }
            Mark::Bars(bars) if along_x => v.extend(bars.iter().flat_map(|b| [b[0], b[1]])),
            Mark::Bars(bars) => v.extend(bars.iter().map(|b| b[2])),
            Mark::Spans(spans) if along_x => v.extend(spans.iter().flat_map(|s| [s[0], s[1]])),
            Mark::Spans(_) | Mark::Text { .. } => {}
        }
    }
    v.into_iter().filter_map(|x| scale.to_coord(x)).collect()
}

/// The coordinate range of one axis and its ticks.
pub(super) fn coord_range(
    panel: &Panel,
    along_x: bool,
) -> Result<([f64; 2], Vec<f64>), ChartError> {
    let axis = if along_x {
        &panel.axes.x
    } else {
        &panel.axes.y
    };
    let [lo, hi] = match axis.range {
        Some([a, b]) => match (axis.scale.to_coord(a), axis.scale.to_coord(b)) {
            (Some(a), Some(b)) if b > a => [a, b],
            _ => return Err(ChartError::Draw(format!("bad range for {}", axis.label))),
        },
        None => {
            let v = coords(panel, along_x);
            let (lo, hi) = v
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                    (a.min(x), b.max(x))
                });
            if !lo.is_finite() {
                return Err(ChartError::NoData(format!(
                    "{}: no value to draw on the axis {}",
                    panel.axes.caption, axis.label
                )));
            }
            match axis.scale {
                // x spans the data; y (log) whole decades, (linear) from zero to a tick.
                Scale::Log if along_x && hi > lo => [lo, hi],
                Scale::Log => {
                    let (a, b) = (lo.floor(), hi.ceil());
                    [a, if b > a { b } else { a + 1.0 }]
                }
                Scale::Linear if along_x => {
                    if hi > lo {
                        [lo, hi]
                    } else {
                        [lo - 0.5, lo + 0.5]
                    }
                }
                Scale::Linear => {
                    let lo = lo.min(0.0);
                    let hi = if hi > lo { hi } else { lo + 1.0 };
                    let step = nice_step((hi - lo) * 1.08);
                    [
                        (lo / step).floor() * step,
                        ((hi * 1.08) / step).ceil() * step,
                    ]
                }
            }
        }
    };
    let ticks = match axis.scale {
        Scale::Log => decade_ticks(lo, hi),
        Scale::Linear => linear_ticks(lo, hi),
    };
    Ok(([lo, hi], ticks))
}

/// A 1, 2, 2.5 or 5 times a power of ten step giving at most [`MAX_LINEAR_TICKS`] ticks over
/// `span` (2.5: a speed axis of 15 to 150 km/h gets ticks every 25 km/h, not three at 50).
fn nice_step(span: f64) -> f64 {
    let raw = span / (MAX_LINEAR_TICKS - 1) as f64;
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 2.5, 5.0, 10.0]
        .into_iter()
        .map(|m| m * p)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * p)
}

fn linear_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let step = nice_step(hi - lo);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// The decades within `[lo, hi]` (log10 units), every second or third one on a long axis.
fn decade_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let (first, last) = (lo.ceil() as i64, hi.floor() as i64);
    let count = (last - first + 1).max(1) as usize;
    let every = count.div_ceil(MAX_DECADE_TICKS).max(1) as i64;
    (first..=last)
        .filter(|k| (k - first) % every == 0)
        .map(|k| k as f64)
        .collect()
}

/// A tick label: the value on a linear axis; 0.1, 1, 10, 100 or 10ⁿ on a log axis.
pub(super) fn tick_label(coord: f64, scale: Scale) -> String {
    match scale {
        Scale::Linear => {
            let s = format!("{:.6}", coord);
            let s = s.trim_end_matches('0').trim_end_matches('.');
            if s == "-0" {
                "0".into()
            } else {
                s.into()
            }
        }
        Scale::Log => {
            let k = coord.round() as i64;
            match k {
                -1 => "0.1".into(),
                0 => "1".into(),
                1 => "10".into(),
                2 => "100".into(),
                _ => format!("10{}", superscript(k)),
            }
        }
    }
}

/// The exponent `k` in superscript digits, with `⁻` when negative: `⁻¹²` for -12.
pub(super) fn superscript(k: i64) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut s: String = k
        .unsigned_abs()
        .to_string()
        .bytes()
        .map(|b| DIGITS[(b - b'0') as usize])
        .collect();
    if k < 0 {
        s.insert(0, '⁻');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_few_and_round() {
        assert_eq!(linear_ticks(0.0, 10.0), vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        assert_eq!(
            linear_ticks(15.0, 150.0),
            vec![25.0, 50.0, 75.0, 100.0, 125.0, 150.0]
        );
        assert_eq!(decade_ticks(-9.0, 0.0).len(), 5);
        assert_eq!(tick_label(-3.0, Scale::Log), "10⁻³");
        assert_eq!(tick_label(2.5, Scale::Linear), "2.5");
        assert_eq!(tick_label(-1e-12, Scale::Linear), "0");
    }
}
