//! The plan of a sheet in its guide (step 2): the sheet at rest seen from above, each base piece
//! in its colour with its number in a disc, the seams in red with their numbers, the rows and
//! columns named.
//!
//! The plan is drawn at a scale at which no two piece numbers overlap. A sheet too long for one
//! drawing at that scale is drawn in parts, each a band of whole columns with its own caption;
//! a piece in two parts is numbered in both, a seam between them drawn in both.

use super::flow::{Area, BODY, INK};
use crate::export::pdf_canvas::{Align, Canvas, text_width};
use crate::layers::net::Net;
use crate::layers::polygon::{P2, bounds};
use crate::pattern::{MorphCell, PathPoint, Tessellation, sheet_positions};
use nalgebra::Vector2;
use std::collections::BTreeSet;
use std::ops::Range;

/// Fills of the pieces on the plan, in turn.
const PIECE_FILLS: [&str; 6] = ["#cfe2f3", "#fce5cd", "#d9ead3", "#ead1dc", "#fff2cc", "#d0e0e3"];
/// Seams on the plan.
const SEAM_INK: &str = "#cc0000";
/// Seam numbers on the plan (page mm): this fraction of the shortest seam, within these sizes;
/// a number longer than its seam, on another number or on a piece's disc is left to the pieces.
const SEAM_TEXT_FRACTION: f64 = 0.3;
const MIN_PLAN_TEXT: f64 = 1.4;
const MAX_PLAN_TEXT: f64 = 2.8;
/// Piece numbers on the plan (page mm), each in a white disc of [`DISC_RADIUS`].
const PIECE_TEXT: f64 = 4.0;
const DISC_RADIUS: f64 = 0.8 * PIECE_TEXT;
/// Least white between two discs (page mm).
const DISC_GAP: f64 = 0.5;
/// Row and column names on the plan (page mm).
const NAME_TEXT: f64 = 2.5;
/// The tallest drawing of a plan in one part (page mm); a taller one is drawn in parts.
const PLAN_HEIGHT: f64 = 150.0;
/// The tallest part of a plan in parts (page mm): with the heading and its paragraph, within a
/// page of A4 or Letter.
const PART_HEIGHT: f64 = 200.0;
/// Room on the plan's left and bottom for the column and row names (page mm).
const PLAN_ROOM: f64 = 6.0;
/// Scales tried for a plan whose discs touch, each this much larger than the last.
const SCALE_STEPS: usize = 12;
const SCALE_STEP: f64 = 1.15;
/// Room above a part for its caption (page mm).
const CAPTION_ROOM: f64 = 1.5 * BODY;

/// The sheet from above, ready to draw: every panel's corners, the scale, and the parts.
pub struct Plan {
    /// Every panel's corners at rest, seen from above (sheet mm).
    panels: Vec<[P2; 4]>,
    /// Every seam's ends (sheet mm), its number, and the panels either side.
    seams: Vec<([P2; 2], usize, [usize; 2])>,
    /// Page mm per sheet mm.
    scale: f64,
    /// The piece each panel is in.
    owner: Vec<usize>,
    /// The column of the cell each panel is in.
    column: Vec<usize>,
    /// Each cell's central vertex (sheet mm), cells row by row.
    origins: Vec<P2>,
    /// Rows and columns.
    shape: [usize; 2],
    /// The seam numbers' size (page mm).
    seam_text: f64,
    /// The drawings, in order of their columns.
    pub parts: Vec<PlanPart>,
}

/// One drawing of the plan: the cells of a band of whole columns.
pub struct PlanPart {
    /// Its columns (0-based).
    columns: Range<usize>,
    /// Its panels.
    panels: Vec<usize>,
    /// Its lower-left corner (sheet mm).
    lo: P2,
    /// The drawing's width and height, without the room for the names and a caption (page mm).
    drawn: P2,
    /// Whether it has a caption naming its columns.
    captioned: bool,
    /// The piece numbers: each disc's centre (page mm from the drawing's origin) and piece
    /// (0-based).
    discs: Vec<(P2, usize)>,
    /// The seams drawn (indices into the plan's), and the numbers placed: each text's baseline
    /// middle (page mm from the drawing's origin) and the seam's number.
    seams: Vec<usize>,
    seam_labels: Vec<(P2, usize)>,
}

impl PlanPart {
    /// Its height on the page, with the room for the names and a caption (page mm).
    pub fn height(&self) -> f64 {
        self.drawn.y + PLAN_ROOM + if self.captioned { CAPTION_ROOM } else { 0.0 }
    }
}

