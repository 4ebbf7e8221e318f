//! The stiffness matrix, the energy's Hessian (N/mm) in every node coordinate, as the model
//! stores it: dense for a cell, sparse in a fixed pattern for a sheet, where a dense matrix of
//! 25,000 coordinates would take 5 GB.
//!
//! Two nodes couple when an element holds both, as a 3 × 3 block. The pattern is found once per
//! model from the elements' node lists ([`BlockPattern::from_elements`]), and so is each
//! element's place in it ([`ElementBlocks`]); each assembly then adds into its slots, and a
//! factorization's symbolic part is computed once for it.

use nalgebra::{DMatrix, DVector};
use std::borrow::Cow;
use std::sync::Arc;

/// Which nodes couple, and where each coupling's 3 × 3 block lies in the values.
///
/// Both triangles are stored, column by column: node b's three columns hold, each, three rows
/// per node coupled to b, in node order.
#[derive(Debug, Clone, PartialEq)]
pub struct BlockPattern {
    /// Each node's coupled nodes, sorted, itself among them.
    neighbours: Vec<Vec<usize>>,
    /// Where each node's first column starts in the values.
    start: Vec<usize>,
    /// Stored entries.
    entries: usize,
}

impl BlockPattern {
    /// The pattern of `node_count` nodes coupled by elements whose node lists `each_element`
    /// hands to its callback.
    pub fn from_elements(node_count: usize, each_element: impl FnOnce(&mut dyn FnMut(&[usize]))) -> BlockPattern {
        let mut neighbours: Vec<Vec<usize>> = (0..node_count).map(|node| vec![node]).collect();
        each_element(&mut |nodes: &[usize]| {
            for &a in nodes {
                neighbours[a].extend_from_slice(nodes);
            }
        });
        let mut start = Vec::with_capacity(node_count);
        let mut entries = 0;
        for list in &mut neighbours {
            list.sort_unstable();
            list.dedup();
            start.push(entries);
            entries += 9 * list.len();
        }
        BlockPattern { neighbours, start, entries }
    }

    /// Coordinates: three per node.
    pub fn dofs(&self) -> usize {
        3 * self.neighbours.len()
    }

    /// Each node's coupled nodes, sorted, itself among them.
    pub fn neighbours(&self) -> &[Vec<usize>] {
        &self.neighbours
    }

    /// Stored entries, both triangles.
    pub fn entries(&self) -> usize {
        self.entries
    }

    /// The slot of entry (`row`, `column`), if the pattern holds it.
    fn slot(&self, row: usize, column: usize) -> Option<usize> {
        let (node, axis) = (column / 3, column % 3);
        let list = &self.neighbours[node];
        let position = list.binary_search(&(row / 3)).ok()?;
        Some(self.start[node] + axis * 3 * list.len() + 3 * position + row % 3)
    }

    /// The first slot of the block of nodes (`row_node`, `column_node`): its entry (i, k) lies at
    /// that slot + k · [`BlockPattern::column_stride`] + i.
    fn block(&self, row_node: usize, column_node: usize) -> Option<usize> {
        let list = &self.neighbours[column_node];
        let position = list.binary_search(&row_node).ok()?;
        Some(self.start[column_node] + 3 * position)
    }

    /// The distance between two columns of one node's block in the values.
    fn column_stride(&self, column_node: usize) -> usize {
        3 * self.neighbours[column_node].len()
    }

    /// Column `column`'s stored entries: (row, slot), rows increasing.
    pub fn column(&self, column: usize) -> impl Iterator<Item = (usize, usize)> + '_ {
        let (node, axis) = (column / 3, column % 3);
        let list = &self.neighbours[node];
        let first = self.start[node] + axis * 3 * list.len();
        list.iter().flat_map(|&n| (0..3).map(move |i| 3 * n + i)).enumerate().map(move |(k, row)| (row, first + k))
    }
}

/// A stiffness in a [`BlockPattern`].
#[derive(Debug, Clone, PartialEq)]
pub struct SparseStiffness {
    pattern: Arc<BlockPattern>,
    values: Vec<f64>,
}

impl SparseStiffness {
    /// Zeros in `pattern`.
    pub fn zeros(pattern: Arc<BlockPattern>) -> SparseStiffness {
        let values = vec![0.0; pattern.entries()];
        SparseStiffness { pattern, values }
    }

    /// Its pattern.
    pub fn pattern(&self) -> &Arc<BlockPattern> {
        &self.pattern
    }

