//! `morphcut plot`: the energy landscape, force, Poisson's ratio and key frames as a picture; for
//! a sheet, its energy per class of branch patterns and the force to squeeze it.

use crate::Error;
use crate::design::Design;
use crate::export::landscape_plot::landscape_svg;
use crate::export::sheet_plot::sheet_landscape_svg;
use crate::export::{OutputFile, OutputKind, write_output};
use crate::mechanics::{AnalysisSettings, analyze};
use crate::mechanics::{EnergyModel, SheetModel};
use std::path::Path;

/// PNG pixels per SVG pixel: 2000 x 3000 for the landscape, legible when printed.
const PNG_SCALE: f32 = 2.0;

/// Plots `design` into `path`, as SVG or PNG by its extension. The picture is written like any
/// morphcut output: recorded in its folder's manifest, and replacing only a picture morphcut
/// wrote there.
pub fn plot(
    design: &Design,
    path: &Path,
    settings: &AnalysisSettings,
    out: &mut dyn std::io::Write,
) -> Result<(), Error> {
    let png = match path.extension().and_then(|e| e.to_str()) {
        Some("svg") => false,
        Some("png") => true,
        _ => {
            return Err(Error::Usage(format!(
                "--out {}: the plot's format follows its extension: .svg or .png",
                path.display()
            )));
        }
    };
    let name = super::out_file_name(path)?;
    let svg = if design.tessellation().is_sheet() {
        let sheet = SheetModel::of(design);
        let [rows, columns] = sheet.shape();
        let title = format!("{}: energy landscape of a {rows} x {columns} Morph sheet", design.name());
        sheet_landscape_svg(&sheet.landscape(), &sheet.analyze(), &title)
    } else {
        let model = EnergyModel::of(design);
        let stability = analyze(&model, settings);
        let title = format!("{}: energy landscape of the Morph origami-string cell", design.name());
        landscape_svg(&model, &stability, &title)
    }
    .map_err(Error::Output)?;
    let (format, bytes) = if png { ("png", rasterise(&svg, path)?) } else { ("svg", format!("{svg}\n").into_bytes()) };
    let dir = path.parent().unwrap_or(Path::new(""));
    write_output(dir, OutputKind::Plot, design.name(), &[OutputFile::new(name, format, "plot", bytes)])?;
    writeln!(out, "wrote {}", path.display()).map_err(|source| Error::Io { path: "<stdout>".into(), source })
}

/// The SVG rendered to PNG with resvg, text in the machine's sans-serif font.
fn rasterise(svg: &str, path: &Path) -> Result<Vec<u8>, Error> {
    let mut options = resvg::usvg::Options::default();
    options.fontdb_mut().load_system_fonts();
    if options.fontdb.is_empty() {
        return Err(Error::Output(format!(
            "{}: PNG needs a system font for its labels (for example Debian's fonts-dejavu-core); or write an .svg",
            path.display()
        )));
    }
    // plotters asks for "sans-serif"; map it to a sans face the machine has (fontdb's default,
    // Arial, is rarely installed on Linux).
    let family = options
        .fontdb
        .faces()
        .flat_map(|face| face.families.iter().map(|(name, _)| name.clone()))
        .find(|name| name.contains("Sans"))
        .or_else(|| options.fontdb.faces().next().and_then(|face| face.families.first().map(|(name, _)| name.clone())));
    if let Some(family) = family {
        options.fontdb_mut().set_sans_serif_family(family);
    }
    let tree =
        resvg::usvg::Tree::from_str(svg, &options).map_err(|e| Error::Output(format!("rendering the plot: {e}")))?;
    let size = tree.size().to_int_size().scale_by(PNG_SCALE).expect("a non-empty plot");
    let mut pixmap = resvg::tiny_skia::Pixmap::new(size.width(), size.height()).expect("a non-empty plot");
    pixmap.fill(resvg::tiny_skia::Color::WHITE);
    resvg::render(&tree, resvg::tiny_skia::Transform::from_scale(PNG_SCALE, PNG_SCALE), &mut pixmap.as_mut());
    let png = pixmap.encode_png().map_err(|e| Error::Output(format!("encoding the PNG: {e}")))?;
    Ok(png)
}
