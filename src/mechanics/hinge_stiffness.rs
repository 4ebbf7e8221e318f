//! The fold hinges' rotational modulus K_f from Eq. 22.

/// The dimensionless factor of Eq. 22, `K_f = (1.5 / a)·E_p t³ / (12(1 − ν²))`.
pub const KF_SCALE: f64 = 1.5;

/// K_f per unit hinge length (N·mm/(mm·rad) = N) from Eq. 22: the plate bending stiffness of the
/// panel material (`panel_modulus` in MPa, `thickness` in mm) scaled by `1.5 / a` (`a` in mm).
pub fn hinge_stiffness_eq22(a: f64, panel_modulus: f64, poisson: f64, thickness: f64) -> f64 {
    let plate_stiffness = panel_modulus * thickness.powi(3) / (12.0 * (1.0 - poisson * poisson));
    KF_SCALE / a * plate_stiffness
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_the_papers_hinge_modulus() {
        // 1.5/25 · 1000 · 0.2³ / (12 · 0.91) = 0.06 · 8 / 10.92
        let expected = 0.06 * 8.0 / 10.92;
        assert!((hinge_stiffness_eq22(25.0, 1000.0, 0.3, 0.2) - expected).abs() < 1e-15);
    }
}
