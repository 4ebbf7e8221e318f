//! PDF sheets at 1:1: one page the size of the sheet, the same paths and colours as the SVG.

use super::Operation;
use super::pdf_canvas::{Align, Canvas, pdf_bytes};
use crate::layers::Sheet;
use crate::layers::polygon::P2;

/// Stroke width of cuts (mm), the SVG's hairline.
const HAIRLINE: f64 = 0.01;

/// Renders `sheet` as a one-page PDF whose page is the sheet.
pub fn write_pdf_sheet(sheet: &Sheet, title: &str) -> Vec<u8> {
    let mut canvas = Canvas::new(sheet.size[0], sheet.size[1]);
    draw_sheet(&mut canvas, sheet, |p| *p);
    pdf_bytes(title, vec![canvas.into_page()])
}

/// Draws `sheet` onto `canvas` at 1:1, each sheet point placed by `place` (a translation), in
/// the operations' order and colours.
pub fn draw_sheet(canvas: &mut Canvas, sheet: &Sheet, place: impl Fn(&P2) -> P2) {
    let moved = |points: &[P2]| points.iter().map(&place).collect::<Vec<_>>();
    for op in Operation::ALL {
        let color = op.svg_color();
        match op {
            Operation::Engrave => {
                for area in sheet.pieces.iter().flat_map(|p| &p.engraved) {
                    canvas.fill(&moved(area), color);
                }
            }
            Operation::InnerCut => {
                for hole in sheet.pieces.iter().flat_map(|p| &p.holes) {
                    canvas.circle(&place(&hole.center), hole.radius, color, HAIRLINE);
                }
            }
            Operation::OuterCut => {
                canvas.stroke(&moved(&sheet.reference), true, color, HAIRLINE);
                for piece in &sheet.pieces {
                    canvas.stroke(&moved(&piece.outline), true, color, HAIRLINE);
                }
            }
            Operation::Annotate => {
                for label in sheet.pieces.iter().flat_map(|p| &p.labels).chain(std::iter::once(&sheet.reference_label))
                {
                    // The SVG's text is 1.4 × the label height with its baseline 0.35 × below the centre.
                    let baseline = place(&P2::new(label.at.x, label.at.y - 0.35 * label.height));
                    canvas.text(&baseline, 1.4 * label.height, &label.text, Align::Center, color);
                }
            }
        }
    }
}
