//! Stationary points of the energy along the path: roots of dU/ds, refined, not read off a grid.

use crate::numerics::{find_root, minimize};

/// Where the slope is exactly zero at a node, its sign on either side is read this fraction of
/// the way to the neighbouring node (dimensionless).
const ZERO_NODE_PROBE: f64 = 1e-6;

/// What kind of stationary point of U(s) a root of dU/ds is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StationaryKind {
    /// dU/ds goes from negative to positive: a stable state.
    Minimum,
    /// dU/ds goes from positive to negative: a barrier top.
    Maximum,
    /// dU/ds touches zero without changing sign: an inflection, the marginal case between a
    /// minimum–maximum pair and none.
    Inflection,
}

/// A root of dU/ds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stationary {
    /// Its path parameter.
    pub s: f64,
    /// What kind of point it is.
    pub kind: StationaryKind,
}

/// All roots of `slope` over the sample nodes `nodes` (ascending), in ascending order, each
/// located to `tolerance` (absolute, in the units of the nodes) plus Brent's 4ε relative term.
///
/// Each sign change between neighbouring nodes is refined with Brent's method. A root pair that
/// falls between two nodes, where `|slope|` dips towards zero without a sign change, is caught by
/// minimising `|slope|` around every such dip, so near-critical designs, whose minimum and
/// barrier almost merge, still have both found.
pub fn stationary_points(slope: impl Fn(f64) -> f64, nodes: &[f64], tolerance: f64) -> Vec<Stationary> {
    let values: Vec<f64> = nodes.iter().map(|&s| slope(s)).collect();
    // A node where the slope is exactly zero (the rest state of bands exactly taut there, ψmax)
    // takes its sign on each side from a probe beside it, not from the neighbouring node, where
    // the slope may already have turned again.
    let beside = |i: usize, towards: usize| {
        if values[i] != 0.0 {
            return (nodes[i], values[i]);
        }
        let s = nodes[i] + ZERO_NODE_PROBE * (nodes[towards] - nodes[i]);
        (s, slope(s))
    };
    let mut found = Vec::new();
    let kind_between = |left: f64, right: f64| match (left < 0.0, right > 0.0, left > 0.0, right < 0.0) {
        (true, true, _, _) => StationaryKind::Minimum,
        (_, _, true, true) => StationaryKind::Maximum,
        _ => StationaryKind::Inflection,
    };
    for i in 0..nodes.len() {
        let g = values[i];
        if g == 0.0 {
            // With no node on one side, that side's sign is unknown: an inflection at most.
            let left = if i > 0 { beside(i, i - 1).1 } else { 0.0 };
            let right = if i + 1 < nodes.len() { beside(i, i + 1).1 } else { 0.0 };
            found.push(Stationary { s: nodes[i], kind: kind_between(left, right) });
        }
        if i + 1 < nodes.len() {
            let ((a, g_a), (b, g_b)) = (beside(i, i + 1), beside(i + 1, i));
            if g_a * g_b < 0.0 {
                let s = find_root(&slope, a, b, g_a, g_b, tolerance);
                found.push(Stationary { s, kind: kind_between(g_a, g_b) });
            }
        }
        if i > 0 && i + 1 < nodes.len() {
            let (left, right) = (values[i - 1], values[i + 1]);
            let same_sign = left * g > 0.0 && g * right > 0.0;
            if same_sign && g.abs() <= left.abs() && g.abs() <= right.abs() {
                found.extend(dip_roots(&slope, nodes[i - 1], nodes[i + 1], g.signum(), tolerance));
            }
        }
    }
    found.sort_by(|p, q| p.s.total_cmp(&q.s));
    found.dedup_by(|p, q| (p.s - q.s).abs() <= tolerance.max(4.0 * f64::EPSILON * p.s.abs()));
    found
}

