//! A plotters drawing backend on a PDF [`Canvas`]: the charts drawn for SVG (the landscape, the
//! simulation) are drawn by the same code into the assembly guide.
//!
//! plotters draws in whole pixels with y down; a pixel here is [`MM_PER_PIXEL`] mm, placed in a
//! rectangle of the page. Text is Helvetica, measured with its real widths, so plotters lays out
//! labels that fit. PDF has no transparency here: a colour's alpha is mixed with the white page.

use super::pdf_canvas::{Align, Canvas, text_width};
use crate::layers::polygon::P2;
use plotters::prelude::*;
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind, FontTransform, text_anchor,
};

/// The size of one backend pixel on the page (mm).
pub const MM_PER_PIXEL: f64 = 0.1;
/// Segments of a drawn circle.
const CIRCLE_SEGMENTS: usize = 24;

/// A chart's rectangle on a PDF page.
pub struct PdfBackend<'a> {
    canvas: &'a mut Canvas,
    /// The bottom-left corner of the rectangle on the page (mm).
    corner: P2,
    /// The rectangle's size in pixels.
    size: (u32, u32),
}

/// What a PDF canvas cannot do.
#[derive(Debug)]
pub struct PdfBackendError;

impl std::fmt::Display for PdfBackendError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "PDF chart error")
    }
}

impl std::error::Error for PdfBackendError {}

impl<'a> PdfBackend<'a> {
    /// A backend drawing on `canvas` in the rectangle of `width` × `height` mm whose bottom-left
    /// corner is `corner`.
    pub fn new(canvas: &'a mut Canvas, corner: P2, width: f64, height: f64) -> Self {
        let size = ((width / MM_PER_PIXEL).round() as u32, (height / MM_PER_PIXEL).round() as u32);
        PdfBackend { canvas, corner, size }
    }

    fn at(&self, (x, y): BackendCoord) -> P2 {
        P2::new(
            self.corner.x + f64::from(x) * MM_PER_PIXEL,
            self.corner.y + f64::from(self.size.1 as i32 - y) * MM_PER_PIXEL,
        )
    }
}

/// `#rrggbb` of a colour mixed with white by its alpha.
fn hex(color: BackendColor) -> String {
    let mix = |channel: u8| (255.0 - color.alpha * (255.0 - f64::from(channel))).round() as u8;
    let (r, g, b) = color.rgb;
    format!("#{:02x}{:02x}{:02x}", mix(r), mix(g), mix(b))
}

type Result<T = ()> = std::result::Result<T, DrawingErrorKind<PdfBackendError>>;

impl DrawingBackend for PdfBackend<'_> {
    type ErrorType = PdfBackendError;

    fn get_size(&self) -> (u32, u32) {
        self.size
    }

    fn ensure_prepared(&mut self) -> Result {
        Ok(())
    }

    fn present(&mut self) -> Result {
        Ok(())
    }

    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> Result {
        let p = self.at(point);
        let d = MM_PER_PIXEL;
        self.canvas.fill(&[p, P2::new(p.x + d, p.y), P2::new(p.x + d, p.y + d), P2::new(p.x, p.y + d)], &hex(color));
        Ok(())
    }

    fn draw_line<S: BackendStyle>(&mut self, from: BackendCoord, to: BackendCoord, style: &S) -> Result {
        self.draw_path([from, to], style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result {
        let (a, b) = (self.at(upper_left), self.at(bottom_right));
        let corners = [P2::new(a.x, a.y), P2::new(b.x, a.y), P2::new(b.x, b.y), P2::new(a.x, b.y)];
        if fill {
            self.canvas.fill(&corners, &hex(style.color()));
        } else {
            self.canvas.stroke(&corners, true, &hex(style.color()), f64::from(style.stroke_width()) * MM_PER_PIXEL);
        }
        Ok(())
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(&mut self, path: I, style: &S) -> Result {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        let points: Vec<P2> = path.into_iter().map(|p| self.at(p)).collect();
        if points.len() >= 2 {
            let width = f64::from(style.stroke_width().max(1)) * MM_PER_PIXEL;
            self.canvas.stroke(&points, false, &hex(style.color()), width);
        }
        Ok(())
    }

    fn draw_circle<S: BackendStyle>(&mut self, center: BackendCoord, radius: u32, style: &S, fill: bool) -> Result {
        let c = self.at(center);
        let r = f64::from(radius) * MM_PER_PIXEL;
        let points: Vec<P2> = (0..CIRCLE_SEGMENTS)
            .map(|k| {
                let angle = std::f64::consts::TAU * k as f64 / CIRCLE_SEGMENTS as f64;
                P2::new(c.x + r * angle.cos(), c.y + r * angle.sin())
            })
            .collect();
        if fill {
            self.canvas.fill(&points, &hex(style.color()));
        } else {
            self.canvas.stroke(&points, true, &hex(style.color()), f64::from(style.stroke_width()) * MM_PER_PIXEL);
        }
        Ok(())
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vertices: I,
        style: &S,
    ) -> Result {
        let points: Vec<P2> = vertices.into_iter().map(|p| self.at(p)).collect();
        if points.len() >= 3 {
            self.canvas.fill(&points, &hex(style.color()));
        }
        Ok(())
    }

    fn draw_text<T: BackendTextStyle>(&mut self, text: &str, style: &T, pos: BackendCoord) -> Result {
        let size = style.size() * MM_PER_PIXEL;
        let width = text_width(text, size);
        let anchor = style.anchor();
        // Offsets from the anchor to the start of the baseline, in the text's own direction.
        let along = match anchor.h_pos {
            text_anchor::HPos::Left => 0.0,
            text_anchor::HPos::Center => -0.5 * width,
            text_anchor::HPos::Right => -width,
        };
        // Helvetica's cap height is 0.72 em: the baseline sits that far below the top.
        let across = match anchor.v_pos {
            text_anchor::VPos::Top => -0.72 * size,
            text_anchor::VPos::Center => -0.36 * size,
            text_anchor::VPos::Bottom => 0.0,
        };
        let origin = self.at(pos);
        let color = hex(style.color());
        match style.transform() {
            FontTransform::Rotate270 => {
                // Reading upwards: the text runs along +y of the page.
                let start = P2::new(origin.x - across, origin.y + along);
                self.canvas.text_rotated(&start, size, text, 90.0, &color);
            }
            _ => {
                let start = P2::new(origin.x + along, origin.y + across);
                self.canvas.text(&start, size, text, Align::Left, &color);
            }
        }
        Ok(())
    }

    fn estimate_text_size<T: BackendTextStyle>(&self, text: &str, style: &T) -> Result<(u32, u32)> {
        let size = style.size() * MM_PER_PIXEL;
        Ok(((text_width(text, size) / MM_PER_PIXEL).ceil() as u32, style.size().ceil() as u32))
    }
}

/// Draws a plotters chart into the rectangle `width` × `height` mm at `corner` of `canvas`.
pub fn draw_on_page(
    canvas: &mut Canvas,
    corner: P2,
    (width, height): (f64, f64),
    draw: impl FnOnce(&DrawingArea<PdfBackend<'_>, plotters::coord::Shift>) -> std::result::Result<(), String>,
) -> std::result::Result<(), String> {
    let root = PdfBackend::new(canvas, corner, width, height).into_drawing_area();
    draw(&root)?;
    root.present().map_err(|e| e.to_string())
}
