//! The nets of a sheet: its panels unfolded flat into base pieces, each a tree of panels joined
//! at engraved hinges, every other crease a numbered seam with a glue tab on one side.
//!
//! ## Purpose and design
//!
//! No vertex of a Morph sheet is developable (the angles around it sum to 2α + 2β or
//! 4π − 2α − 2β), so the sheet cannot be cut as one piece: as Pepakura and Blender's paper-model
//! export do, it is unfolded along a spanning forest of its panels and every other crease is cut.
//! The forest is grown greedily, a piece at a time: a piece starts from the first panel not yet
//! laid and takes, of the panels across a crease from it, the one first in the growth's order
//! (a row's strips first, a column's, the one with most neighbours already in the piece, or a
//! random order of the creases from a fixed seed), provided that, laid flat across that
//! crease, it overlaps no panel of the piece, touches the piece only where its own vertices are
//! (two parts meeting at a point or along a stretch would be cut apart by the laser), keeps
//! `spacing` from the rest, and leaves the piece, with room for its tabs, on the laser sheet. A
//! piece closes when no panel passes. Fewer pieces means fewer seams too: a forest of P pieces on
//! N panels keeps N − P creases. The nets of the three ordered growths and of random ones are
//! ranked by fewest pieces, then fewest seams: on small sheets a random order often finds a piece
//! fewer (2 instead of 3 on the 4 × 3 templates), on large ones the ordered growths win, so the
//! random orders are many where panels are few ([`SHUFFLED_PANEL_BUDGET`]). [`NetBounds`] says how
//! far from the best that can land. The net cut is the one that costs least in laser sheets and
//! seams, the first of those in this ranking ([`super::sheet_base()`]): a strip that winds
//! across a whole sheet leaves it mostly empty, and a piece more can save many sheets.
//!
//! A crease whose two sides land on the same segment (where the curvatures of the vertices a loop
//! of hinges encloses cancel) is engraved as a hinge as well. Each seam's tab goes on the side
//! where it overlaps no panel or tab of its piece, shallower where neither side has room, and
//! none at all (a strip glued across instead) where even a half-depth tab finds no room.

use super::polygon::{P2, bounds, convex_distance, convex_overlap, signed_area};
use super::{FabricationError, FlatPanel};
use crate::design::FabricationSpec;
use crate::pattern::{Crease, CreaseEdge, CreasePlace, MorphCell, Panel, Tessellation};
use nalgebra::{Rotation2, Vector2};
use rayon::prelude::*;
use std::collections::HashSet;

/// Overlap below this is touching, not overlap (mm).
const OVERLAP_TOL: f64 = 1e-6;
/// Two laid corners closer than this are one point of the piece (mm).
const SAME_POINT: f64 = 1e-6;
/// Slope of a glue tab's sides (60°, as paper-model tools use), as the cotangent.
const TAB_SIDE_COT: f64 = 0.577_350_269_189_625_8; // 1 / tan 60°
/// Shortest top edge a tab keeps (mm); deeper tabs on short seams are made shallower.
const TAB_MIN_TOP: f64 = 1.0;
/// The depths a tab is tried at, as fractions of `tab_depth`, before the seam is refused.
const TAB_DEPTH_STEPS: [f64; 3] = [1.0, 0.75, 0.5];
/// Orientations a growing piece is measured in against the laser sheet (every 15°).
const FIT_ORIENTATIONS: usize = 12;

/// One panel laid flat in its piece.
#[derive(Debug, Clone, PartialEq)]
pub struct NetPanel {
    /// Its index among the sheet's panels ([`Tessellation::panels`]).
    pub face: usize,
    /// Its corners as laid, in the face's vertex order (counter-clockwise seen from the inner face).
    pub corners: [P2; 4],
}

/// One base piece: panels laid flat and the creases engraved inside it.
#[derive(Debug, Clone, PartialEq)]
pub struct NetPiece {
    /// Its panels, in the order they were laid.
    pub panels: Vec<NetPanel>,
    /// The creases engraved as hinges inside it (indices into [`Tessellation::creases`]).
    pub hinges: Vec<usize>,
    /// Its outline without tabs, counter-clockwise.
    pub outline: Vec<P2>,
}

/// One side of a seam: a panel's edge as laid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeamSide {
    /// The piece.
    pub piece: usize,
    /// The panel (index into [`Tessellation::panels`]).
    pub face: usize,
    /// The edge's ends as laid, in the panel's counter-clockwise order.
    pub edge: [P2; 2],
}

