//! One simulation of a scene: the loading schedule, the choice between the rigid and the
//! bar-and-hinge model and between displacement control ([`DisplacementLoading`]) and force
//! control, what each increment records (jumps included), the stable states the loading passes
//! and, under force control, its limit points.

use super::SimulationSpec;
use super::arc_length::{ForceFollower, LoadedState};
use super::cover_approach::{CoverApproach, cover_approaches};
use super::displacement_loading::{DisplacementLoading, MAX_JUMPS_PER_STEP, RigidShapeDescents};
use super::dynamics::{RELEASE_OVERLOAD, Release, Snap, snap};
use super::effects::nodal_weights;
use super::force_landing::ForceLanding;
use super::limit_points::{LimitPoint, limit_points};
use super::mesh::CellMesh;
use super::model::{BarHingeModel, EffectEnergies, coordinates_of};
use super::panel_crossings::panel_crossings;
use super::path::{Equilibrium, NoConvergence, PathFollower, fixed_node};
use super::rigid::RigidModel;
use super::scene::step_count;
use crate::design::{Design, Effect, Loading, Mesh};
use crate::pattern::{Crease, MorphCell, sheet_positions};
use nalgebra::{DVector, Vector3};
use std::num::NonZeroUsize;
use std::ops::ControlFlow;

/// Force, as a fraction of the largest along the loading, below which the cell counts as at
/// rest. Round-off in stiff panel bars is of the order of their stiffness times machine epsilon:
/// measured 1.2e-7 N at rest with E_p = 1e8 MPa, against 24 N at most along the loading.
const STATIONARY_FORCE_FRACTION: f64 = 1e-6;
/// Arc-length steps allowed per scheduled increment under force control, halvings included.
pub const MAX_ARC_STEPS_PER_INCREMENT: usize = 8;
/// Under a dead weight, a sheet's step that turns unstable is halved down to this fraction of
/// the nominal step before the sheet snaps from the state before it: six halvings.
const TURN_LOCATED_FRACTION: f64 = 1.0 / 64.0;
/// Times an arc-length step may be halved before the solver gives up.
const MAX_ARC_HALVINGS: u32 = 12;

/// Which model answered the scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelKind {
    /// The analytical rigid-origami model: the scene lists no panel compliance.
    Rigid,
    /// The bar-and-hinge model with this panel mesh.
    BarAndHinge(Mesh),
}

impl ModelKind {
    /// A sentence for reports.
    pub fn describe(self) -> String {
        match self {
            ModelKind::Rigid => "the analytical rigid model: the scene lists no panel compliance, and the rigid model \
                                 contains every effect it asks for"
                .into(),
            ModelKind::BarAndHinge(mesh) => format!("the bar-and-hinge model, {mesh:?} panels"),
        }
    }
}

/// The state after one increment of L.
#[derive(Debug, Clone, PartialEq)]
pub struct Increment {
    /// Cell length L (mm).
    pub length: f64,
    /// Energy per effect (N·mm), in [`crate::design::Effect::ALL`] order.
    pub energies: EffectEnergies,
    /// The reaction force dU/dL (N).
    pub force: f64,
    /// Whether the state is stable with L held (the rigid model's states always count as such).
    pub stable: bool,
    /// The jumps the cell made on its way to this state within the increment, in order: more
    /// than one where a branch it landed on ended again before the increment's end.
    pub jumps: Vec<Jump>,
    /// Node positions (mm).
    pub positions: Vec<Vector3<f64>>,
    /// Which cells are on the reverted branch, row by row ([`CellMesh::reverted_cells`]).
    pub reverted: Vec<bool>,
}

impl Increment {
    /// Whether the cell reached this state by a jump.
    pub fn jumped(&self) -> bool {
        !self.jumps.is_empty()
    }
}

/// A jump at a fixed L, from an equilibrium the cell cannot keep to a stable one of less energy:
/// from the first unstable state where a stable branch turns unstable, or from the end of a
/// branch, within the increment, after which the cell follows the branch it landed on to the
/// increment's L.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jump {
    /// The length it jumped at (mm): where the branch ended or turned unstable, to within the
    /// smallest step.
    pub length: f64,
    /// The energy of the state it left (N·mm); at a branch's end, the branch's energy where it
    /// ended plus the work of the smallest step at its force.
    pub energy_before: f64,
    /// The energy of the state it landed on, at the same length (N·mm).
    pub energy_after: f64,
    /// The reaction force of the state it left (N); at a branch's end, where the branch ended,
    /// within the smallest step.
    pub force_before: f64,
    /// The reaction force of the state it landed on (N): with the length held, the force drop
    /// of the snap is `force_after − force_before`.
    pub force_after: f64,
}

impl Increment {
    /// Total energy (N·mm).
    pub fn energy(&self) -> f64 {
        self.energies.total()
    }
}

/// The branch of a sheet's row, from its cells'.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RowBranch {
    /// Every cell expanded.
    Expanded,
    /// Every cell reverted.
    Reverted,
    /// Its cells on both branches, `reverted` of them reverted.
    Parted {
        /// How many cells of the row are reverted.
        reverted: usize,
    },
}

impl std::fmt::Display for RowBranch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RowBranch::Expanded => f.write_str("expanded"),
            RowBranch::Reverted => f.write_str("reverted"),
            RowBranch::Parted { reverted: 1 } => f.write_str("parted (1 cell reverted)"),
            RowBranch::Parted { reverted } => write!(f, "parted ({reverted} cells reverted)"),
        }
    }
}

/// Where rows change branch between two increments: the snap of a row, or of several at once.
#[derive(Debug, Clone, PartialEq)]
pub struct RowSnap {
    /// The increment reached by it.
    pub increment: usize,
    /// Length there (mm).
    pub length: f64,
    /// The rows that changed, with the branch each reached.
    pub rows: Vec<(usize, RowBranch)>,
    /// The reaction force at the increments before and after (N).
    pub force: [f64; 2],
    /// The energy at the increments before and after (N·mm): under a prescribed length, a drop
    /// is a snap.
    pub energy: [f64; 2],
}

