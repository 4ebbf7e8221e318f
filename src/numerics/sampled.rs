//! The minimum of a function known at sample nodes: the best node, refined between its
//! neighbours by Brent's minimiser.

use super::minimize;

/// The minimum of `f` over the ascending `nodes`, where `values` holds `f` at each node: the
/// best node (a non-finite value never wins), refined by Brent's minimiser between its two
/// neighbours, kept only where it is no worse. `None` when no value is finite.
pub fn minimize_sampled(f: impl FnMut(f64) -> f64, nodes: &[f64], values: &[f64], abs_tol: f64) -> Option<(f64, f64)> {
    debug_assert_eq!(nodes.len(), values.len());
    let best = (0..nodes.len()).filter(|&k| values[k].is_finite()).min_by(|&i, &j| values[i].total_cmp(&values[j]))?;
    let (left, right) = (nodes[best.saturating_sub(1)], nodes[(best + 1).min(nodes.len() - 1)]);
    if right > left {
        let (x, value) = minimize(f, left, right, abs_tol);
        if value <= values[best] {
            return Some((x, value));
        }
    }
    Some((nodes[best], values[best]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refines_the_best_node_and_skips_non_finite_values() {
        let f = |x: f64| if x < 0.2 { f64::NAN } else { (x - 0.63).powi(2) };
        let nodes: Vec<f64> = (0..=10).map(|k| k as f64 / 10.0).collect();
        let values: Vec<f64> = nodes.iter().map(|&x| f(x)).collect();
        let (x, value) = minimize_sampled(f, &nodes, &values, 1e-12).unwrap();
        assert!((x - 0.63).abs() < 1e-7 && value < 1e-14);
        assert_eq!(minimize_sampled(|_| f64::NAN, &nodes, &[f64::NAN; 11], 0.0), None);
    }
}
