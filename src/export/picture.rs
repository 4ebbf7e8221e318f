//! A state as a picture, described as data ([`Picture`]) and drawn by one function on any
//! plotters backend: the landscape plot's key frames of the cell and the simulation plot's frames
//! of the deformed mesh are drawn the same way, fitted square to their area under a caption.

use super::chart::{plot_error, rgb};
use crate::layers::polygon::{P2, bounds};
use plotters::coord::Shift;
use plotters::prelude::*;

/// Room around the picture, as a fraction of its larger side.
const FRAME_PAD: f64 = 0.1;

/// One filled outline.
#[derive(Debug, Clone, PartialEq)]
pub struct Shape {
    /// Its corners on the picture plane (mm).
    pub corners: Vec<P2>,
    /// Its fill colour (`#rrggbb`).
    pub fill: &'static str,
}

/// A picture: shapes painted in order, their outlines, and lines over them.
#[derive(Debug, Clone, PartialEq)]
pub struct Picture {
    /// Caption above it.
    pub caption: String,
    /// The shapes, the farthest first.
    pub shapes: Vec<Shape>,
    /// Opacity of the shapes' black outlines, 0 to 1.
    pub outline: f64,
    /// Lines drawn over the shapes (the strings), in `line_color` (`#rrggbb`).
    pub lines: Vec<[P2; 2]>,
    /// Colour of the lines.
    pub line_color: &'static str,
}

/// Draws `picture` into `area`, with its caption in `caption_size` pixels.
pub fn draw_picture<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    picture: &Picture,
    caption_size: u32,
) -> Result<(), String> {
    let (lo, hi) = bounds(picture.shapes.iter().flat_map(|shape| shape.corners.iter().copied()));
    let size = (hi.x - lo.x).max(hi.y - lo.y) * (1.0 + FRAME_PAD);
    let (cx, cy) = (0.5 * (lo.x + hi.x), 0.5 * (lo.y + hi.y));
    let mut frame = ChartBuilder::on(area)
        .caption(&picture.caption, ("sans-serif", caption_size))
        .build_cartesian_2d((cx - 0.5 * size)..(cx + 0.5 * size), (cy - 0.5 * size)..(cy + 0.5 * size))
        .map_err(plot_error)?;
    for shape in &picture.shapes {
        let corners: Vec<(f64, f64)> = shape.corners.iter().map(|p| (p.x, p.y)).collect();
        frame
            .draw_series(std::iter::once(Polygon::new(corners.clone(), rgb(shape.fill).filled())))
            .map_err(plot_error)?;
        let mut outline = corners.clone();
        outline.push(corners[0]);
        frame.draw_series(LineSeries::new(outline, BLACK.mix(picture.outline))).map_err(plot_error)?;
    }
    for line in &picture.lines {
        let points = line.iter().map(|p| (p.x, p.y));
        frame.draw_series(LineSeries::new(points, rgb(picture.line_color).stroke_width(2))).map_err(plot_error)?;
    }
    Ok(())
}
