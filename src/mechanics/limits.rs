//! The programmability limits: the longest and the softest band that still snaps.

use super::stability::path_nodes;
use super::{AnalysisSettings, EnergyModel, StringSet, is_bistable};
use crate::numerics::{bisect, find_root, minimize};

/// How far below the design's own value the search for a bistable rest length goes, as a
/// fraction of it; and how far up the search for a bistable modulus goes, as a factor.
const REST_LENGTH_SEARCH_FLOOR: f64 = 0.25;
const MODULUS_SEARCH_CEILING: f64 = 1e6;
/// Expansion factor of the bracket searches.
const BRACKET_STEP: f64 = 2.0;
/// Most expansion steps downwards: 2^-1100 is below the smallest double.
const MAX_BRACKET_STEPS: usize = 1100;
/// How far on either side of a fold the verdict is probed to confirm it, relative.
const FOLD_PROBE_REL: f64 = 1e-9;
/// The first stretch above 1 tried when bracketing a band's stationary stretch, and the most
/// doublings of λ − 1 (2^60 beyond any finite stress of the law's exponents).
const STRETCH_BRACKET_START: f64 = 1e-6;
const MAX_STRETCH_BRACKET_STEPS: usize = 60;
/// Absolute tolerance on that stretch (dimensionless).
const STRETCH_TOL: f64 = 1e-15;

/// The largest W_s and smallest E_s (all else fixed) for which the cell is still bistable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Longest rest length that still snaps (mm), `None` when no rest length down to a quarter
    /// of the design's makes the cell bistable.
    pub max_rest_length: Option<f64>,
    /// Softest string modulus that still snaps (MPa), `None` when even a million times the
    /// design's modulus does not make the cell bistable; exactly 0 where the creases alone hold
    /// both states, so any band snaps the cell.
    pub min_modulus: Option<f64>,
}

/// Both limits of `model`: each at a fold of the reverted well, confirmed by the verdict on
/// either side; by bisection on the verdict where no fold confirms.
///
/// Bistability is lost where a minimum and the barrier's maximum merge: dU/ds = 0 and
/// d²U/ds² = 0 together, a fold (saddle–node). Along the path, let p(s) be the value of the
/// band's parameter that makes s stationary: in closed form for the modulus (the strings' energy
/// is linear in it), by a root solve of the band's stretch for the rest length. Differentiating
/// dU/ds(s, p(s)) = 0 gives U_ss + U_sp·p' = 0, so p' = 0 exactly where U_ss = 0: the folds are
/// the extrema of p(s), found on the path's nodes and refined by Brent's method. The limit is
/// the nearest fold beyond the design's bistable value where the verdict turns; a well that
/// leaves through an end of the path has no fold, and there bisection finds the limit. Longer or
/// softer strings lie on the monostable side; strings longer than the cell's maximum width W1
/// are never taut, which bounds the rest-length search.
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
    let nodes = path_nodes(model, settings);
    let tolerance = settings.tolerance * model.cell().beta();

    let longest_taut = model.cell().max_width();
    let max_rest_length = {
        let floor = REST_LENGTH_SEARCH_FLOOR * strings.rest_length;
        let mut good = strings.rest_length.min(longest_taut);
        while good > floor && !bistable_with_rest_length(good) {
            good /= BRACKET_STEP.sqrt();
        }
        (good > floor).then(|| {
            let folds = folds(&nodes, tolerance, |s| stationary_rest_length(model, s));
            confirmed_fold(&folds, good, longest_taut, bistable_with_rest_length)
                .unwrap_or_else(|| bisect(good, longest_taut, settings.tolerance, bistable_with_rest_length))
        })
    };
    let min_modulus = if bistable_with_modulus(0.0) {
        Some(0.0)
    } else {
        let ceiling = MODULUS_SEARCH_CEILING * strings.law.modulus;
        let mut good = strings.law.modulus;
        while good < ceiling && !bistable_with_modulus(good) {
            good *= BRACKET_STEP;
        }
        (good < ceiling).then(|| {
            let folds = folds(&nodes, tolerance, |s| stationary_modulus(model, s));
            confirmed_fold(&folds, good, 0.0, bistable_with_modulus).unwrap_or_else(|| {
                let mut bad = good / BRACKET_STEP;
                // A string of no stiffness does not snap this cell (above), so this ends; the cap
                // is for safety.
                for _ in 0..MAX_BRACKET_STEPS {
                    if !bistable_with_modulus(bad) {
                        break;
                    }
                    good = bad;
                    bad /= BRACKET_STEP;
                }
                bisect(good, bad, settings.tolerance, bistable_with_modulus)
            })
        })
    };
    Limits { max_rest_length, min_modulus }
}

