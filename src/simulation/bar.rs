//! An axial bar between two nodes: its energy, gradient and Hessian in the node positions.

use crate::mechanics::OgdenLaw;
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// A bar material: strain energy per reference volume as a function of the stretch λ.
pub trait BarLaw {
    /// 𝒲(λ) (MPa).
    fn density(&self, stretch: f64) -> f64;
    /// 𝒲'(λ) (MPa).
    fn density_slope(&self, stretch: f64) -> f64;
    /// 𝒲''(λ) (MPa).
    fn density_curvature(&self, stretch: f64) -> f64;
}

/// Linear elasticity in the Green–Lagrange strain `E = (λ² − 1)/2`: `𝒲 = Y E² / 2`, the panel
/// bars of MERLIN2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearGreenLagrange {
    /// Young's modulus Y (MPa).
    pub modulus: f64,
}

impl BarLaw for LinearGreenLagrange {
    fn density(&self, stretch: f64) -> f64 {
        let strain = 0.5 * (stretch * stretch - 1.0);
        0.5 * self.modulus * strain * strain
    }

    fn density_slope(&self, stretch: f64) -> f64 {
        self.modulus * 0.5 * (stretch * stretch - 1.0) * stretch
    }

    fn density_curvature(&self, stretch: f64) -> f64 {
        self.modulus * (1.5 * stretch * stretch - 0.5)
    }
}

impl BarLaw for OgdenLaw {
    fn density(&self, stretch: f64) -> f64 {
        self.energy_density(stretch)
    }

    fn density_slope(&self, stretch: f64) -> f64 {
        self.nominal_stress(stretch)
    }

    fn density_curvature(&self, stretch: f64) -> f64 {
        self.tangent_modulus(stretch)
    }
}

/// A bar of reference length `length` (mm) and cross-section `area` (mm²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bar {
    /// Reference length (mm).
    pub length: f64,
    /// Cross-section (mm²).
    pub area: f64,
}

impl Bar {
    fn stretch(&self, x1: &Vector3<f64>, x2: &Vector3<f64>) -> (f64, Vector3<f64>, f64) {
        let d = x2 - x1;
        let current = d.norm();
        (current / self.length, d / current, current)
    }

    /// Stored energy `A L 𝒲(λ)` (N·mm).
    pub fn energy(&self, law: &(impl BarLaw + ?Sized), x1: &Vector3<f64>, x2: &Vector3<f64>) -> f64 {
        let (stretch, _, _) = self.stretch(x1, x2);
        self.area * self.length * law.density(stretch)
    }

    /// Gradient in (x1, x2) (N): `∓A 𝒲'(λ) e` with `e` the current unit direction.
    pub fn gradient(&self, law: &(impl BarLaw + ?Sized), x1: &Vector3<f64>, x2: &Vector3<f64>) -> Vector6<f64> {
        let (stretch, e, _) = self.stretch(x1, x2);
        let force = e * (self.area * law.density_slope(stretch));
        Vector6::from_iterator((-force).iter().chain(force.iter()).copied())
    }

    /// Hessian in (x1, x2) (N/mm): blocks `±K` with
    /// `K = A [𝒲''(λ)/L e eᵀ + 𝒲'(λ)/ℓ (I − e eᵀ)]`, ℓ the current length.
    pub fn hessian(&self, law: &(impl BarLaw + ?Sized), x1: &Vector3<f64>, x2: &Vector3<f64>) -> Matrix6<f64> {
        let (stretch, e, current) = self.stretch(x1, x2);
        let outer = e * e.transpose();
        let k = (outer * (law.density_curvature(stretch) / self.length)
            + (Matrix3::identity() - outer) * (law.density_slope(stretch) / current))
            * self.area;
        let mut h = Matrix6::zeros();
        h.fixed_view_mut::<3, 3>(0, 0).copy_from(&k);
        h.fixed_view_mut::<3, 3>(3, 3).copy_from(&k);
        h.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-k));
        h.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-k));
        h
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::finite_difference::assert_hessian_matches_energy;

    /// Central-difference step on node coordinates (mm).
    const FD_STEP: f64 = 1e-6;
    /// Agreement with central differences, relative to the largest entry.
    const FD_REL_TOL: f64 = 1e-6;

    fn split(x: &Vector6<f64>) -> (Vector3<f64>, Vector3<f64>) {
        (Vector3::new(x[0], x[1], x[2]), Vector3::new(x[3], x[4], x[5]))
    }

    fn check(law: &(impl BarLaw + ?Sized), bar: Bar, x: Vector6<f64>) {
        let (x1, x2) = split(&x);
        let g = bar.gradient(law, &x1, &x2);
        let h = bar.hessian(law, &x1, &x2);
        let scale_g = g.amax().max(1e-12);
        let scale_h = h.amax().max(1e-12);
        for k in 0..6 {
            let mut plus = x;
            let mut minus = x;
            plus[k] += FD_STEP;
            minus[k] -= FD_STEP;
            let (p1, p2) = split(&plus);
            let (m1, m2) = split(&minus);
            let fd = (bar.energy(law, &p1, &p2) - bar.energy(law, &m1, &m2)) / (2.0 * FD_STEP);
            assert!((fd - g[k]).abs() <= FD_REL_TOL * scale_g, "gradient {k}: {} vs {fd}", g[k]);
            let fd_row = (bar.gradient(law, &p1, &p2) - bar.gradient(law, &m1, &m2)) / (2.0 * FD_STEP);
            for j in 0..6 {
                assert!(
                    (fd_row[j] - h[(j, k)]).abs() <= FD_REL_TOL * scale_h,
                    "hessian {j},{k}: {} vs {}",
                    h[(j, k)],
                    fd_row[j]
                );
            }
        }
        let energy = |y: &[f64]| {
            let y = Vector6::from_column_slice(y);
            let (a, b) = split(&y);
            bar.energy(law, &a, &b)
        };
        assert_hessian_matches_energy(energy, |i, j| h[(i, j)], x.as_slice(), "bar");
    }

    #[test]
    fn panel_bar_derivatives_match_central_differences() {
        let law = LinearGreenLagrange { modulus: 1000.0 };
        let bar = Bar { length: 20.0, area: 15.0 };
        check(&law, bar, Vector6::new(0.0, 0.0, 0.0, 19.0, 3.0, -2.0));
        check(&law, bar, Vector6::new(1.0, -2.0, 0.5, 12.0, 14.0, 3.0));
    }

    #[test]
    fn taut_string_derivatives_match_central_differences() {
        let law = OgdenLaw { modulus: 12.0, alpha1: 5.0, alpha2: 1.0 };
        let bar = Bar { length: 20.0, area: 3.0 };
        check(&law, bar, Vector6::new(0.0, 0.0, 0.0, 24.0, 1.0, 0.0));
    }

    #[test]
    fn a_slack_string_stores_and_transmits_nothing() {
        let law = OgdenLaw { modulus: 12.0, alpha1: 5.0, alpha2: 1.0 };
        let bar = Bar { length: 20.0, area: 3.0 };
        let (x1, x2) = (Vector3::zeros(), Vector3::new(15.0, 0.0, 0.0));
        assert_eq!(bar.energy(&law, &x1, &x2), 0.0);
        assert_eq!(bar.gradient(&law, &x1, &x2).amax(), 0.0);
        assert_eq!(bar.hessian(&law, &x1, &x2).amax(), 0.0);
    }
}