/// A whole loading.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationRun {
    /// The model used.
    pub kind: ModelKind,
    /// The mesh the frames are drawn on (for the rigid model, the panels split as the scene says).
    pub mesh: CellMesh,
    /// Increment 0 (the start) to `increments`.
    pub increments: Vec<Increment>,
    /// The increments written as FOLD frames: the scene's frames (under force control, the
    /// steps nearest their scheduled lengths).
    pub frames: Vec<usize>,
    /// Newton iterations over the whole loading (0 for the rigid model): those of the states it
    /// reports, the descents of its jumps included, and not those of a path followed from a
    /// landing it went back from ([`SimulationRun::jumps_gone_back`]).
    pub newton_iterations: usize,
    /// Jumps the loading went back to, the descent from the rigid shape having landed lower than
    /// the other one, from whose landing the path had run on meanwhile (for cost reports).
    pub jumps_gone_back: usize,
    /// The most descents from the rigid shape that ran behind the path at once (for cost
    /// reports).
    pub descents_behind_at_most: usize,
    /// Under force control, where a cell's applied force passes an extreme (empty under
    /// displacement control, and on a sheet, whose snaps are [`SimulationRun::dead_load_snaps`]).
    pub limit_points: Vec<LimitPoint>,
    /// With `gravity`: what the layers weigh and how far the cell sags under it.
    pub self_weight: Option<SelfWeight>,
    /// With `cover_contact`: how close the covers come across each crease (empty without it).
    pub cover_approaches: Vec<CoverApproach>,
    /// With `dynamics`: the snap in time released as the first of [`SimulationRun::dead_load_snaps`],
    /// if the loading has one.
    pub snap: Option<Snap>,
    /// How the loading reached its start from rest.
    pub lead_in: LeadIn,
    /// Where the loading's path ended.
    pub end: PathEnd,
    /// Under force control, where the cell or sheet snaps as a dead weight presses it: a cell's
    /// first snap, where its path turns unstable under the force; each of a sheet's, whose
    /// loading goes on from each landing.
    pub dead_load_snaps: Vec<DeadLoadSnap>,
}

/// Where a cell or sheet pressed by a dead weight snaps and lands: released from the last state
/// stable under the force, the force where the path turns unstable held
/// ([`super::force_landing`]).
#[derive(Debug, Clone, PartialEq)]
pub struct DeadLoadSnap {
    /// L of the state it snaps from (mm).
    pub from: f64,
    /// The force held (N): where the path turns unstable, [`RELEASE_OVERLOAD`] beyond it, as the
    /// snap in time is released (see [`release_force`]).
    pub force: f64,
    /// The stable state under that force it lands on; `None` where the descent found none, or
    /// went past where the cell or sheet folds flat.
    pub landing: Option<Increment>,
    /// Where the descent went instead (L, mm), past the lengths where the cell or sheet folds
    /// flat: the weight presses it through flat, where the model has no contact between panels.
    pub past_flat: Option<f64>,
}

/// Where a loading's path ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PathEnd {
    /// At the loading's end.
    Reached,
    /// Under force control, back past the loading's start, where the path turned round.
    TurnedBack,
    /// Under a dead weight, a sheet's, where the descent from a snap found no stable state to
    /// land on, or went past where the sheet folds flat ([`DeadLoadSnap::past_flat`]).
    NotLanded,
    /// Under force control, where its arc-length steps ran out, short of the loading's end:
    /// the most allowed, `steps`, taken.
    StepsUsed {
        /// The arc-length steps taken.
        steps: usize,
    },
}

/// What gravity does to the cell at rest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SelfWeight {
    /// The weight of every layer together (N).
    pub weight: f64,
    /// The largest node displacement at rest under that weight, from the unloaded rest state
    /// (mm); `None` for the rigid model, whose panels cannot sag.
    pub sag: Option<f64>,
}

/// The layers' total weight (N) on `mesh` at rest (`rest`), when `scene` lists gravity.
fn layers_weight(scene: &SimulationSpec, mesh: &CellMesh, rest: &[Vector3<f64>]) -> Option<f64> {
    scene.has(Effect::Gravity).then(|| nodal_weights(mesh, rest, &scene.self_weight).iter().sum())
}

/// The bar-and-hinge model of `design`: its cell's, or its whole sheet's.
fn model_of(design: &Design, scene: &SimulationSpec) -> BarHingeModel {
    if design.tessellation().is_sheet() {
        BarHingeModel::of_sheet(design, scene)
    } else {
        BarHingeModel::new(design, scene)
    }
}

/// Where a snap starts: the last stable state before the path first turns unstable under the
/// force, and the limit point there (the one nearest it in L).
fn release_point<'a>(increments: &'a [Increment], points: &'a [LimitPoint]) -> Option<(&'a Increment, &'a LimitPoint)> {
    let first_unstable = increments.iter().position(|s| !s.stable)?;
    let release = &increments[first_unstable.checked_sub(1)?];
    let point =
        points.iter().min_by(|a, b| (a.length - release.length).abs().total_cmp(&(b.length - release.length).abs()))?;
    Some((release, point))
}

/// The covers' approach over `increments`, with `cover_contact`.
fn approaches(scene: &SimulationSpec, mesh: &CellMesh, increments: &[Increment]) -> Vec<CoverApproach> {
    let states: Vec<(f64, &[Vector3<f64>])> = increments.iter().map(|s| (s.length, s.positions.as_slice())).collect();
    cover_approaches(mesh, &scene.cover_sections, &states)
}

/// The largest distance (mm) between the nodes of `state` and the unloaded `rest`.
fn largest_displacement(state: &Equilibrium, rest: &[Vector3<f64>]) -> f64 {
    state.positions().iter().zip(rest).map(|(x, r)| (x - r).norm()).fold(0.0, f64::max)
}

impl SimulationRun {
    /// The loading's states in order as (L in mm, energy in N·mm, force in N): each increment's
    /// end, after the states each of its jumps leaves and lands on, so that a curve through them
    /// drops at a snap's own length instead of cutting across the increment.
    pub fn load_points(&self) -> Vec<(f64, f64, f64)> {
        let mut points = Vec::with_capacity(self.increments.len());
        for step in &self.increments {
            for jump in &step.jumps {
                points.push((jump.length, jump.energy_before, jump.force_before));
                points.push((jump.length, jump.energy_after, jump.force_after));
            }
            points.push((step.length, step.energy(), step.force));
        }
        points
    }

    /// The branch of every row at `step`.
    pub fn row_branches(&self, step: &Increment) -> Vec<RowBranch> {
        self.row_branches_of(&step.reverted)
    }

