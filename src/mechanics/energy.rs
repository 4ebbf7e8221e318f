//! U_T along the folding path (Eq. 18) and its analytic derivatives.

use super::StringSet;
use crate::pattern::{Crease, MorphCell, PathPoint};

/// The rigid-origami energy of one cell: linear fold hinges plus tension-only strings.
///
/// `U_T(s) = ½ K_f Σ ℓ_i (γ_i(s) − γ_i,0)² + Σ_j A_j W_s 𝒲(κ_j W(s) / W_s)`.
///
/// Derivatives are taken with respect to the path parameter `s`, where every term is finite;
/// the force is `dU/dL = (dU/ds) / (dL/ds)`, and `dL/ds > 0` on the whole path. This avoids the
/// 0·∞ form of the printed Eqs. 19–21 at ψmax.
#[derive(Debug, Clone, PartialEq)]
pub struct EnergyModel {
    cell: MorphCell,
    hinge_stiffness: f64,
    rest_dihedral: [f64; 4],
    strings: StringSet,
}

/// The energy and its derivatives at one point of the path.
#[derive(Debug, Clone, PartialEq)]
pub struct EnergyPoint {
    /// The folded state.
    pub point: PathPoint,
    /// Energy in the fold hinges (N·mm).
    pub hinge_energy: f64,
    /// Its rate d/ds (N·mm/rad).
    pub hinge_slope: f64,
    /// Energy in the strings (N·mm).
    pub string_energy: f64,
    /// U_T (N·mm).
    pub energy: f64,
    /// dU_T/ds (N·mm/rad).
    pub slope: f64,
    /// dU_T/dL (N), the force along L (Eq. 20, corrected).
    pub force: f64,
}

impl EnergyModel {
    /// The model of `cell` with hinge modulus `hinge_stiffness` (K_f, N) and `strings`; the
    /// hinges are stress-free in the cell's rest state.
    pub fn new(cell: MorphCell, hinge_stiffness: f64, strings: StringSet) -> Self {
        let rest_dihedral = cell.at(cell.rest_s()).dihedral;
        EnergyModel { cell, hinge_stiffness, rest_dihedral, strings }
    }

    /// The cell.
    pub fn cell(&self) -> &MorphCell {
        &self.cell
    }

    /// The strings.
    pub fn strings(&self) -> &StringSet {
        &self.strings
    }

    /// K_f (N).
    pub fn hinge_stiffness(&self) -> f64 {
        self.hinge_stiffness
    }

    /// The same model with other strings.
    pub fn with_strings(&self, strings: StringSet) -> Self {
        EnergyModel { strings, ..self.clone() }
    }

    /// Energy, slope and force at path parameter `s`.
    pub fn at(&self, s: f64) -> EnergyPoint {
        let point = self.cell.at(s);
        let (hinge_energy, hinge_slope) = self.hinges(&point);
        let string_energy = self.strings.energy(point.width);
        let string_slope = self.strings.energy_slope(point.width) * point.rate.width;
        let slope = hinge_slope + string_slope;
        let force = slope / point.rate.length;
        EnergyPoint {
            hinge_energy,
            hinge_slope,
            string_energy,
            energy: hinge_energy + string_energy,
            slope,
            force,
            point,
        }
    }

    /// The four creases' energy at `point` and its rate along s (N·mm, N·mm/rad).
    pub fn hinges(&self, point: &PathPoint) -> (f64, f64) {
        self.crease_springs(point).iter().fold((0.0, 0.0), |(energy, slope), (e, d)| (energy + e, slope + d))
    }

    /// Each crease's spring at `point`, in [`Crease::ALL`] order: its energy (N·mm) and dU/ds.
    pub fn crease_springs(&self, point: &PathPoint) -> [(f64, f64); 4] {
        Crease::ALL.map(|crease| {
            let i = crease.index();
            let weight = self.hinge_stiffness * self.cell.crease_length(crease);
            let turn = point.dihedral[i] - self.rest_dihedral[i];
            (0.5 * weight * turn * turn, weight * turn * point.rate.dihedral[i])
        })
    }

