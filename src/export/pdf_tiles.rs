//! Home printing: a sheet too large for the printer, split across A4 or Letter pages at 1:1,
//! with overlaps, crop and registration marks, a page map and a scale bar on every page.
//!
//! ## Purpose and design
//!
//! A 300 × 200 mm laser sheet cannot print at actual size on A4. Each page carries one tile of
//! the sheet, clipped, plus [`OVERLAP`] mm of its neighbours, so the pages can be trimmed at the
//! crop marks and taped with the registration marks on top of each other. Every page also carries
//! a 50 mm scale bar (the sheet's own 100 mm reference rectangle is on one page only), so each
//! printed page can be checked for scale on its own.

use super::guide::Paper;
use super::pdf_canvas::{Align, Canvas, pdf_bytes};
use super::pdf_sheet::draw_sheet;
use crate::layers::Sheet;
use crate::layers::polygon::P2;

/// Unprinted margin on every side of a page (mm): inside what home printers can reach.
pub const MARGIN: f64 = 10.0;
/// Height of the band under each tile for the page's title, scale bar and map (mm).
const FOOTER: f64 = 24.0;
/// How far neighbouring tiles overlap (mm).
pub const OVERLAP: f64 = 10.0;
/// Length of the scale bar on every page (mm).
pub const SCALE_BAR: f64 = 50.0;
/// Length of a crop mark's arms, drawn outside the tile (mm).
const CROP_MARK: f64 = 5.0;
/// Radius of a registration mark (mm).
const REGISTRATION_RADIUS: f64 = 2.5;
/// Colour of the marks: none of the laser operations' colours.
const MARK_COLOR: &str = "#999999";
/// Width of the page map (mm).
const MAP_WIDTH: f64 = 40.0;
/// Font size of the page's title (mm).
const TITLE_SIZE: f64 = 3.0;

/// How a sheet is split: the page size and orientation, and the tile grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tiling {
    /// Page width and height (mm), in the orientation used.
    pub page: [f64; 2],
    /// Tiles across and down.
    pub grid: [usize; 2],
    /// Sheet area one page shows, width and height (mm).
    pub tile: [f64; 2],
}

impl Tiling {
    /// The tiling of `sheet` on `paper` that needs the fewest pages, upright or turned.
    pub fn of(sheet: &Sheet, paper: Paper) -> Tiling {
        let [w, h] = paper.size();
        [[w, h], [h, w]]
            .into_iter()
            .map(|page| {
                let tile = [page[0] - 2.0 * MARGIN, page[1] - 2.0 * MARGIN - FOOTER];
                let count = |length: f64, tile: f64| ((length - OVERLAP) / (tile - OVERLAP)).ceil().max(1.0) as usize;
                let grid = [count(sheet.size[0], tile[0]), count(sheet.size[1], tile[1])];
                Tiling { page, grid, tile }
            })
            .min_by_key(|tiling| tiling.grid[0] * tiling.grid[1])
            .expect("two orientations")
    }

    /// The sheet area `[x0, y0]` (bottom-left, mm) of the tile in `column` and `row` (row 0 at
    /// the sheet's top edge, as the sheet is read).
    pub fn origin(&self, sheet: &Sheet, column: usize, row: usize) -> [f64; 2] {
        let step = [self.tile[0] - OVERLAP, self.tile[1] - OVERLAP];
        [column as f64 * step[0], sheet.size[1] - self.tile[1] - row as f64 * step[1]]
    }
}

fn rectangle(x: f64, y: f64, w: f64, h: f64) -> [P2; 4] {
    [P2::new(x, y), P2::new(x + w, y), P2::new(x + w, y + h), P2::new(x, y + h)]
}

/// Renders `sheet` as a PDF of `paper` pages, each one tile at 1:1.
pub fn write_pdf_tiles(sheet: &Sheet, title: &str, paper: Paper) -> Vec<u8> {
    let tiling = Tiling::of(sheet, paper);
    let [columns, rows] = tiling.grid;
    let mut pages = Vec::new();
    for row in 0..rows {
        for column in 0..columns {
            let mut canvas = Canvas::new(tiling.page[0], tiling.page[1]);
            let [x0, y0] = tiling.origin(sheet, column, row);
            let frame = rectangle(MARGIN, MARGIN + FOOTER, tiling.tile[0], tiling.tile[1]);
            let place = |p: &P2| P2::new(MARGIN + p.x - x0, MARGIN + FOOTER + p.y - y0);
            canvas.begin_clip(&frame);
            draw_sheet(&mut canvas, sheet, place);
            registration_marks(&mut canvas, sheet, &tiling, place);
            canvas.end_clip();
            crop_marks(&mut canvas, &frame);
            let number = row * columns + column + 1;
            let heading = format!(
                "{title}: page {number} of {}, row {} column {}. Print at 100 % (actual size); the bar below is 50 mm.",
                rows * columns,
                row + 1,
                column + 1
            );
            canvas.text(&P2::new(MARGIN, MARGIN + FOOTER - 5.0), TITLE_SIZE, &heading, Align::Left, "#000000");
            scale_bar(&mut canvas, P2::new(MARGIN, MARGIN + 4.0));
            page_map(&mut canvas, sheet, &tiling, [column, row], P2::new(tiling.page[0] - MARGIN - MAP_WIDTH, MARGIN));
            pages.push(canvas.into_page());
        }
    }
    pdf_bytes(title, pages)
}