/// A band's share of the slope dU/dq at one point of a path with parameter q: `weight` bands
/// of `strings` at `width`, which changes at `width_rate`, and `other`, the rest of the slope
/// (the hinges', and any other band's).
pub(crate) struct BandAt<'a> {
    pub other: f64,
    pub strings: &'a StringSet,
    pub weight: f64,
    pub width: f64,
    pub width_rate: f64,
}

impl BandAt<'_> {
    /// The slope with the band's `strings` in place of its own.
    fn slope_with(&self, strings: &StringSet) -> f64 {
        self.other + self.weight * strings.energy_slope(self.width) * self.width_rate
    }

    /// The modulus E_s (MPa) that makes the point stationary: the band's slope is E_s times a
    /// function of the geometry, so E_s = −E·h/σ with h the other slope and σ the band's at its
    /// own E. `None` where no positive modulus does (a slack band, or one pulling the way the
    /// rest does).
    pub fn stationary_modulus(&self) -> Option<f64> {
        let band_slope = self.slope_with(self.strings) - self.other;
        let modulus = -self.other / band_slope * self.strings.law.modulus;
        (modulus.is_finite() && modulus > 0.0).then_some(modulus)
    }

    /// The rest length W_s (mm) that makes the point stationary: the stretch λ = W/W_s at which
    /// the band's slope balances the rest, bracketed upwards from λ = 1 and refined by Brent's
    /// method, so the smallest such stretch (the longest band). `None` where no taut band does.
    pub fn stationary_rest_length(&self) -> Option<f64> {
        let slope_at_stretch = |stretch: f64| {
            let mut variant = self.strings.clone();
            variant.rest_length = self.width / stretch;
            self.slope_with(&variant)
        };
        let slack = self.other;
        let (mut lo, mut hi) = (1.0, 1.0 + STRETCH_BRACKET_START);
        let mut f_hi = slope_at_stretch(hi);
        for _ in 0..MAX_STRETCH_BRACKET_STEPS {
            if f_hi * slack <= 0.0 || !f_hi.is_finite() {
                break;
            }
            (lo, hi) = (hi, 1.0 + (hi - 1.0) * BRACKET_STEP);
            f_hi = slope_at_stretch(hi);
        }
        if !(f_hi.is_finite() && f_hi * slack <= 0.0 && slack != 0.0) {
            return None;
        }
        let f_lo = if lo == 1.0 { slack } else { slope_at_stretch(lo) };
        let stretch = find_root(slope_at_stretch, lo, hi, f_lo, f_hi, STRETCH_TOL);
        Some(self.width / stretch)
    }
}

/// The cell's strings at `s`, the hinges the rest of the slope.
fn cell_band(model: &EnergyModel, s: f64) -> BandAt<'_> {
    let at = model.at(s);
    BandAt {
        other: at.hinge_slope,
        strings: model.strings(),
        weight: 1.0,
        width: at.point.width,
        width_rate: at.point.rate.width,
    }
}

fn stationary_modulus(model: &EnergyModel, s: f64) -> Option<f64> {
    cell_band(model, s).stationary_modulus()
}

fn stationary_rest_length(model: &EnergyModel, s: f64) -> Option<f64> {
    cell_band(model, s).stationary_rest_length()
}

