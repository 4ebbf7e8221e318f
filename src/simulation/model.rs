//! The assembled bar-and-hinge model of one cell: only the elements of the scene's effects, with
//! the total energy, gradient and Hessian in every node coordinate.

use super::SimulationSpec;
use super::mesh::{CellMesh, EdgeKind, far_corner};
use super::{Bar, Hinge, LinearGreenLagrange, RotationalSpring};
use crate::design::{Design, Effect};
use crate::mechanics::OgdenLaw;
use crate::mechanics::{EnergyModel, hinge_stiffness, string_law};
use crate::pattern::MorphCell;
use crate::pattern::Panel;
use nalgebra::{DMatrix, DVector, Vector3};

/// A bar between two nodes.
#[derive(Debug, Clone, Copy, PartialEq)]
struct BarElement {
    nodes: [usize; 2],
    bar: Bar,
}

/// Energy per effect, in [`Effect::ALL`] order (N·mm); unlisted effects hold 0.
pub type EffectEnergies = [f64; 4];

/// The energy with its gradient (N) and Hessian (N/mm) in the 3 × node-count coordinates.
pub struct Assembled {
    /// Energy per effect.
    pub energies: EffectEnergies,
    /// ∂U/∂x.
    pub gradient: DVector<f64>,
    /// ∂²U/∂x².
    pub hessian: DMatrix<f64>,
}

/// The elements of the listed effects, and nothing else.
#[derive(Debug, Clone, PartialEq)]
pub struct BarHingeModel {
    mesh: CellMesh,
    rest_positions: Vec<Vector3<f64>>,
    panel_law: LinearGreenLagrange,
    string_law: OgdenLaw,
    panel_bars: Vec<BarElement>,
    strings: Vec<BarElement>,
    fold_hinges: Vec<Hinge>,
    bending_hinges: Vec<Hinge>,
}

impl BarHingeModel {
    /// Assembles the elements of `scene`'s effects for `design`, stress-free in the rest state
    /// except for the strings, which follow the design's W_s.
    pub fn new(design: &Design, scene: &SimulationSpec) -> Self {
        let cell = MorphCell::of(&design.pattern);
        let mesh = CellMesh::new(&cell, scene.mesh);
        let rest_positions = mesh.rigid_positions(&cell, &cell.at(cell.rest_s()));
        let x = &rest_positions;
        let length = |[a, b]: [usize; 2]| (x[b] - x[a]).norm();

        let panel_bars = if scene.has(Effect::PanelStretching) {
            let area = scene.bar_area;
            mesh.edges
                .iter()
                .map(|edge| BarElement { nodes: edge.nodes, bar: Bar { length: length(edge.nodes), area } })
                .collect()
        } else {
            Vec::new()
        };
        let strings = if scene.has(Effect::Strings) {
            // The paper's model: strings at the panel corners, A_s shared by the two pairs.
            let model = EnergyModel::of(design);
            let set = model.strings();
            [(Panel::A1, Panel::A2), (Panel::B1, Panel::B2)]
                .into_iter()
                .zip(&set.strands)
                .map(|((from, to), strand)| BarElement {
                    nodes: [far_corner(from), far_corner(to)],
                    bar: Bar { length: strand.span_factor * set.rest_length, area: strand.area },
                })
                .collect()
        } else {
            Vec::new()
        };
        let k_f = hinge_stiffness(design);
        let hinges_of = |crease_hinges: bool, modulus: f64| -> Vec<Hinge> {
            mesh.hinges
                .iter()
                .filter(|hinge| matches!(hinge.kind, EdgeKind::Crease(_)) == crease_hinges)
                .map(|hinge| {
                    let [i, j, k, l] = hinge.nodes;
                    let rest_angle = super::fold_angle(&x[i], &x[j], &x[k], &x[l]).angle;
                    let spring = RotationalSpring {
                        stiffness: modulus * length([j, k]),
                        rest_angle,
                        contact_angle: scene.contact_angle,
                    };
                    Hinge { nodes: hinge.nodes, spring }
                })
                .collect()
        };
        let fold_hinges = if scene.has(Effect::FoldHinges) { hinges_of(true, k_f) } else { Vec::new() };
        let bending_hinges =
            if scene.has(Effect::PanelBending) { hinges_of(false, scene.bending_ratio * k_f) } else { Vec::new() };
        BarHingeModel {
            mesh,
            rest_positions,
            panel_law: LinearGreenLagrange { modulus: scene.panel_modulus },
            string_law: string_law(design),
            panel_bars,
            strings,
            fold_hinges,
            bending_hinges,
        }
    }

