//! Where the strings are anchored: a hole near each panel's far corner, big enough for the
//! strands and far enough in that every layer keeps a web around it.

use super::FabricationError;
use crate::design::FabricationSpec;
use crate::pattern::{MorphCell, Panel, PathPoint};
use nalgebra::Point3;

/// Room left around the stacked strands in a hole (mm), to thread them without tearing.
pub const HOLE_CLEARANCE: f64 = 0.2;
/// Default hole diameters are rounded up to this step (mm), a size a maker can check.
const HOLE_STEP: f64 = 0.1;

/// The strands of one band making each of the two strings: A_s / 2 over one strand's section,
/// rounded, at least one.
pub fn strands_per_string(total_area: f64, band_section: [f64; 2]) -> usize {
    let strands = (0.5 * total_area / (band_section[0] * band_section[1])).round();
    // The design ranges bound this far below usize::MAX; the cast saturates regardless.
    (strands as usize).max(1)
}

/// The smallest hole that passes `strands` strands of `section` (width × thickness, mm) flat and
/// stacked, unsqueezed: the diagonal of their stacked section, plus [`HOLE_CLEARANCE`].
pub fn hole_for_strands(strands: usize, section: [f64; 2]) -> f64 {
    section[0].hypot(strands as f64 * section[1]) + HOLE_CLEARANCE
}

/// The anchor holes and what they do to the strings' span.
///
/// Each hole's centre is the same distance from both far edges of its panel (its inset). In a
/// panel with corner angle θ, that is `δ = inset / sin θ` back along each edge, so the front pair
/// (A1–A2) spans `2(c − δ_α)·sin(ψ/2)` and the rear pair (B1–B2) `2(c − δ_β)·sin(ψ/2)`: W scaled
/// by `κ = 1 − δ/c`, different for the two pairs.
///
/// The inset is `anchor_inset`, moved further in where a cover, its adhesive or the decorative
/// paper (which stop short of the panel's far edges) would keep less than `min_web` of material
/// between the hole and its edge.
#[derive(Debug, Clone, PartialEq)]
pub struct AnchorPlan {
    /// Distance of a hole's centre from both far edges, for the α panels and the β panels (mm).
    pub insets: [f64; 2],
    /// Distance of a hole's centre from the far corner along each edge, for the α panels and
    /// the β panels (mm).
    pub edge_inset: [f64; 2],
    /// Anchor span over W for the front (α) and rear (β) string.
    pub span_factors: [f64; 2],
    /// Hole radius (mm).
    pub radius: f64,
    /// Holes moved in from `anchor_inset`, or sized from the strands, for the maker to know.
    pub notes: Vec<String>,
}

impl AnchorPlan {
    /// The plan for `cell` with `strands` strands per string, refused when the hole cannot pass
    /// them or would not fit inside its panel.
    pub fn new(cell: &MorphCell, fab: &FabricationSpec, strands: usize) -> Result<AnchorPlan, FabricationError> {
        let needed = hole_for_strands(strands, fab.band_section);
        let [width, thickness] = fab.band_section;
        let diameter = match fab.anchor_hole {
            Some(hole) if hole < needed => {
                return Err(FabricationError {
                    field: "fabrication.anchor_hole".into(),
                    value: format!("{hole} mm"),
                    reason: format!(
                        "cannot pass its {} of {width} x {thickness} mm: stacked, they need a hole of {needed:.2} mm ({HOLE_CLEARANCE} mm of it to thread them); leave the key out to size the hole from the strands",
                        super::strands(strands)
                    ),
                });
            }
            Some(hole) => hole,
            None => (needed / HOLE_STEP).ceil() * HOLE_STEP,
        };
        let radius = 0.5 * diameter;
        let mut notes = Vec::new();
        if fab.anchor_hole.is_none() {
            notes.push(format!(
                "anchor holes are {diameter:.1} mm across, sized for {} of {width} x {thickness} mm per string",
                super::strands(strands)
            ));
        }
        // The far edges of the cover (cover_scale about the panel centre) and of the decorative
        // paper (decor_margin) stop short of the panel's; each layer keeps min_web around the hole.
        let margin = |lengths: [f64; 2], sector: f64| {
            let cover = 0.5 * (1.0 - fab.cover_scale) * lengths[0].max(lengths[1]) * sector.sin();
            radius + fab.min_web + cover.max(fab.decor_margin)
        };
        let kinds = [
            ([cell.a(), cell.c()], cell.alpha(), "alpha panels A1, A2"),
            ([cell.b(), cell.c()], cell.beta(), "beta panels B1, B2"),
        ];
        let mut insets = [0.0; 2];
        let mut edge_inset = [0.0; 2];
        for (k, (lengths, sector, which)) in kinds.into_iter().enumerate() {
            let needed_inset = margin(lengths, sector);
            insets[k] = fab.anchor_inset.max(needed_inset);
            if insets[k] > fab.anchor_inset {
                notes.push(format!(
                    "the anchor holes of the {which} sit {:.2} mm from the far edges, not fabrication.anchor_inset = {} mm, so that min_web = {} mm of every layer remains between them and those edges",
                    insets[k], fab.anchor_inset, fab.min_web
                ));
            }
            edge_inset[k] = insets[k] / sector.sin();
        }
        let shortest = cell.a().min(cell.b()).min(cell.c());
        let deepest = if edge_inset[0] >= edge_inset[1] { 0 } else { 1 };
        if edge_inset[deepest] >= 0.5 * shortest {
            // Where the webs set the hole's place, a smaller anchor_inset changes nothing.
            let remedy = if insets[deepest] > fab.anchor_inset {
                "a smaller hole, fewer strands, a smaller fabrication.min_web or decor_margin, or covers nearer their panels' size (cover_scale)"
            } else {
                "a smaller inset, a smaller hole or fewer strands"
            };
            return Err(FabricationError {
                field: "fabrication.anchor_inset".into(),
                value: format!("{} mm", fab.anchor_inset),
                reason: format!(
                    "puts the anchor holes ({diameter:.2} mm across) {:.2} mm back along the panel edges, past the middle of the shortest edge, {:.2} mm along its {shortest:.2} mm; use {remedy}",
                    edge_inset[deepest],
                    0.5 * shortest
                ),
            });
        }
        let span_factors = edge_inset.map(|delta| 1.0 - delta / cell.c());
        Ok(AnchorPlan { insets, edge_inset, span_factors, radius, notes })
    }

