//! The displacement-controlled loading of the bar-and-hinge model: increment by increment along
//! the schedule, each jump's landing sought by two descents, the slower of which may run behind
//! the path on a thread of its own while the loading goes on ([`DisplacementLoading`]).

use super::SimulationSpec;
use super::model::BarHingeModel;
use super::path::{DescentWatch, Equilibrium, Followed, PathFollower, lower_beyond_round_off};
use super::run::{Increment, Jump, SimulationError, Watch, equal_steps, report};
use nalgebra::DVector;
use std::collections::VecDeque;
use std::num::NonZeroUsize;
use std::sync::Arc;
use std::sync::atomic::Ordering;

/// Jumps allowed within one step of the loading: each lands on a branch of less energy, and the
/// new branch may end again before the step does. Past them the run stops with
/// [`SimulationError::TooManyJumps`]. Among random scenes an 11 × 18 sheet at K_b/K_f = 33 (its
/// bands 6.3 MPa, its cells resting at ψ = 20°) jumped four times within its second step of
/// 1.87 mm, from 336.12 to 335.54 mm, as its cells snapped one after another.
pub(super) const MAX_JUMPS_PER_STEP: NonZeroUsize = NonZeroUsize::new(4).unwrap();

/// Times within one step of the loading a branch that Newton's method lost, but that goes on,
/// is taken up again ([`PathFollower::settle_on_branch`]); past them the run stops with the path
/// lost. Each one moves the step's start on by at least the tolerance; the stiff 4 × 3 sheet in
/// 240 increments needs one, at its jam at 61.24 mm.
const MAX_RESUMES_PER_STEP: usize = 4;

/// The displacement-controlled loading of the bar-and-hinge model, increment by increment, and
/// the jumps on the way.
///
/// Each jump's landing is sought by two descents, from where the branch ended and from the rigid
/// cell's shape, and the lower landing is kept. The one from the rigid shape takes several times
/// longer (on the 10 × 10 template 193 to 294 steps against 19 to 110) and lands lower only now
/// and then, so it can run behind the path, on a thread of its own, while the loading goes on
/// from the other's landing ([`JumpBehind`]). Where it lands lower, the loading goes back to that
/// jump and on from its landing. Either way the increments are those of the two descents run
/// side by side, state for state. Jumps met while descents run behind the path queue theirs
/// behind them, up to [`MAX_DESCENTS_BEHIND`] at once: their verdicts are taken in the order of
/// the jumps, and where one lands lower, the later ones are abandoned with the path they came
/// from.
pub(super) struct DisplacementLoading<'run, 'scope, 'env, 'model> {
    model: &'model BarHingeModel,
    solver: &'run mut PathFollower<'model>,
    /// The rigid cell's (or uniform sheet's) coordinates at a length (mm).
    rigid_shape: &'env dyn Fn(f64) -> DVector<f64>,
    scope: &'scope std::thread::Scope<'scope, 'env>,
    descents: RigidShapeDescents,
    /// The jumps whose descents from the rigid shape run behind the path, the earliest first.
    behind: VecDeque<JumpBehind<'scope, 'model>>,
    /// Whether the next jump's descent from the rigid shape runs behind the path.
    behind_next: bool,
    /// Jumps gone back to.
    pub(super) gone_back: usize,
    /// The most descents that ran behind the path at once.
    pub(super) most_behind: usize,
    /// Jumps allowed within one step ([`MAX_JUMPS_PER_STEP`] but in tests).
    most_jumps_per_step: NonZeroUsize,
}

/// Descents from the rigid shape that run behind the path at once, at most. Each holds a
/// factor's storage of its own, and more threads than twice this machine's two cores would only
/// share them. How many run at once depends on the threads' speed: runs of the 6 × 6 sheet with
/// bands of 16 mm have reached four, of the 10 × 10 template three; at most two was slower on
/// both (`docs/sheet-solver.md`).
pub(super) const MAX_DESCENTS_BEHIND: usize = 4;

/// Which verdicts of the descents behind the path the loading waits for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Waiting {
    /// Those already decided ([`JumpBehind::decided`]), up to the first that is not.
    ForTheDecided,
    /// All of them.
    ForAll,
}

