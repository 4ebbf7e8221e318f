//! The one chart stack: a line chart described as data ([`LineChart`]), drawn by one function on
//! any plotters backend, so the landscape plot and the simulation plot (SVG) and the assembly
//! guide (PDF, through [`super::pdf_backend`]) draw their charts the same way.

use plotters::coord::Shift;
use plotters::prelude::*;

/// A plotters error as the message the commands report.
pub(super) fn plot_error(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// A `#rrggbb` colour for plotters.
pub(super) fn rgb(hex: &str) -> RGBColor {
    let channel = |i: usize| u8::from_str_radix(&hex[i..i + 2], 16).unwrap_or(0);
    RGBColor(channel(1), channel(3), channel(5))
}

/// One curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// Legend text; none keeps it out of the legend.
    pub label: Option<String>,
    /// Points (x, y) in data units.
    pub points: Vec<(f64, f64)>,
    /// Its colour.
    pub color: RGBColor,
    /// Dashed, for a reference curve.
    pub dashed: bool,
}

/// A marked point with a label beside it.
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// Position in data units.
    pub at: (f64, f64),
    /// Label.
    pub label: String,
}

/// A vertical line across the chart, labelled at its top.
#[derive(Debug, Clone, PartialEq)]
pub struct Guide {
    /// Where (data units).
    pub x: f64,
    /// Label; empty for none.
    pub label: String,
    /// Its colour.
    pub color: RGBColor,
}

/// A line chart as data.
#[derive(Debug, Clone, PartialEq)]
pub struct LineChart {
    /// Caption above the frame.
    pub caption: String,
    /// Axis titles.
    pub x_label: String,
    /// Axis titles.
    pub y_label: String,
    /// The x range shown.
    pub x_range: (f64, f64),
    /// The y range shown.
    pub y_range: (f64, f64),
    /// The curves.
    pub curves: Vec<Curve>,
    /// The marked points.
    pub markers: Vec<Marker>,
    /// The vertical lines.
    pub guides: Vec<Guide>,
    /// A line at y = 0.
    pub zero_line: bool,
}

impl LineChart {
    /// An empty chart over the ranges of `curves` (y padded by `pad` of its span, and always
    /// showing 0 when `zero_line`).
    pub fn fitted(caption: &str, x_label: &str, y_label: &str, curves: Vec<Curve>, pad: f64, zero_line: bool) -> Self {
        let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        for &(x, y) in curves.iter().flat_map(|c| c.points.iter()) {
            (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
        }
        if zero_line {
            (y0, y1) = (y0.min(0.0), y1.max(0.0));
        }
        let span = (y1 - y0).max(1e-9);
        let x_span = if x1 > x0 { (x0, x1) } else { (x0 - 0.5, x0 + 0.5) };
        LineChart {
            caption: caption.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x_range: x_span,
            y_range: (y0 - pad * span, y1 + pad * span),
            curves,
            markers: Vec::new(),
            guides: Vec::new(),
            zero_line,
        }
    }
}

/// Sizes of a chart's parts in the backend's pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChartStyle {
    /// Caption font size.
    pub caption: u32,
    /// Tick, axis and marker label font size.
    pub label: u32,
    /// Margin around the chart.
    pub margin: u32,
    /// Room for the x axis labels.
    pub x_area: u32,
    /// Room for the y axis labels.
    pub y_area: u32,
    /// Curve width.
    pub line: u32,
    /// Marker radius.
    pub marker: u32,
}

impl ChartStyle {
    /// A chart on a page of the guide, in pixels of [`super::pdf_backend::MM_PER_PIXEL`]:
    /// 3 mm captions, 2.4 mm (7 pt) labels.
    pub const PAGE: ChartStyle =
        ChartStyle { caption: 30, label: 24, margin: 20, x_area: 70, y_area: 120, line: 4, marker: 8 };
    /// The SVG plots, 1000 pixels wide.
    pub const SVG: ChartStyle =
        ChartStyle { caption: 18, label: 14, margin: 12, x_area: 40, y_area: 70, line: 2, marker: 5 };
}