    /// Each row's branch, row 1 first, from whether each cell is reverted (`reverted`, cell by
    /// cell, row by row).
    pub fn row_branches_of(&self, reverted: &[bool]) -> Vec<RowBranch> {
        reverted
            .chunks(self.mesh.pattern.shape[1])
            .map(|cells| match cells.iter().filter(|&&reverted| reverted).count() {
                0 => RowBranch::Expanded,
                n if n == cells.len() => RowBranch::Reverted,
                reverted => RowBranch::Parted { reverted },
            })
            .collect()
    }

    /// How many creases are within `within` (rad) of folding flat at each increment
    /// ([`CellMesh::creases_folded_flat`]).
    pub fn creases_folded_flat(&self, within: f64) -> Vec<usize> {
        self.increments.iter().map(|step| self.mesh.creases_folded_flat(&step.positions, within)).collect()
    }

    /// The panels of each pair of triangles, of panels that share no crease, that cross each
    /// other at each increment ([`panel_crossings`]): states the model reaches only because it
    /// has no contact between them.
    pub fn panel_crossings(&self) -> Vec<Vec<[usize; 2]>> {
        self.increments.iter().map(|step| panel_crossings(&self.mesh, &step.positions)).collect()
    }

    /// Every change of the rows' branches along the loading, in order.
    pub fn row_snaps(&self) -> Vec<RowSnap> {
        let branches: Vec<Vec<RowBranch>> = self.increments.iter().map(|step| self.row_branches(step)).collect();
        (1..self.increments.len())
            .filter_map(|n| {
                let rows: Vec<(usize, RowBranch)> = branches[n]
                    .iter()
                    .zip(&branches[n - 1])
                    .enumerate()
                    .filter(|(_, (now, before))| now != before)
                    .map(|(row, (&now, _))| (row, now))
                    .collect();
                (!rows.is_empty()).then(|| RowSnap {
                    increment: n,
                    length: self.increments[n].length,
                    rows,
                    force: [self.increments[n - 1].force, self.increments[n].force],
                    energy: [self.increments[n - 1].energy(), self.increments[n].energy()],
                })
            })
            .collect()
    }

    /// The cell lengths (mm) where the energy has a local minimum along the loading: the stable
    /// states it passes. They are where the slope of the energy along the loading, F·dL, turns
    /// from negative to positive, interpolated linearly between increments; an increment where
    /// the force vanishes (as at rest) is one itself. A minimum beyond the loading's ends is not
    /// counted.
    pub fn energy_minima(&self) -> Vec<f64> {
        let steps = &self.increments;
        let last = steps.len() - 1;
        if last == 0 {
            return Vec::new();
        }
        let direction = (steps[last].length - steps[0].length).signum();
        let largest_force = steps.iter().map(|s| s.force.abs()).fold(0.0, f64::max);
        let tolerance = STATIONARY_FORCE_FRACTION * largest_force;
        // The sign of dU along the loading at each increment, 0 where the force vanishes.
        let sign: Vec<i8> = steps
            .iter()
            .map(|s| {
                let slope = s.force * direction;
                if slope.abs() <= tolerance { 0 } else { slope.signum() as i8 }
            })
            .collect();
        let mut minima = Vec::new();
        for n in 0..=last {
            let falls_before = n == 0 || sign[n - 1] < 0;
            let rises_after = n == last || sign[n + 1] > 0;
            if sign[n] == 0 && falls_before && rises_after && (n > 0 || sign[1] > 0) && (n < last || sign[last - 1] < 0)
            {
                minima.push(steps[n].length);
            }
            if n < last && sign[n] < 0 && sign[n + 1] > 0 {
                let (a, b) = (steps[n].force * direction, steps[n + 1].force * direction);
                minima.push(steps[n].length + (steps[n + 1].length - steps[n].length) * a / (a - b));
            }
        }
        minima
    }
}

/// Why a simulation stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimulationError {
    /// The solver found no way on.
    #[error(
        "the bar-and-hinge solver lost the equilibrium path at L = {length:.4} mm ({}), even with steps of \
         {smallest_step:.2e} mm, and found no stable state of lower energy to jump to, from there, from the rigid cell's shape, \
         along its lowest modes or from farther on; the panels may be too soft for this cell (raise simulation.bending_ratio or \
         simulation.panel_modulus), or so much stiffer than its creases that double precision cannot balance them (lower \
         them), or simulate up to this L{}",
        which_increment(*.increment),
        free_creases_hint(*.creases_free)
    )]
    LostPath {
        /// Where it stopped (mm).
        length: f64,
        /// The increment it was solving; 0 at rest and on the way from it to the loading's start.
        increment: usize,
        /// The smallest step tried (mm).
        smallest_step: f64,
        /// Whether the scene leaves the creases free (no `fold_hinges`); [`simulate`] sets it.
        creases_free: bool,
    },
    /// The sheet's branches ended more often within one step of the loading than the run
    /// follows: its cells snap one after another faster than the steps resolve.
    #[error(
        "the sheet jumped {jumps} times within one step of the loading (increment {increment}), from L = {first:.4} to \
         {last:.4} mm, the most morphcut follows in one step, and its branch ended again at L = {length:.4} mm: its cells \
         snap one after another faster than the loading's steps resolve; shorten the steps (raise simulation.increments \
         above 120: a step is one increment, or 1/120 of the range from rest to reverted where that is shorter), stiffen \
         the panels (raise simulation.bending_ratio or simulation.panel_modulus), or simulate up to this L"
    )]
    TooManyJumps {
        /// The jumps made within the step.
        jumps: usize,
        /// Where the first of them was (mm).
        first: f64,
        /// Where the last of them was (mm).
        last: f64,
        /// Where the branch ended once more (mm).
        length: f64,
        /// The increment the step belongs to.
        increment: usize,
    },
    /// The watcher stopped the run (Ctrl-C).
    #[error("interrupted after increment {increment} of {total}; nothing was written")]
    Interrupted {
        /// The last increment done.
        increment: usize,
        /// The loading's increments.
        total: usize,
    },
}

/// How far a run is, after an increment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunProgress {
    /// Increments done (under force control, the share of the loading's length covered).
    pub done: usize,
    /// The loading's increments.
    pub total: usize,
    /// The energy of the state reached (N·mm).
    pub energy: f64,
}

/// Told of every increment as the run goes; `Break` stops it with
/// [`SimulationError::Interrupted`].
pub type Watch<'a> = &'a mut dyn FnMut(RunProgress) -> ControlFlow<()>;

