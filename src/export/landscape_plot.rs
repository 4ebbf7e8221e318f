//! The energy landscape as a picture (`morphcut plot`, plotters' SVG backend): U_T and its parts,
//! the force, Poisson's ratio along the path, and key frames of the cell.

use super::chart::{ChartStyle, Curve, Guide, LineChart, Marker, draw_line_chart, plot_error};
use super::picture::{Picture, Shape, draw_picture};
use crate::export::cell_view::{CellView, STRING_COLOR};
use crate::mechanics::{EnergyModel, EnergyPoint, Stability, is_peak_force};
use plotters::prelude::*;

/// Samples of every curve.
const CURVE_SAMPLES: usize = 600;

/// Poisson's ratio ν_WL = −(dW/W)/(dL/L) at a point of the path.
pub fn poisson_ratio(point: &EnergyPoint) -> f64 {
    let p = &point.point;
    -(p.rate.width / p.width) / (p.rate.length / p.length)
}

/// The landscape's charts of `model` analysed as `stability`: the energy with its parts, the
/// force and Poisson's ratio along L, with the stable states, the barrier, the force extremes,
/// L0, L1, L2 and the strings' slack/taut points marked. The guide draws the first two.
pub fn landscape_charts(model: &EnergyModel, stability: &Stability) -> [LineChart; 3] {
    let cell = model.cell();
    let mut lo = cell.reverted_s();
    let mut hi = cell.rest_s();
    for state in &stability.stable_states {
        (lo, hi) = (lo.min(state.point.s), hi.max(state.point.s));
    }
    let span = hi - lo;
    let (lo, hi) = (lo - 0.05 * span, hi + 0.05 * span);
    let points: Vec<EnergyPoint> =
        (0..=CURVE_SAMPLES).map(|k| model.at(lo + (hi - lo) * k as f64 / CURVE_SAMPLES as f64)).collect();
    let curve = |label: &str, color: RGBColor, pick: fn(&EnergyPoint) -> f64| Curve {
        label: Some(label.into()),
        points: points.iter().map(|p| (p.point.length, pick(p))).collect(),
        color,
        dashed: false,
    };
    let mut guides: Vec<Guide> = [(cell.rest_s(), "L0"), (0.0, "L1"), (cell.reverted_s(), "L2")]
        .into_iter()
        .map(|(s, label)| Guide { x: cell.at(s).length, label: label.into(), color: BLACK })
        .collect();
    guides.extend(model.taut_switch_points().iter().map(|&s| Guide {
        x: cell.at(s).length,
        label: String::new(),
        color: RED,
    }));

    let mut energy = LineChart::fitted(
        "stored energy (red lines: strings turn slack/taut)",
        "cell length L (mm)",
        "energy (N*mm)",
        vec![
            curve("total U_T", BLACK, |p| p.energy),
            curve("hinges", BLUE, |p| p.hinge_energy),
            curve("strings", RED, |p| p.string_energy),
        ],
        0.08,
        true,
    );
    energy.y_range.0 = 0.0;
    energy.markers = stability
        .stable_states
        .iter()
        .enumerate()
        .map(|(k, s)| Marker {
            at: (s.point.length, s.energy),
            label: if k == 0 { "expanded" } else { "reverted" }.into(),
        })
        .chain(
            stability
                .barrier
                .iter()
                .map(|b| Marker { at: (b.top.point.length, b.top.energy), label: "barrier".into() }),
        )
        .collect();
    energy.guides = guides.clone();

    let mut force = LineChart::fitted(
        "force along L",
        "cell length L (mm)",
        "dU_T/dL (N)",
        vec![Curve { label: None, ..curve("", BLACK, |p| p.force) }],
        0.08,
        true,
    );
    // A peak is a force the cell turns to, not a zero's round-off at rest.
    force.markers = [(&stability.force_min, "peak push"), (&stability.force_max, "peak pull")]
        .iter()
        .filter(|(e, _)| is_peak_force(e.value))
        .map(|(e, label)| Marker { at: (e.length, e.value), label: label.to_string() })
        .collect();
    force.guides = guides.clone();

    let poisson: Vec<(f64, f64)> = points
        .iter()
        .map(|p| (p.point.length, poisson_ratio(p)))
        .filter(|(_, v)| v.is_finite() && v.abs() < 20.0)
        .collect();
    let mut nu = LineChart::fitted(
        "Poisson's ratio -(dW/W)/(dL/L) of the Morph cell",
        "cell length L (mm)",
        "Poisson's ratio",
        vec![Curve { label: None, points: poisson, color: BLUE, dashed: false }],
        0.08,
        false,
    );
    nu.x_range = energy.x_range;
    nu.guides = guides;
    [energy, force, nu]
}

/// Renders the landscape of `model` (analysed as `stability`) as an SVG document.
pub fn landscape_svg(model: &EnergyModel, stability: &Stability, title: &str) -> Result<String, String> {
    let cell = model.cell();
    let charts = landscape_charts(model, stability);
    let mut buffer = String::new();
    {
        let root = SVGBackend::with_string(&mut buffer, (1000, 1500)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let root = root.titled(title, ("sans-serif", 26)).map_err(plot_error)?;
        let (panels, frames) = root.split_vertically(1180);
        for (panel, chart) in panels.split_evenly((3, 1)).iter().zip(&charts) {
            draw_line_chart(panel, chart, &ChartStyle::SVG)?;
        }

        // Key frames, as in the paper's Fig. 3E.
        let boxes = frames.split_evenly((1, 3));
        for (area, (s, label)) in boxes.iter().zip([
            (cell.rest_s(), "rest (L0)"),
            (0.0, "psi_max (L1)"),
            (cell.reverted_s(), "reverted (L2)"),
        ]) {
            let view = CellView::new(cell, &cell.at(s), None);
            let picture = Picture {
                caption: label.to_string(),
                shapes: view
                    .panels
                    .into_iter()
                    .map(|panel| Shape { corners: panel.corners, fill: panel.fill })
                    .collect(),
                outline: 0.8,
                lines: view.strings,
                line_color: STRING_COLOR,
            };
            draw_picture(area, &picture, 16)?;
        }
        root.present().map_err(plot_error)?;
    }
    Ok(buffer)
}