    /// The stored values, in the pattern's slots.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// Adds an element's Hessian, `hessian(row, column)` in its `nodes`' coordinates: one block
    /// look-up per pair of nodes.
    ///
    /// # Panics
    /// When the pattern lacks a pair of the element's nodes.
    #[inline(never)]
    pub fn add_element(&mut self, nodes: &[usize], hessian: impl Fn(usize, usize) -> f64) {
        let SparseStiffness { pattern, values } = self;
        let first =
            |p: usize, q: usize| pattern.block(nodes[p], nodes[q]).expect("every element's nodes are in the pattern");
        add_blocks(pattern, values, nodes, first, hessian);
    }

    /// [`SparseStiffness::add_element`] with the blocks' first slots looked up once, in
    /// `blocks` ([`ElementBlocks::of`]).
    #[inline(never)]
    pub fn add_element_at(&mut self, nodes: &[usize], blocks: &[usize], hessian: impl Fn(usize, usize) -> f64) {
        let n = nodes.len();
        add_blocks(&self.pattern, &mut self.values, nodes, |p, q| blocks[q * n + p], hessian);
    }
}

/// Adds an element's Hessian into `values` in `pattern`, the block of its `p`-th node's rows and
/// `q`-th node's columns starting at slot `first(p, q)`.
#[inline(always)]
fn add_blocks(
    pattern: &BlockPattern,
    values: &mut [f64],
    nodes: &[usize],
    first: impl Fn(usize, usize) -> usize,
    hessian: impl Fn(usize, usize) -> f64,
) {
    for (q, &b) in nodes.iter().enumerate() {
        let stride = pattern.column_stride(b);
        for p in 0..nodes.len() {
            let first = first(p, q);
            for k in 0..3 {
                for i in 0..3 {
                    values[first + k * stride + i] += hessian(3 * p + i, 3 * q + k);
                }
            }
        }
    }
}

/// Each element's blocks in a [`BlockPattern`], looked up once per model instead of at every
/// assembly: the look-ups took about two fifths of the sparse assembly's additions.
///
/// Elements are numbered in the order the model lists them (effect by effect, each effect's in
/// its own order); an assembly finds element k's blocks only when it hands the same nodes.
#[derive(Debug, Clone, PartialEq)]
pub struct ElementBlocks {
    /// Where element k's nodes start in `nodes`, and its blocks in `blocks`; one more entry
    /// closes the last element.
    first_node: Vec<usize>,
    first_block: Vec<usize>,
    nodes: Vec<usize>,
    /// Element k's blocks' first slots, the block of its p-th and q-th nodes at
    /// `first_block[k] + q · (its node count) + p`.
    blocks: Vec<usize>,
}

impl ElementBlocks {
    /// The blocks in `pattern` of the elements whose node lists `each_element` hands to its
    /// callback, in that order.
    ///
    /// # Panics
    /// When the pattern lacks a pair of an element's nodes.
    pub fn of(pattern: &BlockPattern, each_element: impl FnOnce(&mut dyn FnMut(&[usize]))) -> ElementBlocks {
        let mut table =
            ElementBlocks { first_node: vec![0], first_block: vec![0], nodes: Vec::new(), blocks: Vec::new() };
        each_element(&mut |nodes: &[usize]| {
            for &b in nodes {
                for &a in nodes {
                    table.blocks.push(pattern.block(a, b).expect("every element's nodes are in the pattern"));
                }
            }
            table.nodes.extend_from_slice(nodes);
            table.first_node.push(table.nodes.len());
            table.first_block.push(table.blocks.len());
        });
        table
    }

    /// Element `element`'s blocks, when its nodes are `nodes`.
    pub fn of_element(&self, element: usize, nodes: &[usize]) -> Option<&[usize]> {
        let listed = self.nodes.get(*self.first_node.get(element)?..*self.first_node.get(element + 1)?)?;
        (listed == nodes).then(|| &self.blocks[self.first_block[element]..self.first_block[element + 1]])
    }
}

/// The stiffness, dense or sparse.
#[derive(Debug, Clone, PartialEq)]
pub enum Stiffness {
    /// Every entry.
    Dense(DMatrix<f64>),
    /// The entries of coupled nodes.
    Sparse(SparseStiffness),
}

