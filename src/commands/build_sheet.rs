//! `morphcut build` of a sheet: its base layer as nets with tabs and every panel's cover,
//! decorative paper and their adhesive (SVG, DXF, PDF), the bill of materials with where each
//! piece lies (`NAME-bom.csv`, and in `manifest.json`), the band cut list per row
//! (`NAME-bands.csv`), the FOLD of its nets and of the assembled sheet and its stable states, its
//! assembly guide (`NAME-assembly.pdf`) and its viewer page. The states in the FOLD, the guide
//! and the viewer are the sheet's as built: its strings at the anchor holes and of whole strands.

use super::build::{BuildOptions, Format, cut_files};
use crate::Error;
use crate::design::Design;
use crate::design::FabricationSpec;
use crate::export::guide::{SheetGuideInput, write_sheet_guide};
use crate::export::{
    OutputFile, OutputKind, PlacedPiece, rest_fold_angles, write_net_fold, write_output, write_sheet_fold,
};
use crate::layers::{
    Material, Piece, PieceLine, Sheet, SheetBase, SheetLayers, layout, piece_lines, sheet_anchors, sheet_as_built,
    sheet_bands, sheet_base, sheet_bom_csv, sheet_layers,
};
use crate::mechanics::SheetModel;
use crate::pattern::{MorphCell, Tessellation};
use std::io::Write;
use std::path::PathBuf;

/// Builds `design`'s sheet into its output folder: its base sheets in the cut formats, then
/// `NAME-sheet.fold` and `NAME-viewer.html`, as the formats ask.
pub fn build_sheet(design: &Design, options: &BuildOptions, out: &mut dyn Write) -> Result<PathBuf, Error> {
    let sheet = design.tessellation();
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
    let anchors = sheet_anchors(design)?;
    let built_model = sheet_as_built(design, &model, &anchors);
    let built = built_model.analyze();
    if built.states.len() < 2 && !options.force {
        return Err(Error::NotBistable(
            "as built, its strings at the anchor holes and of whole strands, the sheet has a single stable state (see `morphcut check`); nothing written. Use --force to write the file anyway".into(),
        ));
    }
    let cutting = options.formats.iter().any(|f| matches!(f, Format::Svg | Format::Dxf | Format::Pdf));
    let folding = options.formats.contains(&Format::Fold);
    let pattern = Tessellation::sheet(sheet.rows, sheet.columns);
    let base = if cutting || folding { Some(sheet_base(design)?) } else { None };
    let mut files = Vec::new();
    let mut cut_summary = String::new();
    // The layers cut, for the viewer page.
    let mut cut_layers = None;
    if let Some(base) = base.as_ref().filter(|_| cutting) {
        let cell = MorphCell::of(design.pattern());
        let layers = sheet_layers(&cell, &pattern, design.fabrication(), &base.anchors)?;
        let pieces: Vec<Piece> = base.pieces.iter().chain(&layers.pieces).cloned().collect();
        let sheets = layout(&pieces, design.fabrication())?;
        // Each cut sheet's manifest entry lists the pieces on it.
        let lines = piece_lines(&sheets, true);
        files.extend(cut_files(design, &sheets, options).into_iter().map(|mut file| {
            let on_it = |line: &&PieceLine| Some(line.sheet) == file.sheet && line.material == file.layer;
            file.pieces = lines.iter().filter(on_it).map(PlacedPiece::from).collect();
            file
        }));
        let bands = sheet_bands(design, &base.anchors)?;
        let bill = sheet_bom_csv(&sheets, design.fabrication(), &bands, &lines);
        files.push(OutputFile::new(format!("{}-bom.csv", design.name()), "csv", "bom", bill.into_bytes()));
        let cut_list = bands.to_csv().into_bytes();
        files.push(OutputFile::new(format!("{}-bands.csv", design.name()), "csv", "bands", cut_list));
        if options.formats.contains(&Format::Pdf) {
            let input = SheetGuideInput {
                design,
                model: &model,
                analysis: &analysis,
                as_built: &built,
                pattern: &pattern,
                base,
                layers: &layers,
                bands: &bands,
                sheets: &sheets,
                files: &files,
            };
            let bytes = write_sheet_guide(&input, options.paper);
            files.push(OutputFile::new(format!("{}-assembly.pdf", design.name()), "pdf", "guide", bytes));
        }
        cut_summary = cut_report(base, &layers, &sheets, design.fabrication());
        cut_layers = Some(layers);
    }
    if let Some(base) = base.as_ref().filter(|_| folding) {
        // The stable states as built, as the guide and the viewer number them.
        let bytes = write_sheet_fold(design.name(), &built_model, &built);
        files.push(OutputFile::new(format!("{}-sheet.fold", design.name()), "fold", "sheet", bytes));
        let angles = rest_fold_angles(&model, &pattern);
        let bytes = write_net_fold(design.name(), &pattern, &base.net, &angles);
        files.push(OutputFile::new(format!("{}-nets.fold", design.name()), "fold", "nets", bytes));
    }
    if options.formats.contains(&Format::Html) {
        let name = format!("{}-viewer.html", design.name());
        // The layers cut above, or cut here for the page alone.
        let layers = match cut_layers {
            Some(layers) => Ok(layers),
            None => sheet_layers(&MorphCell::of(design.pattern()), &pattern, design.fabrication(), &anchors),
        };
        let cut = (Ok(&anchors), layers.as_ref());
        files.push(super::view::sheet_viewer_file(
            design,
            (&model, &analysis),
            Some((&built_model, &built)),
            cut,
            &name,
        )?);
    }
    let dir = options.out.clone().unwrap_or_else(|| PathBuf::from("morphcut-out").join(design.name()));
    write_output(&dir, OutputKind::Build, design.name(), &files)?;
    let summary = format!(
        "morphcut build: {} ({} rows x {} columns)\n  {} stable states in the rigid model, {} as built\n{cut_summary}{}",
        design.name(),
        sheet.rows,
        sheet.columns,
        analysis.states.len(),
        built.states.len(),
        super::build::written(&files, &dir)
    );
    out.write_all(summary.as_bytes()).map_err(|source| Error::Io { path: "<stdout>".into(), source })?;
    Ok(dir)
}

