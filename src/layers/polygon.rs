//! Plane geometry of flat pieces: polygons in mm, counter-clockwise, y up.

use nalgebra::{Point2, Rotation2, Vector2};

/// A 2D point in mm.
pub type P2 = Point2<f64>;

/// Signed area (mm²), positive for counter-clockwise polygons.
pub fn signed_area(points: &[P2]) -> f64 {
    let n = points.len();
    (0..n).map(|i| points[i].coords.perp(&points[(i + 1) % n].coords)).sum::<f64>() * 0.5
}

/// The polygon with every edge moved outward (for a counter-clockwise polygon) by `distance`,
/// adjacent edges meeting at their offset lines' intersection (mitred corners). A negative
/// distance moves inward. Valid for offsets smaller than the polygon's features, as kerf is.
pub fn offset_polygon(points: &[P2], distance: f64) -> Vec<P2> {
    if distance == 0.0 {
        return points.to_vec();
    }
    let n = points.len();
    let outward = |i: usize| {
        let edge = (points[(i + 1) % n] - points[i]).normalize();
        Vector2::new(edge.y, -edge.x)
    };
    (0..n)
        .map(|i| {
            let (before, after) = (outward((i + n - 1) % n), outward(i));
            let bisector = before + after;
            // Both offset lines pass through points[i] + d·n; the mitre point lies on the bisector
            // at distance d / cos(half the turn), i.e. d·bisector / (1 + before·after).
            points[i] + bisector * (distance / (1.0 + before.dot(&after)))
        })
        .collect()
}

/// Rotates every point about the origin by `angle` (rad).
pub fn rotate(points: &[P2], angle: f64) -> Vec<P2> {
    let rotation = Rotation2::new(angle);
    points.iter().map(|p| rotation * p).collect()
}

/// Axis-aligned bounds `(min, max)`.
pub fn bounds(points: impl IntoIterator<Item = P2>) -> (P2, P2) {
    points
        .into_iter()
        .fold((P2::new(f64::INFINITY, f64::INFINITY), P2::new(f64::NEG_INFINITY, f64::NEG_INFINITY)), |(lo, hi), p| {
            (P2::new(lo.x.min(p.x), lo.y.min(p.y)), P2::new(hi.x.max(p.x), hi.y.max(p.y)))
        })
}

/// Whether two convex polygons overlap with positive area (separating-axis test; touching
/// along an edge is not overlap).
pub fn convex_overlap(first: &[P2], second: &[P2], tolerance: f64) -> bool {
    for polygon in [first, second] {
        let n = polygon.len();
        for i in 0..n {
            let edge = polygon[(i + 1) % n] - polygon[i];
            let axis = Vector2::new(-edge.y, edge.x).normalize();
            let project = |points: &[P2]| {
                points
                    .iter()
                    .map(|p| p.coords.dot(&axis))
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| (lo.min(x), hi.max(x)))
            };
            let (a, b) = (project(first), project(second));
            if a.1 <= b.0 + tolerance || b.1 <= a.0 + tolerance {
                return false;
            }
        }
    }
    true
}

/// Whether `point` lies inside the convex counter-clockwise polygon, at least `margin` from
/// every edge.
pub fn inside_convex(polygon: &[P2], point: &P2, margin: f64) -> bool {
    let n = polygon.len();
    (0..n).all(|i| {
        let edge = (polygon[(i + 1) % n] - polygon[i]).normalize();
        edge.perp(&(point - polygon[i])) >= margin
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Vec<P2> {
        vec![P2::new(0.0, 0.0), P2::new(2.0, 0.0), P2::new(2.0, 2.0), P2::new(0.0, 2.0)]
    }

    #[test]
    fn offsets_move_every_edge_by_the_distance() {
        let grown = offset_polygon(&square(), 0.5);
        assert!((signed_area(&grown) - 9.0).abs() < 1e-12);
        assert!((grown[0] - P2::new(-0.5, -0.5)).norm() < 1e-12);
        let shrunk = offset_polygon(&square(), -0.5);
        assert!((signed_area(&shrunk) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn overlap_and_containment() {
        let moved: Vec<P2> = square().iter().map(|p| p + Vector2::new(1.0, 1.0)).collect();
        let apart: Vec<P2> = square().iter().map(|p| p + Vector2::new(2.0, 0.0)).collect();
        assert!(convex_overlap(&square(), &moved, 1e-9));
        assert!(!convex_overlap(&square(), &apart, 1e-9), "touching edges do not overlap");
        assert!(inside_convex(&square(), &P2::new(1.0, 1.0), 0.9));
        assert!(!inside_convex(&square(), &P2::new(1.0, 1.0), 1.1));
    }
}