/// A watcher that lets every run go to its end.
pub fn unwatched(_: RunProgress) -> ControlFlow<()> {
    ControlFlow::Continue(())
}

/// Tells `watch` of an increment done: the run's error when it says stop.
pub(super) fn report(watch: Watch, done: usize, total: usize, energy: f64) -> Result<(), SimulationError> {
    match watch(RunProgress { done, total, energy }) {
        ControlFlow::Continue(()) => Ok(()),
        ControlFlow::Break(()) => Err(SimulationError::Interrupted { increment: done, total }),
    }
}

/// The cell lengths of the scene's increments, start to end.
pub fn schedule(scene: &SimulationSpec) -> Vec<f64> {
    let [from, to] = scene.lengths;
    (0..=scene.increments).map(|n| from + (to - from) * n as f64 / scene.increments as f64).collect()
}

/// Runs `scene` on `design`, telling `watch` of each increment.
pub fn simulate(design: &Design, scene: &SimulationSpec, watch: Watch) -> Result<SimulationRun, SimulationError> {
    let run = if scene.needs_bar_and_hinge() && scene.loading == Loading::Force {
        force_controlled(design, scene, watch)
    } else if scene.needs_bar_and_hinge() {
        bar_and_hinge(design, scene, watch)
    } else {
        rigid(design, scene, watch)
    };
    run.map_err(|err| match err {
        SimulationError::LostPath { length, increment, smallest_step, .. } => {
            SimulationError::LostPath { length, increment, smallest_step, creases_free: !scene.has(Effect::FoldHinges) }
        }
        other => other,
    })
}

fn rigid(design: &Design, scene: &SimulationSpec, watch: Watch) -> Result<SimulationRun, SimulationError> {
    let cell = MorphCell::of(design.pattern());
    let mesh = CellMesh::new(&cell, scene.mesh);
    let lengths = schedule(scene);
    let model = RigidModel::new(design, scene);
    let mut increments = Vec::with_capacity(lengths.len());
    for (n, &length) in lengths.iter().enumerate() {
        let (energies, force) = model.state(length);
        let positions = rigid_positions(&mesh, &cell, length);
        let reverted = mesh.reverted_cells(&positions);
        increments.push(Increment { length, energies, force, stable: true, jumps: Vec::new(), positions, reverted });
        report(watch, n, scene.increments, energies.total())?;
    }
    let frames = scene.frames.clone();
    // Force control on the rigid cell is its force-length curve read the other way.
    let limit_points = match scene.loading {
        Loading::Displacement => Vec::new(),
        Loading::Force => limit_points(
            &increments.iter().map(|s| ((s.length - lengths[0]).abs(), s.length, s.force)).collect::<Vec<_>>(),
        ),
    };
    let rest = mesh.rigid_positions(&cell, &cell.at(cell.rest_s()));
    let self_weight = layers_weight(scene, &mesh, &rest).map(|weight| SelfWeight { weight, sag: None });
    let cover_approaches = approaches(scene, &mesh, &increments);
    Ok(SimulationRun {
        kind: ModelKind::Rigid,
        mesh,
        increments,
        frames,
        newton_iterations: 0,
        jumps_gone_back: 0,
        descents_behind_at_most: 0,
        limit_points,
        self_weight,
        cover_approaches,
        snap: None,
        lead_in: LeadIn::Driven,
        end: PathEnd::Reached,
        dead_load_snaps: Vec::new(),
    })
}

/// The rigid cell's node positions at cell length `length` (mm), with X's far end where it is at
/// rest, as the bar-and-hinge supports hold it.
fn rigid_positions(mesh: &CellMesh, cell: &MorphCell, length: f64) -> Vec<Vector3<f64>> {
    let x_end = |s: f64| cell.at(s).creases[Crease::X.index()] * cell.a();
    let s = cell.s_at_length(length).expect("validated lengths lie on the path");
    let shift = x_end(cell.rest_s()) - x_end(s);
    let mut positions = mesh.rigid_positions(cell, &cell.at(s));
    positions.iter_mut().for_each(|p| *p += shift);
    positions
}

/// [`uniform_positions`] as the model's coordinates: where a jump's landing is first sought,
/// and where a loading's start is set down when the way there from rest is lost.
fn rigid_coordinates(model: &BarHingeModel, cell: &MorphCell, length: f64) -> DVector<f64> {
    coordinates_of(&uniform_positions(model, cell, length))
}

/// Where a jump's landing is first sought at length `length` (mm): the rigid cell, or the rigid
/// sheet with every row in the same state, its fixed end where it is at rest.
fn uniform_positions(model: &BarHingeModel, cell: &MorphCell, length: f64) -> Vec<Vector3<f64>> {
    let mesh = model.mesh();
    let pattern = &mesh.pattern;
    let rows = pattern.shape[0];
    if pattern.cell_vertices.len() == 1 {
        return rigid_positions(mesh, cell, length);
    }
    let s = cell.s_at_length(length / rows as f64).expect("validated lengths lie on the path");
    let (vertices, _) = sheet_positions(cell, pattern, &vec![cell.at(s); rows], &vec![1.0; rows]);
    let mut positions = mesh.node_positions(&vertices);
    let fixed = fixed_node(pattern);
    let shift = model.rest_positions()[fixed] - positions[fixed];
    positions.iter_mut().for_each(|p| *p += shift);
    positions
}

fn bar_and_hinge(design: &Design, scene: &SimulationSpec, watch: Watch) -> Result<SimulationRun, SimulationError> {
    bar_and_hinge_with(design, scene, watch, RigidShapeDescents::BehindUnlessTheyLandLower, MAX_JUMPS_PER_STEP)
}

