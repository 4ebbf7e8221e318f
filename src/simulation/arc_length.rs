//! Force control: a force P along L on the far end of crease Y (on a sheet, on the Y ends of its
//! first row, pressed by a plate), followed through its limit points by the cylindrical
//! arc-length method (Crisfield, 1981).
//!
//! The unknowns are the free coordinates and the loaded ends' x, which L moves together
//! ([`LoadedEnds`]), plus the load factor λ = P = dU/dL (N). Equilibrium is `r = ∇U − λ q = 0`
//! with `q = −e_Y` (L shrinks as x_Y grows);
//! each step keeps the length of the displacement increment, `|Δx| = Δl`, and solves for Δx and
//! Δλ together, so it passes the limit points where a cell pressed by hand jumps (the tangent
//! stiffness is singular there and plain load control stops) and any snap-back in L.
//!
//! Why cylindrical and not MERLIN2's MGDCM: the constraint holds displacements only, so no
//! scaling between newtons and millimetres enters it; on the cell's 39 unknowns the quadratic's
//! root is chosen reliably by the angle to the previous increment. MGDCM avoids that choice but
//! needs a reference stiffness parameter; both pass the same points.

use super::loaded_ends::{LoadedEnds, LoadedFactor};
use super::model::{BarHingeModel, positions_of};
use super::path::{Equilibrium, Supports};
use super::stiffness::Stiffness;
use nalgebra::DVector;

/// Corrector iterations allowed in one step before it is halved.
const MAX_CORRECTOR_ITERATIONS: usize = 25;

/// An equilibrium under an applied force.
pub struct LoadedState {
    /// The equilibrium.
    pub equilibrium: Equilibrium,
    /// The applied force P = dU/dL (N).
    pub force: f64,
}

/// The force-controlled solver of one model.
pub struct ForceFollower<'a> {
    model: &'a BarHingeModel,
    /// The free coordinates and the loaded ends' x, in that order.
    unknowns: LoadedEnds,
    /// The first loaded end's x at L = 0 (see [`Supports`]).
    origin: f64,
    tolerance: f64,
    /// Corrector iterations since construction (for cost reports).
    pub newton_iterations: usize,
}

impl<'a> ForceFollower<'a> {
    /// A solver for `model` converging when the largest correction is below `tolerance` (mm).
    pub fn new(model: &'a BarHingeModel, tolerance: f64) -> Self {
        // Held as displacement control holds it: a sheet pressed across its width.
        let supports = Supports::press(model);
        let origin = supports.origin;
        ForceFollower { model, unknowns: LoadedEnds::new(model, supports), origin, tolerance, newton_iterations: 0 }
    }

    /// The unknowns it solves for.
    pub fn unknowns(&self) -> &LoadedEnds {
        &self.unknowns
    }

    /// The model it solves.
    pub fn model(&self) -> &'a BarHingeModel {
        self.model
    }

    /// Newton's tolerance (mm).
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// The cell length L of a state (mm).
    pub fn length(&self, state: &Equilibrium) -> f64 {
        self.origin - self.unknowns.end_x(&state.coordinates)
    }

    /// How far the unknowns move between the coordinates `from` and `to` (mm), the measure of an
    /// arc-length step.
    pub fn displacement(&self, from: &DVector<f64>, to: &DVector<f64>) -> f64 {
        self.unknowns.displacement(from, to)
    }

    /// The load vector q on the unknowns: −1 on the loaded ends' x.
    fn load(&self) -> DVector<f64> {
        let mut q = DVector::zeros(self.unknowns.len());
        q[self.unknowns.end()] = -1.0;
        q
    }

    /// The equilibrium `state` (reached any way) under the force it carries: the reaction dU/dL.
    pub fn loaded(&self, state: Equilibrium) -> LoadedState {
        let force = -self.unknowns.on_unknowns(&state.assembled.gradient)[self.unknowns.end()];
        let stable = self.is_positive_definite(&state.assembled.hessian);
        LoadedState { equilibrium: Equilibrium { stable, ..state }, force }
    }

    /// One arc-length step of length `arc` (mm of displacement) from `state`, continuing along
    /// `previous` (the last step's increment of the unknowns) or, at the start, the way the
    /// loading goes: towards shorter L where `towards` is negative, longer where positive.
    /// Returns the new state and its increment, or `None` when the corrector fails.
    pub fn step(
        &mut self,
        state: &LoadedState,
        arc: f64,
        previous: Option<&DVector<f64>>,
        towards: f64,
    ) -> Option<(LoadedState, DVector<f64>)> {
        let q = self.load();
        let tangent = self.factor(&state.equilibrium.assembled.hessian)?.solve(&q)?;
        let direction = match previous {
            Some(previous) => tangent.dot(previous),
            // L shrinks as the end's x grows.
            None => -towards * tangent[self.unknowns.end()],
        };
        let load_step = direction.signum() * arc / tangent.norm();
        if !load_step.is_finite() {
            return None;
        }
        let mut increment = &tangent * load_step;
        let mut force = state.force + load_step;
        let mut coordinates = state.equilibrium.coordinates.clone();
        self.unknowns.add(&mut coordinates, &increment);
        for _ in 0..MAX_CORRECTOR_ITERATIONS {
            self.newton_iterations += 1;
            let assembled = self.model.assemble(&positions_of(&coordinates));
            let gradient = self.unknowns.on_unknowns(&assembled.gradient);
            let residual = DVector::from_iterator(
                self.unknowns.len(),
                gradient.iter().zip(q.iter()).map(|(&along, &load)| -(along - force * load)),
            );
            let stiffness = self.factor(&assembled.hessian)?;
            let to_equilibrium = stiffness.solve(&residual)?;
            let per_load = stiffness.solve(&q)?;
            let base = &increment + &to_equilibrium;
            // |base + δλ per_load|² = arc²: the root that turns the increment least.
            let a = per_load.norm_squared();
            let b = 2.0 * per_load.dot(&base);
            let c = base.norm_squared() - arc * arc;
            let discriminant = b * b - 4.0 * a * c;
            if discriminant < 0.0 || a == 0.0 {
                return None;
            }
            let root = discriminant.sqrt();
            let (q1, q2) = ((-b + root) / (2.0 * a), (-b - root) / (2.0 * a));
            let turn = |dl: f64| (&base + &per_load * dl).dot(&increment);
            let load_correction = if turn(q1) >= turn(q2) { q1 } else { q2 };
            let correction = to_equilibrium + &per_load * load_correction;
            if !correction.iter().all(|c| c.is_finite()) {
                return None;
            }
            self.unknowns.add(&mut coordinates, &correction);
            increment += &correction;
            force += load_correction;
            if correction.amax() < self.tolerance {
                let assembled = self.model.assemble(&positions_of(&coordinates));
                let stable = self.is_positive_definite(&assembled.hessian);
                let equilibrium = Equilibrium { coordinates, assembled, stable, balanced: true };
                return Some((LoadedState { equilibrium, force }, increment));
            }
        }
        None
    }

    /// Stable under the applied force: the Hessian on every unknown, the loaded end's x
    /// included, is positive definite.
    fn is_positive_definite(&self, hessian: &Stiffness) -> bool {
        self.unknowns.is_positive_definite(hessian)
    }

    /// The factorised stiffness on the unknowns (indefinite past a limit point).
    fn factor<'s>(&'s self, hessian: &Stiffness) -> Option<LoadedFactor<'s>> {
        self.unknowns.factor(hessian)
    }
}
