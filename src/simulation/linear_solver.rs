//! Factorizations of the stiffness on the free coordinates, which the path follower solves with
//! and reads stability from.
//!
//! A dense stiffness is factored by Cholesky (faer's dense kernel) where it is positive definite
//! and by LU (nalgebra's) otherwise. A sparse one is factored by faer's sparse LDLᵀ: the free
//! block's lower triangle is ordered once, by approximate minimum degree or by nested dissection
//! of the mesh ([`super::ordering`]), whichever factorization takes less work, stored in that
//! order in a fixed compressed-column pattern with its symbolic factorization, and factored
//! numerically at every iteration; from [`HALVES_FROM_DOFS`] free coordinates, a block ordered
//! by nested dissection is factored as two halves side by side and the separator between them
//! ([`super::separated_halves`]). The factor of the last stability check, dense or sparse, is
//! kept for the same stiffness, which the path follower's next predictor factors again, and
//! every sparse factorization reuses one scratch buffer and the storage of the factors dropped
//! before it. A fork of a system shares its ordered block and symbolic factorization and has
//! memory of its own, so that descents can factor side by side.
//! LDLᵀ without pivoting needs no definiteness; by Sylvester's law of inertia its negative
//! pivots count the negative eigenvalues, the unstable modes, which is what stability is read
//! from. faer was chosen over sprs-ldl (whose orderings are reverse Cuthill–McKee, or AMD
//! through a C library) for its own AMD, its supernodal kernels and its upkeep.

use super::ordering::nested_dissection;
use super::separated_halves::SeparatedHalves;
use super::stiffness::{BlockPattern, SparseStiffness, Stiffness};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::ldlt::factor::{LdltParams, LdltRegularization};
use faer::linalg::cholesky::llt::factor::{LltParams, LltRegularization, cholesky_in_place, cholesky_in_place_scratch};
use faer::perm::PermRef;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, LdltRef, SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering,
    factorize_symbolic_cholesky,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat, SymbolicSparseColMatRef};
use faer::{Conj, Mat, MatMut, Par, Side, Spec};
use nalgebra::{DMatrix, DVector, Vector3};
use std::cell::RefCell;
use std::sync::Arc;

/// Vectors kept beyond the modes asked for in the subspace iteration: they speed the
/// convergence of the last modes asked for.
const MODE_GUARDS: usize = 4;
/// Geometric bisections of the tenfold step below the shift that makes a stiffness positive
/// definite, for its lowest modes: the shift ends within 4 % of the lowest eigenvalue's size.
const MODE_SHIFT_BISECTIONS: usize = 6;
/// Subspace iterations allowed for the lowest modes of a sparse stiffness.
const MAX_MODE_ITERATIONS: usize = 200;
/// The modes have converged when their Ritz values change by less than this, relative to the
/// largest of them.
const MODE_TOL: f64 = 1e-10;

/// The free coordinates' system of one model.
#[derive(Debug)]
pub(crate) struct ReducedSystem {
    free: Vec<usize>,
    /// The free coordinates as runs of consecutive ones, for copying a dense free block.
    free_runs: Vec<std::ops::Range<usize>>,
    sparse: Option<SparsePlan>,
    /// A dense positive definite factor kept ([`ReducedSystem::keep`]) with the free block it
    /// factors, for the next factorization of the same block.
    kept_dense: RefCell<Option<(DMatrix<f64>, DenseCholesky)>>,
}

/// The free block's lower triangle in compressed columns, its rows and columns in the
/// fill-reducing ordering, where each entry comes from in the full stiffness, and its symbolic
/// factorization; with the memory its factorizations reuse. Forks of a plan
/// ([`ReducedSystem::fork`]) share the ordered block and have their own memory.
#[derive(Debug)]
pub(crate) struct SparsePlan {
    ordered: Arc<OrderedBlock>,
    /// The factor of the last stability check ([`ReducedSystem::is_positive_definite`]), for
    /// the next factorization: the path follower's next predictor factors the same stiffness.
    kept: RefCell<Option<KeptFactor>>,
    /// Memory every factorization and solve reuses.
    workspace: RefCell<Workspace>,
}

/// What a [`SparsePlan`] computes once: the ordered block's pattern and its symbolic
/// factorization.
#[derive(Debug)]
struct OrderedBlock {
    /// The ordered free block's lower triangle, its invariants checked once.
    block: SymbolicSparseColMat<usize>,
    /// The slot in the full stiffness of each stored entry.
    source: Vec<usize>,
    /// The position among `block`'s stored entries of each column's diagonal entry.
    diagonal: Vec<usize>,
    /// Where each free coordinate comes in the ordering.
    position: Vec<usize>,
    symbolic: SymbolicCholesky<usize>,
    /// Where the block is factored as two halves side by side ([`HALVES_FROM_DOFS`]), its
    /// halves and their separator; `symbolic` then only sizes the work.
    halves: Option<SeparatedHalves>,
}

impl OrderedBlock {
    /// The free block of `n` coordinates stored under `ordering`, its lower triangle given by
    /// `entries` with each free coordinate at its position, `position[k]` for the k-th
    /// ([`free_lower_triangle`]); in halves ([`SeparatedHalves`]) at the sizes of `first_cut`
    /// where given, and where they part it.
    fn under(
        n: usize,
        entries: &dyn Fn(&[usize]) -> Triples,
        ordering: &SymbolicCholesky<usize>,
        first_cut: Option<[usize; 3]>,
    ) -> OrderedBlock {
        // position[k]: where free coordinate k comes in the ordering.
        let position: Vec<usize> = match ordering.perm() {
            Some(perm) => perm.arrays().1.to_vec(),
            None => (0..n).collect(),
        };
        let (col_ptr, row_idx, source) = compressed_columns(n, &entries(&position));
        let diagonal =
            (0..n).map(|j| col_ptr[j] + row_idx[col_ptr[j]..col_ptr[j + 1]].partition_point(|&r| r < j)).collect();
        let symbolic = symbolic_in_order(n, &col_ptr, &row_idx);
        debug_assert_eq!(symbolic.len_val(), ordering.len_val(), "the stored order is the ordering");
        let block = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
        let halves = first_cut.and_then(|first_cut| SeparatedHalves::new(&block, first_cut, symbolic_in_order));
        OrderedBlock { block, source, diagonal, position, symbolic, halves }
    }

    /// The multiply-adds of one factorization on the longer of its threads.
    fn work(&self) -> f64 {
        match &self.halves {
            Some(halves) => halves.work(factorization_work),
            None => factorization_work(&self.symbolic),
        }
    }
}

/// The scratch memory of faer's numeric factorization and solve, and the storage of factors
/// dropped, for the next ones. Allocated afresh at every iteration, the megabytes of a large
/// sheet's factor were zeroed and page-faulted in each time, and faer zeroes a factor's storage
/// itself. The scratch is allocated at the first factorization or solve, so that a fork costs
/// nothing until it factors.
#[derive(Default)]
struct Workspace {
    scratch: Option<MemBuffer>,
    /// The halves' and their separator's, where the block is factored in halves.
    halves_scratch: Option<[MemBuffer; 3]>,
    spare_values: Vec<Vec<f64>>,
}

impl std::fmt::Debug for Workspace {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Workspace").field("spare_values", &self.spare_values.len()).finish_non_exhaustive()
    }
}

