//! The base layer: the panels laid flat around O, closed at a seam with a glue tab.

use super::band::{Band, fit_bands};
use super::polygon::{P2, convex_overlap};
use super::{AnchorPlan, FabricationError, Face, Hole, Label, Material, Piece};
use crate::design::{FabricationSpec, readable};
use crate::pattern::{CellPanel, Crease, MorphCell, Panel};
use nalgebra::Vector2;

/// Slope of a glue tab's sides (60°, as paper-model tools use), as the cotangent.
const TAB_SIDE_COT: f64 = 0.577_350_269_189_625_8; // 1 / tan 60°
/// Shortest top edge a tab keeps (mm); deeper tabs on short seams are made shallower.
const TAB_MIN_TOP: f64 = 1.0;
/// Where along its edge a seam's partner label sits, as a fraction of the edge from O.
const SEAM_LABEL_ALONG: f64 = 0.75;
/// Overlap below this is touching, not overlap (mm).
const OVERLAP_TOL: f64 = 1e-6;

/// One panel laid flat: `point(u, v) = origin + u·dirs[0] + v·dirs[1]` for `u ∈ [0, lengths[0]]`
/// along its first crease and `v ∈ [0, lengths[1]]` along its second.
#[derive(Debug, Clone, PartialEq)]
pub struct FlatPanel {
    /// Which panel.
    pub panel: Panel,
    /// Its corner at the central vertex O.
    pub origin: P2,
    /// Unit directions of its first and second crease.
    pub dirs: [Vector2<f64>; 2],
    /// Lengths of its first and second crease (mm).
    pub lengths: [f64; 2],
    /// Its corner angle (rad).
    pub sector: f64,
}

impl FlatPanel {
    /// `panel` of `cell` laid with its corner at its creases' meeting point on `origin` and its
    /// first crease at `angle` (rad) from x.
    pub fn laid(cell: &MorphCell, panel: Panel, origin: P2, angle: f64) -> FlatPanel {
        let [first, second] = panel.creases();
        let sector = cell.sector(panel);
        FlatPanel {
            panel,
            origin,
            dirs: [direction(angle), direction(angle + sector)],
            lengths: [cell.crease_length(first), cell.crease_length(second)],
            sector,
        }
    }

    /// The point with oblique coordinates `(u, v)`.
    pub fn point(&self, u: f64, v: f64) -> P2 {
        self.origin + self.dirs[0] * u + self.dirs[1] * v
    }

    /// The oblique coordinates `[u, v]` of `p`, the inverse of [`FlatPanel::point`].
    pub fn oblique(&self, p: &P2) -> [f64; 2] {
        let d = p - self.origin;
        let [e, f] = self.dirs;
        let det = e.x * f.y - e.y * f.x;
        [(d.x * f.y - d.y * f.x) / det, (e.x * d.y - e.y * d.x) / det]
    }

    /// The parallelogram `[u0, u1] × [v0, v1]`, counter-clockwise.
    pub fn quad(&self, [u0, u1]: [f64; 2], [v0, v1]: [f64; 2]) -> Vec<P2> {
        vec![self.point(u0, v0), self.point(u1, v0), self.point(u1, v1), self.point(u0, v1)]
    }

    /// The whole panel.
    pub fn outline(&self) -> Vec<P2> {
        self.quad([0.0, self.lengths[0]], [0.0, self.lengths[1]])
    }

    /// Its anchor hole, near the far corner.
    pub fn anchor(&self, anchors: &AnchorPlan) -> Hole {
        let delta = anchors.edge_inset_of(self.panel);
        Hole { center: self.point(self.lengths[0] - delta, self.lengths[1] - delta), radius: anchors.radius }
    }

    /// Label height that fits the panel (mm).
    pub fn label_height(&self) -> f64 {
        (0.12 * self.lengths[0].min(self.lengths[1]) * self.sector.sin()).clamp(super::MIN_LABEL_HEIGHT, 4.0)
    }
}

/// The base pieces and what the other layers need from them.
pub struct BaseLayout {
    /// The base pieces (one, or two when a single fan's tab would overlap it).
    pub pieces: Vec<Piece>,
    /// Every panel as laid flat, in [`Panel::ALL`] order.
    pub panels: Vec<FlatPanel>,
    /// The panels of each base piece, in fan order (the crease pattern).
    pub fans: Vec<Vec<FlatPanel>>,
    /// The glue tabs, for their adhesive.
    pub tabs: Vec<Piece>,
    /// Hinge bands shortened to keep `min_web`, for the maker to know.
    pub notes: Vec<String>,
}

