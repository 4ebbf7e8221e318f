//! Properties over the whole valid design domain, with random designs and path points.

use morphcut::design::Design;
use morphcut::layers::fabricate;
use morphcut::mechanics::{AnalysisSettings, EnergyModel, analyze};
use morphcut::pattern::MorphCell;
use proptest::prelude::*;

/// The energy of the rest state as the path computes it: zero but for the round-off of its
/// dihedral angles and width (N·mm; seen up to 3e-30).
const REST_ENERGY_ROUND_OFF: f64 = 1e-20;
/// Central-difference step on the path parameter (rad).
const FD_STEP: f64 = 1e-6;
/// Agreement of analytic rates with central differences, relative to the scale of the rate.
const FD_REL_TOL: f64 = 1e-5;

/// A valid design: 0 < β < α < 90°, 0 < ψ0 < 2β, positive lengths; and a point inside the path.
fn design_and_point() -> impl Strategy<Value = (f64, f64, f64, f64, f64, f64, f64, f64)> {
    (1.0f64..88.0, 0.02f64..0.98, 0.02f64..0.98, 5.0f64..80.0, 5.0f64..80.0, -0.95f64..0.95, 0.5f64..2.0, 0.1f64..100.0)
        .prop_map(|(beta, alpha_frac, psi_frac, a, c, t, w_frac, modulus)| {
            let alpha = beta + 0.25 + alpha_frac * (89.5 - beta - 0.25);
            (alpha, beta, 2.0 * beta * psi_frac, a, c, t, w_frac, modulus)
        })
}

/// How far the default band, as long as the rest width W0, stretches to the widest W1:
/// W1 / W0 = sin β / sin(ψ0/2), angles in degrees.
fn default_band_stretch(beta: f64, psi: f64) -> f64 {
    beta.to_radians().sin() / (0.5 * psi).to_radians().sin()
}

