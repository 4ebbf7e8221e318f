//! Hard designs stay numerically stable: every number finite, every root found, and the verdict
//! right (it matches a brute-force count of the energy's minima on a fine grid) and the same at
//! every sampling density.

use morphcut::design::Design;
use morphcut::mechanics::{AnalysisSettings, EnergyModel, Stability, analyze, programmability_limits};

/// Sampling densities the verdict must not depend on.
const DENSITIES: [usize; 4] = [64, 256, 512, 4096];
/// Grid of the brute-force minimum count.
const BRUTE_FORCE_SAMPLES: usize = 200_000;
/// Relative agreement of stable-state lengths across densities.
const ACROSS_DENSITIES: f64 = 1e-9;

fn design(alpha: f64, beta: f64, rest_psi: f64, strings: &str) -> Design {
    let text = format!(
        "[pattern]\nalpha = {alpha}\nbeta = {beta}\na = 25\nc = 20\nrest_psi = {rest_psi}\n[strings]\n{strings}\n"
    );
    Design::from_toml(&text, "hard").expect("a valid design")
}

/// Local minima of U on a fine grid of the path, a count independent of the root finder.
fn brute_force_minima(design: &Design) -> usize {
    let model = EnergyModel::of(design);
    let (lo, hi) = model.cell().path_bounds();
    let energies: Vec<f64> = (1..BRUTE_FORCE_SAMPLES)
        .map(|k| model.at(lo + (hi - lo) * k as f64 / BRUTE_FORCE_SAMPLES as f64).energy)
        .collect();
    (1..energies.len() - 1).filter(|&k| energies[k] < energies[k - 1] && energies[k] <= energies[k + 1]).count()
}

fn assert_finite(stability: &Stability) {
    for state in &stability.stable_states {
        assert!(state.energy.is_finite() && state.point.length.is_finite() && state.slope.is_finite(), "{state:?}");
        assert!(state.energy >= -1e-12, "energy {} below zero", state.energy);
    }
    assert!(stability.force_min.value.is_finite() && stability.force_max.value.is_finite());
    if let Some(b) = &stability.barrier {
        assert!(b.forward.is_finite() && b.reverse.is_finite() && b.reverse > 0.0 && b.forward > 0.0, "{b:?}");
    }
}

/// Analyses `design` at every density; checks finiteness, agreement, and the brute-force verdict.
fn check_stable(design: &Design) -> Stability {
    let model = EnergyModel::of(design);
    let results: Vec<Stability> = DENSITIES
        .iter()
        .map(|&samples| analyze(&model, &AnalysisSettings { samples, ..AnalysisSettings::default() }))
        .collect();
    for result in &results {
        assert_finite(result);
        assert_eq!(result.is_bistable(), results[0].is_bistable(), "verdict changes with the sampling density");
        assert_eq!(result.stable_states.len(), results[0].stable_states.len());
        for (a, b) in result.stable_states.iter().zip(&results[0].stable_states) {
            let rel = (a.point.length - b.point.length).abs() / b.point.length;
            assert!(rel < ACROSS_DENSITIES, "stable state moves by {rel:e} with the density");
        }
    }
    let default = analyze(&model, &AnalysisSettings::default());
    assert_eq!(default.stable_states.len(), brute_force_minima(design), "root finder and brute force disagree");
    default
}

#[test]
fn alpha_within_half_a_degree_of_beta() {
    let stability = check_stable(&design(45.5, 45.0, 60.0, ""));
    assert!(!stability.stable_states.is_empty());
}

#[test]
fn alpha_plus_beta_178_degrees() {
    check_stable(&design(89.5, 88.5, 120.0, ""));
}

#[test]
fn rest_state_within_0_05_degrees_of_psi_max() {
    check_stable(&design(60.0, 45.0, 89.95, ""));
}

#[test]
fn string_modulus_from_just_above_critical_to_1e4_mpa() {
    let base = design(60.0, 45.0, 60.0, "");
    let model = EnergyModel::of(&base);
    let critical = programmability_limits(&model, &AnalysisSettings::default()).min_modulus.expect("a softest band");
    for modulus in [critical * (1.0 + 1e-6), 1.0, 100.0, 1e4] {
        let stability = check_stable(&design(60.0, 45.0, 60.0, &format!("modulus = {modulus}")));
        assert!(stability.is_bistable(), "E_s = {modulus}");
    }
}

