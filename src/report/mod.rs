//! What `morphcut check` reports, as one serialisable structure rendered as JSON or as text.

mod check_report;
mod check_text;
mod finite;
mod precision;
mod sheet_report;

pub use check_report::{
    AsBuiltReport, BarrierReport, CheckReport, ClearanceReport, CreaseClearance, ForceReport, ForceValue,
    GeometryReport, LandscapeReport, LimitsReport, StableStateReport, StringsReport,
};
pub use check_text::render_text;
pub use finite::first_non_finite;
pub use precision::decimals_to_tell_apart;
pub use sheet_report::{
    LoadingBranchReport, LoadingReport, RowLimitReport, SheetAsBuiltReport, SheetBarrierReport, SheetStateReport,
    TessellationReport, reverted_rows_label, row_numbers,
};
