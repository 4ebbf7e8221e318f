//! `morphcut plot`: the energy landscape, force, Poisson's ratio and key frames as a picture.

use crate::Error;
use crate::design::Design;
use crate::export::landscape_plot::landscape_svg;
use crate::mechanics::{AnalysisSettings, analyze};
use std::path::Path;

/// First line of every plot morphcut writes, so it can recognise (and replace) its own files.
const MARKER: &str = "<!-- written by morphcut plot -->";

/// PNG pixels per SVG pixel: 2000 x 3000 for the landscape, legible when printed.
const PNG_SCALE: f32 = 2.0;
/// The PNG text chunk that marks a morphcut plot.
const PNG_MARKER: &[u8] = b"morphcut plot";

/// Plots `design` into `path`, as SVG or PNG by its extension; replaces only a plot morphcut
/// wrote.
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
            return Err(Error::Output(format!(
                "{}: the plot's format follows its extension: .svg or .png",
                path.display()
            )));
        }
    };
    if let Ok(existing) = std::fs::read(path) {
        let ours =
            existing.starts_with(MARKER.as_bytes()) || existing.windows(PNG_MARKER.len()).any(|w| w == PNG_MARKER);
        if !ours {
            return Err(Error::Output(format!(
                "{} exists and was not written by morphcut plot; refusing to replace it",
                path.display()
            )));
        }
    }
    let model = design.energy_model();
    let stability = analyze(&model, settings);
    let title = format!("{}: energy landscape of the Morph origami-string cell", design.name);
    let svg = landscape_svg(&model, &stability, &title).map_err(Error::Output)?;
    let bytes = if png { rasterise(&svg, path)? } else { format!("{MARKER}\n{svg}\n").into_bytes() };
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(|source| Error::Io { path: parent.into(), source })?;
    }
    let temporary = path.with_extension("morphcut-tmp");
    std::fs::write(&temporary, bytes).map_err(|source| Error::Io { path: temporary.clone(), source })?;
    std::fs::rename(&temporary, path).map_err(|source| Error::Io { path: path.into(), source })?;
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
    Ok(with_png_marker(png))
}

/// Inserts a tEXt chunk `Software: morphcut plot` after the PNG header chunk.
fn with_png_marker(png: Vec<u8>) -> Vec<u8> {
    // Signature (8 bytes), then IHDR: length (4), type (4), 13 bytes of data, CRC (4).
    let split = 8 + 4 + 4 + 13 + 4;
    let mut data = b"Software\0".to_vec();
    data.extend_from_slice(PNG_MARKER);
    let mut chunk = (data.len() as u32).to_be_bytes().to_vec();
    let mut typed = b"tEXt".to_vec();
    typed.extend_from_slice(&data);
    chunk.extend_from_slice(&typed);
    chunk.extend_from_slice(&crc32(&typed).to_be_bytes());
    let mut out = png[..split].to_vec();
    out.extend_from_slice(&chunk);
    out.extend_from_slice(&png[split..]);
    out
}

/// CRC-32 (ISO 3309), as PNG chunks use it.
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = 0xffff_ffffu32;
    for &byte in bytes {
        crc ^= u32::from(byte);
        for _ in 0..8 {
            crc = if crc & 1 != 0 { (crc >> 1) ^ 0xedb8_8320 } else { crc >> 1 };
        }
    }
    !crc
}