impl Stiffness {
    /// Adds `value` to entry (`row`, `column`): the tests' entry-by-entry assembly (elements add
    /// through [`SparseStiffness::add_element`] or the dense loop of the accumulator).
    ///
    /// # Panics
    /// On a sparse stiffness, when the pattern lacks the entry: the elements' node lists
    /// ([`BlockPattern::from_elements`]) must name every node an element adds to.
    #[cfg(test)]
    pub fn add(&mut self, row: usize, column: usize, value: f64) {
        match self {
            Stiffness::Dense(matrix) => matrix[(row, column)] += value,
            Stiffness::Sparse(sparse) => {
                let slot = sparse.pattern.slot(row, column).expect("every element's nodes are in the pattern");
                sparse.values[slot] += value;
            }
        }
    }

    /// Adds `other`, entry by entry.
    ///
    /// # Panics
    /// When the two are not both dense of one size or both sparse in one pattern.
    pub fn absorb(&mut self, other: &Stiffness) {
        match (self, other) {
            (Stiffness::Dense(matrix), Stiffness::Dense(other)) => *matrix += other,
            (Stiffness::Sparse(sparse), Stiffness::Sparse(other)) => {
                assert!(Arc::ptr_eq(&sparse.pattern, &other.pattern), "stiffnesses in one pattern");
                sparse.values.iter_mut().zip(&other.values).for_each(|(value, other)| *value += other);
            }
            _ => panic!("a dense and a sparse stiffness cannot be added"),
        }
    }

    /// `self` times `factor` plus `other` times `other_factor`, entry by entry, and `diagonal`
    /// (one value per coordinate) on the diagonal: the time integration's matrices.
    ///
    /// # Panics
    /// When the two are not both dense of one size or both sparse in one pattern.
    pub fn combined(&self, factor: f64, other: &Stiffness, other_factor: f64, diagonal: &DVector<f64>) -> Stiffness {
        match (self, other) {
            (Stiffness::Dense(matrix), Stiffness::Dense(other)) => {
                Stiffness::Dense(matrix * factor + other * other_factor + DMatrix::from_diagonal(diagonal))
            }
            (Stiffness::Sparse(sparse), Stiffness::Sparse(other)) => {
                assert!(Arc::ptr_eq(&sparse.pattern, &other.pattern), "stiffnesses in one pattern");
                let mut values: Vec<f64> =
                    sparse.values.iter().zip(&other.values).map(|(a, b)| a * factor + b * other_factor).collect();
                for (dof, value) in diagonal.iter().enumerate() {
                    values[sparse.pattern.slot(dof, dof).expect("every node couples with itself")] += value;
                }
                Stiffness::Sparse(SparseStiffness { pattern: Arc::clone(&sparse.pattern), values })
            }
            _ => panic!("a dense and a sparse stiffness cannot be combined"),
        }
    }

    /// Every entry back to zero, keeping its storage.
    pub fn clear(&mut self) {
        match self {
            Stiffness::Dense(matrix) => matrix.fill(0.0),
            Stiffness::Sparse(sparse) => sparse.values.fill(0.0),
        }
    }

    /// Entry (`row`, `column`): zero where two nodes do not couple.
    pub fn get(&self, row: usize, column: usize) -> f64 {
        match self {
            Stiffness::Dense(matrix) => matrix[(row, column)],
            Stiffness::Sparse(sparse) => sparse.pattern.slot(row, column).map_or(0.0, |slot| sparse.values[slot]),
        }
    }

    /// Coordinates: its rows and columns.
    pub fn dofs(&self) -> usize {
        match self {
            Stiffness::Dense(matrix) => matrix.nrows(),
            Stiffness::Sparse(sparse) => sparse.pattern.dofs(),
        }
    }

    /// The stiffness times `x` (a vector of every coordinate).
    pub fn times(&self, x: &DVector<f64>) -> DVector<f64> {
        match self {
            Stiffness::Dense(matrix) => matrix * x,
            Stiffness::Sparse(sparse) => {
                let mut y = DVector::zeros(x.len());
                for (column, &value) in x.iter().enumerate().filter(|(_, value)| **value != 0.0) {
                    for (row, slot) in sparse.pattern.column(column) {
                        y[row] += sparse.values[slot] * value;
                    }
                }
                y
            }
        }
    }

    /// The largest entry's magnitude.
    pub fn amax(&self) -> f64 {
        match self {
            Stiffness::Dense(matrix) => matrix.amax(),
            Stiffness::Sparse(sparse) => sparse.values.iter().fold(0.0, |m: f64, v| m.max(v.abs())),
        }
    }

