//! Any bytes, read as a design file, give a design or an error, never a panic; and a design
//! that validates goes through the whole assessment without a panic or a non-finite number.
#![no_main]

use libfuzzer_sys::fuzz_target;
use morphcut::design::Design;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(design) = Design::from_toml(text, "fuzz") {
        let report = morphcut::commands::assess(&design, &Default::default()).report;
        assert!(report.geometry.L0.is_finite() && report.geometry.b.is_finite());
        for state in &report.landscape.stable_states {
            assert!(state.energy.is_finite() && state.L.is_finite(), "{state:?}");
        }
    }
});
