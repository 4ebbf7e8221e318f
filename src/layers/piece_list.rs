//! Where every piece went: one line per piece with its material, its laser sheet and its place
//! there, the list a maker ticks off while peeling pieces out of many sheets.

use super::polygon::bounds;
use super::{Piece, Sheet};

/// One placed piece.
#[derive(Debug, Clone, PartialEq)]
pub struct PieceLine {
    /// Its name, as labelled ("base piece 2", "tab S7").
    pub name: String,
    /// Its material's key.
    pub material: &'static str,
    /// The 1-based number of its sheet among that material's sheets.
    pub sheet: usize,
    /// Its bounding box's lower-left corner on the sheet and its size (mm, y up).
    pub position: [f64; 2],
    /// Its bounding box's width and height (mm).
    pub size: [f64; 2],
    /// Its area, less its holes (mm²).
    pub area: f64,
    /// The panels it holds or belongs to, as labelled ("R2C3 A1").
    pub panels: Vec<String>,
}

/// Every piece on `sheets`, sheet by sheet.
pub fn piece_lines(sheets: &[Sheet], labelled_by_cell: bool) -> Vec<PieceLine> {
    sheets
        .iter()
        .flat_map(|sheet| {
            sheet.pieces.iter().map(move |piece: &Piece| {
                let (lo, hi) = bounds(piece.outline.iter().copied());
                PieceLine {
                    name: piece.name.clone(),
                    material: sheet.material.key(),
                    sheet: sheet.number,
                    position: [lo.x, lo.y],
                    size: [hi.x - lo.x, hi.y - lo.y],
                    area: piece.area(),
                    panels: piece.panels.iter().map(|p| p.label(labelled_by_cell)).collect(),
                }
            })
        })
        .collect()
}

/// The list as CSV: piece, material, sheet, x, y, width, height (mm), area (mm²), panels.
pub fn piece_list_csv(lines: &[PieceLine]) -> String {
    let mut out = String::from("piece,material,sheet,x_mm,y_mm,width_mm,height_mm,area_mm2,panels\n");
    for line in lines {
        out += &format!(
            "{},{},{},{:.2},{:.2},{:.2},{:.2},{:.1},{}\n",
            line.name,
            line.material,
            line.sheet,
            line.position[0],
            line.position[1],
            line.size[0],
            line.size[1],
            line.area,
            line.panels.join(" ")
        );
    }
    out
}
