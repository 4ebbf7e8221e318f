//! The Morph cell: panel geometry and its one-degree-of-freedom folding path.
//!
//! ## Purpose and design
//!
//! Four parallelogram panels meet at a degree-4 vertex O, around creases X, c1, Y, c2 (in that
//! cyclic order). The cell is built from explicit crease directions (see `MODEL-NOTES.md`):
//!
//! ```text
//! e_X  = ( sin φF, 0,          cos φF)      e_c1 = (0,  sin ψ/2, cos ψ/2)
//! e_Y  = (−sin φR, 0,          cos φR)      e_c2 = (0, −sin ψ/2, cos ψ/2)
//! ```
//!
//! which satisfies Eqs. 1–15 of the paper identically. The folding path is parametrised by the
//! signed angle `s = φR`: it runs from `+s0` (the rest state) through 0 (ψ = ψmax = 2β, crease Y
//! flat) to `−s0` (the reverted state, ψ back at ψ0). Along `s`, L, φ and γ3 are monotonic and
//! every quantity is smooth through ψmax, which ψ and W (both with a maximum there) are not.
//! Dihedral angles come from the crease directions, in (0, 2π), never from `acos`.

mod cell;
mod description;
mod dihedral;
mod fold_angle;
mod path_point;
mod sheet;
mod vertices;

pub use cell::MorphCell;
pub use description::{CellPanel, CellVertex, CreaseEdge, CreasePlace, PanelFace, StringSegment, Tessellation};
pub use dihedral::{DihedralRate, dihedral_angle};
pub use fold_angle::{FoldAngle, HingeMatrix, fold_angle, fold_angle_hessian};
pub use path_point::{PathPoint, PathRate};
pub use sheet::{cell_vertices, sheet_positions};
pub use vertices::{CellVertices, Panel};

/// The four creases around the central vertex, in cyclic (counter-clockwise from above) order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Crease {
    /// Between the two α panels, length `a`, dihedral γ1.
    X,
    /// Between A1 and B1, length `c`, dihedral γ2.
    C1,
    /// Between the two β panels, length `b`, dihedral γ3.
    Y,
    /// Between B2 and A2, length `c`, dihedral γ4.
    C2,
}

impl Crease {
    /// All creases in cyclic order; a crease's index is its dihedral's index minus one (γ1 is X).
    pub const ALL: [Crease; 4] = [Crease::X, Crease::C1, Crease::Y, Crease::C2];

    /// Position in [`Crease::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// Name used in reports and labels.
    pub fn name(self) -> &'static str {
        match self {
            Crease::X => "X",
            Crease::C1 => "c1",
            Crease::Y => "Y",
            Crease::C2 => "c2",
        }
    }
}

/// The two strings of a cell, each across a pair of far corners W apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StringPair {
    /// Across the far corners of A1 and A2.
    Front,
    /// Across the far corners of B1 and B2.
    Rear,
}

impl StringPair {
    /// Both, front first.
    pub const ALL: [StringPair; 2] = [StringPair::Front, StringPair::Rear];

    /// Name used in reports and files.
    pub fn name(self) -> &'static str {
        match self {
            StringPair::Front => "front",
            StringPair::Rear => "rear",
        }
    }

    /// The panels whose far corners it spans.
    pub fn panels(self) -> [Panel; 2] {
        match self {
            StringPair::Front => [Panel::A1, Panel::A2],
            StringPair::Rear => [Panel::B1, Panel::B2],
        }
    }
}
