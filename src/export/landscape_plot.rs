//! The energy landscape as a picture (`morphcut plot`, plotters' SVG backend): U_T and its parts,
//! the force, Poisson's ratio along the path, and key frames of the cell.

use super::chart::{LineChart, draw_legend, plot_error, rgb};
use crate::export::cell_view::{CellView, STRING_COLOR};
use crate::layers::polygon::bounds;
use crate::mechanics::{EnergyModel, EnergyPoint, Stability};
use plotters::prelude::*;

/// Samples of every curve.
const CURVE_SAMPLES: usize = 600;

/// Poisson's ratio ν_WL = −(dW/W)/(dL/L) at a point of the path.
pub fn poisson_ratio(point: &EnergyPoint) -> f64 {
    let p = &point.point;
    -(p.rate.width / p.width) / (p.rate.length / p.length)
}

/// Renders the landscape of `model` (analysed as `stability`) as an SVG document.
pub fn landscape_svg(model: &EnergyModel, stability: &Stability, title: &str) -> Result<String, String> {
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
    let (l_min, l_max) = (points[0].point.length, points[CURVE_SAMPLES].point.length);
    let energy_max = points.iter().map(|p| p.energy).fold(0.0, f64::max) * 1.08;
    let (f_min, f_max) = points.iter().fold((0.0f64, 0.0f64), |(a, b), p| (a.min(p.force), b.max(p.force)));
    let poisson: Vec<(f64, f64)> = points
        .iter()
        .map(|p| (p.point.length, poisson_ratio(p)))
        .filter(|(_, v)| v.is_finite() && v.abs() < 20.0)
        .collect();
    let (nu_min, nu_max) = poisson.iter().fold((f64::MAX, f64::MIN), |(a, b), &(_, v)| (a.min(v), b.max(v)));
    let rest = cell.at(cell.rest_s());
    let guides = [(rest.length, "L0"), (cell.at(0.0).length, "L1"), (cell.at(cell.reverted_s()).length, "L2")];
    let switches: Vec<f64> = model.taut_switch_points().iter().map(|&s| cell.at(s).length).collect();

    let mut buffer = String::new();
    {
        let root = SVGBackend::with_string(&mut buffer, (1000, 1500)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let root = root.titled(title, ("sans-serif", 26)).map_err(plot_error)?;
        let (charts, frames) = root.split_vertically(1180);
        let panels = charts.split_evenly((3, 1));
        let vertical = |chart: &mut LineChart<'_, '_>, y0: f64, y1: f64| -> Result<(), String> {
            for (x, label) in guides {
                chart.draw_series(LineSeries::new([(x, y0), (x, y1)], BLACK.mix(0.3))).map_err(plot_error)?;
                chart
                    .draw_series(std::iter::once(Text::new(label, (x, y1), ("sans-serif", 14))))
                    .map_err(plot_error)?;
            }
            for &x in &switches {
                chart.draw_series(LineSeries::new([(x, y0), (x, y1)], RED.mix(0.3))).map_err(plot_error)?;
            }
            Ok(())
        };

        let mut energy = ChartBuilder::on(&panels[0])
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .caption("stored energy (red lines: strings turn slack/taut)", ("sans-serif", 18))
            .build_cartesian_2d(l_min..l_max, 0.0..energy_max)
            .map_err(plot_error)?;
        energy.configure_mesh().x_desc("cell length L (mm)").y_desc("energy (N*mm)").draw().map_err(plot_error)?;
        for (name, color, pick) in [
            ("total U_T", BLACK, (|p: &EnergyPoint| p.energy) as fn(&EnergyPoint) -> f64),
            ("hinges", BLUE, |p: &EnergyPoint| p.hinge_energy),
            ("strings", RED, |p: &EnergyPoint| p.string_energy),
        ] {
            energy
                .draw_series(LineSeries::new(points.iter().map(|p| (p.point.length, pick(p))), color.stroke_width(2)))
                .map_err(plot_error)?
                .label(name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(2)));
        }
        let marks: Vec<(f64, f64, String)> = stability
            .stable_states
            .iter()
            .enumerate()
            .map(|(k, s)| {
                (s.point.length, s.energy, if k == 0 { "expanded".to_string() } else { "reverted".to_string() })
            })
            .chain(stability.barrier.iter().map(|b| (b.top.point.length, b.top.energy, "barrier".to_string())))
            .collect();
        energy
            .draw_series(marks.iter().map(|(x, y, label)| {
                EmptyElement::at((*x, *y))
                    + Circle::new((0, 0), 5, BLACK.filled())
                    + Text::new(label.clone(), (8, -14), ("sans-serif", 14))
            }))
            .map_err(plot_error)?;
        vertical(&mut energy, 0.0, energy_max)?;
        draw_legend(&mut energy)?;

        let pad = 0.08 * (f_max - f_min);
        let mut force = ChartBuilder::on(&panels[1])
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .caption("force along L", ("sans-serif", 18))
            .build_cartesian_2d(l_min..l_max, (f_min - pad)..(f_max + pad))
            .map_err(plot_error)?;
        force.configure_mesh().x_desc("cell length L (mm)").y_desc("dU_T/dL (N)").draw().map_err(plot_error)?;
        force.draw_series(LineSeries::new([(l_min, 0.0), (l_max, 0.0)], BLACK.mix(0.4))).map_err(plot_error)?;
        force
            .draw_series(LineSeries::new(points.iter().map(|p| (p.point.length, p.force)), BLACK.stroke_width(2)))
            .map_err(plot_error)?;
        let extremes = [(&stability.force_min, "peak push"), (&stability.force_max, "peak pull")];
        force
            .draw_series(extremes.iter().map(|(e, label)| {
                EmptyElement::at((e.length, e.value))
                    + Circle::new((0, 0), 5, BLACK.filled())
                    + Text::new(label.to_string(), (8, -14), ("sans-serif", 14))
            }))
            .map_err(plot_error)?;
        vertical(&mut force, f_min - pad, f_max + pad)?;

        let nu_pad = 0.08 * (nu_max - nu_min).max(1e-6);
        let mut nu = ChartBuilder::on(&panels[2])
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .caption("Poisson's ratio -(dW/W)/(dL/L) of the Morph cell", ("sans-serif", 18))
            .build_cartesian_2d(l_min..l_max, (nu_min - nu_pad)..(nu_max + nu_pad))
            .map_err(plot_error)?;
        nu.configure_mesh().x_desc("cell length L (mm)").y_desc("Poisson's ratio").draw().map_err(plot_error)?;
        nu.draw_series(LineSeries::new(poisson, BLUE.stroke_width(2))).map_err(plot_error)?;
        vertical(&mut nu, nu_min - nu_pad, nu_max + nu_pad)?;

        // Key frames, as in the paper's Fig. 3E.
        let boxes = frames.split_evenly((1, 3));
        for (area, (s, label)) in boxes.iter().zip([
            (cell.rest_s(), "rest (L0)"),
            (0.0, "psi_max (L1)"),
            (cell.reverted_s(), "reverted (L2)"),
        ]) {
            let view = CellView::new(cell, &cell.at(s), None);
            let (lo, hi) = bounds(view.points());
            let size = (hi.x - lo.x).max(hi.y - lo.y) * 1.1;
            let (cx, cy) = (0.5 * (lo.x + hi.x), 0.5 * (lo.y + hi.y));
            let mut frame = ChartBuilder::on(area)
                .caption(label, ("sans-serif", 16))
                .build_cartesian_2d((cx - 0.5 * size)..(cx + 0.5 * size), (cy - 0.5 * size)..(cy + 0.5 * size))
                .map_err(plot_error)?;
            for panel in &view.panels {
                let corners: Vec<(f64, f64)> = panel.corners.iter().map(|p| (p.x, p.y)).collect();
                let fill = rgb(panel.fill);
                frame.draw_series(std::iter::once(Polygon::new(corners.clone(), fill.filled()))).map_err(plot_error)?;
                let mut outline = corners.clone();
                outline.push(corners[0]);
                frame.draw_series(LineSeries::new(outline, BLACK.mix(0.8))).map_err(plot_error)?;
            }
            for string in &view.strings {
                let line = string.iter().map(|p| (p.x, p.y));
                frame.draw_series(LineSeries::new(line, rgb(STRING_COLOR).stroke_width(2))).map_err(plot_error)?;
            }
        }
        root.present().map_err(plot_error)?;
    }
    Ok(buffer)
}
