//! The backtracking line search of the energy descents: a jump's landing with L held
//! ([`super::path`]) and a dead weight's landing with the force held ([`super::force_landing`]).
//!
//! A step is halved until the energy falls by Armijo's fraction of what its slope promises; a
//! full step on a Hessian shifted to positive definite is then doubled while the energy still
//! falls, since at a saddle, or just past a fold, such a step moves along the unstable mode by a
//! small fraction of what the energy allows.

use nalgebra::DVector;

/// Sufficient-decrease constant of the line search.
const ARMIJO: f64 = 1e-4;
/// Smallest line-search step, as a fraction of the Newton step, before the descent gives up.
const MIN_STEP_FRACTION: f64 = 1e-12;
/// Most doublings of a full descent step on a shifted Hessian, each taken while the energy still
/// falls. At a saddle, or just past a fold, the shifted step moves along the unstable mode by a
/// small fraction of what the energy allows: the descents crept there for up to 150 steps and
/// gave up ([`super::path::STUCK_ITERATIONS`]), and the stiff 4 × 3 sheet squeezed from 72 to
/// 70 mm in 2 or 4 increments lost its path at its fold, 70.9718 mm, both descents stuck and no
/// landing found.
/// Doubled, they land where finer loadings do. Measured (Newton iterations without and with the
/// doublings, 2026-12-24): the 10 × 10 template 3,642 and 3,418 (5.97 and 5.60 s, two runs each,
/// alternating), the 6 × 6 sheet with bands of 16 mm 5,432 and 4,615 (6.82 and 5.69 s), the
/// 4 × 3 template at K_b/K_f = 10⁷ (E_p = 10⁸ MPa, 60 increments) 2,805 and 2,204; the cell
/// 429, as before. The cell's CSV, and those of the uniform 4 × 3 template at 1000 and 10⁵ and
/// of the 10 × 10 template, are the same byte for byte, the stiff sheet's to 3e-10. The 5 × 5
/// and 6 × 6 sheets land elsewhere from their third and seventh jumps on (their later snaps are
/// one of many sequences the model allows), and the 10⁷ sheet's two jumps at 71.414 mm are one.
const ESCAPE_DOUBLINGS: usize = 20;

/// A point along a step and the energy there (N·mm).
pub(super) type Reached = (DVector<f64>, f64);

/// The point a descent moves to along its step from energy `start` (N·mm) whose slope, the
/// gradient times the step, is `slope` (N·mm): `along(t)` is the point t steps on and its
/// energy. Halved down to [`MIN_STEP_FRACTION`] until the energy falls enough (`None` past it);
/// a full step taken on a `shifted` Hessian is doubled while the energy falls.
pub(super) fn backtrack(along: impl Fn(f64) -> Reached, start: f64, slope: f64, shifted: bool) -> Option<Reached> {
    let mut fraction = 1.0;
    loop {
        let (trial, reached) = along(fraction);
        if reached <= start + ARMIJO * fraction * slope {
            return Some(if fraction == 1.0 && shifted {
                doubled_while_falling(along, 1.0, (trial, reached))
            } else {
                (trial, reached)
            });
        }
        fraction *= 0.5;
        if fraction < MIN_STEP_FRACTION {
            return None;
        }
    }
}

/// From `reached`, the point `multiple` steps on and its energy, the move doubled while the
/// energy still falls, at most [`ESCAPE_DOUBLINGS`] times (`along` as for [`backtrack`]): the
/// farthest such point and its energy. A longer move counts only where its energy is a number,
/// and lower.
pub(super) fn doubled_while_falling(along: impl Fn(f64) -> Reached, mut multiple: f64, reached: Reached) -> Reached {
    let (mut best, mut lowest) = reached;
    for _ in 0..ESCAPE_DOUBLINGS {
        multiple *= 2.0;
        let (longer, energy) = along(multiple);
        if energy.is_nan() || energy >= lowest {
            break;
        }
        (best, lowest) = (longer, energy);
    }
    (best, lowest)
}
