//! The CLI's commands as library functions: each takes validated inputs and a writer, so `main`
//! only parses arguments and maps errors to exit codes.

mod assess;
mod build;
mod check;
mod load;
mod plot;
mod simulate;
mod sweep;
mod tune;

pub use assess::{Accuracy, Assessment, assess};
pub use build::{BuildOptions, DxfVersion, Format, build};

/// Where a long command says how far it is, `(done, total)` units of work, from any thread; the
/// binary draws a progress bar with it.
pub type Progress<'a> = &'a (dyn Fn(usize, usize) + Sync);

/// A [`Progress`] that shows nothing.
pub fn no_progress(_done: usize, _total: usize) {}
pub use check::check;
pub use load::{load_design, load_design_source, load_scene};
pub use plot::plot;
pub use simulate::{deviation, simulate};
pub use sweep::{Axis, PointResult, SWEEP_SETTINGS, parse_axis, sweep, sweep_grid};
pub use tune::{Adjust, TargetKind, TuneResult, edited_source, parse_target, solve, tune};