impl Plan {
    /// The plan of the sheet of `pattern` cut as `net`, `width` page mm wide at most.
    pub fn new(cell: &MorphCell, pattern: &Tessellation, net: &Net, width: f64) -> Plan {
        let [rows, columns] = pattern.shape;
        let rest: Vec<PathPoint> = vec![cell.at(cell.rest_s()); rows];
        let (x, _) = sheet_positions(cell, pattern, &rest, &vec![1.0; rows]);
        let points: Vec<P2> = x.iter().map(|p| P2::new(p.x, p.y)).collect();
        let panels: Vec<[P2; 4]> = pattern.panels.iter().map(|face| face.vertices.map(|v| points[v])).collect();
        let mut owner = vec![0; panels.len()];
        for (index, piece) in net.pieces.iter().enumerate() {
            for laid in &piece.panels {
                owner[laid.face] = index;
            }
        }
        // Panels are listed cell by cell, four to a cell, cells row by row.
        let column: Vec<usize> = (0..panels.len()).map(|panel| (panel / 4) % columns).collect();
        let seams = net
            .seams
            .iter()
            .map(|seam| {
                let crease = &pattern.creases[seam.crease];
                (crease.vertices.map(|v| points[v]), seam.number, crease.panels)
            })
            .collect();
        let origins = pattern.cell_vertices.iter().map(|vertices| points[vertices[0]]).collect();
        let mut plan = Plan {
            panels,
            seams,
            scale: 1.0,
            owner,
            column,
            origins,
            shape: pattern.shape,
            seam_text: MIN_PLAN_TEXT,
            parts: Vec::new(),
        };

        let all: Vec<usize> = (0..plan.panels.len()).collect();
        let (lo, hi) = plan.extent(&all);
        let width_scale = (width - PLAN_ROOM) / (hi.x - lo.x);
        let fit_scale = width_scale.min((PLAN_HEIGHT - PLAN_ROOM) / (hi.y - lo.y));
        // The discs of whole pieces fix the first scale tried; a part's discs (those of the part
        // of a piece in it, kept inside the drawing) may still touch, and a larger scale is tried.
        let anchors: Vec<P2> = plan.places(&all).into_iter().map(|(_, centres)| centres[0]).collect();
        let mut scale = fit_scale.max(legible_scale(&anchors).min(width_scale));
        // The seam numbers are placed once, at the scale taken.
        for _ in 0..SCALE_STEPS {
            plan.lay_out(scale, hi.y - lo.y);
            let clear = plan.parts.iter().all(|part| {
                let centres: Vec<P2> = part.discs.iter().map(|(at, _)| *at).collect();
                legible_scale(&centres) <= 1.0
            });
            if clear || scale >= width_scale {
                break;
            }
            scale = (scale * SCALE_STEP).min(width_scale);
        }
        let labels: Vec<Vec<(P2, usize)>> = plan.parts.iter().map(|part| plan.seam_labels(part)).collect();
        for (part, labels) in plan.parts.iter_mut().zip(labels) {
            part.seam_labels = labels;
        }
        plan
    }

    /// Lays the plan out at `scale` (page mm per sheet mm), the sheet `across` sheet mm across:
    /// the seam numbers' size and the parts with their discs.
    fn lay_out(&mut self, scale: f64, across: f64) {
        self.scale = scale;
        let shortest = self.seams.iter().map(|([a, b], ..)| (b - a).norm()).fold(f64::INFINITY, f64::min);
        self.seam_text = (SEAM_TEXT_FRACTION * shortest * scale).clamp(MIN_PLAN_TEXT, MAX_PLAN_TEXT);
        let columns = self.shape[1];
        let ranges: Vec<Range<usize>> = if across * scale + PLAN_ROOM <= PLAN_HEIGHT {
            std::iter::once(0..columns).collect()
        } else {
            // Bands of whole columns alike but for the last, as many as fit in a part.
            let height = |n: usize| {
                let (lo, hi) = self.extent(&self.band(&(0..n)));
                (hi.y - lo.y) * scale + PLAN_ROOM + CAPTION_ROOM
            };
            let most = (2..=columns).take_while(|&n| height(n) <= PART_HEIGHT).last().unwrap_or(1);
            let parts = columns.div_ceil(most);
            let each = columns.div_ceil(parts);
            (0..parts).map(|k| k * each..((k + 1) * each).min(columns)).collect()
        };
        let captioned = ranges.len() > 1;
        self.parts = ranges.into_iter().map(|range| self.part(range, captioned)).collect();
    }

