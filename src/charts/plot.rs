//! The one renderer every chart uses: stacked panels of lines, bars, shaded spans and labels on
//! linear or log axes, as SVG through plotters.
//!
//! A log axis is drawn as log10 of the values on a linear coordinate with its ticks at the
//! decades, so every panel has one coordinate type and the tick positions are chosen by this
//! crate (few, and never overlapping) rather than by the plotting library: the axis ranges,
//! ticks and tick labels are the `ticks` module's, which does not use plotters; this one draws.

use super::ticks::{coord_range, tick_label};
use super::ChartError;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::prelude::*;

/// Width of every chart (px).
pub const WIDTH_PX: u32 = 880;
/// Height of one panel (px); a chart of two panels is twice as tall plus its title.
pub const PANEL_HEIGHT_PX: u32 = 440;
/// Height of the chart title band (px).
pub const TITLE_HEIGHT_PX: u32 = 44;

const FONT: &str = "sans-serif";

/// How an axis maps values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    Linear,
    /// Base-10 logarithmic; values <= 0 are not drawn.
    Log,
}

impl Scale {
    /// The value on the drawing coordinate (log10 for a log axis); `None` when not drawable.
    pub fn to_coord(self, v: f64) -> Option<f64> {
        let c = match self {
            Scale::Linear => v,
            Scale::Log if v > 0.0 => v.log10(),
            Scale::Log => return None,
        };
        c.is_finite().then_some(c)
    }
}

/// One axis: its label (with the unit), its scale and, optionally, a fixed range of values.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pub label: String,
    pub scale: Scale,
    /// `None`: from the data (whole decades on a log axis, rounded ticks on a linear one).
    pub range: Option<[f64; 2]>,
}

impl Axis {
    pub fn new(label: impl Into<String>, scale: Scale) -> Self {
        Self {
            label: label.into(),
            scale,
            range: None,
        }
    }
    pub fn with_range(mut self, lo: f64, hi: f64) -> Self {
        self.range = Some([lo, hi]);
        self
    }
}

/// Where a panel's legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LegendAt {
    UpperRight,
    UpperLeft,
    LowerLeft,
    LowerRight,
}

/// One panel's caption and axes.
#[derive(Debug, Clone, PartialEq)]
pub struct Axes {
    pub caption: String,
    pub x: Axis,
    pub y: Axis,
    pub legend: LegendAt,
}

/// What a series draws.
#[derive(Debug, Clone, PartialEq)]
pub enum Mark {
    /// A line through the points; a point not drawable on the axes (non-finite, or <= 0 on a
    /// log axis) breaks the line there. One polyline vertex per drawn point.
    Line { points: Vec<(f64, f64)>, width: u32 },
    /// Bars `[x0, x1, height]` from the bottom of the axis; one rectangle per bar.
    Bars(Vec<[f64; 3]>),
    /// Shaded spans `[x0, x1]` over the panel's whole height, each at least a pixel wide; one
    /// rectangle per span.
    Spans(Vec<[f64; 2]>),
    /// Ring markers (circles of `radius` px, not filled) at points; one circle per drawable
    /// point.
    Points {
        points: Vec<(f64, f64)>,
        radius: u32,
    },
    /// A text label at a point.
    Text { at: (f64, f64), text: String },
}

/// One series of a panel: a legend entry (or none), a colour and a mark.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub name: Option<String>,
    pub colour: RGBColor,
    pub mark: Mark,
}

/// The pixel rectangle of a panel's plotting area and the coordinate range drawn in it (log10
/// of the values on a log axis), for a caller that needs to place or check a value: `x_coord[0]`
/// is at pixel `x_px[0]`, `y_coord[0]` at `y_px[1]` (the bottom).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    pub x_px: [i32; 2],
    pub y_px: [i32; 2],
    pub x_coord: [f64; 2],
    pub y_coord: [f64; 2],
}

/// A rendered chart: the SVG document and the frame of each panel, top to bottom.
#[derive(Debug, Clone, PartialEq)]
pub struct Rendered {
    pub svg: String,
    pub frames: Vec<Frame>,
}

/// One panel: axes and series.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    pub axes: Axes,
    pub series: Vec<Series>,
}

