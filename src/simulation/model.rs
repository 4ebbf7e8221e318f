//! The assembled bar-and-hinge model of one cell: only the elements of the scene's effects
//! ([`super::effects`]), with the energy per effect, and the total gradient and Hessian in every
//! node coordinate.

use super::SimulationSpec;
use super::effects::{self, Accumulator, EffectElements, ModelContext};
use super::mesh::CellMesh;
use super::stiffness::{BlockPattern, ElementBlocks, Stiffness};
use crate::design::{Design, Effect, Solver};
use crate::pattern::{MorphCell, Tessellation, sheet_positions};
use nalgebra::{DVector, Vector3};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

/// Under `solver = "auto"`, models with at least this many coordinates assemble a sparse
/// stiffness and factor it with sparse LDLᵀ; smaller ones stay dense. Measured by
/// `cargo run --release --example simulation_scale` (docs/simulation-scale.md): a 2 × 3 sheet
/// (177 coordinates) costs about as much either way, a 3 × 3 sheet (255) is a third cheaper
/// sparse, and a cell (39) half again as dear.
pub const SPARSE_FROM_DOFS: usize = 250;

/// A sparse model whose elements add at least this many stiffness entries assembles on two
/// threads, its effects shared between them. Measured on the 10 × 10 sheet (435,000 entries):
/// a median of 1.9 to 2.2 ms per assembly on two threads against 2.6 to 3.4 ms on one. A
/// thread's start costs some tens of microseconds, which a sheet of this size (5 × 5 cells)
/// repays; the crossover itself is not measured.
const TWO_THREADS_FROM_ENTRIES: usize = 100_000;

/// The threads an assembly may take: two where the model is large and sparse
/// ([`TWO_THREADS_FROM_ENTRIES`]), or one. On one thread a large sparse model sums the two
/// threads' shares one after the other, into sums of their own, and adds them as the two threads
/// do: the same numbers to the bit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum AssemblyThreads {
    /// Two, where the model is large enough.
    Two,
    /// One, whatever the model.
    One,
}

/// Energy per effect (N·mm), indexed by [`Effect`]; unlisted effects hold 0.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EffectEnergies([f64; Effect::ALL.len()]);

impl EffectEnergies {
    /// The total energy (N·mm).
    pub fn total(&self) -> f64 {
        self.0.iter().sum()
    }
}

impl std::ops::Index<Effect> for EffectEnergies {
    type Output = f64;
    fn index(&self, effect: Effect) -> &f64 {
        &self.0[effect.index()]
    }
}

impl std::ops::IndexMut<Effect> for EffectEnergies {
    fn index_mut(&mut self, effect: Effect) -> &mut f64 {
        &mut self.0[effect.index()]
    }
}

/// The energy with its gradient (N) and Hessian (N/mm) in the 3 × node-count coordinates.
pub struct Assembled {
    /// Energy per effect.
    pub energies: EffectEnergies,
    /// ∂U/∂x.
    pub gradient: DVector<f64>,
    /// ∂²U/∂x².
    pub hessian: Stiffness,
}

/// The elements of the listed effects, and nothing else.
#[derive(Debug)]
pub struct BarHingeModel {
    mesh: CellMesh,
    rest_positions: Vec<Vector3<f64>>,
    effects: Vec<Box<dyn EffectElements>>,
    /// The sparse stiffness's layout, when the scene's solver is sparse (by [`SPARSE_FROM_DOFS`]
    /// under `auto`).
    sparse: Option<SparseLayout>,
    /// When a sparse model assembles on two threads: the indices in `effects` of each thread's
    /// effects.
    threads: Option<[Vec<usize>; 2]>,
    /// The second threads' sums, kept from one assembly to the next: allocating one afresh in the
    /// thread at every assembly cost about as much as the thread saved. One per assembly at a
    /// time, so that assemblies on other threads (a descent run beside the path) do not wait
    /// for each other.
    second_sums: Mutex<Vec<Accumulator>>,
    /// Assemblies running now, on any thread.
    assemblies: AtomicUsize,
}

/// Where a sparse model's elements add: the stiffness's pattern, every element's blocks in it,
/// and the number of each effect's first element.
#[derive(Debug)]
struct SparseLayout {
    pattern: Arc<BlockPattern>,
    blocks: Arc<ElementBlocks>,
    first_elements: Vec<usize>,
}

