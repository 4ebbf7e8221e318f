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
        context
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font(("sans-serif", style.label))
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .draw()
            .map_err(plot_error)?;
    }
    Ok(())
}