fn toml(alpha: f64, beta: f64, psi: f64, a: f64, c: f64, strings: &str) -> String {
    format!("[pattern]\nalpha = {alpha}\nbeta = {beta}\na = {a}\nc = {c}\nrest_psi = {psi}\n[strings]\n{strings}\n")
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// With its bands exactly taut at rest (the default rest length W0), the cell's energy is zero
    /// at rest and nowhere below, so the rest state is always its first stable state, wherever it
    /// lies on the path: a rest state near the flat fold was once read as an inflection.
    #[test]
    fn the_rest_state_is_the_first_stable_state((alpha, beta, psi, a, c, _, _, _) in design_and_point()) {
        let parsed = Design::from_toml(&toml(alpha, beta, psi, a, c, ""), "random");
        if default_band_stretch(beta, psi) > morphcut::design::range::MAX_STRETCH {
            let refused = parsed.expect_err("a default band stretched past the limit").to_string();
            prop_assert!(refused.contains("strings.rest_length = not set"), "{refused}");
            return Ok(());
        }
        let design = parsed.unwrap();
        let stability = analyze(&EnergyModel::of(&design), &AnalysisSettings::default());
        let first = stability.stable_states.first().expect("a stable state");
        prop_assert!((first.point.psi - psi.to_radians()).abs() <= 1e-9, "first state at {:?}, rest at {psi} deg", first.point);
        prop_assert!(first.energy.abs() <= REST_ENERGY_ROUND_OFF, "{:?}", first);
    }

    #[test]
    fn the_path_is_finite_symmetric_and_invertible((alpha, beta, psi, a, c, t, _, _) in design_and_point()) {
        let cell = MorphCell::new(alpha.to_radians(), beta.to_radians(), a, c, psi.to_radians());
        let s = t * cell.beta();
        let (p, q) = (cell.at(s), cell.at(-s));
        for value in [p.psi, p.phi, p.width, p.length, p.rate.length, p.rate.width, p.rate.psi] {
            prop_assert!(value.is_finite());
        }
        prop_assert!(p.dihedral.iter().chain(&p.rate.dihedral).all(|g| g.is_finite()));
        prop_assert!(p.rate.length > 0.0, "L increases along s");
        // Mirror symmetry of the path about psi_max, and of the cell about its xz plane.
        prop_assert!((p.width - q.width).abs() <= 1e-12 * p.width.max(1.0));
        prop_assert!((p.dihedral[0] - q.dihedral[0]).abs() <= 1e-9);
        prop_assert!((p.dihedral[1] - p.dihedral[3]).abs() <= 1e-12);
        prop_assert!((p.creases[1].y + p.creases[3].y).abs() <= 1e-15 && (p.creases[1].z - p.creases[3].z).abs() <= 1e-15);
        // The lookup by L inverts the path.
        let back = cell.s_at_length(p.length).expect("inside the path");
        prop_assert!((back - s).abs() <= 1e-9 * (1.0 + s.abs()), "s {} from L, expected {}", back, s);
    }

    #[test]
    fn energy_is_non_negative_and_its_derivatives_match_finite_differences(
        (alpha, beta, psi, a, c, t, w_frac, modulus) in design_and_point()
    ) {
        let cell = MorphCell::new(alpha.to_radians(), beta.to_radians(), a, c, psi.to_radians());
        let w0 = cell.at(cell.rest_s()).width;
        // The bands stretch at most MAX_STRETCH times, to the widest W1, in a valid design.
        let shortest = cell.at(0.0).width / morphcut::design::range::MAX_STRETCH;
        let strings = format!("rest_length = {}\nmodulus = {modulus}", (w_frac * w0).max(1.001 * shortest));
        let design = Design::from_toml(&toml(alpha, beta, psi, a, c, &strings), "p").expect("valid");
        let model = EnergyModel::of(&design);
        // Stay a step inside the path, where the central difference is defined.
        let s = t * (cell.beta() - 10.0 * FD_STEP);
        let here = model.at(s);
        prop_assert!(here.energy.is_finite() && here.energy >= 0.0);
        prop_assert!(here.slope.is_finite() && here.force.is_finite());
        let (ahead, behind) = (model.at(s + FD_STEP), model.at(s - FD_STEP));
        let fd = (ahead.energy - behind.energy) / (2.0 * FD_STEP);
        // The string law's second derivative jumps at the slack/taut switch, and the ends of the
        // path are singular: judge against the curvature scale there too.
        let curvature = ((ahead.slope - behind.slope) / (2.0 * FD_STEP)).abs();
        let scale = here.slope.abs().max(curvature * FD_STEP).max(1e-9);
        // A central difference also carries the rounding of U itself, ~ε·U/h: heavily
        // pre-stretched strings store 1e6 N*mm, where that exceeds the slope's 1e-6.
        let rounding = 4.0 * f64::EPSILON * here.energy / FD_STEP;
        // And its truncation, h²·U'''/6, with U''' from second differences of the analytic slope.
        let truncation = (ahead.slope - 2.0 * here.slope + behind.slope).abs() / 6.0;
        prop_assert!(
            (fd - here.slope).abs() <= FD_REL_TOL * scale + rounding + truncation + 1e-9,
            "dU/ds {} vs {} (truncation {truncation:e})",
            here.slope,
            fd
        );
    }

    #[test]
    fn exported_base_panels_have_the_models_shape((alpha, beta, psi, a, c, _, _, _) in design_and_point()) {
        prop_assume!(default_band_stretch(beta, psi) <= morphcut::design::range::MAX_STRETCH);
        let design = Design::from_toml(&toml(alpha, beta, psi, a, c, ""), "p").expect("valid");
        // Tiny panels cannot hold the default anchor holes: a fabrication error, not a shape.
        let Ok(fabrication) = fabricate(&design) else { return Ok(()) };
        let cell = MorphCell::of(design.pattern());
        for fan in &fabrication.fans {
            for flat in fan {
                let [first, second] = flat.panel.creases();
                prop_assert!((flat.lengths[0] - cell.crease_length(first)).abs() < 1e-9);
                prop_assert!((flat.lengths[1] - cell.crease_length(second)).abs() < 1e-9);
                let corner = flat.dirs[0].angle(&flat.dirs[1]);
                prop_assert!((corner - flat.sector).abs() < 1e-9);
                let outline = flat.outline();
                let side = |i: usize| (outline[(i + 1) % 4] - outline[i]).norm();
                prop_assert!((side(0) - flat.lengths[0]).abs() < 1e-9 && (side(1) - flat.lengths[1]).abs() < 1e-9);
            }
        }
    }
}
