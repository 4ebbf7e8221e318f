//! Line plots drawn straight onto a guide page: the energy landscape and the force.

use super::flow::{Area, BODY, INK};
use crate::export::pdf_canvas::{Align, Canvas};
use crate::layers::polygon::P2;

/// Room left of and below the plot frame for tick labels and axis titles (mm).
const LEFT: f64 = 16.0;
const BOTTOM: f64 = 11.0;
/// Tick label size (mm).
const TICK: f64 = 0.8 * BODY;
/// Most ticks on an axis (a nice step gives 4 to 10).
const MAX_TICKS: usize = 50;

/// One curve: points (x, y) in data units, its colour and legend name.
pub struct Series<'a> {
    /// The points.
    pub points: Vec<(f64, f64)>,
    /// Stroke colour.
    pub color: &'a str,
    /// Legend text.
    pub name: &'a str,
}

/// A marked point with a label.
pub struct Marker<'a> {
    /// Position in data units.
    pub at: (f64, f64),
    /// Label beside it.
    pub label: &'a str,
}

/// Round tick spacing for a range: 1, 2 or 5 times a power of ten, about `count` ticks.
fn tick_step(span: f64, count: f64) -> f64 {
    let raw = span / count;
    let power = 10f64.powf(raw.log10().floor());
    let scaled = raw / power;
    let nice = if scaled < 1.5 {
        1.0
    } else if scaled < 3.5 {
        2.0
    } else if scaled < 7.5 {
        5.0
    } else {
        10.0
    };
    nice * power
}

fn format_tick(value: f64, step: f64) -> String {
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    // A tick at zero reached by accumulation can be -1e-15: print it as 0.
    let value = if value.abs() < 1e-9 * step { 0.0 } else { value };
    format!("{value:.decimals$}")
}

/// Draws a framed plot of `series` with `markers` and vertical `guides` (x, label) into `area`.
pub fn line_plot(
    canvas: &mut Canvas,
    area: Area,
    title: (&str, &str),
    series: &[Series],
    markers: &[Marker],
    guides: &[(f64, &str)],
) {
    let all = series.iter().flat_map(|s| s.points.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for &(x, y) in all {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    if y0 == y1 {
        y1 = y0 + 1.0;
    }
    let pad = 0.05 * (y1 - y0);
    (y0, y1) = (y0 - pad, y1 + pad);
    let frame = Area { x: area.x + LEFT, y: area.y + BOTTOM, w: area.w - LEFT - 2.0, h: area.h - BOTTOM - 6.0 };
    let map = |(x, y): (f64, f64)| {
        P2::new(frame.x + (x - x0) / (x1 - x0) * frame.w, frame.y + (y - y0) / (y1 - y0) * frame.h)
    };
    let corners = [
        P2::new(frame.x, frame.y),
        P2::new(frame.x + frame.w, frame.y),
        P2::new(frame.x + frame.w, frame.y + frame.h),
        P2::new(frame.x, frame.y + frame.h),
    ];
    canvas.stroke(&corners, true, INK, 0.25);
    let (x_step, y_step) = (tick_step(x1 - x0, 6.0), tick_step(y1 - y0, 5.0));
    let mut x = (x0 / x_step).ceil() * x_step;
    for _ in 0..MAX_TICKS {
        if x.partial_cmp(&(x1 + 1e-9 * x_step)).is_none_or(|order| order.is_gt()) {
            break;
        }
        let p = map((x, y0));
        canvas.stroke(&[p, P2::new(p.x, p.y + 1.2)], false, INK, 0.2);
        canvas.text(&P2::new(p.x, p.y - 1.2 - TICK), TICK, &format_tick(x, x_step), Align::Center, INK);
        x += x_step;
    }
    let mut y = (y0 / y_step).ceil() * y_step;
    for _ in 0..MAX_TICKS {
        if y.partial_cmp(&(y1 + 1e-9 * y_step)).is_none_or(|order| order.is_gt()) {
            break;
        }
        let p = map((x0, y));
        canvas.stroke(&[p, P2::new(p.x + 1.2, p.y)], false, INK, 0.2);
        let label = format_tick(y, y_step);
        canvas.text(
            &P2::new(p.x - 1.5 - crate::export::pdf_canvas::text_width(&label, TICK), p.y - 0.35 * TICK),
            TICK,
            &label,
            Align::Left,
            INK,
        );
        y += y_step;
    }
    if y0 < 0.0 && y1 > 0.0 {
        canvas.stroke(&[map((x0, 0.0)), map((x1, 0.0))], false, "#999999", 0.15);
    }
    for &(x, label) in guides {
        let (bottom, top) = (map((x, y0)), map((x, y1)));
        canvas.stroke(&[bottom, top], false, "#aaaaaa", 0.15);
        canvas.text(&P2::new(top.x + 0.8, top.y - 3.0), TICK, label, Align::Left, "#555555");
    }
    for s in series {
        let points: Vec<P2> = s.points.iter().map(|&p| map(p)).collect();
        canvas.stroke(&points, false, s.color, 0.35);
    }
    for marker in markers {
        let p = map(marker.at);
        canvas.circle(&p, 0.9, "#000000", 0.3);
        canvas.text(&P2::new(p.x + 1.5, p.y + 1.2), TICK, marker.label, Align::Left, INK);
    }
    // Legend, top right inside the frame.
    let mut legend_y = frame.y + frame.h - 4.0;
    for s in series {
        let start = P2::new(frame.x + frame.w - 42.0, legend_y + 0.8);
        canvas.stroke(&[start, P2::new(start.x + 6.0, start.y)], false, s.color, 0.5);
        canvas.text(&P2::new(start.x + 8.0, legend_y), TICK, s.name, Align::Left, INK);
        legend_y -= 4.0;
    }
    canvas.text(&P2::new(frame.x + 0.5 * frame.w, area.y + 0.5), BODY * 0.9, title.0, Align::Center, INK);
    canvas.text(&P2::new(frame.x + 1.5, frame.y + frame.h + 1.5), BODY * 0.9, title.1, Align::Left, INK);
}
