//! `morphcut check`: will this design snap, and how hard?

use super::as_built;
use crate::Error;
use crate::design::Design;
use crate::mechanics::{AnalysisSettings, analyze, programmability_limits};
use crate::report::{CheckReport, render_text};
use std::io::Write;

/// Analyses `design`, as designed and as built, and writes the report to `out` (JSON when
/// `json`). A monostable verdict is not an error here: the caller reads `report.bistable`.
pub fn check(design: &Design, json: bool, out: &mut dyn Write) -> Result<CheckReport, Error> {
    let settings = AnalysisSettings::default();
    let model = design.energy_model();
    let stability = analyze(&model, &settings);
    let limits = programmability_limits(&model, &settings);
    // A design that cannot be fabricated as specified still gets its analysis; `build` refuses it.
    let built = as_built(design, &model).map(|built| {
        let built_stability = analyze(&built.model, &settings);
        (built, built_stability)
    });
    let built_view = built.as_ref().map(|(b, s)| (b, s)).map_err(|err| err.to_string());
    let report = CheckReport::new(design, &model, &stability, &limits, built_view);
    let text = if json {
        serde_json::to_string_pretty(&report).expect("the report serialises") + "\n"
    } else {
        render_text(&report)
    };
    out.write_all(text.as_bytes()).map_err(|source| Error::Io { path: "<stdout>".into(), source })?;
    Ok(report)
}
