//! The fixed shape of one Morph cell and the map from path parameter to folded state.

use super::{Crease, Panel, PathPoint, PathRate, dihedral_angle};
use crate::design::PatternSpec;
use crate::numerics::find_root;
use nalgebra::Vector3;

/// Absolute tolerance on the path parameter when inverting the path (rad; about 1e-14 of the
/// path's length, so every reported length is at full f64 precision).
const PATH_INVERSION_TOL: f64 = 1e-15;
/// How far inside the path's ends, as a fraction of β, a dihedral is still read (the panels'
/// normals are undefined at the ends, where the cell folds flat).
const FLAT_END_MARGIN: f64 = 1e-9;

/// One Morph cell: sector angles α > β, edge lengths a, b, c (b from Eq. 4) and its rest state.
///
/// Callers validate the design first (see [`crate::design`]): `0 < β < α < 90°`, positive lengths
/// and `0 < ψ0 < 2β`. Within that domain every method here is finite.
#[derive(Debug, Clone, PartialEq)]
pub struct MorphCell {
    alpha: f64,
    beta: f64,
    a: f64,
    b: f64,
    c: f64,
    rest_s: f64,
}

impl MorphCell {
    /// Builds the cell from its design variables; angles in radians, lengths in mm.
    pub fn new(alpha: f64, beta: f64, a: f64, c: f64, rest_psi: f64) -> Self {
        debug_assert!(0.0 < beta && beta < alpha && alpha < std::f64::consts::FRAC_PI_2);
        debug_assert!(0.0 < rest_psi && rest_psi < 2.0 * beta);
        let b = a * alpha.cos() / beta.cos();
        let mut cell = MorphCell { alpha, beta, a, b, c, rest_s: 0.0 };
        cell.rest_s = cell.s_at_psi(rest_psi);
        cell
    }

    /// The cell of a validated design's pattern.
    pub fn of(pattern: &PatternSpec) -> Self {
        MorphCell::new(pattern.alpha, pattern.beta, pattern.a, pattern.c, pattern.rest_psi)
    }

    /// Sector angle of the a–c panels A1 and A2 (rad).
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// Sector angle of the b–c panels B1 and B2 (rad).
    pub fn beta(&self) -> f64 {
        self.beta
    }

    /// The corner angle of `panel` at its creases' meeting point (rad): α or β.
    pub fn sector(&self, panel: Panel) -> f64 {
        if matches!(panel, Panel::A1 | Panel::A2) { self.alpha } else { self.beta }
    }

    /// Length of crease X (mm).
    pub fn a(&self) -> f64 {
        self.a
    }

    /// Length of crease Y (mm), `a·cos α / cos β` by Eq. 4.
    pub fn b(&self) -> f64 {
        self.b
    }

    /// Length of creases c1 and c2 (mm).
    pub fn c(&self) -> f64 {
        self.c
    }

    /// Length of a crease (mm).
    pub fn crease_length(&self, crease: Crease) -> f64 {
        match crease {
            Crease::X => self.a,
            Crease::Y => self.b,
            Crease::C1 | Crease::C2 => self.c,
        }
    }

    /// The path parameter of the rest state, `s0 > 0`.
    pub fn rest_s(&self) -> f64 {
        self.rest_s
    }

    /// The path parameter of the reverted state, where ψ is back at ψ0: `−s0`.
    pub fn reverted_s(&self) -> f64 {
        -self.rest_s
    }

    /// The open interval of the path, `(−β, β)`; at its ends ψ = 0 and the cell is folded flat.
    pub fn path_bounds(&self) -> (f64, f64) {
        (-self.beta, self.beta)
    }

    /// The greatest width W1 (mm), at ψmax: strings longer than it are never taut.
    pub fn max_width(&self) -> f64 {
        crate::geometry::max_width(self.c, self.beta)
    }

    /// ψmax = 2β, reached at `s = 0` where crease Y is flat.
    pub fn psi_max(&self) -> f64 {
        2.0 * self.beta
    }

    /// The path parameter on the rest side (`s ≥ 0`) where ψ takes the value `psi`.
    ///
    /// From `cos(ψ/2) = cos β / cos s`: `tan s = sqrt(sin(β + ψ/2) sin(β − ψ/2)) / cos β`, written
    /// so that no difference of nearly equal cosines appears.
    pub fn s_at_psi(&self, psi: f64) -> f64 {
        let half = 0.5 * psi;
        let product = ((self.beta + half).sin() * (self.beta - half).sin()).max(0.0);
        product.sqrt().atan2(self.beta.cos())
    }

