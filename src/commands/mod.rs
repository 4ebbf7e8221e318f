//! The CLI's commands as library functions: each takes validated inputs and a writer, so `main`
//! only parses arguments and maps errors to exit codes.

mod check;
mod load;

pub use check::check;
pub use load::load_design;