    /// Every entry, for the dense solvers (force control, dynamics) and the tests.
    pub fn dense(&self) -> Cow<'_, DMatrix<f64>> {
        match self {
            Stiffness::Dense(matrix) => Cow::Borrowed(matrix),
            Stiffness::Sparse(sparse) => {
                let n = sparse.pattern.dofs();
                let mut matrix = DMatrix::zeros(n, n);
                for column in 0..n {
                    for (row, slot) in sparse.pattern.column(column) {
                        matrix[(row, column)] = sparse.values[slot];
                    }
                }
                Cow::Owned(matrix)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sparse_stiffness_holds_what_a_dense_one_holds() {
        // Three elements on five nodes, seven pairs of them coupled: nodes 0 and 4 never share one.
        let elements: [&[usize]; 3] = [&[0, 1, 2], &[2, 3], &[3, 4, 1]];
        let pattern = Arc::new(BlockPattern::from_elements(5, |each| elements.iter().for_each(|nodes| each(nodes))));
        let mut sparse = Stiffness::Sparse(SparseStiffness::zeros(pattern.clone()));
        let mut dense = Stiffness::Dense(DMatrix::zeros(15, 15));
        for (k, nodes) in elements.iter().enumerate() {
            for &a in nodes.iter() {
                for &b in nodes.iter() {
                    for (i, j) in (0..3).flat_map(|i| (0..3).map(move |j| (i, j))) {
                        let value = (k + 1) as f64 * (1.0 + (3 * a + i) as f64 * 0.1 + (3 * b + j) as f64 * 0.01);
                        sparse.add(3 * a + i, 3 * b + j, value);
                        dense.add(3 * a + i, 3 * b + j, value);
                    }
                }
            }
        }
        assert_eq!(sparse.dense().as_ref(), dense.dense().as_ref());
        let x = DVector::from_fn(15, |k, _| if k % 4 == 1 { 0.0 } else { 1.0 + k as f64 });
        assert!((sparse.times(&x) - dense.times(&x)).amax() <= 1e-12 * dense.times(&x).amax());
        assert_eq!(sparse.dofs(), 15);
        // Element by element, a block look-up per pair of nodes, gives the same entries.
        let mut by_element = SparseStiffness::zeros(pattern.clone());
        for (k, nodes) in elements.iter().enumerate() {
            by_element.add_element(nodes, |r, c| {
                let (row, column) = (3 * nodes[r / 3] + r % 3, 3 * nodes[c / 3] + c % 3);
                (k + 1) as f64 * (1.0 + row as f64 * 0.1 + column as f64 * 0.01)
            });
        }
        assert_eq!(Stiffness::Sparse(by_element).dense().as_ref(), dense.dense().as_ref());
        // So do the blocks looked up once, for the elements listed in the same order.
        let blocks = ElementBlocks::of(&pattern, |each| elements.iter().for_each(|nodes| each(nodes)));
        let mut at_blocks = SparseStiffness::zeros(pattern.clone());
        for (k, nodes) in elements.iter().enumerate() {
            let element_blocks = blocks.of_element(k, nodes).expect("the element's own nodes");
            at_blocks.add_element_at(nodes, element_blocks, |r, c| {
                let (row, column) = (3 * nodes[r / 3] + r % 3, 3 * nodes[c / 3] + c % 3);
                (k + 1) as f64 * (1.0 + row as f64 * 0.1 + column as f64 * 0.01)
            });
        }
        assert_eq!(Stiffness::Sparse(at_blocks).dense().as_ref(), dense.dense().as_ref());
        // Another element's nodes, or an element past the last, find no blocks.
        assert_eq!(blocks.of_element(1, elements[0]), None);
        assert_eq!(blocks.of_element(0, &[1, 0, 2]), None);
        assert_eq!(blocks.of_element(3, elements[2]), None);
        assert_eq!(sparse.get(0, 14), 0.0);
        assert_eq!(pattern.entries(), 9 * (5 + 2 * 7));
        for column in 0..15 {
            let rows: Vec<usize> = pattern.column(column).map(|(row, _)| row).collect();
            assert!(rows.windows(2).all(|w| w[0] < w[1]), "rows increase");
            for (row, slot) in pattern.column(column) {
                assert_eq!(pattern.slot(row, column), Some(slot));
            }
        }
    }
}