    /// The path parameter at which the cell length is `length` (mm), or `None` outside the open
    /// range of lengths the path reaches. L is strictly increasing in `s`.
    pub fn s_at_length(&self, length: f64) -> Option<f64> {
        let (lo, hi) = self.path_bounds();
        let f = |s: f64| self.length_at(s) - length;
        let (f_lo, f_hi) = (f(lo), f(hi));
        if !(f_lo < 0.0 && f_hi > 0.0) {
            return None;
        }
        Some(find_root(f, lo, hi, f_lo, f_hi, PATH_INVERSION_TOL))
    }

    /// The path parameter at which crease Y's dihedral is `dihedral` (rad), or `None` outside the
    /// range the path reaches. γ3 falls strictly along `s`, through π at `s = 0`.
    pub fn s_at_y_dihedral(&self, dihedral: f64) -> Option<f64> {
        let (lo, hi) = self.path_bounds();
        let (lo, hi) = (lo * (1.0 - FLAT_END_MARGIN), hi * (1.0 - FLAT_END_MARGIN));
        let f = |s: f64| dihedral - self.at(s).dihedral[Crease::Y.index()];
        let (f_lo, f_hi) = (f(lo), f(hi));
        if !(f_lo < 0.0 && f_hi > 0.0) {
            return None;
        }
        Some(find_root(f, lo, hi, f_lo, f_hi, PATH_INVERSION_TOL))
    }

    /// The state of the cell at path parameter `s` in `(−β, β)`.
    pub fn at(&self, s: f64) -> PathPoint {
        let (sin_s, cos_s) = s.sin_cos();
        let cos_b = self.beta.cos();
        let cos_a = self.alpha.cos();

        // ψ/2 from cos(ψ/2) = cos β / cos s, with cos²s − cos²β = sin(β+s)·sin(β−s).
        let sin_half_psi = ((self.beta + s).sin() * (self.beta - s).sin()).max(0.0).sqrt() / cos_s;
        let cos_half_psi = cos_b / cos_s;
        let half_psi = sin_half_psi.atan2(cos_half_psi);
        let d_half_psi = -cos_b * sin_s / (cos_s * cos_s * sin_half_psi);

        // φF from cos φF = (cos α / cos β)·cos s, with
        // sin²φF = (sin(α+β)·sin(α−β) + cos²α·sin²s) / cos²β.
        let ratio = cos_a / cos_b;
        let cos_phi_f = ratio * cos_s;
        let sin_phi_f =
            ((self.alpha + self.beta).sin() * (self.alpha - self.beta).sin() + cos_a * cos_a * sin_s * sin_s).sqrt()
                / cos_b;
        let phi_front = sin_phi_f.atan2(cos_phi_f);
        let d_phi_front = ratio * sin_s / sin_phi_f;
        let phi = phi_front + s;
        let d_phi = 1.0 + d_phi_front;

        // L² = a² + b² − 2ab cos φ = (a − b)² + 4ab sin²(φ/2), free of cancellation.
        let (a, b, c) = (self.a, self.b, self.c);
        let length = ((a - b).powi(2) + 4.0 * a * b * (0.5 * phi).sin().powi(2)).sqrt();
        let d_length = a * b * phi.sin() * d_phi / length;
        let width = 2.0 * c * sin_half_psi;
        let d_width = 2.0 * c * cos_half_psi * d_half_psi;

        let creases = [
            Vector3::new(sin_phi_f, 0.0, cos_phi_f),
            Vector3::new(0.0, sin_half_psi, cos_half_psi),
            Vector3::new(-sin_s, 0.0, cos_s),
            Vector3::new(0.0, -sin_half_psi, cos_half_psi),
        ];
        let d_creases = [
            Vector3::new(cos_phi_f, 0.0, -sin_phi_f) * d_phi_front,
            Vector3::new(0.0, cos_half_psi, -sin_half_psi) * d_half_psi,
            Vector3::new(-cos_s, 0.0, -sin_s),
            Vector3::new(0.0, -cos_half_psi, -sin_half_psi) * d_half_psi,
        ];
        let mut dihedral = [0.0; 4];
        let mut d_dihedral = [0.0; 4];
        for i in 0..4 {
            let (prev, next) = ((i + 3) % 4, (i + 1) % 4);
            let angle = dihedral_angle(
                &creases[i],
                &creases[prev],
                &creases[next],
                &d_creases[i],
                &d_creases[prev],
                &d_creases[next],
            );
            dihedral[i] = angle.angle;
            d_dihedral[i] = angle.rate;
        }
        PathPoint {
            s,
            psi: 2.0 * half_psi,
            phi_front,
            phi,
            width,
            length,
            creases,
            dihedral,
            rate: PathRate {
                psi: 2.0 * d_half_psi,
                phi: d_phi,
                width: d_width,
                length: d_length,
                creases: d_creases,
                dihedral: d_dihedral,
            },
        }
    }

