//! Any bytes, read as a design file with a `[simulation]` scene, give a scene or an error, never
//! a panic; and a valid scene simulates (on a short loading, to keep the fuzzer fast) to finite
//! numbers or to a solver error, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use morphcut::design::Design;

/// Increments the fuzzer simulates at most.
const FUZZ_INCREMENTS: usize = 12;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(design) = Design::from_toml(text, "fuzz") else { return };
    let Some(table) = design.simulation() else { return };
    let Ok(mut scene) = morphcut::simulation::SimulationSpec::from_table(table, &design) else { return };
    scene.increments = scene.increments.min(FUZZ_INCREMENTS);
    scene.frames.retain(|&frame| frame <= scene.increments);
    if let Ok(run) = morphcut::simulation::simulate(&design, &scene, &mut |_, _| {}) {
        for step in &run.increments {
            assert!(step.energy().is_finite() && step.force.is_finite(), "{step:?}");
        }
    }
});
