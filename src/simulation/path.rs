//! Displacement control on L: the cell is pinned as in the paper's Fig. 4A and the distance
//! between the ends of creases X and Y is prescribed, increment by increment. Under displacement
//! control the equilibrium stays stable through the snap-through, where the force changes sign,
//! so Newton's method follows the whole path.
//!
//! Soft panels can give the path limit points in L (the branch ends) or bifurcations (it turns
//! unstable). A real cell jumps there, at a fixed L, to a stable state of less energy;
//! [`PathFollower::settle`] finds where it lands by descending the energy, and
//! [`PathFollower::leave_unstable`] pushes an unstable state along each of its unstable modes
//! first; the descents of one jump run side by side ([`PathFollower::settle_each`]). Newton's
//! method alone could land on another branch without a word: a step counts only
//! where the energy changed by the force's work ([`BRANCH_WORK_FRACTION`], and tighter where the
//! state landed far from the tangent's prediction: [`OFF_PREDICTION_WORK_FRACTION`]), and a step
//! the stiffness foretells a fold in is halved before it is solved ([`PathFollower::fold_ahead`]),
//! and a step from a stable state to an unstable one is bisected, so that the branch is followed
//! to where it ends or turns unstable and every jump is found and reported there.
//!
//! Boundary conditions: the far end of X is fixed; the far end of Y moves along the line through
//! it (its y and z are fixed, its x is driven); O stays in the symmetry plane y = 0. That removes
//! the six rigid motions and nothing else. A sheet is held the same way at its first column and
//! pressed as between two plates: every other X end of its last row is held in x, every other Y
//! end of its first row driven in x with the first ([`Supports::press`]).

use super::convergence::Convergence;
use super::line_search::{backtrack, doubled_while_falling};
use super::linear_solver::ReducedSystem;
use super::model::{Assembled, BarHingeModel, coordinates_of, positions_of};
use super::pieces::{BISECT_FROM_PIECES, Pieces};
use crate::pattern::{CellVertex, Crease, Tessellation};
use nalgebra::{DVector, Vector3};
use rayon::prelude::*;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

/// Newton iterations allowed in one (sub)increment before it is halved.
const MAX_NEWTON_ITERATIONS: usize = 25;
/// Newton iterations allowed where the pieces bisect towards a branch's end above the finest
/// ([`Pieces::bisecting`]): a failure there only narrows the bracket, and the finest pieces
/// still try their lengths with [`MAX_NEWTON_ITERATIONS`]. Traced on six sheet scenes (the
/// stiff 4 × 3 sheet, the uniform template at 4 × 3 with K_b/K_f = 1000 and 10⁵ and at 10 × 10
/// with 100, the 5 × 5 and 6 × 6 sheets with bands of 16 mm): the slowest of 101 solves reached
/// while bisecting took 12 iterations, and 108 of 112 failed ones ran to 25. The cap takes up
/// to 7.7 % of their iterations (10 × 10: 1,980 → 1,930; 4 × 3 at 10⁵: 1,826 → 1,686; 6 × 6:
/// 6,370 → 5,937) and leaves every CSV the same byte for byte.
const BISECTING_NEWTON_ITERATIONS: usize = 15;
/// Times an increment may be halved before the solver gives up.
const MAX_HALVINGS: u32 = 12;
/// A Newton correction below this (mm) leaves the next iteration the same factor, on a sparse
/// system: so close to the equilibrium the stiffness hardly changes, and the solve converges
/// on almost as fast for a fraction of the cost. Measured on the uniform template at 10 × 10
/// cells, K_b/K_f = 100, 120 increments, before steps were checked against the work
/// ([`BRANCH_WORK_FRACTION`]): 112 of 1,049 iterations reuse a factor, and the loading
/// takes as many iterations as without reuse, to the same energies and forces; from 1e-4 mm it
/// takes more. A dense system (a cell) factors in less time than it assembles, and always
/// refactors.
const REUSE_FACTOR_BELOW: f64 = 1e-5;
/// A step's equilibrium lies on the branch it started from only when the energy changed by the
/// work of the force over the step (trapezoidal rule) to within this fraction of the largest
/// work the force could do over it, the step times the larger of its forces. Newton's method
/// converges to whichever equilibrium its prediction is near: past a branch's end, or near it,
/// that can be another branch's, and the sheet would have jumped without a report. Such a step
/// is halved, so that the branch is followed to its end and the jump found there. On one branch
/// the rule's error shrinks as the step's cube and the allowance as the step, so the fraction
/// only needs to clear the coarsest increments' error; at the smallest step any mismatch is a
/// jump. Set against the work itself, which vanishes where the force changes sign, the cell's
/// snap-through was halved twice on one branch (43 more Newton iterations on the template's
/// loading), where the force goes from −1.94 to 4.37 N in one increment.
const BRANCH_WORK_FRACTION: f64 = 0.5;
/// The tighter allowance, against the same largest work, of a step whose Newton correction took
/// the state farther from the tangent's prediction than the prediction moved it (in the largest
/// free coordinate's change, or the step's length where the prediction moves less): a state that
/// lands that far off may be another branch's. On the uniform template at 10 × 10 cells,
/// K_b/K_f = 100, 120 increments, four steps onto other branches passed the looser allowance and
/// hid four of the six jumps the loading reports with this one (as 480 increments do): their
/// energies missed the work by 0.11 to 0.39 of the largest work, and they landed 1.4 to 5.5 times
/// farther off the prediction than it moved. On one branch the cell's snap-through misses the
/// work by 0.23 of it but lands at 0.14 of the prediction's motion, and steps that land as far
/// off as the prediction moved miss by at most 0.027 (the uniform 4 × 3 template at
/// K_b/K_f = 1000, where a row's cells revert one by one).
const OFF_PREDICTION_WORK_FRACTION: f64 = 0.05;
/// Below this (N·mm) a mismatch of energy and work is no jump: a stress-free rest state's
/// energy is exactly zero, and a step of round-off from it changes the energy by round-off.
const BRANCH_ENERGY_FLOOR: f64 = 1e-9;
/// The largest force (N) on a free coordinate of a rest state that counts as balanced: a
/// micronewton, far below any band's pull. A converged state is balanced whatever its residual
/// ([`Equilibrium::balanced`]).
const BALANCED_FORCE: f64 = 1e-6;
/// Descent steps allowed when the cell settles after a jump. Soft sheets of many cells crawl
/// down their energy: among random scenes, an 11 × 6 sheet at K_b/K_f = 33 (bands of 6.3 MPa,
/// its cells resting at ψ = 20.1°) took up to 681 steps over its loading and a 3 × 18 sheet of
/// the same cells 1,134. With 500 allowed the 11 × 6 one lost its path at 261.60 mm, every
/// descent there stopped at the cap (`a_soft_sheets_descents_land_where_they_need_more_than_500_steps`).
/// The eight scenes of docs/sheet-solver.md's tables stop no descent at 500, and their CSVs and
/// Newton iterations are the same with either cap.
pub(super) const MAX_SETTLE_ITERATIONS: usize = 2000;
/// A descent has stuck at a saddle once this many steps in a row, each on a shifted Hessian,
/// lowered the energy by less than [`STUCK_DECREASE`] of itself: it gives up, and the jump is
/// sought from the rigid sheet or along the unstable modes. Measured on the 10 × 10 template,
/// the 5 × 5 and 6 × 6 sheets with bands of 16 mm, the uniform 4 × 3 template at K_b/K_f = 1000
/// and 10⁵, the stiff 4 × 3 sheet (K_b/K_f = 10⁸, E_p = 10⁹ MPa; 120 increments, and 6 from 72
/// to 70 mm) and the 4 × 3 template at K_b/K_f = 10⁷, E_p = 10⁸ MPa in 60 increments: the
/// descents that land crept so for at most 68 steps in a row (the 6 × 6 sheet); the four that
/// ran to [`MAX_SETTLE_ITERATIONS`] and failed, from where a stiff sheet's branch ended at its
/// branch point, crept for 305 to 499, leaving the saddle by a factor of about 1.0035 in the
/// gradient a step (on the 10⁷ loading the ladder's foot, 1e-8 of the largest diagonal entry,
/// is 5.6 N/mm, and that growth puts the negative eigenvalue near 0.02 N/mm). Giving up there
/// leaves every CSV the same byte for byte, and the stiff sheet's loading takes 1,589 Newton
/// iterations instead of 1,934, the 10⁷ one 3,142 instead of 4,152. A foot set by the negative
/// eigenvalue would leave such saddles sooner, but changes where other descents land.
pub(super) const STUCK_ITERATIONS: usize = 150;
/// See [`STUCK_ITERATIONS`]: a decrease this small of the energy, relative to it.
pub(super) const STUCK_DECREASE: f64 = 1e-10;
/// First diagonal shift of an indefinite Hessian, relative to its largest diagonal entry.
pub(super) const SHIFT_START: f64 = 1e-8;
/// Most tenfold shifts tried: from 1e-8 of the diagonal to 1e22 of it, past any finite Hessian.
pub(super) const MAX_SHIFTS: usize = 30;
/// A promised energy decrease below this fraction of the energy is round-off to the line search
/// (the energy sums thousands of terms, each to about 1e-16 of itself).
pub(super) const ENERGY_ROUND_OFF: f64 = 1e-12;

