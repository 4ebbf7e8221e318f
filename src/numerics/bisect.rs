//! Bisection of the boundary where a predicate turns from true to false: the edge of a region
//! (bistable designs, states a sheet holds) that has no smooth function to find a root of.

/// The tightest relative bracket bisected to, whatever the caller asks: a few ε.
const BISECT_REL_FLOOR: f64 = 4.0 * f64::EPSILON;

/// The boundary between `good` (predicate true) and `bad` (false), to `tolerance` relative (at
/// least [`BISECT_REL_FLOOR`]); returns the last value known good. It ends where the midpoint
/// rounds onto an end, so within about 2,100 halvings even where `good` is 0.
pub fn bisect(mut good: f64, mut bad: f64, tolerance: f64, predicate: impl Fn(f64) -> bool) -> f64 {
    while (bad - good).abs() > tolerance.max(BISECT_REL_FLOOR) * good.abs() {
        let mid = 0.5 * (good + bad);
        if mid == good || mid == bad {
            break;
        }
        if predicate(mid) {
            good = mid;
        } else {
            bad = mid;
        }
    }
    good
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_last_good_value_is_kept_within_the_relative_tolerance() {
        let edge = bisect(1.0, 3.0, 1e-12, |x| x < 2.5);
        assert!(edge < 2.5 && 2.5 - edge <= 1e-12 * 2.5, "{edge}");
        // Downwards too, and to a few ε where the caller asks for nothing.
        let edge = bisect(3.0, 1.0, 0.0, |x| x > 1.5);
        assert!(edge > 1.5 && edge - 1.5 <= 8.0 * f64::EPSILON * 1.5, "{edge}");
    }
}