/// Free coordinates from which a block ordered by nested dissection is factored as two halves
/// side by side ([`SeparatedHalves`]). Measured on the square sheets without strings of
/// `examples/simulation_scale.rs` (2026-12-24, one run each): the 16 × 16 sheet (6,302 free
/// coordinates), the smallest the dissection orders, took 1.62 s in halves against 2.20 s whole
/// over its first 40 increments. The 12 × 12 and 14 × 14 sheets, which AMD orders, forced into
/// halves took 1.26 and 1.03 s against 1.27 and 0.95 s, and 2.21 and 2.15 s against 1.70 and
/// 2.73 s, alternating: no gain to tell. The uniform template at 10 × 10 cells (2,498 free
/// coordinates), whose descents run beside its path, in halves from 2,000: `morphcut simulate`
/// 6.50 and 6.59 s against 5.11 and 5.20 s whole under AMD, alternating.
const HALVES_FROM_DOFS: usize = 6_000;

/// Factors' storages kept for reuse: the path follower holds at most two factors at once.
const SPARE_FACTORS: usize = 2;

/// A factor kept with the ordered block it was computed from.
#[derive(Debug)]
struct KeptFactor {
    block: Vec<f64>,
    values: Vec<f64>,
    negative_pivots: usize,
}

/// faer's symbolic Cholesky factorization of the `n` × `n` pattern (column pointers, row
/// indices) holding the `side` triangle, under `ordering`.
fn symbolic_factorization(
    n: usize,
    (col_ptr, row_idx): (&[usize], &[usize]),
    side: Side,
    ordering: SymmetricOrdering<'_, usize>,
) -> SymbolicCholesky<usize> {
    let pattern = SymbolicSparseColMatRef::new_checked(n, n, col_ptr, None, row_idx);
    factorize_symbolic_cholesky(pattern, side, ordering, CholeskySymbolicParams::default())
        .expect("a square pattern with its diagonal")
}

/// Compressed columns of `n` columns from (column, row, slot) triples sorted by column, then
/// row: the column pointers, the row indices and the slots.
pub(super) fn compressed_columns<Slot: Copy>(
    n: usize,
    entries: &[(usize, usize, Slot)],
) -> (Vec<usize>, Vec<usize>, Vec<Slot>) {
    let mut col_ptr = vec![0; n + 1];
    for &(column, _, _) in entries {
        col_ptr[column + 1] += 1;
    }
    for j in 0..n {
        col_ptr[j + 1] += col_ptr[j];
    }
    (col_ptr, entries.iter().map(|e| e.1).collect(), entries.iter().map(|e| e.2).collect())
}

/// Stored entries as (column, row, slot), sorted by column, then row.
type Triples = Vec<(usize, usize, usize)>;

/// The lower triangle of `pattern`'s block on the free coordinates `free` (each one's index in
/// `free` at `reduced_index[dof]`, `usize::MAX` for the others), as (column, row, slot) sorted,
/// each free coordinate at `position` of its index.
fn free_lower_triangle(
    pattern: &BlockPattern,
    free: &[usize],
    reduced_index: &[usize],
    position: &dyn Fn(usize) -> usize,
) -> Triples {
    let mut lower: Vec<(usize, usize, usize)> = Vec::new();
    for &dof in free {
        let column = position(reduced_index[dof]);
        for (row, slot) in pattern.column(dof) {
            if reduced_index[row] != usize::MAX {
                let row = position(reduced_index[row]);
                if row >= column {
                    lower.push((column, row, slot));
                }
            }
        }
    }
    lower.sort_unstable();
    lower
}

/// The symbolic factorization, under the nested-dissection order of `pattern`'s nodes at
/// `positions` (mm), of the free block whose lower triangle, in the free coordinates' own order,
/// is `lower` (column pointers, row indices), with how many free coordinates the order's first
/// cut puts in each of its parts ([`super::ordering::Dissection::first_cut`]). A node's free
/// coordinates stay together, in its order.
fn dissection_ordering(
    pattern: &BlockPattern,
    positions: &[Vector3<f64>],
    free: &[usize],
    reduced_index: &[usize],
    lower: (&[usize], &[usize]),
) -> (SymbolicCholesky<usize>, [usize; 3]) {
    let mut nodes: Vec<usize> = free.iter().map(|&dof| dof / 3).collect();
    nodes.dedup();
    let dissection = nested_dissection(&nodes, positions, pattern.neighbours());
    let free_of = |node: usize| (3 * node..3 * node + 3).map(|dof| reduced_index[dof]).filter(|&k| k != usize::MAX);
    let forward: Vec<usize> = dissection.order.iter().flat_map(|&node| free_of(node)).collect();
    let [lower_nodes, upper_nodes, _] = dissection.first_cut;
    let count = |nodes: &[usize]| nodes.iter().map(|&node| free_of(node).count()).sum::<usize>();
    let lower_part = count(&dissection.order[..lower_nodes]);
    let upper_part = count(&dissection.order[lower_nodes..lower_nodes + upper_nodes]);
    let first_cut = [lower_part, upper_part, forward.len() - lower_part - upper_part];
    let mut inverse = vec![0; forward.len()];
    forward.iter().enumerate().for_each(|(place, &k)| inverse[k] = place);
    let ordering = SymmetricOrdering::Custom(PermRef::new_checked(&forward, &inverse, free.len()));
    (symbolic_factorization(free.len(), lower, Side::Lower, ordering), first_cut)
}

/// The symbolic factorization of the `n` × `n` lower triangle (column pointers, row indices)
/// in the order it is stored. Without an ordering, faer's symbolic factorization reads the upper
/// triangle whatever side it is told: it is given the lower one transposed.
fn symbolic_in_order(n: usize, col_ptr: &[usize], row_idx: &[usize]) -> SymbolicCholesky<usize> {
    let mut upper: Vec<(usize, usize, usize)> = (0..n)
        .flat_map(|j| (col_ptr[j]..col_ptr[j + 1]).map(move |k| (j, k)))
        .map(|(j, k)| (row_idx[k], j, k))
        .collect();
    upper.sort_unstable();
    let (upper_col_ptr, upper_row_idx, _) = compressed_columns(n, &upper);
    symbolic_factorization(n, (&upper_col_ptr, &upper_row_idx), Side::Upper, SymmetricOrdering::Identity)
}

/// The multiply-adds a numeric factorization under `symbolic` takes, to leading order: the
/// square of each column's entries below the diagonal, summed (each column's outer product
/// updates the columns after it).
fn factorization_work(symbolic: &SymbolicCholesky<usize>) -> f64 {
    let square = |below: usize| (below * below) as f64;
    match symbolic.raw() {
        SymbolicCholeskyRaw::Simplicial(simplicial) => {
            simplicial.col_ptr().windows(2).map(|column| square((column[1] - column[0]).saturating_sub(1))).sum()
        }
        SymbolicCholeskyRaw::Supernodal(supernodal) => (0..supernodal.n_supernodes())
            .map(|s| {
                let width = supernodal.supernode_end()[s] - supernodal.supernode_begin()[s];
                let rows = supernodal.col_ptr_for_row_idx();
                let below = rows[s + 1] - rows[s];
                (0..width).map(|k| square(width - 1 - k + below)).sum::<f64>()
            })
            .sum(),
    }
}