impl SparseLayout {
    /// The layout of `effects` on `node_count` nodes.
    fn of(node_count: usize, effects: &[Box<dyn EffectElements>]) -> SparseLayout {
        let each_element =
            |each: &mut dyn FnMut(&[usize])| effects.iter().for_each(|elements| elements.element_nodes(each));
        let pattern = BlockPattern::from_elements(node_count, each_element);
        let blocks = ElementBlocks::of(&pattern, each_element);
        let first_elements = effects
            .iter()
            .scan(0, |count, elements| {
                let first = *count;
                elements.element_nodes(&mut |_| *count += 1);
                Some(first)
            })
            .collect();
        SparseLayout { pattern: Arc::new(pattern), blocks: Arc::new(blocks), first_elements }
    }
}

/// The effects shared between two threads so that each adds about as many stiffness entries:
/// the largest effect first, each to the thread with fewer so far; `None` when they add fewer
/// than [`TWO_THREADS_FROM_ENTRIES`] together, or there is one effect only.
fn shared_between_threads(effects: &[Box<dyn EffectElements>]) -> Option<[Vec<usize>; 2]> {
    let entries: Vec<usize> = effects
        .iter()
        .map(|elements| {
            let mut sum = 0;
            elements.element_nodes(&mut |nodes| sum += 9 * nodes.len() * nodes.len());
            sum
        })
        .collect();
    if entries.iter().sum::<usize>() < TWO_THREADS_FROM_ENTRIES {
        return None;
    }
    let mut order: Vec<usize> = (0..effects.len()).collect();
    order.sort_by_key(|&k| std::cmp::Reverse(entries[k]));
    let (mut threads, mut load) = ([Vec::new(), Vec::new()], [0, 0]);
    for k in order {
        let lighter = usize::from(load[1] < load[0]);
        threads[lighter].push(k);
        load[lighter] += entries[k];
    }
    threads.iter_mut().for_each(|effects| effects.sort_unstable());
    (!threads[1].is_empty()).then_some(threads)
}

impl BarHingeModel {
    /// Assembles the elements of `scene`'s effects for `design`, stress-free in the rest state
    /// except for the strings, which follow the design's W_s.
    pub fn new(design: &Design, scene: &SimulationSpec) -> Self {
        let cell = MorphCell::of(design.pattern());
        let mesh = CellMesh::new(&cell, scene.mesh);
        let rest_positions = mesh.rigid_positions(&cell, &cell.at(cell.rest_s()));
        BarHingeModel::on_mesh(design, scene, mesh, rest_positions)
    }

    /// The model of `design`'s whole sheet, its tessellation's rows × columns cells meshed
    /// together, at rest with every row expanded.
    pub fn of_sheet(design: &Design, scene: &SimulationSpec) -> Self {
        let cell = MorphCell::of(design.pattern());
        let spec = design.tessellation();
        let pattern = Tessellation::sheet(spec.rows, spec.columns);
        let rest = vec![cell.at(cell.rest_s()); spec.rows];
        let (vertices, _) = sheet_positions(&cell, &pattern, &rest, &vec![1.0; spec.rows]);
        let mesh = CellMesh::of(pattern, &vertices, scene.mesh);
        let positions = mesh.node_positions(&vertices);
        BarHingeModel::on_mesh(design, scene, mesh, positions)
    }

    /// The elements of `scene`'s effects on `mesh` (a cell's or a sheet's), stress-free at
    /// `rest_positions` but for the strings.
    pub fn on_mesh(design: &Design, scene: &SimulationSpec, mesh: CellMesh, rest_positions: Vec<Vector3<f64>>) -> Self {
        let context = ModelContext { design, scene, mesh: &mesh, rest: &rest_positions };
        let effects: Vec<Box<dyn EffectElements>> =
            scene.effects.iter().map(|&effect| effects::build(effect, &context)).collect();
        let factored_sparse = match scene.solver {
            Solver::Auto => 3 * mesh.node_count >= SPARSE_FROM_DOFS,
            Solver::Dense => false,
            Solver::Sparse => true,
        };
        let sparse = factored_sparse.then(|| SparseLayout::of(mesh.node_count, &effects));
        let threads = sparse.as_ref().and_then(|_| shared_between_threads(&effects));
        BarHingeModel {
            mesh,
            rest_positions,
            effects,
            sparse,
            threads,
            second_sums: Mutex::new(Vec::new()),
            assemblies: AtomicUsize::new(0),
        }
    }