/// A cut crease: glued back with a tab on one side.
#[derive(Debug, Clone, PartialEq)]
pub struct Seam {
    /// Its 1-based number, the label on both sides.
    pub number: usize,
    /// The crease (index into [`Tessellation::creases`]).
    pub crease: usize,
    /// The side carrying the tab (the first side, where there is no tab).
    pub tab: SeamSide,
    /// The other side.
    pub partner: SeamSide,
    /// The tab, counter-clockwise, its root on the tab side's edge; `None` where neither side
    /// has room for a tab of half the depth, and a strip glued across joins the seam.
    pub tab_shape: Option<Vec<P2>>,
}

/// The sheet unfolded.
#[derive(Debug, Clone, PartialEq)]
pub struct Net {
    /// The base pieces.
    pub pieces: Vec<NetPiece>,
    /// The seams, by number.
    pub seams: Vec<Seam>,
}

/// What no net can beat: the sheet's panel area over the laser sheet's usable area. (The
/// vertices' demand for cuts, one at each vertex and two where the angles exceed 2π, bounds
/// nothing here: a crease serves two vertices, and the forest keeps far more creases than that.)
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NetBounds {
    /// The fewest pieces any net can have.
    pub pieces: usize,
}

/// The usable part of a laser sheet (mm), as [`fn@super::layout`] leaves it.
pub fn usable_area(fab: &FabricationSpec) -> [f64; 2] {
    super::layout::usable(fab)
}

/// A panel's corners in its own frame: its corner at its creases' meeting point at the origin,
/// its first crease along x.
fn local_corners(cell: &MorphCell, panel: Panel) -> [P2; 4] {
    let flat = FlatPanel::laid(cell, panel, P2::origin(), 0.0);
    let [l0, l1] = flat.lengths;
    [flat.point(0.0, 0.0), flat.point(l0, 0.0), flat.point(l0, l1), flat.point(0.0, l1)]
}

/// A piece's extent along each measuring direction: (min, max) along it and across it.
type Extents = Vec<[(f64, f64); 2]>;

/// `extents` grown to take in `corners`.
fn extended(extents: &[[(f64, f64); 2]], corners: &[P2]) -> Extents {
    extents
        .iter()
        .enumerate()
        .map(|(k, [along, across])| {
            let angle = std::f64::consts::PI * k as f64 / FIT_ORIENTATIONS as f64;
            let (u, v) = (Vector2::new(angle.cos(), angle.sin()), Vector2::new(-angle.sin(), angle.cos()));
            let mut range = [*along, *across];
            for c in corners {
                for (r, axis) in range.iter_mut().zip([u, v]) {
                    let x = c.coords.dot(&axis);
                    *r = (r.0.min(x), r.1.max(x));
                }
            }
            range
        })
        .collect()
}

/// Whether a piece of these extents, with `margin` all round, fits `usable` in one of the
/// measuring directions or a quarter turn from it.
fn fits(extents: &[[(f64, f64); 2]], usable: [f64; 2], margin: f64) -> bool {
    extents.iter().any(|[(u0, u1), (v0, v1)]| {
        let (w, h) = (u1 - u0 + 2.0 * margin, v1 - v0 + 2.0 * margin);
        (w <= usable[0] && h <= usable[1]) || (h <= usable[0] && w <= usable[1])
    })
}

/// The piece being grown: its panels, and its boundary as directed edges between points.
#[derive(Clone)]
struct Growing<'a> {
    pattern: &'a Tessellation,
    panels: Vec<NetPanel>,
    /// The distinct points of the piece.
    points: Vec<P2>,
    /// Directed boundary edges (interior on the left), by point.
    boundary: HashSet<(usize, usize)>,
    /// How many boundary edges leave each point.
    out_degree: Vec<usize>,
    /// Extent of the corners along each measuring direction.
    extents: Extents,
    /// Where each face sits in `panels`.
    slot: Vec<Option<usize>>,
}

