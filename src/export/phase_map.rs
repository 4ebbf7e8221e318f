//! The phase map of a sweep (`phase-map.svg`), on the chart stack's plotters backend: monostable
//! points grey, bistable ones coloured by their forward barrier (on a logarithmic ramp where the
//! barriers span more than two decades), bistable ones with no barrier to read (a sheet whose
//! expanded state is not stable) in a colour of their own, invalid ones crossed, the design's own
//! point circled.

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
    /// Bistable, with this forward barrier (N·mm), or none where the state it is measured from
    /// is not stable.
    Bistable(Option<f64>),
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
    /// The legend's words for the coloured cells, for the grey ones and for the bistable ones
    /// with no barrier.
    pub labels: [String; 3],
}

/// Colour of monostable cells.
const MONOSTABLE: RGBColor = RGBColor(200, 200, 200);

/// Colour of bistable cells with no barrier, off the ramp.
const NO_BARRIER: RGBColor = RGBColor(240, 150, 190);

/// Above this ratio of the largest barrier to the smallest, the ramp is logarithmic: on a linear
/// one every barrier but the few largest would share its darkest colour.
const LOG_RAMP_ABOVE_RATIO: f64 = 100.0;

/// The logarithmic ramp spans at most this ratio; smaller barriers take its darkest colour. A
/// barrier vanishing at the edge of the bistable region would otherwise stretch the ramp over
/// decades that no point between them fills.
const LOG_RAMP_MAX_RATIO: f64 = 1e4;

/// How barriers map onto the ramp's 0..1.
#[derive(Debug, Clone, Copy, PartialEq)]
enum BarrierScale {
    /// From 0 to the largest barrier (N·mm).
    Linear { max: f64 },
    /// From the smallest positive barrier, or the largest over `LOG_RAMP_MAX_RATIO` if that is
    /// more, to the largest, by their logarithms (N·mm); `floored` where a barrier lies below.
    Log { min: f64, max: f64, floored: bool },
}

impl BarrierScale {
    /// The scale for these barriers (N·mm), which may be empty.
    fn of(barriers: &[f64]) -> BarrierScale {
        let max = barriers.iter().copied().fold(0.0, f64::max).max(f64::MIN_POSITIVE);
        let min = barriers.iter().copied().filter(|b| *b > 0.0).fold(max, f64::min);
        if max / min <= LOG_RAMP_ABOVE_RATIO {
            return BarrierScale::Linear { max };
        }
        let floor = max / LOG_RAMP_MAX_RATIO;
        BarrierScale::Log { min: min.max(floor), max, floored: min < floor }
    }

    /// Where a barrier (N·mm) sits on the ramp, 0 to 1.
    fn position(self, barrier: f64) -> f64 {
        match self {
            BarrierScale::Linear { max } => barrier / max,
            BarrierScale::Log { min, max, .. } => (barrier.max(min) / min).ln() / (max / min).ln(),
        }
    }

    /// The legend's words at the ramp's bottom and top.
    fn ends(self) -> [String; 2] {
        match self {
            BarrierScale::Linear { max } => ["0 N*mm".into(), format!("{} N*mm", legend_figure(max))],
            BarrierScale::Log { min, max, floored } => [
                format!("{}{} N*mm", if floored { "<= " } else { "" }, legend_figure(min)),
                format!("{} N*mm", legend_figure(max)),
            ],
        }
    }

    /// The legend's note on the ramp, if it is not the plain linear one.
    fn note(self) -> Option<&'static str> {
        match self {
            BarrierScale::Linear { .. } => None,
            BarrierScale::Log { .. } => Some("ramp: log scale"),
        }
    }
}

/// From dark blue (low barrier) to yellow (high), a perceptually ordered ramp.
fn ramp(t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let channel = |a: f64, b: f64| (a + t * (b - a)) as u8;
    RGBColor(channel(68.0, 253.0), channel(1.0, 231.0), channel(84.0, 37.0))
}

/// Significant digits of the legend's barriers.
const LEGEND_DIGITS: i32 = 4;