/// The local extrema of the parameter `p(s)` over the path, each refined between its
/// neighbouring nodes to `tolerance` in s: the folds, where stationary points appear or vanish.
pub(crate) fn folds(nodes: &[f64], tolerance: f64, p: impl Fn(f64) -> Option<f64>) -> Vec<Fold> {
    let values: Vec<Option<f64>> = nodes.iter().map(|&s| p(s)).collect();
    let mut found = Vec::new();
    for i in 1..nodes.len().saturating_sub(1) {
        let (Some(before), Some(here), Some(after)) = (values[i - 1], values[i], values[i + 1]) else {
            continue;
        };
        let sign = if here >= before && here >= after {
            -1.0
        } else if here <= before && here <= after {
            1.0
        } else {
            continue;
        };
        let (s, refined) =
            minimize(|s| p(s).map_or(f64::INFINITY, |v| sign * v), nodes[i - 1], nodes[i + 1], tolerance);
        found.push(if refined.is_finite() && refined <= sign * here {
            Fold { s, value: sign * refined }
        } else {
            Fold { s: nodes[i], value: here }
        });
    }
    found
}

/// Where a stationary point appears or vanishes as a band's parameter changes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Fold {
    /// The point of the path (rad).
    pub s: f64,
    /// The parameter's value there (mm or MPa).
    pub value: f64,
}

/// The fold nearest `good` (bistable) on the way to `bad` at which the verdict turns: bistable a
/// relative [`FOLD_PROBE_REL`] before it, not after.
pub(crate) fn confirmed_fold(folds: &[Fold], good: f64, bad: f64, bistable: impl Fn(f64) -> bool) -> Option<f64> {
    let toward = (bad - good).signum();
    let mut ahead: Vec<f64> =
        folds.iter().map(|f| f.value).filter(|&f| (f - good) * toward > 0.0 && (bad - f) * toward > 0.0).collect();
    ahead.sort_by(|a, b| (a - good).abs().total_cmp(&(b - good).abs()));
    ahead.dedup();
    ahead
        .into_iter()
        .find(|&f| bistable(f * (1.0 - toward * FOLD_PROBE_REL)) && !bistable(f * (1.0 + toward * FOLD_PROBE_REL)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Design;

    /// At the softest band's fold, s is stationary and U_ss vanishes (by central differences of
    /// the analytic slope): the minimum and the barrier merge there. Likewise for the longest.
    #[test]
    fn each_limit_is_a_fold_of_the_energy() {
        let model = EnergyModel::of(&Design::default_design());
        let settings = AnalysisSettings::DEFAULT;
        let nodes = path_nodes(&model, &settings);
        let limits = programmability_limits(&model, &settings);
        let tolerance = settings.tolerance * model.cell().beta();
        let with = |modulus: Option<f64>, rest_length: Option<f64>| {
            let mut strings = model.strings().clone();
            strings.law.modulus = modulus.unwrap_or(strings.law.modulus);
            strings.rest_length = rest_length.unwrap_or(strings.rest_length);
            model.with_strings(strings)
        };
        let cases = [
            (limits.min_modulus.unwrap(), folds(&nodes, tolerance, |s| stationary_modulus(&model, s)), true),
            (limits.max_rest_length.unwrap(), folds(&nodes, tolerance, |s| stationary_rest_length(&model, s)), false),
        ];
        for (limit, folds, is_modulus) in cases {
            let fold = folds.iter().find(|f| f.value == limit).expect("the limit is one of the folds");
            let at_limit = if is_modulus { with(Some(limit), None) } else { with(None, Some(limit)) };
            let h = 1e-6;
            let slope = at_limit.slope(fold.s);
            let curvature = (at_limit.slope(fold.s + h) - at_limit.slope(fold.s - h)) / (2.0 * h);
            let scale = (at_limit.slope(fold.s + 0.1) - at_limit.slope(fold.s - 0.1)).abs() / 0.2;
            assert!(slope.abs() < 1e-9 * scale, "dU/ds = {slope} at the fold s = {}", fold.s);
            assert!(curvature.abs() < 1e-4 * scale, "U_ss = {curvature} (scale {scale}) at s = {}", fold.s);
            assert!(fold.s < 0.0, "the reverted well, past psi_max");
        }
    }
}