/// Draws `chart` into `area` with the sizes of `style`.
pub fn draw_line_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &LineChart,
    style: &ChartStyle,
) -> Result<(), String> {
    let (x0, x1) = chart.x_range;
    let (y0, y1) = chart.y_range;
    let mut context = ChartBuilder::on(area)
        .margin(style.margin)
        .x_label_area_size(style.x_area)
        .y_label_area_size(style.y_area)
        .caption(&chart.caption, ("sans-serif", style.caption))
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(plot_error)?;
    context
        .configure_mesh()
        .x_desc(&chart.x_label)
        .y_desc(&chart.y_label)
        .label_style(("sans-serif", style.label))
        .axis_desc_style(("sans-serif", style.label))
        .draw()
        .map_err(plot_error)?;
    if chart.zero_line {
        context.draw_series(LineSeries::new([(x0, 0.0), (x1, 0.0)], BLACK.mix(0.4))).map_err(plot_error)?;
    }
    let mut labelled = false;
    for curve in &chart.curves {
        let line = curve.color.stroke_width(style.line);
        let points = curve.points.iter().copied();
        let drawn = if curve.dashed {
            context.draw_series(DashedLineSeries::new(points, 5 * style.line, 3 * style.line, line))
        } else {
            context.draw_series(LineSeries::new(points, line))
        }
        .map_err(plot_error)?;
        if let Some(label) = &curve.label {
            // The legend's sample is drawn as the curve is: a line, or two dashes.
            let line_width = style.line as i32;
            let entry = drawn.label(label.clone());
            if curve.dashed {
                let (dash, gap) = (5 * line_width, 3 * line_width);
                entry.legend(move |at| {
                    EmptyElement::at(at)
                        + PathElement::new(vec![(0, 0), (dash, 0)], line)
                        + PathElement::new(vec![(dash + gap, 0), (2 * dash + gap, 0)], line)
                });
            } else {
                let length = 12 * line_width;
                entry.legend(move |(x, y)| PathElement::new(vec![(x, y), (x + length, y)], line));
            }
            labelled = true;
        }
    }
    let (radius, offset) = (style.marker as i32, (style.marker as i32 + 3, -(style.label as i32)));
    context
        .draw_series(chart.markers.iter().map(|marker| {
            EmptyElement::at(marker.at)
                + Circle::new((0, 0), radius, BLACK.filled())
                + Text::new(marker.label.clone(), offset, ("sans-serif", style.label))
        }))
        .map_err(plot_error)?;
    for guide in &chart.guides {
        context
            .draw_series(LineSeries::new([(guide.x, y0), (guide.x, y1)], guide.color.mix(0.35)))
            .map_err(plot_error)?;
        if !guide.label.is_empty() {
            context
                .draw_series(std::iter::once(Text::new(
                    guide.label.clone(),
                    (guide.x, y1),
                    ("sans-serif", style.label),
                )))
                .map_err(plot_error)?;
        }
    }
    if labelled {
        let place = legend_place(chart, context.plotting_area().dim_in_pixel(), style);
        context
            .configure_series_labels()
            .position(place)
            .label_font(("sans-serif", style.label))
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .draw()
            .map_err(plot_error)?;
    }
    Ok(())
}

/// The legend's places, in the order taken when several are equally clear.
const LEGEND_PLACES: [SeriesLabelPosition; 6] = [
    SeriesLabelPosition::UpperRight,
    SeriesLabelPosition::UpperLeft,
    SeriesLabelPosition::MiddleRight,
    SeriesLabelPosition::MiddleLeft,
    SeriesLabelPosition::LowerRight,
    SeriesLabelPosition::LowerLeft,
];
/// What covering a marker or a guide's label costs against a stretch of curve (curve pieces of
/// [`CURVE_STEP`] pixels each cost 1): a hidden label is worse than a hidden bit of line.
const LABEL_COST: usize = 1000;
/// Curves are sampled at most this far apart (pixels).
const CURVE_STEP: f64 = 4.0;
/// Plotters' legend layout: the sample's width, the padding inside the box, its offset from
/// the plot's edges (pixels).
const LEGEND_SAMPLE: f64 = 30.0;
const LEGEND_PADDING: f64 = 10.0;
const LEGEND_OFFSET: f64 = 5.0;
/// A label's width per character and its line's height, in font sizes.
const CHAR_WIDTH: f64 = 0.6;
const LINE_HEIGHT: f64 = 1.25;