#[test]
fn rest_length_from_pre_tensioned_to_just_below_critical() {
    let base = design(60.0, 45.0, 60.0, "");
    let w0 = EnergyModel::of(&base).strings().rest_length;
    let critical =
        programmability_limits(&EnergyModel::of(&base), &AnalysisSettings::default()).max_rest_length.unwrap();
    for rest_length in [0.9 * w0, w0, 1.1 * w0, critical * (1.0 - 1e-6)] {
        let stability = check_stable(&design(60.0, 45.0, 60.0, &format!("rest_length = {rest_length}")));
        assert!(stability.is_bistable(), "W_s = {rest_length}");
    }
}

#[test]
fn a_reverse_barrier_below_1e_minus_3_n_mm() {
    let base = design(60.0, 45.0, 60.0, "");
    let critical =
        programmability_limits(&EnergyModel::of(&base), &AnalysisSettings::default()).max_rest_length.unwrap();
    // Close to the fold, the reverse barrier vanishes like (W_s* − W_s)^(3/2).
    let stability = check_stable(&design(60.0, 45.0, 60.0, &format!("rest_length = {}", critical * (1.0 - 1e-5))));
    let reverse = stability.barrier.expect("still bistable").reverse;
    assert!(reverse > 0.0 && reverse < 1e-3, "reverse barrier {reverse}");
}

#[test]
fn strings_slack_at_rest_and_taut_inside_the_path() {
    let base = design(60.0, 45.0, 60.0, "");
    let w0 = EnergyModel::of(&base).strings().rest_length;
    let slack = design(60.0, 45.0, 60.0, &format!("rest_length = {}", 1.2 * w0));
    let model = EnergyModel::of(&slack);
    let switches = model.taut_switch_points();
    assert_eq!(switches.len(), 2, "slack at rest, taut around psi_max: {switches:?}");
    let stability = check_stable(&slack);
    assert_eq!(stability.stable_states[0].string_energy, 0.0, "slack in the expanded state");
}

#[test]
fn the_state_exactly_at_psi_max_is_finite_and_smooth() {
    // The printed Eqs. 19-21 divide zero by zero here (sin γ3 = 0 and dW/dL = 0).
    let model = EnergyModel::of(&design(60.0, 45.0, 60.0, ""));
    let at = model.at(0.0);
    assert!(at.slope.is_finite() && at.force.is_finite() && at.point.rate.length > 0.0);
    assert_eq!(at.point.rate.width, 0.0, "W has its maximum at psi_max");
    let h = 1e-6;
    let fd = (model.at(h).energy - model.at(-h).energy) / (2.0 * h);
    assert!((fd - at.slope).abs() < 1e-6 * at.slope.abs().max(1.0), "{fd} vs {}", at.slope);
}

/// Resting towards the flat fold, the rest state lies beyond the last node of the even grid (at
/// β = 45°, ψ = 10°, 4e-3 rad from the path's end, the last node 6e-3 rad from it; at β = 80°,
/// ψ = 12°, 1.0e-3 and 1.1e-2 rad): its minimum, exactly on a node with none beyond, was read as
/// an inflection, and `check` called the cell monostable, its band limit the design's own rest
/// length. So it did for every rest angle below 12.6° at β = 45° and below 39.3° at β = 80°.
#[test]
fn a_rest_state_near_the_flat_fold_is_a_stable_state() {
    let cases = [(60.0, 45.0, 9.0), (60.0, 45.0, 10.0), (60.0, 45.0, 12.5), (85.0, 80.0, 12.0), (85.0, 80.0, 39.0)];
    for (alpha, beta, rest_psi) in cases {
        let stability = check_stable(&design(alpha, beta, rest_psi, ""));
        assert!(stability.is_bistable(), "rest_psi = {rest_psi}");
        let expanded = &stability.stable_states[0];
        assert!((expanded.point.psi.to_degrees() - rest_psi).abs() < 1e-9, "{expanded:?}");
        assert!(expanded.energy.abs() < 1e-20, "at rest, the bands exactly taut: {expanded:?}");
    }
}
