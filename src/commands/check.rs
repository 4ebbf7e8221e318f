//! `morphcut check`: will this design snap, and how hard?

use super::assess;
use crate::Error;
use crate::design::Design;
use crate::mechanics::AnalysisSettings;
use crate::report::{CheckReport, render_text};
use std::io::Write;

/// Analyses `design`, as designed and as built, and writes the report to `out` (JSON when
/// `json`). A monostable verdict is not an error here: the caller reads `report.bistable`. A
/// design that cannot be fabricated as specified still gets its analysis; `build` refuses it.
pub fn check(
    design: &Design,
    json: bool,
    settings: &AnalysisSettings,
    out: &mut dyn Write,
) -> Result<CheckReport, Error> {
    let report = assess(design, settings).report.finite()?;
    let text = if json {
        serde_json::to_string_pretty(&report).expect("the report serialises") + "\n"
    } else {
        render_text(&report)
    };
    out.write_all(text.as_bytes()).map_err(|source| Error::Io { path: "<stdout>".into(), source })?;
    Ok(report)
}
