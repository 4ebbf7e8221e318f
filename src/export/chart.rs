//! What the plotters charts share: the chart type, error conversion and the legend's style.

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

/// A chart of f64 against f64 drawn into an SVG string.
pub(super) type LineChart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A plotters error as the message the commands report.
pub(super) fn plot_error(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// A `#rrggbb` colour for plotters.
pub(super) fn rgb(hex: &str) -> RGBColor {
    let channel = |i: usize| u8::from_str_radix(&hex[i..i + 2], 16).unwrap_or(0);
    RGBColor(channel(1), channel(3), channel(5))
}

/// The legend of the labelled series, boxed in the upper right corner.
pub(super) fn draw_legend<'a, 'b: 'a>(chart: &mut LineChart<'a, 'b>) -> Result<(), String> {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()
        .map_err(plot_error)
}
