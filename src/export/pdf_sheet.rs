//! PDF sheets at 1:1: one page the size of the sheet, the same paths and colours as the SVG.

use super::Operation;
use super::pdf_canvas::{Align, Canvas, pdf_bytes};
use super::sheet_walk::{BASELINE_BELOW_CENTRE, FONT_PER_CAP, HAIRLINE, SheetSurface, walk_sheet};
use crate::layers::polygon::P2;
use crate::layers::{Label, Sheet};

/// Renders `sheet` as a one-page PDF whose page is the sheet.
pub fn write_pdf_sheet(sheet: &Sheet, title: &str) -> Vec<u8> {
    let mut canvas = Canvas::new(sheet.size[0], sheet.size[1]);
    draw_sheet(&mut canvas, sheet, |p| *p);
    pdf_bytes(title, vec![canvas.into_page()])
}

/// Draws `sheet` onto `canvas` at 1:1, each sheet point placed by `place` (a translation).
pub fn draw_sheet(canvas: &mut Canvas, sheet: &Sheet, place: impl Fn(&P2) -> P2) {
    walk_sheet(sheet, &mut PdfSurface { canvas, place });
}

/// A canvas being drawn, with where each sheet point goes on it.
struct PdfSurface<'a, F: Fn(&P2) -> P2> {
    canvas: &'a mut Canvas,
    place: F,
}

impl<F: Fn(&P2) -> P2> SheetSurface for PdfSurface<'_, F> {
    fn polygon(&mut self, op: Operation, points: &[P2]) {
        let points: Vec<P2> = points.iter().map(&self.place).collect();
        if op == Operation::Engrave {
            self.canvas.fill(&points, op.svg_color());
        } else {
            self.canvas.stroke(&points, true, op.svg_color(), HAIRLINE);
        }
    }

    fn circle(&mut self, op: Operation, centre: &P2, radius: f64) {
        self.canvas.circle(&(self.place)(centre), radius, op.svg_color(), HAIRLINE);
    }

    fn label(&mut self, op: Operation, label: &Label) {
        let baseline = (self.place)(&P2::new(label.at.x, label.at.y - BASELINE_BELOW_CENTRE * label.height));
        self.canvas.text(&baseline, FONT_PER_CAP * label.height, &label.text, Align::Center, op.svg_color());
    }
}
