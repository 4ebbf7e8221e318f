//! `morphcut build` of a sheet: so far its FOLD file only, the assembled sheet and its stable
//! states; its cut files (nets with tabs for the non-developable sheet) are not written yet.

use super::build::{BuildOptions, Format};
use crate::Error;
use crate::design::Design;
use crate::export::{OutputFile, OutputKind, write_output, write_sheet_fold};
use crate::mechanics::SheetModel;
use std::io::Write;
use std::path::PathBuf;

/// Builds `design`'s sheet into its output folder: `NAME-sheet.fold`, when the formats are
/// `fold` alone; refuses any other format rather than cut one cell for a sheet.
pub fn build_sheet(design: &Design, options: &BuildOptions, out: &mut dyn Write) -> Result<PathBuf, Error> {
    let sheet = design.tessellation();
    if options.formats != [Format::Fold] {
        return Err(Error::Usage(format!(
            "tessellation = {} x {}: cut files for a sheet are not implemented yet; `morphcut build --format fold` writes the sheet's FOLD file, `morphcut check` analyses it",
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
    let name = format!("{}-sheet.fold", design.name());
    let bytes = write_sheet_fold(design.name(), &model, &analysis);
    let dir = options.out.clone().unwrap_or_else(|| PathBuf::from("morphcut-out").join(design.name()));
    write_output(&dir, OutputKind::Build, design.name(), &[OutputFile::new(name.clone(), "fold", "sheet", bytes)])?;
    let summary = format!(
        "morphcut build: {} ({} rows x {} columns)\n  {} stable states in the rigid model\n  wrote {name} and manifest.json to {}\n",
        design.name(),
        sheet.rows,
        sheet.columns,
        analysis.states.len(),
        dir.display()
    );
    out.write_all(summary.as_bytes()).map_err(|source| Error::Io { path: "<stdout>".into(), source })?;
    Ok(dir)
}
