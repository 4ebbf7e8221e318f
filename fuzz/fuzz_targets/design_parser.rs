//! Any bytes, read as a design file, give a design or an error, never a panic; and a design
//! that validates goes through the whole assessment, ending (every iteration is capped), with
//! every number of its report finite: the ranges of the design keys are what guarantee that.
#![no_main]

use libfuzzer_sys::fuzz_target;
use morphcut::design::Design;
use morphcut::report::first_non_finite;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(design) = Design::from_toml(text, "fuzz") {
        let report = morphcut::commands::assess(&design, &Default::default()).report;
        assert_eq!(first_non_finite(&report), None, "a valid design reports only finite numbers");
    }
});