/// A factored free block.
pub(crate) enum Factor<'a> {
    /// Dense and positive definite, with the free block it factors (shift included).
    Cholesky(DenseCholesky, DMatrix<f64>),
    /// Dense and not positive definite.
    Lu(nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>),
    /// Sparse LDLᵀ.
    Ldlt {
        /// The plan it was factored on.
        plan: &'a SparsePlan,
        /// L's values, with D on its diagonal.
        values: Vec<f64>,
        /// How many pivots of D are negative.
        negative_pivots: usize,
        /// The ordered block it factors, shift included, so that it can be kept for the next
        /// factorization of the same block ([`ReducedSystem::keep`]).
        block: Vec<f64>,
    },
}

impl Drop for Factor<'_> {
    fn drop(&mut self) {
        // A kept factor's storage has moved to the plan.
        if let Factor::Ldlt { plan, values, .. } = self
            && !values.is_empty()
        {
            plan.recycle(std::mem::take(values));
        }
    }
}

impl ReducedSystem {
    /// The system on coordinates `free` of a model whose stiffness is dense, or sparse in
    /// `pattern`: then its ordering and symbolic factorization, the ordering by nested
    /// dissection where the nodes' `positions` (mm) are given and its factorization takes less
    /// work than under AMD, and then from [`HALVES_FROM_DOFS`] free coordinates factored in two
    /// halves side by side.
    pub fn new(pattern: Option<&BlockPattern>, positions: Option<&[Vector3<f64>]>, free: Vec<usize>) -> ReducedSystem {
        ReducedSystem::halved_from(pattern, positions, free, HALVES_FROM_DOFS)
    }

    /// [`ReducedSystem::new`], a block ordered by nested dissection factored in halves from
    /// `halves_from` free coordinates.
    fn halved_from(
        pattern: Option<&BlockPattern>,
        positions: Option<&[Vector3<f64>]>,
        free: Vec<usize>,
        halves_from: usize,
    ) -> ReducedSystem {
        let sparse = pattern.map(|pattern| SparsePlan::new(pattern, positions, &free, halves_from));
        let mut free_runs: Vec<std::ops::Range<usize>> = Vec::new();
        for &dof in &free {
            match free_runs.last_mut() {
                Some(run) if run.end == dof => run.end += 1,
                _ => free_runs.push(dof..dof + 1),
            }
        }
        ReducedSystem { free, free_runs, sparse, kept_dense: RefCell::new(None) }
    }

    /// A system on the same coordinates and ordered block with memory of its own, for
    /// factorizations run beside this one's: no factor kept, no scratch until it factors.
    pub fn fork(&self) -> ReducedSystem {
        ReducedSystem {
            free: self.free.clone(),
            free_runs: self.free_runs.clone(),
            sparse: self.sparse.as_ref().map(SparsePlan::fork),
            kept_dense: RefCell::new(None),
        }
    }

    /// Whether the stiffness is factored sparse.
    pub fn is_sparse(&self) -> bool {
        self.sparse.is_some()
    }

    /// The free coordinates.
    pub fn free(&self) -> &[usize] {
        &self.free
    }

    /// The rows and columns of `dense` on the free coordinates, copied column by column in
    /// runs of consecutive free rows ([`ReducedSystem::free_runs`]): selecting rows, then
    /// columns, copied the matrix twice.
    fn free_block(&self, dense: &DMatrix<f64>) -> DMatrix<f64> {
        let height = dense.nrows();
        let mut entries = Vec::with_capacity(self.free.len() * self.free.len());
        for &column in &self.free {
            let from = &dense.as_slice()[height * column..][..height];
            self.free_runs.iter().for_each(|run| entries.extend_from_slice(&from[run.clone()]));
        }
        DMatrix::from_vec(self.free.len(), self.free.len(), entries)
    }

