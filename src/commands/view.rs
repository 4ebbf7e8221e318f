//! `morphcut view`, and `build`'s `NAME-viewer.html`: the page that turns the cell or sheet in
//! 3D along its folding path (see [`crate::export::viewer`]).

use super::assess::{Assessment, assess};
use super::panel_contacts::PanelContacts;
use crate::Error;
use crate::design::Design;
use crate::design::{Effect, Loading};
use crate::export::viewer::{
    CellViewInput, SheetBuilt, SimulationViewInput, ViewerScene, cell_scene, sheet_scene, simulation_scene,
    write_viewer,
};
use crate::export::{OutputFile, OutputKind, write_output};
use crate::layers::{AnchorPlan, AsBuilt, FabricationError, SheetLayers, sheet_anchors, sheet_as_built, sheet_layers};
use crate::mechanics::{AnalysisSettings, EnergyModel, SheetAnalysis, SheetModel, Stability};
use crate::pattern::Tessellation;
use crate::simulation::{SimulationRun, SimulationSpec};
use std::path::Path;

/// The page of the cell as built, analysed as `built_check`, with the build's `verdicts` beside it.
pub(super) fn cell_viewer_file(
    design: &Design,
    as_built: &AsBuilt,
    built_check: &Stability,
    verdicts: &str,
    name: &str,
) -> Result<OutputFile, Error> {
    let scene = cell_scene(&CellViewInput {
        title: format!("{}: Morph origami-string cell, as built", design.name()),
        summary: verdicts.lines().skip(1).map(|line| line.trim().to_string()).collect(),
        model: &as_built.model,
        stability: built_check,
        fabrication: Some(&as_built.fabrication),
        fab: design.fabrication(),
    });
    viewer_file(&scene, name)
}

/// The page of the cell as designed, where it cannot be cut (`why`): its panels bare and its
/// strings between the far corners, as the paper's model has them, analysed as `designed`.
fn designed_cell_viewer_file(
    design: &Design,
    designed: &Stability,
    why: &FabricationError,
    name: &str,
) -> Result<OutputFile, Error> {
    let model = EnergyModel::of(design);
    let scene = cell_scene(&CellViewInput {
        title: format!("{}: Morph origami-string cell, as designed", design.name()),
        summary: vec![
            format!("corner-anchored model: {}", super::build::snap_verdict(designed)),
            format!("panels drawn bare and strings between the far corners: the cell cannot be cut ({why})"),
        ],
        model: &model,
        stability: designed,
        fabrication: None,
        fab: design.fabrication(),
    });
    viewer_file(&scene, name)
}

/// The page of a sheet in the rigid model as built (`as_built`: its model and analysis, the
/// strings at the anchor holes and of whole strands), or as designed where the holes cannot be
/// cut, with the sheet's anchor holes and layers as `build` cuts them (`cut`), or why they
/// cannot be. `designed` is the analysis of the design's `model`.
pub(super) fn sheet_viewer_file(
    design: &Design,
    (model, designed): (&SheetModel, &SheetAnalysis),
    as_built: Option<(&SheetModel, &SheetAnalysis)>,
    (anchors, layers): (Result<&AnchorPlan, &FabricationError>, Result<&SheetLayers, &FabricationError>),
    name: &str,
) -> Result<OutputFile, Error> {
    let [rows, columns] = model.shape();
    // The covers and decorative paper as `build` cuts them; the panels bare where it cannot.
    let fab = design.fabrication();
    let locked = "rows are mode-locked: each row is expanded or reverted, and a row changes branch only where the whole sheet passes W1";
    let mut summary = vec![match as_built {
        Some((_, built)) => format!(
            "{} stable states in the rigid model as built, the strings at the anchor holes and of whole strands; {} as designed ({locked})",
            built.states.len(),
            designed.states.len()
        ),
        None => format!("{} stable states in the rigid model as designed ({locked})", designed.states.len()),
    }];
    let (shown_model, analysis) = as_built.unwrap_or((model, designed));
    if let Some(k) = analysis.least_energy {
        summary.push(format!("least energy: state {} at {:.4} N*mm", k + 1, analysis.states[k].energy));
    }
    match &layers {
        Ok(_) => summary.push("covers (outer face) and decorative paper (inner face) as build cuts them".into()),
        Err(err) => summary.push(format!("panels drawn bare: the covers and decorative paper cannot be cut ({err})")),
    }
    match &anchors {
        Ok(_) => summary.push("strings through the anchor holes as build cuts them".into()),
        Err(err) => summary.push(format!("strings drawn between the far corners: the holes cannot be cut ({err})")),
    }
    let title = format!("{}: {rows} x {columns} Morph origami-string sheet", design.name());
    let built = SheetBuilt { anchors: anchors.ok(), layers: layers.ok().map(|layers| (layers, fab)) };
    let scene = sheet_scene(title, summary, shown_model, analysis, built);
    viewer_file(&scene, name)
}