/// The roots inside a dip of `sign·slope` towards zero on `[lo, hi]`, where `slope` has the sign
/// `sign` at both ends: none, a double root, or a pair on either side of the dip's bottom.
fn dip_roots(slope: &impl Fn(f64) -> f64, lo: f64, hi: f64, sign: f64, tolerance: f64) -> Vec<Stationary> {
    let (bottom, depth) = minimize(|s| sign * slope(s), lo, hi, 0.0);
    if depth > 0.0 {
        return Vec::new();
    }
    if depth == 0.0 {
        return vec![Stationary { s: bottom, kind: StationaryKind::Inflection }];
    }
    let g_bottom = slope(bottom);
    let first = find_root(slope, lo, bottom, slope(lo), g_bottom, tolerance);
    let second = find_root(slope, bottom, hi, g_bottom, slope(hi), tolerance);
    // A positive dip (sign > 0) crossing below zero goes + → − → +: a maximum, then a minimum.
    let (first_kind, second_kind) = if sign > 0.0 {
        (StationaryKind::Maximum, StationaryKind::Minimum)
    } else {
        (StationaryKind::Minimum, StationaryKind::Maximum)
    };
    vec![Stationary { s: first, kind: first_kind }, Stationary { s: second, kind: second_kind }]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
        (0..n).map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64).collect()
    }

    #[test]
    fn finds_and_classifies_simple_roots() {
        // U = (s² − 1)² / 4 has minima at ±1 and a maximum at 0; dU/ds = s³ − s.
        let points = stationary_points(|s| s * s * s - s, &grid(-2.0, 2.0, 7), 0.0);
        let kinds: Vec<_> = points.iter().map(|p| p.kind).collect();
        assert_eq!(kinds, [StationaryKind::Minimum, StationaryKind::Maximum, StationaryKind::Minimum]);
        assert!((points[0].s + 1.0).abs() < 1e-14 && points[1].s.abs() < 1e-14);
    }

    #[test]
    fn finds_a_close_pair_between_two_nodes() {
        // A dip of height −1e-9 between nodes 0.1 apart: two roots 6e-5 apart.
        let slope = |s: f64| (s - 0.53).powi(2) - 1e-9;
        let points = stationary_points(slope, &grid(0.0, 1.0, 11), 0.0);
        assert_eq!(points.len(), 2, "{points:?}");
        assert_eq!(points[0].kind, StationaryKind::Maximum);
        assert_eq!(points[1].kind, StationaryKind::Minimum);
        assert!((points[0].s - (0.53 - 1e-9f64.sqrt())).abs() < 1e-12);
    }

    #[test]
    fn a_dip_that_stays_positive_has_no_root() {
        let points = stationary_points(|s: f64| (s - 0.53).powi(2) + 1e-9, &grid(0.0, 1.0, 11), 0.0);
        assert!(points.is_empty());
    }

    #[test]
    fn a_root_exactly_on_a_node_is_classified_by_its_neighbours() {
        let points = stationary_points(|s| s - 0.5, &grid(0.0, 1.0, 5), 0.0);
        assert_eq!(points, [Stationary { s: 0.5, kind: StationaryKind::Minimum }]);
    }

    /// A minimum exactly on a node whose neighbour lies past the next turn: dU/ds = s(1 − 4s)
    /// turns at 0 and 0.25, and the nodes 0 and 0.5 both see it negative. Read from the
    /// neighbours, the minimum at 0 was an inflection and the maximum at 0.25 was never found.
    #[test]
    fn a_root_on_a_node_is_classified_by_the_slope_beside_it() {
        let points = stationary_points(|s| s * (1.0 - 4.0 * s), &[-0.5, 0.0, 0.5], 0.0);
        let kinds: Vec<_> = points.iter().map(|p| p.kind).collect();
        assert_eq!(kinds, [StationaryKind::Minimum, StationaryKind::Maximum], "{points:?}");
        assert_eq!(points[0].s, 0.0);
        assert!((points[1].s - 0.25).abs() < 1e-12, "{points:?}");
        // A root on the last node has no side beyond it to read.
        let points = stationary_points(|s| s, &[-0.5, 0.0], 0.0);
        assert_eq!(points, [Stationary { s: 0.0, kind: StationaryKind::Inflection }]);
    }
}
