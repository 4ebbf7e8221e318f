//! `morphcut build`: check the cell, then write its layered prototype as laser-cutter files.

use super::assess::{Assessment, assess};
use crate::Error;
use crate::design::Design;
use crate::export::guide::{GuideInput, Paper, write_guide};
use crate::export::{
    OutputFile, OutputKind, write_dxf_r12, write_dxf_r2000, write_fold, write_output, write_pdf_sheet, write_pdf_tiles,
    write_svg,
};
use crate::layers::{AsBuilt, BillOfMaterials, Fabrication, Sheet, layout, strands};
use crate::mechanics::{AnalysisSettings, Stability};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Relative difference between the design's and the built string area worth a note.
const AREA_NOTE_TOL: f64 = 1e-9;

/// A file format `build` can write.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// SVG sheets in mm.
    Svg,
    /// DXF sheets (R2000 by default).
    Dxf,
    /// PDF sheets at 1:1, one page the size of the sheet.
    Pdf,
    /// FOLD 1.2 of the assembled cell, for origami tools.
    Fold,
    /// `NAME-viewer.html`: the cell in 3D along its folding path, in a browser.
    Html,
}

impl Format {
    /// Its name on the command line (`--format NAME`).
    pub fn name(self) -> &'static str {
        match self {
            Format::Svg => "svg",
            Format::Dxf => "dxf",
            Format::Pdf => "pdf",
            Format::Fold => "fold",
            Format::Html => "html",
        }
    }
}

/// Which DXF dialect to write.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DxfVersion {
    /// LWPOLYLINE, $INSUNITS = 4 (mm), $MEASUREMENT = 1.
    #[default]
    R2000,
    /// POLYLINE/VERTEX/SEQEND, for shops that ask for R12.
    R12,
}

/// What to build and where.
#[derive(Debug, Clone, PartialEq)]
pub struct BuildOptions {
    /// Output folder; `morphcut-out/<design name>` when `None`.
    pub out: Option<PathBuf>,
    /// Formats to write.
    pub formats: Vec<Format>,
    /// DXF dialect.
    pub dxf_version: DxfVersion,
    /// Write the files even when the cell would not snap.
    pub force: bool,
    /// Paper size of the assembly guide.
    pub paper: Paper,
    /// How hard the analysis works.
    pub settings: AnalysisSettings,
}

/// Builds `design` into its output folder and writes a summary to `out`.
pub fn build(design: &Design, options: &BuildOptions, out: &mut dyn Write) -> Result<PathBuf, Error> {
    if let Some(twice) = options.formats.iter().enumerate().find(|(k, f)| options.formats[..*k].contains(f)) {
        return Err(Error::Usage(format!("--format lists {} twice; give each format once", twice.1.name())));
    }
    if design.tessellation().is_sheet() {
        return super::build_sheet::build_sheet(design, options, out);
    }
    let Assessment { model: ideal, stability: ideal_check, built, report } = assess(design, &options.settings);
    let report = report.finite()?;
    let (as_built, built_check) = built?;
    let AsBuilt { fabrication, bom, .. } = &as_built;

    let mut summary = verdicts(design, &ideal_check, &built_check, &as_built);
    let snaps = report.snaps();
    if !snaps && !options.force {
        out.write_all(summary.as_bytes()).map_err(stdout_error)?;
        return Err(Error::NotBistable(
            "the cell would not snap (see the summary above; `morphcut check` says which limit it crosses); nothing written. Use --force to write the files anyway".into(),
        ));
    }

    let sheets = layout(&fabrication.pieces, design.fabrication())?;
    let mut files = render(design, &sheets, bom, options);
    if options.formats.contains(&Format::Pdf) {
        let input = GuideInput {
            design,
            report: &report,
            model: &ideal,
            stability: &ideal_check,
            built: &as_built,
            sheets: &sheets,
            files: &files,
        };
        let bytes = write_guide(&input, options.paper);
        files.push(OutputFile::new(format!("{}-assembly.pdf", design.name()), "pdf", "guide", bytes));
    }
    if options.formats.contains(&Format::Fold) {
        let bytes = write_fold(design.name(), ideal.cell(), &fabrication.fans, &fabrication.anchors);
        files.push(OutputFile::new(format!("{}-cell.fold", design.name()), "fold", "cell", bytes));
    }
    if options.formats.contains(&Format::Html) {
        let name = format!("{}-viewer.html", design.name());
        files.push(super::view::cell_viewer_file(design, &as_built, &built_check, &summary, &name)?);
    }
    let dir = options.out.clone().unwrap_or_else(|| PathBuf::from("morphcut-out").join(design.name()));
    write_output(&dir, OutputKind::Build, design.name(), &files)?;

    summary += &materials_and_bands(fabrication, bom);
    summary += &written(&files, &dir);
    out.write_all(summary.as_bytes()).map_err(stdout_error)?;
    Ok(dir)
}

/// The build's last line: how many files it wrote, its manifest with them, and where. The
/// manifest lists each; a sheet's build writes hundreds.
pub(super) fn written(files: &[OutputFile], dir: &Path) -> String {
    format!("\nwrote {} files to {}\n", files.len() + 1, dir.display())
}

/// Whether `check` snaps, and how hard: its barriers and peak push.
pub(super) fn snap_verdict(check: &Stability) -> String {
    match &check.barrier {
        Some(b) => format!(
            "bistable, barrier {:.3} N*mm forward / {:.3} N*mm reverse, peak push {:.3} N",
            b.forward, b.reverse, -check.force_min.value
        ),
        None => "NOT bistable".to_string(),
    }
}

