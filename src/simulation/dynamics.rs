//! The snap in time: the cell released just past the first limit point of force control (a
//! sheet where its path under a dead weight first turns unstable), under that force held
//! constant, with the layers' masses and Rayleigh damping.
//!
//! ## The integrator
//!
//! An implicit, energy-conserving scheme: the midpoint rule with Gonzalez's discrete gradient
//! (Gonzalez, 1996). With the total potential Π = U + P·x_Y (the applied force P along L, see
//! [`super::arc_length`]), a step of length h from (x0, v0) solves, for Δ = x1 − x0,
//!
//! `(2/h²) M (Δ − h v0) + ∇̄Π(x0, x1) + C Δ / h = 0`,  then `v1 = 2Δ/h − v0`,
//!
//! where `∇̄Π = ∇Π(x_mid) + [(Π(x1) − Π(x0) − ∇Π(x_mid)·Δ) / |Δ|²] Δ` makes `∇̄Π·Δ = Π(x1) − Π(x0)`
//! exactly. Hence `K1 + Π1 = K0 + Π0 − Δᵀ C Δ / h`: without damping the energy is conserved to
//! the solver's tolerance at any step size, which Newmark's trapezoidal rule only does for
//! linear systems. Newton's iterations use the residual's exact Jacobian: with
//! `κ = (Π(x1) − Π(x0) − ∇Π(x_mid)·Δ) / |Δ|²`, it is
//! `(2/h²) M + C/h + ½ ∇²Π(x_mid) + κ I + Δ ⊗ ∇κ`, where
//! `∇κ = (∇Π(x1) − ∇Π(x_mid) − ½ ∇²Π(x_mid) Δ − 2κΔ) / |Δ|²`. The midpoint stiffness alone, which
//! leaves out the last two terms, converged only linearly, or not at all, where the potential is
//! far from quadratic over a step: the Fig. 4 cell past its reverted state, its creases near
//! folding flat, with time steps of 2.5e-5 s, halved down to 4e-29 s in vain. Each correction is
//! shortened until it lowers the residual, since where the potential's Hessian jumps (as where a
//! band goes slack) full corrections can alternate between two points. A step that does not converge
//! is halved, and the step grows back after each success.
//!
//! The unknowns are force control's ([`LoadedEnds`]: a sheet's plate's ends move as one), and the
//! Jacobian is solved without forming it: its symmetric part (inertia, damping and the midpoint
//! stiffness on every coordinate, dense or in the model's sparse pattern, plus κ on every
//! unknown) factored on the unknowns, and the rank-one term by Sherman–Morrison,
//! `x = S⁻¹r − S⁻¹Δ (∇κ·S⁻¹r) / (1 + ∇κ·S⁻¹Δ)`.
//!
//! Masses are the layers' weights lumped at the nodes (the same integration as `gravity`),
//! divided by g. Units: N, mm, s and tonnes (1 N = 1 t·mm/s²).

use super::effects::{LayerPatch, nodal_weights};
use super::loaded_ends::LoadedEnds;
use super::model::{BarHingeModel, positions_of};
use super::path::Supports;
use super::scene::DynamicsSpec;
use super::stiffness::Stiffness;
use crate::units::STANDARD_GRAVITY;
use nalgebra::{DVector, Vector3};

/// Newton iterations allowed in one time step before it is halved.
const MAX_NEWTON_ITERATIONS: usize = 30;
/// A step's Newton iterations also stop only when the work of the last correction against the
/// residual, the energy it could still leave unbalanced, is below this fraction of the step's
/// energy scale (its potential and kinetic energy, at least 1 N·mm): near round-off.
const BALANCE_REL_TOL: f64 = 1e-13;
/// The shortest fraction of a Newton correction tried before the step is given up: ten
/// halvings, each of which failed to lower the residual.
const MIN_CORRECTION_FRACTION: f64 = 1e-3;
/// Times a time step may be halved in a row before the integration stops.
const MAX_HALVINGS: u32 = 16;
/// Time steps allowed per nominal step of the duration, halvings included.
pub const MAX_STEPS_PER_NOMINAL: f64 = 16.0;
/// The applied force over the limit point's: the cell is released just past the limit, so it
/// leaves it in finite time (exactly at the limit the equilibrium is neutral).
pub const RELEASE_OVERLOAD: f64 = 1e-3;
/// Standard gravity in mm/s², to turn newtons of weight into tonnes.
const GRAVITY_MM_PER_S2: f64 = STANDARD_GRAVITY * 1e3;

