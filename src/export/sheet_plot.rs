//! A sheet's landscape: its energy against its length, a curve per class of branch patterns
//! with the stable states marked, and the force a squeezed sheet needs from rest through W1 and
//! along each branch it can follow with its length still decreasing.

use super::chart::{ChartStyle, Curve, LineChart, Marker, draw_line_chart, legend_column_width, plot_error, rgb};
use crate::mechanics::{PatternCurve, SheetAnalysis};
use plotters::prelude::*;

/// How far past the largest force on the way to W1 the force chart reaches (a multiple).
const FORCE_RANGE_FACTOR: f64 = 4.0;

/// Colours by the number of reverted rows; the expanded sheet is black.
const PALETTE: [&str; 6] = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"];

/// "none reverted", "row 2 reverted", "rows 1, 4 reverted", and how many patterns are alike.
fn legend(patterns: &[Vec<usize>]) -> String {
    let rows = crate::report::reverted_rows_label;
    match patterns {
        [] => String::new(),
        [one] => rows(one),
        [first, ..] => format!("{} and {} alike", rows(first), patterns.len() - 1),
    }
}

fn colour(patterns: &[Vec<usize>]) -> (RGBColor, bool) {
    let reverted = patterns.first().map_or(0, |rows| rows.len());
    let row_zero = patterns.first().is_some_and(|rows| rows.first() == Some(&0));
    if reverted == 0 { (BLACK, false) } else { (rgb(PALETTE[(reverted - 1) % PALETTE.len()]), row_zero) }
}

/// Stable states closer than this on the chart, as a fraction of each axis's span, share one
/// marker and one label ("2, 3"): apart, their numbers would print over each other.
const SHARED_MARKER: [f64; 2] = [0.015, 0.03];
/// States this close (mm, N·mm) are the same point: patterns alike, whose marker already names
/// the first of them.
const SAME_POINT: f64 = 1e-6;

/// A marker per stable state of `analysis` on `energy`, numbered as `check` lists them.
fn mark_states(energy: &mut LineChart, analysis: &SheetAnalysis) {
    let span = [energy.x_range.1 - energy.x_range.0, energy.y_range.1 - energy.y_range.0];
    let shared = [SHARED_MARKER[0] * span[0], SHARED_MARKER[1] * span[1]];
    let mut numbered: Vec<(f64, f64)> = Vec::new();
    for (k, state) in analysis.states.iter().enumerate() {
        let at = (state.length, state.energy);
        let near = |point: (f64, f64), tolerance: [f64; 2]| {
            (point.0 - at.0).abs() <= tolerance[0] && (point.1 - at.1).abs() <= tolerance[1]
        };
        if numbered.iter().any(|&point| near(point, [SAME_POINT; 2])) {
            continue;
        }
        numbered.push(at);
        match energy.markers.iter_mut().find(|marker| near(marker.at, shared)) {
            Some(marker) => marker.label += &format!(", {}", k + 1),
            None => energy.markers.push(Marker { at, label: format!("{}", k + 1) }),
        }
    }
}

/// The two charts: energy against length, and the squeezing force.
pub fn sheet_charts(curves: &[PatternCurve], analysis: &SheetAnalysis) -> [LineChart; 2] {
    let energy_curves: Vec<Curve> = curves
        .iter()
        .map(|curve| {
            let (color, dashed) = colour(&curve.patterns);
            Curve {
                label: Some(legend(&curve.patterns)),
                points: curve.points.iter().map(|p| (p.0, p.1)).collect(),
                color,
                dashed,
            }
        })
        .collect();
    let mut energy = LineChart::fitted(
        "stored energy of the sheet, a curve per class of branch patterns (dashed: row 1 reverted)",
        "sheet length (mm)",
        "U (N*mm)",
        energy_curves,
        0.06,
        true,
    );
    mark_states(&mut energy, analysis);
    let rest = analysis.expanded.map(|k| analysis.states[k].length);
    let mut squeeze: Vec<Curve> = curves
        .iter()
        .filter(|curve| curve.patterns.first().is_some_and(|rows| rows.is_empty()))
        .map(|curve| Curve {
            label: Some("none reverted, from rest to W1".into()),
            points: curve
                .points
                .iter()
                .filter(|p| rest.is_some_and(|rest| p.0 <= rest + 1e-9) && p.2.is_finite())
                .map(|p| (p.0, p.2))
                .collect(),
            color: BLACK,
            dashed: false,
        })
        .collect();
    // A branch whose length stops decreasing locks: its force grows without bound there. The
    // chart shows forces up to a multiple of the largest on the way to W1, and each branch until
    // it leaves that range.
    let shown = FORCE_RANGE_FACTOR
        * squeeze.iter().flat_map(|c| c.points.iter()).map(|p| p.1.abs()).fold(0.0, f64::max).max(1e-9);
    squeeze.extend(analysis.loading.iter().map(|branch| {
        let (color, dashed) = colour(&branch.patterns);
        Curve {
            label: Some(legend(&branch.patterns)),
            points: branch.curve.iter().map(|p| (p.0, p.1)).take_while(|p| p.1.abs() <= shown).collect(),
            color,
            dashed,
        }
    }));
    let force = LineChart::fitted(
        "force to squeeze the sheet, rest to W1 and then on each branch whose length still decreases",
        "sheet length (mm)",
        "F = dU/dLength (N)",
        squeeze,
        0.06,
        true,
    );
    [energy, force]
}

