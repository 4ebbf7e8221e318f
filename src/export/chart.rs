//! The one chart stack: a line chart described as data ([`LineChart`]), drawn by one function on
//! any plotters backend, so the landscape plot and the simulation plot (SVG) and the assembly
//! guide (PDF, through [`super::pdf_backend`]) draw their charts the same way.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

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

/// Draws `chart` into `area` with the sizes of `style`. Its legend goes inside the plot where
/// it hides nothing, else in a column beside it.
pub fn draw_line_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &LineChart,
    style: &ChartStyle,
) -> Result<(), String> {
    let size = area.dim_in_pixel();
    let caption = TextStyle::from(("sans-serif", style.caption).into_font());
    let caption_height = area.estimate_text_size(&chart.caption, &caption).map_or(style.caption, |(_, height)| height);
    let whole_plot = plot_size(size, caption_height, style);
    // The legend at a corner of the plot, or the column beside it that it takes.
    let (plot_area, legend) = match Legend::of(chart) {
        None => (area.clone(), None),
        Some(legend) => match legend.place(chart, whole_plot, style) {
            LegendPlace::Inside(corner) => (area.clone(), Some((legend, LegendArea::Corner(corner)))),
            place @ LegendPlace::Beside => {
                let width = legend.column_width(place, whole_plot.1, style);
                let (plot_area, column) = area.split_horizontally(size.0.saturating_sub(width));
                (plot_area, Some((legend, LegendArea::Column(column))))
            }
        },
    };
    let (x0, x1) = chart.x_range;
    let (y0, y1) = chart.y_range;
    let mut context = ChartBuilder::on(&plot_area)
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
    for curve in &chart.curves {
        let line = curve.color.stroke_width(style.line);
        let points = curve.points.iter().copied();
        if curve.dashed {
            context.draw_series(DashedLineSeries::new(points, 5 * style.line, 3 * style.line, line))
        } else {
            context.draw_series(LineSeries::new(points, line))
        }
        .map_err(plot_error)?;
    }
    // The plot's corners in pixels of the backend.
    let (xs, ys) = context.plotting_area().get_pixel_range();
    let plot = (f64::from(xs.end - xs.start), f64::from(ys.end - ys.start));
    let radius = style.marker as i32;
    let labels = marker_labels(chart, plot, style);
    context
        .draw_series(chart.markers.iter().zip(&labels).map(|(marker, label)| {
            let offset = (label.0.0.round() as i32, label.0.1.round() as i32);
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
    let Some((legend, at)) = legend else { return Ok(()) };
    match at {
        LegendArea::Corner(corner) => {
            let size = legend.inside_size(style);
            let (left, top) = corner.at(plot, size);
            let base = plot_area.get_base_pixel();
            legend.draw(
                &plot_area,
                (left + f64::from(xs.start - base.0), top + f64::from(ys.start - base.1)),
                size,
                style,
            )
        }
        LegendArea::Column(column) => {
            let top = f64::from(ys.start - column.get_base_pixel().1).max(0.0);
            legend.draw(&column, (0.0, top), legend.beside_size(plot.1, style), style)
        }
    }
}

/// The width (pixels) of the column beside the plot that `chart`'s legend takes in an area
/// `size` pixels wide and tall, its margin included: 0 where the legend goes inside the plot,
/// hiding nothing, or where there is none. A figure this much wider keeps its plot as wide.
pub fn legend_column_width(chart: &LineChart, size: (u32, u32), style: &ChartStyle) -> u32 {
    Legend::of(chart).map_or(0, |legend| {
        let plot = plot_size(size, style.caption, style);
        legend.column_width(legend.place(chart, plot, style), plot.1, style)
    })
}

/// The plot's size (pixels) as plotters lays a chart out in an area `size` pixels wide and tall
/// with `style`, its caption's line `caption` pixels high: the margins, the caption's line and
/// the axes' label areas taken off.
fn plot_size((w, h): (u32, u32), caption: u32, style: &ChartStyle) -> (f64, f64) {
    let title = caption + 2 * (caption / 2).min(5);
    let margins = 2 * style.margin;
    (f64::from(w.saturating_sub(margins + style.y_area)), f64::from(h.saturating_sub(margins + title + style.x_area)))
}

/// A box in pixels: its upper-left and lower-right corners.
type PixelBox = ((f64, f64), (f64, f64));

/// Whether two boxes overlap; boxes that only touch do not.
fn overlap(a: &PixelBox, b: &PixelBox) -> bool {
    a.0.0 < b.1.0 && b.0.0 < a.1.0 && a.0.1 < b.1.1 && b.0.1 < a.1.1
}

/// Where each marker's label goes in a plot `plot` pixels wide and tall: its text box's offset
/// from the marker's centre and the box in the plot's pixels. Each takes the first place by its
/// marker (right, left, upper and lower right, above, below, upper and lower left) where it
/// meets no marker and no label placed before it and stays in the plot, and the right if none
/// is clear, so that the numbers of states close together stay apart.
fn marker_labels(chart: &LineChart, plot: (f64, f64), style: &ChartStyle) -> Vec<((f64, f64), PixelBox)> {
    let font = f64::from(style.label);
    let (x0, x1) = chart.x_range;
    let (y0, y1) = chart.y_range;
    let pixel = |(x, y): (f64, f64)| ((x - x0) / (x1 - x0) * plot.0, (y1 - y) / (y1 - y0) * plot.1);
    let reach = f64::from(style.marker) + 3.0;
    let centres: Vec<(f64, f64)> = chart.markers.iter().map(|marker| pixel(marker.at)).collect();
    let mut taken: Vec<PixelBox> =
        centres.iter().map(|&(x, y)| ((x - reach, y - reach), (x + reach, y + reach))).collect();
    let mut placed = Vec::new();
    for (marker, &(x, y)) in chart.markers.iter().zip(&centres) {
        let width = CHAR_WIDTH * font * marker.label.chars().count() as f64;
        let (right, left) = (reach, -reach - width);
        let sides = [
            (right, -font),
            (left, -font),
            (right, -reach - font),
            (right, reach),
            (-0.5 * width, -reach - font),
            (-0.5 * width, reach),
            (left, -reach - font),
            (left, reach),
        ];
        let boxed = |(dx, dy): (f64, f64)| ((x + dx, y + dy), (x + dx + width, y + dy + font));
        let clear = |side: &(f64, f64)| {
            let b = boxed(*side);
            b.0.0 >= 0.0 && b.1.0 <= plot.0 && b.0.1 >= 0.0 && b.1.1 <= plot.1 && !taken.iter().any(|t| overlap(t, &b))
        };
        let side = sides.iter().copied().find(clear).unwrap_or(sides[0]);
        taken.push(boxed(side));
        placed.push((side, boxed(side)));
    }
    placed
}

/// The legend's padding inside its box and its offset from the plot's edges (pixels).
const LEGEND_PADDING: f64 = 10.0;
const LEGEND_OFFSET: f64 = 5.0;
/// A label's width per character, its line's height and the gap between a sample and its
/// label, in font sizes.
const CHAR_WIDTH: f64 = 0.6;
const LINE_HEIGHT: f64 = 1.25;
const SAMPLE_GAP: f64 = 0.5;
/// Curves are sampled at most this far apart (pixels) to find what a legend would cover.
const CURVE_STEP: f64 = 4.0;

/// A legend's sample line, as long as two dashes and their gap (pixels).
fn sample_length(style: &ChartStyle) -> f64 {
    13.0 * f64::from(style.line)
}

/// One line of a legend: a curve's sample, drawn as the curve is, and its label.
#[derive(Debug, Clone, PartialEq)]
struct LegendEntry {
    label: String,
    color: RGBColor,
    dashed: bool,
}

/// A chart's legend: an entry per labelled curve, in the curves' order.
#[derive(Debug, Clone, PartialEq)]
struct Legend {
    entries: Vec<LegendEntry>,
}

/// Where a legend goes: at an edge or a corner inside the plot, or in a column beside it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum LegendPlace {
    Inside(Corner),
    Beside,
}

/// Where a chart's legend is drawn: at a corner inside its plot, or in the column beside it.
enum LegendArea<A> {
    Corner(Corner),
    Column(A),
}

/// An edge or a corner inside a plot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Corner {
    UpperRight,
    UpperLeft,
    MiddleRight,
    MiddleLeft,
    LowerRight,
    LowerLeft,
}

/// The places inside the plot, in the order taken when several are clear.
const CORNERS: [Corner; 6] = [
    Corner::UpperRight,
    Corner::UpperLeft,
    Corner::MiddleRight,
    Corner::MiddleLeft,
    Corner::LowerRight,
    Corner::LowerLeft,
];

impl Corner {
    /// The upper-left corner of a legend `size` pixels wide and tall here inside a plot `plot`
    /// pixels wide and tall, from the plot's upper-left corner.
    fn at(self, plot: (f64, f64), size: (f64, f64)) -> (f64, f64) {
        let left = match self {
            Corner::UpperLeft | Corner::MiddleLeft | Corner::LowerLeft => LEGEND_OFFSET,
            _ => plot.0 - size.0 - LEGEND_OFFSET,
        };
        let top = match self {
            Corner::UpperLeft | Corner::UpperRight => LEGEND_OFFSET,
            Corner::MiddleLeft | Corner::MiddleRight => 0.5 * (plot.1 - size.1),
            _ => plot.1 - size.1 - LEGEND_OFFSET,
        };
        (left, top)
    }
}

impl Legend {
    /// The legend of `chart`'s labelled curves; none if no curve has a label.
    fn of(chart: &LineChart) -> Option<Legend> {
        let entries: Vec<LegendEntry> = chart
            .curves
            .iter()
            .filter_map(|curve| {
                Some(LegendEntry { label: curve.label.clone()?, color: curve.color, dashed: curve.dashed })
            })
            .collect();
        (!entries.is_empty()).then_some(Legend { entries })
    }

    /// A line's height and a column's width (pixels).
    fn line_and_column(&self, style: &ChartStyle) -> (f64, f64) {
        let font = f64::from(style.label);
        let widest = self.entries.iter().map(|entry| entry.label.chars().count()).max().unwrap_or(0) as f64;
        (LINE_HEIGHT * font, sample_length(style) + (SAMPLE_GAP + CHAR_WIDTH * widest) * font)
    }

    /// Its size in one column (pixels).
    fn inside_size(&self, style: &ChartStyle) -> (f64, f64) {
        let (line, column) = self.line_and_column(style);
        (column + 2.0 * LEGEND_PADDING, line * self.entries.len() as f64 + 2.0 * LEGEND_PADDING)
    }

    /// How many lines a column of a legend at most `height` pixels tall holds (at least one).
    fn lines_per_column(&self, height: f64, style: &ChartStyle) -> usize {
        let (line, _) = self.line_and_column(style);
        let fit = ((height - 2.0 * LEGEND_PADDING) / line).floor();
        (if fit >= 1.0 { fit as usize } else { 1 }).min(self.entries.len())
    }

    /// Its size beside a plot `height` pixels tall, in as many columns as it needs to fit.
    fn beside_size(&self, height: f64, style: &ChartStyle) -> (f64, f64) {
        let (line, column) = self.line_and_column(style);
        let per_column = self.lines_per_column(height, style);
        let columns = self.entries.len().div_ceil(per_column);
        (column * columns as f64 + 2.0 * LEGEND_PADDING, line * per_column as f64 + 2.0 * LEGEND_PADDING)
    }

    /// Where it hides nothing of `chart` drawn in a plot `plot` pixels wide and tall: the first
    /// place inside clear of every curve and every marker and guide label, else beside.
    fn place(&self, chart: &LineChart, plot: (f64, f64), style: &ChartStyle) -> LegendPlace {
        let size = self.inside_size(style);
        if size.0 > plot.0 || size.1 > plot.1 {
            return LegendPlace::Beside;
        }
        let drawn = Drawn::of(chart, plot, style);
        CORNERS
            .into_iter()
            .find(|corner| !drawn.meets(corner.at(plot, size), size))
            .map_or(LegendPlace::Beside, LegendPlace::Inside)
    }

    /// The width (pixels) of its column at `place`, its margin included, beside a plot
    /// `plot_height` pixels tall: 0 inside the plot.
    fn column_width(&self, place: LegendPlace, plot_height: f64, style: &ChartStyle) -> u32 {
        match place {
            LegendPlace::Inside(_) => 0,
            LegendPlace::Beside => self.beside_size(plot_height, style).0.ceil() as u32 + style.margin,
        }
    }

    /// Draws it in `area`, `size` pixels wide and tall with its upper-left corner at `at`
    /// (pixels of `area`), its lines in columns of as many as fit.
    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        at: (f64, f64),
        size: (f64, f64),
        style: &ChartStyle,
    ) -> Result<(), String> {
        let pixel = |x: f64, y: f64| (x.round() as i32, y.round() as i32);
        let corners = [pixel(at.0, at.1), pixel(at.0 + size.0, at.1 + size.1)];
        area.draw(&Rectangle::new(corners, WHITE.mix(0.9).filled())).map_err(plot_error)?;
        area.draw(&Rectangle::new(corners, BLACK)).map_err(plot_error)?;
        let (line, column) = self.line_and_column(style);
        let per_column = self.lines_per_column(size.1, style);
        let text_style =
            TextStyle::from(("sans-serif", style.label).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
        let (width, sample) = (f64::from(style.line), sample_length(style));
        for (k, entry) in self.entries.iter().enumerate() {
            let x = at.0 + LEGEND_PADDING + column * (k / per_column) as f64;
            let y = at.1 + LEGEND_PADDING + line * ((k % per_column) as f64 + 0.5);
            let stroke = entry.color.stroke_width(style.line);
            // The sample is drawn as the curve is: a line, or two dashes and their gap.
            let pieces = if entry.dashed {
                vec![(x, x + 5.0 * width), (x + 8.0 * width, sample + x)]
            } else {
                vec![(x, x + sample)]
            };
            for (from, to) in pieces {
                area.draw(&PathElement::new(vec![pixel(from, y), pixel(to, y)], stroke)).map_err(plot_error)?;
            }
            let label_at = pixel(x + sample + SAMPLE_GAP * f64::from(style.label), y);
            area.draw(&Text::new(entry.label.clone(), label_at, text_style.clone())).map_err(plot_error)?;
        }
        Ok(())
    }
}

/// What a chart draws in its plot that a legend must not hide, in pixels from the plot's
/// upper-left corner: the boxes of its markers and their labels and of its guides' labels, and
/// its curves sampled at most [`CURVE_STEP`] apart.
struct Drawn {
    label_boxes: Vec<PixelBox>,
    curve_samples: Vec<(f64, f64)>,
}

impl Drawn {
    fn of(chart: &LineChart, plot: (f64, f64), style: &ChartStyle) -> Drawn {
        let (w, h) = plot;
        let font = f64::from(style.label);
        let (x0, x1) = chart.x_range;
        let (y0, y1) = chart.y_range;
        let pixel = |(x, y): (f64, f64)| ((x - x0) / (x1 - x0) * w, (y1 - y) / (y1 - y0) * h);
        let text = |at: (f64, f64), label: &str| {
            let width = CHAR_WIDTH * font * label.chars().count() as f64;
            ((at.0, at.1 - font), (at.0 + width, at.1))
        };
        let reach = f64::from(style.marker) + 3.0;
        let mut label_boxes: Vec<PixelBox> = chart
            .markers
            .iter()
            .map(|marker| {
                let (x, y) = pixel(marker.at);
                ((x - reach, y - reach), (x + reach, y + reach))
            })
            .collect();
        label_boxes.extend(marker_labels(chart, plot, style).into_iter().map(|(_, b)| b));
        for guide in chart.guides.iter().filter(|guide| !guide.label.is_empty()) {
            let (x, _) = pixel((guide.x, y1));
            label_boxes.push(text((x, font), &guide.label));
        }
        let mut curve_samples = Vec::new();
        for curve in &chart.curves {
            for pair in curve.points.windows(2) {
                let (a, b) = (pixel(pair[0]), pixel(pair[1]));
                let pieces = ((b.0 - a.0).hypot(b.1 - a.1) / CURVE_STEP).ceil().clamp(1.0, 1e4) as usize;
                curve_samples.extend((0..pieces).map(|k| {
                    let t = k as f64 / pieces as f64;
                    (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
                }));
            }
            curve_samples.extend(curve.points.last().map(|&p| pixel(p)));
        }
        Drawn { label_boxes, curve_samples }
    }

    /// Whether a box `size` wide and tall at `corner` meets any of it.
    fn meets(&self, corner: (f64, f64), size: (f64, f64)) -> bool {
        let (lo, hi) = (corner, (corner.0 + size.0, corner.1 + size.1));
        let inside = |&(x, y): &(f64, f64)| lo.0 <= x && x <= hi.0 && lo.1 <= y && y <= hi.1;
        self.label_boxes.iter().any(|b| overlap(b, &(lo, hi))) || self.curve_samples.iter().any(inside)
    }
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

    fn place(chart: &LineChart) -> LegendPlace {
        Legend::of(chart).expect("a legend").place(chart, (800.0, 600.0), &ChartStyle::SVG)
    }

    #[test]
    fn the_legend_goes_upper_right_where_nothing_is() {
        let along_the_bottom = (0..=100).map(|k| (f64::from(k), 5.0)).collect();
        assert_eq!(place(&chart(along_the_bottom, &[50.0])), LegendPlace::Inside(Corner::UpperRight));
    }

    /// The prototype's energy chart labels L0 at its top right: the legend moves off it.
    #[test]
    fn the_legend_leaves_a_guides_label_uncovered() {
        let along_the_bottom: Vec<(f64, f64)> = (0..=100).map(|k| (f64::from(k), 5.0)).collect();
        assert_eq!(place(&chart(along_the_bottom.clone(), &[97.0])), LegendPlace::Inside(Corner::UpperLeft));
        assert_eq!(place(&chart(along_the_bottom, &[2.0, 97.0])), LegendPlace::Inside(Corner::MiddleRight));
    }

    /// The legend goes where it covers no curve.
    #[test]
    fn the_legend_covers_no_curve() {
        // Down the left edge and across the middle: the upper right is clear.
        let mut points: Vec<(f64, f64)> = (0..=100).map(|k| (1.0, f64::from(k))).collect();
        points.extend((0..=100).map(|k| (f64::from(k), 50.0)));
        assert_eq!(place(&chart(points.clone(), &[])), LegendPlace::Inside(Corner::UpperRight));
        // A second stretch through the upper right sends it to the lower right.
        points.extend((0..=100).map(|k| (80.0 + 0.2 * f64::from(k), 99.0)));
        assert_eq!(place(&chart(points.clone(), &[])), LegendPlace::Inside(Corner::LowerRight));
        // One through the lower right too, and every place inside covers some: it goes beside.
        points.extend((0..=100).map(|k| (80.0 + 0.2 * f64::from(k), 1.0)));
        assert_eq!(place(&chart(points, &[])), LegendPlace::Beside);
    }

    /// A legend taller than the plot goes beside it, in columns that fit its height.
    #[test]
    fn a_legend_taller_than_the_plot_goes_beside_it_in_columns() {
        let mut many = chart(vec![(0.0, 0.0), (1.0, 0.0)], &[]);
        many.curves = (0..50)
            .map(|k| Curve {
                label: Some(format!("curve {k}")),
                points: vec![(0.0, 5.0)],
                color: BLACK,
                dashed: k % 2 == 0,
            })
            .collect();
        assert_eq!(place(&many), LegendPlace::Beside);
        let legend = Legend::of(&many).unwrap();
        let (line, column) = legend.line_and_column(&ChartStyle::SVG);
        let (width, height) = legend.beside_size(300.0, &ChartStyle::SVG);
        assert!(height <= 300.0, "{height}");
        let per_column = legend.lines_per_column(300.0, &ChartStyle::SVG);
        assert_eq!(per_column, ((300.0 - 2.0 * LEGEND_PADDING) / line).floor() as usize);
        assert_eq!(width, column * 50usize.div_ceil(per_column) as f64 + 2.0 * LEGEND_PADDING);
    }

    /// The x of every `<text>` of `svg` whose content is `label`.
    fn text_x(svg: &str, label: &str) -> Vec<f64> {
        svg.split("<text")
            .skip(1)
            .filter(|element| element.split_once('>').is_some_and(|(_, rest)| rest.trim_start().starts_with(label)))
            .filter_map(|element| element.split("x=\"").nth(1)?.split('"').next()?.parse().ok())
            .collect()
    }

    /// Drawn beside, the legend's labels lie right of the plot, and the plot right of them
    /// keeps every curve whole; drawn inside, they lie in the plot.
    #[test]
    fn a_legend_beside_the_plot_is_drawn_right_of_it() {
        let mut crossing = chart((0..=100).map(|k| (f64::from(k), f64::from(k))).collect(), &[]);
        crossing.curves.push(Curve {
            label: Some("the other diagonal".into()),
            points: (0..=100).map(|k| (f64::from(k), f64::from(100 - k))).collect(),
            color: RED,
            dashed: true,
        });
        crossing.curves.push(Curve {
            label: Some("across the middle".into()),
            points: (0..=100).map(|k| (f64::from(k), 50.0)).collect(),
            color: BLUE,
            dashed: false,
        });
        let draw = |chart: &LineChart| {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, (800, 600)).into_drawing_area();
                draw_line_chart(&root, chart, &ChartStyle::SVG).unwrap();
                root.present().unwrap();
            }
            svg
        };
        let beside = draw(&crossing);
        let legend = Legend::of(&crossing).unwrap();
        let width = legend.beside_size(600.0, &ChartStyle::SVG).0;
        for label in ["total U_T", "the other diagonal", "across the middle"] {
            let x = text_x(&beside, label);
            assert_eq!(x.len(), 1, "{label} drawn once");
            assert!(x[0] > 800.0 - width, "{label} at x = {} is beside the plot", x[0]);
        }
        // Along the bottom only, the legend fits at the upper right, inside the plot.
        let inside = draw(&chart((0..=100).map(|k| (f64::from(k), 5.0)).collect(), &[]));
        let x = text_x(&inside, "total U_T");
        assert_eq!(x.len(), 1);
        assert!(x[0] < 800.0 - ChartStyle::SVG.margin as f64 && x[0] > 400.0, "{x:?}");
    }

    /// States 40 pixels apart, closer than on a 12-row sheet's landscape: no label covers another or
    /// a marker, and each stays by its own marker.
    #[test]
    fn labels_of_markers_close_together_stay_apart() {
        let mut close = chart((0..=100).map(|k| (f64::from(k), 5.0)).collect(), &[]);
        let spots = [(40.0, 30.0), (45.0, 29.0), (50.0, 28.0), (55.0, 27.5), (60.0, 27.0)];
        close.markers = spots
            .iter()
            .enumerate()
            .map(|(k, &at)| Marker { at, label: format!("{}, {}", 100 * k + 14, 100 * k + 25) })
            .collect();
        let style = ChartStyle::SVG;
        let plot = (800.0, 600.0);
        let placed = marker_labels(&close, plot, &style);
        let reach = f64::from(style.marker) + 3.0;
        let to_pixel = |(x, y): (f64, f64)| (x / 100.0 * plot.0, (100.0 - y) / 100.0 * plot.1);
        for (k, (offset, label)) in placed.iter().enumerate() {
            let centre = to_pixel(spots[k]);
            assert!((label.0.0 - centre.0 - offset.0).abs() < 1e-9 && (label.0.1 - centre.1 - offset.1).abs() < 1e-9);
            let near =
                (label.0.0 - centre.0).abs().min((label.1.0 - centre.0).abs()) <= reach + 0.5 * (label.1.0 - label.0.0);
            assert!(near, "label {k} by its marker");
            for (j, (_, other)) in placed.iter().enumerate().filter(|(j, _)| *j != k) {
                assert!(!overlap(label, other), "labels {k} and {j} overlap");
            }
            for (j, &spot) in spots.iter().enumerate() {
                let (x, y) = to_pixel(spot);
                assert!(
                    !overlap(label, &((x - reach, y - reach), (x + reach, y + reach))),
                    "label {k} covers marker {j}"
                );
            }
        }
    }
}