/// The cell at one sampled time.
#[derive(Debug, Clone, PartialEq)]
pub struct SnapSample {
    /// Time since the release (s).
    pub time: f64,
    /// Cell length L (mm).
    pub length: f64,
    /// Kinetic energy (N·mm).
    pub kinetic: f64,
    /// Total potential Π = U − P·L, up to a constant (N·mm).
    pub potential: f64,
    /// Energy dissipated by the damping since the release (N·mm).
    pub dissipated: f64,
    /// Node positions (mm).
    pub positions: Vec<Vector3<f64>>,
}

impl SnapSample {
    /// Kinetic plus potential plus dissipated energy: constant in time (N·mm).
    pub fn balance(&self) -> f64 {
        self.kinetic + self.potential + self.dissipated
    }
}

/// A snap in time.
#[derive(Debug, Clone, PartialEq)]
pub struct Snap {
    /// The force held on the cell (N).
    pub force: f64,
    /// L at the release (mm).
    pub released_at: f64,
    /// Where the dead weight's descent lands at that force (mm; [`super::force_landing`]), if it
    /// found a landing.
    pub target: Option<f64>,
    /// The samples, at the scene's frame rate from the release.
    pub samples: Vec<SnapSample>,
    /// When L first reaches `target` (s since the release), interpolated between steps.
    pub reaches_target: Option<f64>,
    /// The end of the snap: the first time L turns back (s since the release), and L there (mm).
    pub turns: Option<(f64, f64)>,
    /// The fastest any node moves (mm/s).
    pub peak_speed: f64,
    /// The largest |K + Π + D − E0| over the steps (N·mm).
    pub energy_imbalance: f64,
    /// The largest kinetic energy over the steps (N·mm).
    pub peak_kinetic: f64,
    /// Time steps taken.
    pub steps: usize,
    /// Newton iterations over the integration.
    pub newton_iterations: usize,
    /// Where the integration stopped early (s): a step that would not converge even halved, or
    /// more steps than [`MAX_STEPS_PER_NOMINAL`] per nominal step.
    pub stopped_at: Option<f64>,
    /// The shortest time step taken (s).
    pub smallest_step: f64,
}

impl Snap {
    /// The dissipated energy at the end (N·mm).
    pub fn dissipated(&self) -> f64 {
        self.samples.last().map_or(0.0, |s| s.dissipated)
    }

    /// [`Snap::energy_imbalance`] relative to [`Snap::peak_kinetic`] (0 where nothing moved).
    pub fn energy_error(&self) -> f64 {
        if self.peak_kinetic > 0.0 { self.energy_imbalance / self.peak_kinetic } else { 0.0 }
    }
}

/// The integrator for one model, one release and one force.
struct Integrator<'a> {
    model: &'a BarHingeModel,
    /// The free coordinates and the loaded ends' x ([`LoadedEnds`]).
    unknowns: LoadedEnds,
    /// The first loaded end's x at L = 0.
    origin: f64,
    force: f64,
    /// Lumped mass of each coordinate (t).
    masses: DVector<f64>,
    /// Lumped mass of each unknown (t): the loaded ends' summed.
    unknown_masses: DVector<f64>,
    /// Rayleigh damping on every coordinate (N·s/mm).
    damping: Stiffness,
    tolerance: f64,
    newton_iterations: usize,
}

/// A step's Jacobian: a symmetric part, the midpoint stiffness, damping and inertia on every
/// coordinate plus κ on every unknown, and the rank-one term Δ ⊗ ∇κ.
struct Jacobian {
    symmetric: Stiffness,
    kappa: f64,
    delta: DVector<f64>,
    kappa_gradient: DVector<f64>,
}