/// [`bar_and_hinge`], each jump's descent from the rigid shape run as `descents` says, at most
/// `most_jumps_per_step` jumps a step.
fn bar_and_hinge_with(
    design: &Design,
    scene: &SimulationSpec,
    watch: Watch,
    descents: RigidShapeDescents,
    most_jumps_per_step: NonZeroUsize,
) -> Result<SimulationRun, SimulationError> {
    let model = model_of(design, scene);
    let mut solver = PathFollower::new(&model, scene.tolerance);
    let lengths = schedule(scene);
    let rest = solver.rest();
    let rest_length = solver.length(&rest);
    let rest = equilibrium_at_rest(&mut solver, rest, rest_length)?;
    let self_weight = layers_weight(scene, model.mesh(), model.rest_positions())
        .map(|weight| SelfWeight { weight, sag: Some(largest_displacement(&rest, model.rest_positions())) });
    let cell = MorphCell::of(design.pattern());
    let rigid_shape = |length: f64| rigid_coordinates(&model, &cell, length);
    // A loading that does not start at rest is first driven there from rest, in steps no
    // larger than its own.
    let step = (lengths[1] - lengths[0]).abs();
    let lead_in_steps = step_count(rest_length, lengths[0], scene.longest_step.min(step));
    let (state, lead_in) = lead_in(&mut solver, rest, lengths[0], lead_in_steps, &rigid_shape)?;
    let (increments, jumps_gone_back, descents_behind_at_most) = std::thread::scope(|scope| {
        let mut loading =
            DisplacementLoading::new(&model, &mut solver, &rigid_shape, scope, descents, most_jumps_per_step);
        loading
            .run(scene, &lengths, state, watch)
            .map(|increments| (increments, loading.gone_back, loading.most_behind))
    })?;
    let newton_iterations = solver.newton_iterations;
    Ok(SimulationRun {
        kind: ModelKind::BarAndHinge(scene.mesh),
        cover_approaches: approaches(scene, model.mesh(), &increments),
        mesh: model.mesh().clone(),
        increments,
        frames: scene.frames.clone(),
        newton_iterations,
        jumps_gone_back,
        descents_behind_at_most,
        limit_points: Vec::new(),
        self_weight,
        snap: None,
        lead_in,
        end: PathEnd::Reached,
        dead_load_snaps: Vec::new(),
    })
}

/// Force control on the bar-and-hinge model: from the loading's start (reached under
/// displacement control, at the force it takes there), arc-length steps of the scheduled
/// increment's size until L passes the loading's end. Frames are the steps nearest the scheduled
/// frames' lengths.
fn force_controlled(design: &Design, scene: &SimulationSpec, watch: Watch) -> Result<SimulationRun, SimulationError> {
    let model = model_of(design, scene);
    let lengths = schedule(scene);
    let mut lead = PathFollower::new(&model, scene.tolerance);
    let rest = lead.rest();
    let rest_length = lead.length(&rest);
    let rest = equilibrium_at_rest(&mut lead, rest, rest_length)?;
    let self_weight = layers_weight(scene, model.mesh(), model.rest_positions())
        .map(|weight| SelfWeight { weight, sag: Some(largest_displacement(&rest, model.rest_positions())) });
    let cell = MorphCell::of(design.pattern());
    let rigid_shape = |length: f64| rigid_coordinates(&model, &cell, length);
    let (start, lead_in) = lead_in(&mut lead, rest, lengths[0], 1, &rigid_shape)?;
    let mut solver = ForceFollower::new(&model, scene.tolerance);
    let mut state = solver.loaded(start);
    let [from, to] = scene.lengths;
    let towards = (to - from).signum();
    let nominal = (to - from).abs() / scene.increments as f64;
    let record = |solver: &ForceFollower, state: &LoadedState| {
        let positions = state.equilibrium.positions();
        Increment {
            length: solver.length(&state.equilibrium),
            energies: state.equilibrium.assembled.energies,
            force: state.force,
            stable: state.equilibrium.stable,
            jumps: Vec::new(),
            reverted: model.mesh().reverted_cells(&positions),
            positions,
        }
    };
    let dead_load = model.mesh().pattern.shape != [1, 1];
    // The lengths between where the cell, or each row of the sheet, folds flat either way.
    let rows = model.mesh().pattern.shape[0] as f64;
    let (low, high) = cell.path_bounds();
    let (shortest, longest) = (rows * cell.length_at(low), rows * cell.length_at(high));
    let folds_within = |length: f64| (shortest..=longest).contains(&length);
    let mut dead_load_snaps = Vec::new();
    let mut landing_iterations = 0;
    let mut increments = vec![record(&solver, &state)];
    let mut arcs = vec![0.0];
    // The states recorded on the path's branch since the start or the last landing: a snap's
    // force is read from them alone, not across a jump.
    let mut on_branch = 1;
    let increments_done = |length: f64| ((length - from) / (to - from) * scene.increments as f64) as usize;
    let mut previous: Option<DVector<f64>> = None;
    let mut arc = nominal;
    let most_steps = MAX_ARC_STEPS_PER_INCREMENT * scene.increments;
    let mut end = PathEnd::StepsUsed { steps: most_steps };
    for _ in 0..most_steps {
        let mut halvings = 0;
        let (next, increment) = loop {
            match solver.step(&state, arc, previous.as_ref(), towards) {
                Some(found) => break found,
                None if halvings < MAX_ARC_HALVINGS => {
                    arc *= 0.5;
                    halvings += 1;
                }
                None => {
                    return Err(SimulationError::LostPath {
                        length: solver.length(&state.equilibrium),
                        increment: increments.len(),
                        smallest_step: arc,
                        creases_free: false,
                    });
                }
            }
        };
        let length = solver.length(&next.equilibrium);
        // Past the loading's end the loading ends there: the part of the step up to it is taken
        // under displacement control, on the same branch, so that a stable state at the end (as
        // rest, for a loading from the reverted state) is one the loading holds. Where that
        // fails, it ends at the last step before, within a step of the end.
        if (length - to) * towards > 0.0 {
            end = PathEnd::Reached;
            let before = state.equilibrium.coordinates.clone();
            if let Ok(end) = lead.advance(state.equilibrium, to) {
                let end = solver.loaded(end);
                let moved = solver.displacement(&before, &end.equilibrium.coordinates);
                arcs.push(arcs.last().copied().unwrap_or(0.0) + moved);
                increments.push(record(&solver, &end));
            }
            break;
        }
        // Back past its start: the loading is done.
        if (length - from) * towards < 0.0 {
            end = PathEnd::TurnedBack;
            break;
        }
        // A sheet under a dead weight leaves the path where it turns unstable under the force,
        // located to within a short step, and lands at that force.
        if dead_load && state.equilibrium.stable && !next.equilibrium.stable {
            if arc > nominal * TURN_LOCATED_FRACTION {
                arc *= 0.5;
                continue;
            }
            let reached = (arcs.last().copied().unwrap_or(0.0) + arc, length, next.force);
            let force = release_force(&path_tail(&increments, &arcs, 2.min(on_branch)), reached, towards);
            let progress = [increments_done(length), scene.increments];
            let coordinates = state.equilibrium.coordinates.clone();
            let (landing, past_flat) =
                land_dead_weight(&solver, coordinates, force, &folds_within, watch, progress, &mut landing_iterations)?;
            let from_length = solver.length(&state.equilibrium);
            let Some(landing) = landing else {
                dead_load_snaps.push(DeadLoadSnap { from: from_length, force, landing: None, past_flat });
                end = PathEnd::NotLanded;
                break;
            };
            let landed = record(&solver, &landing);
            dead_load_snaps.push(DeadLoadSnap {
                from: from_length,
                force,
                landing: Some(landed.clone()),
                past_flat: None,
            });
            let moved = solver.displacement(&state.equilibrium.coordinates, &landing.equilibrium.coordinates);
            arcs.push(arcs.last().copied().unwrap_or(0.0) + moved);
            increments.push(landed);
            on_branch = 1;
            // A landing past the loading's end ends it there: the weight holds it beyond.
            if (solver.length(&landing.equilibrium) - to) * towards >= 0.0 {
                end = PathEnd::Reached;
                break;
            }
            (state, previous, arc) = (landing, None, nominal);
            continue;
        }
        state = next;
        previous = Some(increment);
        arcs.push(arcs.last().copied().unwrap_or(0.0) + arc);
        increments.push(record(&solver, &state));
        on_branch += 1;
        report(watch, increments_done(length), scene.increments, state.equilibrium.energy())?;
        arc = (2.0 * arc).min(nominal);
    }
    let path: Vec<(f64, f64, f64)> = increments.iter().zip(&arcs).map(|(s, &a)| (a, s.length, s.force)).collect();
    let frames = scene
        .frames
        .iter()
        .map(|&n| {
            let target = lengths[n];
            (0..increments.len())
                .min_by(|&a, &b| {
                    (increments[a].length - target).abs().total_cmp(&(increments[b].length - target).abs())
                })
                .expect("the start is recorded")
        })
        .collect();
    // A sheet's path holds its jumps, across which no limit point is read; a cell's is one
    // curve, its limit points read from it, and its first snap landed as a sheet's are.
    let limit_points = if dead_load { Vec::new() } else { limit_points(&path) };
    if !dead_load && let Some((release, point)) = release_point(&increments, &limit_points) {
        let force = point.force * (1.0 + RELEASE_OVERLOAD);
        let progress = [scene.increments, scene.increments];
        let coordinates = coordinates_of(&release.positions);
        let (landing, past_flat) =
            land_dead_weight(&solver, coordinates, force, &folds_within, watch, progress, &mut landing_iterations)?;
        let landing = landing.map(|landed| record(&solver, &landed));
        dead_load_snaps.push(DeadLoadSnap { from: release.length, force, landing, past_flat });
    }
    // The snap in time is released as the first dead-weight snap: a cell's from its first limit
    // point, a sheet's where its path turned unstable; its target is where the descent landed.
    // It tells `watch` of every sample, as of the loading's last increment, and stops when told.
    let first = dead_load_snaps.first();
    let release = first.and_then(|first| increments.iter().find(|step| step.length == first.from));
    let snap = match (scene.dynamics.as_ref(), first, release) {
        (Some(dynamics), Some(first), Some(release)) => {
            let release = Release {
                coordinates: coordinates_of(&release.positions),
                force: first.force,
                target: first.landing.as_ref().map(|landing| landing.length),
            };
            let total = scene.increments;
            let mut stop = |energy: f64| report(watch, total, total, energy).is_err();
            let snapped = snap(&model, &scene.self_weight, release, dynamics, scene.tolerance, &mut stop);
            Some(snapped.ok_or(SimulationError::Interrupted { increment: total, total })?)
        }
        _ => None,
    };
    Ok(SimulationRun {
        kind: ModelKind::BarAndHinge(scene.mesh),
        cover_approaches: approaches(scene, model.mesh(), &increments),
        mesh: model.mesh().clone(),
        increments,
        frames,
        newton_iterations: lead.newton_iterations + solver.newton_iterations + landing_iterations,
        jumps_gone_back: 0,
        descents_behind_at_most: 0,
        limit_points,
        self_weight,
        snap,
        lead_in,
        end,
        dead_load_snaps,
    })
}