    /// How far back along each edge from the far corner the hole of `panel` sits (mm).
    pub fn edge_inset_of(&self, panel: Panel) -> f64 {
        self.edge_inset[if matches!(panel, Panel::A1 | Panel::A2) { 0 } else { 1 }]
    }

    /// The hole of `panel` in 3D, with the cell in the state `point` (mm).
    pub fn position(&self, cell: &MorphCell, point: &PathPoint, panel: Panel) -> Point3<f64> {
        let [first, second] = panel.creases();
        let delta = self.edge_inset_of(panel);
        Point3::from(
            point.creases[first.index()] * (cell.crease_length(first) - delta)
                + point.creases[second.index()] * (cell.crease_length(second) - delta),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_strands_need_more_than_the_old_hole() {
        // Three 2 x 0.3 mm strands stacked are 2 x 0.9 mm: 2.19 mm across, 2.39 with room.
        let needed = hole_for_strands(strands_per_string(3.6, [2.0, 0.3]), [2.0, 0.3]);
        assert!((needed - (4.81f64.sqrt() + 0.2)).abs() < 1e-12);
        assert!(needed > 1.2);
        assert_eq!(strands_per_string(3.0, [2.0, 0.3]), 3, "1.5 mm^2 per string of 0.6 mm^2 strands, rounded");
    }

    /// A hole set back past the middle of the shortest edge is refused, saying where the middle
    /// is: it once printed the edge's length where the middle's distance was meant.
    #[test]
    fn a_hole_past_the_middle_of_the_shortest_edge_says_where_the_middle_is() {
        let text = "[pattern]\nalpha = 60\nbeta = 45\na = 25\nc = 20\nrest_psi = 60\n[fabrication]\nanchor_inset = 9\n";
        let design = crate::design::Design::from_toml(text, "cell").expect("a valid design");
        let cell = MorphCell::of(design.pattern());
        let error = AnchorPlan::new(&cell, design.fabrication(), 3).expect_err("a 9 mm inset on 17.68 mm creases");
        assert_eq!((error.field.as_str(), error.value.as_str()), ("fabrication.anchor_inset", "9 mm"));
        let shortest = cell.a().min(cell.b()).min(cell.c());
        let said = format!("past the middle of the shortest edge, {:.2} mm along its {shortest:.2} mm", 0.5 * shortest);
        assert!(error.reason.contains(&said), "{}", error.reason);
        assert!(error.reason.ends_with("use a smaller inset, a smaller hole or fewer strands"), "{}", error.reason);
    }

    /// Where the webs around the hole set it back, not `anchor_inset`, the remedy says so: a
    /// narrow sector's far corner is sharp, and the hole must sit far back to keep its webs.
    #[test]
    fn a_hole_the_webs_set_back_too_far_names_the_webs_not_the_inset() {
        let text = "[pattern]\nalpha = 77\nbeta = 15.5\na = 75\nc = 45\nrest_psi = 20\n";
        let design = crate::design::Design::from_toml(text, "narrow").expect("a valid design");
        let cell = MorphCell::of(design.pattern());
        let fab = design.fabrication();
        let error = AnchorPlan::new(&cell, fab, 3).expect_err("a 15.5 degree corner");
        assert_eq!(error.field, "fabrication.anchor_inset");
        assert!(error.reason.contains("a smaller fabrication.min_web or decor_margin"), "{}", error.reason);
        assert!(!error.reason.contains("a smaller inset"), "{}", error.reason);
    }
}
