//! Loading a design: from a file, or the embedded default.

use crate::Error;
use crate::design::{DEFAULT_DESIGN, Design};
use std::path::Path;

/// Reads and validates the design at `path`, or the embedded default (the paper's prototype)
/// when `path` is `None`.
pub fn load_design(path: Option<&Path>) -> Result<Design, Error> {
    load_design_source(path).map(|(design, _)| design)
}

/// The design and its TOML source text (the embedded default's when `path` is `None`), for
/// commands that edit or re-parse the file. The file is read once.
pub fn load_design_source(path: Option<&Path>) -> Result<(Design, String), Error> {
    let (source, origin, stem) = match path {
        None => (DEFAULT_DESIGN.to_string(), "<embedded default>".to_string(), "prototype"),
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|source| Error::Io { path: path.into(), source })?;
            let stem = path.file_stem().and_then(|stem| stem.to_str()).unwrap_or("design");
            (text, path.display().to_string(), stem)
        }
    };
    let design = Design::from_toml(&source, stem).map_err(|source| Error::Design { path: origin, source })?;
    Ok((design, source))
}
