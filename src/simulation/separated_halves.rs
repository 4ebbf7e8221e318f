//! A large sheet's free block factored as two halves side by side, and the separator between.
//!
//! The nested dissection's first cut ([`super::ordering`]) parts the free coordinates into two
//! halves that do not couple and the separator between them. In that order the block is
//!
//! ```text
//! [ A₁  0   B₁ᵀ ]
//! [ 0   A₂  B₂ᵀ ]
//! [ B₁  B₂  C   ]
//! ```
//!
//! Each half is factored by faer's sparse LDLᵀ, on a core of its own, bordered by the separator
//! as `M_h = [A_h B_hᵀ; B_h cI] = L_h D_h L_hᵀ`. Eliminating its interior leaves the separator
//! `cI − B_h A_h⁻¹ B_hᵀ`, which its trailing columns factor; multiplied out, they give the
//! separator's Schur complement `S = C − Σ_h B_h A_h⁻¹ B_hᵀ`, factored densely. The block is
//! congruent to diag(A₁, A₂, S), so by Sylvester's law of inertia its negative eigenvalues are
//! the halves' negative interior pivots and S's. A solve eliminates the halves' interiors,
//! solves S and substitutes back.
//!
//! `c` is twice the largest row sum of |C|: where the block is positive definite,
//! `B_h A_h⁻¹ B_hᵀ < C`, so each bordered half is too, and its trailing pivots are well
//! conditioned. One factorization of the whole block runs on one core; the two halves hold
//! about as much work between them and run on two.

use super::linear_solver::compressed_columns;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::ldlt::factor::{LdltParams, LdltRegularization};
use faer::linalg::matmul::matmul;
use faer::linalg::triangular_solve::{solve_unit_lower_triangular_in_place, solve_unit_upper_triangular_in_place};
use faer::sparse::linalg::cholesky::supernodal::SymbolicSupernodalCholesky;
use faer::sparse::linalg::cholesky::{SymbolicCholesky, SymbolicCholeskyRaw};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use faer::{Accum, Mat, MatMut, MatRef, Par, Side, Spec};

/// The halves and separator of an ordered free block, and what each half's factorization
/// needs: its bordered block's pattern and symbolic factorization.
#[derive(Debug)]
pub(super) struct SeparatedHalves {
    /// Free coordinates in the first half, the second and the separator, in the ordered
    /// block's order.
    sizes: [usize; 3],
    halves: [Half; 2],
    /// The ordered block's stored entries in the separator's own block C: (entry, row,
    /// column), row ≥ column, counted from the separator's start.
    separator_entries: Vec<(usize, usize, usize)>,
}

/// One half bordered by the separator, its interior first.
#[derive(Debug)]
struct Half {
    /// Where its interior starts in the ordered block.
    offset: usize,
    /// How many coordinates its interior holds.
    interior: usize,
    /// The bordered block's lower triangle.
    block: SymbolicSparseColMat<usize>,
    /// The ordered block's entry each stored entry comes from; `None` for the separator's
    /// diagonal, c.
    source: Vec<Option<usize>>,
    symbolic: SymbolicCholesky<usize>,
}

/// One supernode of a supernodal LDLᵀ factor: consecutive columns whose rows below their own
/// are the same, `pattern`. Its values are its columns one after another, each its own
/// columns' rows (its pivot on the diagonal, L below it), then its pattern's.
struct Supernode<'a> {
    start: usize,
    width: usize,
    pattern: &'a [usize],
    stored: &'a [f64],
}

impl Supernode<'_> {
    /// Its rows: its own columns', then its pattern's.
    fn height(&self) -> usize {
        self.width + self.pattern.len()
    }

    /// Its `k`-th column: its own columns' rows, then its pattern's.
    fn column(&self, k: usize) -> (&[f64], &[f64]) {
        let height = self.height();
        self.stored[k * height..(k + 1) * height].split_at(self.width)
    }
}

