//! One flat piece: an outer cut, holes, engraved areas and labels, in mm.

use super::Material;
use super::polygon::{P2, signed_area};

/// Fraction of a piece's smaller extent a label may span.
const LABEL_FILL: f64 = 0.7;
/// Width of one character over the label height, for sans-serif text drawn at 1.4 × height.
const LABEL_ASPECT: f64 = 0.8;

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
}

/// A flat piece of one material.
#[derive(Debug, Clone, PartialEq)]
pub struct Piece {
    /// What it is: "base", "cover A1", …
    pub name: String,
    /// What it is cut from.
    pub material: Material,
    /// The outer cut, counter-clockwise.
    pub outline: Vec<P2>,
    /// Holes through it.
    pub holes: Vec<Hole>,
    /// Areas to engrave (hinge bands), counter-clockwise.
    pub engraved: Vec<Vec<P2>>,
    /// Labels.
    pub labels: Vec<Label>,
}

impl Piece {
    /// A plain piece with an outline and a centred name label, no taller than `label_height` and
    /// small enough to fit inside the piece whichever way the layout turns it.
    pub fn labelled(name: &str, material: Material, outline: Vec<P2>, label_height: f64) -> Piece {
        let at = centroid(&outline);
        let (lo, hi) = super::polygon::bounds(outline.iter().copied());
        let room = (hi.x - lo.x).min(hi.y - lo.y);
        let height = label_height.min(LABEL_FILL * room / (LABEL_ASPECT * name.chars().count() as f64));
        let labels = vec![Label { at, height, text: name.to_string() }];
        Piece { name: name.to_string(), material, outline, holes: Vec::new(), engraved: Vec::new(), labels }
    }

    /// The adhesive sheet that bonds this piece: the same outline and holes.
    pub fn as_adhesive(&self, name: &str) -> Piece {
        let height = self.labels.first().map_or(2.0, |label| label.height);
        Piece {
            holes: self.holes.clone(),
            ..Piece::labelled(name, super::Material::Adhesive, self.outline.clone(), height)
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
