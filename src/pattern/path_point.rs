//! The folded state of the cell at one point of its path, with its rates.

use nalgebra::Vector3;

/// The cell's state at path parameter `s`; angles in radians, lengths in mm.
#[derive(Debug, Clone, PartialEq)]
pub struct PathPoint {
    /// The path parameter, `s = φR`.
    pub s: f64,
    /// Angle between creases c1 and c2.
    pub psi: f64,
    /// Angle φF between crease X and the vertical.
    pub phi_front: f64,
    /// Angle between creases X and Y, `φ = φF + φR`.
    pub phi: f64,
    /// Cell width W = 2c·sin(ψ/2) (Eq. 5), the span of the front and rear corner pairs.
    pub width: f64,
    /// Cell length L = |a·e_X − b·e_Y| (Eq. 6).
    pub length: f64,
    /// Unit crease directions in [`super::Crease::ALL`] order.
    pub creases: [Vector3<f64>; 4],
    /// Dihedral angles γ1..γ4 in (0, 2π).
    pub dihedral: [f64; 4],
    /// Derivatives of the above with respect to `s`.
    pub rate: PathRate,
}

/// Derivatives with respect to the path parameter `s` of a [`PathPoint`]'s quantities.
#[derive(Debug, Clone, PartialEq)]
pub struct PathRate {
    /// dψ/ds.
    pub psi: f64,
    /// dφ/ds.
    pub phi: f64,
    /// dW/ds.
    pub width: f64,
    /// dL/ds, positive everywhere on the path.
    pub length: f64,
    /// d e_i/ds.
    pub creases: [Vector3<f64>; 4],
    /// dγ_i/ds.
    pub dihedral: [f64; 4],
}
