//! The whole assessment of a design, shared by `check` and `build`: the paper's model, its
//! limits, and the cell as built.

use crate::Error;
use crate::design::Design;
use crate::layers::{AsBuilt, as_built, sheet_anchors, sheet_as_built};
use crate::mechanics::{AnalysisSettings, EnergyModel, SheetModel, Stability, analyze, programmability_limits};
use crate::report::CheckReport;

/// How hard the analysis works; each preset is a row of `docs/accuracy.md`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Accuracy {
    /// Fewer samples, looser refinement.
    Fast,
    /// The study's recommendation.
    #[default]
    Default,
    /// Dense samples, refinement to full double precision.
    Exact,
}

impl Accuracy {
    /// The analysis settings of this preset.
    pub fn settings(self) -> AnalysisSettings {
        match self {
            Accuracy::Fast => AnalysisSettings::FAST,
            Accuracy::Default => AnalysisSettings::DEFAULT,
            Accuracy::Exact => AnalysisSettings::EXACT,
        }
    }
}

/// Everything known about a design before anything is written.
pub struct Assessment {
    /// The paper's model: strings at the panel corners.
    pub model: EnergyModel,
    /// Its stability analysis.
    pub stability: Stability,
    /// The cell as built with its analysis, or why it cannot be fabricated as specified.
    pub built: Result<(AsBuilt, Stability), Error>,
    /// The report `check` prints.
    pub report: CheckReport,
}

/// Assesses `design` with the analysis `settings`. A sheet's analysis runs on a second thread
/// beside the cell's, which it does not depend on.
pub fn assess(design: &Design, settings: &AnalysisSettings) -> Assessment {
    let model = EnergyModel::of(design);
    let sheet_analysis = || {
        let sheet = SheetModel::of(design);
        let (analysis, row_limits) = sheet.analyze_with_row_limits();
        // Where its anchor holes cannot be laid out, the cell's fabrication problem says why.
        let built = sheet_anchors(design).ok().map(|anchors| sheet_as_built(design, &sheet, &anchors).analyze());
        (analysis, row_limits, built)
    };
    let cell_analysis = || {
        let stability = analyze(&model, settings);
        let limits = programmability_limits(&model, settings);
        let built = as_built(design, &model).map_err(Error::from).map(|built| {
            let built_stability = analyze(&built.model, settings);
            (built, built_stability)
        });
        (stability, limits, built)
    };
    let ((stability, limits, built), sheet) = if design.tessellation().is_sheet() {
        std::thread::scope(|scope| {
            let sheet = scope.spawn(sheet_analysis);
            let cell = cell_analysis();
            (cell, Some(sheet.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic))))
        })
    } else {
        (cell_analysis(), None)
    };
    let built_view = built.as_ref().map(|(b, s)| (b, s)).map_err(|err| err.to_string());
    let sheet_view =
        sheet.as_ref().map(|(analysis, row_limits, built)| (analysis, row_limits.as_slice(), built.as_ref()));
    let report = CheckReport::new(design, &model, &stability, &limits, built_view, sheet_view);
    Assessment { model, stability, built, report }
}