/// Panels stacked top to bottom under one title.
///
/// # Errors
/// [`ChartError::NoData`] when a panel has no drawable point; [`ChartError::Draw`] when the
/// plotting library fails.
pub fn render(title: &str, panels: &[Panel]) -> Result<Rendered, ChartError> {
    let ranges = panels
        .iter()
        .map(|p| Ok((coord_range(p, true)?, coord_range(p, false)?)))
        .collect::<Result<Vec<_>, ChartError>>()?;
    let height = TITLE_HEIGHT_PX + PANEL_HEIGHT_PX * panels.len() as u32;
    let mut svg = String::new();
    let mut frames = Vec::with_capacity(panels.len());
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH_PX, height)).into_drawing_area();
        root.fill(&WHITE).map_err(draw)?;
        let root = root
            .titled(title, (FONT, 22).into_font().color(&BLACK))
            .map_err(draw)?;
        let areas = root.split_evenly((panels.len(), 1));
        for ((area, panel), (xr, yr)) in areas.iter().zip(panels).zip(ranges) {
            frames.push(draw_panel(area, panel, xr, yr)?);
        }
        root.present().map_err(draw)?;
    }
    Ok(Rendered { svg, frames })
}

/// A linear coordinate whose ticks are given: `v` maps to
/// `limit.0 + round((v - lo) / (hi - lo) * (limit.1 - limit.0))`.
struct Coord {
    lo: f64,
    hi: f64,
    ticks: Vec<f64>,
}