impl<'a> Growing<'a> {
    fn new(pattern: &'a Tessellation) -> Growing<'a> {
        Growing {
            pattern,
            panels: Vec::new(),
            points: Vec::new(),
            boundary: Default::default(),
            out_degree: Vec::new(),
            extents: vec![[(f64::INFINITY, f64::NEG_INFINITY); 2]; FIT_ORIENTATIONS],
            slot: vec![None; pattern.panels.len()],
        }
    }

    fn point_of(&self, p: &P2) -> Option<usize> {
        self.points.iter().position(|q| (q - p).norm() < SAME_POINT)
    }

    /// Whether `candidate` may join: no overlap, contact only at shared points, clear of the
    /// rest by `spacing`, no pinch, and the piece still fits `usable` with `margin` around it.
    fn admits(&self, candidate: &NetPanel, spacing: f64, usable: [f64; 2], margin: f64) -> bool {
        let corners = &candidate.corners;
        if !fits(&extended(&self.extents, corners), usable, margin) {
            return false;
        }
        let shared: Vec<Option<usize>> = corners.iter().map(|c| self.point_of(c)).collect();
        // The boundary after adding: each point left by at most one boundary edge.
        let ids: Vec<usize> = shared.iter().enumerate().map(|(k, id)| id.unwrap_or(self.points.len() + k)).collect();
        let mut degree_change: std::collections::HashMap<usize, isize> = Default::default();
        for k in 0..4 {
            let (a, b) = (ids[k], ids[(k + 1) % 4]);
            if self.boundary.contains(&(b, a)) {
                *degree_change.entry(b).or_default() -= 1;
            } else {
                *degree_change.entry(a).or_default() += 1;
            }
        }
        let pinched = degree_change.iter().any(|(&point, &change)| {
            let before = self.out_degree.get(point).copied().unwrap_or(0) as isize;
            before + change > 1
        });
        if pinched {
            return false;
        }
        // A panel joined on two or more creases may close a ring around a hole: the boundary
        // must stay one loop.
        let joined = (0..4).filter(|&k| self.boundary.contains(&(ids[(k + 1) % 4], ids[k]))).count();
        if joined >= 2 && !self.one_loop_with(&ids) {
            return false;
        }
        let (lo, hi) = bounds(corners.iter().copied());
        for placed in &self.panels {
            let (placed_lo, placed_hi) = bounds(placed.corners.iter().copied());
            let apart = placed_lo.x > hi.x + spacing
                || placed_lo.y > hi.y + spacing
                || lo.x > placed_hi.x + spacing
                || lo.y > placed_hi.y + spacing;
            if apart {
                continue;
            }
            if convex_overlap(corners, &placed.corners, OVERLAP_TOL) {
                return false;
            }
            let touches = placed
                .corners
                .iter()
                .any(|c| shared.iter().flatten().any(|&k| (self.points[k] - c).norm() < SAME_POINT));
            if !touches && convex_distance(corners, &placed.corners) < spacing {
                return false;
            }
        }
        true
    }

    fn add(&mut self, panel: NetPanel) {
        self.extents = extended(&self.extents, &panel.corners);
        let ids: Vec<usize> = panel
            .corners
            .iter()
            .map(|c| {
                self.point_of(c).unwrap_or_else(|| {
                    self.points.push(*c);
                    self.out_degree.push(0);
                    self.points.len() - 1
                })
            })
            .collect();
        for k in 0..4 {
            let (a, b) = (ids[k], ids[(k + 1) % 4]);
            if self.boundary.remove(&(b, a)) {
                self.out_degree[b] -= 1;
            } else {
                self.boundary.insert((a, b));
                self.out_degree[a] += 1;
            }
        }
        self.slot[panel.face] = Some(self.panels.len());
        self.panels.push(panel);
    }

    /// `face` laid across `crease` from its laid neighbour `parent`.
    fn lay_across(&self, cell: &MorphCell, face: usize, crease: usize, parent: usize) -> NetPanel {
        let parent_panel = &self.panels[self.slot[parent].expect("parent laid")];
        let ends = self.pattern.creases[crease].vertices;
        laid_across(cell, self.pattern, face, ends, edge_of(self.pattern, parent_panel, ends))
    }

    /// This piece with all of `other` moved so that its panel `anchor` lands on `laid`, if each
    /// of its panels, taken in order of distance from `anchor`, is admitted.
    fn joined_with(
        &self,
        other: &Growing<'a>,
        anchor: &NetPanel,
        laid: &NetPanel,
        neighbours: &[Vec<(usize, usize)>],
        (spacing, usable, margin): (f64, [f64; 2], f64),
    ) -> Option<Growing<'a>> {
        let (from, to) = (anchor.corners[1] - anchor.corners[0], laid.corners[1] - laid.corners[0]);
        let rotation = Rotation2::new(to.y.atan2(to.x) - from.y.atan2(from.x));
        let shift = laid.corners[0] - rotation * anchor.corners[0];
        // The joined piece must fit the sheet before any panel is tried.
        let moved: Vec<P2> = other.panels.iter().flat_map(|p| p.corners.map(|c| rotation * c + shift)).collect();
        if !fits(&extended(&self.extents, &moved), usable, margin) {
            return None;
        }
        let mut joined = self.clone();
        let mut queue = std::collections::VecDeque::from([anchor.face]);
        let mut taken: HashSet<usize> = HashSet::from([anchor.face]);
        while let Some(face) = queue.pop_front() {
            let panel = &other.panels[other.slot[face].expect("in the other piece")];
            let moved = NetPanel { face, corners: panel.corners.map(|c| rotation * c + shift) };
            if !joined.admits(&moved, spacing, usable, margin) {
                return None;
            }
            joined.add(moved);
            for &(_, next) in &neighbours[face] {
                if other.slot[next].is_some() && taken.insert(next) {
                    queue.push_back(next);
                }
            }
        }
        Some(joined)
    }

