//! Energy and reaction force against the cell length L, simulated curves over the analytical
//! ones, as in the paper's Fig. 4B–C (plotters' SVG backend), with frames of the deformed mesh
//! under them.

use super::chart::{ChartStyle, Curve, LineChart, draw_line_chart, plot_error};
use super::picture::{Picture, draw_picture};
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

/// The charts of `curves` and `shares` against the length (its axis labelled `length_axis`):
/// energy, then force, then (when `shares` is not empty)
/// each effect's share of the energy.
pub fn load_charts(curves: &[LoadCurve], shares: &[ShareCurve], length_axis: &str) -> Vec<LineChart> {
    let as_curves = |pick: fn(&(f64, f64, f64)) -> f64| -> Vec<Curve> {
        let mut colour = 0;
        curves
            .iter()
            .map(|curve| {
                let color = if curve.reference {
                    BLACK
                } else {
                    colour += 1;
                    PALETTE[(colour - 1) % PALETTE.len()]
                };
                Curve {
                    label: Some(curve.label.clone()),
                    points: curve.points.iter().map(|p| (p.0, pick(p))).collect(),
                    color,
                    dashed: curve.reference,
                }
            })
            .collect()
    };
    let mut charts = vec![
        LineChart::fitted("stored energy", length_axis, "U (N*mm)", as_curves(|p| p.1), 0.06, true),
        LineChart::fitted("reaction force along L", length_axis, "F = dU/dL (N)", as_curves(|p| p.2), 0.06, true),
    ];
    if !shares.is_empty() {
        let shares: Vec<Curve> = shares
            .iter()
            .enumerate()
            .map(|(k, share)| Curve {
                label: Some(share.label.clone()),
                points: share.points.clone(),
                color: PALETTE[k % PALETTE.len()],
                dashed: false,
            })
            .collect();
        let mut chart = LineChart::fitted(
            "each effect's share of the simulated energy",
            length_axis,
            "energy (N*mm)",
            shares,
            0.06,
            false,
        );
        chart.y_range.0 = 0.0;
        charts.push(chart);
    }
    charts
}

/// Height of the strip of frames under the charts (pixels).
const FRAME_STRIP_HEIGHT: u32 = 330;

/// The charts of [`load_charts`] as an SVG document, with `frames` in a strip under them.
pub fn load_curves_svg(
    title: &str,
    curves: &[LoadCurve],
    shares: &[ShareCurve],
    length_axis: &str,
    frames: &[Picture],
) -> Result<String, String> {
    let charts = load_charts(curves, shares, length_axis);
    let strip = if frames.is_empty() { 0 } else { FRAME_STRIP_HEIGHT };
    let mut buffer = String::new();
    {
        let charts_height = 550 * charts.len() as u32;
        let root = SVGBackend::with_string(&mut buffer, (1000, charts_height + strip)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let root = root.titled(title, ("sans-serif", 24)).map_err(plot_error)?;
        let (panels, strip) = root.split_vertically(root.dim_in_pixel().1.saturating_sub(strip));
        for (panel, chart) in panels.split_evenly((charts.len(), 1)).iter().zip(&charts) {
            draw_line_chart(panel, chart, &ChartStyle::SVG)?;
        }
        if !frames.is_empty() {
            for (area, frame) in strip.split_evenly((1, frames.len())).iter().zip(frames) {
                draw_picture(area, frame, 13)?;
            }
        }
        root.present().map_err(plot_error)?;
    }
    Ok(buffer)
}
