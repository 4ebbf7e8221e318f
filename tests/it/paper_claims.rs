//! The paper's claims about its prototype, and the programmability limits, on the rigid model.

use morphcut::design::Design;
use morphcut::mechanics::{AnalysisSettings, EnergyModel, StringSet, analyze, is_bistable, programmability_limits};

/// Relative distance from a limit at which the verdict must already have flipped.
const LIMIT_PROBE: f64 = 1e-9;

#[test]
fn the_prototype_is_bistable_with_its_reverted_minimum_just_before_w2() {
    let design = Design::default_design();
    let model = EnergyModel::of(&design);
    let stability = analyze(&model, &AnalysisSettings::default());
    assert!(stability.is_bistable());
    let [expanded, reverted] = stability.stable_states.as_slice() else { panic!("two stable states") };
    let cell = model.cell();
    let rest = cell.at(cell.rest_s());
    let l2 = cell.at(cell.reverted_s()).length;
    let l1 = cell.at(0.0).length;

    assert!((expanded.point.length - rest.length).abs() < 1e-9, "expanded state is the rest state");
    // "The actual local minimum of energy happens slightly before W2 approaches W0."
    assert!(reverted.point.width > rest.width, "strings still taut in the reverted state");
    assert!(reverted.point.width < 1.02 * rest.width, "only slightly: W = {}", reverted.point.width);
    assert!(reverted.string_energy > 0.0);
    assert!(l2 < reverted.point.length && reverted.point.length < l1, "between L2 and L1");
    assert!(reverted.point.length - l2 < 0.05 * (l1 - l2), "close to L2");
    let barrier = stability.barrier.expect("a barrier");
    assert!(barrier.forward > barrier.reverse && barrier.reverse > 0.0);
}

#[test]
fn the_limits_are_where_the_verdict_flips() {
    let design = Design::default_design();
    let model = EnergyModel::of(&design);
    let settings = AnalysisSettings::default();
    let limits = programmability_limits(&model, &settings);
    let strings = model.strings();
    let law = strings.law;

    let max_rest = limits.max_rest_length.expect("a longest band");
    let with_rest = |w: f64| model.with_strings(StringSet::corner_anchored(law, strings.total_area(), w));
    assert!(is_bistable(&with_rest(max_rest * (1.0 - LIMIT_PROBE)), &settings));
    assert!(!is_bistable(&with_rest(max_rest * (1.0 + LIMIT_PROBE)), &settings));

    let min_modulus = limits.min_modulus.expect("a softest band");
    let with_modulus = |e: f64| {
        let law = morphcut::mechanics::OgdenLaw { modulus: e, ..law };
        model.with_strings(StringSet::corner_anchored(law, strings.total_area(), strings.rest_length))
    };
    assert!(is_bistable(&with_modulus(min_modulus * (1.0 + LIMIT_PROBE)), &settings));
    assert!(!is_bistable(&with_modulus(min_modulus * (1.0 - LIMIT_PROBE)), &settings));
}

#[test]
fn longer_or_softer_bands_flatten_the_reverted_well() {
    // The paper's Fig. 3 trend: a larger W_s or a smaller E_s makes the cell less bistable.
    let design = Design::default_design();
    let model = EnergyModel::of(&design);
    let settings = AnalysisSettings::default();
    let strings = model.strings();
    let reverse_barrier = |modulus: f64, rest_length: f64| {
        let law = morphcut::mechanics::OgdenLaw { modulus, ..strings.law };
        let variant = model.with_strings(StringSet::corner_anchored(law, strings.total_area(), rest_length));
        analyze(&variant, &settings).barrier.map_or(0.0, |b| b.reverse)
    };
    let w0 = strings.rest_length;
    let by_length: Vec<f64> = [1.0, 1.1, 1.2, 1.3].iter().map(|f| reverse_barrier(12.0, f * w0)).collect();
    assert!(by_length.windows(2).all(|w| w[0] > w[1]), "{by_length:?}");
    let by_modulus: Vec<f64> = [12.0, 6.0, 3.0, 1.0].iter().map(|&e| reverse_barrier(e, w0)).collect();
    assert!(by_modulus.windows(2).all(|w| w[0] > w[1]), "{by_modulus:?}");
}

#[test]
fn stable_states_are_refined_roots_not_grid_points() {
    let model = EnergyModel::of(&Design::default_design());
    let reference = analyze(&model, &AnalysisSettings::EXACT).stable_states[1].point.s;
    let scale = model.at(0.5 * model.cell().reverted_s()).slope.abs();
    // Refined to full precision, the root is a root whatever the sampling density.
    for samples in [64, 512, 4096] {
        let stability = analyze(&model, &AnalysisSettings { samples, tolerance: 0.0 });
        let reverted = &stability.stable_states[1];
        assert!(reverted.slope.abs() < 1e-12 * scale, "dU/ds = {} at the reverted state", reverted.slope);
        assert!((reverted.point.s - reference).abs() < 1e-10 * reference.abs(), "{samples} samples");
    }
    // Every preset refines it to at least 1e-10 relative.
    for settings in [AnalysisSettings::FAST, AnalysisSettings::DEFAULT] {
        let s = analyze(&model, &settings).stable_states[1].point.s;
        assert!((s - reference).abs() < 1e-10 * reference.abs(), "{settings:?}");
    }
}