    /// dU_T/ds at `s`.
    pub fn slope(&self, s: f64) -> f64 {
        self.at(s).slope
    }

    /// dU_T/dL at `s` (N).
    pub fn force(&self, s: f64) -> f64 {
        self.at(s).force
    }

    /// The path parameters where the strings turn slack or taut (`W(s) = W_s`), where the
    /// energy's second derivative jumps. Each lies on both sides of ψmax, `±s`.
    pub fn taut_switch_points(&self) -> Vec<f64> {
        let max_width = self.cell.max_width();
        let mut points = Vec::new();
        let width = self.strings.taut_width();
        if width < max_width {
            let psi = 2.0 * (width / (2.0 * self.cell.c())).asin();
            let s = self.cell.s_at_psi(psi);
            points.extend([s, -s]);
        }
        points
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::OgdenLaw;
    use crate::units::deg_to_rad;

    /// Central-difference step on the path parameter (rad).
    const FD_STEP: f64 = 1e-6;
    /// Agreement with the central difference, relative to the derivative's scale on the path.
    const FD_REL_TOL: f64 = 1e-6;

    fn models() -> Vec<EnergyModel> {
        let law = OgdenLaw { modulus: 12.0, alpha1: 5.0, alpha2: 1.0 };
        let paper = MorphCell::new(deg_to_rad(60.0), deg_to_rad(45.0), 25.0, 20.0, deg_to_rad(60.0));
        let skew = MorphCell::new(deg_to_rad(70.0), deg_to_rad(35.0), 15.0, 30.0, deg_to_rad(40.0));
        vec![
            EnergyModel::new(paper.clone(), 0.044, StringSet::corner_anchored(law, 3.0, 20.0)),
            EnergyModel::new(paper, 0.044, StringSet::anchored(law, 3.0, 22.0, [0.9, 0.8])),
            EnergyModel::new(skew, 0.1, StringSet::corner_anchored(OgdenLaw { alpha2: -2.0, ..law }, 1.0, 18.0)),
        ]
    }

    #[test]
    fn slope_and_force_match_central_differences() {
        for model in models() {
            let (lo, hi) = model.cell().path_bounds();
            let scale =
                (0..50).map(|i| model.slope(lo + (hi - lo) * (i as f64 + 0.5) / 50.0).abs()).fold(0.0, f64::max);
            for t in [0.1, 0.25, 0.4, 0.5, 0.55, 0.7, 0.85] {
                let s = lo + t * (hi - lo);
                let here = model.at(s);
                let (ahead, behind) = (model.at(s + FD_STEP), model.at(s - FD_STEP));
                let fd_slope = (ahead.energy - behind.energy) / (2.0 * FD_STEP);
                assert!(
                    (fd_slope - here.slope).abs() <= FD_REL_TOL * scale,
                    "dU/ds at {s}: {} vs {fd_slope}",
                    here.slope
                );
                let fd_force = (ahead.energy - behind.energy) / (ahead.point.length - behind.point.length);
                let force_scale = scale / here.point.rate.length;
                assert!(
                    (fd_force - here.force).abs() <= FD_REL_TOL * force_scale,
                    "dU/dL at {s}: {} vs {fd_force}",
                    here.force
                );
            }
        }
    }

    #[test]
    fn hinges_are_stress_free_at_rest() {
        for model in models() {
            let rest = model.at(model.cell().rest_s());
            assert!(rest.hinge_energy.abs() < 1e-28);
        }
    }

    #[test]
    fn strings_switch_between_slack_and_taut_at_the_switch_points() {
        let model = &models()[0];
        let rest = model.cell().rest_s();
        assert_eq!(model.at(rest + 1e-3).string_energy, 0.0, "slack beyond the rest state");
        assert!(model.at(rest - 1e-3).string_energy > 0.0, "taut towards psi_max");
        for s in model.taut_switch_points() {
            let width = model.cell().at(s).width;
            assert!((width - model.strings().rest_length).abs() < 1e-12);
        }
    }
}