    /// The cell length L at `s`, without the rest of the state (mm).
    pub fn length_at(&self, s: f64) -> f64 {
        self.at(s).length
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::deg_to_rad;

    /// Central-difference step on the path parameter (rad).
    const FD_STEP: f64 = 1e-6;
    /// Agreement of an analytic rate with its central difference, relative to the rate's scale.
    const FD_REL_TOL: f64 = 1e-7;

    fn cells() -> Vec<MorphCell> {
        [(60.0, 45.0, 25.0, 20.0, 60.0), (75.0, 30.0, 10.0, 40.0, 20.0), (45.5, 45.0, 25.0, 20.0, 89.0)]
            .into_iter()
            .map(|(alpha, beta, a, c, psi)| MorphCell::new(deg_to_rad(alpha), deg_to_rad(beta), a, c, deg_to_rad(psi)))
            .collect()
    }

    fn check_rate(name: &str, s: f64, analytic: f64, value: impl Fn(f64) -> f64, scale: f64) {
        let fd = (value(s + FD_STEP) - value(s - FD_STEP)) / (2.0 * FD_STEP);
        assert!(
            (fd - analytic).abs() <= FD_REL_TOL * scale.max(analytic.abs()),
            "d{name}/ds at s = {s}: analytic {analytic}, central difference {fd}"
        );
    }

    #[test]
    fn every_rate_matches_its_central_difference() {
        for cell in cells() {
            let (lo, hi) = cell.path_bounds();
            for t in [0.05, 0.2, 0.4, 0.5, 0.6, 0.8, 0.95] {
                let s = lo + t * (hi - lo);
                let p = cell.at(s);
                check_rate("psi", s, p.rate.psi, |s| cell.at(s).psi, 1.0);
                check_rate("phi", s, p.rate.phi, |s| cell.at(s).phi, 1.0);
                check_rate("W", s, p.rate.width, |s| cell.at(s).width, cell.c());
                check_rate("L", s, p.rate.length, |s| cell.at(s).length, cell.a());
                for i in 0..4 {
                    check_rate("gamma", s, p.rate.dihedral[i], |s| cell.at(s).dihedral[i], 1.0);
                    for k in 0..3 {
                        check_rate("e", s, p.rate.creases[i][k], |s| cell.at(s).creases[i][k], 1.0);
                    }
                }
            }
        }
    }

    #[test]
    fn rates_are_finite_and_length_increases_through_psi_max() {
        for cell in cells() {
            let p = cell.at(0.0);
            assert!(p.rate.length > 0.0 && p.rate.dihedral.iter().all(|r| r.is_finite()));
            assert!((p.dihedral[2] - std::f64::consts::PI).abs() < 1e-15, "gamma3 at psi_max = {}", p.dihedral[2]);
            assert!((p.psi - cell.psi_max()).abs() < 1e-15);
        }
    }

    #[test]
    fn the_length_lookup_inverts_the_path() {
        for cell in cells() {
            let (lo, hi) = cell.path_bounds();
            for t in [0.01, 0.3, 0.5, 0.77, 0.99] {
                let s = lo + t * (hi - lo);
                let found = cell.s_at_length(cell.at(s).length).expect("inside the path");
                assert!((found - s).abs() < 1e-12, "s = {s}, found {found}");
            }
            assert_eq!(cell.s_at_length(0.5 * cell.at(lo).length), None);
            assert_eq!(cell.s_at_length(2.0 * cell.at(hi).length), None);
        }
    }

    #[test]
    fn the_rest_and_reverted_states_share_psi() {
        for cell in cells() {
            let rest = cell.at(cell.rest_s());
            let reverted = cell.at(cell.reverted_s());
            assert!((rest.psi - reverted.psi).abs() < 1e-14);
            assert!((rest.width - reverted.width).abs() < 1e-12);
            assert!(reverted.length < rest.length);
            assert!(rest.dihedral.iter().all(|&gamma| gamma < std::f64::consts::PI));
            assert!(reverted.dihedral[2] > std::f64::consts::PI, "Y is a valley once reverted");
        }
    }

    /// Crease Y's dihedral gives back the path parameter, through ψ_max where it is π.
    #[test]
    fn the_y_dihedral_gives_back_the_path_parameter() {
        for cell in cells() {
            for s in [cell.rest_s(), 0.4 * cell.rest_s(), 0.0, -0.7 * cell.rest_s(), cell.reverted_s()] {
                let dihedral = cell.at(s).dihedral[Crease::Y.index()];
                let found = cell.s_at_y_dihedral(dihedral).expect("a dihedral on the path");
                assert!((found - s).abs() < 1e-9, "s = {s}: found {found}");
            }
            assert_eq!(cell.s_at_y_dihedral(0.0), None, "γ3 never reaches 0 on the open path");
        }
    }
}
