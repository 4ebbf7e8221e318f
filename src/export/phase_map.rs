//! The phase map of a sweep (`phase-map.svg`), on the chart stack's plotters backend: monostable
//! points grey, bistable ones coloured by their forward barrier, invalid ones crossed, the
//! design's own point circled.

use super::chart::plot_error;
use plotters::prelude::*;

/// One axis of the map: its title and its evenly spaced values.
#[derive(Debug, Clone, PartialEq)]
pub struct MapAxis {
    /// Title, with the unit.
    pub label: String,
    /// The values, ascending or descending, at least two.
    pub values: Vec<f64>,
}

/// What a grid point is on the map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MapCell {
    /// The design is invalid there.
    Invalid,
    /// Valid but monostable.
    Monostable,
    /// Bistable, with this forward barrier (N·mm).
    Bistable(f64),
}

/// A phase map: one or two axes, a cell per grid point (the second axis varying fastest), and
/// the design's own point when it lies on the map.
#[derive(Debug, Clone, PartialEq)]
pub struct PhaseMap {
    /// The first axis (x).
    pub x: MapAxis,
    /// The second axis (y), if any.
    pub y: Option<MapAxis>,
    /// The cells, `x` major.
    pub cells: Vec<MapCell>,
    /// The design's own values on the axes.
    pub design_point: Option<Vec<f64>>,
    /// The legend's words for the coloured cells and for the grey ones.
    pub labels: [String; 2],
}

/// Colour of monostable cells.
const MONOSTABLE: RGBColor = RGBColor(200, 200, 200);

/// From dark blue (low barrier) to yellow (high), a perceptually ordered ramp.
fn ramp(t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let channel = |a: f64, b: f64| (a + t * (b - a)) as u8;
    RGBColor(channel(68.0, 253.0), channel(1.0, 231.0), channel(84.0, 37.0))
}

/// The map as an SVG document.
pub fn phase_map_svg(map: &PhaseMap) -> Result<String, String> {
    let ny = map.y.as_ref().map_or(1, |axis| axis.values.len());
    let span = |values: &[f64]| {
        let (first, last) = (values[0], values[values.len() - 1]);
        let half = 0.5 * (last - first) / (values.len() - 1) as f64;
        (first.min(last) - half.abs(), first.max(last) + half.abs(), half.abs())
    };
    let (x0, x1, hx) = span(&map.x.values);
    let (y0, y1, hy) = map.y.as_ref().map_or((0.0, 1.0, 0.5), |axis| span(&axis.values));
    let max_barrier = map
        .cells
        .iter()
        .filter_map(|cell| if let MapCell::Bistable(b) = cell { Some(*b) } else { None })
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let mut buffer = String::new();
    {
        let height = if map.y.is_some() { 760 } else { 220 };
        let root = SVGBackend::with_string(&mut buffer, (900, height)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let (plot, legend) = root.split_horizontally(740);
        let mut chart = ChartBuilder::on(&plot)
            .margin(16)
            .x_label_area_size(50)
            .y_label_area_size(if map.y.is_some() { 80 } else { 20 })
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(plot_error)?;
        let mut mesh = chart.configure_mesh();
        mesh.disable_mesh().x_desc(&map.x.label);
        match &map.y {
            Some(axis) => mesh.y_desc(&axis.label),
            None => mesh.disable_y_axis(),
        };
        mesh.draw().map_err(plot_error)?;
        let centre = |index: usize| {
            let (ix, iy) = (index / ny, index % ny);
            let y = map.y.as_ref().map_or(0.5, |axis| axis.values[iy]);
            (map.x.values[ix], y)
        };
        chart
            .draw_series(map.cells.iter().enumerate().map(|(index, cell)| {
                let (x, y) = centre(index);
                let fill = match cell {
                    MapCell::Bistable(barrier) => ramp(barrier / max_barrier),
                    MapCell::Monostable => MONOSTABLE,
                    MapCell::Invalid => WHITE,
                };
                Rectangle::new([(x - hx, y - hy), (x + hx, y + hy)], fill.filled())
            }))
            .map_err(plot_error)?;
        chart
            .draw_series(map.cells.iter().enumerate().filter(|(_, cell)| **cell == MapCell::Invalid).map(
                |(index, _)| {
                    let (x, y) = centre(index);
                    PathElement::new(vec![(x - hx, y + hy), (x + hx, y - hy)], RED.stroke_width(1))
                },
            ))
            .map_err(plot_error)?;
        if let Some(point) = &map.design_point {
            let at = (point[0], point.get(1).copied().unwrap_or(0.5));
            if (x0..=x1).contains(&at.0) && (y0..=y1).contains(&at.1) {
                chart.draw_series(std::iter::once(Circle::new(at, 7, RED.stroke_width(2)))).map_err(plot_error)?;
            }
        }
        // The legend: the barrier ramp, monostable, invalid, the design's point.
        let text = |label: &str, at: (i32, i32), size: u32| Text::new(label.to_string(), at, ("sans-serif", size));
        legend.draw(&text(&map.labels[0], (4, 20), 14)).map_err(plot_error)?;
        for k in 0..=10 {
            let t = k as f64 / 10.0;
            let top = 40 + (10 - k) * 18;
            legend.draw(&Rectangle::new([(10, top), (34, top + 19)], ramp(t).filled())).map_err(plot_error)?;
        }
        legend.draw(&text(&format!("{max_barrier:.1} N*mm"), (40, 44), 13)).map_err(plot_error)?;
        legend.draw(&text("0 N*mm", (40, 220), 13)).map_err(plot_error)?;
        legend.draw(&Rectangle::new([(10, 250), (34, 266)], MONOSTABLE.filled())).map_err(plot_error)?;
        legend.draw(&text(&map.labels[1], (40, 254), 13)).map_err(plot_error)?;
        legend.draw(&text("crossed: invalid", (4, 290), 13)).map_err(plot_error)?;
        legend.draw(&text("red circle: this design", (4, 312), 13)).map_err(plot_error)?;
        root.present().map_err(plot_error)?;
    }
    Ok(buffer)
}