/// Whether `energy` lies below `than` (N·mm) by more than their round-off
/// ([`ENERGY_ROUND_OFF`]): two descents that land on one state reach energies that differ in
/// their last bits (by up to 1.4e-15 of them on the 10 × 10 template), either way.
pub(super) fn lower_beyond_round_off(energy: f64, than: f64) -> bool {
    energy < than - ENERGY_ROUND_OFF * energy.abs().max(than.abs())
}

/// How far (mm, over the free coordinates' unit mode) an unstable state is pushed along its most
/// unstable mode before it settles.
pub(super) const UNSTABLE_MODE_KICK: f64 = 1e-2;
/// Most unstable modes an unstable state is left along: each costs two descents.
const MAX_UNSTABLE_MODES: usize = 8;
/// How many times farther than the last the descent of [`PathFollower::land_from_beyond`] is
/// held past a branch's end at each try, from the smallest step, and the tries: the fourth is
/// 4,096 smallest steps, an increment where it was halved [`MAX_HALVINGS`] times. The cell of
/// `a_cell_jumps_where_its_fold_is_too_flat_to_leave` lands from 8 smallest steps beyond.
const BEYOND_GROWTH: f64 = 8.0;
const BEYOND_TRIES: usize = 4;
/// Saddles a descent may leave along their lowest mode ([`PathFollower::off_saddle`]) before
/// it gives up. There the gradient vanishes, and a step on the Hessian shifted to positive
/// definite has no part along the negative eigenvalue's mode: found among random scenes, a
/// 3 × 1 sheet's descents sat for 150 steps each, 0.53 N/mm shifted, on a saddle 929 N·mm below
/// where its branch ended, each step 7e-8 mm, and the run stopped with the path lost.
pub(super) const MAX_SADDLE_ESCAPES: usize = 4;

/// Equilibria the predictors extrapolate from: two, for the tangent's bend ([`bend`]) and the
/// fallback secant. Measured on the uniform template at 10 × 10 cells, K_b/K_f = 100, 120
/// increments, before steps were checked against the work ([`BRANCH_WORK_FRACTION`]): the
/// tangent alone took 2,757 Newton iterations and lost the path three times; the tangent, then
/// the secant where it fails, 1,049 and never; the secant first, 1,270; a parabola through three
/// first, 3,480 (the rows' partings are kinks in the path). On the cell the tangent alone is the
/// fastest, and the fallback leaves its loading as it was.
const TRAIL_LENGTH: usize = 2;

/// The secant through the equilibria `older` and `newer` (each with its length, mm), at `length`.
fn secant([(before, older), (at, newer)]: [&(f64, DVector<f64>); 2], length: f64) -> DVector<f64> {
    newer + (newer - older) * ((length - at) / (at - before))
}

/// Where the last equilibrium may lie off the tangent's line through the next, as a fraction of
/// the tangent's move back to it (or of the step, where larger), for [`bend`] to take the
/// difference for curvature: farther off, the path bends too sharply for a parabola, as it does
/// next to a branch point or a kink (a row parting, a jump). Measured (Newton iterations, below):
/// at 1 and at 0.1 the 32 × 32 sheet took 594 and 580, but Newton's method converged past the
/// stiff 4 × 3 sheet's branch point at 70.97 mm, where the tangent's fails, and the sheet
/// reported its jump at 70.76 mm instead, as it already does at 0.05; at 0.01 it took 759. So
/// the margin is less than two: the branch-point test
/// (`at_a_stiff_sheets_branch_point_the_sheet_leaves_along_its_lowest_modes`) guards it. The
/// branch ends there at a fold (`the_stiff_sheets_branch_ends_at_a_fold`): the states Newton's
/// method reached past it are another branch's, reached without a jump. Those figures predate
/// the fold check ([`PathFollower::fold_ahead`]); with it, 0.1 and 1 keep the stiff sheet's fold
/// but move the later snaps of the 4 × 3 template at K_b/K_f = 10⁷, and leave the 10 × 10
/// template's iterations as they are (docs/sheet-solver.md, "a looser bend").
const MAX_BEND_FRACTION: f64 = 0.03;

/// The tangent prediction's second-order term for a step of `step` (mm of the driven ends) from
/// an equilibrium, on its free coordinates: the parabola with the tangent there that passes
/// through the equilibrium before it, reached by a step of `step_back`, which lies `off` the
/// tangent's line, `linear_back` being the tangent's own move over that step. `None` where `off`
/// is larger than [`MAX_BEND_FRACTION`] of that move.
///
/// The path's curvature is what Newton's method otherwise spends its corrections on: on a
/// sheet, each correction along the soft modes stretches the stiff panel bars, and the next
/// undoes that. Measured with `morphcut simulate` and `examples/simulation_scale.rs` (Newton
/// iterations without and with the bend, 2026-12-24): the 32 × 32 sheet without strings over
/// 120 increments 826 and 658; the template cell 428 and 420; the uniform 4 × 3 template at
/// K_b/K_f = 1000 1,025 and 995, at 10⁵ 1,148 and 1,119, at 10⁷ (E_p = 10⁸ MPa, 60 increments)
/// 3,142 and 2,842; the 5 × 5 and 6 × 6 sheets with bands of 16 mm 2,316 and 2,314, 5,574 and
/// 5,509; the stiff 4 × 3 sheet 1,589 and 1,565; the uniform template at 10 × 10 3,655 and
/// 3,625. Their CSVs are the same number for number, or to 2e-7 of the largest (the cell, the
/// stiff sheet), except at 10⁷, whose rows part in another of the patterns of equal energy
/// after its third jump.
fn bend(off: &DVector<f64>, linear_back: &DVector<f64>, step_back: f64, step: f64) -> Option<DVector<f64>> {
    let on_one_curve = off.amax() <= MAX_BEND_FRACTION * linear_back.amax().max(step_back.abs());
    (on_one_curve && step_back != 0.0).then(|| off * (step / step_back).powi(2))
}

/// Inverse iterations for the free stiffness's eigenvalue nearest zero at each tangent, from the
/// mode of the tangent before: the iteration goes on along the path, where the mode changes
/// little from one equilibrium to the next. Measured (Newton iterations of the template cell's
/// loading, whose stiffness dips near 17.9 mm without vanishing): 423, 429, 482 and 517 with 1
/// to 4 iterations, against 420 without the fold check, the closer estimates of the dip
/// foretelling folds that are not there; the stiff 4 × 3 sheet finds its fold with any of them
/// in each of 50, 90, 110, 150, 170 and 300 increments.
const NEAREST_EIGENVALUE_ITERATIONS: usize = 2;

/// The eigenvalue nearest zero (N/mm) of the matrix `factor` factors, and its unit mode: inverse
/// iteration from `start`, the Rayleigh quotient of the inverse.
fn nearest_eigenpair(factor: &super::linear_solver::Factor, start: &DVector<f64>) -> Option<(f64, DVector<f64>)> {
    let mut mode = start.normalize();
    let mut eigenvalue = f64::NAN;
    for _ in 0..NEAREST_EIGENVALUE_ITERATIONS {
        let image = factor.solve(&mode)?;
        eigenvalue = 1.0 / mode.dot(&image);
        mode = image.normalize();
    }
    (eigenvalue.is_finite() && mode.iter().all(|v| v.is_finite())).then_some((eigenvalue, mode))
}

/// What a descent on another thread shares with the thread that waits for it.
#[derive(Debug)]
pub struct DescentWatch {
    /// Set once its landing is no longer wanted: the descent then gives up.
    pub stop: AtomicBool,
    /// The energy it has descended to (N·mm), as [`f64::to_bits`]; NaN before its first step.
    energy: AtomicU64,
}

