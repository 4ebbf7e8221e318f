//! How close the covers come across each kind of crease along a simulated loading, and where
//! they first touch: the simulation's answer to the build's clearance check
//! ([`crate::layers::clearance`]). On a sheet each kind of crease (a cell's own, or one between
//! cells, parallel to each cell crease) reports the tightest of its creases.

use super::mesh::CellMesh;
use crate::layers::CoverSection;
use crate::pattern::{Crease, CreasePlace, fold_angle};
use nalgebra::Vector3;

/// The covers across one kind of crease along a loading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoverApproach {
    /// The crease, or the cell crease it is parallel to.
    pub crease: Crease,
    /// Where such creases lie: a cell has only its own.
    pub place: CreasePlace,
    /// The smallest gap between the covers across any such crease over the loading's states
    /// (mm); negative while the penalty holds them in contact.
    pub clearance: f64,
    /// The cell or sheet length where it occurs (mm).
    pub length: f64,
    /// The length where the covers across one of them first touch along the loading (mm),
    /// interpolated between states, if they do.
    pub touches_at: Option<f64>,
}

/// The covers across one crease along a loading.
struct OneCrease {
    /// The smallest gap (mm).
    clearance: f64,
    /// The length where it occurs (mm).
    length: f64,
    /// The index of the state by which its covers first touch, and the length where they do.
    touch: Option<(usize, f64)>,
}

/// The covers' approach across the crease of `section`, whose hinge is `nodes`.
fn across_one(section: &CoverSection, nodes: [usize; 4], states: &[(f64, &[Vector3<f64>])]) -> Option<OneCrease> {
    let [i, j, k, l] = nodes;
    let gaps: Vec<(f64, f64)> =
        states.iter().map(|(length, x)| (*length, section.gap(fold_angle(&x[i], &x[j], &x[k], &x[l]).angle))).collect();
    let &(length, clearance) = gaps.iter().min_by(|a, b| a.1.total_cmp(&b.1))?;
    let touch = match gaps.first() {
        Some(&(l0, g0)) if g0 <= 0.0 => Some((0, l0)),
        _ => gaps.windows(2).position(|pair| pair[1].1 <= 0.0).map(|n| {
            let [(l0, g0), (l1, g1)] = [gaps[n], gaps[n + 1]];
            (n + 1, if g0 <= 0.0 { l0 } else { l0 + (l1 - l0) * g0 / (g0 - g1) })
        }),
    };
    Some(OneCrease { clearance, length, touch })
}

/// The covers' approach across every kind of crease, over the states `(L, positions)` of a
/// loading on `mesh`, from the section of each of the pattern's creases (`sections`, in its
/// order), kinds in the order of their first crease.
pub fn cover_approaches(
    mesh: &CellMesh,
    sections: &[CoverSection],
    states: &[(f64, &[Vector3<f64>])],
) -> Vec<CoverApproach> {
    let mut hinges: Vec<Option<[usize; 4]>> = vec![None; mesh.pattern.creases.len()];
    for hinge in mesh.crease_hinges() {
        if let Some(index) = mesh.pattern_crease(hinge) {
            hinges[index] = Some(hinge.nodes);
        }
    }
    // Each kind's approach, with the state index of its first touch.
    let mut kinds: Vec<(CoverApproach, Option<usize>)> = Vec::new();
    for ((edge, section), nodes) in mesh.pattern.creases.iter().zip(sections).zip(hinges) {
        let Some(OneCrease { clearance, length, touch }) = nodes.and_then(|nodes| across_one(section, nodes, states))
        else {
            continue;
        };
        let (place, crease) = (edge.place, edge.crease);
        let this = CoverApproach { crease, place, clearance, length, touches_at: touch.map(|(_, at)| at) };
        match kinds.iter_mut().find(|(kind, _)| kind.crease == crease && kind.place == place) {
            None => kinds.push((this, touch.map(|(n, _)| n))),
            Some((kind, first_touch)) => {
                if clearance < kind.clearance {
                    (kind.clearance, kind.length) = (clearance, length);
                }
                if let Some((n, at)) = touch
                    && first_touch.is_none_or(|first| n < first)
                {
                    (kind.touches_at, *first_touch) = (Some(at), Some(n));
                }
            }
        }
    }
    kinds.into_iter().map(|(kind, _)| kind).collect()
}