/// A barrier (N·mm) to [`LEGEND_DIGITS`] significant digits, in plain decimals: 256318, 25.63,
/// 0.00001234; a floor far below 1 N·mm must not print as 0.
fn legend_figure(value: f64) -> String {
    let magnitude = if value > 0.0 { value.log10().floor() as i32 } else { 0 };
    let decimals = (LEGEND_DIGITS - 1 - magnitude).max(0) as usize;
    format!("{value:.decimals$}")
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
    let barriers: Vec<f64> =
        map.cells.iter().filter_map(|cell| if let MapCell::Bistable(b) = cell { *b } else { None }).collect();
    let scale = BarrierScale::of(&barriers);
    let mut buffer = String::new();
    {
        // A one-axis map is a strip, as tall as its legend.
        let height = if map.y.is_some() { 760 } else { 380 };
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
                    MapCell::Bistable(Some(barrier)) => ramp(scale.position(*barrier)),
                    MapCell::Bistable(None) => NO_BARRIER,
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
        // The legend: the barrier ramp, monostable, no barrier, invalid, the design's point.
        let text = |label: &str, at: (i32, i32), size: u32| Text::new(label.to_string(), at, ("sans-serif", size));
        legend.draw(&text(&map.labels[0], (4, 20), 14)).map_err(plot_error)?;
        for k in 0..=10 {
            let t = k as f64 / 10.0;
            let top = 40 + (10 - k) * 18;
            legend.draw(&Rectangle::new([(10, top), (34, top + 19)], ramp(t).filled())).map_err(plot_error)?;
        }
        let [bottom, top] = scale.ends();
        legend.draw(&text(&top, (40, 44), 13)).map_err(plot_error)?;
        legend.draw(&text(&bottom, (40, 220), 13)).map_err(plot_error)?;
        let no_barrier = map.cells.contains(&MapCell::Bistable(None));
        let swatches = [(MONOSTABLE, &map.labels[1], true), (NO_BARRIER, &map.labels[2], no_barrier)];
        let mut line = 250;
        for (colour, label, _) in swatches.into_iter().filter(|(.., shown)| *shown) {
            legend.draw(&Rectangle::new([(10, line), (34, line + 16)], colour.filled())).map_err(plot_error)?;
            legend.draw(&text(label, (40, line + 4), 13)).map_err(plot_error)?;
            line += 24;
        }
        let notes = [scale.note(), Some("crossed: invalid"), Some("red circle: this design")];
        for note in notes.into_iter().flatten() {
            legend.draw(&text(note, (4, line + 16), 13)).map_err(plot_error)?;
            line += 22;
        }
        root.present().map_err(plot_error)?;
    }
    Ok(buffer)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn barriers_within_two_decades_sit_on_a_linear_ramp_from_zero() {
        let scale = BarrierScale::of(&[2.0, 50.0, 150.0]);
        assert_eq!(scale, BarrierScale::Linear { max: 150.0 });
        assert_relative_eq!(scale.position(75.0), 0.5);
        assert_eq!(scale.note(), None);
        assert_eq!(scale.ends(), ["0 N*mm".to_string(), "150.0 N*mm".to_string()]);
        assert_eq!(
            [legend_figure(256_317.6), legend_figure(25.632), legend_figure(1.234e-5)],
            ["256318", "25.63", "0.00001234"]
        );
        // No barriers at all: a ramp that divides by no zero.
        assert!(BarrierScale::of(&[]).position(0.0).is_finite());
    }

    #[test]
    fn barriers_over_decades_sit_on_a_logarithmic_ramp_floored_four_decades_down() {
        let scale = BarrierScale::of(&[20.0, 2000.0, 200_000.0]);
        assert_eq!(scale, BarrierScale::Log { min: 20.0, max: 200_000.0, floored: false });
        assert_relative_eq!(scale.position(2000.0), 0.5, epsilon = 1e-12);
        assert_relative_eq!(scale.position(200_000.0), 1.0, epsilon = 1e-12);
        assert_eq!(scale.note(), Some("ramp: log scale"));
        // A barrier vanishing at the bistable region's edge takes the floor, and the legend says so.
        let scale = BarrierScale::of(&[1e-9, 10.0, 1e5]);
        assert_eq!(scale, BarrierScale::Log { min: 10.0, max: 1e5, floored: true });
        assert_eq!(scale.position(1e-9), 0.0);
        assert_eq!(scale.ends(), ["<= 10.00 N*mm".to_string(), "100000 N*mm".to_string()]);
    }

    fn map(cells: Vec<MapCell>) -> PhaseMap {
        let n = cells.len();
        PhaseMap {
            x: MapAxis { label: "x (mm)".into(), values: (0..n).map(|k| k as f64).collect() },
            y: None,
            cells,
            design_point: None,
            labels: ["coloured".into(), "grey".into(), "no barrier here".into()],
        }
    }

    #[test]
    fn bistable_points_with_no_barrier_are_drawn_apart_from_the_ramp() {
        let colour = |c: RGBColor| format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2);
        let svg = phase_map_svg(&map(vec![MapCell::Bistable(None), MapCell::Bistable(Some(3.0))])).unwrap();
        // The cell and its swatch; the barrier on the ramp.
        assert_eq!(svg.matches(&colour(NO_BARRIER)).count(), 2, "{svg}");
        assert!(svg.contains("no barrier here"));
        let svg = phase_map_svg(&map(vec![MapCell::Bistable(Some(1.0)), MapCell::Monostable])).unwrap();
        assert!(!svg.contains(&colour(NO_BARRIER)) && !svg.contains("no barrier here"), "{svg}");
    }
}
