//! A page flow for the assembly guide: text and drawings placed top to bottom, wrapped to the
//! page's width and moved to a new page when they would not fit, so nothing leaves its page.

use crate::export::pdf_canvas::{Align, Canvas, wrap};
use crate::layers::polygon::P2;

/// Page margin (mm).
pub const MARGIN: f64 = 15.0;
/// Body text size (mm): about 10 pt.
pub const BODY: f64 = 3.5;
/// Heading size (mm).
pub const HEADING: f64 = 6.0;
/// Line pitch as a multiple of the text size.
const LEADING: f64 = 1.35;
/// Text colour.
pub const INK: &str = "#000000";

/// A rectangle on the page (mm), y up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Area {
    /// Left edge.
    pub x: f64,
    /// Bottom edge.
    pub y: f64,
    /// Width.
    pub w: f64,
    /// Height.
    pub h: f64,
}

/// Pages being filled from the top.
pub struct Flow {
    size: [f64; 2],
    pages: Vec<Canvas>,
    /// Distance of the next line's top from the page bottom (mm).
    cursor: f64,
}

impl Flow {
    /// A flow on pages of `size` (mm).
    pub fn new(size: [f64; 2]) -> Flow {
        Flow { size, pages: vec![Canvas::new(size[0], size[1])], cursor: size[1] - MARGIN }
    }

    /// Width available for content (mm).
    pub fn width(&self) -> f64 {
        self.size[0] - 2.0 * MARGIN
    }

    /// Starts a new page.
    pub fn new_page(&mut self) {
        self.pages.push(Canvas::new(self.size[0], self.size[1]));
        self.cursor = self.size[1] - MARGIN;
    }

    fn page(&mut self) -> &mut Canvas {
        self.pages.last_mut().expect("a page is open")
    }

    /// Reserves `height` mm at the cursor, on a new page when it does not fit, and returns it.
    pub fn reserve(&mut self, height: f64) -> Area {
        if self.cursor - height < MARGIN && self.cursor < self.size[1] - MARGIN {
            self.new_page();
        }
        let height = height.min(self.size[1] - 2.0 * MARGIN);
        self.cursor -= height;
        Area { x: MARGIN, y: self.cursor, w: self.width(), h: height }
    }

    /// Vertical space (mm).
    pub fn gap(&mut self, height: f64) {
        self.cursor -= height;
    }

    /// One line of text at `size`, no wider than the page.
    fn line(&mut self, text: &str, size: f64, indent: f64, color: &str) {
        let area = self.reserve(size * LEADING);
        let baseline = P2::new(area.x + indent, area.y + 0.3 * size);
        self.page().text(&baseline, size, text, Align::Left, color);
    }

    /// A heading; it starts a new page when fewer than `keep` mm would follow it.
    pub fn heading(&mut self, text: &str, keep: f64) {
        if self.cursor - HEADING * LEADING - keep < MARGIN {
            self.new_page();
        }
        self.gap(0.5 * HEADING);
        for line in wrap(text, HEADING, self.width()) {
            self.line(&line, HEADING, 0.0, INK);
        }
        self.gap(0.3 * HEADING);
    }

    /// A paragraph of body text, wrapped.
    pub fn paragraph(&mut self, text: &str) {
        for line in wrap(text, BODY, self.width()) {
            self.line(&line, BODY, 0.0, INK);
        }
        self.gap(0.5 * BODY);
    }

    /// A table: rows of cells, each column `widths[k]` mm wide, cells wrapped to their column.
    pub fn table(&mut self, header: &[&str], rows: &[Vec<String>], widths: &[f64]) {
        let header: Vec<String> = header.iter().map(|s| s.to_string()).collect();
        for (index, row) in std::iter::once(&header).chain(rows).enumerate() {
            let cells: Vec<Vec<String>> = row.iter().zip(widths).map(|(cell, &w)| wrap(cell, BODY, w - 1.5)).collect();
            let lines = cells.iter().map(Vec::len).max().unwrap_or(1).max(1);
            let area = self.reserve(lines as f64 * BODY * LEADING + 1.0);
            let mut x = area.x;
            for (cell, &w) in cells.iter().zip(widths) {
                for (k, text) in cell.iter().enumerate() {
                    let baseline = P2::new(x, area.y + area.h - (k as f64 + 1.0) * BODY * LEADING + 0.3 * BODY);
                    self.page().text(&baseline, BODY, text, Align::Left, INK);
                }
                x += w;
            }
            let rule_color = if index == 0 { "#000000" } else { "#bbbbbb" };
            let rule = [P2::new(area.x, area.y), P2::new(area.x + widths.iter().sum::<f64>(), area.y)];
            self.page().stroke(&rule, false, rule_color, if index == 0 { 0.3 } else { 0.1 });
        }
        self.gap(BODY);
    }

    /// Draws into a reserved area of `height` mm with `draw`.
    pub fn drawing(&mut self, height: f64, draw: impl FnOnce(&mut Canvas, Area)) {
        let area = self.reserve(height);
        draw(self.page(), area);
        self.gap(BODY);
    }

    /// Numbers the pages in their footers and returns them.
    pub fn finish(self, footer: &str) -> Vec<Canvas> {
        let count = self.pages.len();
        let mut pages = self.pages;
        for (index, page) in pages.iter_mut().enumerate() {
            let text = format!("{footer} - page {} of {count}", index + 1);
            let at = P2::new(0.5 * page.width(), 0.5 * MARGIN);
            page.text(&at, 0.8 * BODY, &text, Align::Center, "#555555");
        }
        pages
    }
}