/// The supernodes of the factor `values` under `symbolic`, in order.
fn supernodes<'a>(
    symbolic: &'a SymbolicSupernodalCholesky<usize>,
    values: &'a [f64],
) -> impl DoubleEndedIterator<Item = Supernode<'a>> + 'a {
    let (begin, end) = (symbolic.supernode_begin(), symbolic.supernode_end());
    let (pattern_at, values_at) = (symbolic.col_ptr_for_row_idx(), symbolic.col_ptr_for_val());
    (0..symbolic.n_supernodes()).map(move |s| Supernode {
        start: begin[s],
        width: end[s] - begin[s],
        pattern: &symbolic.row_idx()[pattern_at[s]..pattern_at[s + 1]],
        stored: &values[values_at[s]..values_at[s + 1]],
    })
}

/// The dot product of `a` and `b`, in eight partial sums so that it vectorizes.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let (a_chunks, b_chunks) = (a.chunks_exact(8), b.chunks_exact(8));
    let tail: f64 = a_chunks.remainder().iter().zip(b_chunks.remainder()).map(|(x, y)| x * y).sum();
    let mut sums = [0.0; 8];
    for (a, b) in a_chunks.zip(b_chunks) {
        for k in 0..8 {
            sums[k] += a[k] * b[k];
        }
    }
    sums.iter().sum::<f64>() + tail
}

/// The supernodal structure of `symbolic`, which [`SeparatedHalves::new`] requires.
fn supernodal(symbolic: &SymbolicCholesky<usize>) -> &SymbolicSupernodalCholesky<usize> {
    match symbolic.raw() {
        SymbolicCholeskyRaw::Supernodal(supernodal) => supernodal,
        SymbolicCholeskyRaw::Simplicial(_) => unreachable!("a half's factor is supernodal, as its plan checked"),
    }
}

