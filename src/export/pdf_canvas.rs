//! A small drawing surface in millimetres that becomes printpdf pages: the one place where
//! PDF units (points, 72 per inch) are made.

use crate::layers::polygon::P2;
use printpdf::{
    BuiltinFont, Color, Line, LinePoint, Mm, Op, PaintMode, PdfDocument, PdfFontHandle, PdfPage, PdfSaveOptions, Point,
    Polygon, PolygonRing, Pt, Rgb, TextItem, TextMatrix, WindingOrder,
};

/// Segments of the polygon that draws a circle: 0.002 mm chord error on a 1 mm hole.
const CIRCLE_SEGMENTS: usize = 96;
/// Points per millimetre.
const PT_PER_MM: f64 = 72.0 / 25.4;

/// Helvetica advance widths (per 1000 em) for ASCII 32..=126, from Adobe's AFM.
const HELVETICA_WIDTHS: [u16; 95] = [
    278, 278, 355, 556, 556, 889, 667, 191, 333, 333, 389, 584, 278, 333, 278, 278, // space../
    556, 556, 556, 556, 556, 556, 556, 556, 556, 556, // 0..9
    278, 278, 584, 584, 584, 556, 1015, // :..@
    667, 667, 722, 722, 667, 611, 778, 722, 278, 500, 667, 556, 833, 722, 778, 667, 778, 722, 667, 611, 722, 667, 944,
    667, 667, 611, // A..Z
    278, 278, 278, 469, 556, 333, // [..`
    556, 556, 500, 556, 556, 278, 556, 556, 222, 222, 500, 222, 833, 556, 556, 556, 556, 333, 500, 278, 556, 500, 722,
    500, 500, 500, // a..z
    334, 260, 334, 584, // {..~
];

/// Width of `text` in Helvetica at `size_mm` cap-to-cap font size (mm). Characters outside ASCII
/// count a full em, so text never runs wider than measured.
pub fn text_width(text: &str, size_mm: f64) -> f64 {
    text.chars()
        .map(|ch| match ch as u32 {
            32..=126 => f64::from(HELVETICA_WIDTHS[ch as usize - 32]),
            _ => 1000.0,
        })
        .sum::<f64>()
        * size_mm
        / 1000.0
}

/// Splits `text` into lines no wider than `width` (mm) at font size `size_mm`.
pub fn wrap(text: &str, size_mm: f64, width: f64) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        let candidate = if line.is_empty() { word.to_string() } else { format!("{line} {word}") };
        if text_width(&candidate, size_mm) <= width || line.is_empty() {
            line = candidate;
        } else {
            lines.push(std::mem::replace(&mut line, word.to_string()));
        }
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// An RGB colour from `#rrggbb`.
pub fn hex_color(hex: &str) -> Color {
    let channel = |i: usize| f32::from(u8::from_str_radix(&hex[i..i + 2], 16).unwrap_or(0)) / 255.0;
    Color::Rgb(Rgb { r: channel(1), g: channel(3), b: channel(5), icc_profile: None })
}

/// Horizontal placement of text relative to its anchor point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Align {
    /// The anchor is the start of the baseline.
    Left,
    /// The anchor is the middle of the baseline.
    Center,
}

/// One page being drawn, in mm with y up from the bottom-left corner.
pub struct Canvas {
    width: f64,
    height: f64,
    ops: Vec<Op>,
}

fn point(p: &P2) -> Point {
    Point { x: Pt((p.x * PT_PER_MM) as f32), y: Pt((p.y * PT_PER_MM) as f32) }
}

fn line_points(points: &[P2]) -> Vec<LinePoint> {
    points.iter().map(|p| LinePoint { p: point(p), bezier: false }).collect()
}

impl Canvas {
    /// A blank page of `width` × `height` mm.
    pub fn new(width: f64, height: f64) -> Canvas {
        Canvas { width, height, ops: Vec::new() }
    }

    /// Page width (mm).
    pub fn width(&self) -> f64 {
        self.width
    }

    fn stroke_style(&mut self, color: &str, width_mm: f64) {
        self.ops.push(Op::SetOutlineColor { col: hex_color(color) });
        self.ops.push(Op::SetOutlineThickness { pt: Pt((width_mm * PT_PER_MM) as f32) });
    }

    /// Strokes the polyline through `points`, closed or open.
    pub fn stroke(&mut self, points: &[P2], closed: bool, color: &str, width_mm: f64) {
        self.stroke_style(color, width_mm);
        self.ops.push(Op::DrawLine { line: Line { points: line_points(points), is_closed: closed } });
    }