/// Where a jump's descent from the rigid shape runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum RigidShapeDescents {
    /// Behind the path, but beside the other descent at the first jump and after a jump where
    /// it landed lower, as it does at most jumps on some sheets (3 of the 4 of the 5 × 5 sheet
    /// with bands of 16 mm): going back to those would cost more than it saves.
    BehindUnlessTheyLandLower,
    /// Beside the other descent at every jump: what the loading's states must match.
    #[cfg(test)]
    Beside,
    /// Behind the path at every jump met with fewer than `at_most` behind it, waited for only
    /// at the loading's end: going back past increments, and past the jumps met since, wherever
    /// it lands lower, whatever the threads' speed.
    #[cfg(test)]
    AlwaysBehind { at_most: usize },
}

impl RigidShapeDescents {
    /// Whether the descent from the rigid shape runs behind the path at the first jump.
    fn behind_at_first(self) -> bool {
        match self {
            RigidShapeDescents::BehindUnlessTheyLandLower => false,
            #[cfg(test)]
            RigidShapeDescents::Beside => false,
            #[cfg(test)]
            RigidShapeDescents::AlwaysBehind { .. } => true,
        }
    }

    /// Whether it runs behind the path at the jump after one where it did land lower, or not.
    fn behind_after(self, landed_lower: bool) -> bool {
        match self {
            RigidShapeDescents::BehindUnlessTheyLandLower => !landed_lower,
            #[cfg(test)]
            RigidShapeDescents::Beside => false,
            #[cfg(test)]
            RigidShapeDescents::AlwaysBehind { .. } => true,
        }
    }

    /// Whether the loading looks after every step whether the earliest descent behind the path
    /// is done, or else waits for them all at the loading's end.
    fn looks_in(self) -> bool {
        match self {
            RigidShapeDescents::BehindUnlessTheyLandLower => true,
            #[cfg(test)]
            RigidShapeDescents::Beside => true,
            #[cfg(test)]
            RigidShapeDescents::AlwaysBehind { .. } => false,
        }
    }

    /// The most descents that run behind the path at once: a jump met with as many behind runs
    /// both of its descents side by side.
    pub(super) fn at_most_behind(self) -> usize {
        match self {
            RigidShapeDescents::BehindUnlessTheyLandLower => MAX_DESCENTS_BEHIND,
            #[cfg(test)]
            RigidShapeDescents::Beside => 0,
            #[cfg(test)]
            RigidShapeDescents::AlwaysBehind { at_most } => at_most,
        }
    }
}

/// A jump whose descent from the rigid shape still runs, and where the loading goes back to
/// should that one land lower than the landing it went on from.
struct JumpBehind<'scope, 'model> {
    descent: std::thread::ScopedJoinHandle<'scope, (Option<Equilibrium>, usize)>,
    /// What the descent tells and is told.
    watch: Arc<DescentWatch>,
    /// The energy of the landing the loading went on from (N·mm), which it has to undercut.
    energy_to_beat: f64,
    /// Where the jump is (mm), and the energy (N·mm) and force (N) it left, as in [`Jump`].
    length: f64,
    energy_before: f64,
    force_before: f64,
    /// The jumps before it in its step.
    jumps_before: Vec<Jump>,
    /// Where the loading stood.
    place: Place,
    /// The path follower as it stood after the jump.
    bookmark: PathFollower<'model>,
}

impl JumpBehind<'_, '_> {
    /// Whether its descent has ended, or fallen below the landing the loading went on from: it
    /// then lands lower, or fails, and the path need not run on meanwhile.
    fn decided(&self) -> bool {
        self.descent.is_finished() || lower_beyond_round_off(self.watch.energy(), self.energy_to_beat)
    }
}

/// Where the loading goes back to: a jump's landing, lower than the one it went on from, and the
/// jumps of its step up to it.
struct GoBack<'model> {
    landing: Equilibrium,
    jumps: Vec<Jump>,
    place: Place,
    bookmark: PathFollower<'model>,
}

/// Where the loading stands at one of its steps: which step, the increments recorded before it
/// and the jumps of its increment before it.
#[derive(Debug, Clone)]
struct Place {
    step: usize,
    increments: usize,
    increment_jumps: Vec<Jump>,
}

/// One step of the loading: to `to` (mm), within increment `increment`, its last step when
/// `closes`.
#[derive(Debug, Clone, Copy)]
struct LoadingStep {
    to: f64,
    increment: usize,
    closes: bool,
}