    /// The free block of `stiffness` plus `shift` on its diagonal (N/mm), factored; `None` when
    /// a sparse one is singular or holds a non-finite entry (a dense one's solve is refused then).
    pub fn factor(&self, stiffness: &Stiffness, shift: f64) -> Option<Factor<'_>> {
        match (stiffness, &self.sparse) {
            (Stiffness::Sparse(sparse), Some(plan)) => plan.factor(sparse, shift),
            (stiffness, _) => {
                let dense = stiffness.dense();
                let mut reduced = self.free_block(&dense);
                if shift != 0.0 {
                    for k in 0..self.free.len() {
                        reduced[(k, k)] += shift;
                    }
                }
                if let Some((block, cholesky)) = self.kept_dense.take().filter(|(block, _)| *block == reduced) {
                    return Some(Factor::Cholesky(cholesky, block));
                }
                // A non-finite entry fails Cholesky and leaves LU's solution non-finite, which
                // `Factor::solve` refuses.
                match DenseCholesky::new(reduced.clone()) {
                    Some(cholesky) => Some(Factor::Cholesky(cholesky, reduced)),
                    None => Some(Factor::Lu(reduced.lu())),
                }
            }
        }
    }

    /// The smallest diagonal shift, 0 or `first` times the largest diagonal entry and tenfold
    /// from there (at most `attempts` tried), that makes the free block of `stiffness` positive
    /// definite, with its factor and its rung on that ladder (0 for no shift). A sparse block is
    /// refactored with each shift, and the ladder is searched from the rung `start`: a block
    /// positive definite under a shift stays so under any larger one, so the answer is the same
    /// as from the ladder's foot, found in two factorizations where the shift a descent needs
    /// stays on one rung. A dense block is shifted in place, step by step from the foot, as it
    /// always was.
    pub fn positive_definite_shift(
        &self,
        stiffness: &Stiffness,
        first: f64,
        attempts: usize,
        start: usize,
    ) -> Option<(usize, f64, Factor<'_>)> {
        match (stiffness, &self.sparse) {
            (Stiffness::Sparse(sparse), Some(plan)) => {
                let scale = plan
                    .ordered
                    .diagonal
                    .iter()
                    .map(|&k| sparse.values()[plan.ordered.source[k]].abs())
                    .fold(f64::MIN_POSITIVE, f64::max);
                let shift_of = |rung: usize| match rung {
                    0 => 0.0,
                    _ => (1..rung).fold(first * scale, |shift, _| 10.0 * shift),
                };
                let positive = |rung: usize| plan.factor(sparse, shift_of(rung)).filter(Factor::is_positive_definite);
                let start = start.min(attempts.checked_sub(1)?);
                match positive(start) {
                    Some(mut factor) => {
                        let mut rung = start;
                        while let Some(lower) = rung.checked_sub(1).and_then(positive) {
                            (rung, factor) = (rung - 1, lower);
                        }
                        Some((rung, shift_of(rung), factor))
                    }
                    None => (start + 1..attempts).find_map(|rung| positive(rung).map(|f| (rung, shift_of(rung), f))),
                }
            }
            (stiffness, _) => {
                let mut reduced = self.free_block(&stiffness.dense());
                let scale = reduced.diagonal().amax().max(f64::MIN_POSITIVE);
                let mut shift = 0.0;
                for rung in 0..attempts {
                    if let Some(cholesky) = DenseCholesky::new(reduced.clone()) {
                        return Some((rung, shift, Factor::Cholesky(cholesky, reduced)));
                    }
                    let next = if shift == 0.0 { first * scale } else { 10.0 * shift };
                    for k in 0..self.free.len() {
                        reduced[(k, k)] += next - shift;
                    }
                    shift = next;
                }
                None
            }
        }
    }

    /// Whether the free block of `stiffness` is positive definite. Its factor is kept where
    /// [`ReducedSystem::keep`] keeps one: [`ReducedSystem::factor`] of the same stiffness returns
    /// it without factoring again.
    pub fn is_positive_definite(&self, stiffness: &Stiffness) -> bool {
        self.factor(stiffness, 0.0).is_some_and(|factor| self.keep(factor))
    }

    /// Whether `factor` is of a positive definite block. A sparse factor, or a dense one of a
    /// positive definite block, is kept, as by [`ReducedSystem::is_positive_definite`], for
    /// the next factorization of the same block.
    pub fn keep(&self, mut factor: Factor<'_>) -> bool {
        let positive_definite = factor.is_positive_definite();
        match &mut factor {
            Factor::Ldlt { plan, values, negative_pivots, block } => {
                let (values, block) = (std::mem::take(values), std::mem::take(block));
                *plan.kept.borrow_mut() = Some(KeptFactor { block, values, negative_pivots: *negative_pivots });
            }
            Factor::Cholesky(cholesky, block) => {
                let empty = || DMatrix::zeros(0, 0);
                let (block, cholesky) =
                    (std::mem::replace(block, empty()), std::mem::replace(cholesky, DenseCholesky { lower: empty() }));
                *self.kept_dense.borrow_mut() = Some((block, cholesky));
            }
            Factor::Lu(_) => {}
        }
        positive_definite
    }

    /// How many eigenvalues of the free block of `stiffness` are negative: by the inertia of
    /// its LDLᵀ (Sylvester's law) when sparse, by its eigenvalues when dense; `None` when it
    /// cannot be factored.
    pub fn negative_eigenvalues(&self, stiffness: &Stiffness) -> Option<usize> {
        match (stiffness, &self.sparse) {
            (Stiffness::Sparse(sparse), Some(plan)) => match plan.factor(sparse, 0.0)? {
                Factor::Ldlt { negative_pivots, .. } => Some(negative_pivots),
                _ => None,
            },
            (stiffness, _) => {
                let reduced = self.free_block(&stiffness.dense());
                Some(reduced.symmetric_eigenvalues().iter().filter(|e| **e < 0.0).count())
            }
        }
    }

    /// The free block of `stiffness` times `x`.
    fn product(&self, stiffness: &Stiffness, x: &DVector<f64>) -> DVector<f64> {
        let mut full = DVector::zeros(stiffness.dofs());
        for (&dof, value) in self.free.iter().zip(x.iter()) {
            full[dof] = *value;
        }
        let y = stiffness.times(&full);
        DVector::from_iterator(self.free.len(), self.free.iter().map(|&dof| y[dof]))
    }

    /// The `count` lowest eigenpairs (λ in N/mm, unit vector) of the free block of `stiffness`,
    /// lowest first: a state's most unstable modes. Dense: the symmetric eigensolver. Sparse:
    /// subspace inverse iteration on the block shifted to positive definite, which converges to
    /// the eigenvectors of the lowest eigenvalues, with [`MODE_GUARDS`] more vectors than asked
    /// for to speed it, then Rayleigh–Ritz on the subspace; the shift as
    /// [`ReducedSystem::positive_definite_shift`] finds it from `first` and in `attempts`.
    /// `None` when it cannot be factored.
    pub fn lowest_modes(
        &self,
        stiffness: &Stiffness,
        count: usize,
        first: f64,
        attempts: usize,
    ) -> Option<Vec<(f64, DVector<f64>)>> {
        let n = self.free.len();
        let count = count.min(n);
        if self.sparse.is_none() || matches!(stiffness, Stiffness::Dense(_)) {
            let reduced = self.free_block(&stiffness.dense());
            let eigen = reduced.symmetric_eigen();
            let mut order: Vec<usize> = (0..n).collect();
            order.sort_by(|&a, &b| eigen.eigenvalues[a].total_cmp(&eigen.eigenvalues[b]));
            return Some(
                order[..count]
                    .iter()
                    .map(|&k| (eigen.eigenvalues[k], eigen.eigenvectors.column(k).into_owned()))
                    .collect(),
            );
        }
        let (_, shift, mut factor) = self.positive_definite_shift(stiffness, first, attempts, 0)?;
        // Inverse iteration converges as fast as the lowest eigenvalues of the shifted block
        // are far apart relative to their size: the shift, found to a tenfold step, is brought
        // close to the lowest eigenvalue by bisecting (geometrically) the step below it.
        let (mut low, mut high) = (shift / 10.0, shift);
        for _ in 0..MODE_SHIFT_BISECTIONS {
            if high == 0.0 {
                break;
            }
            let middle = (low * high).sqrt();
            match self.factor(stiffness, middle).filter(Factor::is_positive_definite) {
                Some(closer) => (high, factor) = (middle, closer),
                None => low = middle,
            }
        }
        let width = (count + MODE_GUARDS).min(n);
        // A start with a part along every mode, its columns independent.
        let mut basis: Vec<DVector<f64>> = (0..width)
            .map(|j| {
                DVector::from_fn(n, |k, _| {
                    1.0 + ((k * (j + 1) + j) % 7) as f64 / 7.0 + if k % width == j { 1.0 } else { 0.0 }
                })
            })
            .collect();
        orthonormalize(&mut basis);
        let mut ritz = vec![f64::INFINITY; count];
        for _ in 0..MAX_MODE_ITERATIONS {
            basis = basis.iter().map(|v| factor.solve(v)).collect::<Option<Vec<_>>>()?;
            orthonormalize(&mut basis);
            let pairs = self.rayleigh_ritz(stiffness, &basis);
            let values: Vec<f64> = pairs.iter().take(count).map(|(value, _)| *value).collect();
            let scale = values.iter().fold(f64::MIN_POSITIVE, |m, v| m.max(v.abs()));
            let settled = values.iter().zip(&ritz).all(|(now, before)| (now - before).abs() <= MODE_TOL * scale);
            ritz = values;
            basis = pairs.into_iter().map(|(_, vector)| vector).collect();
            if settled {
                break;
            }
        }
        let modes: Vec<(f64, DVector<f64>)> = ritz.into_iter().zip(basis).collect();
        modes.iter().all(|(value, vector)| value.is_finite() && vector.iter().all(|v| v.is_finite())).then_some(modes)
    }

    /// The Ritz pairs of the free block of `stiffness` on the orthonormal `basis`, lowest first.
    fn rayleigh_ritz(&self, stiffness: &Stiffness, basis: &[DVector<f64>]) -> Vec<(f64, DVector<f64>)> {
        let images: Vec<DVector<f64>> = basis.iter().map(|v| self.product(stiffness, v)).collect();
        let m = basis.len();
        let projected = DMatrix::from_fn(m, m, |i, j| 0.5 * (basis[i].dot(&images[j]) + basis[j].dot(&images[i])));
        let eigen = projected.symmetric_eigen();
        let mut order: Vec<usize> = (0..m).collect();
        order.sort_by(|&a, &b| eigen.eigenvalues[a].total_cmp(&eigen.eigenvalues[b]));
        order
            .into_iter()
            .map(|k| {
                let weights = eigen.eigenvectors.column(k);
                let vector =
                    basis.iter().zip(weights.iter()).fold(DVector::zeros(basis[0].len()), |sum, (v, w)| sum + v * *w);
                (eigen.eigenvalues[k], vector.normalize())
            })
            .collect()
    }
}