    /// The panels of the cells in `columns`.
    fn band(&self, columns: &Range<usize>) -> Vec<usize> {
        (0..self.panels.len()).filter(|&panel| columns.contains(&self.column[panel])).collect()
    }

    /// The lower-left and upper-right corners of `panels` (sheet mm).
    fn extent(&self, panels: &[usize]) -> (P2, P2) {
        bounds(panels.iter().flat_map(|&panel| self.panels[panel]))
    }

    /// Every piece with a panel among `panels`, with the centres of its panels there (sheet
    /// mm), nearest their middle first: a piece's number goes on the first clear of the others,
    /// so an L-shaped piece keeps its number on itself.
    fn places(&self, panels: &[usize]) -> Vec<(usize, Vec<P2>)> {
        let centre = |panel: usize| P2::from(self.panels[panel].iter().map(|p| p.coords).sum::<Vector2<f64>>() / 4.0);
        let pieces: BTreeSet<usize> = panels.iter().map(|&panel| self.owner[panel]).collect();
        pieces
            .into_iter()
            .map(|piece| {
                let mut centres: Vec<P2> =
                    panels.iter().filter(|&&panel| self.owner[panel] == piece).map(|&panel| centre(panel)).collect();
                let mean = P2::from(centres.iter().map(|p| p.coords).sum::<Vector2<f64>>() / centres.len() as f64);
                centres.sort_by(|p, q| (*p - mean).norm().total_cmp(&(*q - mean).norm()));
                (piece, centres)
            })
            .collect()
    }

    /// A disc for every piece with a panel among `panels`, drawn at `scale` from `lo` in a
    /// drawing `drawn` wide and tall (page mm): greedily, piece by piece, on the first of its
    /// [`places`](Plan::places) clear of the discs placed, or on the first, and kept inside the
    /// drawing where there is room.
    fn discs(&self, panels: &[usize], lo: P2, drawn: P2, scale: f64) -> Vec<(P2, usize)> {
        let inside =
            |x: f64, room: f64| if room > 2.0 * DISC_RADIUS { x.clamp(DISC_RADIUS, room - DISC_RADIUS) } else { x };
        let mut discs: Vec<(P2, usize)> = Vec::new();
        for (piece, centres) in self.places(panels) {
            let candidates: Vec<P2> = centres
                .iter()
                .map(|centre| (centre - lo) * scale)
                .map(|at| P2::new(inside(at.x, drawn.x), inside(at.y, drawn.y)))
                .collect();
            let clear = |at: &&P2| discs.iter().all(|(other, _)| (*at - other).norm() >= 2.0 * DISC_RADIUS + DISC_GAP);
            let at = *candidates.iter().find(clear).unwrap_or(&candidates[0]);
            discs.push((at, piece));
        }
        discs
    }

    /// The part of the plan holding `columns`, with its discs and seams, its seam numbers not
    /// placed yet.
    fn part(&self, columns: Range<usize>, captioned: bool) -> PlanPart {
        let panels = self.band(&columns);
        let (lo, hi) = self.extent(&panels);
        let drawn = P2::from((hi - lo) * self.scale);
        let discs = self.discs(&panels, lo, drawn, self.scale);
        let seams: Vec<usize> = (0..self.seams.len())
            .filter(|&k| self.seams[k].2.iter().any(|&panel| columns.contains(&self.column[panel])))
            .collect();
        PlanPart { columns, panels, lo, drawn, captioned, discs, seams, seam_labels: Vec::new() }
    }