/// Where a dead weight of `force` (N) lands the model of `solver` from `coordinates`, the
/// descent telling `watch` of each iteration as of `progress` (increments done, of how many):
/// the landing, `None` where the descent found none or went past the lengths `folds_within`
/// holds, and then where it went (mm). The descent's Newton iterations are added to
/// `iterations`.
fn land_dead_weight(
    solver: &ForceFollower,
    coordinates: DVector<f64>,
    force: f64,
    folds_within: &dyn Fn(f64) -> bool,
    watch: Watch,
    [done, total]: [usize; 2],
    iterations: &mut usize,
) -> Result<(Option<LoadedState>, Option<f64>), SimulationError> {
    let mut descent = ForceLanding::new(solver.model(), solver.unknowns(), force, solver.tolerance());
    let mut interrupted = false;
    let mut stop = |potential: f64| {
        interrupted |= report(watch, done, total, potential).is_err();
        interrupted
    };
    let landing = descent.land(coordinates, &mut stop);
    *iterations += descent.newton_iterations;
    if interrupted {
        return Err(SimulationError::Interrupted { increment: done, total });
    }
    let landing = landing.map(|landed| solver.loaded(landed));
    let past_flat = landing.as_ref().map(|landed| solver.length(&landed.equilibrium)).filter(|&l| !folds_within(l));
    Ok((landing.filter(|_| past_flat.is_none()), past_flat))
}

/// The last `count` states of a traced path as (arc length, L, force): see [`limit_points`].
fn path_tail(increments: &[Increment], arcs: &[f64], count: usize) -> Vec<(f64, f64, f64)> {
    let from = increments.len().saturating_sub(count);
    increments[from..].iter().zip(&arcs[from..]).map(|(step, &arc)| (arc, step.length, step.force)).collect()
}