/// Where the legend covers least of `chart` drawn in a plot `plot` pixels wide and tall: no
/// marker or guide label if it can, then as little curve as it can.
fn legend_place(chart: &LineChart, plot: (u32, u32), style: &ChartStyle) -> SeriesLabelPosition {
    let (w, h) = (f64::from(plot.0), f64::from(plot.1));
    let font = f64::from(style.label);
    let labels: Vec<&String> = chart.curves.iter().filter_map(|curve| curve.label.as_ref()).collect();
    let widest = labels.iter().map(|label| label.chars().count()).max().unwrap_or(0) as f64;
    let size = (
        CHAR_WIDTH * font * widest + LEGEND_SAMPLE + 2.0 * LEGEND_PADDING,
        LINE_HEIGHT * font * labels.len() as f64 + 2.0 * LEGEND_PADDING,
    );
    let (x0, x1) = chart.x_range;
    let (y0, y1) = chart.y_range;
    let pixel = |(x, y): (f64, f64)| ((x - x0) / (x1 - x0) * w, (y1 - y) / (y1 - y0) * h);
    let text = |at: (f64, f64), label: &str| {
        let width = CHAR_WIDTH * font * label.chars().count() as f64;
        ((at.0, at.1 - font), (at.0 + width, at.1))
    };
    // Boxes of the labels drawn on the plot, pixels from its upper-left corner.
    let mut label_boxes = Vec::new();
    for marker in &chart.markers {
        let (x, y) = pixel(marker.at);
        let offset = f64::from(style.marker) + 3.0;
        label_boxes.push(((x - offset, y - font - offset), (x + offset, y + offset)));
        label_boxes.push(text((x + offset, y), &marker.label));
    }
    for guide in chart.guides.iter().filter(|guide| !guide.label.is_empty()) {
        let (x, _) = pixel((guide.x, y1));
        label_boxes.push(text((x, font), &guide.label));
    }
    let mut samples = Vec::new();
    for curve in &chart.curves {
        for pair in curve.points.windows(2) {
            let (a, b) = (pixel(pair[0]), pixel(pair[1]));
            let pieces = ((b.0 - a.0).hypot(b.1 - a.1) / CURVE_STEP).ceil().clamp(1.0, 1e4) as usize;
            samples.extend((0..pieces).map(|k| {
                let t = k as f64 / pieces as f64;
                (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
            }));
        }
        samples.extend(curve.points.last().map(|&p| pixel(p)));
    }
    let cost = |place: &SeriesLabelPosition| {
        let left = match place {
            SeriesLabelPosition::UpperLeft | SeriesLabelPosition::MiddleLeft | SeriesLabelPosition::LowerLeft => {
                LEGEND_OFFSET
            }
            _ => w - size.0 - LEGEND_OFFSET,
        };
        let top = match place {
            SeriesLabelPosition::UpperLeft | SeriesLabelPosition::UpperRight => LEGEND_OFFSET,
            SeriesLabelPosition::MiddleLeft | SeriesLabelPosition::MiddleRight => 0.5 * (h - size.1),
            _ => h - size.1 - LEGEND_OFFSET,
        };
        let (lo, hi) = ((left, top), (left + size.0, top + size.1));
        let inside = |&(x, y): &(f64, f64)| lo.0 <= x && x <= hi.0 && lo.1 <= y && y <= hi.1;
        let overlaps = |(a, b): &((f64, f64), (f64, f64))| a.0 < hi.0 && lo.0 < b.0 && a.1 < hi.1 && lo.1 < b.1;
        LABEL_COST * label_boxes.iter().filter(|b| overlaps(b)).count() + samples.iter().filter(|p| inside(p)).count()
    };
    let costs: Vec<usize> = LEGEND_PLACES.iter().map(cost).collect();
    let best = (0..LEGEND_PLACES.len()).min_by_key(|&k| (costs[k], k)).expect("a place");
    LEGEND_PLACES[best].clone()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 100 x 100 chart with a labelled curve through `points` and guides at `guides`.
    fn chart(points: Vec<(f64, f64)>, guides: &[f64]) -> LineChart {
        let curve = Curve { label: Some("total U_T".into()), points, color: BLACK, dashed: false };
        let mut chart = LineChart::fitted("energy", "L", "U", vec![curve], 0.0, false);
        (chart.x_range, chart.y_range) = ((0.0, 100.0), (0.0, 100.0));
        chart.guides = guides.iter().map(|&x| Guide { x, label: "L0".into(), color: BLACK }).collect();
        chart
    }

    fn place(chart: &LineChart) -> SeriesLabelPosition {
        legend_place(chart, (800, 600), &ChartStyle::SVG)
    }

    #[test]
    fn the_legend_goes_upper_right_where_nothing_is() {
        let along_the_bottom = (0..=100).map(|k| (f64::from(k), 5.0)).collect();
        assert_eq!(place(&chart(along_the_bottom, &[50.0])), SeriesLabelPosition::UpperRight);
    }

    /// The prototype's energy chart labels L0 at its top right: the legend moves off it.
    #[test]
    fn the_legend_leaves_a_guides_label_uncovered() {
        let along_the_bottom: Vec<(f64, f64)> = (0..=100).map(|k| (f64::from(k), 5.0)).collect();
        assert_eq!(place(&chart(along_the_bottom.clone(), &[97.0])), SeriesLabelPosition::UpperLeft);
        assert_eq!(place(&chart(along_the_bottom, &[2.0, 97.0])), SeriesLabelPosition::MiddleRight);
    }

    /// Where every place has a label clear, the legend covers the least curve.
    #[test]
    fn the_legend_covers_the_least_curve() {
        // Down the left edge and across the middle: the upper right is clear.
        let mut points: Vec<(f64, f64)> = (0..=100).map(|k| (1.0, f64::from(k))).collect();
        points.extend((0..=100).map(|k| (f64::from(k), 50.0)));
        assert_eq!(place(&chart(points.clone(), &[])), SeriesLabelPosition::UpperRight);
        // A second stretch through the upper right sends it to the lower right.
        points.extend((0..=100).map(|k| (80.0 + 0.2 * f64::from(k), 99.0)));
        assert_eq!(place(&chart(points, &[])), SeriesLabelPosition::LowerRight);
    }
}
