//! Energy and reaction force against the cell length L, simulated curves over the analytical
//! ones, as in the paper's Fig. 4B–C (plotters' SVG backend).

use super::chart::{draw_legend, plot_error};
use plotters::prelude::*;

/// One curve of energy U (N·mm) and force F (N) against L (mm).
#[derive(Debug, Clone, PartialEq)]
pub struct LoadCurve {
    /// Legend text.
    pub label: String,
    /// (L, U, F) at each increment.
    pub points: Vec<(f64, f64, f64)>,
    /// Drawn dashed and black: the analytical reference.
    pub reference: bool,
}

/// One effect's energy (N·mm) against L (mm): its share of the total.
#[derive(Debug, Clone, PartialEq)]
pub struct ShareCurve {
    /// Legend text: the effect's name.
    pub label: String,
    /// (L, energy) at each increment.
    pub points: Vec<(f64, f64)>,
}

/// Colours of the simulated curves, in order.
const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// The charts as an SVG document: energy, then force, then (when `shares` is not empty) each
/// effect's share of the energy.
pub fn load_curves_svg(title: &str, curves: &[LoadCurve], shares: &[ShareCurve]) -> Result<String, String> {
    let all = curves.iter().flat_map(|c| c.points.iter());
    let (l_min, l_max, u_min, u_max, f_min, f_max) = all
        .fold((f64::MAX, f64::MIN, 0.0f64, 0.0f64, 0.0f64, 0.0f64), |(l0, l1, u0, u1, f0, f1), &(l, u, f)| {
            (l0.min(l), l1.max(l), u0.min(u), u1.max(u), f0.min(f), f1.max(f))
        });
    let (u_pad, f_pad) = (0.06 * (u_max - u_min).max(1e-9), 0.06 * (f_max - f_min).max(1e-9));
    let mut buffer = String::new();
    {
        let rows = if shares.is_empty() { 2 } else { 3 };
        let root = SVGBackend::with_string(&mut buffer, (1000, 550 * rows as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let root = root.titled(title, ("sans-serif", 24)).map_err(plot_error)?;
        let panels = root.split_evenly((rows, 1));
        for (panel, (caption, y_desc, range, pick)) in panels.iter().zip([
            ("stored energy", "U (N*mm)", (u_min - u_pad)..(u_max + u_pad), 1usize),
            ("reaction force along L", "F = dU/dL (N)", (f_min - f_pad)..(f_max + f_pad), 2usize),
        ]) {
            let mut chart = ChartBuilder::on(panel)
                .margin(14)
                .x_label_area_size(44)
                .y_label_area_size(72)
                .caption(caption, ("sans-serif", 18))
                .build_cartesian_2d(l_min..l_max, range)
                .map_err(plot_error)?;
            chart.configure_mesh().x_desc("cell length L (mm)").y_desc(y_desc).draw().map_err(plot_error)?;
            chart.draw_series(LineSeries::new([(l_min, 0.0), (l_max, 0.0)], BLACK.mix(0.3))).map_err(plot_error)?;
            let mut colour = 0;
            for curve in curves {
                let points = curve.points.iter().map(|&(l, u, f)| (l, if pick == 1 { u } else { f }));
                let style = if curve.reference {
                    BLACK.stroke_width(2)
                } else {
                    colour += 1;
                    PALETTE[(colour - 1) % PALETTE.len()].stroke_width(2)
                };
                let series = if curve.reference {
                    chart.draw_series(DashedLineSeries::new(points, 10, 6, style)).map_err(plot_error)?
                } else {
                    chart.draw_series(LineSeries::new(points, style)).map_err(plot_error)?
                };
                series
                    .label(curve.label.clone())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], style));
            }
            draw_legend(&mut chart)?;
        }
        if let Some(panel) = panels.get(2) {
            let top = shares.iter().flat_map(|c| c.points.iter().map(|p| p.1)).fold(0.0, f64::max).max(1e-9) * 1.06;
            let mut chart = ChartBuilder::on(panel)
                .margin(14)
                .x_label_area_size(44)
                .y_label_area_size(72)
                .caption("each effect's share of the simulated energy", ("sans-serif", 18))
                .build_cartesian_2d(l_min..l_max, 0.0..top)
                .map_err(plot_error)?;
            chart.configure_mesh().x_desc("cell length L (mm)").y_desc("energy (N*mm)").draw().map_err(plot_error)?;
            for (k, share) in shares.iter().enumerate() {
                let style = PALETTE[k % PALETTE.len()].stroke_width(2);
                chart
                    .draw_series(LineSeries::new(share.points.iter().copied(), style))
                    .map_err(plot_error)?
                    .label(share.label.clone())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], style));
            }
            draw_legend(&mut chart)?;
        }
        root.present().map_err(plot_error)?;
    }
    Ok(buffer)
}