    /// Fills the polygon `points`.
    pub fn fill(&mut self, points: &[P2], color: &str) {
        self.ops.push(Op::SetFillColor { col: hex_color(color) });
        let polygon = Polygon {
            rings: vec![PolygonRing { points: line_points(points) }],
            mode: PaintMode::Fill,
            winding_order: WindingOrder::NonZero,
        };
        self.ops.push(Op::DrawPolygon { polygon });
    }

    /// Restricts everything drawn until [`Canvas::end_clip`] to the polygon `points`.
    pub fn begin_clip(&mut self, points: &[P2]) {
        self.ops.push(Op::SaveGraphicsState);
        let polygon = Polygon {
            rings: vec![PolygonRing { points: line_points(points) }],
            mode: PaintMode::Clip,
            winding_order: WindingOrder::NonZero,
        };
        self.ops.push(Op::DrawPolygon { polygon });
    }

    /// Ends the clip of the last [`Canvas::begin_clip`].
    pub fn end_clip(&mut self) {
        self.ops.push(Op::RestoreGraphicsState);
    }

    /// Strokes a circle.
    pub fn circle(&mut self, center: &P2, radius: f64, color: &str, width_mm: f64) {
        let points: Vec<P2> = (0..CIRCLE_SEGMENTS)
            .map(|k| {
                let angle = std::f64::consts::TAU * k as f64 / CIRCLE_SEGMENTS as f64;
                P2::new(center.x + radius * angle.cos(), center.y + radius * angle.sin())
            })
            .collect();
        self.stroke(&points, true, color, width_mm);
    }

    /// Writes `text` with its baseline at `at`, `size_mm` tall (the font size), in `color`.
    pub fn text(&mut self, at: &P2, size_mm: f64, text: &str, align: Align, color: &str) {
        let x = match align {
            Align::Left => at.x,
            Align::Center => at.x - 0.5 * text_width(text, size_mm),
        };
        self.ops.extend([
            Op::StartTextSection,
            Op::SetFillColor { col: hex_color(color) },
            Op::SetFont {
                font: PdfFontHandle::Builtin(BuiltinFont::Helvetica),
                size: Pt((size_mm * PT_PER_MM) as f32),
            },
            Op::SetTextCursor { pos: point(&P2::new(x, at.y)) },
            Op::ShowText { items: vec![TextItem::Text(text.to_string())] },
            Op::EndTextSection,
        ]);
    }

    /// Writes `text` with its baseline starting at `at`, turned `degrees` counter-clockwise.
    pub fn text_rotated(&mut self, at: &P2, size_mm: f64, text: &str, degrees: f64, color: &str) {
        let p = point(at);
        self.ops.extend([
            Op::StartTextSection,
            Op::SetFillColor { col: hex_color(color) },
            Op::SetFont {
                font: PdfFontHandle::Builtin(BuiltinFont::Helvetica),
                size: Pt((size_mm * PT_PER_MM) as f32),
            },
            Op::SetTextMatrix { matrix: TextMatrix::TranslateRotate(p.x, p.y, degrees as f32) },
            Op::ShowText { items: vec![TextItem::Text(text.to_string())] },
            Op::EndTextSection,
        ]);
    }

    /// The finished page.
    pub fn into_page(self) -> PdfPage {
        PdfPage::new(Mm(self.width as f32), Mm(self.height as f32), self.ops)
    }
}

/// A PDF of `pages`, titled `title`. printpdf writes no clock time and no random identifiers
/// with these options, so the bytes are reproducible.
pub fn pdf_bytes(title: &str, pages: Vec<PdfPage>) -> Vec<u8> {
    let mut document = PdfDocument::new(title);
    document.with_pages(pages).save(&PdfSaveOptions::default(), &mut Vec::new())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wraps_to_the_width() {
        let lines = wrap("the quick brown fox jumps over the lazy dog", 4.0, 30.0);
        assert!(lines.len() > 1);
        assert!(lines.iter().all(|l| text_width(l, 4.0) <= 30.0), "{lines:?}");
        assert_eq!(lines.join(" "), "the quick brown fox jumps over the lazy dog");
    }

    #[test]
    fn helvetica_widths_match_the_afm() {
        assert!((text_width("0", 10.0) - 5.56).abs() < 1e-12);
        assert!((text_width("W", 1.0) - 0.944).abs() < 1e-12);
    }
}