    /// Whether the boundary is still one loop once a panel with corner points `ids` (new points
    /// numbered past the existing ones) is added.
    fn one_loop_with(&self, ids: &[usize]) -> bool {
        let mut edges = self.boundary.clone();
        for k in 0..4 {
            let (a, b) = (ids[k], ids[(k + 1) % 4]);
            if !edges.remove(&(b, a)) {
                edges.insert((a, b));
            }
        }
        let next: std::collections::HashMap<usize, usize> = edges.iter().copied().collect();
        let Some(&(start, _)) = edges.iter().next() else { return false };
        let mut at = start;
        for step in 1..=edges.len() {
            match next.get(&at) {
                Some(&following) => at = following,
                None => return false,
            }
            if at == start {
                return step == edges.len();
            }
        }
        false
    }

    /// The boundary as one counter-clockwise loop of points.
    fn outline(&self) -> Option<Vec<P2>> {
        let next: std::collections::HashMap<usize, usize> = self.boundary.iter().copied().collect();
        let &(start, _) = self.boundary.iter().min()?;
        let mut loop_points = vec![start];
        let mut at = next[&start];
        while at != start {
            loop_points.push(at);
            at = *next.get(&at)?;
            if loop_points.len() > self.boundary.len() {
                return None;
            }
        }
        (loop_points.len() == self.boundary.len()).then(|| loop_points.iter().map(|&k| self.points[k]).collect())
    }

    /// Whether crease `crease`'s two sides lie on one segment of this piece.
    fn joined_flat(&self, crease: usize) -> bool {
        let edge = &self.pattern.creases[crease];
        let sides: Vec<[P2; 2]> = edge
            .panels
            .iter()
            .filter_map(|&face| self.slot[face].map(|k| edge_of(self.pattern, &self.panels[k], edge.vertices)))
            .collect();
        sides.len() == 2
            && (sides[0][0] - sides[1][1]).norm() < SAME_POINT
            && (sides[0][1] - sides[1][0]).norm() < SAME_POINT
    }
}

/// The laid ends of the edge of `panel` between tessellation vertices `ends`, in the panel's
/// counter-clockwise order.
fn edge_of(pattern: &Tessellation, panel: &NetPanel, ends: [usize; 2]) -> [P2; 2] {
    let vertices = pattern.panels[panel.face].vertices;
    let at = |v: usize| vertices.iter().position(|&w| w == v).expect("the crease borders the panel");
    let (i, j) = (at(ends[0]), at(ends[1]));
    if (i + 1) % 4 == j { [panel.corners[i], panel.corners[j]] } else { [panel.corners[j], panel.corners[i]] }
}

/// Lays `face` across the edge `[from, to]` of a laid neighbour, where it runs `to` → `from`.
fn laid_across(
    cell: &MorphCell,
    pattern: &Tessellation,
    face: usize,
    ends: [usize; 2],
    [from, to]: [P2; 2],
) -> NetPanel {
    let local = local_corners(cell, pattern.panels[face].panel);
    let vertices = pattern.panels[face].vertices;
    let at = |v: usize| vertices.iter().position(|&w| w == v).expect("the crease borders the panel");
    // In the neighbour the edge runs from → to; in this panel it runs to → from.
    let (i_from, i_to) =
        if (at(ends[0]) + 1) % 4 == at(ends[1]) { (at(ends[1]), at(ends[0])) } else { (at(ends[0]), at(ends[1])) };
    let (local_from, local_to) = (local[i_from], local[i_to]);
    let laid_edge = from - to;
    let local_edge = local_from - local_to;
    let angle = laid_edge.y.atan2(laid_edge.x) - local_edge.y.atan2(local_edge.x);
    let rotation = Rotation2::new(angle);
    let shift = to - rotation * local_to;
    NetPanel { face, corners: local.map(|p| rotation * p + shift) }
}