impl SeparatedHalves {
    /// The halves of the ordered free block whose lower triangle is `ordered`: the first
    /// `sizes[0]` coordinates, the next `sizes[1]`, and the separator, the last `sizes[2]`.
    /// `symbolic_of` gives the symbolic factorization of a lower triangle already in order.
    /// `None` where a part is empty, where an entry couples the halves, or where a half's
    /// factor is not supernodal (too sparse to be worth parting).
    pub fn new(
        ordered: &SymbolicSparseColMat<usize>,
        sizes: [usize; 3],
        symbolic_of: impl Fn(usize, &[usize], &[usize]) -> SymbolicCholesky<usize>,
    ) -> Option<SeparatedHalves> {
        let [first, second, separator] = sizes;
        if sizes.contains(&0) || first + second + separator != ordered.ncols() {
            return None;
        }
        let separator_start = first + second;
        let offsets = [0, first];
        let interiors = [first, second];
        // Each half's stored entries, (column, row, source), in column order, rows sorted.
        let mut entries: [Vec<(usize, usize, Option<usize>)>; 2] = [Vec::new(), Vec::new()];
        let mut separator_entries = Vec::new();
        let (col_ptr, row_idx) = (ordered.col_ptr(), ordered.row_idx());
        for column in 0..ordered.ncols() {
            let stored = col_ptr[column]..col_ptr[column + 1];
            if column >= separator_start {
                for entry in stored {
                    separator_entries.push((entry, row_idx[entry] - separator_start, column - separator_start));
                }
                continue;
            }
            let half = usize::from(column >= first);
            let (offset, interior) = (offsets[half], interiors[half]);
            for entry in stored {
                let row = row_idx[entry];
                let local = if row >= separator_start {
                    interior + row - separator_start
                } else if (offset..offset + interior).contains(&row) {
                    row - offset
                } else {
                    return None;
                };
                entries[half].push((column - offset, local, Some(entry)));
            }
        }
        let halves = [0, 1].map(|half| {
            let mut stored = std::mem::take(&mut entries[half]);
            let interior = interiors[half];
            stored.extend((0..separator).map(|k| (interior + k, interior + k, None)));
            let n = interior + separator;
            let (col_ptr, rows, source) = compressed_columns(n, &stored);
            let symbolic = symbolic_of(n, &col_ptr, &rows);
            let block = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, rows);
            Half { offset: offsets[half], interior, block, source, symbolic }
        });
        let supernodal_halves =
            halves.iter().all(|half| matches!(half.symbolic.raw(), SymbolicCholeskyRaw::Supernodal(_)));
        supernodal_halves.then_some(SeparatedHalves { sizes, halves, separator_entries })
    }

    /// How many values a factor holds: each half's L and D, then the separator's dense S.
    pub fn value_count(&self) -> usize {
        self.halves.iter().map(|half| half.symbolic.len_val()).sum::<usize>() + self.sizes[2] * self.sizes[2]
    }

    /// The multiply-adds of one factorization on the longer of its two threads, by
    /// `factorization_work` of each half's symbolic factorization: that half's, its separator's
    /// trailing block multiplied out (m³ for m separator coordinates), then the Schur
    /// complement's dense factorization (m³/3).
    pub fn work(&self, factorization_work: impl Fn(&SymbolicCholesky<usize>) -> f64) -> f64 {
        let m = self.sizes[2] as f64;
        let longer = self.halves.iter().map(|half| factorization_work(&half.symbolic)).fold(0.0, f64::max);
        longer + m.powi(3) + m.powi(3) / 3.0
    }

    /// Scratch memory for each half's factorization and the separator's.
    pub fn scratch(&self) -> [MemBuffer; 3] {
        let params: Spec<LdltParams, f64> = Default::default();
        let half =
            |h: usize| MemBuffer::new(self.halves[h].symbolic.factorize_numeric_ldlt_scratch::<f64>(Par::Seq, params));
        let separator =
            faer::linalg::cholesky::ldlt::factor::cholesky_in_place_scratch::<f64>(self.sizes[2], Par::Seq, params);
        [half(0), half(1), MemBuffer::new(separator)]
    }

    /// Factors the ordered block whose stored values are `ordered` into `values`
    /// ([`SeparatedHalves::value_count`] of them), the halves on two threads; returns how many
    /// of its eigenvalues are negative. `None` where a pivot vanishes or is not finite.
    pub fn factor(&self, ordered: &[f64], values: &mut [f64], scratch: &mut [MemBuffer; 3]) -> Option<usize> {
        let m = self.sizes[2];
        let mut c_rows = vec![0.0; m];
        for &(entry, row, column) in &self.separator_entries {
            c_rows[row] += ordered[entry].abs();
            if row != column {
                c_rows[column] += ordered[entry].abs();
            }
        }
        let c = 2.0 * c_rows.iter().copied().fold(0.0, f64::max);
        let c = if c > 0.0 && c.is_finite() { c } else { 1.0 };
        let (first_values, rest) = values.split_at_mut(self.halves[0].symbolic.len_val());
        let (second_values, separator_values) = rest.split_at_mut(self.halves[1].symbolic.len_val());
        let [first_scratch, second_scratch, separator_scratch] = scratch;
        let inputs = [(first_values, first_scratch), (second_values, second_scratch)];
        let [first, second] =
            on_both(inputs, |h, (values, scratch)| self.halves[h].factor(ordered, c, values, scratch));
        let ((first_negative, first_trailing), (second_negative, second_trailing)) = (first?, second?);
        // S = C − Σ_h (cI − T_h), its lower triangle.
        let mut schur = MatMut::from_column_major_slice_mut(separator_values, m, m);
        for j in 0..m {
            for i in j..m {
                schur[(i, j)] = first_trailing[(i, j)] + second_trailing[(i, j)];
            }
            schur[(j, j)] -= 2.0 * c;
        }
        for &(entry, row, column) in &self.separator_entries {
            schur[(row, column)] += ordered[entry];
        }
        let params: Spec<LdltParams, f64> = Default::default();
        faer::linalg::cholesky::ldlt::factor::cholesky_in_place(
            schur.as_mut(),
            LdltRegularization::default(),
            Par::Seq,
            MemStack::new(separator_scratch),
            params,
        )
        .ok()?;
        let pivots: Vec<f64> = (0..m).map(|j| schur[(j, j)]).collect();
        if !pivots.iter().all(|d| d.is_finite() && *d != 0.0) {
            return None;
        }
        Some(first_negative + second_negative + pivots.iter().filter(|d| **d < 0.0).count())
    }

    /// Solves the factored block (`values`, from [`SeparatedHalves::factor`]) in place, `x`
    /// in the ordered block's order.
    pub fn solve(&self, values: &[f64], x: &mut [f64]) {
        let m = self.sizes[2];
        let separator_start = self.sizes[0] + self.sizes[1];
        let (first_values, rest) = values.split_at(self.halves[0].symbolic.len_val());
        let (second_values, separator_values) = rest.split_at(self.halves[1].symbolic.len_val());
        let half_values = [first_values, second_values];
        let locals = on_both([(), ()], |h, ()| {
            let half = &self.halves[h];
            let mut local = x[half.offset..half.offset + half.interior].to_vec();
            local.resize(half.interior + m, 0.0);
            let mut gathered = Vec::new();
            half.eliminate(half_values[h], &mut local, &mut gathered);
            (local, gathered)
        });
        // Each half's separator part is now −B_h A_h⁻¹ b_h.
        let separator = &mut x[separator_start..];
        for (k, value) in separator.iter_mut().enumerate() {
            *value += locals[0].0[self.halves[0].interior + k] + locals[1].0[self.halves[1].interior + k];
        }
        solve_dense_ldlt(separator_values, m, separator);
        let separator: &[f64] = separator;
        let interiors = on_both(locals, |h, (mut local, mut gathered)| {
            let half = &self.halves[h];
            local[half.interior..].copy_from_slice(separator);
            half.substitute(half_values[h], &mut local, &mut gathered);
            local.truncate(half.interior);
            local
        });
        for (half, interior) in self.halves.iter().zip(interiors) {
            x[half.offset..half.offset + half.interior].copy_from_slice(&interior);
        }
    }
}

