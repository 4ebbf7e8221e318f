//! The cell in 3D as a picture, computed once for every drawing of it (the guide's views and the
//! landscape plot's key frames): the panels projected for a view from above and in front, sorted
//! far to near for painting, with their colours, and the strings between their anchors.

use crate::layers::AnchorPlan;
use crate::layers::polygon::P2;
use crate::pattern::{CellVertices, MorphCell, Panel, PathPoint};
use nalgebra::Point3;

/// Fill of the α panels A1, A2 (blue) and the β panels B1, B2 (yellow).
pub const PANEL_FILLS: [&str; 2] = ["#cfe3f7", "#f7ecc4"];
/// Colour of the strings.
pub const STRING_COLOR: &str = "#cc0000";

/// One panel as seen.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewPanel {
    /// Which panel.
    pub panel: Panel,
    /// Its corners on the picture plane (mm of the cell).
    pub corners: Vec<P2>,
    /// Its centre on the picture plane.
    pub centre: P2,
    /// Its fill colour (`#rrggbb`).
    pub fill: &'static str,
}

/// The cell as seen: panels far to near, and the strings.
#[derive(Debug, Clone, PartialEq)]
pub struct CellView {
    /// The panels, the farthest first: paint them in this order.
    pub panels: Vec<ViewPanel>,
    /// Each string from anchor to anchor (front, then rear).
    pub strings: Vec<[P2; 2]>,
}

/// Projects a 3D point for a view from above and in front (yaw about z, then pitch): the point
/// on the picture plane and its depth (far is larger).
pub(super) fn project(p: &Point3<f64>) -> (P2, f64) {
    let (yaw, pitch) = (35f64.to_radians(), 55f64.to_radians());
    let (sy, cy) = yaw.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let across = p.x * cy - p.y * sy;
    let deep = p.x * sy + p.y * cy;
    (P2::new(across, deep * cp + p.z * sp), deep * sp - p.z * cp)
}

impl CellView {
    /// The view of `cell` in the state `point`, with strings between the holes of `anchors`, or
    /// between the far corners (the paper's model) without them.
    pub fn new(cell: &MorphCell, point: &PathPoint, anchors: Option<&AnchorPlan>) -> CellView {
        let vertices = CellVertices::new(cell, point);
        let mut panels: Vec<(f64, ViewPanel)> = Panel::ALL
            .iter()
            .map(|&panel| {
                let corners = vertices.panel_corners(panel);
                let depth = corners.iter().map(|p| project(p).1).sum::<f64>();
                let centre = corners.iter().fold(nalgebra::Vector3::zeros(), |sum, p| sum + p.coords) / 4.0;
                let fill = PANEL_FILLS[usize::from(!matches!(panel, Panel::A1 | Panel::A2))];
                let view = ViewPanel {
                    panel,
                    corners: corners.iter().map(|p| project(p).0).collect(),
                    centre: project(&Point3::from(centre)).0,
                    fill,
                };
                (depth, view)
            })
            .collect();
        panels.sort_by(|a, b| b.0.total_cmp(&a.0));
        let anchor = |panel: Panel| match anchors {
            Some(anchors) => project(&anchors.position(cell, point, panel)).0,
            None => project(&vertices.far_corners[panel.index()]).0,
        };
        let strings = [(Panel::A1, Panel::A2), (Panel::B1, Panel::B2)].map(|(p, q)| [anchor(p), anchor(q)]).to_vec();
        CellView { panels: panels.into_iter().map(|(_, view)| view).collect(), strings }
    }

    /// Every corner of the picture, for fitting it to a frame.
    pub fn points(&self) -> impl Iterator<Item = P2> + '_ {
        self.panels.iter().flat_map(|panel| panel.corners.iter().copied())
    }
}
