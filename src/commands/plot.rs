//! `morphcut plot`: the energy landscape, force, Poisson's ratio and key frames as a picture.

use crate::Error;
use crate::design::Design;
use crate::export::landscape_plot::landscape_svg;
use crate::mechanics::{AnalysisSettings, analyze};
use std::path::Path;

/// First line of every plot morphcut writes, so it can recognise (and replace) its own files.
const MARKER: &str = "<!-- written by morphcut plot -->";

/// Plots `design` into `path` (`.svg`); replaces only a plot morphcut wrote.
pub fn plot(
    design: &Design,
    path: &Path,
    settings: &AnalysisSettings,
    out: &mut dyn std::io::Write,
) -> Result<(), Error> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("svg") => {}
        Some("png") => {
            return Err(Error::Output(format!(
                "{}: PNG output is not available yet; write an .svg and convert it, e.g. `rsvg-convert -d 254 -p 254 plot.svg -o plot.png`",
                path.display()
            )));
        }
        _ => {
            return Err(Error::Output(format!("{}: the plot's format follows its extension; use .svg", path.display())));
        }
    }
    if let Ok(existing) = std::fs::read_to_string(path)
        && !existing.starts_with(MARKER)
    {
        return Err(Error::Output(format!(
            "{} exists and was not written by morphcut plot; refusing to replace it",
            path.display()
        )));
    }
    let model = design.energy_model();
    let stability = analyze(&model, settings);
    let title = format!("{}: energy landscape of the Morph origami-string cell", design.name);
    let svg = landscape_svg(&model, &stability, &title).map_err(Error::Output)?;
    let text = format!("{MARKER}\n{svg}\n");
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(|source| Error::Io { path: parent.into(), source })?;
    }
    let temporary = path.with_extension("svg.morphcut-tmp");
    std::fs::write(&temporary, text).map_err(|source| Error::Io { path: temporary.clone(), source })?;
    std::fs::rename(&temporary, path).map_err(|source| Error::Io { path: path.into(), source })?;
    writeln!(out, "wrote {}", path.display()).map_err(|source| Error::Io { path: "<stdout>".into(), source })
}