fn direction(angle: f64) -> Vector2<f64> {
    Vector2::new(angle.cos(), angle.sin())
}

/// Lays the panels `order` out as a fan around the origin, starting along angle 0.
fn fan(cell: &MorphCell, order: &[Panel]) -> Vec<FlatPanel> {
    let mut angle = 0.0;
    order
        .iter()
        .map(|&panel| {
            let flat = FlatPanel::laid(cell, panel, P2::origin(), angle);
            angle += flat.sector;
            flat
        })
        .collect()
}

/// The hinge band on crease `crease`, of length `crease_length` along `dir` from the origin.
fn hinge_band(fab: &FabricationSpec, crease: Crease, dir: Vector2<f64>, crease_length: f64) -> Band {
    Band::hinge(fab, format!("crease {}", crease.name()), [P2::origin(), P2::origin() + dir * crease_length])
}

/// Refuses a hinge length, or an end clearance, that leaves no band on the shortest crease: a
/// sheet's creases are its cells', so this holds for both.
pub(super) fn check_hinge_lengths(cell: &MorphCell, fab: &FabricationSpec) -> Result<(), FabricationError> {
    let shortest = Crease::ALL.iter().map(|&c| cell.crease_length(c)).fold(f64::INFINITY, f64::min);
    let refusal = match fab.hinge_length {
        Some(length) if length > shortest => Some((
            "fabrication.hinge_length",
            length,
            format!("is longer than the shortest crease ({shortest:.2} mm); use at most that, or omit it"),
        )),
        None if 2.0 * fab.hinge_end_clearance >= shortest => Some((
            "fabrication.hinge_end_clearance",
            fab.hinge_end_clearance,
            format!(
                "at both ends leaves no hinge band on the shortest crease ({shortest:.2} mm); use less than {:.2} mm",
                0.5 * shortest
            ),
        )),
        _ => None,
    };
    match refusal {
        Some((field, value, reason)) => {
            Err(FabricationError { field: field.into(), value: format!("{} mm", readable(value)), reason })
        }
        None => Ok(()),
    }
}

/// The glue tab of seam `seam` on the edge from the origin along `dir` (length `length`), on its
/// counter-clockwise side, and its root's hinge band.
fn tab(fab: &FabricationSpec, seam: &str, dir: Vector2<f64>, length: f64) -> (Vec<P2>, Band) {
    let normal = Vector2::new(-dir.y, dir.x);
    let margin = fab.hinge_end_clearance;
    let root = length - 2.0 * margin;
    let depth = fab.tab_depth.min(0.5 * (root - TAB_MIN_TOP) / TAB_SIDE_COT).max(0.0);
    let at = |along: f64, out: f64| P2::origin() + dir * along + normal * out;
    let shape = vec![
        at(length - margin, 0.0),
        at(length - margin - depth * TAB_SIDE_COT, depth),
        at(margin + depth * TAB_SIDE_COT, depth),
        at(margin, 0.0),
    ];
    let band = Band::on_crease(
        format!("tab {seam}"),
        [at(0.0, 0.0), at(length, 0.0)],
        [margin, margin + root],
        fab.hinge_width,
    );
    (shape, band)
}

/// Builds the base: a single fan closed at c2 when its tab fits, else two fans closed at c1
/// and c2.
pub fn base_pieces(
    cell: &MorphCell,
    fab: &FabricationSpec,
    anchors: &AnchorPlan,
) -> Result<BaseLayout, FabricationError> {
    check_hinge_lengths(cell, fab)?;
    let single = [Panel::A2, Panel::A1, Panel::B1, Panel::B2];
    // One piece when its tab fits beside the fan (and its bands keep their webs), else two.
    if let Ok(layout) = build_fans(cell, fab, anchors, &[&single[..]])
        && !tab_overlaps(&layout)
    {
        return Ok(layout);
    }
    build_fans(cell, fab, anchors, &[&[Panel::A2, Panel::A1], &[Panel::B1, Panel::B2]])
}