/// Renders the charts of `curves` and `analysis` as an SVG document.
pub fn sheet_landscape_svg(curves: &[PatternCurve], analysis: &SheetAnalysis, title: &str) -> Result<String, String> {
    let charts = sheet_charts(curves, analysis);
    // A legend too long for the plot goes beside it, and the picture widens to keep the plot.
    let (width, height) = (1000, 1100);
    let beside =
        charts.iter().map(|chart| legend_column_width(chart, (width, height / 2), &ChartStyle::SVG)).max().unwrap_or(0);
    let mut buffer = String::new();
    {
        let root = SVGBackend::with_string(&mut buffer, (width + beside, height)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let root = root.titled(title, ("sans-serif", 26)).map_err(plot_error)?;
        for (panel, chart) in root.split_evenly((2, 1)).iter().zip(&charts) {
            draw_line_chart(panel, chart, &ChartStyle::SVG)?;
        }
        root.present().map_err(plot_error)?;
    }
    Ok(buffer)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Design;
    use crate::mechanics::SheetModel;

    /// On the programmed 4 × 3 template, states 2 and 3 lie 0.05 mm and 9.6 N·mm apart (states 3
    /// to 5 at one point): one marker says "2, 3", and every state is named on some marker.
    #[test]
    fn states_too_close_to_label_apart_share_a_marker() {
        let text = include_str!("../../templates/sheets/programmed-4x3.toml");
        let model = SheetModel::of(&Design::from_toml(text, "programmed-4x3").unwrap());
        let analysis = model.analyze();
        let [energy, _] = sheet_charts(&model.landscape(), &analysis);
        let labels: Vec<&str> = energy.markers.iter().map(|marker| marker.label.as_str()).collect();
        assert!(labels.contains(&"2, 3"), "{labels:?}");
        let named: Vec<usize> =
            labels.iter().flat_map(|label| label.split(", ")).map(|number| number.parse().unwrap()).collect();
        for (k, state) in analysis.states.iter().enumerate() {
            let same = |j: &usize| {
                let other = &analysis.states[*j - 1];
                (other.length - state.length).abs() <= SAME_POINT && (other.energy - state.energy).abs() <= SAME_POINT
            };
            assert!(named.iter().any(same), "state {} is named", k + 1);
        }
    }

    /// A 10-row sheet has 20 classes of patterns: its legends go beside the plots, which keep
    /// their 1000 pixels as the picture widens, and every class is named, its rows as ranges.
    #[test]
    fn a_long_legend_goes_beside_the_plot_and_the_picture_widens() {
        let text = include_str!("../../templates/sheets/uniform-4x3.toml").replace("rows = 4 ", "rows = 10 ");
        let model = SheetModel::of(&Design::from_toml(&text, "uniform-10x3").unwrap());
        let (curves, analysis) = (model.landscape(), model.analyze());
        let charts = sheet_charts(&curves, &analysis);
        assert_eq!(charts[0].curves.len(), 20);
        let beside = legend_column_width(&charts[0], (1000, 550), &ChartStyle::SVG);
        assert!(beside > 0, "the energy legend goes beside its plot");
        let svg = sheet_landscape_svg(&curves, &analysis, "uniform-10x3").unwrap();
        let width: u32 = svg.split("width=\"").nth(1).and_then(|w| w.split('"').next()).unwrap().parse().unwrap();
        assert!(width >= 1000 + beside, "{width}");
        for label in ["none reverted", "rows 1-9 reverted and 8 alike", "rows 2-10 reverted", "rows 1-10 reverted"] {
            assert!(svg.contains(&format!(">\n{label}\n</text>")), "{label} in the legend");
        }
    }
}