/// What the analysis says, before anything is written: the two models' verdicts, the holes,
/// the clearance and its warning.
pub(super) fn verdicts(design: &Design, ideal: &Stability, built: &Stability, as_built: &AsBuilt) -> String {
    let AsBuilt { fabrication, bom, clearance, .. } = as_built;
    let anchors = &fabrication.anchors;
    let mut summary = format!("morphcut build: {}\n", design.name());
    summary += &format!("  corner-anchored model: {}\n", snap_verdict(ideal));
    summary += &format!(
        "  as built (holes {:.1} mm across, {:.2} / {:.2} mm in, spans {:.4} W front / {:.4} W rear, A_s {:.2} mm^2): {}\n",
        2.0 * anchors.radius,
        anchors.insets[0],
        anchors.insets[1],
        anchors.span_factors[0],
        anchors.span_factors[1],
        bom.area_built,
        snap_verdict(built)
    );
    let tightest = clearance.tightest();
    summary += &format!(
        "  clearance: covers come within {:.3} mm across crease {} at L = {:.3} mm\n",
        tightest.clearance,
        tightest.crease.name(),
        tightest.length
    );
    if let Some(warning) = clearance.warning() {
        summary += &format!("  WARNING: {warning}\n");
    }
    if clearance.blocks_folding() {
        summary += "  as built: NOT bistable: the covers collide before the reverted state\n";
    }
    summary
}

/// The maker's notes, the materials and the bands to cut and buy.
fn materials_and_bands(fabrication: &Fabrication, bom: &BillOfMaterials) -> String {
    let mut summary = String::new();
    for warning in &fabrication.warnings {
        summary += &format!("  note: {warning}\n");
    }
    if (bom.area_built - bom.area_design).abs() > AREA_NOTE_TOL * bom.area_design {
        summary += &format!(
            "  note: A_s = {} mm^2 asks for {:.2} strands of {:.2} mm^2 per string; whole strands give {:.2} mm^2, used in the as-built check\n",
            bom.area_design,
            0.5 * bom.area_design / bom.bands[0].strand_area,
            bom.bands[0].strand_area,
            bom.area_built
        );
    }
    summary += "\n  material     pieces  area (mm^2)  thickness (mm)\n";
    for line in &bom.materials {
        summary += &format!(
            "  {:<12} {:>6}  {:>11.0}  {:>14.2}\n",
            line.material.key(),
            line.pieces,
            line.area,
            line.thickness
        );
    }
    summary += &format!("\n  bands (cut length includes {} mm per end for tying)\n", bom.tie_allowance);
    for band in &bom.bands {
        summary += &format!(
            "  {:<5} {} of {:.2} mm^2, rest length {:.2} mm between the knots, cut {:.2} mm; its holes {:.2} mm \
             apart at rest, so as tied it is {}\n",
            band.position.name(),
            strands(band.strands),
            band.strand_area,
            band.rest_length,
            band.cut_length,
            band.hole_spacing,
            band.fit()
        );
    }
    let buy = &bom.purchase;
    summary += &format!(
        "  buy {} Mobilon Band {:.0} latex bands ({:.0} mm flat; cut open, each gives {})\n",
        buy.bands,
        buy.flat_length,
        buy.flat_length,
        strands(buy.strands_per_band)
    );
    summary
}

fn stdout_error(source: std::io::Error) -> Error {
    Error::Io { path: "<stdout>".into(), source }
}

/// Every cut sheet in every format, and the bill of materials.
fn render(design: &Design, sheets: &[Sheet], bom: &BillOfMaterials, options: &BuildOptions) -> Vec<OutputFile> {
    let mut files = cut_files(design, sheets, options);
    files.push(OutputFile::new(format!("{}-bom.csv", design.name()), "csv", "bom", bom.to_csv().into_bytes()));
    files
}

/// Every cut sheet in every cut format the options ask for (SVG, DXF, PDF and its tiles).
pub(super) fn cut_files(design: &Design, sheets: &[Sheet], options: &BuildOptions) -> Vec<OutputFile> {
    let mut files = Vec::new();
    for sheet in sheets {
        let stem = format!("{}-{}-{}", design.name(), sheet.material.key(), sheet.number);
        for format in options.formats.iter().filter(|f| !matches!(f, Format::Fold | Format::Html)) {
            let (extension, kind, bytes) = match (format, options.dxf_version) {
                (Format::Svg, _) => ("svg", "svg", write_svg(sheet)),
                (Format::Dxf, DxfVersion::R2000) => ("dxf", "dxf-r2000", write_dxf_r2000(sheet)),
                (Format::Dxf, DxfVersion::R12) => ("dxf", "dxf-r12", write_dxf_r12(sheet)),
                (Format::Pdf, _) => ("pdf", "pdf", write_pdf_sheet(sheet, &stem)),
                (Format::Fold | Format::Html, _) => unreachable!("FOLD and the viewer are not cut sheets"),
            };
            files.push(
                OutputFile::new(format!("{stem}.{extension}"), kind, sheet.material.key(), bytes)
                    .sheet(sheet.material.description(), sheet.number),
            );
            if *format == Format::Pdf {
                let paper = options.paper.key();
                let bytes = write_pdf_tiles(sheet, &stem, options.paper);
                files.push(
                    OutputFile::new(format!("{stem}-tiles-{paper}.pdf"), "pdf-tiles", sheet.material.key(), bytes)
                        .sheet(sheet.material.description(), sheet.number),
                );
            }
        }
    }
    files
}