impl Jacobian {
    /// The Jacobian times `x` (on the unknowns).
    #[cfg(test)]
    fn times(&self, unknowns: &LoadedEnds, x: &DVector<f64>) -> DVector<f64> {
        unknowns.times(&self.symmetric, x) + x * self.kappa + &self.delta * self.kappa_gradient.dot(x)
    }

    /// The solution of J x = `rhs`: the symmetric part factored on the unknowns, the rank-one
    /// term by Sherman–Morrison. `None` where a solve is not finite or the update singular.
    fn solve(&self, unknowns: &LoadedEnds, rhs: &DVector<f64>) -> Option<DVector<f64>> {
        let factor = unknowns.factor_shifted(&self.symmetric, self.kappa)?;
        let plain = factor.solve(rhs)?;
        let along = factor.solve(&self.delta)?;
        let denominator = 1.0 + self.kappa_gradient.dot(&along);
        let x = &plain - along * (self.kappa_gradient.dot(&plain) / denominator);
        (denominator != 0.0 && x.iter().all(|v| v.is_finite())).then_some(x)
    }
}

impl Integrator<'_> {
    /// Π at full coordinates `x` (N·mm).
    fn potential(&self, x: &DVector<f64>) -> f64 {
        self.potential_with(self.model.energies(&positions_of(x)).total(), x)
    }

    /// Π at full coordinates `x` where the model's energy is `energy` (N·mm).
    fn potential_with(&self, energy: f64, x: &DVector<f64>) -> f64 {
        energy + self.force * self.unknowns.end_x(x)
    }

    /// ∇Π on the unknowns from ∇U on every coordinate.
    fn gradient_of(&self, full: &DVector<f64>) -> DVector<f64> {
        let mut gradient = self.unknowns.on_unknowns(full);
        gradient[self.unknowns.end()] += self.force;
        gradient
    }

    /// `x0` moved by `delta` on the unknowns.
    fn moved(&self, x0: &DVector<f64>, delta: &DVector<f64>) -> DVector<f64> {
        let mut x = x0.clone();
        self.unknowns.add(&mut x, delta);
        x
    }

    fn length(&self, x: &DVector<f64>) -> f64 {
        self.origin - self.unknowns.end_x(x)
    }

    fn kinetic(&self, v: &DVector<f64>) -> f64 {
        0.5 * v.iter().zip(self.unknown_masses.iter()).map(|(v, m)| m * v * v).sum::<f64>()
    }

    /// The residual of a step of `h` from (x0, v0), Π0 = Π(x0), at the increment `delta` of the
    /// unknowns, and its Jacobian in `delta` (see the module's docs).
    fn residual(
        &self,
        x0: &DVector<f64>,
        v0: &DVector<f64>,
        potential0: f64,
        h: f64,
        delta: &DVector<f64>,
    ) -> (DVector<f64>, Jacobian) {
        let inertia = &self.unknown_masses * (2.0 / (h * h));
        let (x1, mid) = (self.moved(x0, delta), self.moved(x0, &(delta * 0.5)));
        let at_mid = self.model.assemble(&positions_of(&mid));
        let gradient = self.gradient_of(&at_mid.gradient);
        let symmetric = at_mid.hessian.combined(0.5, &self.damping, 1.0 / h, &(&self.masses * (2.0 / (h * h))));
        let squared = delta.norm_squared();
        let (kappa, kappa_gradient) = if squared > 0.0 {
            let at_end = self.model.assemble(&positions_of(&x1));
            let end_gradient = self.gradient_of(&at_end.gradient);
            let potential1 = self.potential_with(at_end.energies.total(), &x1);
            let kappa = (potential1 - potential0 - gradient.dot(delta)) / squared;
            let curvature = self.unknowns.times(&at_mid.hessian, delta);
            (kappa, (&end_gradient - &gradient - curvature * 0.5 - delta * (2.0 * kappa)) / squared)
        } else {
            (0.0, DVector::zeros(delta.len()))
        };
        let damped = self.unknowns.times(&self.damping, delta) / h;
        let residual = (delta - v0 * h).component_mul(&inertia) + gradient + delta * kappa + damped;
        (residual, Jacobian { symmetric, kappa, delta: delta.clone(), kappa_gradient })
    }

    /// One step of `h` from (x0, v0) with Π0 = Π(x0): the new coordinates and velocities, and
    /// the energy the damping took, or `None` when Newton's iterations do not converge.
    fn step(
        &mut self,
        x0: &DVector<f64>,
        v0: &DVector<f64>,
        potential0: f64,
        h: f64,
    ) -> Option<(DVector<f64>, DVector<f64>, f64)> {
        let mut delta = v0 * h;
        let balance_tol = BALANCE_REL_TOL * (potential0.abs() + self.kinetic(v0)).max(1.0);
        let (mut residual, mut jacobian) = self.residual(x0, v0, potential0, h, &delta);
        for _ in 0..MAX_NEWTON_ITERATIONS {
            self.newton_iterations += 1;
            let correction = jacobian.solve(&self.unknowns, &(-&residual))?;
            if correction.amax() < self.tolerance && correction.dot(&residual).abs() < balance_tol {
                delta += &correction;
                let v1 = &delta * (2.0 / h) - v0;
                let dissipated = delta.dot(&self.unknowns.times(&self.damping, &delta)) / h;
                return Some((self.moved(x0, &delta), v1, dissipated));
            }
            // The correction, shortened until it lowers the residual: where the potential's
            // Hessian jumps (as where a band goes slack) full corrections can cycle.
            let mut fraction = 1.0;
            (delta, residual, jacobian) = loop {
                let trial = &delta + &correction * fraction;
                let (trial_residual, trial_jacobian) = self.residual(x0, v0, potential0, h, &trial);
                if trial_residual.norm() < residual.norm() {
                    break (trial, trial_residual, trial_jacobian);
                }
                if fraction < MIN_CORRECTION_FRACTION {
                    return None;
                }
                fraction *= 0.5;
            };
        }
        None
    }
}

