//! Closed forms of the Morph cell needed before there is a cell: by the design's validation, and
//! by the cell itself.

/// The cell's width W = 2c·sin(ψ/2) (Eq. 5, mm); `c` in mm, `psi` in radians.
pub fn width(c: f64, psi: f64) -> f64 {
    2.0 * c * (0.5 * psi).sin()
}

/// The cell's greatest width W1 = 2c·sin β (mm): W = 2c·sin(ψ/2) (Eq. 5) at ψmax = 2β, where
/// crease Y is flat; `c` in mm, `beta` in radians.
pub fn max_width(c: f64, beta: f64) -> f64 {
    width(c, 2.0 * beta)
}
