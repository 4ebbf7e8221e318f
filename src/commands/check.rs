//! `morphcut check`: will this design snap, and how hard?

use crate::Error;
use crate::design::Design;
use crate::mechanics::{AnalysisSettings, analyze, programmability_limits};
use crate::report::{CheckReport, render_text};
use std::io::Write;

/// Analyses `design`, writes the report to `out` (JSON when `json`), and returns
/// [`Error::NotBistable`] with the verdict when the cell would not snap.
pub fn check(design: &Design, json: bool, out: &mut dyn Write) -> Result<CheckReport, Error> {
    let settings = AnalysisSettings::default();
    let model = design.energy_model();
    let stability = analyze(&model, &settings);
    let limits = programmability_limits(&model, &settings);
    let report = CheckReport::new(design, &model, &stability, &limits);
    let text = if json {
        serde_json::to_string_pretty(&report).expect("the report serialises") + "\n"
    } else {
        render_text(&report)
    };
    out.write_all(text.as_bytes()).map_err(|source| Error::Io { path: "<stdout>".into(), source })?;
    if report.bistable { Ok(report) } else { Err(Error::NotBistable(report.verdict.clone())) }
}
