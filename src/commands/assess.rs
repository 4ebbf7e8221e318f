//! The whole assessment of a design, shared by `check` and `build`: the paper's model, its
//! limits, and the cell as built.

use crate::Error;
use crate::design::Design;
use crate::layers::{AsBuilt, as_built};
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

/// Assesses `design` with the analysis `settings`.
pub fn assess(design: &Design, settings: &AnalysisSettings) -> Assessment {
    let model = EnergyModel::of(design);
    let stability = analyze(&model, settings);
    let limits = programmability_limits(&model, settings);
    let built = as_built(design, &model).map_err(Error::from).map(|built| {
        let built_stability = analyze(&built.model, settings);
        (built, built_stability)
    });
    let built_view = built.as_ref().map(|(b, s)| (b, s)).map_err(|err| err.to_string());
    let sheet = design.tessellation().is_sheet().then(|| {
        let sheet = SheetModel::of(design);
        (sheet.analyze(), sheet.row_limits())
    });
    let sheet_view = sheet.as_ref().map(|(analysis, row_limits)| (analysis, row_limits.as_slice()));
    let report = CheckReport::new(design, &model, &stability, &limits, built_view, sheet_view);
    Assessment { model, stability, built, report }
}
