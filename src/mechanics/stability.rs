//! Stable states, the energy barrier and the force extremes of a cell along its path.

use super::{EnergyModel, EnergyPoint, Stationary, StationaryKind, stationary_points};
use crate::numerics::minimize_sampled;

/// How finely the path is sampled, and how tightly roots, extremes and limits are refined.
///
/// # Tolerance
///
/// `tolerance` is relative: roots and extremes are located to `tolerance · β` on the path
/// parameter (rad) plus a few ε, limits to `tolerance` of their value. A minimiser locates a
/// force extreme only to about sqrt(ε) relative whatever the tolerance, while the extreme value
/// itself is accurate to a few ε. `docs/accuracy.md` measures what each setting buys.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnalysisSettings {
    /// Number of evenly spaced samples of the open path `(−β, β)`, to which the rest, ψmax,
    /// reverted and slack/taut points are added. Refinement makes the results independent of it
    /// once features of dU/ds are resolved.
    pub samples: usize,
    /// Relative refinement tolerance (see above).
    pub tolerance: f64,
}

impl AnalysisSettings {
    /// A looser tolerance: every number within 1e-9 in `docs/accuracy.md`, limits found sooner.
    pub const FAST: AnalysisSettings = AnalysisSettings { samples: 128, tolerance: 1e-9 };
    /// The study's recommendation (`docs/accuracy.md`): every number within 4e-11 of the 128-bit
    /// reference, the stability analysis well under a millisecond.
    pub const DEFAULT: AnalysisSettings = AnalysisSettings { samples: 128, tolerance: 1e-12 };
    /// Dense sampling and refinement to full double precision, for hard designs.
    pub const EXACT: AnalysisSettings = AnalysisSettings { samples: 4096, tolerance: 0.0 };
}

impl Default for AnalysisSettings {
    fn default() -> Self {
        AnalysisSettings::DEFAULT
    }
}

/// Two nodes closer than this are the same node (rad).
const NODE_MERGE_TOL: f64 = 1e-13;

/// The energy barrier between the expanded and the reverted stable state.
#[derive(Debug, Clone, PartialEq)]
pub struct Barrier {
    /// The barrier top.
    pub top: EnergyPoint,
    /// Height above the expanded state, the energy to snap from rest (N·mm).
    pub forward: f64,
    /// Height above the reverted state, the energy to snap back (N·mm).
    pub reverse: f64,
}

/// An extreme of the force dU/dL.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceExtreme {
    /// Path parameter.
    pub s: f64,
    /// Cell length there (mm).
    pub length: f64,
    /// dU/dL (N).
    pub value: f64,
}

/// What the rigid model says about a design.
#[derive(Debug, Clone, PartialEq)]
pub struct Stability {
    /// Every root of dU/ds, ascending in `s`.
    pub stationary: Vec<Stationary>,
    /// The local minima of U, ordered from the rest state along the path (descending `s`).
    pub stable_states: Vec<EnergyPoint>,
    /// The barrier between the first two stable states; `None` when the cell is monostable.
    pub barrier: Option<Barrier>,
    /// The most negative dU/dL: the peak push needed to compress the cell from rest.
    pub force_min: ForceExtreme,
    /// The most positive dU/dL: the peak pull needed to bring it back.
    pub force_max: ForceExtreme,
}

impl Stability {
    /// Whether the cell snaps between two stable states.
    pub fn is_bistable(&self) -> bool {
        self.barrier.is_some()
    }
}

/// A force extreme nearer zero than this (N) is a zero's round-off, as at a rest state where
/// the force never turns the other way: no peak push or pull.
const PEAK_FORCE_ROUND_OFF: f64 = 1e-9;

/// Whether a force extreme along the path (the most negative force, or the most positive) is a
/// peak push or pull, rather than the rest state's zero where the force never turns that way.
pub fn is_peak_force(force: f64) -> bool {
    force.abs() > PEAK_FORCE_ROUND_OFF
}

/// The sample nodes of the path for `model`: an even grid plus every special point, ascending,
/// and one more halfway from the outermost to each end of the path.
///
/// The path's ends, where the cell folds flat, are not nodes (the slope is infinite there). A
/// special point can lie beyond the grid's outermost node: the rest state at ψ = 10° (β = 45°)
/// sits 4e-3 rad from the end, past the last node 6e-3 rad from it, and with nothing beyond it
/// its minimum was read as an inflection, the expanded state lost.
pub(super) fn path_nodes(model: &EnergyModel, settings: &AnalysisSettings) -> Vec<f64> {
    let (lo, hi) = model.cell().path_bounds();
    let n = settings.samples.max(8);
    let mut nodes: Vec<f64> = (0..n).map(|i| lo + (hi - lo) * (i as f64 + 0.5) / n as f64).collect();
    let rest = model.cell().rest_s();
    nodes.extend([rest, -rest, 0.0]);
    nodes.extend(model.taut_switch_points());
    let (first, last) = nodes.iter().fold((hi, lo), |(first, last), &s| (first.min(s), last.max(s)));
    nodes.extend([0.5 * (lo + first), 0.5 * (last + hi)]);
    nodes.sort_by(f64::total_cmp);
    nodes.dedup_by(|p, q| (*p - *q).abs() <= NODE_MERGE_TOL);
    nodes
}

