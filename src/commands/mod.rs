//! The CLI's commands as library functions: each takes validated inputs and a writer, so `main`
//! only parses arguments and maps errors to exit codes.

mod assess;
mod build;
mod build_sheet;
mod check;
mod load;
mod panel_contacts;
mod plot;
mod simulate;
mod sweep;
mod tune;
mod view;

pub use assess::{Accuracy, Assessment, assess};
pub use build::{BuildOptions, DxfVersion, Format, build};

/// Where a long command says how far it is, `(done, total)` units of work, from any thread; the
/// binary draws a progress bar with it.
pub type Progress<'a> = &'a (dyn Fn(usize, usize) + Sync);

/// The plain file name of `--out FILE`, for commands that write one file into FILE's folder.
fn out_file_name(path: &std::path::Path) -> Result<&str, crate::Error> {
    path.file_name().and_then(|name| name.to_str()).filter(|name| crate::safe_fs::is_plain_file_name(name)).ok_or_else(
        || crate::Error::Usage(format!("--out {}: not a plain file name morphcut can write", path.display())),
    )
}

/// A [`Progress`] that shows nothing.
pub fn no_progress(_done: usize, _total: usize) {}
pub use check::check;
pub use load::{load_design, load_design_source, load_scene};
pub use plot::plot;
pub use simulate::{deviation, rigid_reference, simulate};
pub use sweep::{Axis, PointResult, SWEEP_SETTINGS, parse_axis, sweep, sweep_grid};
pub use tune::{Adjust, TargetKind, TuneRequest, TuneResult, edited_source, parse_row, parse_target, solve, tune};
pub use view::{view, view_simulation};