/// L-shaped marks at the tile's corners, outside it: trim along them.
fn crop_marks(canvas: &mut Canvas, frame: &[P2; 4]) {
    let (lo, hi) = (frame[0], frame[2]);
    for (x, y, sx, sy) in
        [(lo.x, lo.y, -1.0, -1.0), (hi.x, lo.y, 1.0, -1.0), (hi.x, hi.y, 1.0, 1.0), (lo.x, hi.y, -1.0, 1.0)]
    {
        let gap = 1.0;
        canvas.stroke(&[P2::new(x + sx * gap, y), P2::new(x + sx * (gap + CROP_MARK), y)], false, MARK_COLOR, 0.2);
        canvas.stroke(&[P2::new(x, y + sy * gap), P2::new(x, y + sy * (gap + CROP_MARK))], false, MARK_COLOR, 0.2);
    }
}

/// A circle and cross in the middle of every strip two tiles share, at the same sheet point on
/// both pages: lay one over the other to align them.
fn registration_marks(canvas: &mut Canvas, sheet: &Sheet, tiling: &Tiling, place: impl Fn(&P2) -> P2) {
    let [columns, rows] = tiling.grid;
    let mut marks = Vec::new();
    for row in 0..rows {
        for column in 0..columns {
            let [x0, y0] = tiling.origin(sheet, column, row);
            let (w, h) = (tiling.tile[0], tiling.tile[1]);
            if column + 1 < columns {
                let x = tiling.origin(sheet, column + 1, row)[0] + 0.5 * OVERLAP;
                marks.extend([P2::new(x, y0 + 0.25 * h), P2::new(x, y0 + 0.75 * h)]);
            }
            if row + 1 < rows {
                let y = tiling.origin(sheet, column, row + 1)[1] + tiling.tile[1] - 0.5 * OVERLAP;
                marks.extend([P2::new(x0 + 0.25 * w, y), P2::new(x0 + 0.75 * w, y)]);
            }
        }
    }
    for mark in marks {
        let at = place(&mark);
        canvas.circle(&at, REGISTRATION_RADIUS, MARK_COLOR, 0.2);
        let r = 1.6 * REGISTRATION_RADIUS;
        canvas.stroke(&[P2::new(at.x - r, at.y), P2::new(at.x + r, at.y)], false, MARK_COLOR, 0.2);
        canvas.stroke(&[P2::new(at.x, at.y - r), P2::new(at.x, at.y + r)], false, MARK_COLOR, 0.2);
    }
}

/// A 50 mm bar with centimetre ticks, from `at` to the right.
fn scale_bar(canvas: &mut Canvas, at: P2) {
    let outline = rectangle(at.x, at.y, SCALE_BAR, 4.0);
    canvas.stroke(&outline, true, "#000000", 0.2);
    for k in 0..=5 {
        let x = at.x + 10.0 * k as f64;
        canvas.stroke(&[P2::new(x, at.y), P2::new(x, at.y + 4.0)], false, "#000000", 0.2);
    }
    canvas.text(&P2::new(at.x + SCALE_BAR + 3.0, at.y + 1.0), TITLE_SIZE, "50 mm", Align::Left, "#000000");
}

/// The sheet in small with its tiles, this page's filled.
fn page_map(canvas: &mut Canvas, sheet: &Sheet, tiling: &Tiling, [column, row]: [usize; 2], at: P2) {
    let scale = (MAP_WIDTH / sheet.size[0]).min((FOOTER - 6.0) / sheet.size[1]);
    let map = |p: P2| P2::new(at.x + scale * p.x, at.y + scale * p.y);
    let [x0, y0] = tiling.origin(sheet, column, row);
    let current = rectangle(x0, y0, tiling.tile[0], tiling.tile[1]).map(map);
    canvas.fill(&current, "#cccccc");
    for r in 0..tiling.grid[1] {
        for c in 0..tiling.grid[0] {
            let [x, y] = tiling.origin(sheet, c, r);
            canvas.stroke(&rectangle(x, y, tiling.tile[0], tiling.tile[1]).map(map), true, MARK_COLOR, 0.15);
        }
    }
    canvas.stroke(&rectangle(0.0, 0.0, sheet.size[0], sheet.size[1]).map(map), true, "#000000", 0.3);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layers::{Label, Material};

    fn sheet(size: [f64; 2]) -> Sheet {
        Sheet {
            material: Material::Base,
            number: 1,
            size,
            pieces: Vec::new(),
            reference: Vec::new(),
            reference_label: Label { at: P2::origin(), height: 2.0, text: String::new(), within: None },
        }
    }

    #[test]
    fn the_tiles_cover_the_sheet_with_overlaps() {
        for (size, paper) in [([300.0, 200.0], Paper::A4), ([400.0, 300.0], Paper::Letter), ([100.0, 100.0], Paper::A4)]
        {
            let sheet = sheet(size);
            let tiling = Tiling::of(&sheet, paper);
            let [columns, rows] = tiling.grid;
            let last = tiling.origin(&sheet, columns - 1, rows - 1);
            assert!(last[0] + tiling.tile[0] >= size[0] && last[1] <= 0.0, "{size:?}: {tiling:?}");
            assert!(tiling.page[0] <= paper.size()[1] && tiling.page[1] <= paper.size()[1]);
        }
        assert_eq!(Tiling::of(&sheet([300.0, 200.0]), Paper::A4).grid, [2, 1], "two upright A4 pages");
    }
}