    /// The mesh.
    pub fn mesh(&self) -> &CellMesh {
        &self.mesh
    }

    /// The sparse stiffness's pattern, or `None` where the stiffness is dense.
    pub fn pattern(&self) -> Option<&BlockPattern> {
        self.sparse.as_ref().map(|layout| layout.pattern.as_ref())
    }

    /// Node positions in the rest state (mm).
    pub fn rest_positions(&self) -> &[Vector3<f64>] {
        &self.rest_positions
    }

    /// How many elements model `effect`: zero for every effect the scene does not list.
    pub fn element_count(&self, effect: Effect) -> usize {
        self.effects.iter().filter(|e| e.effect() == effect).map(|e| e.element_count()).sum()
    }

    /// Energy per effect at positions `x` (N·mm).
    pub fn energies(&self, x: &[Vector3<f64>]) -> EffectEnergies {
        let mut energies = EffectEnergies::default();
        for elements in &self.effects {
            energies[elements.effect()] += elements.energy(x);
        }
        energies
    }

    /// Energy per effect, gradient and Hessian at positions `x`: on two threads when the model
    /// is large and sparse, each summing its effects, their sums added at the end; on one where
    /// another assembly of the model runs meanwhile (a descent beside the path), each on a core
    /// of its own. The numbers are the same to the bit either way ([`AssemblyThreads`]).
    pub fn assemble(&self, x: &[Vector3<f64>]) -> Assembled {
        let others = self.assemblies.fetch_add(1, Ordering::Relaxed);
        let threads = if others == 0 { AssemblyThreads::Two } else { AssemblyThreads::One };
        let assembled = self.assemble_on(x, threads);
        self.assemblies.fetch_sub(1, Ordering::Relaxed);
        assembled
    }

    /// [`BarHingeModel::assemble`] on the threads `threads` allows.
    fn assemble_on(&self, x: &[Vector3<f64>], threads: AssemblyThreads) -> Assembled {
        let mut sum = self.zeros();
        let energies = match &self.threads {
            Some([first, second]) => {
                let kept = self.second_sums.lock().unwrap_or_else(|poisoned| poisoned.into_inner()).pop();
                let mut other = kept.unwrap_or_else(|| self.zeros());
                other.clear();
                let (mut energies, other_energies) = match threads {
                    AssemblyThreads::Two => std::thread::scope(|scope| {
                        let second = scope.spawn(|| self.add_effects(second.iter().copied(), x, &mut other));
                        let first = self.add_effects(first.iter().copied(), x, &mut sum);
                        (first, second.join().expect("an assembly thread panicked"))
                    }),
                    AssemblyThreads::One => (
                        self.add_effects(first.iter().copied(), x, &mut sum),
                        self.add_effects(second.iter().copied(), x, &mut other),
                    ),
                };
                sum.absorb(&other);
                self.second_sums.lock().unwrap_or_else(|poisoned| poisoned.into_inner()).push(other);
                for effect in Effect::ALL {
                    energies[effect] += other_energies[effect];
                }
                energies
            }
            None => self.add_effects(0..self.effects.len(), x, &mut sum),
        };
        Assembled { energies, gradient: sum.gradient, hessian: sum.hessian }
    }

    /// A zero sum in this model's storage.
    fn zeros(&self) -> Accumulator {
        match &self.sparse {
            Some(layout) => Accumulator::sparse(layout.pattern.clone(), layout.blocks.clone()),
            None => Accumulator::new(3 * self.mesh.node_count),
        }
    }

    /// Adds the gradient and Hessian of the effects at `indices` in `effects` into `sum`;
    /// returns their energy per effect.
    fn add_effects(
        &self,
        indices: impl IntoIterator<Item = usize>,
        x: &[Vector3<f64>],
        sum: &mut Accumulator,
    ) -> EffectEnergies {
        let mut energies = EffectEnergies::default();
        for k in indices {
            if let Some(layout) = &self.sparse {
                sum.seek(layout.first_elements[k]);
            }
            let elements = &self.effects[k];
            energies[elements.effect()] += elements.assemble(x, sum);
        }
        energies
    }
}

/// The positions in a flat coordinate vector (x0, y0, z0, x1, …).
pub fn positions_of(u: &DVector<f64>) -> Vec<Vector3<f64>> {
    u.as_slice().chunks_exact(3).map(|p| Vector3::new(p[0], p[1], p[2])).collect()
}