/// The order in which a growing piece takes the creases across from it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Growth {
    /// A row's strips first: the cells' X and Y creases and those between columns (each row's α
    /// panels and its β panels form straight strips), then c1 and c2 (joining a row's two strips
    /// at its ends), then the creases between rows.
    RowStrips,
    /// The same across: c1, c2 and the creases between rows first.
    ColumnStrips,
    /// The panel with most neighbours in the piece first, whatever its crease: cells as fans.
    Compact,
    /// Each crease at a rank drawn from the seed: a random order, the same for the same seed.
    Shuffled(u64),
}

/// Random growths tried on a sheet: this many panels' worth over its panel count, within
/// [`SHUFFLED_GROWTHS`]. Each growth costs about the same per panel, so the search costs about the
/// same on any sheet: 128 orders on the 4 × 3 templates, 16 on a 10 × 10 sheet.
const SHUFFLED_PANEL_BUDGET: usize = 6400;
/// The fewest and the most random growths on any sheet.
const SHUFFLED_GROWTHS: [usize; 2] = [8, 128];

impl Growth {
    const ORDERED: [Growth; 3] = [Growth::RowStrips, Growth::ColumnStrips, Growth::Compact];

    /// The growths to try on `pattern`: the ordered ones, then the random ones.
    fn for_sheet(pattern: &Tessellation) -> Vec<Growth> {
        let [fewest, most] = SHUFFLED_GROWTHS;
        let shuffled = (SHUFFLED_PANEL_BUDGET / pattern.panels.len().max(1)).clamp(fewest, most) as u64;
        Growth::ORDERED.into_iter().chain((0..shuffled).map(Growth::Shuffled)).collect()
    }

    /// The candidate's rank: lower is taken first.
    fn rank(self, crease: &CreaseEdge, in_piece: usize) -> usize {
        let along_rows = match crease.place {
            CreasePlace::BetweenColumns => 0,
            CreasePlace::Within if matches!(crease.crease, Crease::X | Crease::Y) => 0,
            CreasePlace::Within => 1,
            CreasePlace::BetweenRows => 2,
        };
        match self {
            Growth::RowStrips => along_rows,
            Growth::ColumnStrips => 2 - along_rows,
            Growth::Compact => 4 - in_piece,
            Growth::Shuffled(seed) => {
                // SplitMix64 of the seed and the crease's first vertex pair: a fixed random rank.
                let mut z = seed ^ ((crease.vertices[0] as u64) << 32 | crease.vertices[1] as u64);
                z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
                z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
                z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
                ((z ^ (z >> 31)) >> 40) as usize
            }
        }
    }
}

/// Unfolds `pattern` (panels shaped as `cell`'s) into pieces that fit `fab`'s laser sheet, and
/// gives every cut crease a tab: one net per growth, fewest pieces then fewest seams first, for
/// [`super::sheet_base()`] to choose from.
pub fn unfoldings(
    cell: &MorphCell,
    pattern: &Tessellation,
    fab: &FabricationSpec,
) -> Result<Vec<Net>, FabricationError> {
    // The growths are independent: spread over the cores, collected in order.
    let grown: Vec<Result<Net, FabricationError>> =
        Growth::for_sheet(pattern).par_iter().map(|&growth| unfold_by(cell, pattern, fab, growth)).collect();
    let mut nets = Vec::new();
    let mut failure = None;
    for result in grown {
        match result {
            Ok(net) => nets.push(net),
            Err(error) => failure = Some(error),
        }
    }
    // Stable: among equals the ordered growths come first, then the seeds in turn.
    nets.sort_by_key(|net| (net.pieces.len(), net.seams.len()));
    match failure {
        Some(error) if nets.is_empty() => Err(error),
        _ => Ok(nets),
    }
}

