//! Where a cell or sheet pressed by a force lands once the force passes what its branch can
//! carry: the force held, as a dead weight holds it, the total potential `Π = U + P·x_Y` (the
//! energy less the force's work, see [`super::arc_length`]) descended to a stable state.
//!
//! The arc-length path of force control goes on through unstable states, and a cell's landing
//! lies on it further along, at the same force (a limit point's `lands_at`). A sheet's path
//! branches where its rows can part, and the path goes on along one branch, which need not hold
//! the landing; so the landing is found as a jump's is under displacement control
//! ([`super::path`]), by Newton steps on a Hessian shifted until positive definite with a
//! backtracking line search, on the unknowns of force control ([`LoadedEnds`]), the loaded
//! ends' x among them.

use super::loaded_ends::LoadedEnds;
use super::model::{BarHingeModel, positions_of};
use super::path::{
    ARMIJO, ENERGY_ROUND_OFF, ESCAPE_DOUBLINGS, Equilibrium, MAX_SETTLE_ITERATIONS, MAX_SHIFTS, MIN_STEP_FRACTION,
    SHIFT_START, STUCK_DECREASE, STUCK_ITERATIONS,
};
use nalgebra::DVector;

/// The descent of the potential under one force.
pub(super) struct ForceLanding<'a> {
    model: &'a BarHingeModel,
    unknowns: &'a LoadedEnds,
    /// The force held (N): negative pushes, as [`super::arc_length::LoadedState::force`].
    force: f64,
    /// The descent ends once a Newton step without shift moves no unknown by more (mm).
    tolerance: f64,
    /// Assemblies so far, each a Newton iteration (for cost reports).
    pub newton_iterations: usize,
}

impl<'a> ForceLanding<'a> {
    /// The descent of `model`'s potential on `unknowns` under `force` (N), to `tolerance` (mm).
    pub fn new(model: &'a BarHingeModel, unknowns: &'a LoadedEnds, force: f64, tolerance: f64) -> Self {
        ForceLanding { model, unknowns, force, tolerance, newton_iterations: 0 }
    }

    /// The potential Π at `coordinates` whose energy is `energy` (N·mm).
    fn potential(&self, energy: f64, coordinates: &DVector<f64>) -> f64 {
        energy + self.force * self.unknowns.end_x(coordinates)
    }

    /// The potential at `coordinates` (N·mm).
    fn potential_at(&self, coordinates: &DVector<f64>) -> f64 {
        self.potential(self.model.energies(&positions_of(coordinates)).total(), coordinates)
    }

    /// The stable equilibrium under the force that a descent from `coordinates` reaches; `None`
    /// where it stops at a saddle, creeps there ([`STUCK_ITERATIONS`]), its line search fails,
    /// or it runs out of iterations ([`MAX_SETTLE_ITERATIONS`]).
    pub fn land(&mut self, mut coordinates: DVector<f64>) -> Option<Equilibrium> {
        let mut rung = 0;
        let mut stuck = 0;
        for _ in 0..MAX_SETTLE_ITERATIONS {
            self.newton_iterations += 1;
            let assembled = self.model.assemble(&positions_of(&coordinates));
            let mut gradient = self.unknowns.on_unknowns(&assembled.gradient);
            gradient[self.unknowns.end()] += self.force;
            let (found, step) = self.shifted_step(&assembled.hessian, &gradient, rung)?;
            rung = found;
            let start = self.potential(assembled.energies.total(), &coordinates);
            let slope = gradient.dot(&step);
            let unshifted = rung == 0;
            // Near a minimum Newton's method finishes in full steps, whose decrease drowns in the
            // potential's round-off; a saddle, where the Hessian is shifted, is no landing.
            if step.amax() < self.tolerance || -slope <= ENERGY_ROUND_OFF * start.abs() {
                if !unshifted {
                    return None;
                }
                self.unknowns.add(&mut coordinates, &step);
                if step.amax() < self.tolerance {
                    return self.settled(coordinates);
                }
                continue;
            }
            let mut fraction = 1.0;
            let reached = loop {
                let mut trial = coordinates.clone();
                self.unknowns.add(&mut trial, &(&step * fraction));
                let reached = self.potential_at(&trial);
                if reached <= start + ARMIJO * fraction * slope {
                    let (best, lowest) = if fraction == 1.0 && !unshifted {
                        self.doubled_while_falling(&coordinates, &step, (trial, reached))
                    } else {
                        (trial, reached)
                    };
                    coordinates = best;
                    break lowest;
                }
                fraction *= 0.5;
                if fraction < MIN_STEP_FRACTION {
                    return None;
                }
            };
            stuck = if !unshifted && start - reached < STUCK_DECREASE * start.abs() { stuck + 1 } else { 0 };
            if stuck == STUCK_ITERATIONS {
                return None;
            }
        }
        None
    }

    /// The Newton step −(K + σI)⁻¹ g on the unknowns, σ the smallest shift on the ladder (0, then
    /// [`SHIFT_START`] of the largest entry and tenfold from there) that makes K + σI positive
    /// definite, searched from the rung `from`; with the rung found.
    fn shifted_step(
        &self,
        hessian: &super::stiffness::Stiffness,
        gradient: &DVector<f64>,
        from: usize,
    ) -> Option<(usize, DVector<f64>)> {
        let scale = hessian.amax().max(f64::MIN_POSITIVE);
        let shift_of = |rung: usize| if rung == 0 { 0.0 } else { SHIFT_START * scale * 10f64.powi(rung as i32 - 1) };
        let positive = |rung: usize| {
            self.unknowns.factor_shifted(hessian, shift_of(rung)).filter(|factor| factor.is_positive_definite())
        };
        let (rung, factor) = match positive(from) {
            Some(mut factor) => {
                let mut rung = from;
                while let Some(lower) = rung.checked_sub(1).and_then(positive) {
                    (rung, factor) = (rung - 1, lower);
                }
                (rung, factor)
            }
            None => (from + 1..MAX_SHIFTS).find_map(|rung| positive(rung).map(|factor| (rung, factor)))?,
        };
        Some((rung, -factor.solve(gradient)?))
    }

    /// From `reached` (`coordinates` moved by `step`, and the potential there), the move doubled
    /// while the potential still falls, at most [`ESCAPE_DOUBLINGS`] times: a shifted step moves
    /// along an unstable mode by a small fraction of what the potential allows.
    fn doubled_while_falling(
        &self,
        coordinates: &DVector<f64>,
        step: &DVector<f64>,
        reached: (DVector<f64>, f64),
    ) -> (DVector<f64>, f64) {
        let (mut best, mut lowest) = reached;
        let mut multiple = 1.0;
        for _ in 0..ESCAPE_DOUBLINGS {
            multiple *= 2.0;
            let mut longer = coordinates.clone();
            self.unknowns.add(&mut longer, &(step * multiple));
            let potential = self.potential_at(&longer);
            if potential.is_nan() || potential >= lowest {
                break;
            }
            (best, lowest) = (longer, potential);
        }
        (best, lowest)
    }

    /// The equilibrium at `coordinates`, where the descent has converged: stable where the
    /// stiffness on the unknowns is positive definite there.
    fn settled(&mut self, coordinates: DVector<f64>) -> Option<Equilibrium> {
        self.newton_iterations += 1;
        let assembled = self.model.assemble(&positions_of(&coordinates));
        let stable = self.unknowns.is_positive_definite(&assembled.hessian);
        stable.then_some(Equilibrium { coordinates, assembled, stable, balanced: true })
    }
}
