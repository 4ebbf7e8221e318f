//! `morphcut build` of a sheet: so far its FOLD file (the assembled sheet and its stable states)
//! and its viewer page; its cut files (nets with tabs for the non-developable sheet) are not
//! written yet.

use super::build::{BuildOptions, Format};
use crate::Error;
use crate::design::Design;
use crate::export::{OutputFile, OutputKind, write_output, write_sheet_fold};
use crate::mechanics::SheetModel;
use std::io::Write;
use std::path::PathBuf;

/// Builds `design`'s sheet into its output folder: `NAME-sheet.fold` and `NAME-viewer.html`, as
/// the formats ask; refuses any other format rather than cut one cell for a sheet.
pub fn build_sheet(design: &Design, options: &BuildOptions, out: &mut dyn Write) -> Result<PathBuf, Error> {
    let sheet = design.tessellation();
    if options.formats.iter().any(|f| !matches!(f, Format::Fold | Format::Html)) {
        return Err(Error::Usage(format!(
            "tessellation = {} x {}: cut files for a sheet are not implemented yet; `morphcut build --format fold,html` writes the sheet's FOLD file and viewer page, `morphcut check` analyses it",
            sheet.rows, sheet.columns
        )));
    }
    let model = SheetModel::of(design);
    let analysis = model.analyze();
    let finite = analysis.states.iter().all(|s| s.t.is_finite() && s.energy.is_finite() && s.length.is_finite());
    if !finite {
        return Err(Error::Output("the sheet's analysis gave a non-finite number; nothing written".into()));
    }
    if analysis.states.len() < 2 && !options.force {
        return Err(Error::NotBistable(
            "the sheet has a single stable state in the rigid model (see `morphcut check`); nothing written. Use --force to write the file anyway".into(),
        ));
    }
    let mut files = Vec::new();
    if options.formats.contains(&Format::Fold) {
        let bytes = write_sheet_fold(design.name(), &model, &analysis);
        files.push(OutputFile::new(format!("{}-sheet.fold", design.name()), "fold", "sheet", bytes));
    }
    if options.formats.contains(&Format::Html) {
        let name = format!("{}-viewer.html", design.name());
        files.push(super::view::sheet_viewer_file(design, &model, &analysis, &name)?);
    }
    let dir = options.out.clone().unwrap_or_else(|| PathBuf::from("morphcut-out").join(design.name()));
    write_output(&dir, OutputKind::Build, design.name(), &files)?;
    let names: Vec<&str> = files.iter().map(|file| file.name.as_str()).collect();
    let summary = format!(
        "morphcut build: {} ({} rows x {} columns)\n  {} stable states in the rigid model\n  wrote {} and manifest.json to {}\n",
        design.name(),
        sheet.rows,
        sheet.columns,
        analysis.states.len(),
        names.join(", "),
        dir.display()
    );
    out.write_all(summary.as_bytes()).map_err(|source| Error::Io { path: "<stdout>".into(), source })?;
    Ok(dir)
}