/// Makes `vectors` orthonormal in place (modified Gram–Schmidt, twice for round-off).
fn orthonormalize(vectors: &mut [DVector<f64>]) {
    for _ in 0..2 {
        for j in 0..vectors.len() {
            for i in 0..j {
                let along = vectors[i].dot(&vectors[j]);
                let earlier = vectors[i].clone();
                vectors[j].axpy(-along, &earlier, 1.0);
            }
            let norm = vectors[j].norm();
            if norm > 0.0 {
                vectors[j] /= norm;
            }
        }
    }
}

/// The Cholesky factor L of a dense positive definite block, by faer's left-looking blocked
/// kernel: on the cell's 32 free coordinates it takes about half the instructions of
/// nalgebra's (callgrind: 9.9 M against 18.2 M over the template loading's 527 factorizations).
#[derive(Debug)]
pub(crate) struct DenseCholesky {
    /// L in the lower triangle; the upper one is the block's, unread.
    lower: DMatrix<f64>,
}

impl DenseCholesky {
    /// The factor of the symmetric `block` (its lower triangle read); `None` unless positive
    /// definite (a non-finite entry fails a pivot).
    fn new(mut block: DMatrix<f64>) -> Option<DenseCholesky> {
        let n = block.nrows();
        let params: Spec<LltParams, f64> = Default::default();
        let mut scratch = MemBuffer::new(cholesky_in_place_scratch::<f64>(n, Par::Seq, params));
        let view = MatMut::from_column_major_slice_mut(block.as_mut_slice(), n, n);
        cholesky_in_place(view, LltRegularization::default(), Par::Seq, MemStack::new(&mut scratch), params).ok()?;
        Some(DenseCholesky { lower: block })
    }

    /// x with L Lᵀ x = `rhs`, by nalgebra's substitutions, which read only L's triangle.
    fn solve(&self, rhs: &DVector<f64>) -> DVector<f64> {
        let mut x = rhs.clone();
        self.lower.solve_lower_triangular_unchecked_mut(&mut x);
        self.lower.tr_solve_lower_triangular_unchecked_mut(&mut x);
        x
    }
}

impl Factor<'_> {
    /// Whether the factored matrix is positive definite.
    pub fn is_positive_definite(&self) -> bool {
        match self {
            Factor::Cholesky(..) => true,
            Factor::Lu(_) => false,
            Factor::Ldlt { negative_pivots, .. } => *negative_pivots == 0,
        }
    }

    /// How many negative eigenvalues the matrix has, where the factorization tells.
    #[cfg(test)]
    pub fn negative_eigenvalues(&self) -> Option<usize> {
        match self {
            Factor::Cholesky(..) => Some(0),
            Factor::Lu(_) => None,
            Factor::Ldlt { negative_pivots, .. } => Some(*negative_pivots),
        }
    }

    /// The solution x of K x = `rhs`; `None` when it is not finite.
    pub fn solve(&self, rhs: &DVector<f64>) -> Option<DVector<f64>> {
        let x = match self {
            Factor::Cholesky(cholesky, _) => cholesky.solve(rhs),
            Factor::Lu(lu) => lu.solve(rhs)?,
            Factor::Ldlt { plan, values, .. } => plan.solve(values, rhs),
        };
        x.iter().all(|v| v.is_finite()).then_some(x)
    }
}

impl SparsePlan {
    /// The plan of the free block of `pattern` on `free`: ordered by AMD or, with the nodes'
    /// `positions` (mm), by nested dissection where that takes less work ([`nested_dissection`]),
    /// then stored in that order, so that each numeric factorization starts from the ordered
    /// block instead of permuting it again. From `halves_from` free coordinates on, the nested
    /// dissection's block is factored in halves ([`SeparatedHalves`]), and its work counted on
    /// the longer of their threads.
    fn new(
        pattern: &BlockPattern,
        positions: Option<&[Vector3<f64>]>,
        free: &[usize],
        halves_from: usize,
    ) -> SparsePlan {
        let mut reduced_index = vec![usize::MAX; pattern.dofs()];
        for (k, &dof) in free.iter().enumerate() {
            reduced_index[dof] = k;
        }
        let n = free.len();
        let entries = |position: &[usize]| free_lower_triangle(pattern, free, &reduced_index, &|k| position[k]);
        let (col_ptr, row_idx, _) = compressed_columns(n, &free_lower_triangle(pattern, free, &reduced_index, &|k| k));
        let amd = symbolic_factorization(n, (&col_ptr, &row_idx), Side::Lower, SymmetricOrdering::Amd);
        // The nested dissection, in halves on large sheets, where its factorization takes less
        // work than AMD's on the longer of its threads.
        let by_amd = || OrderedBlock::under(n, &entries, &amd, None);
        let ordered = match positions {
            Some(positions) => {
                let (dissection, first_cut) =
                    dissection_ordering(pattern, positions, free, &reduced_index, (&col_ptr, &row_idx));
                let halved = Some(first_cut).filter(|_| n >= halves_from);
                let amd_work = factorization_work(&amd);
                // Whole, the dissection's work is known before its block is stored.
                let worth_storing = halved.is_some() || factorization_work(&dissection) < amd_work;
                let by_dissection = worth_storing.then(|| OrderedBlock::under(n, &entries, &dissection, halved));
                by_dissection.filter(|block| block.work() < amd_work).unwrap_or_else(by_amd)
            }
            None => by_amd(),
        };
        let ordered = Arc::new(ordered);
        SparsePlan { ordered, kept: RefCell::new(None), workspace: RefCell::new(Workspace::default()) }
    }

    /// A plan on the same ordered block with memory of its own.
    fn fork(&self) -> SparsePlan {
        SparsePlan {
            ordered: Arc::clone(&self.ordered),
            kept: RefCell::new(None),
            workspace: RefCell::new(Workspace::default()),
        }
    }