/// The flat coordinate vector (x0, y0, z0, x1, …) of `positions`: [`positions_of`] reversed.
pub(super) fn coordinates_of(positions: &[Vector3<f64>]) -> DVector<f64> {
    DVector::from_iterator(3 * positions.len(), positions.iter().flat_map(|p| p.iter().copied()))
}

/// The model of a `rows` × `columns` sheet of the tests' cell (α = 60°, β = 45°, a = 25 mm,
/// c = 20 mm, ψ = 60° at rest) with the scene's keys `scene`.
#[cfg(test)]
pub(super) fn test_sheet(rows: usize, columns: usize, scene: &str) -> BarHingeModel {
    let design = Design::from_toml(
        &format!(
            "[pattern]\nalpha = 60\nbeta = 45\na = 25\nc = 20\nrest_psi = 60\n[tessellation]\nrows = {rows}\ncolumns = {columns}\n"
        ),
        "sheet",
    )
    .unwrap();
    let table: crate::design::SimulationTable = toml::from_str(scene).unwrap();
    BarHingeModel::of_sheet(&design, &SimulationSpec::from_table(&table, &design).unwrap())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::{Mesh, SimulationTable};
    use crate::numerics::finite_difference::assert_hessian_matches_energy;
    use crate::simulation::EdgeKind;
    use crate::simulation::path::Supports;

    /// Central-difference step on node coordinates (mm).
    const FD_STEP: f64 = 1e-6;
    /// Agreement with central differences, relative to the largest entry.
    const FD_REL_TOL: f64 = 1e-6;

    fn scene(effects: &str, mesh: Mesh) -> (Design, SimulationSpec) {
        let design = Design::default_design();
        let mut table: SimulationTable =
            toml::from_str(&format!("effects = {effects}\nbending_ratio = 10\ncontact_angle = 5")).unwrap();
        table.mesh = mesh;
        let spec = SimulationSpec::from_table(&table, &design).unwrap();
        (design, spec)
    }

    /// A deformed state: the rigid cell part-way along the path with every node nudged.
    fn deformed(model: &BarHingeModel, design: &Design) -> Vec<Vector3<f64>> {
        let cell = MorphCell::of(design.pattern());
        let mut x = model.mesh().rigid_positions(&cell, &cell.at(0.2));
        for (n, p) in x.iter_mut().enumerate() {
            let t = n as f64;
            *p += Vector3::new((0.7 * t).sin(), (1.3 * t).cos(), (0.4 * t).sin()) * 0.3;
        }
        x
    }

    /// Asserts that the assembled gradient and Hessian of `model` at `x` match central
    /// differences of its energy.
    fn assert_matches_central_differences(model: &BarHingeModel, x: &[Vector3<f64>], what: &str) {
        let assembled = model.assemble(x);
        let energy = |x: &[Vector3<f64>]| model.energies(x).total();
        assert!((assembled.energies.total() - energy(x)).abs() < 1e-9);
        let (scale_g, scale_h) = (assembled.gradient.amax(), assembled.hessian.amax());
        for dof in 0..3 * x.len() {
            let (mut plus, mut minus) = (x.to_vec(), x.to_vec());
            plus[dof / 3][dof % 3] += FD_STEP;
            minus[dof / 3][dof % 3] -= FD_STEP;
            let fd = (energy(&plus) - energy(&minus)) / (2.0 * FD_STEP);
            assert!((fd - assembled.gradient[dof]).abs() <= FD_REL_TOL * scale_g, "{what} gradient {dof}");
            let fd_column = (model.assemble(&plus).gradient - model.assemble(&minus).gradient) / (2.0 * FD_STEP);
            for row in 0..3 * x.len() {
                assert!(
                    (fd_column[row] - assembled.hessian.get(row, dof)).abs() <= FD_REL_TOL * scale_h,
                    "{what} hessian {row},{dof}"
                );
            }
        }
        let flat: Vec<f64> = x.iter().flat_map(|p| p.iter().copied()).collect();
        let energy_of = |y: &[f64]| energy(&y.chunks_exact(3).map(Vector3::from_column_slice).collect::<Vec<_>>());
        assert_hessian_matches_energy(energy_of, |i, j| assembled.hessian.get(i, j), &flat, what);
    }

    #[test]
    fn the_assembled_gradient_and_hessian_match_central_differences() {
        for mesh in [Mesh::N5B8, Mesh::N4B5] {
            let (design, spec) =
                scene(r#"["fold_hinges", "strings", "panel_bending", "panel_stretching", "gravity"]"#, mesh);
            let model = BarHingeModel::new(&design, &spec);
            assert!(model.element_count(Effect::Gravity) > 0);
            assert_matches_central_differences(&model, &deformed(&model, &design), &format!("{mesh:?}"));
        }
    }

    #[test]
    fn the_cover_stops_gradient_and_hessian_match_central_differences_in_contact() {
        // 1 mm covers touch across Y before the reverted state; there the stop is engaged.
        let text = "[pattern]\nalpha = 60.0\nbeta = 45.0\na = 25.0\nc = 20.0\nrest_psi = 60.0\n\
                    [fabrication]\ncover_thickness = 1.0\n";
        let design = Design::from_toml(text, "thick covers").unwrap();
        let table: SimulationTable = toml::from_str(
            r#"effects = ["fold_hinges", "cover_contact", "panel_bending", "panel_stretching"]
bending_ratio = 10"#,
        )
        .unwrap();
        let spec = SimulationSpec::from_table(&table, &design).unwrap();
        let model = BarHingeModel::new(&design, &spec);
        assert_eq!(model.element_count(Effect::CoverContact), 4);
        let cell = MorphCell::of(design.pattern());
        let mut x = model.mesh().rigid_positions(&cell, &cell.at(cell.reverted_s()));
        for (n, p) in x.iter_mut().enumerate() {
            let t = n as f64;
            *p += Vector3::new((0.7 * t).sin(), (1.3 * t).cos(), (0.4 * t).sin()) * 0.01;
        }
        assert!(model.energies(&x)[Effect::CoverContact] > 0.0, "the stop is engaged");
        assert_matches_central_differences(&model, &x, "cover contact");
    }

    #[test]
    fn unlisted_effects_have_no_elements_and_no_energy() {
        let (design, spec) = scene(r#"["fold_hinges", "panel_bending", "panel_stretching"]"#, Mesh::N5B8);
        let model = BarHingeModel::new(&design, &spec);
        assert_eq!((model.element_count(Effect::Strings), model.element_count(Effect::Gravity)), (0, 0));
        assert_eq!(model.element_count(Effect::CoverContact), 0);
        assert_eq!((model.element_count(Effect::FoldHinges), model.element_count(Effect::PanelBending)), (4, 16));
        assert_eq!(model.element_count(Effect::PanelStretching), 28);
        let x = deformed(&model, &design);
        let energies = model.energies(&x);
        assert_eq!(
            (energies[Effect::Strings], energies[Effect::Gravity], energies[Effect::CoverContact]),
            (0.0, 0.0, 0.0)
        );
        assert!([Effect::FoldHinges, Effect::PanelBending, Effect::PanelStretching].iter().all(|&e| energies[e] > 0.0));
    }

    /// A large sparse sheet assembles on two threads, and gets what one thread gets: the same
    /// energy of each effect, and the gradient and Hessian to round-off (only the order of the
    /// sums differs); on one thread with its shares summed apart, the same to the bit.
    #[test]
    fn two_threads_assemble_what_one_does() {
        let model = test_sheet(
            5,
            5,
            "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\nbending_ratio = 100\nsolver = \"sparse\"",
        );
        let Some([first, second]) = &model.threads else { panic!("a 5 x 5 sheet assembles on two threads") };
        assert!(!first.is_empty() && !second.is_empty());
        let mut x = model.rest_positions().to_vec();
        for (n, p) in x.iter_mut().enumerate() {
            *p += Vector3::new((0.7 * n as f64).sin(), (1.3 * n as f64).cos(), 0.0) * 0.2;
        }
        let two = model.assemble(&x);
        // On one thread the shares are summed apart and added as on two: the same bits.
        let on_one = model.assemble_on(&x, AssemblyThreads::One);
        assert_eq!(on_one.energies, two.energies);
        assert_eq!(on_one.gradient, two.gradient);
        assert_eq!(on_one.hessian.dense(), two.hessian.dense());
        // The second thread's kept sum starts from zero at every assembly.
        assert_eq!(model.assemble(&x).gradient, two.gradient);
        let mut one = model.zeros();
        let energies = model.add_effects(0..model.effects.len(), &x, &mut one);
        assert_eq!(two.energies, energies);
        assert!((&two.gradient - &one.gradient).amax() <= 1e-12 * one.gradient.amax());
        let (two, one) = (two.hessian.dense(), one.hessian.dense());
        assert!((two.as_ref() - one.as_ref()).amax() <= 1e-12 * one.amax());
        // A cell assembles on one thread.
        let (design, spec) = scene(r#"["fold_hinges", "panel_bending", "panel_stretching"]"#, Mesh::N5B8);
        assert!(BarHingeModel::new(&design, &spec).threads.is_none());
    }

    /// The stiffness at rest of a sheet's panels and creases: exactly the six rigid motions in
    /// its null space, on both meshes, and a 1 × 1 sheet's mesh is the cell's.
    #[test]
    fn a_sheets_stiffness_at_rest_has_exactly_the_rigid_motions_as_null_space() {
        use crate::pattern::{Tessellation, sheet_positions};
        let (design, spec) = scene(r#"["fold_hinges", "panel_bending", "panel_stretching"]"#, Mesh::N5B8);
        let cell = MorphCell::of(design.pattern());
        let rest = cell.at(cell.rest_s());
        for scheme in [Mesh::N5B8, Mesh::N4B5] {
            let single = Tessellation::sheet(1, 1);
            let (vertices, _) = sheet_positions(&cell, &single, std::slice::from_ref(&rest), &[1.0]);
            assert_eq!(CellMesh::of(single, &vertices, scheme), CellMesh::new(&cell, scheme));
            for (rows, columns) in [(2, 2), (3, 2)] {
                let pattern = Tessellation::sheet(rows, columns);
                let (vertices, _) = sheet_positions(&cell, &pattern, &vec![rest.clone(); rows], &vec![1.0; rows]);
                let creases = pattern.creases.len();
                let mesh = CellMesh::of(pattern, &vertices, scheme);
                let crease_hinges = mesh.hinges.iter().filter(|h| matches!(h.kind, EdgeKind::Crease(_))).count();
                assert_eq!(crease_hinges, creases, "every crease, inside and between cells, is one hinge");
                let positions = mesh.node_positions(&vertices);
                let model = BarHingeModel::on_mesh(&design, &spec, mesh, positions);
                let assembled = model.assemble(model.rest_positions());
                assert!(assembled.gradient.amax() < 1e-12, "stress-free at rest");
                let eigen = assembled.hessian.dense().into_owned().symmetric_eigen();
                let mut values: Vec<f64> = eigen.eigenvalues.iter().copied().collect();
                values.sort_by(f64::total_cmp);
                let largest = values.last().copied().unwrap();
                // Measured: the six at 1e-16 of the largest, the seventh (the sheet's folding,
                // held by the creases' springs) at 5e-7 to 2e-6 of it.
                assert!(
                    values[..6].iter().all(|v| v.abs() < 1e-12 * largest),
                    "{rows}x{columns} {scheme:?}: {:?}",
                    &values[..7]
                );
                assert!(
                    values[6] > 1e-8 * largest,
                    "{rows}x{columns} {scheme:?}: a seventh zero mode {:?}",
                    &values[..8]
                );
                // Fig. 4A's supports, for a sheet, remove exactly those six: the stiffness on every
                // other coordinate, the driven end's included, is positive definite.
                let supports = Supports::corners(&model);
                let mut unknowns = supports.free.clone();
                unknowns.push(supports.driven[0].0);
                assert_eq!(unknowns.len(), 3 * model.mesh().node_count - 6);
                let reduced = assembled.hessian.dense().select_rows(&unknowns).select_columns(&unknowns);
                let smallest = reduced.symmetric_eigen().eigenvalues.min();
                assert!(smallest > 1e-8 * largest, "{rows}x{columns} {scheme:?}: {smallest:e} of {largest:e}");
            }
        }
    }

    #[test]
    fn the_rest_state_is_stress_free() {
        let (design, spec) = scene(r#"["fold_hinges", "strings", "panel_bending", "panel_stretching"]"#, Mesh::N5B8);
        let model = BarHingeModel::new(&design, &spec);
        let assembled = model.assemble(model.rest_positions());
        assert!(Effect::ALL.iter().all(|&e| assembled.energies[e].abs() < 1e-20), "{:?}", assembled.energies);
        assert!(assembled.gradient.amax() < 1e-12);
    }
}