fn unfold_by(
    cell: &MorphCell,
    pattern: &Tessellation,
    fab: &FabricationSpec,
    growth: Growth,
) -> Result<Net, FabricationError> {
    let usable = usable_area(fab);
    let margin = fab.tab_depth;
    let neighbours: Vec<Vec<(usize, usize)>> = (0..pattern.panels.len())
        .map(|face| {
            pattern
                .creases
                .iter()
                .enumerate()
                .filter(|(_, c)| c.panels.contains(&face))
                .map(|(k, c)| (k, if c.panels[0] == face { c.panels[1] } else { c.panels[0] }))
                .collect()
        })
        .collect();
    let mut piece_of: Vec<Option<usize>> = vec![None; pattern.panels.len()];
    let mut growing_pieces: Vec<Growing> = Vec::new();
    while let Some(seed) = piece_of.iter().position(Option::is_none) {
        let mut growing = Growing::new(pattern);
        let seed_panel = NetPanel { face: seed, corners: local_corners(cell, pattern.panels[seed].panel) };
        if !growing.admits(&seed_panel, fab.spacing, usable, margin) {
            return Err(FabricationError {
                field: "fabrication.sheet".into(),
                value: format!("[{}, {}] mm", fab.sheet[0], fab.sheet[1]),
                reason: "cannot hold one panel with room for its tabs; use a larger sheet".into(),
            });
        }
        growing.add(seed_panel);
        piece_of[seed] = Some(growing_pieces.len());
        let mut refused: HashSet<(usize, usize)> = Default::default();
        loop {
            // Candidates: (rank, face, crease, the laid panel across it).
            let mut candidates: Vec<(usize, usize, usize, usize)> = Vec::new();
            for placed in &growing.panels {
                for &(crease, face) in &neighbours[placed.face] {
                    if piece_of[face].is_none() && !refused.contains(&(crease, face)) {
                        let in_piece = neighbours[face].iter().filter(|(_, f)| growing.slot[*f].is_some()).count();
                        candidates.push((growth.rank(&pattern.creases[crease], in_piece), face, crease, placed.face));
                    }
                }
            }
            candidates.sort_unstable();
            let chosen = candidates.iter().find_map(|&(_, face, crease, parent)| {
                let laid = growing.lay_across(cell, face, crease, parent);
                if growing.admits(&laid, fab.spacing, usable, margin) {
                    Some(laid)
                } else {
                    refused.insert((crease, face));
                    None
                }
            });
            let Some(laid) = chosen else { break };
            piece_of[laid.face] = Some(growing_pieces.len());
            growing.add(laid);
        }
        growing_pieces.push(growing);
    }
    let growing_pieces = merge_pieces(cell, growing_pieces, &neighbours, (fab.spacing, usable, margin));
    let mut pieces = Vec::new();
    for growing in &growing_pieces {
        for panel in &growing.panels {
            piece_of[panel.face] = Some(pieces.len());
        }
        let outline = growing.outline().ok_or_else(|| FabricationError {
            field: "pattern".into(),
            value: format!("(base piece {})", pieces.len() + 1),
            reason: "unfolds to an outline that is not one loop; please report this design".into(),
        })?;
        let hinges = (0..pattern.creases.len()).filter(|&k| growing.joined_flat(k)).collect();
        let turned = upright(growing, outline, usable, margin);
        pieces.push(NetPiece { hinges, ..turned });
    }
    let seams = seams(pattern, &pieces, &piece_of, fab)?;
    Ok(Net { pieces, seams })
}

/// Joins whole pieces across the seams between them wherever the joined piece still passes
/// every test a panel must pass to join one: the greedy growth closes a piece when no single
/// panel fits, but a whole neighbouring piece, laid across another crease, often does.
fn merge_pieces<'a>(
    cell: &MorphCell,
    mut pieces: Vec<Growing<'a>>,
    neighbours: &[Vec<(usize, usize)>],
    (spacing, usable, margin): (f64, [f64; 2], f64),
) -> Vec<Growing<'a>> {
    // Each pass merges at least one pair or ends, so there are fewer passes than pieces.
    for _ in 0..pieces.len() {
        let mut merged = None;
        'search: for i in 0..pieces.len() {
            for j in 0..pieces.len() {
                if i == j {
                    continue;
                }
                for panel in &pieces[i].panels {
                    for &(crease, face) in &neighbours[panel.face] {
                        let Some(k) = pieces[j].slot[face] else { continue };
                        let laid = pieces[i].lay_across(cell, face, crease, panel.face);
                        if let Some(joined) = pieces[i].joined_with(
                            &pieces[j],
                            &pieces[j].panels[k],
                            &laid,
                            neighbours,
                            (spacing, usable, margin),
                        ) {
                            merged = Some((i, j, joined));
                            break 'search;
                        }
                    }
                }
            }
        }
        let Some((i, j, joined)) = merged else { break };
        pieces[i] = joined;
        pieces.remove(j);
    }
    pieces
}

