//! The unknowns of force control, and the stiffness factored on them: the free coordinates and
//! the loaded ends' x, which the applied force moves together as one unknown.
//!
//! A cell has one loaded end, and its x is one more coordinate of the factored block, as any
//! free one. A sheet pressed between two plates ([`Supports::press`]) has one loaded end per
//! column, all moved by the same amount. Their rows and columns of the stiffness, summed into
//! one, would couple every node next to a loaded end with every other and break the block's
//! fixed sparse pattern; so the block factored is the free coordinates' alone, and the tied
//! unknown borders it. With the free block A, the tie's column b = Σᵢ K[free, dᵢ] and its
//! corner c = Σᵢⱼ K[dᵢ, dⱼ] (both read from K times the tie's direction), the Schur complement
//! s = c − bᵀA⁻¹b is a number, the system
//!
//! `[A b; bᵀ c] [x; t] = [f; g]`  gives  `t = (g − bᵀA⁻¹f) / s`,  `x = A⁻¹f − A⁻¹b t`,
//!
//! and its inertia is A's and the sign of s (Haynsworth): it is positive definite where A is and
//! s > 0. A is the stiffness of displacement control; where it is singular, at a limit point of
//! displacement control, the bordered solve is refused and the arc-length step halved, as where
//! any factorization fails: a step lands on one only by chance.

use super::linear_solver::{Factor, ReducedSystem};
use super::model::BarHingeModel;
use super::path::{Supports, add_at};
use super::stiffness::Stiffness;
use nalgebra::DVector;

/// The unknowns of force control on one model: the free coordinates, then the loaded ends' x.
pub(super) struct LoadedEnds {
    /// The factored block's system: on the free coordinates and the one loaded end where there
    /// is one, on the free coordinates alone where the tie borders it.
    system: ReducedSystem,
    /// The loaded ends' x coordinates, moved together; L is read from the first.
    ends: Vec<usize>,
}

/// The stiffness on the unknowns, factored.
pub(super) enum LoadedFactor<'a> {
    /// The factor of the whole block (one loaded end).
    Whole(Factor<'a>),
    /// The free block's factor, bordered by the tie.
    Bordered {
        /// The free block's factor.
        block: Factor<'a>,
        /// The tie's column b on the free coordinates (N/mm).
        column: DVector<f64>,
        /// A⁻¹b.
        response: DVector<f64>,
        /// The Schur complement s = c − bᵀA⁻¹b (N/mm).
        schur: f64,
    },
}

impl LoadedEnds {
    /// The unknowns of `model` under `supports`: its free coordinates, and its driven ones as
    /// the loaded ends.
    pub fn new(model: &BarHingeModel, supports: Supports) -> LoadedEnds {
        let Supports { mut free, driven, .. } = supports;
        let ends: Vec<usize> = driven.iter().map(|&(dof, _)| dof).collect();
        if let [end] = ends[..] {
            free.push(end);
        }
        LoadedEnds { system: ReducedSystem::new(model.pattern(), Some(model.rest_positions()), free), ends }
    }

    /// Whether several ends are tied into the unknown that borders the free block.
    fn is_bordered(&self) -> bool {
        self.ends.len() > 1
    }

    /// How many unknowns there are.
    pub fn len(&self) -> usize {
        self.system.free().len() + usize::from(self.is_bordered())
    }

    /// The loaded ends' unknown: the last.
    pub fn end(&self) -> usize {
        self.len() - 1
    }

    /// The x of the first loaded end in `coordinates` (mm).
    pub fn end_x(&self, coordinates: &DVector<f64>) -> f64 {
        coordinates[self.ends[0]]
    }

    /// The gradient `full` (N, on every coordinate of the model) on the unknowns: the loaded
    /// ends' unknown takes the sum of theirs.
    pub fn on_unknowns(&self, full: &DVector<f64>) -> DVector<f64> {
        let free = self.system.free().iter().map(|&dof| full[dof]);
        let tie = self.is_bordered().then(|| self.ends.iter().map(|&dof| full[dof]).sum());
        DVector::from_iterator(self.len(), free.chain(tie))
    }

    /// Adds the change `delta` of the unknowns to `coordinates` (mm).
    pub fn add(&self, coordinates: &mut DVector<f64>, delta: &DVector<f64>) {
        add_at(coordinates, self.system.free(), delta);
        if self.is_bordered() {
            self.ends.iter().for_each(|&dof| coordinates[dof] += delta[self.end()]);
        }
    }

