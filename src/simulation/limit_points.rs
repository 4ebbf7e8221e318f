//! The limit points of a force-controlled loading: where the applied force passes an extreme
//! along the path. A cell pressed (or pulled) by hand with that force jumps there, at the same
//! force, to the next state further along the path that carries it.

/// One limit point. Pushing harder than a peak push moves the cell towards shorter L, pulling
/// harder than a peak pull towards longer L: that is where it lands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitPoint {
    /// Cell length L there (mm).
    pub length: f64,
    /// The force there (N): negative for the peak push, positive for the peak pull.
    pub force: f64,
    /// Where the cell lands at that force (mm), or `None` when the path carries that force
    /// nowhere further before the loading's end.
    pub lands_at: Option<f64>,
}

/// The limit points of a traced path, given as `(parameter, length, force)` in path order with
/// the parameter increasing (arc length, or distance along L). Each extreme of the force between
/// two neighbours is refined by the parabola through the three.
pub fn limit_points(path: &[(f64, f64, f64)]) -> Vec<LimitPoint> {
    let mut points = Vec::new();
    for k in 1..path.len().saturating_sub(1) {
        let [(p0, l0, f0), (p1, l1, f1), (p2, l2, f2)] = [path[k - 1], path[k], path[k + 1]];
        let (rise_before, rise_after) = (f1 - f0, f2 - f1);
        if rise_before * rise_after >= 0.0 || rise_before == 0.0 {
            continue;
        }
        // The parabola's vertex in the parameter, then L and F there by the same interpolation.
        let numerator = (p1 - p0).powi(2) * (f1 - f2) - (p1 - p2).powi(2) * (f1 - f0);
        let denominator = (p1 - p0) * (f1 - f2) - (p1 - p2) * (f1 - f0);
        let p = if denominator == 0.0 { p1 } else { (p1 - 0.5 * numerator / denominator).clamp(p0, p2) };
        let lagrange = |y: [f64; 3]| {
            y[0] * (p - p1) * (p - p2) / ((p0 - p1) * (p0 - p2))
                + y[1] * (p - p0) * (p - p2) / ((p1 - p0) * (p1 - p2))
                + y[2] * (p - p0) * (p - p1) / ((p2 - p0) * (p2 - p1))
        };
        let force = lagrange([f0, f1, f2]);
        let length = lagrange([l0, l1, l2]);
        // A peak push (a minimum) jumps towards shorter L, a peak pull towards longer L, to where
        // the path comes back to `force`: searched forward or backward along the path.
        let push = rise_after > 0.0;
        let forward = (l2 < l0) == push;
        let beyond = |f: f64| if push { f - force } else { force - f };
        let order: Vec<usize> = if forward { (k + 1..path.len()).collect() } else { (0..k).rev().collect() };
        let lands_at = order.windows(2).find(|w| beyond(path[w[1]].2) <= 0.0).map(|w| {
            let (fa, fb) = (beyond(path[w[0]].2), beyond(path[w[1]].2));
            let t = if fa == fb { 1.0 } else { fa / (fa - fb) };
            path[w[0]].1 + (path[w[1]].1 - path[w[0]].1) * t
        });
        points.push(LimitPoint { length, force, lands_at });
    }
    points
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_parabola_s_vertex_is_found_exactly_and_the_landing_where_the_force_returns() {
        // F = (p − 1.3)² − 2 on p = 0, 0.5, …: a minimum of −2 at p = 1.3, and F = −2 again only
        // there; then a falling branch F = 5 − p past p = 4 that returns to −2 at p = 6.43.
        let force = |p: f64| if p <= 4.0 { (p - 1.3).powi(2) - 2.0 } else { 7.29 - 2.0 - (p - 4.0) * 3.0 };
        let path: Vec<(f64, f64, f64)> = (0..=20).map(|k| k as f64 * 0.5).map(|p| (p, 30.0 - p, force(p))).collect();
        let points = limit_points(&path);
        assert_eq!(points.len(), 2, "{points:?}");
        assert!((points[0].force + 2.0).abs() < 1e-12, "{points:?}");
        assert!((points[0].length - (30.0 - 1.3)).abs() < 1e-12);
        // After the minimum the force rises to 5.29 and falls on the second branch through −2.
        let lands = points[0].lands_at.unwrap();
        assert!((force(30.0 - lands) + 2.0).abs() < 1e-9, "lands where F = −2 again: L = {lands}");
        // The maximum at p = 4 (a kink, so the parabola is not exact): pulled harder, the cell
        // moves back towards longer L, where the force never comes back up to it.
        assert!(points[1].force >= force(4.0) - 1e-9 && points[1].lands_at.is_none(), "{points:?}");
    }
}