impl Ranged for Coord {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let t = (v - self.lo) / (self.hi - self.lo);
        limit.0 + (t * f64::from(limit.1 - limit.0)).round() as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, _hint: Hint) -> Vec<f64> {
        self.ticks.clone()
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    panel: &Panel,
    (xr, xt): ([f64; 2], Vec<f64>),
    (yr, yt): ([f64; 2], Vec<f64>),
) -> Result<Frame, ChartError>
where
    DB::ErrorType: 'static,
{
    let (xs, ys) = (panel.axes.x.scale, panel.axes.y.scale);
    let x = Coord {
        lo: xr[0],
        hi: xr[1],
        ticks: xt,
    };
    let y = Coord {
        lo: yr[0],
        hi: yr[1],
        ticks: yt,
    };
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.axes.caption, (FONT, 17))
        .margin_top(6)
        .margin_left(10)
        .margin_right(28)
        .margin_bottom(8)
        .x_label_area_size(52)
        .y_label_area_size(84)
        .build_cartesian_2d(x, y)
        .map_err(draw)?;
    let grid = RGBColor(200, 200, 200);
    let x_fmt = move |v: &f64| tick_label(*v, xs);
    let y_fmt = move |v: &f64| tick_label(*v, ys);
    chart
        .configure_mesh()
        .x_desc(panel.axes.x.label.as_str())
        .y_desc(panel.axes.y.label.as_str())
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 15))
        .bold_line_style(grid.stroke_width(1))
        .light_line_style(TRANSPARENT)
        .draw()
        .map_err(draw)?;

    let bottom = yr[0];
    let mut legend = false;
    for s in &panel.series {
        let colour = s.colour;
        let anno = match &s.mark {
            Mark::Line { points, width } => {
                let runs = runs(points, xs, ys);
                let width = *width;
                let a = chart
                    .draw_series(
                        runs.into_iter()
                            .map(|r| PathElement::new(r, colour.stroke_width(width))),
                    )
                    .map_err(draw)?;
                Some((a, Sample::Line(width)))
            }
            Mark::Bars(bars) => {
                let rects = bars.iter().filter_map(|&[x0, x1, h]| {
                    let (x0, x1, h) = (xs.to_coord(x0)?, xs.to_coord(x1)?, ys.to_coord(h)?);
                    Some(Rectangle::new(
                        [(x0, bottom), (x1, h)],
                        colour.mix(0.85).filled(),
                    ))
                });
                Some((chart.draw_series(rects).map_err(draw)?, Sample::Box))
            }
            Mark::Spans(spans) => {
                // At least a pixel wide, so that a span narrower than a pixel still shows.
                let px = chart.plotting_area().get_pixel_range().0;
                let one_px = (xr[1] - xr[0]) / f64::from((px.end - px.start - 1).max(1));
                let rects = spans.iter().filter_map(|&[x0, x1]| {
                    let (x0, x1) = (xs.to_coord(x0)?, xs.to_coord(x1)?);
                    let x1 = x1.max(x0 + one_px);
                    Some(Rectangle::new(
                        [(x0.max(xr[0]), yr[0]), (x1.min(xr[1]), yr[1])],
                        colour.mix(0.25).filled(),
                    ))
                });
                Some((chart.draw_series(rects).map_err(draw)?, Sample::Box))
            }
            Mark::Points { points, radius } => {
                let r = *radius as i32;
                let rings = points.iter().filter_map(|&(x, y)| {
                    let (x, y) = (xs.to_coord(x)?, ys.to_coord(y)?);
                    Some(Circle::new((x, y), r, colour.stroke_width(2)))
                });
                let a = chart.draw_series(rings).map_err(draw)?;
                Some((a, Sample::Ring(r)))
            }
            Mark::Text { at, text } => {
                if let (Some(x), Some(y)) = (xs.to_coord(at.0), ys.to_coord(at.1)) {
                    let style = (FONT, 14).into_font().color(&colour);
                    chart
                        .draw_series(std::iter::once(plotters::element::Text::new(
                            text.clone(),
                            (x, y),
                            style,
                        )))
                        .map_err(draw)?;
                }
                None
            }
        };
        if let (Some((anno, sample)), Some(name)) = (anno, &s.name) {
            legend = true;
            let anno = anno.label(name.as_str());
            match sample {
                Sample::Box => {
                    anno.legend(move |(x, y)| {
                        Rectangle::new([(x, y - 6), (x + 18, y + 6)], colour.mix(0.6).filled())
                    });
                }
                Sample::Line(width) => {
                    anno.legend(move |(x, y)| {
                        PathElement::new(
                            vec![(x, y), (x + 18, y)],
                            colour.stroke_width(width.max(2)),
                        )
                    });
                }
                Sample::Ring(r) => {
                    anno.legend(move |(x, y)| Circle::new((x + 9, y), r, colour.stroke_width(2)));
                }
            }
        }
    }
    if legend {
        let position = match panel.axes.legend {
            LegendAt::UpperRight => SeriesLabelPosition::UpperRight,
            LegendAt::UpperLeft => SeriesLabelPosition::UpperLeft,
            LegendAt::LowerLeft => SeriesLabelPosition::LowerLeft,
            LegendAt::LowerRight => SeriesLabelPosition::LowerRight,
        };
        chart
            .configure_series_labels()
            .position(position)
            .margin(10)
            .label_font((FONT, 14))
            .background_style(WHITE.mix(0.9))
            .border_style(RGBColor(120, 120, 120))
            .draw()
            .map_err(draw)?;
    }
    let (px, py) = chart.plotting_area().get_pixel_range();
    Ok(Frame {
        // plotters maps onto the first to the last pixel, the y axis upwards.
        x_px: [px.start, px.end - 1],
        y_px: [py.start, py.end - 1],
        x_coord: xr,
        y_coord: yr,
    })
}

/// A legend entry's sample: a line of a width, a filled box (bars, spans) or a ring of a radius.
#[derive(Clone, Copy)]
enum Sample {
    Line(u32),
    Box,
    Ring(i32),
}

fn draw<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> ChartError {
    ChartError::Draw(e.to_string())
}

/// The drawable runs of a line: consecutive points both of whose coordinates map.
fn runs(points: &[(f64, f64)], xs: Scale, ys: Scale) -> Vec<Vec<(f64, f64)>> {
    let mut out = vec![Vec::new()];
    for &(x, y) in points {
        match (xs.to_coord(x), ys.to_coord(y)) {
            (Some(x), Some(y)) => out.last_mut().expect("never empty").push((x, y)),
            _ if out.last().is_some_and(|r| !r.is_empty()) => out.push(Vec::new()),
            _ => {}
        }
    }
    out.retain(|r| !r.is_empty());
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_breaks_where_a_point_cannot_be_drawn() {
        let pts = [
            (1.0, 1.0),
            (2.0, f64::NAN),
            (3.0, 2.0),
            (4.0, 3.0),
            (5.0, -1.0),
        ];
        let r = runs(&pts, Scale::Log, Scale::Log);
        assert_eq!(r.iter().map(Vec::len).collect::<Vec<_>>(), vec![1, 2]);
    }
}
