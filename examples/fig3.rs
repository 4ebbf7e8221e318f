//! The paper's Fig. 3 A–D for the default design: stored energy against cell length for several
//! string moduli E_s (A, with the reverted well enlarged in B) and several rest lengths W_s (C,
//! enlarged in D). Writes `docs/fig3.svg`.
//!
//! Run with `cargo run --release --example fig3`.

use morphcut::design::Design;
use morphcut::mechanics::{EnergyModel, OgdenLaw, StringSet};
use plotters::prelude::*;

/// Samples per curve.
const SAMPLES: usize = 500;

fn curve(model: &EnergyModel) -> Vec<(f64, f64)> {
    let cell = model.cell();
    let (lo, hi) = (1.15 * cell.reverted_s(), 1.05 * cell.rest_s());
    (0..=SAMPLES)
        .map(|k| model.at(lo + (hi - lo) * k as f64 / SAMPLES as f64))
        .map(|p| (p.point.length, p.energy))
        .collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let design = Design::default_design();
    let model = EnergyModel::of(&design);
    let strings = model.strings().clone();
    let w0 = strings.rest_length;
    let with = |modulus: f64, rest_length: f64| {
        let law = OgdenLaw { modulus, ..strings.law };
        model.with_strings(StringSet::corner_anchored(law, strings.total_area(), rest_length))
    };
    let by_modulus: Vec<(String, Vec<(f64, f64)>)> =
        [24.0, 12.0, 6.0, 3.0, 1.0, 0.3].iter().map(|&e| (format!("E_s = {e} MPa"), curve(&with(e, w0)))).collect();
    let by_length: Vec<(String, Vec<(f64, f64)>)> = [1.0, 1.1, 1.2, 1.3, 1.35, 1.4]
        .iter()
        .map(|&f| (format!("W_s = {f} W0 ({:.1} mm)", f * w0), curve(&with(strings.law.modulus, f * w0))))
        .collect();
    let cell = model.cell();
    let l2 = cell.at(cell.reverted_s()).length;
    let l1 = cell.at(0.0).length;

    std::fs::create_dir_all("docs")?;
    let root = SVGBackend::new("docs/fig3.svg", (1200, 900)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(
        "Fig. 3 A-D reproduced: stored energy U_T against cell length L (default design)",
        ("sans-serif", 22),
    )?;
    let panels = root.split_evenly((2, 2));
    let colors = [
        RGBColor(0, 0, 0),
        RGBColor(31, 119, 180),
        RGBColor(44, 160, 44),
        RGBColor(255, 127, 14),
        RGBColor(214, 39, 40),
        RGBColor(148, 103, 189),
    ];
    let zoom_x = (l2 - 0.5, l2 + 0.35 * (l1 - l2));
    let draw = |area: &DrawingArea<SVGBackend, plotters::coord::Shift>,
                title: &str,
                series: &[(String, Vec<(f64, f64)>)],
                x: (f64, f64),
                y_max: f64|
     -> Result<(), Box<dyn std::error::Error>> {
        let mut chart = ChartBuilder::on(area)
            .caption(title, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(x.0..x.1, 0.0..y_max)?;
        chart.configure_mesh().x_desc("cell length L (mm)").y_desc("U_T (N*mm)").draw()?;
        for ((name, points), color) in series.iter().zip(colors) {
            let visible = points.iter().copied().filter(|&(l, _)| l >= x.0 && l <= x.1);
            chart
                .draw_series(LineSeries::new(visible, color.stroke_width(2)))?
                .label(name.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .draw()?;
        Ok(())
    };
    let full_x = (by_modulus[0].1[0].0, by_modulus[0].1[SAMPLES].0);
    let top = |series: &[(String, Vec<(f64, f64)>)]| {
        series.iter().flat_map(|s| s.1.iter().map(|p| p.1)).fold(0.0, f64::max) * 1.05
    };
    let well_top = |series: &[(String, Vec<(f64, f64)>)]| {
        series
            .iter()
            .flat_map(|s| s.1.iter().filter(|p| p.0 >= zoom_x.0 && p.0 <= zoom_x.1).map(|p| p.1))
            .fold(0.0, f64::max)
            .min(40.0)
    };
    draw(&panels[0], "A: string modulus E_s (W_s = W0)", &by_modulus, full_x, top(&by_modulus))?;
    draw(&panels[1], "B: the reverted well, enlarged", &by_modulus, zoom_x, well_top(&by_modulus))?;
    draw(&panels[2], "C: string rest length W_s (E_s = 12 MPa)", &by_length, full_x, top(&by_length))?;
    draw(&panels[3], "D: the reverted well, enlarged", &by_length, zoom_x, well_top(&by_length))?;
    root.present()?;
    println!("wrote docs/fig3.svg");
    Ok(())
}
