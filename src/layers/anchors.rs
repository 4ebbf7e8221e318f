//! Where the strings are anchored: a hole near each panel's far corner.

use super::FabricationError;
use crate::design::FabricationTable;
use crate::pattern::{MorphCell, Panel, PathPoint};
use nalgebra::Point3;

/// The anchor holes and what they do to the strings' span.
///
/// Each hole's centre is `anchor_inset` from both edges at the panel's far corner. In a panel
/// with corner angle θ, that is `δ = inset / sin θ` back along each edge, so the front pair
/// (A1–A2) spans `2(c − δ_α)·sin(ψ/2)` and the rear pair (B1–B2) `2(c − δ_β)·sin(ψ/2)`: W scaled
/// by `κ = 1 − δ/c`, different for the two pairs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnchorPlan {
    /// Distance of a hole's centre from the far corner along each edge, for the α panels and
    /// the β panels (mm).
    pub edge_inset: [f64; 2],
    /// Anchor span over W for the front (α) and rear (β) string.
    pub span_factors: [f64; 2],
    /// Hole radius (mm).
    pub radius: f64,
}

impl AnchorPlan {
    /// The plan for `cell`, refused when a hole would not fit inside its panel.
    pub fn new(cell: &MorphCell, fab: &FabricationTable) -> Result<AnchorPlan, FabricationError> {
        let inset = fab.anchor_inset;
        let edge_inset = [inset / cell.alpha().sin(), inset / cell.beta().sin()];
        let shortest = cell.a().min(cell.b()).min(cell.c());
        if edge_inset.iter().any(|&delta| delta >= 0.5 * shortest) {
            return Err(FabricationError {
                field: "fabrication.anchor_inset".into(),
                value: format!("{inset} mm"),
                reason: format!(
                    "puts the anchor holes {:.2} mm back along the panel edges, past the middle of the shortest edge ({shortest:.2} mm); use a smaller inset",
                    edge_inset[0].max(edge_inset[1])
                ),
            });
        }
        let span_factors = edge_inset.map(|delta| 1.0 - delta / cell.c());
        Ok(AnchorPlan { edge_inset, span_factors, radius: 0.5 * fab.anchor_hole })
    }
}

impl AnchorPlan {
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