fn tab_overlaps(layout: &BaseLayout) -> bool {
    layout.pieces.iter().zip(&layout.tabs).any(|(piece, tab)| {
        layout
            .panels
            .iter()
            .filter(|flat| piece.panels.contains(&CellPanel::of_cell(flat.panel)))
            .any(|flat| convex_overlap(&flat.outline(), &tab.outline, OVERLAP_TOL))
    })
}

fn build_fans(
    cell: &MorphCell,
    fab: &FabricationSpec,
    anchors: &AnchorPlan,
    fans: &[&[Panel]],
) -> Result<BaseLayout, FabricationError> {
    let mut notes = Vec::new();
    let mut panels: Vec<Option<FlatPanel>> = vec![None; 4];
    let mut fan_panels = Vec::new();
    let mut pieces = Vec::new();
    let mut tabs = Vec::new();
    let seam_count = fans.len();
    for (index, order) in fans.iter().enumerate() {
        let flats = fan(cell, order);
        let names: Vec<&str> = order.iter().map(|p| p.name()).collect();
        let name = format!("base {} inner", names.join("-"));
        let mut outline = vec![P2::origin()];
        let mut bands = Vec::new();
        let mut panel_labels = Vec::new();
        let mut holes = Vec::new();
        for (k, flat) in flats.iter().enumerate() {
            outline.push(flat.point(flat.lengths[0], 0.0));
            outline.push(flat.point(flat.lengths[0], flat.lengths[1]));
            if k > 0 {
                bands.push(hinge_band(fab, flat.panel.creases()[0], flat.dirs[0], flat.lengths[0]));
            }
            let centre = flat.point(0.45 * flat.lengths[0], 0.45 * flat.lengths[1]);
            panel_labels.push(Label {
                at: centre,
                height: flat.label_height(),
                text: format!("{} {}", flat.panel.name(), Face::Inner.name()),
                within: None,
            });
            holes.push(flat.anchor(anchors));
        }
        let last = flats.last().expect("a fan has panels");
        let seam_length = last.lengths[1];
        outline.push(last.point(0.0, seam_length));
        // The fan's closing seam carries the tab; its partner edge opens the next fan.
        let seam_label = format!("S{}", index + 1);
        let (tab_shape, tab_hinge) = tab(fab, &seam_label, last.dirs[1], seam_length);
        outline.extend(tab_shape.iter().copied());
        outline.dedup();
        bands.push(tab_hinge);
        notes.extend(fit_bands(&outline, &mut bands, fab.min_web)?.iter().map(ToString::to_string));
        let engraved = bands.iter().map(Band::polygon).collect();
        let tab_centre = super::piece::centroid(&tab_shape);
        // The seams' labels stay by their edges (the partner edge's is put first below); the
        // panels' give way to them.
        let mut labels = vec![Label {
            at: tab_centre,
            height: 0.3 * fab.tab_depth.clamp(3.0, 10.0),
            text: seam_label.clone(),
            within: None,
        }];
        labels.extend(panel_labels);
        tabs.push(Piece::labelled(
            &format!("tab {seam_label} inner"),
            Material::Base,
            (vec![CellPanel::of_cell(last.panel)], Face::Inner),
            tab_shape,
            2.0,
        ));
        fan_panels.push(flats.clone());
        for flat in flats {
            let slot = flat.panel.index();
            panels[slot] = Some(flat);
        }
        let panels = order.iter().map(|&panel| CellPanel::of_cell(panel)).collect();
        pieces.push(Piece {
            name,
            material: Material::Base,
            panels,
            face: Face::Inner,
            outline,
            holes,
            engraved,
            labels,
        });
    }
    // Seam labels on the partner edges: fan k opens with the partner of the seam closing fan k−1.
    for (index, order) in fans.iter().enumerate() {
        let opening = panels[order[0].index()].as_ref().expect("every panel placed");
        let seam_label = format!("S{}", (index + seam_count - 1) % seam_count + 1);
        let inward = Vector2::new(-opening.dirs[0].y, opening.dirs[0].x);
        // Towards the edge's far end, away from the panel's own label in the middle.
        let at = opening.point(SEAM_LABEL_ALONG * opening.lengths[0], 0.0) + inward * (0.5 * fab.hinge_width + 2.5);
        pieces[index].labels.insert(0, Label { at, height: 2.5, text: seam_label, within: None });
    }
    let panels = panels.into_iter().map(|p| p.expect("every panel placed")).collect();
    Ok(BaseLayout { pieces, panels, fans: fan_panels, tabs, notes })
}