    /// `stiffness` times `x` on the unknowns: Tᵀ K T x, where T moves each free coordinate alone
    /// and every loaded end with the last unknown.
    pub fn times(&self, stiffness: &Stiffness, x: &DVector<f64>) -> DVector<f64> {
        let mut full = DVector::zeros(stiffness.dofs());
        self.add(&mut full, x);
        self.on_unknowns(&stiffness.times(&full))
    }

    /// How far the unknowns move between the coordinates `from` and `to` (mm).
    pub fn displacement(&self, from: &DVector<f64>, to: &DVector<f64>) -> f64 {
        let free = self.system.free().iter().map(|&dof| (to[dof] - from[dof]).powi(2)).sum::<f64>();
        let tie = if self.is_bordered() { (self.end_x(to) - self.end_x(from)).powi(2) } else { 0.0 };
        (free + tie).sqrt()
    }

    /// `stiffness` on the unknowns, factored; `None` where the block cannot be factored or the
    /// bordering is not finite.
    pub fn factor(&self, stiffness: &Stiffness) -> Option<LoadedFactor<'_>> {
        self.factor_shifted(stiffness, 0.0)
    }

    /// `stiffness` on the unknowns plus `shift` on their diagonal (N/mm), factored, as
    /// [`LoadedEnds::factor`].
    pub fn factor_shifted(&self, stiffness: &Stiffness, shift: f64) -> Option<LoadedFactor<'_>> {
        let block = self.system.factor(stiffness, shift)?;
        if !self.is_bordered() {
            return Some(LoadedFactor::Whole(block));
        }
        let mut direction = DVector::zeros(stiffness.dofs());
        self.ends.iter().for_each(|&dof| direction[dof] = 1.0);
        let image = stiffness.times(&direction);
        let column = DVector::from_iterator(self.system.free().len(), self.system.free().iter().map(|&dof| image[dof]));
        let corner = self.ends.iter().map(|&dof| image[dof]).sum::<f64>() + shift;
        let response = block.solve(&column)?;
        let schur = corner - column.dot(&response);
        schur.is_finite().then_some(LoadedFactor::Bordered { block, column, response, schur })
    }

    /// Whether `stiffness` is positive definite on the unknowns. The free block's factor is
    /// kept for the next factorization of the same stiffness ([`ReducedSystem::keep`]).
    pub fn is_positive_definite(&self, stiffness: &Stiffness) -> bool {
        if !self.is_bordered() {
            return self.system.is_positive_definite(stiffness);
        }
        match self.factor(stiffness) {
            Some(LoadedFactor::Bordered { block, schur, .. }) => self.system.keep(block) && schur > 0.0,
            _ => false,
        }
    }
}