/// The force a dead weight holds where a path loaded towards `towards` (the sign of the change
/// of L) turns unstable, between the last stable states `stable` and the first unstable one
/// `reached` (each as (arc length, L, force)): the largest in the loading's sense of their
/// forces and, at a limit point, of the parabola's peak through the last three, then
/// [`RELEASE_OVERLOAD`] beyond it. At a limit point the peak lies between the states; at a
/// bifurcation the force still grows, and the unstable state's is the largest.
fn release_force(stable: &[(f64, f64, f64)], reached: (f64, f64, f64), towards: f64) -> f64 {
    let mut path = stable.to_vec();
    path.push(reached);
    let peak = limit_points(&path).into_iter().map(|point| point.force);
    let largest = path.iter().map(|state| state.2).chain(peak).max_by(|a, b| (a * towards).total_cmp(&(b * towards)));
    largest.expect("a state") * (1.0 + RELEASE_OVERLOAD)
}

/// The ends of `count` equal steps of L from `start` to `end` (mm), the last exactly `end`.
pub(super) fn equal_steps(start: f64, end: f64, count: usize) -> impl Iterator<Item = f64> {
    (1..=count).map(move |k| if k == count { end } else { start + (end - start) * k as f64 / count as f64 })
}

/// The equilibrium at the rest length `rest_length` (mm), from the rest state `rest`. The rest
/// state is one when nothing is stressed there; under the layers' weight, or with bands shorter
/// than the rest width, the cell first settles at its rest length: by Newton's method from rest,
/// where that reaches a stable state; otherwise by descending the energy from rest, as the
/// released cell does (Newton's method can reach a saddle: a 3 × 1 sheet with bands of 16 mm
/// started its loading from one); failing that, from the unstable state along its unstable
/// modes.
fn equilibrium_at_rest(
    solver: &mut PathFollower,
    rest: Equilibrium,
    rest_length: f64,
) -> Result<Equilibrium, SimulationError> {
    if rest.balanced {
        return Ok(rest);
    }
    let coordinates = rest.coordinates.clone();
    let newton = match solver.advance(rest, rest_length) {
        Ok(state) if state.stable => return Ok(state),
        other => other,
    };
    if let Some(settled) = solver.settle(coordinates, rest_length) {
        return Ok(settled);
    }
    match newton {
        Ok(unstable) => Ok(solver.leave_unstable(&unstable, rest_length).unwrap_or(unstable)),
        Err(failure) => Err(lost_path(failure, 0)),
    }
}

/// The lost path's hint where the scene lists no fold hinges.
fn free_creases_hint(creases_free: bool) -> &'static str {
    if creases_free {
        ". The scene lists no fold_hinges, so nothing keeps its creases from folding the panels flat onto each other, \
         as a sheet's rows can at no energy; add fold_hinges"
    } else {
        ""
    }
}

/// The increment `increment` in a message: 0 is the rest state and the way from it to the
/// loading's start.
fn which_increment(increment: usize) -> String {
    match increment {
        0 => "before the loading's start: at rest or on the way from it".to_string(),
        n => format!("increment {n}"),
    }
}

/// How a loading reached the length it starts at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LeadIn {
    /// It starts at rest, or was driven there from rest along the path.
    Driven,
    /// Driven from rest, the path was lost at `lost_at` (mm), where the cell would snap on the
    /// way; it was set down in its rigid shape at the start instead, and settled there.
    SetDown {
        /// Where the path from rest was lost (mm).
        lost_at: f64,
    },
}

/// The state a loading starts from at `start` (mm): the settled rest state `rest` driven there in
/// `steps` equal steps, as a hand presses the cell without letting it snap. Where that path is
/// lost, as where the cell would snap on the way, the cell is set down in its rigid shape there
/// (`rigid_shape`, the free coordinates at a length) and settled, as a cell snapped there by hand
/// and let go; only where that finds no stable state either is the lost path the error. A cell
/// of ψ0 = 21.8° with bands at its rest width (K_b/K_f = 65, and 1000), driven from rest to its
/// reverted state, lost its path 0.22 mm (and 7.75 mm) short of it, where the descent from its
/// rigid reverted shape lands on its reverted state.
fn lead_in(
    solver: &mut PathFollower,
    rest: Equilibrium,
    start: f64,
    steps: usize,
    rigid_shape: &dyn Fn(f64) -> DVector<f64>,
) -> Result<(Equilibrium, LeadIn), SimulationError> {
    let rest_length = solver.length(&rest);
    let mut state = rest;
    for length in equal_steps(rest_length, start, steps) {
        match advance(solver, state, length, 0) {
            Ok(next) => state = next,
            Err(lost) => {
                let SimulationError::LostPath { length: lost_at, .. } = lost else { return Err(lost) };
                return match solver.settle(rigid_shape(start), start) {
                    Some(set_down) => Ok((set_down, LeadIn::SetDown { lost_at })),
                    None => Err(lost),
                };
            }
        }
    }
    Ok((state, LeadIn::Driven))
}

fn advance(
    solver: &mut PathFollower,
    state: Equilibrium,
    length: f64,
    increment: usize,
) -> Result<Equilibrium, SimulationError> {
    solver.advance(state, length).map_err(|failure| lost_path(failure, increment))
}