impl<'run, 'scope, 'env, 'model: 'scope> DisplacementLoading<'run, 'scope, 'env, 'model> {
    /// A loading of `model` by `solver`, its jumps' descents from the rigid shape (`rigid_shape`,
    /// the free coordinates at a length in mm) run as `descents` says on threads of `scope`, at
    /// most `most_jumps_per_step` jumps a step.
    pub(super) fn new(
        model: &'model BarHingeModel,
        solver: &'run mut PathFollower<'model>,
        rigid_shape: &'env dyn Fn(f64) -> DVector<f64>,
        scope: &'scope std::thread::Scope<'scope, 'env>,
        descents: RigidShapeDescents,
        most_jumps_per_step: NonZeroUsize,
    ) -> Self {
        DisplacementLoading {
            model,
            solver,
            rigid_shape,
            scope,
            descents,
            behind: VecDeque::new(),
            behind_next: descents.behind_at_first(),
            gone_back: 0,
            most_behind: 0,
            most_jumps_per_step,
        }
    }

    /// The increments at `lengths` (mm), from `state` at the first, each told to `watch`.
    ///
    /// It ends: it goes back only to a jump whose descent runs behind the path, and such a jump
    /// is only met after the last one gone back to, later in its step or in a later step. A step
    /// makes at most [`MAX_JUMPS_PER_STEP`] jumps, so the loading goes back at most that many
    /// times a step.
    pub(super) fn run(
        &mut self,
        scene: &SimulationSpec,
        lengths: &[f64],
        state: Equilibrium,
        watch: Watch,
    ) -> Result<Vec<Increment>, SimulationError> {
        let steps: Vec<LoadingStep> = (1..lengths.len())
            .flat_map(|n| {
                let count = scene.steps_per_increment();
                equal_steps(lengths[n - 1], lengths[n], count).enumerate().map(move |(k, to)| LoadingStep {
                    to,
                    increment: n,
                    closes: k + 1 == count,
                })
            })
            .collect();
        let mut increments = Vec::with_capacity(lengths.len());
        increments.push(self.record(lengths[0], &state, Vec::new()));
        report(watch, 0, scene.increments, state.energy()).inspect_err(|_| self.abandon())?;
        let (mut state, mut step, mut jumps, mut increment_jumps) = (state, 0, Vec::new(), Vec::new());
        loop {
            let mut back = None;
            while step < steps.len() {
                let LoadingStep { increment, closes, .. } = steps[step];
                let place = || Place { step, increments: increments.len(), increment_jumps: increment_jumps.clone() };
                match self.next_state(state, std::mem::take(&mut jumps), steps[step], place) {
                    Ok((next, more)) => {
                        state = next;
                        increment_jumps.extend(more);
                    }
                    Err(lost) => match self.wait_behind(Waiting::ForAll) {
                        Some(to_go_back) => {
                            back = Some(to_go_back);
                            break;
                        }
                        None => return Err(lost),
                    },
                }
                if closes {
                    increments.push(self.record(lengths[increment], &state, std::mem::take(&mut increment_jumps)));
                    report(watch, increment, scene.increments, state.energy()).inspect_err(|_| self.abandon())?;
                }
                if self.descents.looks_in()
                    && let Some(to_go_back) = self.wait_behind(Waiting::ForTheDecided)
                {
                    back = Some(to_go_back);
                    break;
                }
                step += 1;
            }
            let Some(GoBack { landing, jumps: before, place, bookmark }) =
                back.or_else(|| self.wait_behind(Waiting::ForAll))
            else {
                return Ok(increments);
            };
            *self.solver = bookmark;
            increments.truncate(place.increments);
            (state, step, jumps, increment_jumps) = (landing, place.step, before, place.increment_jumps);
            self.gone_back += 1;
        }
    }

    /// The increment at `length` (mm) reached in `state`, with its `jumps`.
    fn record(&self, length: f64, state: &Equilibrium, jumps: Vec<Jump>) -> Increment {
        let positions = state.positions();
        Increment {
            length,
            energies: state.assembled.energies,
            force: self.solver.force(state),
            stable: state.stable,
            jumps,
            reverted: self.model.mesh().reverted_cells(&positions),
            positions,
        }
    }

    /// Takes the verdicts of the descents behind the path, the earliest jump's first, as long
    /// as `waiting` allows: where the loading goes back to, at the first that landed lower, the
    /// later ones then abandoned. The Newton iterations of those that did not land lower count
    /// where the loading goes on.
    fn wait_behind(&mut self, waiting: Waiting) -> Option<GoBack<'model>> {
        while let Some(earliest) = self.behind.front() {
            if waiting == Waiting::ForTheDecided && !earliest.decided() {
                return None;
            }
            let behind = self.behind.pop_front().expect("the earliest is there");
            let (landing, iterations) = behind.descent.join().expect("a descent does not panic");
            let Some(landing) =
                landing.filter(|landing| lower_beyond_round_off(landing.energy(), behind.energy_to_beat))
            else {
                // Counted where the loading stands, and where it would go back to at a later jump.
                self.solver.newton_iterations += iterations;
                self.behind.iter_mut().for_each(|later| later.bookmark.newton_iterations += iterations);
                continue;
            };
            // The jumps met since are gone with the path from the other landing.
            self.abandon();
            self.behind_next = self.descents.behind_after(true);
            let mut bookmark = behind.bookmark;
            bookmark.newton_iterations += iterations;
            let mut jumps = behind.jumps_before;
            jumps.push(Jump {
                length: behind.length,
                energy_before: behind.energy_before,
                energy_after: landing.energy(),
                force_before: behind.force_before,
                force_after: self.solver.force(&landing),
            });
            return Some(GoBack { landing, jumps, place: behind.place, bookmark });
        }
        None
    }

    /// Stops the descents behind the path and waits for them to give up.
    fn abandon(&mut self) {
        for behind in &self.behind {
            behind.watch.stop.store(true, Ordering::Relaxed);
        }
        for behind in self.behind.drain(..) {
            // Their landings are not wanted, nor is a panic's message.
            behind.descent.join().ok();
        }
    }

    /// The state at the end of the loading's step `to`, from `state` after the step's `jumps` so
    /// far, and the step's jumps, in order; `place` tells where the loading stands.
    ///
    /// Where the branch ends within the step, the cell jumps there, at the length the smallest
    /// halving could not reach, to a stable state of less energy (settling from where the branch
    /// ended or from the rigid cell; where neither lands lower, leaving the last state along each
    /// of its lowest modes; where that does not either, from farther on, followed back
    /// ([`PathFollower::land_from_beyond`])), and the new branch is followed on to the step's
    /// end. Its energy, not the branch's at the step's end, is what a landing must undercut: a
    /// landing branch may pull harder than the one the cell left. Where a stable branch turns
    /// unstable within the step, the cell leaves its first unstable state along its unstable
    /// modes ([`PathFollower::leave_unstable`]) and follows the branch it lands on.
    fn next_state(
        &mut self,
        state: Equilibrium,
        mut jumps: Vec<Jump>,
        to: LoadingStep,
        place: impl Fn() -> Place,
    ) -> Result<(Equilibrium, Vec<Jump>), SimulationError> {
        let (length, increment) = (to.to, to.increment);
        let mut current = state;
        // Times the branch was taken up again where only Newton's method lost it.
        let mut resumed = 0;
        let state = loop {
            let (last, failed_at, smallest_step) = match self.solver.follow(current, length) {
                Followed::Reached(next) => break next,
                Followed::Ended { last, failed_at, smallest_step } => (last, failed_at, smallest_step),
                // Past a bifurcation a real cell leaves the branch where it turned unstable;
                // where no descent leaves it, the path goes on along it.
                Followed::TurnedUnstable(unstable) => {
                    let at = self.solver.length(&unstable);
                    self.within_jumps_per_step(&jumps, at, increment)?;
                    current = match self.solver.leave_unstable(&unstable, at) {
                        Some(landing) => {
                            jumps.push(self.jump_from_unstable(&unstable, &landing));
                            landing
                        }
                        None => unstable,
                    };
                    continue;
                }
            };
            self.within_jumps_per_step(&jumps, failed_at, increment)?;
            let lost = SimulationError::LostPath { length: failed_at, increment, smallest_step, creases_free: false };
            // The branch's energy at `failed_at`, to first order in the smallest step: its energy
            // where it ended plus the work of that step at its force (N·mm).
            let force_before = self.solver.force(&last);
            let energy_before = last.energy() + force_before * (failed_at - self.solver.length(&last));
            let rigid = (self.rigid_shape)(failed_at);
            let landing = if self.behind_next && self.behind.len() < self.descents.at_most_behind() {
                let watch = Arc::new(DescentWatch::new());
                let mut fork = self.solver.watched_fork(Arc::clone(&watch));
                let descent = self.scope.spawn(move || {
                    let landing = fork.settle(rigid, failed_at);
                    (landing, fork.newton_iterations)
                });
                let near = self.solver.settle_each(vec![last.coordinates.clone()], failed_at).pop().flatten();
                match near.filter(|landing| landing.energy() < energy_before) {
                    Some(near) => {
                        self.behind.push_back(JumpBehind {
                            descent,
                            watch,
                            energy_to_beat: near.energy(),
                            length: failed_at,
                            energy_before,
                            force_before,
                            jumps_before: jumps.clone(),
                            place: place(),
                            bookmark: self.solver.bookmark(),
                        });
                        self.most_behind = self.most_behind.max(self.behind.len());
                        Some(near)
                    }
                    None => {
                        let (landing, iterations) = descent.join().expect("a descent does not panic");
                        self.solver.newton_iterations += iterations;
                        let landing = landing.filter(|landing| landing.energy() < energy_before);
                        self.behind_next = self.descents.behind_after(landing.is_some());
                        landing
                    }
                }
            } else {
                let mut landings =
                    self.solver.settle_each(vec![last.coordinates.clone(), rigid], failed_at).into_iter();
                let (near, far) = (landings.next().flatten(), landings.next().flatten());
                let lower = |landing: &Equilibrium| landing.energy() < energy_before;
                let (near, far) = (near.filter(lower), far.filter(lower));
                let far_lower = match (&near, &far) {
                    (Some(near), Some(far)) => lower_beyond_round_off(far.energy(), near.energy()),
                    (None, far) => far.is_some(),
                    (Some(_), None) => false,
                };
                self.behind_next = self.descents.behind_after(far_lower);
                if far_lower { far } else { near }
            };
            // At a branch point of stiff panels the descent from where the branch ended comes back
            // to it, and the rigid sheet's lies higher: the sheet leaves along its lowest modes.
            // Where that finds nothing lower either, the fold's valley is too flat at `failed_at`,
            // or the branch goes on and only Newton's method lost it.
            let lower = |landing: &Equilibrium| landing.energy() < energy_before;
            let landing = landing
                .or_else(|| self.solver.leave_unstable(&last, failed_at).filter(lower))
                .or_else(|| self.solver.land_from_beyond(&last, failed_at, length, smallest_step, energy_before));
            current = match landing {
                Some(landing) => landing,
                None if resumed < MAX_RESUMES_PER_STEP => {
                    resumed += 1;
                    current = self.solver.settle_on_branch(&last, failed_at).ok_or(lost)?;
                    continue;
                }
                None => return Err(lost),
            };
            jumps.push(Jump {
                length: failed_at,
                energy_before,
                energy_after: current.energy(),
                force_before,
                force_after: self.solver.force(&current),
            });
        };
        // A step that starts unstable (the loading's first, or one no descent left) goes on
        // unstable; a real cell leaves it.
        if !state.stable
            && let Some(landing) = self.solver.leave_unstable(&state, self.solver.length(&state))
        {
            jumps.push(self.jump_from_unstable(&state, &landing));
            return Ok((landing, jumps));
        }
        Ok((state, jumps))
    }

    /// The jump from the unstable equilibrium `unstable` to `landing`, at its length.
    fn jump_from_unstable(&self, unstable: &Equilibrium, landing: &Equilibrium) -> Jump {
        Jump {
            length: self.solver.length(unstable),
            energy_before: unstable.energy(),
            energy_after: landing.energy(),
            force_before: self.solver.force(unstable),
            force_after: self.solver.force(landing),
        }
    }

    /// [`SimulationError::TooManyJumps`] where the step's `jumps` so far are as many as a step
    /// may make and the cell would jump once more, at `length` (mm).
    fn within_jumps_per_step(&self, jumps: &[Jump], length: f64, increment: usize) -> Result<(), SimulationError> {
        match (jumps.first(), jumps.last()) {
            (Some(first), Some(last)) if jumps.len() >= self.most_jumps_per_step.get() => {
                Err(SimulationError::TooManyJumps {
                    jumps: jumps.len(),
                    first: first.length,
                    last: last.length,
                    length,
                    increment,
                })
            }
            _ => Ok(()),
        }
    }
}
