//! Signed dihedral angles at a crease, taken from the crease directions themselves.

use nalgebra::Vector3;

/// A dihedral angle and its rate along the folding path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DihedralRate {
    /// The angle between the two panels at the crease, in [0, 2π): below π where the crease is a
    /// mountain of the convex rest cone, above π once it has turned into a valley.
    pub angle: f64,
    /// Its derivative with respect to the path parameter.
    pub rate: f64,
}

/// The dihedral angle at crease `e` between the panel towards `prev` and the panel towards
/// `next`, with the three directions' derivatives `de`, `dprev`, `dnext`.
///
/// With `y = e · (next × prev)` and `x = prev · next − (prev · e)(next · e)` the angle is
/// `atan2(y, x)`: `(x, y)` is the pair (cos γ, sin γ) scaled by the product of the two sector
/// sines, which never vanishes for a non-degenerate panel, so the formula and its derivative
/// have no singularity anywhere on the path, including γ = π.
pub fn dihedral_angle(
    e: &Vector3<f64>,
    prev: &Vector3<f64>,
    next: &Vector3<f64>,
    de: &Vector3<f64>,
    dprev: &Vector3<f64>,
    dnext: &Vector3<f64>,
) -> DihedralRate {
    let cross = next.cross(prev);
    let y = e.dot(&cross);
    let dy = de.dot(&cross) + e.dot(&(dnext.cross(prev) + next.cross(dprev)));
    let pe = prev.dot(e);
    let ne = next.dot(e);
    let x = prev.dot(next) - pe * ne;
    let dpe = dprev.dot(e) + prev.dot(de);
    let dne = dnext.dot(e) + next.dot(de);
    let dx = dprev.dot(next) + prev.dot(dnext) - dpe * ne - pe * dne;
    let angle = y.atan2(x).rem_euclid(std::f64::consts::TAU);
    let rate = (x * dy - y * dx) / (x * x + y * y);
    DihedralRate { angle, rate }
}