/// Where and how a snap starts.
pub struct Release {
    /// The equilibrium it starts from: every coordinate (mm).
    pub coordinates: DVector<f64>,
    /// The force held on the cell or sheet (N).
    pub force: f64,
    /// Where the dead weight's descent lands (L, mm), if it found a landing.
    pub target: Option<f64>,
}

/// Runs the snap of `model` from `release`, with the layers' masses from `layers`, for `spec`'s
/// duration, with Newton's `tolerance` (mm). `stop` is asked at every sample, with the energy
/// there (N·mm), whether to stop: then `None`.
pub fn snap(
    model: &BarHingeModel,
    layers: &[LayerPatch],
    release: Release,
    spec: &DynamicsSpec,
    tolerance: f64,
    stop: &mut dyn FnMut(f64) -> bool,
) -> Option<Snap> {
    let Release { coordinates, force, target } = release;
    let supports = Supports::press(model);
    let origin = supports.origin;
    let unknowns = LoadedEnds::new(model, supports);
    let weights = nodal_weights(model.mesh(), model.rest_positions(), layers);
    let masses = DVector::from_fn(3 * weights.len(), |dof, _| weights[dof / 3] / GRAVITY_MM_PER_S2);
    let unknown_masses = unknowns.on_unknowns(&masses);
    let stiffness = model.assemble(&positions_of(&coordinates)).hessian;
    let damping = stiffness.combined(spec.stiffness_damping, &stiffness, 0.0, &(&masses * spec.mass_damping));
    let mut integrator =
        Integrator { model, unknowns, origin, force, masses, unknown_masses, damping, tolerance, newton_iterations: 0 };

    let sample_interval = 1.0 / spec.frame_rate;
    let mut x = coordinates;
    let mut v = DVector::zeros(integrator.unknowns.len());
    let mut potential = integrator.potential(&x);
    let (mut time, mut dissipated, mut h) = (0.0, 0.0, spec.time_step);
    let sample =
        |integrator: &Integrator, x: &DVector<f64>, v: &DVector<f64>, time, potential, dissipated| SnapSample {
            time,
            length: integrator.length(x),
            kinetic: integrator.kinetic(v),
            potential,
            dissipated,
            positions: positions_of(x),
        };
    let released_at = integrator.length(&x);
    let start_energy = potential;
    let mut samples = vec![sample(&integrator, &x, &v, 0.0, potential, 0.0)];
    let (mut peak_speed, mut largest_kinetic, mut largest_imbalance) = (0.0f64, 0.0f64, 0.0f64);
    let (mut steps, mut halvings, mut reaches_target, mut stopped_at) = (0, 0, None, None);
    // The direction L first moves in, and the first step where it moves back.
    let (mut heading, mut turns) = (0.0f64, None);
    let mut smallest_step = spec.time_step;
    let max_steps = (MAX_STEPS_PER_NOMINAL * spec.duration / spec.time_step).ceil() as usize;
    while time < spec.duration {
        if steps >= max_steps {
            stopped_at = Some(time);
            break;
        }
        let next_sample = sample_interval * (samples.len() as f64);
        let step_to = next_sample.min(spec.duration);
        let h_now = h.min(step_to - time);
        match integrator.step(&x, &v, potential, h_now) {
            Some((x1, v1, lost)) => {
                steps += 1;
                halvings = 0;
                smallest_step = smallest_step.min(h_now);
                let before = integrator.length(&x);
                let (after_time, after) = (time + h_now, integrator.length(&x1));
                if let (Some(target), None) = (target, reaches_target)
                    && (before - target) * (after - target) <= 0.0
                    && before != after
                {
                    reaches_target = Some(time + h_now * (before - target) / (before - after));
                }
                let moved = after - before;
                if heading == 0.0 {
                    heading = moved.signum();
                } else if turns.is_none() && moved * heading < 0.0 {
                    turns = Some((time, before));
                }
                (x, v, time) = (x1, v1, after_time);
                potential = integrator.potential(&x);
                dissipated += lost;
                let kinetic = integrator.kinetic(&v);
                largest_kinetic = largest_kinetic.max(kinetic);
                largest_imbalance = largest_imbalance.max((kinetic + potential + dissipated - start_energy).abs());
                let velocities = positions_of(&integrator.moved(&DVector::zeros(x.len()), &v));
                peak_speed = velocities.iter().fold(peak_speed, |peak, velocity| peak.max(velocity.norm()));
                if time >= step_to - 1e-15 * spec.duration {
                    time = step_to;
                    samples.push(sample(&integrator, &x, &v, time, potential, dissipated));
                    if stop(potential + integrator.kinetic(&v)) {
                        return None;
                    }
                }
                h = (2.0 * h).min(spec.time_step);
            }
            None if halvings < MAX_HALVINGS => {
                h = 0.5 * h_now;
                halvings += 1;
            }
            None => {
                stopped_at = Some(time);
                break;
            }
        }
    }
    Some(Snap {
        force,
        released_at,
        target,
        samples,
        reaches_target,
        turns,
        peak_speed,
        energy_imbalance: largest_imbalance,
        peak_kinetic: largest_kinetic,
        steps,
        newton_iterations: integrator.newton_iterations,
        stopped_at,
        smallest_step,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::{Design, SimulationTable};
    use crate::pattern::MorphCell;
    use crate::simulation::SimulationSpec;
    use crate::simulation::model::{coordinates_of, test_sheet};

    /// Central-difference step on the increment Δ (mm).
    const FD_STEP: f64 = 1e-6;
    /// Agreement with central differences, relative to the Jacobian's largest entry.
    const FD_REL_TOL: f64 = 1e-7;

    /// A step's Jacobian is its residual's derivative in Δ: central differences of the residual
    /// agree with it, and not with the midpoint stiffness alone, the discrete gradient's terms
    /// mattering over a step of a few tenths of a millimetre on the bent cell, and on a bent
    /// 2 × 2 sheet, stored sparse, whose plate's ends move as one unknown.
    #[test]
    fn a_steps_jacobian_matches_central_differences_of_its_residual() {
        let design = Design::default_design();
        let keys = "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\nbending_ratio = 100\nloading = \"force\"";
        let table: SimulationTable = toml::from_str(keys).unwrap();
        let spec = SimulationSpec::from_table(&table, &design).unwrap();
        let cell = BarHingeModel::new(&design, &spec);
        let shape = MorphCell::of(design.pattern());
        let bent_cell = cell.mesh().rigid_positions(&shape, &shape.at(0.2));
        let sheet = test_sheet(2, 2, &format!("{}\nsolver = \"sparse\"", &keys[..keys.len() - 18]));
        let sheet_rest = sheet.rest_positions().to_vec();
        for (model, mut positions) in [(&cell, bent_cell), (&sheet, sheet_rest)] {
            for (k, p) in positions.iter_mut().enumerate() {
                let t = k as f64;
                *p += Vector3::new((0.7 * t).sin(), (1.3 * t).cos(), (0.4 * t).sin()) * 0.3;
            }
            let x0 = coordinates_of(&positions);
            let supports = Supports::press(model);
            let origin = supports.origin;
            let unknowns = LoadedEnds::new(model, supports);
            let n = unknowns.len();
            let masses = DVector::from_element(x0.len(), 1e-8);
            let mut damping = model.assemble(&positions).hessian;
            damping = damping.combined(0.0, &damping, 0.0, &DVector::from_element(x0.len(), 1e-4));
            let integrator = Integrator {
                model,
                unknown_masses: unknowns.on_unknowns(&masses),
                unknowns,
                origin,
                force: 8.0,
                masses,
                damping,
                tolerance: 1e-9,
                newton_iterations: 0,
            };
            let v0 = DVector::from_fn(n, |k, _| 3e3 * (0.7 * k as f64).sin());
            let (h, potential0) = (2.5e-5, integrator.potential(&x0));
            let delta = DVector::from_fn(n, |k, _| 0.1 * (1.3 * k as f64).cos());
            let (_, jacobian) = integrator.residual(&x0, &v0, potential0, h, &delta);
            let unit = |j: usize| DVector::from_fn(n, |k, _| if k == j { 1.0 } else { 0.0 });
            let exact: Vec<DVector<f64>> = (0..n).map(|j| jacobian.times(&integrator.unknowns, &unit(j))).collect();
            let midpoint: Vec<DVector<f64>> =
                (0..n).map(|j| integrator.unknowns.times(&jacobian.symmetric, &unit(j))).collect();
            let scale = exact.iter().map(|column| column.amax()).fold(0.0, f64::max);
            let (mut exact_error, mut midpoint_error) = (0.0f64, 0.0f64);
            for j in 0..n {
                let (mut plus, mut minus) = (delta.clone(), delta.clone());
                plus[j] += FD_STEP;
                minus[j] -= FD_STEP;
                let column = (integrator.residual(&x0, &v0, potential0, h, &plus).0
                    - integrator.residual(&x0, &v0, potential0, h, &minus).0)
                    / (2.0 * FD_STEP);
                exact_error = exact_error.max((&column - &exact[j]).amax());
                midpoint_error = midpoint_error.max((&column - &midpoint[j]).amax());
            }
            assert!(exact_error <= FD_REL_TOL * scale, "{n} unknowns: {exact_error:e} against {scale:e}");
            assert!(midpoint_error > 100.0 * FD_REL_TOL * scale, "the midpoint stiffness alone: {midpoint_error:e}");
            // The solve inverts the product.
            let rhs = DVector::from_fn(n, |k, _| ((k * 13 % 7) as f64 - 3.0) * 1e-3);
            let x = jacobian.solve(&integrator.unknowns, &rhs).expect("solved");
            let back = jacobian.times(&integrator.unknowns, &x);
            assert!((back - &rhs).amax() <= 1e-9 * rhs.amax(), "{n} unknowns: J x = rhs");
        }
    }
}