impl DescentWatch {
    /// A watch on a descent that has not started.
    pub fn new() -> DescentWatch {
        DescentWatch { stop: AtomicBool::new(false), energy: AtomicU64::new(f64::NAN.to_bits()) }
    }

    /// The energy the descent has reached (N·mm): it only falls from there. NaN before its first
    /// step.
    pub fn energy(&self) -> f64 {
        f64::from_bits(self.energy.load(Ordering::Relaxed))
    }
}

/// Equilibria whose tangents are kept: a step's two ends.
const TANGENTS_KEPT: usize = 2;

/// How long one Newton solve may go on: at most `iterations`, and whether it gives up once it
/// stalls ([`Convergence::stalled`]).
#[derive(Debug, Clone, Copy)]
struct Budget {
    iterations: usize,
    on_stall: OnStall,
}

/// What a Newton solve does once it stalls. A solve in pieces that can still be halved gives
/// up, and the step is halved at once instead of after the cap; one in the finest pieces goes
/// on, since its failure ends the branch.
///
/// Giving up saves the iterations of solves that were going to fail, and it finds folds that a
/// long step used to cross: a stalled solve that would have converged in the end sometimes did
/// so on another branch, within the allowance of the work check ([`BRANCH_WORK_FRACTION`]).
/// Measured against running every solve to its cap (Newton iterations and jumps, 120
/// increments unless named):
/// - the uniform 4 × 3 template at K_b/K_f = 1000 and 10⁵: 1,463 → 1,025 and 1,686 → 1,148,
///   the CSVs the same byte for byte; the 5 × 5 sheet with bands of 16 mm 3,141 → 2,316, the
///   same;
/// - the 10 × 10 template: 3,866 → 3,655, and the seventh jump that 480 increments find
///   (L = 223.50 mm, 0.22 N·mm released, the nodes moving up to 3.9 mm, the branch's lowest
///   eigenvalue 4.3e-6 N/mm where it ends); 480 increments report the same seven lengths;
/// - the stiff 4 × 3 sheet (K_b/K_f = 10⁸, E_p = 10⁹ MPa): 1,994 → 1,934, its first jump at the
///   rows' branch point, 70.97 mm (the lowest eigenvalue 0.014 N/mm where the branch ends),
///   instead of 70.76 mm, where the branch had turned unstable; in 6 increments from
///   72 to 70 mm, 1,430 → 2,951, four folds found at their lengths instead of two jumps at the
///   ends of increments;
/// - the 4 × 3 template at K_b/K_f = 10⁷, E_p = 10⁸ MPa in 60 increments: 773 → 4,152, and
///   the first jumps of 480 increments (71.41 and 70.76 mm), after which it follows a branch
///   whose panels hold up to 2.9e5 N·mm, as 480 increments do;
/// - the 6 × 6 sheet with bands of 16 mm: 6,878 → 5,574, 12 jumps instead of 9 (its later
///   snaps, like every pre-tensioned sheet's, are one of many sequences the model allows);
/// - the first 10 increments of `examples/simulation_scale.rs`: 742 → 621 on the 12 × 64
///   sheet, 101 → 71 on the 32 × 32 one;
/// - the template cell: 428, as before.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum OnStall {
    GiveUp,
    GoOn,
}

/// The path's tangent at one equilibrium: how far its free coordinates move (mm) per mm the
/// driven ends move, −K_ff⁻¹ K_fd 1.
#[derive(Clone)]
struct Tangent {
    /// The equilibrium's coordinates (mm), flat: which one it is.
    coordinates: DVector<f64>,
    free_motion: DVector<f64>,
    /// The eigenvalue of the free stiffness nearest zero (N/mm), estimated
    /// ([`nearest_eigenpair`]), and its mode, unit: where it heads for zero, a fold is ahead
    /// ([`PathFollower::fold_ahead`]). `None` where the estimate is not finite.
    nearest: Option<(f64, DVector<f64>)>,
}

/// A converged equilibrium, or the rest state, which need not be one.
pub struct Equilibrium {
    /// Node coordinates (mm), flat.
    pub coordinates: DVector<f64>,
    /// Energies, gradient and Hessian there; reached by Newton's method, the gradient and
    /// Hessian those of the state its last correction was solved from, the gradient carried
    /// across that correction ([`PathFollower::newton`]).
    pub assembled: Assembled,
    /// Whether it is stable under the displacement control: the Hessian in the free
    /// coordinates is positive definite.
    pub stable: bool,
    /// Whether it is in balance: reached by Newton's method, or a rest state with no force on a
    /// free coordinate above [`BALANCED_FORCE`]. An assembly's residual at a converged state is
    /// round-off, but on stiff panels that exceeds any fixed force (2.6e-6 N in the middle of a
    /// 4 × 3 sheet's loading at K_b/K_f = 10⁷), so a converged state is never tested against one.
    pub balanced: bool,
}

impl Equilibrium {
    /// Total energy (N·mm).
    pub fn energy(&self) -> f64 {
        self.assembled.energies.total()
    }

    /// Node positions (mm).
    pub fn positions(&self) -> Vec<Vector3<f64>> {
        positions_of(&self.coordinates)
    }
}

/// Why an increment could not be solved.
#[derive(Debug, Clone, PartialEq)]
pub struct NoConvergence {
    /// The cell length L the solver was driving towards (mm).
    pub length: f64,
    /// The smallest step it tried (mm).
    pub smallest_step: f64,
}

/// Where [`PathFollower::follow`] got to.
pub enum Followed {
    /// The equilibrium at the length asked for.
    Reached(Equilibrium),
    /// The branch ends (or Newton's method loses it) between the equilibrium `last` and the
    /// length `failed_at` (mm), which even the smallest step, `smallest_step` (mm), could not
    /// reach.
    Ended {
        /// The last equilibrium reached on the branch.
        last: Equilibrium,
        /// The length the smallest step failed to reach (mm).
        failed_at: f64,
        /// That step (mm).
        smallest_step: f64,
    },
    /// The path turns unstable (a bifurcation) at this equilibrium, its first unstable state,
    /// within the smallest step of the stable one before it.
    TurnedUnstable(Equilibrium),
}

/// What [`PathFollower::follow_past`] does where a stable path turns unstable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum WhereUnstable {
    /// Go on along the unstable branch, as the loading of a model without jumps does.
    GoOn,
    /// Stop at the branch's first unstable state, located by bisection, where the cell leaves it.
    Stop,
}

/// Fig. 4A's supports on a model's coordinates.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Supports {
    /// The coordinates neither fixed nor driven.
    pub free: Vec<usize>,
    /// The driven coordinates, which L moves together, each with its x at rest less the first's:
    /// x of Y's far end first, then, on a pressed sheet, the other Y ends of its first row.
    pub driven: Vec<(usize, f64)>,
    /// The first driven coordinate at L = 0: x of X's end, so that x_Y = origin − L.
    pub origin: f64,
}

impl Supports {
    /// Fig. 4A's supports of `model`'s mesh alone, with one driven end: the six constraints that
    /// remove the rigid motions, as [`Supports::press`] holds a cell (the tests' check of them).
    #[cfg(test)]
    pub fn corners(model: &BarHingeModel) -> Supports {
        Supports::held(model, false)
    }

    /// Fig. 4A's supports of `model`'s mesh, and a sheet pressed between two plates across its
    /// width. On a sheet of rows × columns cells, the fixed end is the far end of X in the last
    /// row's first cell, the driven one the far end of Y in the first row's first cell, and the
    /// O held in y = 0 is the first cell's: the same six constraints as on a cell, on the line the
    /// sheet's length runs along (X − Y is horizontal in every row). The X ends of its last
    /// row's other cells are held in x, the Y ends of its first row's other cells driven in x
    /// with the first. On one cell, the corners alone.
    pub fn press(model: &BarHingeModel) -> Supports {
        Supports::held(model, true)
    }

