//! One flat piece: an outer cut, holes, engraved areas and labels, in mm.

use super::Material;
use super::polygon::{P2, signed_area};
use crate::pattern::CellPanel;

/// A circular hole, cut from the inside.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hole {
    /// Centre (mm).
    pub center: P2,
    /// Radius (mm).
    pub radius: f64,
}

/// Text for the person assembling the cell; never cut.
#[derive(Debug, Clone, PartialEq)]
pub struct Label {
    /// Centre of the text (mm).
    pub at: P2,
    /// Cap height (mm).
    pub height: f64,
    /// The text.
    pub text: String,
    /// The region it is fitted to when the piece is laid on a sheet, where that is not the whole
    /// piece (a panel of a sheet's base piece, clear of its seam labels).
    pub within: Option<Vec<P2>>,
}

/// A face of the cell: the one the base layout shows, or the other.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Face {
    /// The cell's inner face, concave at rest: the face the base layout shows, where the strings
    /// run and the decorative paper goes.
    Inner,
    /// The cell's outer face, where the covers go (cut mirrored, since it is the other side).
    Outer,
}

impl Face {
    /// Name used in labels and the guide.
    pub fn name(self) -> &'static str {
        match self {
            Face::Inner => "inner",
            Face::Outer => "outer",
        }
    }
}

/// A flat piece of one material.
#[derive(Debug, Clone, PartialEq)]
pub struct Piece {
    /// What it is, for people: "cover A1 outer", "base A2-A1-B1-B2", …
    pub name: String,
    /// What it is cut from.
    pub material: Material,
    /// The panels it belongs to: one for a cover or a decorative piece, those of its fan for a
    /// base piece, the panel it hangs from for a tab.
    pub panels: Vec<CellPanel>,
    /// The face of the cell it goes on, and which is up as it is cut: its outline is that face
    /// seen from outside the cell's material.
    pub face: Face,
    /// The outer cut, counter-clockwise.
    pub outline: Vec<P2>,
    /// Holes through it.
    pub holes: Vec<Hole>,
    /// Areas to engrave (hinge bands), counter-clockwise.
    pub engraved: Vec<Vec<P2>>,
    /// Labels, in the order they are fitted on a sheet, each clear of those before it: the
    /// ones that must stay by their edge (seams, tabs) come first.
    pub labels: Vec<Label>,
}

impl Piece {
    /// A plain piece of `panels` on `face`, with an outline and a centred name label of cap
    /// height `label_height` (fitted to the piece once it is laid on a sheet).
    pub fn labelled(
        name: &str,
        material: Material,
        (panels, face): (Vec<CellPanel>, Face),
        outline: Vec<P2>,
        label_height: f64,
    ) -> Piece {
        let labels = vec![Label { at: centroid(&outline), height: label_height, text: name.to_string(), within: None }];
        Piece {
            name: name.to_string(),
            material,
            panels,
            face,
            outline,
            holes: Vec::new(),
            engraved: Vec::new(),
            labels,
        }
    }

    /// The adhesive sheet that bonds this piece: the same outline and holes.
    pub fn as_adhesive(&self, name: &str) -> Piece {
        let height = self.labels.first().map_or(2.0, |label| label.height);
        let identity = (self.panels.clone(), self.face);
        Piece {
            holes: self.holes.clone(),
            ..Piece::labelled(name, Material::Adhesive, identity, self.outline.clone(), height)
        }
    }

    /// Area of material used: the outline less the holes (mm²).
    pub fn area(&self) -> f64 {
        signed_area(&self.outline) - self.holes.iter().map(|h| std::f64::consts::PI * h.radius * h.radius).sum::<f64>()
    }
}

/// The centroid of a simple polygon's area.
pub fn centroid(points: &[P2]) -> P2 {
    let n = points.len();
    let (mut cx, mut cy, mut twice_area) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let (p, q) = (points[i], points[(i + 1) % n]);
        let cross = p.coords.perp(&q.coords);
        cx += (p.x + q.x) * cross;
        cy += (p.y + q.y) * cross;
        twice_area += cross;
    }
    P2::new(cx / (3.0 * twice_area), cy / (3.0 * twice_area))
}
