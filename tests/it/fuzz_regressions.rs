//! Replays the fuzz targets' properties on every stored regression input and on the templates:
//! any text gives a design or an error, never a panic, a valid design assesses to a report whose
//! every number is finite, and a valid scene simulates to finite numbers or an error. See
//! `fuzz/regressions/README.md`.

use morphcut::design::Design;
use morphcut::simulation::SimulationSpec;
use std::path::Path;

/// Increments the scene target simulates at most (as in `fuzz/fuzz_targets/scene.rs`).
const FUZZ_INCREMENTS: usize = 12;

/// What `fuzz/fuzz_targets/design_parser.rs` and `scene.rs` check for one input.
fn replay(text: &str) {
    if let Ok(design) = Design::from_toml(text, "fuzz") {
        let report = morphcut::commands::assess(&design, &Default::default()).report;
        assert_eq!(morphcut::report::first_non_finite(&report), None, "a valid design reports only finite numbers");
        if let Some(Ok(mut scene)) = design.simulation().map(|table| SimulationSpec::from_table(table, &design)) {
            scene.increments = scene.increments.min(FUZZ_INCREMENTS);
            scene.frames.retain(|&frame| frame <= scene.increments);
            if let Ok(run) = morphcut::simulation::simulate(&design, &scene, &mut morphcut::simulation::unwatched) {
                assert!(run.increments.iter().all(|s| s.energy().is_finite() && s.force.is_finite()));
            }
        }
    }
}

#[test]
fn every_regression_input_and_template_replays_cleanly() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut count = 0;
    for dir in ["fuzz/regressions", "templates"] {
        for entry in std::fs::read_dir(root.join(dir)).unwrap() {
            let path = entry.unwrap().path();
            // Scenes live in a folder of their own; only files are design inputs.
            if path.is_dir() || path.extension().is_some_and(|e| e == "md") {
                continue;
            }
            let bytes = std::fs::read(&path).unwrap();
            replay(&String::from_utf8_lossy(&bytes));
            count += 1;
        }
    }
    assert!(count >= 2, "the templates at least");
}

#[test]
fn hostile_inputs_are_errors_not_panics() {
    for text in [
        "",
        "[pattern]",
        "pattern = 3",
        "[pattern]\nalpha = 1e308\nbeta = 1e-308\na = 1\nc = 1\nrest_psi = 1e-308\n",
        "[pattern]\nalpha = 89.999999999\nbeta = 89.99999999\na = 1e-9\nc = 1e9\nrest_psi = 179.99999998\n",
        "[pattern]\nalpha = inf\nbeta = -inf\na = nan\nc = 1\nrest_psi = 1\n",
        "[pattern]\nalpha = 60\nbeta = 45\na = 25\nc = 20\nrest_psi = 60\n[strings]\nogden = [1e300, -1e300]\n",
        "[pattern]\nalpha = 60\nbeta = 45\na = 25\nc = 20\nrest_psi = 60\n[fabrication]\nsheet = [1e-300, 1e300]\n",
    ] {
        replay(text);
    }
}
