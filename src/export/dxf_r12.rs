//! DXF R12 sheets, written by hand: R12 has no LWPOLYLINE and no units header, and the `dxf`
//! crate's R12 output is broken (it drops LWPOLYLINEs and writes R13 subclass markers).
//!
//! Closed POLYLINE / VERTEX / SEQEND, CIRCLE and TEXT entities on one layer per operation.

use super::sheet_walk::{SheetSurface, walk_sheet};
use super::{COORD_DECIMALS, Operation};
use crate::layers::polygon::P2;
use crate::layers::{Label, Sheet};
use std::fmt::Write;

/// Renders `sheet` as a DXF R12 (AC1009) file.
pub fn write_dxf_r12(sheet: &Sheet) -> Vec<u8> {
    let mut out = Dxf(String::new());
    // R12 has no $INSUNITS: say it in a comment, which every reader skips.
    out.pair(999, "morphcut: every coordinate is in millimetres (R12 has no units header; import at 1 unit = 1 mm)");
    out.pair(0, "SECTION");
    out.pair(2, "HEADER");
    out.pair(9, "$ACADVER");
    out.pair(1, "AC1009");
    out.pair(9, "$EXTMIN");
    out.point(0.0, 0.0);
    out.pair(9, "$EXTMAX");
    out.point(sheet.size[0], sheet.size[1]);
    out.pair(9, "$LIMMIN");
    out.number(10, 0.0);
    out.number(20, 0.0);
    out.pair(9, "$LIMMAX");
    out.number(10, sheet.size[0]);
    out.number(20, sheet.size[1]);
    out.pair(0, "ENDSEC");

    out.pair(0, "SECTION");
    out.pair(2, "TABLES");
    out.pair(0, "TABLE");
    out.pair(2, "LTYPE");
    out.pair(70, "1");
    out.pair(0, "LTYPE");
    out.pair(2, "CONTINUOUS");
    out.pair(70, "0");
    out.pair(3, "Solid line");
    out.pair(72, "65");
    out.pair(73, "0");
    out.pair(40, "0.0");
    out.pair(0, "ENDTAB");
    out.pair(0, "TABLE");
    out.pair(2, "LAYER");
    out.pair(70, &Operation::ALL.len().to_string());
    for op in Operation::ALL {
        out.pair(0, "LAYER");
        out.pair(2, op.dxf_layer());
        out.pair(70, "0");
        out.pair(62, &op.aci().to_string());
        out.pair(6, "CONTINUOUS");
    }
    out.pair(0, "ENDTAB");
    out.pair(0, "ENDSEC");

    out.pair(0, "SECTION");
    out.pair(2, "ENTITIES");
    walk_sheet(sheet, &mut out);
    out.pair(0, "ENDSEC");
    out.pair(0, "EOF");
    out.0.into_bytes()
}

impl SheetSurface for Dxf {
    fn polygon(&mut self, op: Operation, points: &[P2]) {
        self.polyline(op, points);
    }

    fn circle(&mut self, op: Operation, centre: &P2, radius: f64) {
        self.entity("CIRCLE", op);
        self.point(centre.x, centre.y);
        self.number(40, radius);
    }

    /// Centred on the alignment point, which DXF puts half a cap height above the baseline.
    fn label(&mut self, op: Operation, label: &Label) {
        let (x, y) = (label.at.x, label.at.y - 0.5 * label.height);
        self.entity("TEXT", op);
        self.point(x, y);
        self.number(40, label.height);
        self.pair(1, &label.text);
        self.pair(72, "1"); // centred on the alignment point
        self.number(11, x);
        self.number(21, y);
        self.number(31, 0.0);
    }
}

/// A DXF text being written, one group code and value per pair of lines.
struct Dxf(String);

impl Dxf {
    fn pair(&mut self, code: u16, value: &str) {
        // Writing into a String cannot fail.
        let _ = write!(self.0, "{code:>3}\n{value}\n");
    }

    fn number(&mut self, code: u16, value: f64) {
        let value = super::round_coord(value);
        self.pair(code, &format!("{value:.COORD_DECIMALS$}"));
    }

    fn point(&mut self, x: f64, y: f64) {
        self.number(10, x);
        self.number(20, y);
        self.number(30, 0.0);
    }

    fn entity(&mut self, kind: &str, op: Operation) {
        self.pair(0, kind);
        self.pair(8, op.dxf_layer());
    }

    fn polyline(&mut self, op: Operation, points: &[P2]) {
        self.entity("POLYLINE", op);
        self.pair(66, "1");
        self.point(0.0, 0.0);
        self.pair(70, "1"); // closed
        for p in points {
            self.entity("VERTEX", op);
            self.point(p.x, p.y);
        }
        self.entity("SEQEND", op);
    }
}
