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

use super::line_search::{Reached, backtrack, doubled_while_falling};
use super::loaded_ends::LoadedEnds;
use super::model::{BarHingeModel, positions_of};
use super::path::{
    ENERGY_ROUND_OFF, Equilibrium, MAX_SADDLE_ESCAPES, MAX_SETTLE_ITERATIONS, MAX_SHIFTS, SHIFT_START, STUCK_DECREASE,
    STUCK_ITERATIONS, UNSTABLE_MODE_KICK, lower_beyond_round_off,
};
use super::stiffness::Stiffness;
use nalgebra::DVector;

/// Geometric bisections of the tenfold step below the shift that makes a saddle's stiffness
/// positive definite, for its lowest mode: the shift ends within 4 % of the lowest eigenvalue's
/// size.
const MODE_SHIFT_BISECTIONS: usize = 6;
/// Inverse iterations allowed for a saddle's lowest mode.
const MAX_MODE_ITERATIONS: usize = 200;
/// The lowest mode has converged when an iteration moves its unit vector by less than this in
/// any unknown.
const MODE_TOL: f64 = 1e-8;

/// The shift on the rung `rung` of the ladder for `hessian` (N/mm): 0, then [`SHIFT_START`] of
/// its largest entry, tenfold from there.
fn shift_of(hessian: &Stiffness, rung: usize) -> f64 {
    match rung {
        0 => 0.0,
        _ => SHIFT_START * hessian.amax().max(f64::MIN_POSITIVE) * 10f64.powi(rung as i32 - 1),
    }
}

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
    /// where it cannot leave a saddle (at most [`MAX_SADDLE_ESCAPES`] left along the lowest
    /// mode), creeps ([`STUCK_ITERATIONS`]), its line search fails, or it runs out of iterations
    /// ([`MAX_SETTLE_ITERATIONS`]). Where the path turns unstable at a bifurcation rather than a
    /// limit point, the descent from the last stable state comes to the unstable one beyond it,
    /// a saddle, and leaves along its unstable mode. `stop` is asked at every iteration, with the
    /// potential there (N·mm), whether to give up (`None` then too).
    pub fn land(&mut self, mut coordinates: DVector<f64>, stop: &mut dyn FnMut(f64) -> bool) -> Option<Equilibrium> {
        let mut rung = 0;
        let mut stuck = 0;
        let mut saddles_left = MAX_SADDLE_ESCAPES;
        for _ in 0..MAX_SETTLE_ITERATIONS {
            self.newton_iterations += 1;
            let assembled = self.model.assemble(&positions_of(&coordinates));
            let mut gradient = self.unknowns.on_unknowns(&assembled.gradient);
            gradient[self.unknowns.end()] += self.force;
            let (found, step) = self.shifted_step(&assembled.hessian, &gradient, rung)?;
            rung = found;
            let start = self.potential(assembled.energies.total(), &coordinates);
            if stop(start) {
                return None;
            }
            let slope = gradient.dot(&step);
            let unshifted = rung == 0;
            // Near a minimum Newton's method finishes in full steps, whose decrease drowns in the
            // potential's round-off; a saddle, where the Hessian is shifted, is no landing.
            if step.amax() < self.tolerance || -slope <= ENERGY_ROUND_OFF * start.abs() {
                if !unshifted {
                    if saddles_left == 0 {
                        return None;
                    }
                    saddles_left -= 1;
                    coordinates = self.off_saddle(coordinates, &assembled.hessian, rung, start)?;
                    stuck = 0;
                    continue;
                }
                self.unknowns.add(&mut coordinates, &step);
                if step.amax() < self.tolerance {
                    return self.settled(coordinates);
                }
                continue;
            }
            let (best, reached) =
                backtrack(|multiple| self.along(&coordinates, &step, multiple), start, slope, !unshifted)?;
            coordinates = best;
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
    fn shifted_step(&self, hessian: &Stiffness, gradient: &DVector<f64>, from: usize) -> Option<(usize, DVector<f64>)> {
        let positive = |rung: usize| {
            self.unknowns
                .factor_shifted(hessian, shift_of(hessian, rung))
                .filter(|factor| factor.is_positive_definite())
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

    /// Where the descent goes on from the saddle at `coordinates` (its Hessian `hessian`, made
    /// positive definite on the rung `rung`, its potential `potential`, N·mm): along the lowest
    /// mode, whichever way lowers the potential more, the kick doubled while it still falls.
    fn off_saddle(
        &self,
        coordinates: DVector<f64>,
        hessian: &Stiffness,
        rung: usize,
        potential: f64,
    ) -> Option<DVector<f64>> {
        let mode = self.lowest_mode(hessian, rung)?;
        let mut best: Option<(DVector<f64>, f64)> = None;
        for kick in [UNSTABLE_MODE_KICK, -UNSTABLE_MODE_KICK] {
            let step = &mode * kick;
            let kicked = self.moved(&coordinates, &step);
            let reached = self.potential_at(&kicked);
            if !lower_beyond_round_off(reached, potential) {
                continue;
            }
            let (moved, lowest) =
                doubled_while_falling(|multiple| self.along(&coordinates, &step, multiple), 1.0, (kicked, reached));
            if best.as_ref().is_none_or(|(_, best)| lowest < *best) {
                best = Some((moved, lowest));
            }
        }
        best.map(|(moved, _)| moved)
    }

    /// The unit eigenvector of the lowest eigenvalue of `hessian` on the unknowns: inverse
    /// iteration with its factor shifted to positive definite, the shift of the rung `rung`
    /// brought close to the lowest eigenvalue by [`MODE_SHIFT_BISECTIONS`] geometric bisections
    /// of the tenfold step below it (the iteration converges as the ratio of the two lowest
    /// shifted eigenvalues), until the vector moves by less than [`MODE_TOL`] or
    /// [`MAX_MODE_ITERATIONS`] have run.
    fn lowest_mode(&self, hessian: &Stiffness, rung: usize) -> Option<DVector<f64>> {
        let positive =
            |shift: f64| self.unknowns.factor_shifted(hessian, shift).filter(|factor| factor.is_positive_definite());
        let mut high = shift_of(hessian, rung);
        let mut factor = positive(high)?;
        let mut low = high / 10.0;
        for _ in 0..MODE_SHIFT_BISECTIONS {
            let middle = (low * high).sqrt();
            match positive(middle) {
                Some(closer) => (high, factor) = (middle, closer),
                None => low = middle,
            }
        }
        let n = self.unknowns.len();
        let mut mode = DVector::from_fn(n, |k, _| 1.0 + (k % 7) as f64 / 7.0).normalize();
        for _ in 0..MAX_MODE_ITERATIONS {
            let next = factor.solve(&mode)?.normalize();
            let moved = (&next - &mode).amax().min((&next + &mode).amax());
            mode = next;
            if moved < MODE_TOL {
                break;
            }
        }
        mode.iter().all(|v| v.is_finite()).then_some(mode)
    }

    /// `coordinates` moved by `step` on the unknowns.
    fn moved(&self, coordinates: &DVector<f64>, step: &DVector<f64>) -> DVector<f64> {
        let mut moved = coordinates.clone();
        self.unknowns.add(&mut moved, step);
        moved
    }

    /// `coordinates` moved by `step` times `multiple` on the unknowns, and the potential there
    /// (N·mm).
    fn along(&self, coordinates: &DVector<f64>, step: &DVector<f64>, multiple: f64) -> Reached {
        let moved = self.moved(coordinates, &(step * multiple));
        let potential = self.potential_at(&moved);
        (moved, potential)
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulation::model::{coordinates_of, test_sheet};
    use crate::simulation::path::Supports;

    /// A saddle's lowest mode, by inverse iteration on the bordered factor, is the lowest
    /// eigenvector of the stiffness on the unknowns written out (a 2 × 2 sheet pressed at its
    /// two Y ends, stored sparse, its stiffness shifted to have negative eigenvalues).
    #[test]
    fn the_lowest_mode_is_the_tied_stiffnesses_lowest_eigenvector() {
        let model = test_sheet(
            2,
            2,
            "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\nbending_ratio = 100\nsolver = \"sparse\"\n",
        );
        let mut coordinates = coordinates_of(model.rest_positions());
        coordinates.iter_mut().enumerate().for_each(|(k, x)| *x += 0.3 * ((k * 7919 % 23) as f64 / 23.0 - 0.5));
        let hessian = model.assemble(&positions_of(&coordinates)).hessian;
        let supports = Supports::press(&model);
        let unknowns = LoadedEnds::new(&model, supports);
        let n = unknowns.len();
        let unit = |j: usize| DVector::from_fn(n, |k, _| if k == j { 1.0 } else { 0.0 });
        let written_out = |stiffness: &Stiffness| {
            let columns: Vec<DVector<f64>> = (0..n).map(|j| unknowns.times(stiffness, &unit(j))).collect();
            nalgebra::DMatrix::from_columns(&columns)
        };
        let lowest_four = |stiffness: &Stiffness| {
            let eigen = written_out(stiffness).symmetric_eigen();
            let mut order: Vec<usize> = (0..n).collect();
            order.sort_by(|&a, &b| eigen.eigenvalues[a].total_cmp(&eigen.eigenvalues[b]));
            let vector = eigen.eigenvectors.column(order[0]).into_owned();
            (order[..4].iter().map(|&k| eigen.eigenvalues[k]).collect::<Vec<f64>>(), vector)
        };
        // Shifted on every coordinate between its third and fourth eigenvalues: three negative
        // ones on the unknowns.
        let (unshifted, _) = lowest_four(&hessian);
        let below = 0.5 * (unshifted[2] + unshifted[3]);
        let shifted = hessian.combined(1.0, &hessian, 0.0, &DVector::from_element(hessian.dofs(), -below));
        let (values, exact) = lowest_four(&shifted);
        assert!(values[0] < 0.0 && values[3] > 0.0, "{values:?}");
        let descent = ForceLanding::new(&model, &unknowns, 0.0, 1e-9);
        let rung = (1..MAX_SHIFTS)
            .find(|&rung| {
                unknowns.factor_shifted(&shifted, shift_of(&shifted, rung)).is_some_and(|f| f.is_positive_definite())
            })
            .expect("a shift makes it positive definite");
        let mode = descent.lowest_mode(&shifted, rung).expect("a mode");
        assert!(mode.dot(&exact).abs() > 1.0 - 1e-6, "|cos| = {}, {values:?}", mode.dot(&exact).abs());
    }
}
