//! The tension-only two-term Ogden law of the strings, with the paper's errata corrected.

/// The string material: `𝒲(λ) = E_s/(α1 − α2)·[(λ^α1 − 1)/α1 − (λ^α2 − 1)/α2]` for λ ≥ 1 and
/// 0 below (slack strings carry nothing).
///
/// The printed Eq. 16 divides by `α1 − α1` and adds the two terms; the form here is the one with
/// `𝒲(1) = 𝒲'(1) = 0` and `𝒲''(1) = E_s`, so that E_s is the initial tangent modulus. Powers are
/// evaluated as `expm1(α ln λ)` to keep small strains accurate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OgdenLaw {
    /// Initial tangent modulus E_s (MPa).
    pub modulus: f64,
    /// First Ogden exponent α1.
    pub alpha1: f64,
    /// Second Ogden exponent α2, different from α1 and both non-zero.
    pub alpha2: f64,
}

impl OgdenLaw {
    /// Strain energy per unit reference volume at stretch `stretch` (MPa = N·mm/mm³).
    pub fn energy_density(&self, stretch: f64) -> f64 {
        if stretch <= 1.0 {
            return 0.0;
        }
        let log = stretch.ln();
        let term = |alpha: f64| (alpha * log).exp_m1() / alpha;
        self.modulus / (self.alpha1 - self.alpha2) * (term(self.alpha1) - term(self.alpha2))
    }

    /// Nominal (first Piola–Kirchhoff) stress `d𝒲/dλ` (MPa): the string force per unit reference
    /// area.
    pub fn nominal_stress(&self, stretch: f64) -> f64 {
        if stretch <= 1.0 {
            return 0.0;
        }
        let log = stretch.ln();
        let power = |alpha: f64| ((alpha - 1.0) * log).exp();
        self.modulus / (self.alpha1 - self.alpha2) * (power(self.alpha1) - power(self.alpha2))
    }

    /// Tangent `d²𝒲/dλ²` (MPa), zero while slack.
    pub fn tangent_modulus(&self, stretch: f64) -> f64 {
        if stretch <= 1.0 {
            return 0.0;
        }
        let log = stretch.ln();
        let term = |alpha: f64| (alpha - 1.0) * ((alpha - 2.0) * log).exp();
        self.modulus / (self.alpha1 - self.alpha2) * (term(self.alpha1) - term(self.alpha2))
    }

    /// Second Piola–Kirchhoff stress `S = d𝒲/dε = 𝒲'(λ)/λ` (Eq. 17, corrected) (MPa).
    pub fn pk2_stress(&self, stretch: f64) -> f64 {
        self.nominal_stress(stretch) / stretch
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PAPER: OgdenLaw = OgdenLaw { modulus: 12.0, alpha1: 5.0, alpha2: 1.0 };

    #[test]
    fn is_zero_with_zero_slope_at_unit_stretch_and_slack_below() {
        assert_eq!(PAPER.energy_density(1.0), 0.0);
        assert_eq!(PAPER.nominal_stress(1.0), 0.0);
        assert_eq!(PAPER.energy_density(0.8), 0.0);
        assert_eq!(PAPER.nominal_stress(0.5), 0.0);
    }

    #[test]
    fn initial_tangent_modulus_is_the_modulus() {
        let h = 1e-6;
        let tangent = PAPER.nominal_stress(1.0 + h) / h;
        assert!((tangent - PAPER.modulus).abs() < 1e-4 * PAPER.modulus, "tangent {tangent}");
    }

    #[test]
    fn stress_is_the_derivative_of_the_energy() {
        for stretch in [1.01, 1.2, 1.7, 2.5] {
            let h = 1e-6 * stretch;
            let fd = (PAPER.energy_density(stretch + h) - PAPER.energy_density(stretch - h)) / (2.0 * h);
            let analytic = PAPER.nominal_stress(stretch);
            assert!((fd - analytic).abs() < 1e-7 * analytic, "λ = {stretch}: {fd} vs {analytic}");
        }
    }

    #[test]
    fn tangent_is_the_derivative_of_the_stress() {
        for stretch in [1.01, 1.3, 2.2] {
            let h = 1e-6 * stretch;
            let fd = (PAPER.nominal_stress(stretch + h) - PAPER.nominal_stress(stretch - h)) / (2.0 * h);
            let analytic = PAPER.tangent_modulus(stretch);
            assert!((fd - analytic).abs() < 1e-7 * analytic, "λ = {stretch}: {fd} vs {analytic}");
        }
        assert_eq!(PAPER.tangent_modulus(0.9), 0.0);
    }

    #[test]
    fn second_piola_kirchhoff_stress_matches_corrected_eq17() {
        for stretch in [1.05f64, 1.5, 2.0] {
            let eq17 = PAPER.modulus / (PAPER.alpha1 - PAPER.alpha2)
                * (stretch.powf(PAPER.alpha1 - 2.0) - stretch.powf(PAPER.alpha2 - 2.0));
            assert!((PAPER.pk2_stress(stretch) - eq17).abs() < 1e-12 * eq17);
        }
    }

    #[test]
    fn corrected_eq16_closed_form() {
        let stretch: f64 = 1.3;
        let eq16 = PAPER.modulus / (PAPER.alpha1 - PAPER.alpha2)
            * ((stretch.powf(PAPER.alpha1) - 1.0) / PAPER.alpha1 - (stretch.powf(PAPER.alpha2) - 1.0) / PAPER.alpha2);
        assert!((PAPER.energy_density(stretch) - eq16).abs() < 1e-13 * eq16);
    }
}