    /// The mesh.
    pub fn mesh(&self) -> &CellMesh {
        &self.mesh
    }

    /// Node positions in the rest state (mm).
    pub fn rest_positions(&self) -> &[Vector3<f64>] {
        &self.rest_positions
    }

    /// How many elements model `effect`: zero for every effect the scene does not list.
    pub fn element_count(&self, effect: Effect) -> usize {
        match effect {
            Effect::FoldHinges => self.fold_hinges.len(),
            Effect::Strings => self.strings.len(),
            Effect::PanelBending => self.bending_hinges.len(),
            Effect::PanelStretching => self.panel_bars.len(),
        }
    }

    /// Energy per effect at positions `x` (N·mm).
    pub fn energies(&self, x: &[Vector3<f64>]) -> EffectEnergies {
        let bars = |elements: &[BarElement], law: &dyn super::BarLaw| -> f64 {
            elements.iter().map(|e| e.bar.energy(law, &x[e.nodes[0]], &x[e.nodes[1]])).sum()
        };
        let hinges = |elements: &[Hinge]| -> f64 { elements.iter().map(|hinge| hinge.energy(x)).sum() };
        [
            hinges(&self.fold_hinges),
            bars(&self.strings, &self.string_law),
            hinges(&self.bending_hinges),
            bars(&self.panel_bars, &self.panel_law),
        ]
    }

    /// Energy per effect, gradient and Hessian at positions `x`.
    pub fn assemble(&self, x: &[Vector3<f64>]) -> Assembled {
        let dofs = 3 * self.mesh.node_count;
        let mut gradient = DVector::zeros(dofs);
        let mut hessian = DMatrix::zeros(dofs, dofs);
        let mut energies = [0.0; 4];

        let mut add_bars = |elements: &[BarElement], law: &dyn super::BarLaw, energy: &mut f64| {
            for element in elements {
                let [a, b] = element.nodes;
                *energy += element.bar.energy(law, &x[a], &x[b]);
                let g = element.bar.gradient(law, &x[a], &x[b]);
                let h = element.bar.hessian(law, &x[a], &x[b]);
                scatter(&mut gradient, &mut hessian, &element.nodes, g.as_slice(), |r, c| h[(r, c)]);
            }
        };
        let [fold_energy, string_energy, bending_energy, stretching_energy] = &mut energies;
        add_bars(&self.strings, &self.string_law, string_energy);
        add_bars(&self.panel_bars, &self.panel_law, stretching_energy);
        for (elements, energy) in [(&self.fold_hinges, fold_energy), (&self.bending_hinges, bending_energy)] {
            for hinge in elements {
                let state = hinge.state(x);
                *energy += state.energy;
                scatter(&mut gradient, &mut hessian, &hinge.nodes, state.gradient.as_slice(), |r, c| {
                    state.hessian[(r, c)]
                });
            }
        }
        Assembled { energies, gradient, hessian }
    }
}

/// Adds an element's gradient and Hessian (in its nodes' coordinates) into the global ones.
fn scatter(
    gradient: &mut DVector<f64>,
    hessian: &mut DMatrix<f64>,
    nodes: &[usize],
    element_gradient: &[f64],
    element_hessian: impl Fn(usize, usize) -> f64,
) {
    let dof = |local: usize| 3 * nodes[local / 3] + local % 3;
    for row in 0..3 * nodes.len() {
        gradient[dof(row)] += element_gradient[row];
        for column in 0..3 * nodes.len() {
            hessian[(dof(row), dof(column))] += element_hessian(row, column);
        }
    }
}