    /// The workspace's scratch, allocated for the numeric factorization and a solve the first
    /// time it is asked for.
    fn scratch<'w>(&self, workspace: &'w mut Workspace) -> &'w mut MemBuffer {
        workspace.scratch.get_or_insert_with(|| {
            let symbolic = &self.ordered.symbolic;
            let params: Spec<LdltParams, f64> = Default::default();
            MemBuffer::new(
                symbolic
                    .factorize_numeric_ldlt_scratch::<f64>(Par::Seq, params)
                    .or(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq)),
            )
        })
    }

    fn matrix<'a>(&'a self, values: &'a [f64]) -> SparseColMatRef<'a, usize, f64> {
        SparseColMatRef::new(self.ordered.block.as_ref(), values)
    }

    /// The ordered free block of `stiffness`, `shift` added on its diagonal.
    fn block_values(&self, stiffness: &SparseStiffness, shift: f64) -> Vec<f64> {
        let full = stiffness.values();
        let mut values: Vec<f64> = self.ordered.source.iter().map(|&slot| full[slot]).collect();
        for &k in &self.ordered.diagonal {
            values[k] += shift;
        }
        values
    }

    /// The factor of the free block of `stiffness` plus `shift`. The kept factor serves only
    /// this next factorization, and only when it was computed from these very values.
    fn factor(&self, stiffness: &SparseStiffness, shift: f64) -> Option<Factor<'_>> {
        let block = self.block_values(stiffness, shift);
        let (values, negative_pivots) = match self.kept.borrow_mut().take().filter(|kept| kept.block == block) {
            Some(KeptFactor { values, negative_pivots, .. }) => (values, negative_pivots),
            None => self.factor_block(&block)?,
        };
        Some(Factor::Ldlt { plan: self, values, negative_pivots, block })
    }

    /// The LDLᵀ factor's values of the ordered block `block` and its count of negative pivots;
    /// `None` when the block holds a non-finite entry or is singular.
    fn factor_block(&self, block: &[f64]) -> Option<(Vec<f64>, usize)> {
        if !block.iter().all(|v| v.is_finite()) {
            return None;
        }
        let params: Spec<LdltParams, f64> = Default::default();
        let mut workspace = self.workspace.borrow_mut();
        // faer fills the storage before it factors.
        let spare = workspace.spare_values.pop();
        if let Some(halves) = &self.ordered.halves {
            let mut values = spare.unwrap_or_else(|| vec![0.0; halves.value_count()]);
            let scratch = workspace.halves_scratch.get_or_insert_with(|| halves.scratch());
            let negative_pivots = halves.factor(block, &mut values, scratch);
            drop(workspace);
            return match negative_pivots {
                Some(negative_pivots) => Some((values, negative_pivots)),
                None => {
                    self.recycle(values);
                    None
                }
            };
        }
        let mut l_values = spare.unwrap_or_else(|| vec![0.0; self.ordered.symbolic.len_val()]);
        let scratch = self.scratch(&mut workspace);
        let factored = self
            .ordered
            .symbolic
            .factorize_numeric_ldlt(
                &mut l_values,
                self.matrix(block),
                Side::Lower,
                LdltRegularization::default(),
                Par::Seq,
                MemStack::new(scratch),
                params,
            )
            .is_ok();
        drop(workspace);
        let pivots = self.pivots(&l_values);
        if !factored || !pivots.iter().all(|d| d.is_finite() && *d != 0.0) {
            self.recycle(l_values);
            return None;
        }
        let negative_pivots = pivots.iter().filter(|d| **d < 0.0).count();
        Some((l_values, negative_pivots))
    }

    /// Keeps a dropped factor's storage for the next factorization.
    fn recycle(&self, l_values: Vec<f64>) {
        let spare = &mut self.workspace.borrow_mut().spare_values;
        if spare.len() < SPARE_FACTORS {
            spare.push(l_values);
        }
    }

    /// D, read from the factor's storage: the first entry of each simplicial column, the
    /// diagonal of each supernode's leading block.
    fn pivots(&self, l_values: &[f64]) -> Vec<f64> {
        match self.ordered.symbolic.raw() {
            SymbolicCholeskyRaw::Simplicial(simplicial) => {
                let col_ptr = simplicial.col_ptr();
                (0..simplicial.nrows()).map(|j| l_values[col_ptr[j]]).collect()
            }
            SymbolicCholeskyRaw::Supernodal(supernodal) => {
                let factor = faer::sparse::linalg::cholesky::supernodal::SupernodalLdltRef::new(supernodal, l_values);
                (0..supernodal.n_supernodes())
                    .flat_map(|s| {
                        let block = factor.supernode(s).val();
                        (0..block.ncols()).map(move |k| block[(k, k)])
                    })
                    .collect()
            }
        }
    }

    /// The solution of the free block's system for `rhs`, in the free coordinates' order: the
    /// factor works in the ordering's.
    fn solve(&self, l_values: &[f64], rhs: &DVector<f64>) -> DVector<f64> {
        if let Some(halves) = &self.ordered.halves {
            let mut x = vec![0.0; rhs.len()];
            for (k, &at) in self.ordered.position.iter().enumerate() {
                x[at] = rhs[k];
            }
            halves.solve(l_values, &mut x);
            return DVector::from_iterator(rhs.len(), self.ordered.position.iter().map(|&at| x[at]));
        }
        let mut x = Mat::zeros(rhs.len(), 1);
        for (k, &at) in self.ordered.position.iter().enumerate() {
            x[(at, 0)] = rhs[k];
        }
        LdltRef::new(&self.ordered.symbolic, l_values).solve_in_place_with_conj(
            Conj::No,
            x.as_mut(),
            Par::Seq,
            MemStack::new(self.scratch(&mut self.workspace.borrow_mut())),
        );
        DVector::from_iterator(rhs.len(), self.ordered.position.iter().map(|&at| x[(at, 0)]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    fn pattern_of(stiffness: &Stiffness) -> Option<&BlockPattern> {
        match stiffness {
            Stiffness::Sparse(sparse) => Some(sparse.pattern()),
            Stiffness::Dense(_) => None,
        }
    }

    /// A chain of `nodes` nodes, each coupled to the next, with a stiffness whose diagonal is
    /// `diagonal` and whose couplings are −1: indefinite when the diagonal is small.
    fn chain(nodes: usize, diagonal: impl Fn(usize) -> f64) -> (Stiffness, Stiffness) {
        let pairs: Vec<[usize; 2]> = (1..nodes).map(|k| [k - 1, k]).collect();
        let pattern = Arc::new(BlockPattern::from_elements(nodes, |each| pairs.iter().for_each(|p| each(p))));
        let mut sparse = Stiffness::Sparse(SparseStiffness::zeros(pattern));
        let mut dense = Stiffness::Dense(DMatrix::zeros(3 * nodes, 3 * nodes));
        for dof in 0..3 * nodes {
            sparse.add(dof, dof, diagonal(dof));
            dense.add(dof, dof, diagonal(dof));
        }
        for [a, b] in pairs {
            for i in 0..3 {
                for (row, column) in [(3 * a + i, 3 * b + i), (3 * b + i, 3 * a + i)] {
                    sparse.add(row, column, -1.0);
                    dense.add(row, column, -1.0);
                }
                // A coupling across axes, so that the blocks are full.
                sparse.add(3 * a + i, 3 * b + (i + 1) % 3, 0.25);
                sparse.add(3 * b + (i + 1) % 3, 3 * a + i, 0.25);
                dense.add(3 * a + i, 3 * b + (i + 1) % 3, 0.25);
                dense.add(3 * b + (i + 1) % 3, 3 * a + i, 0.25);
            }
        }
        (sparse, dense)
    }

    /// A `side` × `side` grid of nodes 1 mm apart, coupled by square elements of four nodes, with
    /// a diagonally dominant stiffness; every coordinate free but the first node's.
    fn grid(side: usize) -> (Stiffness, Vec<Vector3<f64>>, Vec<usize>) {
        let squares: Vec<[usize; 4]> = (0..(side - 1) * (side - 1))
            .map(|k| {
                let corner = k / (side - 1) * side + k % (side - 1);
                [corner, corner + 1, corner + side, corner + side + 1]
            })
            .collect();
        let pattern = Arc::new(BlockPattern::from_elements(side * side, |each| squares.iter().for_each(|s| each(s))));
        let mut stiffness = Stiffness::Sparse(SparseStiffness::zeros(pattern));
        for square in &squares {
            for (&a, &b) in square.iter().flat_map(|a| square.iter().map(move |b| (a, b))) {
                for i in 0..3 {
                    stiffness.add(3 * a + i, 3 * b + i, if a == b { 4.0 } else { -0.3 });
                }
            }
        }
        let positions = (0..side * side).map(|n| Vector3::new((n % side) as f64, (n / side) as f64, 0.0)).collect();
        (stiffness, positions, (3..3 * side * side).collect())
    }

    #[test]
    fn the_plan_orders_by_nested_dissection_where_its_factorization_takes_less_work_than_amds() {
        // Measured on these grids: AMD takes less work on 4 × 4 nodes (6.6e3 multiply-adds
        // against 7.2e3), the dissection on 40 × 40 (3.03e7 against 3.20e7).
        for (side, dissection_wins) in [(4, false), (40, true)] {
            let (stiffness, positions, free) = grid(side);
            let pattern = pattern_of(&stiffness).expect("sparse");
            let work =
                |system: &ReducedSystem| factorization_work(&system.sparse.as_ref().expect("sparse").ordered.symbolic);
            let amd = ReducedSystem::new(Some(pattern), None, free.clone());
            // The dissection's work, from the block in the free coordinates' own order.
            let mut reduced_index = vec![usize::MAX; 3 * side * side];
            free.iter().enumerate().for_each(|(k, &dof)| reduced_index[dof] = k);
            let lower = free_lower_triangle(pattern, &free, &reduced_index, &|k| k);
            let (col_ptr, row_idx, _) = compressed_columns(free.len(), &lower);
            let dissection = factorization_work(
                &dissection_ordering(pattern, &positions, &free, &reduced_index, (&col_ptr, &row_idx)).0,
            );
            assert_eq!(dissection < work(&amd), dissection_wins, "{side} × {side} nodes");
            let chosen = ReducedSystem::new(Some(pattern), Some(&positions), free.clone());
            assert_eq!(work(&chosen), work(&amd).min(dissection), "{side} × {side} nodes");
            // Either ordering's factor solves the system.
            let x = DVector::from_fn(free.len(), |k, _| 1.0 + (k % 5) as f64);
            let mut full = DVector::zeros(3 * side * side);
            free.iter().zip(x.iter()).for_each(|(&dof, &v)| full[dof] = v);
            let product = stiffness.times(&full);
            let rhs = DVector::from_iterator(free.len(), free.iter().map(|&dof| product[dof]));
            let solved = chosen.factor(&stiffness, 0.0).expect("factored").solve(&rhs).expect("finite");
            assert!((solved - x).amax() < 1e-10, "{side} × {side} nodes");
        }
    }

    #[test]
    fn the_ladder_of_shifts_gives_the_same_rung_from_wherever_its_search_starts() {
        for diagonal in [3.0, 1.5, 0.9, 0.2, -2.0] {
            let nodes = 60;
            let free: Vec<usize> = (0..3 * nodes).filter(|&d| d != 1 && d != 3 * nodes - 2).collect();
            let (sparse, dense) = chain(nodes, |dof| diagonal + 0.01 * (dof % 7) as f64);
            let (sparse_system, dense_system) =
                (ReducedSystem::new(pattern_of(&sparse), None, free.clone()), ReducedSystem::new(None, None, free));
            let (foot, shift, _) = dense_system.positive_definite_shift(&dense, 1e-3, 12, 0).expect("a shift");
            assert!((foot == 0) == (diagonal > 2.0), "diagonal {diagonal}: rung {foot}");
            for start in 0..14 {
                let (rung, found, factor) =
                    sparse_system.positive_definite_shift(&sparse, 1e-3, 12, start).expect("a shift");
                assert_eq!((rung, found), (foot, shift), "diagonal {diagonal}, from rung {start}");
                assert!(factor.is_positive_definite());
            }
            // No rung of a ladder too short suffices.
            if foot > 0 {
                assert!(sparse_system.positive_definite_shift(&sparse, 1e-3, foot, foot + 3).is_none());
            }
        }
    }

    #[test]
    fn the_sparse_ldlt_solves_as_the_dense_solvers_and_counts_the_negative_eigenvalues() {
        for (nodes, diagonal) in [(40, 3.0), (40, 1.5), (40, 0.9), (400, 2.2), (400, 0.7)] {
            // Every other coordinate fixed at the ends, as supports would.
            let free: Vec<usize> = (0..3 * nodes).filter(|&d| d != 1 && d != 3 * nodes - 2).collect();
            let (sparse, dense) = chain(nodes, |dof| diagonal + 0.01 * (dof % 7) as f64);
            let (sparse_system, dense_system) = (
                ReducedSystem::new(pattern_of(&sparse), None, free.clone()),
                ReducedSystem::new(None, None, free.clone()),
            );
            let rhs = DVector::from_fn(free.len(), |i, _| ((i * 37) % 11) as f64 - 5.0);
            let sparse_factor = sparse_system.factor(&sparse, 0.0).expect("nonsingular");
            let dense_factor = dense_system.factor(&dense, 0.0).expect("nonsingular");
            let (x, y) = (sparse_factor.solve(&rhs).unwrap(), dense_factor.solve(&rhs).unwrap());
            assert!((&x - &y).amax() <= 1e-9 * y.amax(), "{nodes} nodes, diagonal {diagonal}");
            let reduced = dense.dense().select_rows(&free).select_columns(&free);
            let negative = reduced.symmetric_eigenvalues().iter().filter(|e| **e < 0.0).count();
            assert_eq!(sparse_factor.negative_eigenvalues(), Some(negative), "{nodes} nodes, diagonal {diagonal}");
            assert_eq!(sparse_factor.is_positive_definite(), dense_factor.is_positive_definite());
            // A shift moves every eigenvalue: enough of one makes the block positive definite.
            assert!(sparse_system.factor(&sparse, 10.0).unwrap().is_positive_definite());
            // A stability check keeps its factor for the same stiffness, and only for it.
            let _ = sparse_system.is_positive_definite(&sparse);
            let kept = sparse_system.factor(&sparse, 0.0).expect("nonsingular");
            assert_eq!(kept.solve(&rhs), sparse_factor.solve(&rhs));
            let (stiffer, stiffer_dense) = chain(nodes, |dof| diagonal + 1.0 + 0.01 * (dof % 7) as f64);
            let (x, y) = (
                sparse_system.factor(&stiffer, 0.0).unwrap().solve(&rhs).unwrap(),
                dense_system.factor(&stiffer_dense, 0.0).unwrap().solve(&rhs).unwrap(),
            );
            assert!((&x - &y).amax() <= 1e-9 * y.amax(), "{nodes} nodes, diagonal {diagonal} + 1");
            // Factored in a dropped factor's storage, it is what a fresh plan factors.
            assert!(!sparse_system.sparse.as_ref().unwrap().workspace.borrow().spare_values.is_empty());
            let fresh = ReducedSystem::new(pattern_of(&stiffer), None, free.clone());
            let reused = sparse_system.factor(&stiffer, 0.0).unwrap().solve(&rhs);
            assert_eq!(reused, fresh.factor(&stiffer, 0.0).unwrap().solve(&rhs));
        }
    }

    /// A block ordered by nested dissection and factored as two halves side by side solves as
    /// the whole block's factor does and counts as many negative eigenvalues, whether the block
    /// is definite or not, and its factor is kept and reused as the whole one's is.
    #[test]
    fn the_halves_solve_as_the_whole_block_and_count_its_negative_eigenvalues() {
        let (stiffness, positions, free) = grid(40);
        let pattern = pattern_of(&stiffness).expect("sparse");
        let whole = ReducedSystem::halved_from(Some(pattern), Some(&positions), free.clone(), usize::MAX);
        let halved = ReducedSystem::halved_from(Some(pattern), Some(&positions), free.clone(), 0);
        let halves = |system: &ReducedSystem| system.sparse.as_ref().expect("sparse").ordered.halves.is_some();
        assert!(halves(&halved) && !halves(&whole));
        // Each half's last supernode, measured, reaches into the separator: it is solved column
        // by column, the others by faer's dense kernels.
        let rhs = DVector::from_fn(free.len(), |i, _| ((i * 37) % 11) as f64 - 5.0);
        let mut negatives = Vec::new();
        // Shifts that make none, a few and many of the grid's eigenvalues negative, where LDLᵀ
        // without pivoting still solves it (checked below; at −14.5 it does not, whole or in
        // halves).
        for shift in [0.0, -6.0, -9.0, -12.5] {
            let (whole_factor, halved_factor) = (
                whole.factor(&stiffness, shift).expect("nonsingular"),
                halved.factor(&stiffness, shift).expect("nonsingular"),
            );
            assert_eq!(halved_factor.negative_eigenvalues(), whole_factor.negative_eigenvalues(), "shift {shift}");
            negatives.push(halved_factor.negative_eigenvalues().expect("sparse"));
            let (x, y) = (halved_factor.solve(&rhs).expect("finite"), whole_factor.solve(&rhs).expect("finite"));
            let residual = |x: &DVector<f64>| (halved.product(&stiffness, x) + x * shift - &rhs).amax();
            assert!(residual(&y) <= 1e-12 * rhs.amax(), "shift {shift}: the whole factor's residual {}", residual(&y));
            assert!(residual(&x) <= 1e-12 * rhs.amax(), "shift {shift}: the halves' residual {}", residual(&x));
            assert!((&x - &y).amax() <= 1e-12 * y.amax(), "shift {shift}");
        }
        assert_eq!(negatives[0], 0);
        assert!(negatives.windows(2).all(|pair| pair[0] < pair[1]), "{negatives:?}");
        // A stability check keeps its factor for the same stiffness; a dropped one's storage is
        // factored in again, to the same numbers.
        let first = halved.factor(&stiffness, 0.0).expect("nonsingular").solve(&rhs);
        assert!(halved.is_positive_definite(&stiffness));
        assert_eq!(halved.factor(&stiffness, 0.0).expect("kept").solve(&rhs), first);
        assert!(!halved.sparse.as_ref().expect("sparse").workspace.borrow().spare_values.is_empty());
        assert_eq!(halved.factor(&stiffness, 0.0).expect("nonsingular").solve(&rhs), first);
    }

    /// faer's dense Cholesky with nalgebra's substitutions solves as nalgebra's Cholesky, fails
    /// on an indefinite block or a non-finite entry, and a dense factor kept by a stability check
    /// serves the next factorization of the same block only.
    #[test]
    fn the_dense_cholesky_solves_as_nalgebras_and_is_kept_for_the_same_block() {
        let nodes = 12;
        let free: Vec<usize> = (0..3 * nodes).filter(|&d| d != 1 && d != 3 * nodes - 2).collect();
        let rhs = DVector::from_fn(free.len(), |i, _| ((i * 37) % 11) as f64 - 5.0);
        let (_, dense) = chain(nodes, |dof| 3.0 + 0.01 * (dof % 7) as f64);
        let reduced = dense.dense().select_rows(&free).select_columns(&free);
        let expected = reduced.clone().cholesky().expect("positive definite").solve(&rhs);
        let found = DenseCholesky::new(reduced.clone()).expect("positive definite").solve(&rhs);
        assert!((&found - &expected).amax() <= 1e-12 * expected.amax());
        assert!((&reduced * &found - &rhs).amax() <= 1e-12 * rhs.amax());
        let (_, indefinite) = chain(nodes, |dof| 0.9 + 0.01 * (dof % 7) as f64);
        assert!(DenseCholesky::new(indefinite.dense().select_rows(&free).select_columns(&free)).is_none());
        let mut poisoned = reduced.clone();
        poisoned[(4, 4)] = f64::NAN;
        assert!(DenseCholesky::new(poisoned).is_none());

        let system = ReducedSystem::new(None, None, free.clone());
        assert!(system.is_positive_definite(&dense));
        assert!(system.kept_dense.borrow().is_some(), "the stability check keeps its factor");
        let (_, stiffer) = chain(nodes, |dof| 4.0 + 0.01 * (dof % 7) as f64);
        let stiffer_solution = system.factor(&stiffer, 0.0).unwrap().solve(&rhs).unwrap();
        assert!(system.kept_dense.borrow().is_none(), "another block's factorization drops it");
        let stiffer_reduced = stiffer.dense().select_rows(&free).select_columns(&free);
        assert!((&stiffer_reduced * &stiffer_solution - &rhs).amax() <= 1e-12 * rhs.amax());
        assert!(system.keep(system.factor(&dense, 0.0).unwrap()));
        assert_eq!(system.factor(&dense, 0.0).unwrap().solve(&rhs).unwrap(), found);
        assert!(!system.keep(system.factor(&indefinite, 0.0).unwrap()), "an LU factor is not positive definite");
    }

    /// The sparse subspace iteration finds the lowest eigenpairs the dense eigensolver finds,
    /// on blocks with none, one and several negative eigenvalues, and both count them alike.
    #[test]
    fn the_lowest_modes_are_the_dense_eigensolvers() {
        for (nodes, diagonal) in [(40, 3.0), (40, 1.45), (60, 0.9)] {
            let free: Vec<usize> = (0..3 * nodes).filter(|&d| d != 1 && d != 3 * nodes - 2).collect();
            let (sparse, dense) = chain(nodes, |dof| diagonal + 0.01 * (dof % 7) as f64);
            let (sparse_system, dense_system) = (
                ReducedSystem::new(pattern_of(&sparse), None, free.clone()),
                ReducedSystem::new(None, None, free.clone()),
            );
            let negative = dense_system.negative_eigenvalues(&dense).unwrap();
            assert_eq!(sparse_system.negative_eigenvalues(&sparse), Some(negative), "{nodes} nodes, {diagonal}");
            let count = negative.clamp(1, 3);
            let expected = dense_system.lowest_modes(&dense, count, 1e-8, 30).unwrap();
            let found = sparse_system.lowest_modes(&sparse, count, 1e-8, 30).unwrap();
            let reduced = dense.dense().select_rows(&free).select_columns(&free);
            for ((value, vector), (expected_value, _)) in found.iter().zip(&expected) {
                assert!(
                    (value - expected_value).abs() <= 1e-8 * expected_value.abs().max(1.0),
                    "{value} vs {expected_value}"
                );
                let residual = (&reduced * vector - vector * *value).amax();
                assert!(residual <= 1e-6, "{nodes} nodes, {diagonal}: K v − λ v = {residual:e}");
                assert!((vector.norm() - 1.0).abs() < 1e-12);
            }
            if negative > 0 {
                assert!(found[0].0 < 0.0, "the most unstable mode first");
            }
        }
    }

    #[test]
    fn a_non_finite_entry_gives_no_factor_or_no_solution() {
        let (mut sparse, mut dense) = chain(5, |_| 3.0);
        sparse.add(4, 4, f64::NAN);
        dense.add(4, 4, f64::NAN);
        let free: Vec<usize> = (0..15).collect();
        assert!(ReducedSystem::new(pattern_of(&sparse), None, free.clone()).factor(&sparse, 0.0).is_none());
        let rhs = DVector::from_element(15, 1.0);
        let system = ReducedSystem::new(None, None, free);
        assert!(system.factor(&dense, 0.0).is_none_or(|factor| factor.solve(&rhs).is_none()));
        assert!(!system.is_positive_definite(&dense));
    }
}