/// What the laser sheets' area says of a net of `pieces`: no net can have fewer than `bound`,
/// the panels' area over one sheet's. A bound of one says nothing a maker can use.
fn area_bound(pieces: usize, bound: usize) -> String {
    match bound {
        0 | 1 => String::new(),
        bound if bound == pieces => " (the fewest the laser sheets' area allows)".to_string(),
        bound => format!(" (the laser sheets' area allows no fewer than {bound})"),
    }
}

/// What the layers came to: base pieces against the bound, seams, laser sheets and material use,
/// and the covers' stand-offs where the clearance sets them.
fn cut_report(base: &SheetBase, layers: &SheetLayers, sheets: &[Sheet], fab: &FabricationSpec) -> String {
    let base_sheets: Vec<&Sheet> = sheets.iter().filter(|s| s.material == Material::Base).collect();
    let piece_area: f64 = base_sheets.iter().flat_map(|s| &s.pieces).map(Piece::area).sum();
    let sheet_area: f64 = base_sheets.iter().map(|s| s.size[0] * s.size[1]).sum();
    let mut text = format!(
        "  base: {} piece{}{}, {} seams with tabs, on {} sheet{} ({:.0} % of the material used)\n",
        base.net.pieces.len(),
        if base.net.pieces.len() == 1 { "" } else { "s" },
        area_bound(base.net.pieces.len(), base.bounds.pieces),
        base.net.seams.len(),
        base_sheets.len(),
        if base_sheets.len() == 1 { "" } else { "s" },
        100.0 * piece_area / sheet_area
    );
    // A net's seams are its creases less the panels' tree joints: a piece more is a seam more.
    if let Some(passed_over) = base.passed_over {
        let more = match base.net.pieces.len().saturating_sub(passed_over.pieces) {
            0 => "as many pieces and seams".to_string(),
            1 => "1 piece and 1 seam more".to_string(),
            more => format!("{more} pieces and {more} seams more"),
        };
        text += &format!(
            "  base: the net of fewest pieces, {}, would take {} sheets; this one has {more}\n",
            passed_over.pieces, passed_over.sheets
        );
    }
    for standoff in layers.standoffs.iter().filter(|s| s.set_by_clearance) {
        let place = if standoff.within { "the cells' own" } else { "the creases between cells parallel to" };
        text += &format!(
            "  covers: {:.2} mm back from {place} {} creases, which close their side to {:.1} deg at L = {:.2} mm, to keep min_clearance = {} mm\n",
            standoff.standoff,
            standoff.crease.name(),
            standoff.opening.to_degrees(),
            standoff.length,
            fab.min_clearance
        );
    }
    for note in base.notes.iter().chain(&layers.notes) {
        text += &format!("  note: {note}\n");
    }
    text
}

#[cfg(test)]
mod tests {
    use super::area_bound;

    #[test]
    fn the_area_bound_is_reported_only_where_it_bounds_more_than_one_piece() {
        assert_eq!(area_bound(3, 1), "", "every net has a piece");
        assert_eq!(area_bound(3, 3), " (the fewest the laser sheets' area allows)");
        assert_eq!(area_bound(23, 3), " (the laser sheets' area allows no fewer than 3)");
    }
}