/// The piece turned so that it fits the usable area upright (its best-fitting measuring
/// direction along x), with its lower-left corner at the origin.
fn upright(growing: &Growing, outline: Vec<P2>, usable: [f64; 2], margin: f64) -> NetPiece {
    // Width and height with the margin, along measuring direction k, and a quarter turn on.
    let size = |k: usize, quarter: bool| {
        let [(u0, u1), (v0, v1)] = growing.extents[k];
        let (along, across) = (u1 - u0 + 2.0 * margin, v1 - v0 + 2.0 * margin);
        if quarter { [across, along] } else { [along, across] }
    };
    let best = (0..FIT_ORIENTATIONS)
        .flat_map(|k| [(k, false), (k, true)])
        .filter(|&(k, quarter)| {
            let [w, h] = size(k, quarter);
            w <= usable[0] && h <= usable[1]
        })
        .min_by(|a, b| {
            // The tightest box of the panels themselves.
            let area = |k: usize| {
                let [(u0, u1), (v0, v1)] = growing.extents[k];
                (u1 - u0) * (v1 - v0)
            };
            area(a.0).total_cmp(&area(b.0))
        })
        .map_or((0, 0.0), |(k, quarter)| (k, if quarter { std::f64::consts::FRAC_PI_2 } else { 0.0 }));
    let angle = -(std::f64::consts::PI * best.0 as f64 / FIT_ORIENTATIONS as f64) + best.1;
    let rotation = Rotation2::new(angle);
    let turned: Vec<P2> = outline.iter().map(|p| rotation * p).collect();
    let (lo, _) = bounds(turned.iter().copied());
    let shift = |p: &P2| rotation * p - lo.coords;
    NetPiece {
        panels: growing
            .panels
            .iter()
            .map(|panel| NetPanel { face: panel.face, corners: panel.corners.map(|c| shift(&c)) })
            .collect(),
        hinges: Vec::new(),
        outline: outline.iter().map(shift).collect(),
    }
}

/// A tab on the edge `[a, b]` (the panel on its left), `depth` deep, outside the panel.
fn tab_on(fab: &FabricationSpec, [a, b]: [P2; 2], depth: f64) -> Vec<P2> {
    let length = (b - a).norm();
    let dir = (b - a) / length;
    let outward = Vector2::new(dir.y, -dir.x);
    let margin = fab.hinge_end_clearance;
    let root = length - 2.0 * margin;
    let depth = depth.min(0.5 * (root - TAB_MIN_TOP) / TAB_SIDE_COT).max(0.0);
    let at = |along: f64, out: f64| a + dir * along + outward * out;
    // Counter-clockwise: out from the root's start, along the top, back to the root's end.
    vec![
        at(margin, 0.0),
        at(margin + depth * TAB_SIDE_COT, depth),
        at(length - margin - depth * TAB_SIDE_COT, depth),
        at(length - margin, 0.0),
    ]
}

/// Every crease that is no hinge, numbered, with its tab placed where it fits.
fn seams(
    pattern: &Tessellation,
    pieces: &[NetPiece],
    piece_of: &[Option<usize>],
    fab: &FabricationSpec,
) -> Result<Vec<Seam>, FabricationError> {
    let laid = |face: usize| -> (usize, &NetPanel) {
        let piece = piece_of[face].expect("every panel laid");
        (piece, pieces[piece].panels.iter().find(|p| p.face == face).expect("laid in its piece"))
    };
    let mut tabs_on: Vec<Vec<Vec<P2>>> = vec![Vec::new(); pieces.len()];
    let mut seams = Vec::new();
    for (crease, edge) in pattern.creases.iter().enumerate() {
        if pieces.iter().any(|piece| piece.hinges.contains(&crease)) {
            continue;
        }
        let sides = edge.panels.map(|face| {
            let (piece, panel) = laid(face);
            SeamSide { piece, face, edge: edge_of(pattern, panel, edge.vertices) }
        });
        let fits = |side: &SeamSide, shape: &[P2], tabs: &[Vec<P2>]| {
            let piece = &pieces[side.piece];
            let clear = |other: &[P2]| {
                !convex_overlap(shape, other, OVERLAP_TOL) && convex_distance(shape, other) >= fab.min_web
            };
            piece.panels.iter().filter(|p| p.face != side.face).all(|p| clear(&p.corners))
                && tabs.iter().all(|t| clear(t))
        };
        let placed = TAB_DEPTH_STEPS.iter().find_map(|&step| {
            [0, 1].into_iter().find_map(|k| {
                let side = sides[k];
                let shape = tab_on(fab, side.edge, step * fab.tab_depth);
                fits(&side, &shape, &tabs_on[side.piece]).then_some((k, shape))
            })
        });
        // Where neither side has room even for a half-depth tab, the seam is joined by a strip
        // glued across it.
        let (k, shape) = match placed {
            Some((k, shape)) => (k, Some(shape)),
            None => (0, None),
        };
        if let Some(shape) = &shape {
            tabs_on[sides[k].piece].push(shape.clone());
        }
        seams.push(Seam { number: seams.len() + 1, crease, tab: sides[k], partner: sides[1 - k], tab_shape: shape });
    }
    Ok(seams)
}