impl Half {
    /// Factors the bordered half, its separator's diagonal `c`, into `values`: its negative
    /// interior pivots, and its separator's trailing block `cI − B A⁻¹ Bᵀ`, multiplied out of
    /// the trailing columns' L and D as L D Lᵀ (the whole square; the Schur complement reads its
    /// lower triangle). `None` where a pivot vanishes or is not finite.
    fn factor(
        &self,
        ordered: &[f64],
        c: f64,
        values: &mut [f64],
        scratch: &mut MemBuffer,
    ) -> Option<(usize, Mat<f64>)> {
        let block: Vec<f64> = self.source.iter().map(|source| source.map_or(c, |entry| ordered[entry])).collect();
        let params: Spec<LdltParams, f64> = Default::default();
        self.symbolic
            .factorize_numeric_ldlt(
                values,
                SparseColMatRef::new(self.block.as_ref(), &block),
                Side::Lower,
                LdltRegularization::default(),
                Par::Seq,
                MemStack::new(scratch),
                params,
            )
            .ok()?;
        let m = self.block.ncols() - self.interior;
        let mut negative = 0;
        let mut lower = Mat::<f64>::identity(m, m);
        let mut pivots = vec![0.0; m];
        for supernode in supernodes(supernodal(&self.symbolic), values) {
            for k in 0..supernode.width {
                let (own, below) = supernode.column(k);
                let (index, pivot) = (supernode.start + k, own[k]);
                if !(pivot.is_finite() && pivot != 0.0) {
                    return None;
                }
                if index < self.interior {
                    negative += usize::from(pivot < 0.0);
                    continue;
                }
                let j = index - self.interior;
                pivots[j] = pivot;
                let rows = (supernode.start + k + 1..supernode.start + supernode.width)
                    .chain(supernode.pattern.iter().copied());
                for (row, &value) in rows.zip(own[k + 1..].iter().chain(below)) {
                    lower[(row - self.interior, j)] = value;
                }
            }
        }
        let scaled = Mat::from_fn(m, m, |i, j| lower[(i, j)] * pivots[j]);
        let mut trailing = Mat::<f64>::zeros(m, m);
        matmul(trailing.as_mut(), Accum::Replace, scaled.as_ref(), lower.transpose(), 1.0, Par::Seq);
        Some((negative, trailing))
    }