/// The positions in a flat coordinate vector (x0, y0, z0, x1, …).
pub fn positions_of(u: &DVector<f64>) -> Vec<Vector3<f64>> {
    u.as_slice().chunks_exact(3).map(|p| Vector3::new(p[0], p[1], p[2])).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::{Mesh, SimulationTable};
    use crate::simulation::finite_difference::assert_hessian_matches_energy;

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
        let cell = MorphCell::of(&design.pattern);
        let mut x = model.mesh().rigid_positions(&cell, &cell.at(0.2));
        for (n, p) in x.iter_mut().enumerate() {
            let t = n as f64;
            *p += Vector3::new((0.7 * t).sin(), (1.3 * t).cos(), (0.4 * t).sin()) * 0.3;
        }
        x
    }

    #[test]
    fn the_assembled_gradient_and_hessian_match_central_differences() {
        for mesh in [Mesh::N5B8, Mesh::N4B5] {
            let (design, spec) = scene(r#"["fold_hinges", "strings", "panel_bending", "panel_stretching"]"#, mesh);
            let model = BarHingeModel::new(&design, &spec);
            let x = deformed(&model, &design);
            let assembled = model.assemble(&x);
            let energy = |x: &[Vector3<f64>]| model.energies(x).iter().sum::<f64>();
            assert!((assembled.energies.iter().sum::<f64>() - energy(&x)).abs() < 1e-9);
            let (scale_g, scale_h) = (assembled.gradient.amax(), assembled.hessian.amax());
            for dof in 0..3 * x.len() {
                let (mut plus, mut minus) = (x.clone(), x.clone());
                plus[dof / 3][dof % 3] += FD_STEP;
                minus[dof / 3][dof % 3] -= FD_STEP;
                let fd = (energy(&plus) - energy(&minus)) / (2.0 * FD_STEP);
                assert!((fd - assembled.gradient[dof]).abs() <= FD_REL_TOL * scale_g, "{mesh:?} gradient {dof}");
                let fd_column = (model.assemble(&plus).gradient - model.assemble(&minus).gradient) / (2.0 * FD_STEP);
                for row in 0..3 * x.len() {
                    assert!(
                        (fd_column[row] - assembled.hessian[(row, dof)]).abs() <= FD_REL_TOL * scale_h,
                        "{mesh:?} hessian {row},{dof}"
                    );
                }
            }
            let flat: Vec<f64> = x.iter().flat_map(|p| p.iter().copied()).collect();
            let energy_of = |y: &[f64]| energy(&y.chunks_exact(3).map(Vector3::from_column_slice).collect::<Vec<_>>());
            assert_hessian_matches_energy(energy_of, |i, j| assembled.hessian[(i, j)], &flat, "assembled model");
        }
    }

    #[test]
    fn unlisted_effects_have_no_elements_and_no_energy() {
        let (design, spec) = scene(r#"["fold_hinges", "panel_bending", "panel_stretching"]"#, Mesh::N5B8);
        let model = BarHingeModel::new(&design, &spec);
        assert_eq!(model.element_count(Effect::Strings), 0);
        assert_eq!((model.element_count(Effect::FoldHinges), model.element_count(Effect::PanelBending)), (4, 16));
        assert_eq!(model.element_count(Effect::PanelStretching), 28);
        let x = deformed(&model, &design);
        assert_eq!(model.energies(&x)[1], 0.0);
        assert!(model.energies(&x).iter().enumerate().all(|(i, &e)| i == 1 || e > 0.0));
    }

    #[test]
    fn the_rest_state_is_stress_free() {
        let (design, spec) = scene(r#"["fold_hinges", "strings", "panel_bending", "panel_stretching"]"#, Mesh::N5B8);
        let model = BarHingeModel::new(&design, &spec);
        let assembled = model.assemble(model.rest_positions());
        assert!(assembled.energies.iter().all(|&e| e.abs() < 1e-20), "{:?}", assembled.energies);
        assert!(assembled.gradient.amax() < 1e-12);
    }
}