fn minima_descending(stationary: &[Stationary]) -> impl Iterator<Item = f64> + '_ {
    stationary.iter().rev().filter(|p| p.kind == StationaryKind::Minimum).map(|p| p.s)
}

/// Whether `model` has two stable states, without the rest of the analysis.
pub fn is_bistable(model: &EnergyModel, settings: &AnalysisSettings) -> bool {
    let tolerance = settings.tolerance * model.cell().beta();
    let stationary = stationary_points(|s| model.slope(s), &path_nodes(model, settings), tolerance);
    minima_descending(&stationary).nth(1).is_some()
}

/// The full stability analysis of `model`.
pub fn analyze(model: &EnergyModel, settings: &AnalysisSettings) -> Stability {
    let nodes = path_nodes(model, settings);
    let tolerance = settings.tolerance * model.cell().beta();
    let stationary = stationary_points(|s| model.slope(s), &nodes, tolerance);
    let stable_states: Vec<EnergyPoint> = minima_descending(&stationary).map(|s| model.at(s)).collect();

    let barrier = match stable_states.as_slice() {
        [expanded, reverted, ..] => {
            let (lo, hi) = (reverted.point.s, expanded.point.s);
            stationary
                .iter()
                .filter(|p| p.kind == StationaryKind::Maximum && lo < p.s && p.s < hi)
                .map(|p| model.at(p.s))
                .max_by(|p, q| p.energy.total_cmp(&q.energy))
                .map(|top| Barrier {
                    forward: top.energy - expanded.energy,
                    reverse: top.energy - reverted.energy,
                    top,
                })
        }
        _ => None,
    };

    // Forces between the two stable states; for a monostable cell, from its rest state to the
    // reverted point where W is back at W0.
    let cell = model.cell();
    let (window_lo, window_hi) = match (stable_states.first(), &barrier) {
        (Some(expanded), Some(_)) => (stable_states[1].point.s, expanded.point.s),
        (Some(expanded), None) => (cell.reverted_s().min(expanded.point.s), expanded.point.s),
        (None, _) => (cell.reverted_s(), cell.rest_s()),
    };
    let force_min = force_extreme(model, &nodes, (window_lo, window_hi), 1.0, tolerance);
    let force_max = force_extreme(model, &nodes, (window_lo, window_hi), -1.0, tolerance);
    Stability { stationary, stable_states, barrier, force_min, force_max }
}

/// The minimum of `sign·dU/dL` over `[lo, hi]`: the best sample node, refined by Brent's
/// minimiser between its neighbours.
fn force_extreme(model: &EnergyModel, nodes: &[f64], (lo, hi): (f64, f64), sign: f64, tolerance: f64) -> ForceExtreme {
    let mut window: Vec<f64> = vec![lo];
    window.extend(nodes.iter().copied().filter(|&s| lo < s && s < hi));
    window.push(hi);
    let objective = |s: f64| sign * model.force(s);
    let values: Vec<f64> = window.iter().map(|&s| objective(s)).collect();
    let s = minimize_sampled(objective, &window, &values, tolerance).map_or(lo, |(s, _)| s);
    let s = sharpen_extreme(model, s, (lo, hi), tolerance);
    ForceExtreme { s, length: model.cell().length_at(s), value: model.force(s) }
}

/// Step of the force-slope stencil (rad): truncation ~h⁴, rounding ~ε/h, both near 1e-13.
const FORCE_SLOPE_STEP: f64 = 1e-3;
/// Half-width of the bracket around the minimiser's result where the force's slope is solved
/// for zero (rad): many times the minimiser's sqrt(ε) location error.
const SHARPEN_BRACKET: f64 = 1e-6;

/// Locates a smooth interior force extreme beyond the minimiser's sqrt(ε): the root of dF/ds,
/// with dF/ds from a fourth-order central stencil of the analytic force. Extremes at a window end
/// or within a stencil of a slack/taut kink keep the minimiser's location.
fn sharpen_extreme(model: &EnergyModel, s: f64, (lo, hi): (f64, f64), tolerance: f64) -> f64 {
    let h = FORCE_SLOPE_STEP;
    let reach = 2.0 * h + SHARPEN_BRACKET;
    let near_kink = model.taut_switch_points().iter().any(|&k| (k - s).abs() < reach);
    if near_kink || s - reach <= lo || s + reach >= hi {
        return s;
    }
    let force_slope = |x: f64| {
        let f = |k: f64| model.force(x + k * h);
        (8.0 * (f(1.0) - f(-1.0)) - (f(2.0) - f(-2.0))) / (12.0 * h)
    };
    let (a, b) = (s - SHARPEN_BRACKET, s + SHARPEN_BRACKET);
    let (fa, fb) = (force_slope(a), force_slope(b));
    // No sign change (or a non-finite stencil at the edge of the domain): keep the minimiser's.
    if fa.is_nan() || fb.is_nan() || fa * fb > 0.0 {
        return s;
    }
    crate::numerics::find_root(force_slope, a, b, fa, fb, tolerance * model.cell().beta())
}