/// The page of a simulation `run` of `scene`, with where its panels meet (`contacts`): creases
/// folded flat, and panels that share no crease passing through each other.
pub(super) fn simulation_viewer_file(
    design: &Design,
    scene: &SimulationSpec,
    run: &SimulationRun,
    contacts: &PanelContacts,
    name: &str,
) -> Result<OutputFile, Error> {
    let strings = scene.has(Effect::Strings).then(|| {
        let model = SheetModel::of(design);
        run.mesh.pattern.strings.iter().map(|segment| model.row_strings(segment.cell[0]).rest_length).collect()
    });
    let effects: Vec<&str> = scene.effects.iter().map(|effect| effect.name()).collect();
    let [from, to] = scene.lengths;
    let loading = match scene.loading {
        Loading::Displacement => format!("L from {from:.3} mm to {to:.3} mm in {} increments", scene.increments),
        Loading::Force => format!("a force along L from {from:.3} mm to {to:.3} mm, {} states", run.increments.len()),
    };
    let mut summary = vec![format!("effects: {}", effects.join(", ")), format!("loading: {loading}")];
    for snap in &run.dead_load_snaps {
        let landed = match &snap.landing {
            Some(landing) => format!("lands at L = {:.3} mm", landing.length),
            None => "finds no landing".to_string(),
        };
        summary.push(format!(
            "dead weight of {:.4} N: snaps from L = {:.3} mm and {landed}",
            snap.force.abs(),
            snap.from
        ));
    }
    let minima: Vec<String> = run.energy_minima().iter().map(|l| format!("{l:.3}")).collect();
    summary.push(format!("energy minima at L = {} mm", minima.join(", ")));
    let folded_flat = &contacts.folded_flat;
    if let Some(first) = folded_flat.iter().position(|&count| count > 0) {
        summary.push(format!(
            "creases folded flat, panels on each other: at {} increments, from L = {:.3} mm (the simulation's CSV counts them)",
            folded_flat.iter().filter(|&&count| count > 0).count(),
            run.increments[first].length
        ));
    }
    let crossings = &contacts.crossings;
    if let Some(first) = crossings.iter().position(|&count| count > 0) {
        summary.push(format!(
            "WARNING: panels that share no crease pass through each other at {} increments, from L = {:.3} mm, first {}: \
             the model has no contact between them, so those states are not physical (the simulation's CSV counts them)",
            crossings.iter().filter(|&&count| count > 0).count(),
            run.increments[first].length,
            contacts.first_crossing_named(&run.mesh.pattern)
        ));
    }
    let page = simulation_scene(&SimulationViewInput {
        title: format!("{}: {}", design.name(), run.kind.describe()),
        summary,
        run,
        effects: &scene.effects,
        string_rest_lengths: strings,
        first_crossing: crossings.iter().position(|&count| count > 0),
    });
    viewer_file(&page, name)
}

fn viewer_file(scene: &ViewerScene, name: &str) -> Result<OutputFile, Error> {
    if !scene.is_finite() {
        return Err(Error::Output("the viewer's data has a non-finite number; nothing written".into()));
    }
    Ok(OutputFile::new(name, "html", "viewer", write_viewer(scene)))
}

/// The plain file name of a viewer page at `path`, or why it cannot be one.
fn page_name(path: &Path) -> Result<&str, Error> {
    if path.extension().and_then(|e| e.to_str()) != Some("html") {
        return Err(Error::Usage(format!(
            "--out {}: the viewer is a web page; give a file ending in .html",
            path.display()
        )));
    }
    super::out_file_name(path)
}

/// Writes `file` to `path`'s folder, replacing only a page morphcut wrote there.
fn write_page(design: &Design, path: &Path, file: OutputFile, out: &mut dyn std::io::Write) -> Result<(), Error> {
    let dir = path.parent().unwrap_or(Path::new(""));
    write_output(dir, OutputKind::View, design.name(), &[file])?;
    writeln!(out, "wrote {}", path.display()).map_err(|source| Error::Io { path: "<stdout>".into(), source })
}

/// Runs `scene` on `design` and writes its viewer page alone to `path` (`.html`).
pub fn view_simulation(
    design: &Design,
    scene: &SimulationSpec,
    path: &Path,
    out: &mut dyn std::io::Write,
) -> Result<(), Error> {
    let name = page_name(path)?;
    let run = crate::simulation::simulate(design, scene, &mut crate::simulation::unwatched)?;
    let contacts = PanelContacts::of(&run, scene);
    write_page(design, path, simulation_viewer_file(design, scene, &run, &contacts, name)?, out)
}

/// Writes the viewer page of `design` alone to `path` (`.html`).
pub fn view(
    design: &Design,
    path: &Path,
    settings: &AnalysisSettings,
    out: &mut dyn std::io::Write,
) -> Result<(), Error> {
    let name = page_name(path)?;
    let file = if design.tessellation().is_sheet() {
        let model = SheetModel::of(design);
        let analysis = model.analyze();
        // As built where the anchor holes can be cut; the page says why not where they cannot.
        let anchors = sheet_anchors(design);
        let [rows, columns] = model.shape();
        let pattern = Tessellation::sheet(rows, columns);
        let layers = anchors
            .as_ref()
            .map_err(Clone::clone)
            .and_then(|anchors| sheet_layers(model.cell(), &pattern, design.fabrication(), anchors));
        let built_model = anchors.as_ref().ok().map(|anchors| sheet_as_built(design, &model, anchors));
        let built = built_model.as_ref().map(SheetModel::analyze);
        let as_built = built_model.as_ref().zip(built.as_ref());
        sheet_viewer_file(design, (&model, &analysis), as_built, (anchors.as_ref(), layers.as_ref()), name)?
    } else {
        let Assessment { stability, built, .. } = assess(design, settings);
        match built {
            Ok((as_built, built_check)) => {
                let verdicts = super::build::verdicts(design, &stability, &built_check, &as_built);
                cell_viewer_file(design, &as_built, &built_check, &verdicts, name)?
            }
            // A cell that cannot be cut can still be turned as designed; the page says why.
            Err(Error::Fabrication(why)) => {
                writeln!(out, "note: the page shows the cell as designed, its panels bare: it cannot be cut ({why})")
                    .map_err(|source| Error::Io { path: "<stdout>".into(), source })?;
                designed_cell_viewer_file(design, &stability, &why, name)?
            }
            Err(err) => return Err(err),
        }
    };
    write_page(design, path, file, out)
}
