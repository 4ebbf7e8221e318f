//! When a Newton solve has converged: its correction is below the tolerance, or the
//! corrections still to come are, by the contraction of the last ones.
//!
//! Newton's corrections near an equilibrium shrink quadratically: on the template cell
//! 4.1e-3, 1.0e-3, 2.3e-7 and 2.9e-12 mm. Waiting for the correction below the tolerance spends an
//! assembly and a factorization on a state the one before it already held to far better than
//! the tolerance. With the contraction Θ = ‖δₖ‖ / ‖δₖ₋₁‖, and every later contraction no
//! larger, the corrections after δₖ sum to at most ‖δₖ‖ Θ / (1 − Θ): when that is below the
//! tolerance, the solve ends with δₖ. Newton's contractions themselves shrink once it converges
//! quadratically, so the rule asks for that too (Θₖ ≤ Θₖ₋₁ < 1): a soft mode that overshoots
//! and returns contracts by fits, and there a small Θ says nothing of the next correction.
//!
//! Measured on seven scenes (the template cell; the uniform 4 × 3 template at K_b/K_f = 1000 and
//! 10⁵; the stiff 4 × 3 sheet; 5 × 5 and 6 × 6 sheets with bands of 16 mm; the 10 × 10
//! template), from traces of every converged solve run on to the correction below the
//! tolerance: the rule ends 34 to 82 % of them one correction early, and the largest correction
//! it left was 0.63 of the tolerance (the 6 × 6 sheet). Without the shrinking contraction, even a
//! bound of a tenth of the tolerance left one of 6.4 times it (the 5 × 5 sheet, after a soft
//! mode's overshoot).

/// The sizes (largest entries, mm) of one solve's corrections, against its tolerance (mm).
#[derive(Debug, Clone, Copy)]
pub(super) struct Convergence {
    tolerance: f64,
    /// The last two corrections' sizes, the older first.
    last: [Option<f64>; 2],
}

impl Convergence {
    /// A solve converging to `tolerance` (mm).
    pub fn new(tolerance: f64) -> Self {
        Convergence { tolerance, last: [None, None] }
    }

    /// Whether the solve ends with a correction of size `correction` (mm), the corrections
    /// before it given to earlier calls.
    pub fn ends_with(&mut self, correction: f64) -> bool {
        let [older, previous] = self.last;
        self.last = [previous, Some(correction)];
        if correction < self.tolerance {
            return true;
        }
        let (Some(older), Some(previous)) = (older, previous) else { return false };
        let (contraction, contraction_before) = (correction / previous, previous / older);
        contraction <= contraction_before
            && contraction_before < 1.0
            && correction * contraction / (1.0 - contraction) < self.tolerance
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// How many of a solve's `corrections` (mm) the rule takes at a tolerance of 1e-9 mm;
    /// `None` when it would go on.
    fn taken(corrections: &[f64]) -> Option<usize> {
        let mut rule = Convergence::new(1e-9);
        corrections.iter().position(|&c| rule.ends_with(c)).map(|n| n + 1)
    }

    #[test]
    fn a_correction_below_the_tolerance_ends_the_solve() {
        assert_eq!(taken(&[5e-10]), Some(1));
        assert_eq!(taken(&[1e-3, 5e-10]), Some(2));
    }

    #[test]
    fn quadratic_convergence_ends_a_correction_early() {
        // The template cell's corrections in one increment: after 2.3e-7, at most 5.4e-11 mm.
        assert_eq!(taken(&[4.104e-3, 1.005e-3, 2.334e-7, 2.939e-12]), Some(3));
    }

    #[test]
    fn a_tail_bound_above_the_tolerance_goes_on() {
        // Contracting by 4.6e-3 after 0.16: 3e-5 mm bounds the rest by 1.4e-7 mm.
        assert_eq!(taken(&[4e-2, 6.6e-3, 3e-5]), None);
    }

    #[test]
    fn linear_convergence_waits_for_the_tolerance() {
        // Halving: the corrections to come sum to as much as the last one.
        let halving: Vec<f64> = (0..40).map(|k| 1e-6 * 0.5f64.powi(k)).collect();
        let n = taken(&halving).expect("the halvings reach the tolerance");
        assert!(halving[n - 1] < 1e-9, "ended at {:e} mm", halving[n - 1]);
    }

    #[test]
    fn a_contraction_after_an_overshoot_does_not_end_the_solve() {
        // The 5 × 5 sheet: 1.57e-4, then 2.12e-3 (a soft mode overshooting), then 1.09e-7; the
        // next was 6.3e-10, a hundred times the tail that 1.09e-7 alone promises (5.6e-12).
        assert_eq!(taken(&[1.57e-4, 2.12e-3, 1.09e-7]), None);
        assert_eq!(taken(&[1.57e-4, 2.12e-3, 1.09e-7, 6.3e-10]), Some(4));
    }
}
