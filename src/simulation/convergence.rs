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
//!
//! A solve also stalls: past a branch's end, or across a fold its step is too long for, Newton's
//! corrections cycle (0.023, 1.4, 0.038, 1.3, … mm) or hold still (1.8e-3 mm for 25
//! iterations) and the solve runs to its cap. [`Convergence::stalled`] says so once
//! [`STALLED_AFTER`] corrections in a row have not halved the smallest one before them; the
//! path follower then halves the step at once ([`super::path`]), except in its finest pieces,
//! where a failure ends the branch and the full cap must fail first.

/// Corrections in a row that do not halve the smallest before them, after which a solve has
/// stalled. Measured on the scenes of `OnStall` in [`super::path`]: at three, the stiff 4 × 3
/// sheet lost its path at 70.62 mm (no state of less energy to land on); at five, five of the
/// six sheets took more Newton iterations than at four (the 10 × 10 template 3,738 against
/// 3,655, the 6 × 6 sheet 6,331 against 5,574).
pub(super) const STALLED_AFTER: usize = 4;
/// A correction makes progress when it is below this fraction of the smallest one before it.
/// Against 0.9, measured on the same six sheets, 0.5 took fewer Newton iterations on four (the
/// 10 × 10 template 3,655 against 3,738; the 6 × 6 sheet 5,574 against 5,072).
const PROGRESS_FRACTION: f64 = 0.5;

/// The sizes (largest entries, mm) of one solve's corrections, against its tolerance (mm).
#[derive(Debug, Clone, Copy)]
pub(super) struct Convergence {
    tolerance: f64,
    /// The last two corrections' sizes, the older first.
    last: [Option<f64>; 2],
    /// The smallest correction that made progress ([`PROGRESS_FRACTION`]), and how many came
    /// after it.
    smallest: Option<(f64, usize)>,
}

impl Convergence {
    /// A solve converging to `tolerance` (mm).
    pub fn new(tolerance: f64) -> Self {
        Convergence { tolerance, last: [None, None], smallest: None }
    }

    /// Whether the solve ends with a correction of size `correction` (mm), the corrections
    /// before it given to earlier calls.
    pub fn ends_with(&mut self, correction: f64) -> bool {
        self.smallest = match self.smallest {
            Some((smallest, since)) if correction >= PROGRESS_FRACTION * smallest => Some((smallest, since + 1)),
            _ => Some((correction, 0)),
        };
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

    /// Whether the solve has stalled: its last [`STALLED_AFTER`] corrections did not halve the
    /// smallest one before them.
    pub fn stalled(&self) -> bool {
        self.smallest.is_some_and(|(_, since)| since >= STALLED_AFTER)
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

    /// Whether a solve with `corrections` (mm) has stalled after the last of them.
    fn stalled(corrections: &[f64]) -> bool {
        let mut rule = Convergence::new(1e-9);
        corrections.iter().for_each(|&c| {
            rule.ends_with(c);
        });
        rule.stalled()
    }

    #[test]
    fn a_cycling_solve_stalls() {
        // The 10 × 10 template past a branch's end: corrections alternating between two sizes.
        let cycle = [9.9e-2, 3.8e-1, 4.5e-2, 5.4e-1, 2.2e-2, 1.5, 3.5e-2, 1.4, 2.3e-2];
        let first_stalled = (1..=cycle.len()).find(|&n| stalled(&cycle[..n]));
        assert_eq!(first_stalled, Some(5 + STALLED_AFTER), "2.2e-2 is the last progress");
        // Holding still.
        assert!(stalled(&[1.9e-3; 1 + STALLED_AFTER]));
        assert!(!stalled(&[1.9e-3; STALLED_AFTER]));
    }

    #[test]
    fn a_converging_solve_does_not_stall() {
        // The template cell's quadratic convergence, and a linear one halving a bit faster.
        assert!(!stalled(&[4.104e-3, 1.005e-3, 2.334e-7, 2.939e-12]));
        let linear: Vec<f64> = (0..30).map(|k| 1e-3 * 0.45f64.powi(k)).collect();
        assert!((1..=linear.len()).all(|n| !stalled(&linear[..n])));
        // Slow progress resets the count: a correction that halves the smallest.
        assert!(!stalled(&[0.5, 0.2, 0.86, 0.075, 29.0, 2.9, 0.42, 0.03]));
    }

    #[test]
    fn a_contraction_after_an_overshoot_does_not_end_the_solve() {
        // The 5 × 5 sheet: 1.57e-4, then 2.12e-3 (a soft mode overshooting), then 1.09e-7; the
        // next was 6.3e-10, a hundred times the tail that 1.09e-7 alone promises (5.6e-12).
        assert_eq!(taken(&[1.57e-4, 2.12e-3, 1.09e-7]), None);
        assert_eq!(taken(&[1.57e-4, 2.12e-3, 1.09e-7, 6.3e-10]), Some(4));
    }
}