    fn held(model: &BarHingeModel, press: bool) -> Supports {
        let pattern = &model.mesh().pattern;
        let [rows, columns] = pattern.shape;
        let vertex = |cell: usize, vertex: CellVertex| {
            pattern.cell_vertices[cell][CellVertex::ALL.iter().position(|v| *v == vertex).expect("one of the nine")]
        };
        let origin_node = vertex(0, CellVertex::Origin);
        let x_node = fixed_node(pattern);
        let y_node = vertex(0, CellVertex::End(Crease::Y));
        let (x_end, y_end) = (3 * x_node, 3 * y_node);
        let mut fixed = vec![x_end, x_end + 1, x_end + 2, y_end + 1, y_end + 2, 3 * origin_node + 1];
        let mut driven = vec![y_end];
        if press {
            fixed.extend((1..columns).map(|j| 3 * vertex((rows - 1) * columns + j, CellVertex::End(Crease::X))));
            driven.extend((1..columns).map(|j| 3 * vertex(j, CellVertex::End(Crease::Y))));
        }
        let rest = model.rest_positions();
        let free =
            (0..3 * model.mesh().node_count).filter(|dof| !fixed.contains(dof) && !driven.contains(dof)).collect();
        let driven = driven.iter().map(|&dof| (dof, rest[dof / 3].x - rest[y_node].x)).collect();
        Supports { free, driven, origin: rest[x_node].x }
    }

    /// The rest state of `model`, stable when its Hessian on `system`'s coordinates is positive
    /// definite.
    pub fn rest(model: &BarHingeModel, system: &ReducedSystem) -> Equilibrium {
        let coordinates = coordinates_of(model.rest_positions());
        let assembled = model.assemble(&positions_of(&coordinates));
        let stable = system.is_positive_definite(&assembled.hessian);
        let balanced = system.free().iter().all(|&dof| assembled.gradient[dof].abs() <= BALANCED_FORCE);
        Equilibrium { coordinates, assembled, stable, balanced }
    }
}

/// The node held fixed in x, y and z: the far end of X in the last row's first cell.
pub(super) fn fixed_node(pattern: &Tessellation) -> usize {
    let [rows, columns] = pattern.shape;
    let end = CellVertex::ALL.iter().position(|v| *v == CellVertex::End(Crease::X)).expect("one of the nine");
    pattern.cell_vertices[(rows - 1) * columns][end]
}

/// Adds `delta` to the coordinates `dofs` of `coordinates`.
pub(super) fn add_at(coordinates: &mut DVector<f64>, dofs: &[usize], delta: &DVector<f64>) {
    for (&dof, d) in dofs.iter().zip(delta.iter()) {
        coordinates[dof] += d;
    }
}

/// The displacement-controlled solver of one model.
pub struct PathFollower<'a> {
    model: &'a BarHingeModel,
    /// The free coordinates' system.
    system: ReducedSystem,
    /// The driven coordinates and their offsets (see [`Supports::driven`]).
    driven: Vec<(usize, f64)>,
    /// The first driven coordinate at L = 0: x of X's end, so that x_Y = origin − L.
    origin: f64,
    tolerance: f64,
    /// The last [`TRAIL_LENGTH`] equilibria [`PathFollower::advance`] reached, older first, each
    /// with its length (mm), at distinct lengths: the fallback predictor's.
    trail: Vec<(f64, DVector<f64>)>,
    /// The tangents of the last [`TANGENTS_KEPT`] equilibria asked for, the newest last: a
    /// step's check and the next step's predictor need the same ones.
    tangents: Vec<Tangent>,
    /// Newton iterations since construction (for cost reports).
    pub newton_iterations: usize,
    /// Steps halved since construction.
    pub halvings: usize,
    /// Steps not solved since construction, a fold foretold in them ([`PathFollower::fold_ahead`]).
    pub folds_foretold: usize,
    /// Set by another thread once this follower's descent is no longer wanted
    /// ([`PathFollower::watched_fork`]), and told the energy its descent reached.
    watch: Option<Arc<DescentWatch>>,
}

impl<'a> PathFollower<'a> {
    /// A solver for `model` converging to `tolerance` (mm), as [`Convergence`] tells.
    pub fn new(model: &'a BarHingeModel, tolerance: f64) -> Self {
        let Supports { free, driven, origin } = Supports::press(model);
        let system = ReducedSystem::new(model.pattern(), Some(model.rest_positions()), free);
        PathFollower {
            model,
            system,
            driven,
            origin,
            tolerance,
            trail: Vec::new(),
            tangents: Vec::new(),
            newton_iterations: 0,
            halvings: 0,
            folds_foretold: 0,
            watch: None,
        }
    }