impl LoadedFactor<'_> {
    /// Whether the factored stiffness is positive definite.
    pub fn is_positive_definite(&self) -> bool {
        match self {
            LoadedFactor::Whole(factor) => factor.is_positive_definite(),
            LoadedFactor::Bordered { block, schur, .. } => block.is_positive_definite() && *schur > 0.0,
        }
    }

    /// The solution of K x = `rhs` on the unknowns; `None` where it is not finite.
    pub fn solve(&self, rhs: &DVector<f64>) -> Option<DVector<f64>> {
        match self {
            LoadedFactor::Whole(factor) => factor.solve(rhs),
            LoadedFactor::Bordered { block, column, response, schur } => {
                let n = column.len();
                let on_free = block.solve(&rhs.rows(0, n).into_owned())?;
                let tie = (rhs[n] - column.dot(&on_free)) / schur;
                let free = on_free - response * tie;
                let x = DVector::from_iterator(n + 1, free.iter().copied().chain([tie]));
                x.iter().all(|v| v.is_finite()).then_some(x)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulation::model::{coordinates_of, test_sheet};
    use nalgebra::DMatrix;

    const EVERY_EFFECT: &str =
        "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\nbending_ratio = 100\n";

    /// The stiffness of a 2 × 2 sheet away from rest (each coordinate moved by up to 0.3 mm), with
    /// `solver` ("dense" or "sparse").
    fn pressed_sheet(solver: &str) -> (BarHingeModel, Stiffness) {
        let model = test_sheet(2, 2, &format!("{EVERY_EFFECT}solver = \"{solver}\"\n"));
        let mut coordinates = coordinates_of(model.rest_positions());
        coordinates.iter_mut().enumerate().for_each(|(k, x)| *x += 0.3 * ((k * 7919 % 23) as f64 / 23.0 - 0.5));
        let hessian = model.assemble(&super::super::model::positions_of(&coordinates)).hessian;
        (model, hessian)
    }

    /// The stiffness on the unknowns written out: Tᵀ K T, where T moves each free coordinate
    /// alone and every loaded end with the last unknown.
    fn tied(stiffness: &Stiffness, supports: &Supports) -> DMatrix<f64> {
        let k = stiffness.dense();
        let n = supports.free.len() + 1;
        let mut t = DMatrix::zeros(k.nrows(), n);
        supports.free.iter().enumerate().for_each(|(j, &dof)| t[(dof, j)] = 1.0);
        supports.driven.iter().for_each(|&(dof, _)| t[(dof, n - 1)] = 1.0);
        t.transpose() * k.as_ref() * t
    }

    /// The bordered solve is the solve of the tied stiffness written out, on the dense and the
    /// sparse model: a 2 × 2 sheet pressed at its two first-row Y ends.
    #[test]
    fn the_bordered_solve_is_the_solve_of_the_tied_stiffness() {
        for solver in ["dense", "sparse"] {
            let (model, hessian) = pressed_sheet(solver);
            assert_eq!(model.pattern().is_some(), solver == "sparse");
            let supports = Supports::press(&model);
            assert_eq!(supports.driven.len(), 2, "one loaded end per column");
            let whole = tied(&hessian, &supports);
            let unknowns = LoadedEnds::new(&model, supports);
            assert_eq!(unknowns.len(), whole.nrows());
            let rhs = DVector::from_fn(unknowns.len(), |k, _| ((k * 31 % 17) as f64 - 8.0) / 8.0);
            let x = unknowns.factor(&hessian).expect("factored").solve(&rhs).expect("finite");
            let residual = (&whole * &x - &rhs).norm();
            assert!(residual <= 1e-9 * rhs.norm(), "{solver}: |Kx − f| = {residual:e}");
            assert!(x[unknowns.end()].abs() > 1e-6, "{solver}: the tie moves");
        }
    }

    /// The bordered factor's verdict on definiteness is the tied stiffness's: shifted below its
    /// lowest eigenvalue it is positive definite; shifted between that and the free block's
    /// lowest eigenvalue, the free block alone is positive definite and the whole is not, which
    /// only the Schur complement's sign tells.
    #[test]
    fn the_bordered_stability_is_the_tied_stiffnesses() {
        for solver in ["dense", "sparse"] {
            let (model, hessian) = pressed_sheet(solver);
            let supports = Supports::press(&model);
            let whole = tied(&hessian, &supports);
            let n = whole.nrows();
            let lowest = |m: DMatrix<f64>| m.symmetric_eigenvalues().min();
            let (tied_lowest, free_lowest) = (lowest(whole.clone()), lowest(whole.view((0, 0), (n - 1, n - 1)).into()));
            // Cauchy's interlacing: the free block's lowest is above the whole's.
            assert!(free_lowest - tied_lowest > 1e-6 * free_lowest.abs(), "{tied_lowest} vs {free_lowest}");
            let unknowns = LoadedEnds::new(&model, supports);
            let shifted = |below: f64| {
                let mut shifted = hessian.clone();
                (0..shifted.dofs()).for_each(|dof| shifted.add(dof, dof, -below));
                shifted
            };
            let gap = free_lowest - tied_lowest;
            for (below, positive) in [(tied_lowest - 0.1 * gap, true), (tied_lowest + 0.5 * gap, false)] {
                let stiffness = shifted(below);
                let factor = unknowns.factor(&stiffness).expect("factored");
                assert_eq!(factor.is_positive_definite(), positive, "{solver}, shifted by {below}");
                if let LoadedFactor::Bordered { block, .. } = &factor {
                    assert!(block.is_positive_definite(), "{solver}: the free block stays positive definite");
                }
                drop(factor);
                assert_eq!(unknowns.is_positive_definite(&stiffness), positive, "{solver}, shifted by {below}");
            }
        }
    }

    /// A cell's one loaded end is a coordinate of the factored block, as it always was.
    #[test]
    fn a_cells_loaded_end_is_factored_with_the_free_block() {
        let model = test_sheet(1, 1, EVERY_EFFECT);
        let unknowns = LoadedEnds::new(&model, Supports::press(&model));
        let hessian = model.assemble(model.rest_positions()).hessian;
        assert!(matches!(unknowns.factor(&hessian), Some(LoadedFactor::Whole(_))));
        assert_eq!(unknowns.len(), 3 * model.mesh().node_count - 6);
    }
}