/// The lost path of a Newton `failure` in `increment`; [`simulate`] says whether the creases
/// are free.
fn lost_path(failure: NoConvergence, increment: usize) -> SimulationError {
    SimulationError::LostPath {
        length: failure.length,
        increment,
        smallest_step: failure.smallest_step,
        creases_free: false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::SimulationTable;
    use crate::simulation::displacement_loading::MAX_DESCENTS_BEHIND;

    /// A weight is released at the peak push between the last stable states and the first
    /// unstable one, where the push peaks there, and at the unstable state's, where the push
    /// still grows (a bifurcation): 0.1 % beyond, pushing or pulling as the loading goes.
    #[test]
    fn a_weight_is_released_at_the_largest_force_where_the_path_turns_unstable() {
        // F = −(4 − (s − 1)²) along s: the push peaks at 4 N at s = 1.
        let peaked = [(0.0, 10.0, -3.0), (0.5, 9.5, -3.75)];
        let force = release_force(&peaked, (1.6, 8.4, -3.64), -1.0);
        assert!((force + 4.0 * (1.0 + RELEASE_OVERLOAD)).abs() < 1e-12, "{force}");
        let growing = [(0.0, 10.0, -1.0), (1.0, 9.0, -2.0)];
        assert_eq!(release_force(&growing, (2.0, 8.0, -3.0), -1.0), -3.0 * (1.0 + RELEASE_OVERLOAD));
        // Pulled towards longer L, the largest pull.
        let pulled = [(0.0, 10.0, 1.0), (1.0, 11.0, 2.0)];
        assert_eq!(release_force(&pulled, (2.0, 12.0, 3.0), 1.0), 3.0 * (1.0 + RELEASE_OVERLOAD));
    }

    /// The uniform 4 × 3 template at `bending_ratio`, squeezed from rest in `increments`, its
    /// jumps' descents from the rigid shape run as `descents` says.
    fn squeezed_template(bending_ratio: &str, increments: usize, descents: RigidShapeDescents) -> SimulationRun {
        squeezed_template_watched(bending_ratio, increments, descents, &mut unwatched)
            .expect("the sheet runs to the end")
    }

    /// [`squeezed_template`], told to `watch`.
    fn squeezed_template_watched(
        bending_ratio: &str,
        increments: usize,
        descents: RigidShapeDescents,
        watch: Watch,
    ) -> Result<SimulationRun, SimulationError> {
        let design = Design::from_toml(include_str!("../../templates/sheets/uniform-4x3.toml"), "uniform-4x3").unwrap();
        let keys = format!(
            "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\n\
             bending_ratio = {bending_ratio}\nincrements = {increments}\n"
        );
        let table: SimulationTable = toml::from_str(&keys).unwrap();
        let scene = SimulationSpec::from_table(&table, &design).unwrap();
        bar_and_hinge_with(&design, &scene, watch, descents, MAX_JUMPS_PER_STEP)
    }

    /// A step whose branches end more often than the run follows stops it with an error that
    /// says so, with the jumps' lengths and the branch's end after them, not as a path lost with
    /// no state to land on: the 6 × 6 sheet with bands of 16 mm jumps twice within its 39th
    /// increment, at 144.17 and 143.93 mm, and, allowed one jump a step, stops at the second.
    #[test]
    fn a_step_with_more_jumps_than_the_run_follows_stops_it_saying_so() {
        let text = "[pattern]\nalpha = 60\nbeta = 45\na = 25\nc = 20\nrest_psi = 60\n[tessellation]\nrows = 6\n\
                    columns = 6\n[strings]\nmodulus = 12.0\narea = 3.0\nrest_length = 16.0\n";
        let design = Design::from_toml(text, "6 x 6, bands of 16 mm").unwrap();
        let keys = "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\n\
                    bending_ratio = 100\nincrements = 120\n";
        let scene = SimulationSpec::from_table(&toml::from_str::<SimulationTable>(keys).unwrap(), &design).unwrap();
        let one_a_step = NonZeroUsize::new(1).unwrap();
        let descents = RigidShapeDescents::BehindUnlessTheyLandLower;
        let error = bar_and_hinge_with(&design, &scene, &mut unwatched, descents, one_a_step).expect_err("it stops");
        let SimulationError::TooManyJumps { jumps, first, last, length, increment } = error else {
            panic!("{error}");
        };
        assert_eq!((jumps, increment), (1, 39), "{error}");
        assert!((144.16..144.17).contains(&first) && first == last, "{error}");
        assert!((143.92..143.93).contains(&length), "{error}");
        let message = error.to_string();
        assert!(message.contains("jumped 1 times within one step") && message.contains("simulation.increments"));
    }

    /// Stopped (Ctrl-C) at the increment of a jump whose descent from the rigid shape still runs
    /// behind the path, the run ends there, interrupted.
    #[test]
    fn a_run_stopped_while_a_descent_runs_behind_the_path_ends_interrupted() {
        let beside = squeezed_template("1000", 120, RigidShapeDescents::Beside);
        let first_jump = beside.increments.iter().position(Increment::jumped).expect("a jump");
        let mut stop_there = |progress: RunProgress| {
            if progress.done == first_jump { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
        };
        let always_behind = RigidShapeDescents::AlwaysBehind { at_most: MAX_DESCENTS_BEHIND };
        let stopped = squeezed_template_watched("1000", 120, always_behind, &mut stop_there);
        assert_eq!(stopped.err(), Some(SimulationError::Interrupted { increment: first_jump, total: 120 }));
    }

    /// A loading whose descents from the rigid shape run behind the path reaches the states,
    /// jumps and Newton iterations of one whose descents run side by side, to the bit, though it
    /// goes back to the jumps where that descent lands lower, past the increments recorded since:
    /// on the uniform 4 × 3 template at K_b/K_f = 1000 in 120 increments (it lands lower at 2 of
    /// 3 jumps), and at 10⁵ in 10, where increments hold several jumps; with at most two or four
    /// descents behind the path at once.
    #[test]
    fn descents_behind_the_path_give_the_loading_of_descents_side_by_side() {
        for (bending_ratio, increments) in [("1000", 120), ("1e5", 10)] {
            let beside = squeezed_template(bending_ratio, increments, RigidShapeDescents::Beside);
            assert_eq!(beside.jumps_gone_back, 0);
            assert!(beside.increments.iter().any(|step| step.jumped()), "K_b/K_f = {bending_ratio}: no jump");
            let policies = [
                RigidShapeDescents::AlwaysBehind { at_most: MAX_DESCENTS_BEHIND },
                RigidShapeDescents::AlwaysBehind { at_most: 2 },
                RigidShapeDescents::BehindUnlessTheyLandLower,
            ];
            for descents in policies {
                let behind = squeezed_template(bending_ratio, increments, descents);
                assert_eq!(behind.increments, beside.increments, "K_b/K_f = {bending_ratio}, {descents:?}");
                assert_eq!(
                    behind.newton_iterations, beside.newton_iterations,
                    "K_b/K_f = {bending_ratio}, {descents:?}"
                );
                assert!(behind.descents_behind_at_most <= descents.at_most_behind(), "{descents:?}");
                if let RigidShapeDescents::AlwaysBehind { at_most } = descents {
                    // With every descent behind the path, both loadings reach four behind it at
                    // once: a cap of two holds them back, and one of four is met.
                    assert_eq!(behind.descents_behind_at_most, at_most, "K_b/K_f = {bending_ratio}");
                    // Under the cap of four they go back past increments and queued jumps.
                    if at_most == MAX_DESCENTS_BEHIND {
                        assert!(behind.jumps_gone_back >= 1, "K_b/K_f = {bending_ratio}: never went back");
                    }
                }
            }
        }
    }
}