    /// A follower on the same model, supports and tolerance with a system of its own
    /// ([`ReducedSystem::fork`]) and nothing reached yet: for a descent run beside this one's.
    fn fork(&self) -> PathFollower<'a> {
        PathFollower {
            model: self.model,
            system: self.system.fork(),
            driven: self.driven.clone(),
            origin: self.origin,
            tolerance: self.tolerance,
            trail: Vec::new(),
            tangents: Vec::new(),
            newton_iterations: 0,
            halvings: 0,
            folds_foretold: 0,
            watch: None,
        }
    }

    /// A fork ([`PathFollower::fork`]) for a descent on a thread of its own, which tells `watch`
    /// the energy it reaches and gives up once told to stop.
    pub fn watched_fork(&self, watch: Arc<DescentWatch>) -> PathFollower<'a> {
        PathFollower { watch: Some(watch), ..self.fork() }
    }

    /// Where this follower stands, to go back to: what its predictors extrapolate from, and its
    /// counts of work. From there it follows the path as it did, state for state: its system
    /// keeps no factor, and factors again what it needs, to the same numbers.
    pub fn bookmark(&self) -> PathFollower<'a> {
        PathFollower {
            trail: self.trail.clone(),
            tangents: self.tangents.clone(),
            newton_iterations: self.newton_iterations,
            halvings: self.halvings,
            folds_foretold: self.folds_foretold,
            ..self.fork()
        }
    }

    /// The rest state.
    pub fn rest(&self) -> Equilibrium {
        Supports::rest(self.model, &self.system)
    }

    fn free(&self) -> &[usize] {
        self.system.free()
    }

    /// The cell length L of a state (mm).
    pub fn length(&self, state: &Equilibrium) -> f64 {
        self.origin - state.coordinates[self.driven[0].0]
    }

    /// The largest force (N) on a free coordinate of `state`: zero at an equilibrium.
    pub fn out_of_balance(&self, state: &Equilibrium) -> f64 {
        self.free().iter().map(|&dof| state.assembled.gradient[dof].abs()).fold(0.0, f64::max)
    }

    /// The reaction force dU/dL (N) at an equilibrium: on a pressed sheet, the sum over its
    /// driven ends.
    pub fn force(&self, state: &Equilibrium) -> f64 {
        -self.driven.iter().map(|&(dof, _)| state.assembled.gradient[dof]).sum::<f64>()
    }

    /// The equilibrium at cell length `length`, from `state`, on the branch of `state` wherever
    /// it goes, unstable states included; an increment that fails is halved ([`Pieces`]).
    pub fn advance(&mut self, state: Equilibrium, length: f64) -> Result<Equilibrium, NoConvergence> {
        match self.follow_past(state, length, WhereUnstable::GoOn) {
            Followed::Reached(next) => Ok(next),
            Followed::Ended { failed_at, smallest_step, .. } => Err(NoConvergence { length: failed_at, smallest_step }),
            Followed::TurnedUnstable(_) => unreachable!("the path goes on where it turns unstable"),
        }
    }

    /// [`PathFollower::advance`], stopping where the cell would jump: where the branch ends on
    /// the way, at the last equilibrium reached on it, and where a stable branch turns unstable,
    /// at its first unstable state, each located to the smallest step.
    pub fn follow(&mut self, state: Equilibrium, length: f64) -> Followed {
        self.follow_past(state, length, WhereUnstable::Stop)
    }

    fn follow_past(&mut self, state: Equilibrium, length: f64, where_unstable: WhereUnstable) -> Followed {
        let start = self.length(&state);
        // The trail predicts only from where it ends.
        if self.trail.last().is_none_or(|(_, end)| *end != state.coordinates) {
            self.trail.clear();
        }
        let mut current = state;
        let span = (length - start).abs();
        let mut pieces = Pieces::new(Pieces::finest(span, self.tolerance, MAX_HALVINGS));
        while let Some(target) = pieces.next_end(start, length) {
            let retry_on_secant = pieces.count() < BISECT_FROM_PIECES;
            let iterations = if pieces.bisecting() { BISECTING_NEWTON_ITERATIONS } else { MAX_NEWTON_ITERATIONS };
            let on_stall = if pieces.are_finest() { OnStall::GoOn } else { OnStall::GiveUp };
            // Above the finest pieces, a step the stiffness foretells a fold in is halved unsolved.
            let solved = if !pieces.are_finest() && self.fold_ahead(&current, target) {
                self.folds_foretold += 1;
                None
            } else {
                self.solve_at(&current, target, retry_on_secant, Budget { iterations, on_stall })
            };
            match solved.filter(|next| self.on_one_branch(&current, next)) {
                Some(next)
                    if where_unstable == WhereUnstable::Stop && current.balanced && current.stable && !next.stable =>
                {
                    if !pieces.turned_unstable() {
                        self.halvings += pieces.halvings();
                        return Followed::TurnedUnstable(next);
                    }
                }
                Some(next) => {
                    self.extend_trail(target, &next.coordinates);
                    current = next;
                    pieces.reached();
                }
                None if pieces.failed() => {}
                None => {
                    self.halvings += pieces.halvings();
                    let smallest_step = pieces.step(span);
                    return Followed::Ended { last: current, failed_at: target, smallest_step };
                }
            }
        }
        self.halvings += pieces.halvings();
        Followed::Reached(current)
    }

    /// Whether the equilibrium `next` lies on the branch of `from`, by its energy: it must have
    /// changed by the work of the force over the step (trapezoidal rule) to within
    /// [`BRANCH_WORK_FRACTION`] of the largest work the force could do over it, and to within
    /// [`OFF_PREDICTION_WORK_FRACTION`] where Newton's method took the state farther from the
    /// tangent's prediction than the prediction moved it. The energies' round-off is allowed
    /// for. From a state out of balance (a pre-tensioned sheet's rest state) there is no branch
    /// to keep to.
    fn on_one_branch(&mut self, from: &Equilibrium, next: &Equilibrium) -> bool {
        if !from.balanced {
            return true;
        }
        let (forces, step) = ([self.force(from), self.force(next)], self.length(next) - self.length(from));
        let work = 0.5 * (forces[0] + forces[1]) * step;
        let largest_work = forces[0].abs().max(forces[1].abs()) * step.abs();
        let change = next.energy() - from.energy();
        let round_off = ENERGY_ROUND_OFF * from.energy().abs().max(next.energy().abs());
        let mismatch = (change - work).abs() - round_off.max(BRANCH_ENERGY_FLOOR);
        if mismatch <= OFF_PREDICTION_WORK_FRACTION * largest_work {
            return true;
        }
        // The driven ends move by −step.
        let Some(predicted) = self.tangent(from).map(|tangent| &tangent.free_motion * -step) else {
            return false;
        };
        let off_prediction = self
            .free()
            .iter()
            .zip(predicted.iter())
            .map(|(&dof, &predicted)| (next.coordinates[dof] - from.coordinates[dof] - predicted).abs());
        let off_prediction = off_prediction.fold(0.0, f64::max);
        mismatch <= BRANCH_WORK_FRACTION * largest_work && off_prediction <= predicted.amax().max(step.abs())
    }

    /// The path's tangent at the equilibrium `state`, and its stiffness's eigenvalue nearest
    /// zero, from the factor of its stiffness (the one Newton's method kept, where it converged
    /// there); `None` where that is singular.
    fn tangent(&mut self, state: &Equilibrium) -> Option<&Tangent> {
        if let Some(index) = self.tangents.iter().position(|tangent| tangent.coordinates == state.coordinates) {
            return Some(&self.tangents[index]);
        }
        let hessian = &state.assembled.hessian;
        let coupling = DVector::from_iterator(
            self.free().len(),
            self.free().iter().map(|&free| self.driven.iter().map(|&(dof, _)| hessian.get(free, dof)).sum::<f64>()),
        );
        let factor = self.system.factor(hessian, 0.0)?;
        let free_motion = factor.solve(&(-coupling))?;
        let nearest = match self.tangents.last().and_then(|last| last.nearest.as_ref()) {
            Some((_, mode)) => nearest_eigenpair(&factor, mode),
            // A start that mixes every mode.
            None => {
                nearest_eigenpair(&factor, &DVector::from_fn(free_motion.len(), |k, _| (0.7 * k as f64).sin() + 0.5))
            }
        };
        drop(factor);
        if self.tangents.len() == TANGENTS_KEPT {
            self.tangents.remove(0);
        }
        self.tangents.push(Tangent { coordinates: state.coordinates.clone(), free_motion, nearest });
        self.tangents.last()
    }

    /// One Newton solve at `length` from the equilibrium `from`, predicted by the tangent
    /// `K_ff δ_f = −K_fd Δd`, bent where the trail ends at `from` ([`bend`]); where that fails,
    /// with `retry_on_secant` and where the trail ends at `from`, predicted again along the secant
    /// of the last two equilibria, which follows the path's curvature where the tangent's linear
    /// response stretches the stiff panel bars far out of equilibrium.
    fn solve_at(
        &mut self,
        from: &Equilibrium,
        length: f64,
        retry_on_secant: bool,
        budget: Budget,
    ) -> Option<Equilibrium> {
        let origin = self.origin;
        let driven_at = |length: f64| origin - length;
        let step = driven_at(length) - from.coordinates[self.driven[0].0];
        let free_motion = self.tangent(from)?.free_motion.clone();
        let mut predictor = &free_motion * step;
        if let Some([(older_length, older), (_, newer)]) = self.trail_to(from) {
            let step_back = driven_at(*older_length) - from.coordinates[self.driven[0].0];
            let linear_back = &free_motion * step_back;
            let off = DVector::from_iterator(
                linear_back.len(),
                self.free().iter().zip(linear_back.iter()).map(|(&dof, linear)| older[dof] - newer[dof] - linear),
            );
            if let Some(bent) = bend(&off, &linear_back, step_back, step) {
                predictor += bent;
            }
        }
        let mut coordinates = from.coordinates.clone();
        self.driven.iter().for_each(|&(dof, _)| coordinates[dof] += step);
        self.add_free(&mut coordinates, &predictor);
        if let Some(next) = self.newton(coordinates, budget) {
            return Some(next);
        }
        if let Some(trail) = self.trail_to(from)
            && retry_on_secant
        {
            let mut coordinates = secant(trail, length);
            self.driven.iter().for_each(|&(dof, offset)| coordinates[dof] = driven_at(length) + offset);
            return self.newton(coordinates, budget);
        }
        None
    }

    /// Whether the stiffness foretells a fold of the path, or a bifurcation, between the
    /// equilibrium `from` and `length` (mm): its eigenvalue nearest zero fell from the trail's
    /// older equilibrium to `from`, and its square, extrapolated linearly, vanishes before
    /// `length`. At a fold the eigenvalue vanishes as the square root of the distance to it
    /// (`the_stiff_sheets_branch_ends_at_a_fold`), so its square falls linearly there and faster
    /// than linearly farther off: the extrapolation foretells the fold early, never late, and
    /// the steps shrink towards it until the finest pieces meet it. Newton's method alone could
    /// converge past it, on another branch, with no jump reported: the stiff 4 × 3 sheet,
    /// squeezed in 50, 90, 110, 150, 170 or 300 increments, jumped first at 70.76, 70.89 or
    /// 70.60 mm instead of at its fold, 70.97 mm.
    fn fold_ahead(&mut self, from: &Equilibrium, length: f64) -> bool {
        let Some([(older_length, older), (newer_length, _)]) = self.trail_to(from) else { return false };
        let (older_length, newer_length) = (*older_length, *newer_length);
        let older_tangent = self.tangents.iter().find(|tangent| tangent.coordinates == *older);
        let Some(older_eigenvalue) = older_tangent.and_then(|tangent| tangent.nearest.as_ref()).map(|n| n.0) else {
            return false;
        };
        let Some(newer_eigenvalue) = self.tangent(from).and_then(|tangent| tangent.nearest.as_ref()).map(|n| n.0)
        else {
            return false;
        };
        let falling = newer_eigenvalue.abs() < older_eigenvalue.abs() && newer_eigenvalue * older_eigenvalue > 0.0;
        if !falling {
            return false;
        }
        let (older_square, newer_square) = (older_eigenvalue.powi(2), newer_eigenvalue.powi(2));
        let fold = newer_length + (newer_length - older_length) * newer_square / (older_square - newer_square);
        (length - fold) * (newer_length - fold) < 0.0
    }

    /// The trail's two equilibria, the older first, where it ends at `from`: the predictors
    /// extrapolate only along the path they come from.
    fn trail_to(&self, from: &Equilibrium) -> Option<[&(f64, DVector<f64>); 2]> {
        match &self.trail[..] {
            [older, newer] if newer.1 == from.coordinates => Some([older, newer]),
            _ => None,
        }
    }

    /// Where the cell lands when it jumps with L held at `length`, starting from `coordinates`: a
    /// stable equilibrium reached by descending the energy (Newton steps on a Hessian shifted
    /// until positive definite, with a backtracking line search), as a damped jump would. Where
    /// a shifted step promises no decrease beyond round-off, the descent sits on a saddle and
    /// leaves it along the lowest mode ([`PathFollower::off_saddle`]).
    pub fn settle(&mut self, mut coordinates: DVector<f64>, length: f64) -> Option<Equilibrium> {
        self.driven.iter().for_each(|&(dof, offset)| coordinates[dof] = self.origin - length + offset);
        // The last iteration's rung on the ladder of shifts, where the next one's search starts.
        let mut rung = 0;
        let mut stuck = 0;
        let mut saddles_left = MAX_SADDLE_ESCAPES;
        for _ in 0..MAX_SETTLE_ITERATIONS {
            if self.watch.as_ref().is_some_and(|watch| watch.stop.load(Ordering::Relaxed)) {
                return None;
            }
            self.newton_iterations += 1;
            let assembled = self.model.assemble(&positions_of(&coordinates));
            let gradient =
                DVector::from_iterator(self.free().len(), self.free().iter().map(|&dof| assembled.gradient[dof]));
            let (found, shift, factor) =
                self.system.positive_definite_shift(&assembled.hessian, SHIFT_START, MAX_SHIFTS, rung)?;
            rung = found;
            let step = -factor.solve(&gradient)?;
            drop(factor);
            let (start, slope) = (assembled.energies.total(), gradient.dot(&step));
            // Close to a stationary point the decrease a step promises drowns in the energy's
            // round-off and the line search would creep. At a minimum Newton's method finishes
            // from there; at a saddle, where the Hessian had to be shifted, the descent leaves
            // along the lowest mode, which shifted steps cannot follow from where the gradient
            // vanishes.
            if step.amax() < self.tolerance || -slope <= ENERGY_ROUND_OFF * start.abs() {
                if shift == 0.0 {
                    let budget = Budget { iterations: MAX_NEWTON_ITERATIONS, on_stall: OnStall::GoOn };
                    return self.newton(coordinates, budget).filter(|state| state.stable);
                }
                if saddles_left == 0 {
                    return None;
                }
                saddles_left -= 1;
                coordinates = self.off_saddle(coordinates, &assembled, start)?;
                stuck = 0;
                continue;
            }
            let (best, reached) =
                backtrack(|multiple| self.moved(&coordinates, &step, multiple), start, slope, shift > 0.0)?;
            coordinates = best;
            if let Some(watch) = &self.watch {
                watch.energy.store(reached.to_bits(), Ordering::Relaxed);
            }
            stuck = if shift > 0.0 && start - reached < STUCK_DECREASE * start.abs() { stuck + 1 } else { 0 };
            if stuck == STUCK_ITERATIONS {
                return None;
            }
        }
        None
    }

    /// Where a descent goes on from the saddle at `coordinates` (its assembly `assembled`, its
    /// energy `energy`, N·mm): along the Hessian's lowest mode, whichever way lowers the energy
    /// more, the kick doubled while the energy still falls. `None` where neither way lowers it.
    fn off_saddle(&self, coordinates: DVector<f64>, assembled: &Assembled, energy: f64) -> Option<DVector<f64>> {
        let modes = self.system.lowest_modes(&assembled.hessian, 1, SHIFT_START, MAX_SHIFTS)?;
        let mode = &modes.first()?.1;
        let mut best: Option<(DVector<f64>, f64)> = None;
        for sign in [1.0, -1.0] {
            let kick = sign * UNSTABLE_MODE_KICK;
            let kicked = self.moved(&coordinates, mode, kick);
            if !lower_beyond_round_off(kicked.1, energy) {
                continue;
            }
            let (moved, lowest) =
                doubled_while_falling(|multiple| self.moved(&coordinates, mode, multiple), kick, kicked);
            if best.as_ref().is_none_or(|(_, best)| lowest < *best) {
                best = Some((moved, lowest));
            }
        }
        best.map(|(moved, _)| moved)
    }

    /// `coordinates` moved by `direction` times `multiple` on the free coordinates, and the
    /// energy there (N·mm).
    fn moved(&self, coordinates: &DVector<f64>, direction: &DVector<f64>, multiple: f64) -> (DVector<f64>, f64) {
        let mut moved = coordinates.clone();
        self.add_free(&mut moved, &(direction * multiple));
        let energy = self.model.energies(&positions_of(&moved)).total();
        (moved, energy)
    }

    /// Where the cell lands after its branch ended at a fold, when no descent at `failed_at` (mm)
    /// found a lower state: so close to the fold the energy's valley along the fold's mode is
    /// flat (a cubic), and the descents creep there or stop on the fold's point. From the
    /// branch's last equilibrium `last`, the descent is held farther on, the way the loading goes
    /// to `towards` (mm), by the smallest step (`smallest_step`, mm) grown [`BEYOND_GROWTH`]
    /// times at each try (the last try an increment on, which may pass `towards`), where the
    /// valley falls steeply; a landing there is followed back to `failed_at` and taken where it
    /// is stable there and its energy below `undercut` (N·mm), the branch's at `failed_at`.
    pub fn land_from_beyond(
        &mut self,
        last: &Equilibrium,
        failed_at: f64,
        towards: f64,
        smallest_step: f64,
        undercut: f64,
    ) -> Option<Equilibrium> {
        let direction = (towards - self.length(last)).signum();
        let mut beyond = smallest_step;
        for _ in 0..BEYOND_TRIES {
            beyond *= BEYOND_GROWTH;
            let Some(landing) = self.settle(last.coordinates.clone(), failed_at + direction * beyond) else {
                continue;
            };
            if let Followed::Reached(back) = self.follow_past(landing, failed_at, WhereUnstable::GoOn)
                && back.stable
                && back.energy() < undercut
            {
                return Some(back);
            }
        }
        None
    }

    /// The branch of its last equilibrium `last` at `failed_at` (mm), where Newton's method lost
    /// it but it goes on: the descent from `last` with L held there lands on a stable state
    /// whose energy changed by the force's work over the step ([`PathFollower::on_one_branch`]).
    /// The stiff 4 × 3 sheet (K_b/K_f = 10⁸, E_p = 10⁹ MPa) squeezed in 240 increments jams at
    /// 61.2374 mm, its force rising from −277 to −386 N over the smallest step; the descent there
    /// lands 4.4e-3 N·mm above the branch's energy at the step's force, to first order, and the
    /// trapezoidal work matches its energy.
    pub fn settle_on_branch(&mut self, last: &Equilibrium, failed_at: f64) -> Option<Equilibrium> {
        let landing = self.settle(last.coordinates.clone(), failed_at)?;
        (landing.stable && self.on_one_branch(last, &landing)).then_some(landing)
    }

    /// Where the cell lands from each of `starts` with L held at `length`
    /// ([`PathFollower::settle`]), in their order. The descents run side by side, each on a fork
    /// of this follower, and their Newton iterations count as its own. A descent reads nothing
    /// a follower has reached, so each lands where it would alone, to the bit.
    pub fn settle_each(&mut self, starts: Vec<DVector<f64>>, length: f64) -> Vec<Option<Equilibrium>> {
        let forks: Vec<PathFollower> = starts.iter().map(|_| self.fork()).collect();
        let landings: Vec<(Option<Equilibrium>, usize)> = forks
            .into_par_iter()
            .zip(starts)
            .map(|(mut fork, start)| (fork.settle(start, length), fork.newton_iterations))
            .collect();
        self.newton_iterations += landings.iter().map(|(_, iterations)| iterations).sum::<usize>();
        landings.into_iter().map(|(landing, _)| landing).collect()
    }

    /// The unstable modes of the free block of `assembled`'s Hessian, unit vectors, the most
    /// unstable first: one per negative eigenvalue, at most [`MAX_UNSTABLE_MODES`], and at
    /// least the lowest one (a state that is not stable may have a zero eigenvalue only).
    fn unstable_modes(&self, assembled: &Assembled) -> Option<Vec<DVector<f64>>> {
        let negative = self.system.negative_eigenvalues(&assembled.hessian).unwrap_or(1);
        let count = negative.clamp(1, MAX_UNSTABLE_MODES);
        let modes = self.system.lowest_modes(&assembled.hessian, count, SHIFT_START, MAX_SHIFTS)?;
        Some(modes.into_iter().map(|(_, mode)| mode).collect())
    }

    /// A stable state near the unstable equilibrium `state`: the cell leaves it along each of
    /// its unstable modes, either way, and settles with L held at `length` (mm); the landing of
    /// least energy wins. Past the bifurcation of a sheet's rows several modes can be unstable
    /// at once, one per way the rows can snap. Where a branch ends, `state` is its last
    /// equilibrium and `length` the one it could not reach: a landing held at the state's own
    /// length would be the branch itself, a step short of the jump.
    pub fn leave_unstable(&mut self, state: &Equilibrium, length: f64) -> Option<Equilibrium> {
        let modes = self.unstable_modes(&state.assembled)?;
        let starts = modes.iter().flat_map(|mode| [1.0, -1.0].map(|sign| mode * (sign * UNSTABLE_MODE_KICK)));
        let starts = starts.map(|kick| {
            let mut start = state.coordinates.clone();
            self.add_free(&mut start, &kick);
            start
        });
        let starts = starts.collect();
        let landings = self.settle_each(starts, length);
        // The first of the least energy.
        let mut best: Option<Equilibrium> = None;
        for landing in landings.into_iter().flatten() {
            if best.as_ref().is_none_or(|best| landing.energy() < best.energy()) {
                best = Some(landing);
            }
        }
        best
    }

    /// Newton's method on the free coordinates from `coordinates`, within `budget`. On a sparse
    /// system, once a correction is below [`REUSE_FACTOR_BELOW`], the
    /// next iteration solves with the factor it has instead of factoring again.
    ///
    /// The correction that ends the solve ([`Convergence`]: below the tolerance, or with the
    /// corrections still to come bounded below it) ends it without another assembly and
    /// factorization. The state it reaches has its own energies, the gradient it was solved
    /// from carried across it by the Hessian (right to the correction's square), the Hessian
    /// solved with (right to the correction) and that factor's stability (factored again where
    /// it was reused). On panels as stiff as the validation's (E_p = 10⁹ MPa), a gradient not
    /// carried put the force 3.4e-3 of itself off (the stiff 4 × 3 sheet's first ten steps);
    /// carried, it is that of a fresh assembly to round-off. The energies, summed per effect,
    /// cannot be carried: each effect's changes to first order in the correction.
    fn newton(&mut self, mut coordinates: DVector<f64>, budget: Budget) -> Option<Equilibrium> {
        let mut factor = None;
        let mut convergence = Convergence::new(self.tolerance);
        for _ in 0..budget.iterations {
            self.newton_iterations += 1;
            let assembled = self.model.assemble(&positions_of(&coordinates));
            let free = self.system.free();
            let residual = DVector::from_iterator(free.len(), free.iter().map(|&dof| -assembled.gradient[dof]));
            let (current, factored_here) = match factor.take() {
                Some(kept) => (kept, false),
                None => (self.system.factor(&assembled.hessian, 0.0)?, true),
            };
            let correction = current.solve(&residual)?;
            if convergence.ends_with(correction.amax()) {
                let stable = if factored_here {
                    self.system.keep(current)
                } else {
                    drop(current);
                    self.is_positive_definite(&assembled.hessian)
                };
                let mut step = DVector::zeros(coordinates.len());
                add_at(&mut step, free, &correction);
                let mut assembled = assembled;
                assembled.gradient += assembled.hessian.times(&step);
                coordinates += step;
                assembled.energies = self.model.energies(&positions_of(&coordinates));
                return Some(Equilibrium { coordinates, assembled, stable, balanced: true });
            }
            if budget.on_stall == OnStall::GiveUp && convergence.stalled() {
                return None;
            }
            add_at(&mut coordinates, free, &correction);
            let reuse = self.system.is_sparse() && correction.amax() < REUSE_FACTOR_BELOW;
            factor = reuse.then_some(current);
        }
        None
    }

    /// Adds the equilibrium `coordinates` at `length` to the trail, in place of its last when
    /// that is at the same length (its points' lengths must differ).
    fn extend_trail(&mut self, length: f64, coordinates: &DVector<f64>) {
        if self.trail.last().is_some_and(|(at, _)| *at == length) {
            self.trail.pop();
        }
        if self.trail.len() == TRAIL_LENGTH {
            self.trail.remove(0);
        }
        self.trail.push((length, coordinates.clone()));
    }

    fn add_free(&self, coordinates: &mut DVector<f64>, delta: &DVector<f64>) {
        add_at(coordinates, self.system.free(), delta);
    }

    fn is_positive_definite(&self, hessian: &super::stiffness::Stiffness) -> bool {
        self.system.is_positive_definite(hessian)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulation::model::test_sheet;

    /// The tangent is the path's derivative: the central difference of the equilibria 1e-4 mm
    /// either side of one on a 2 × 2 sheet's branch, per mm the driven ends move, matches it.
    #[test]
    fn the_tangent_is_the_paths_derivative() {
        let model = test_sheet(
            2,
            2,
            "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\nbending_ratio = 100",
        );
        let (h, tolerance) = (1e-4, 1e-10);
        // The free coordinates of the equilibrium followed from rest to 5 mm shorter, then `by`.
        let followed = |by: f64| {
            let mut solver = PathFollower::new(&model, tolerance);
            let rest = solver.rest();
            let length = solver.length(&rest) - 5.0;
            let state = solver.advance(rest, length).expect("the sheet follows its branch 5 mm");
            let state = if by == 0.0 { state } else { solver.advance(state, length + by).expect("a step of 1e-4 mm") };
            let free = solver.free();
            let coordinates = DVector::from_iterator(free.len(), free.iter().map(|&dof| state.coordinates[dof]));
            let tangent = solver.tangent(&state).map(|tangent| tangent.free_motion.clone());
            (coordinates, tangent)
        };
        let tangent = followed(0.0).1.expect("a stable state's stiffness factors");
        // A shorter L moves the driven ends by +h.
        let difference = (followed(-h).0 - followed(h).0) / (2.0 * h);
        assert!(tangent.amax() > 1e-3, "the free coordinates do move: {}", tangent.amax());
        assert!(
            (&difference - &tangent).amax() <= 1e-5 * tangent.amax(),
            "{} against {}",
            difference.amax(),
            tangent.amax()
        );
    }

    /// Descents run side by side ([`PathFollower::settle_each`]) land where each lands when run
    /// alone, to the bit, in the order of their starts, and count the same Newton iterations:
    /// on a 2 × 2 sheet 5 mm shorter than at rest, dense and sparse, from its equilibrium
    /// pushed 1, 2 and 4 mm across its free coordinates.
    #[test]
    fn descents_side_by_side_land_where_each_lands_alone() {
        for solver in ["dense", "sparse"] {
            let model = test_sheet(
                2,
                2,
                &format!(
                    "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\n\
                     bending_ratio = 100\nsolver = \"{solver}\""
                ),
            );
            let mut follower = PathFollower::new(&model, 1e-9);
            assert_eq!(follower.system.is_sparse(), solver == "sparse");
            let rest = follower.rest();
            let length = follower.length(&rest) - 5.0;
            let state = follower.advance(rest, length).expect("the sheet follows its branch 5 mm");
            let starts: Vec<DVector<f64>> = [1.0, 2.0, 4.0]
                .iter()
                .map(|&push| {
                    let free = follower.free().len();
                    let kick = DVector::from_fn(free, |k, _| push * (k as f64 * 0.7).sin());
                    let mut start = state.coordinates.clone();
                    follower.add_free(&mut start, &kick);
                    start
                })
                .collect();
            let alone: Vec<(Option<DVector<f64>>, usize)> = starts
                .iter()
                .map(|start| {
                    let mut single = PathFollower::new(&model, 1e-9);
                    let landing = single.settle(start.clone(), length).map(|landing| landing.coordinates);
                    (landing, single.newton_iterations)
                })
                .collect();
            let before = follower.newton_iterations;
            let side_by_side = follower.settle_each(starts, length);
            let landed = alone.iter().filter(|(landing, _)| landing.is_some()).count();
            assert!(landed >= 2, "{solver}: {landed} of the 3 descents land");
            let iterations: Vec<usize> = alone.iter().map(|(_, iterations)| *iterations).collect();
            assert!(
                iterations.windows(2).any(|pair| pair[0] != pair[1]),
                "{solver}: the descents differ: {iterations:?}"
            );
            for (k, ((alone, _), beside)) in alone.iter().zip(&side_by_side).enumerate() {
                let beside = beside.as_ref().map(|landing| &landing.coordinates);
                let apart = alone.as_ref().zip(beside).map(|(alone, beside)| (alone - beside).amax());
                assert!(alone.as_ref() == beside, "{solver}: start {k} lands apart by {apart:?} mm");
            }
            assert_eq!(follower.newton_iterations - before, iterations.iter().sum::<usize>(), "{solver}");
        }
    }

    /// The stiff 4 × 3 sheet's branch ends at L = 70.97 mm at a fold, where the branch turns back,
    /// and not where Newton's method merely fails: the lowest eigenvalue of its stiffness vanishes
    /// as the square root of the distance to where the finest step fails, λ ∝ (L − L_end)^½, as at
    /// a limit point, where no state of the branch lies beyond. A bifurcation's would vanish as
    /// (L − L_end)¹, and a branch that went on would keep it off zero. The jump reported there is
    /// the sheet's own, and a predictor that carries Newton's method past it lands on another
    /// branch without a jump ([`MAX_BEND_FRACTION`]).
    #[test]
    fn the_stiff_sheets_branch_ends_at_a_fold() {
        let template =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/templates/sheets/uniform-4x3.toml"))
                .expect("the uniform template");
        let design = crate::design::Design::from_toml(&template, "uniform-4x3").expect("the template reads");
        let keys = "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\n\
                    bending_ratio = 1e8\npanel_modulus = 1e9";
        let table: crate::design::SimulationTable = toml::from_str(keys).expect("the scene reads");
        let scene = crate::simulation::SimulationSpec::from_table(&table, &design).expect("a valid scene");
        let model = BarHingeModel::of_sheet(&design, &scene);
        let mut solver = PathFollower::new(&model, 1e-9);
        let mut state = solver.rest();
        let mut length = solver.length(&state);
        // In 0.5 mm steps to 71 mm, then in steps of 2e-3 mm to where the branch ends.
        const APPROACH_TO: f64 = 71.0;
        const FINE_STEP: f64 = 2e-3;
        while length > APPROACH_TO {
            length = (length - 0.5).max(APPROACH_TO);
            state = solver.advance(state, length).expect("the branch goes on to 71 mm");
        }
        // (L, the lowest eigenvalue) at each fine step (mm, N/mm).
        let mut lowest = Vec::new();
        let end = loop {
            match solver.follow(state, length - FINE_STEP) {
                Followed::Reached(next) => {
                    length -= FINE_STEP;
                    let modes = solver.system.lowest_modes(&next.assembled.hessian, 1, SHIFT_START, MAX_SHIFTS);
                    let (eigenvalue, _) = modes.expect("a stable state's modes")[0].clone();
                    assert!(next.stable && eigenvalue > 0.0, "at {length} mm: {eigenvalue} N/mm");
                    lowest.push((length, eigenvalue));
                    state = next;
                }
                Followed::Ended { failed_at, .. } => break failed_at,
                Followed::TurnedUnstable(unstable) => {
                    panic!("the branch turns unstable at {} mm instead of ending", solver.length(&unstable))
                }
            }
            assert!(length > 70.9, "the branch goes on past 70.9 mm");
        };
        assert!((70.9..71.0).contains(&end), "the branch ends at {end} mm");
        // The exponent of λ against L − L_end, fitted in logarithms over the steps 1e-3 to
        // 2e-2 mm from the end.
        let points: Vec<(f64, f64)> = lowest
            .iter()
            .filter(|(at, _)| (1e-3..2e-2).contains(&(at - end)))
            .map(|(at, eigenvalue)| ((at - end).ln(), eigenvalue.ln()))
            .collect();
        assert!(points.len() >= 6, "{lowest:?}");
        let count = points.len() as f64;
        let (mean_x, mean_y) = points.iter().fold((0.0, 0.0), |(x, y), p| (x + p.0 / count, y + p.1 / count));
        let (covariance, variance) = points
            .iter()
            .fold((0.0, 0.0), |(c, v), p| (c + (p.0 - mean_x) * (p.1 - mean_y), v + (p.0 - mean_x).powi(2)));
        let exponent = covariance / variance;
        assert!((exponent - 0.5).abs() < 0.05, "λ ∝ (L − L_end)^{exponent}: {lowest:?}, the end {end} mm");
    }

    /// The inverse iteration of [`nearest_eigenpair`], carried on, reaches the lowest eigenvalue
    /// of a stable 2 × 2 sheet's stiffness as the subspace iteration of
    /// [`ReducedSystem::lowest_modes`] finds it, from a start that mixes every mode; and two
    /// iterations from the mode of an equilibrium 0.1 mm before already estimate it to 1 %.
    #[test]
    fn inverse_iteration_finds_the_eigenvalue_nearest_zero() {
        let model = test_sheet(
            2,
            2,
            "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\nbending_ratio = 100",
        );
        let mut solver = PathFollower::new(&model, 1e-10);
        let rest = solver.rest();
        let length = solver.length(&rest) - 5.0;
        let before = solver.advance(rest, length + 0.1).expect("the sheet follows its branch");
        let before_hessian = before.assembled.hessian.clone();
        let state = solver.advance(before, length).expect("and on 0.1 mm");
        let lowest = |hessian: &super::super::stiffness::Stiffness| {
            let modes = solver.system.lowest_modes(hessian, 1, SHIFT_START, MAX_SHIFTS);
            modes.expect("a stable state's modes")[0].clone()
        };
        let (eigenvalue, _) = lowest(&state.assembled.hessian);
        let (_, mode_before) = lowest(&before_hessian);
        let factor = solver.system.factor(&state.assembled.hessian, 0.0).expect("a stable state factors");
        let mut estimate = (f64::NAN, DVector::from_fn(solver.free().len(), |k, _| (0.7 * k as f64).sin() + 0.5));
        for _ in 0..20 {
            estimate = nearest_eigenpair(&factor, &estimate.1).expect("an estimate");
        }
        assert!(eigenvalue > 0.0);
        assert!((estimate.0 - eigenvalue).abs() <= 1e-9 * eigenvalue, "{} against {eigenvalue} N/mm", estimate.0);
        let (warm, _) = nearest_eigenpair(&factor, &mode_before).expect("an estimate");
        assert!((warm - eigenvalue).abs() <= 1e-2 * eigenvalue, "{warm} against {eigenvalue} N/mm");
    }

    #[test]
    fn the_bend_extends_a_parabolic_path_exactly_and_leaves_a_kink_alone() {
        // A path x(d) = a + b d + c d² of the driven ends' displacement d, at an equilibrium at
        // d = 1.5 reached by a step of 0.5 from the one before it.
        let path = |d: f64| DVector::from_vec(vec![1.0 + 2.0 * d - 0.007 * d * d, -0.5 * d + 0.003 * d * d, 3.0]);
        let tangent = DVector::from_vec(vec![2.0 - 0.014 * 1.5, -0.5 + 0.006 * 1.5, 0.0]);
        let (at, step_back) = (1.5, -0.5);
        let linear_back = &tangent * step_back;
        let off = path(at + step_back) - path(at) - &linear_back;
        for step in [0.5, 0.25, 1.0, -0.5] {
            let bent = bend(&off, &linear_back, step_back, step).expect("a smooth path");
            let predicted = path(at) + &tangent * step + bent;
            assert!((predicted - path(at + step)).amax() < 1e-12, "a step of {step} mm");
        }
        // The last equilibrium farther off the tangent's line than MAX_BEND_FRACTION of the
        // tangent's move: a kink.
        let kinked = DVector::from_vec(vec![0.0, 1.01 * MAX_BEND_FRACTION * linear_back.amax(), 0.0]);
        assert!(bend(&kinked, &linear_back, step_back, 0.5).is_none());
    }

    #[test]
    fn the_secant_extends_a_straight_path_exactly() {
        let at = |length: f64| DVector::from_vec(vec![2.0 * length + 1.0, -0.5 * length, 3.0]);
        let (older, newer) = ((10.0, at(10.0)), (9.5, at(9.5)));
        for length in [9.0, 8.25, 11.0] {
            assert!((secant([&older, &newer], length) - at(length)).amax() < 1e-12, "{length} mm");
        }
    }
}
