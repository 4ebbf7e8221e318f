//! A fill-reducing ordering of a sheet's nodes by nested dissection of its rest geometry.
//!
//! A sheet's mesh is a surface: cut it across its longer extent and the nodes that touch the
//! cut separate the two halves, so no node of one half couples to one of the other. Numbering
//! each half first (each cut again the same way) and the separators last confines the factor's
//! fill to the halves and the separators' dense blocks (George's nested dissection). faer's
//! approximate minimum degree (AMD) takes no account of the geometry, and on the 32 × 32 sheet
//! its factor holds 4.86 M entries against this ordering's 4.35 M. Each set here is cut at its
//! median node along the axis of its largest extent, the separator taken on the upper side of
//! the cut, and the halves are cut down to [`LEAF_NODES`] nodes.
//!
//! [`crate::simulation::linear_solver`] orders by this where the factorization takes less work
//! than under AMD. On the square sheets without strings of `examples/simulation_scale.rs`
//! (N5B8, K_b/K_f = 100), in multiply-adds per factorization: 32 × 32 cells 9.5e8 against AMD's
//! 1.42e9, and 91 to 118 ms per Newton iteration against 122 to 137 ms (three runs each, the
//! two alternating); 16 × 16 cells 1.07e8 against 1.14e8; 8 × 8 cells 1.17e7 against 8.5e6,
//! where AMD stays; so it does on the 6 × 6 sheet with bands of 16 mm (3.1e6 against 4.1e6)
//! and the uniform template at 10 × 10 cells (2.2e7 against 2.6e7).

use nalgebra::Vector3;

/// Sets of this many nodes or fewer are not cut again. Measured at 32 × 32 cells with each
/// leaf ordered by AMD (three runs each, alternating in one process): leaves of 2 to 16 nodes
/// factor about equally fast, leaves of 50 or 200 nodes more slowly (93 to 108 ms per Newton
/// iteration against 85 to 92 ms). In leaves this small the order hardly matters, so it is
/// left as it comes.
pub(super) const LEAF_NODES: usize = 8;

/// A nested-dissection order of a set of nodes, and its first cut.
pub(super) struct Dissection {
    /// The nodes, each once.
    pub order: Vec<usize>,
    /// How many nodes come in the first cut's lower part, its upper part and their separator,
    /// in that order at the head of `order`: no node of the lower part couples to one of the
    /// upper part. A set of [`LEAF_NODES`] or fewer is not cut: all its nodes are counted in
    /// the first.
    pub first_cut: [usize; 3],
}

/// The nodes `nodes` in nested-dissection order, by their `positions` (mm) and the nodes each
/// couples to, `neighbours[node]`. Each set is split at its median node along the axis of its
/// largest extent; the nodes of the upper part that couple to the lower part are its separator,
/// numbered after both parts.
pub(super) fn nested_dissection(nodes: &[usize], positions: &[Vector3<f64>], neighbours: &[Vec<usize>]) -> Dissection {
    let mut order = Vec::with_capacity(nodes.len());
    let mut lower = vec![false; positions.len()];
    let first_cut = dissect(nodes.to_vec(), positions, neighbours, &mut lower, &mut order);
    Dissection { order, first_cut }
}

