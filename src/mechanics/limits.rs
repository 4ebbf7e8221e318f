//! The programmability limits: the longest and the softest band that still snaps.

use super::{AnalysisSettings, EnergyModel, is_bistable};

/// The tightest relative bracket a limit is bisected to, whatever the settings ask: a few ε.
const LIMIT_REL_FLOOR: f64 = 4.0 * f64::EPSILON;

/// How far below the design's own value the search for a bistable rest length goes, as a
/// fraction of it; and how far up the search for a bistable modulus goes, as a factor.
const REST_LENGTH_SEARCH_FLOOR: f64 = 0.25;
const MODULUS_SEARCH_CEILING: f64 = 1e6;
/// Expansion factor of the bracket searches.
const BRACKET_STEP: f64 = 2.0;
/// Most expansion steps downwards: 2^-1100 is below the smallest double.
const MAX_BRACKET_STEPS: usize = 1100;

/// The largest W_s and smallest E_s (all else fixed) for which the cell is still bistable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Longest rest length that still snaps (mm), `None` when no rest length down to a quarter
    /// of the design's makes the cell bistable.
    pub max_rest_length: Option<f64>,
    /// Softest string modulus that still snaps (MPa), `None` when even a million times the
    /// design's modulus does not make the cell bistable.
    pub min_modulus: Option<f64>,
}

/// Both limits of `model`, found by bisection on the bistability verdict.
///
/// Bistability is lost at a fold (saddle–node) of the reverted well, where the verdict switches;
/// longer or softer strings lie on the monostable side. Strings longer than the cell's maximum
/// width W1 are never taut, so that bounds the rest-length search.
pub fn programmability_limits(model: &EnergyModel, settings: &AnalysisSettings) -> Limits {
    let strings = model.strings();
    let bistable_with_rest_length = |rest_length: f64| {
        let mut variant = strings.clone();
        variant.rest_length = rest_length;
        is_bistable(&model.with_strings(variant), settings)
    };
    let bistable_with_modulus = |modulus: f64| {
        let mut variant = strings.clone();
        variant.law.modulus = modulus;
        is_bistable(&model.with_strings(variant), settings)
    };

    let cell = model.cell();
    let longest_taut = cell.max_width();
    let max_rest_length = {
        let floor = REST_LENGTH_SEARCH_FLOOR * strings.rest_length;
        let mut good = strings.rest_length.min(longest_taut);
        while good > floor && !bistable_with_rest_length(good) {
            good /= BRACKET_STEP.sqrt();
        }
        (good > floor).then(|| bisect(good, longest_taut, settings.tolerance, bistable_with_rest_length))
    };
    let min_modulus = {
        let ceiling = MODULUS_SEARCH_CEILING * strings.law.modulus;
        let mut good = strings.law.modulus;
        while good < ceiling && !bistable_with_modulus(good) {
            good *= BRACKET_STEP;
        }
        (good < ceiling).then(|| {
            let mut bad = good / BRACKET_STEP;
            // A string of no stiffness cannot snap the cell, so this ends; the cap is for safety.
            for _ in 0..MAX_BRACKET_STEPS {
                if !bistable_with_modulus(bad) {
                    break;
                }
                good = bad;
                bad /= BRACKET_STEP;
            }
            bisect(good, bad, settings.tolerance, bistable_with_modulus)
        })
    };
    Limits { max_rest_length, min_modulus }
}

/// The boundary between `good` (predicate true) and `bad` (false), to `tolerance` relative (at
/// least [`LIMIT_REL_FLOOR`]); returns the last value known good.
fn bisect(mut good: f64, mut bad: f64, tolerance: f64, predicate: impl Fn(f64) -> bool) -> f64 {
    while (bad - good).abs() > tolerance.max(LIMIT_REL_FLOOR) * good.abs() {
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