    /// Eliminates the interior of `x` (interior, then separator): x ← L⁻¹ x over the interior's
    /// columns, by faer's dense kernels on each supernode inside the interior, column by column
    /// on the one that reaches into the separator. A supernode's pattern's part is summed in
    /// `gathered` and scattered.
    fn eliminate(&self, values: &[f64], x: &mut [f64], gathered: &mut Vec<f64>) {
        for supernode in supernodes(supernodal(&self.symbolic), values) {
            let (start, width, height) = (supernode.start, supernode.width, supernode.height());
            if start >= self.interior {
                break;
            }
            gathered.clear();
            gathered.resize(supernode.pattern.len(), 0.0);
            if start + width <= self.interior {
                let (top, bottom) =
                    MatRef::from_column_major_slice(supernode.stored, height, width).split_at_row(width);
                let mut own = MatMut::from_column_major_slice_mut(&mut x[start..start + width], width, 1);
                solve_unit_lower_triangular_in_place(top, own.as_mut(), Par::Seq);
                let sums = MatMut::from_column_major_slice_mut(gathered, height - width, 1);
                matmul(sums, Accum::Replace, bottom, own.as_ref(), 1.0, Par::Seq);
            } else {
                for k in 0..self.interior - start {
                    let (own, below) = supernode.column(k);
                    let at = x[start + k];
                    for (value, l) in x[start + k + 1..start + width].iter_mut().zip(&own[k + 1..]) {
                        *value -= l * at;
                    }
                    for (sum, l) in gathered.iter_mut().zip(below) {
                        *sum += l * at;
                    }
                }
            }
            for (&row, sum) in supernode.pattern.iter().zip(gathered.iter()) {
                x[row] -= sum;
            }
        }
    }

    /// Substitutes back over the interior of `x`, whose separator part is solved: the interior
    /// ← L⁻ᵀ (D⁻¹ interior − the separator's part), supernode by supernode as
    /// [`Half::eliminate`] goes, backwards.
    fn substitute(&self, values: &[f64], x: &mut [f64], gathered: &mut Vec<f64>) {
        for supernode in supernodes(supernodal(&self.symbolic), values).rev() {
            let (start, width, height) = (supernode.start, supernode.width, supernode.height());
            if start >= self.interior {
                continue;
            }
            gathered.clear();
            gathered.extend(supernode.pattern.iter().map(|&row| x[row]));
            if start + width <= self.interior {
                let block = MatRef::from_column_major_slice(supernode.stored, height, width);
                let (top, bottom) = block.split_at_row(width);
                let own = &mut x[start..start + width];
                own.iter_mut().enumerate().for_each(|(k, value)| *value /= top[(k, k)]);
                let mut own = MatMut::from_column_major_slice_mut(own, width, 1);
                let pattern = MatRef::from_column_major_slice(gathered, height - width, 1);
                matmul(own.as_mut(), Accum::Add, bottom.transpose(), pattern, -1.0, Par::Seq);
                solve_unit_upper_triangular_in_place(top.transpose(), own, Par::Seq);
            } else {
                for k in (0..self.interior - start).rev() {
                    let (own, below) = supernode.column(k);
                    let later = dot(&own[k + 1..], &x[start + k + 1..start + width]) + dot(below, gathered);
                    x[start + k] = x[start + k] / own[k] - later;
                }
            }
        }
    }
}

/// `work` on each half with its input, the second half on a thread of its own.
fn on_both<I: Send, T: Send>(inputs: [I; 2], work: impl Fn(usize, I) -> T + Sync) -> [T; 2] {
    let [first, second] = inputs;
    std::thread::scope(|scope| {
        let second = scope.spawn(|| work(1, second));
        let first = work(0, first);
        [first, second.join().expect("a half's work panicked")]
    })
}

/// Solves in place with the dense LDLᵀ factor `values` (column-major `m` × `m`, L below the
/// diagonal, D on it).
fn solve_dense_ldlt(values: &[f64], m: usize, x: &mut [f64]) {
    let column = |j: usize| &values[j * m..(j + 1) * m];
    for j in 0..m {
        let at = x[j];
        for (value, l) in x[j + 1..].iter_mut().zip(&column(j)[j + 1..]) {
            *value -= l * at;
        }
    }
    for (j, value) in x.iter_mut().enumerate() {
        *value /= column(j)[j];
    }
    for j in (0..m).rev() {
        let later = dot(&column(j)[j + 1..], &x[j + 1..]);
        x[j] -= later;
    }
}
