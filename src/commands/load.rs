//! Loading a design: from a file, or the embedded default.

use crate::Error;
use crate::design::{DEFAULT_DESIGN, Design};
use std::path::Path;

/// Reads and validates the design at `path`, or the embedded default (the paper's prototype)
/// when `path` is `None`.
pub fn load_design(path: Option<&Path>) -> Result<Design, Error> {
    match path {
        None => Design::from_toml(DEFAULT_DESIGN, "prototype")
            .map_err(|source| Error::Design { path: "<embedded default>".into(), source }),
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|source| Error::Io { path: path.into(), source })?;
            let stem = path.file_stem().and_then(|stem| stem.to_str()).unwrap_or("design");
            Design::from_toml(&text, stem).map_err(|source| Error::Design { path: path.display().to_string(), source })
        }
    }
}

/// The design and its TOML source text (the embedded default's when `path` is `None`), for
/// commands that edit the file.
pub fn load_design_source(path: Option<&Path>) -> Result<(Design, String), Error> {
    let source = match path {
        None => DEFAULT_DESIGN.to_string(),
        Some(path) => std::fs::read_to_string(path).map_err(|source| Error::Io { path: path.into(), source })?,
    };
    Ok((load_design(path)?, source))
}