    /// The seam numbers of `part`, greedily in seam order: each beside its seam where it fits
    /// along the seam, inside the drawing (clear of the names and the caption), clear of every
    /// disc and of every number already placed.
    fn seam_labels(&self, part: &PlanPart) -> Vec<(P2, usize)> {
        let drawn = part.drawn;
        let mut taken: Vec<(P2, P2)> = part
            .discs
            .iter()
            .map(|(at, _)| (at - Vector2::repeat(DISC_RADIUS), at + Vector2::repeat(DISC_RADIUS)))
            .collect();
        let mut seam_labels = Vec::new();
        for &k in &part.seams {
            let ([a, b], number, _) = self.seams[k];
            let [a, b] = [a, b].map(|p| P2::from((p - part.lo) * self.scale));
            let size = self.seam_text;
            let width = text_width(&format!("S{number}"), size);
            if width >= (b - a).norm() {
                continue;
            }
            // Above a seam along the length, to the left of one across it, else on its other
            // side: the text's box moved off the line's middle until it clears the line.
            let along = (b - a).normalize() * if b.x < a.x { -1.0 } else { 1.0 };
            let normal = Vector2::new(-along.y, along.x);
            let clear_of_line = 0.5 * width * normal.x.abs() + 0.5 * size * normal.y.abs() + 0.2 * size;
            let half = Vector2::new(0.5 * width, 0.5 * size);
            let placed = [1.0, -1.0].into_iter().find_map(|side| {
                let centre = P2::from((a.coords + b.coords) * 0.5) + normal * (side * clear_of_line);
                let extent = (centre - half, centre + half);
                let clear = |(lo, hi): &(P2, P2)| {
                    extent.1.x < lo.x || hi.x < extent.0.x || extent.1.y < lo.y || hi.y < extent.0.y
                };
                let inside = extent.0.x >= 0.0 && extent.0.y >= 0.0 && extent.1.x <= drawn.x && extent.1.y <= drawn.y;
                (inside && taken.iter().all(clear)).then_some((centre, extent))
            });
            if let Some((centre, extent)) = placed {
                taken.push(extent);
                // Text is placed by its baseline's middle.
                seam_labels.push((P2::new(centre.x, centre.y - 0.35 * size), number));
            }
        }
        seam_labels
    }

    /// How many seams have their number on some part of the plan.
    pub fn labelled_seams(&self) -> usize {
        self.parts.iter().flat_map(|part| part.seam_labels.iter().map(|label| label.1)).collect::<BTreeSet<_>>().len()
    }

    /// Draws `part` into `area`.
    pub fn draw(&self, canvas: &mut Canvas, area: Area, part: &PlanPart) {
        let origin = Vector2::new(area.x + PLAN_ROOM, area.y + PLAN_ROOM);
        let map = |p: &P2| P2::from((p - part.lo) * self.scale + origin);
        for &panel in &part.panels {
            let corners = self.panels[panel].map(|p| map(&p));
            canvas.fill(&corners, PIECE_FILLS[self.owner[panel] % PIECE_FILLS.len()]);
            canvas.stroke(&corners, true, "#888888", 0.1);
        }
        for &k in &part.seams {
            let [a, b] = self.seams[k].0.map(|p| map(&p));
            canvas.stroke(&[a, b], false, SEAM_INK, 0.5);
        }
        for (at, number) in &part.seam_labels {
            canvas.text(&(at + origin), self.seam_text, &format!("S{number}"), Align::Center, SEAM_INK);
        }
        for (at, piece) in &part.discs {
            let at = at + origin;
            let disc: Vec<P2> = (0..24)
                .map(|k| {
                    let angle = std::f64::consts::TAU * k as f64 / 24.0;
                    at + Vector2::new(angle.cos(), angle.sin()) * DISC_RADIUS
                })
                .collect();
            canvas.fill(&disc, "#ffffff");
            canvas.stroke(&disc, true, INK, 0.2);
            let baseline = P2::new(at.x, at.y - 0.35 * PIECE_TEXT);
            canvas.text(&baseline, PIECE_TEXT, &(piece + 1).to_string(), Align::Center, INK);
        }
        // Row names along the length, column names across, at the cells' central vertices.
        let [rows, columns] = self.shape;
        for row in 0..rows {
            let o = map(&self.origins[row * columns + part.columns.start]);
            canvas.text(&P2::new(o.x, area.y + 1.0), NAME_TEXT, &format!("R{}", row + 1), Align::Center, INK);
        }
        for column in part.columns.clone() {
            let o = map(&self.origins[column]);
            let name = format!("C{}", column + 1);
            canvas.text(&P2::new(area.x + 2.5, o.y - 0.35 * NAME_TEXT), NAME_TEXT, &name, Align::Center, INK);
        }
        if part.captioned {
            let caption = format!("columns C{} to C{}", part.columns.start + 1, part.columns.end);
            canvas.text(&P2::new(area.x, area.y + area.h - BODY), BODY, &caption, Align::Left, INK);
        }
    }
}

/// The least scale (page mm per unit of `centres`) at which discs there keep [`DISC_GAP`]
/// between them.
fn legible_scale(centres: &[P2]) -> f64 {
    let mut scale: f64 = 0.0;
    for (k, a) in centres.iter().enumerate() {
        for b in &centres[k + 1..] {
            scale = scale.max((2.0 * DISC_RADIUS + DISC_GAP) / (b - a).norm());
        }
    }
    scale
}