/// The fewest pieces any net of `pattern` can have on `fab`'s sheets: the panels' total area over
/// the usable area of one sheet, and at least one.
pub fn bounds_for(cell: &MorphCell, pattern: &Tessellation, fab: &FabricationSpec) -> NetBounds {
    let [w, h] = usable_area(fab);
    let area: f64 = pattern.panels.iter().map(|face| signed_area(&local_corners(cell, face.panel))).sum();
    NetBounds { pieces: ((area / (w * h)).ceil() as usize).max(1) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Design;

    fn template_sheet() -> (MorphCell, Tessellation, FabricationSpec) {
        let text =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/templates/sheets/uniform-4x3.toml")).unwrap();
        let design = Design::from_toml(&text, "uniform-4x3").unwrap();
        (MorphCell::of(design.pattern()), Tessellation::sheet(4, 3), design.fabrication().clone())
    }

    #[test]
    fn every_hinge_lies_on_one_segment_and_every_tab_clears_its_piece() {
        let (cell, pattern, fab) = template_sheet();
        for net in unfoldings(&cell, &pattern, &fab).unwrap() {
            for piece in &net.pieces {
                for &crease in &piece.hinges {
                    let edge = &pattern.creases[crease];
                    let sides: Vec<[P2; 2]> = piece
                        .panels
                        .iter()
                        .filter(|p| edge.panels.contains(&p.face))
                        .map(|p| edge_of(&pattern, p, edge.vertices))
                        .collect();
                    assert_eq!(sides.len(), 2, "a hinge's two panels are in its piece");
                    assert!((sides[0][0] - sides[1][1]).norm() < 1e-9 && (sides[0][1] - sides[1][0]).norm() < 1e-9);
                }
                for (i, a) in piece.panels.iter().enumerate() {
                    for b in &piece.panels[i + 1..] {
                        assert!(
                            !convex_overlap(&a.corners, &b.corners, 1e-9),
                            "panels {} and {} overlap",
                            a.face,
                            b.face
                        );
                    }
                }
            }
            for seam in &net.seams {
                let Some(tab) = &seam.tab_shape else { continue };
                let piece = &net.pieces[seam.tab.piece];
                for panel in piece.panels.iter().filter(|p| p.face != seam.tab.face) {
                    assert!(
                        convex_distance(tab, &panel.corners) >= fab.min_web - 1e-9,
                        "tab S{} clears panel {}",
                        seam.number,
                        panel.face
                    );
                }
                assert!(signed_area(tab) > 0.0, "tab S{} is counter-clockwise", seam.number);
            }
        }
    }

    #[test]
    fn a_panel_that_would_overlap_a_fan_around_a_crease_end_is_refused() {
        // Around the crease-end vertex between two cells of a row, three panels of the four
        // exceed 2π: A1, B1 of one cell and A2 of the next cannot all join there.
        let (cell, pattern, fab) = template_sheet();
        let usable = usable_area(&fab);
        let mut growing = Growing::new(&pattern);
        let face = |row: usize, column: usize, panel: Panel| {
            pattern.panels.iter().position(|f| f.cell == [row, column] && f.panel == panel).unwrap()
        };
        let crease = |a: usize, b: usize| {
            pattern.creases.iter().position(|c| c.panels.contains(&a) && c.panels.contains(&b)).unwrap()
        };
        let (a1, b1, a2_next) = (face(0, 0, Panel::A1), face(0, 0, Panel::B1), face(0, 1, Panel::A2));
        growing.add(NetPanel { face: a1, corners: local_corners(&cell, Panel::A1) });
        let b1_laid = growing.lay_across(&cell, b1, crease(a1, b1), a1);
        assert!(growing.admits(&b1_laid, fab.spacing, usable, fab.tab_depth));
        growing.add(b1_laid);
        let a2_laid = growing.lay_across(&cell, a2_next, crease(a1, a2_next), a1);
        assert!(!growing.admits(&a2_laid, fab.spacing, usable, fab.tab_depth));
    }
}