/// Appends `set`'s nodes to `order`, cut as [`nested_dissection`] says, and returns the sizes
/// of its cut's parts ([`Dissection::first_cut`]). `lower` is all false on entry and on return. Each call recurses on sets strictly smaller than its own (the lower
/// part holds half of it, the upper part less than all), so the recursion ends.
fn dissect(
    mut set: Vec<usize>,
    positions: &[Vector3<f64>],
    neighbours: &[Vec<usize>],
    lower: &mut [bool],
    order: &mut Vec<usize>,
) -> [usize; 3] {
    if set.len() <= LEAF_NODES {
        let size = set.len();
        order.extend(set);
        return [size, 0, 0];
    }
    let extent = |axis: usize| {
        let (low, high) = set.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(low, high), &n| {
            (low.min(positions[n][axis]), high.max(positions[n][axis]))
        });
        high - low
    };
    let axis = (0..3).max_by(|&a, &b| extent(a).total_cmp(&extent(b))).expect("three axes");
    // Ties broken by node number, so that the order does not depend on the sort's.
    set.sort_unstable_by(|&a, &b| positions[a][axis].total_cmp(&positions[b][axis]).then(a.cmp(&b)));
    let upper = set.split_off(set.len() / 2);
    set.iter().for_each(|&n| lower[n] = true);
    let (separator, rest): (Vec<usize>, Vec<usize>) =
        upper.into_iter().partition(|&n| neighbours[n].iter().any(|&m| lower[m]));
    set.iter().for_each(|&n| lower[n] = false);
    let sizes = [set.len(), rest.len(), separator.len()];
    dissect(set, positions, neighbours, lower, order);
    dissect(rest, positions, neighbours, lower, order);
    order.extend(separator);
    sizes
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A grid of `width` × `height` nodes 1 mm apart in the xy plane, node x + width · y at
    /// (x, y), each coupled to its eight neighbours and itself.
    fn grid(width: usize, height: usize) -> (Vec<Vector3<f64>>, Vec<Vec<usize>>) {
        let positions =
            (0..width * height).map(|n| Vector3::new((n % width) as f64, (n / width) as f64, 0.0)).collect();
        let inside = |x: isize, y: isize| (0..width as isize).contains(&x) && (0..height as isize).contains(&y);
        let neighbours = (0..width * height)
            .map(|n| {
                let (x, y) = ((n % width) as isize, (n / width) as isize);
                (-1..=1)
                    .flat_map(|dy| (-1..=1).map(move |dx| (x + dx, y + dy)))
                    .filter(|&(x, y)| inside(x, y))
                    .map(|(x, y)| y as usize * width + x as usize)
                    .collect()
            })
            .collect();
        (positions, neighbours)
    }

    #[test]
    fn every_node_is_ordered_once() {
        let (positions, neighbours) = grid(20, 20);
        let nodes: Vec<usize> = (0..400).filter(|n| n % 7 != 3).collect();
        let mut order = nested_dissection(&nodes, &positions, &neighbours).order;
        order.sort_unstable();
        assert_eq!(order, nodes);
    }

    #[test]
    fn the_first_separator_parts_the_nodes_before_it() {
        // A grid 20 nodes wide and 10 high is cut first across x, at its median: the lower part
        // is x < 10, the separator the column x = 10, ordered last, and the upper part x > 10
        // comes between them.
        let (positions, neighbours) = grid(20, 10);
        let nodes: Vec<usize> = (0..200).collect();
        let Dissection { order, first_cut } = nested_dissection(&nodes, &positions, &neighbours);
        assert_eq!(first_cut, [100, 90, 10]);
        let column = |n: usize| n % 20;
        assert!(order[..100].iter().all(|&n| column(n) < 10));
        assert!(order[100..190].iter().all(|&n| column(n) > 10));
        assert!(order[190..].iter().all(|&n| column(n) == 10));
        // No node before the separator couples across it.
        for &a in order[..100].iter() {
            assert!(neighbours[a].iter().all(|&m| column(m) <= 10), "node {a} couples across the cut");
        }
    }

    #[test]
    fn sets_of_a_leaf_or_less_keep_their_order_and_coincident_nodes_still_split() {
        let (positions, neighbours) = grid(3, 3);
        let few: Vec<usize> = (0..LEAF_NODES).rev().collect();
        let leaf = nested_dissection(&few, &positions, &neighbours);
        assert_eq!((leaf.order, leaf.first_cut), (few.clone(), [LEAF_NODES, 0, 0]));
        // Nodes all at one point, each coupled to every other: every cut is by node number,
        // and the recursion still ends.
        let positions = vec![Vector3::zeros(); 40];
        let neighbours: Vec<Vec<usize>> = (0..40).map(|_| (0..40).collect()).collect();
        let mut order = nested_dissection(&(0..40).collect::<Vec<_>>(), &positions, &neighbours).order;
        order.sort_unstable();
        assert_eq!(order, (0..40).collect::<Vec<_>>());
    }
}
