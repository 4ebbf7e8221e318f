//! `morphcut simulate`: runs a scene and writes the energy, each effect's share, the reaction
//! force (CSV), the curves over the analytical ones (SVG) and FOLD frames of the deformed cell.

use super::panel_contacts::PanelContacts;
use crate::Error;
use crate::design::{Design, Effect, Loading, SimulationOutput};
use crate::export::mesh_view::plot_frames;
use crate::export::simulation_plot::{LoadCurve, ShareCurve, load_curves_svg};
use crate::export::{OutputFile, OutputKind, write_output, write_simulation_fold, write_snap_fold};
use crate::mechanics::SheetModel;
use crate::pattern::{CreasePlace, fold_angle, sheet_positions};
use crate::simulation::SimulationSpec;
use crate::simulation::{DeadLoadSnap, Jump, MAX_ARC_STEPS_PER_INCREMENT, MAX_STEPS_PER_NOMINAL, PathEnd, Snap};
use crate::simulation::{LeadIn, ModelKind, RigidModel, RowBranch, SimulationRun, Watch, simulate as run_scene};
use crate::units::rad_to_deg;
use std::path::Path;

/// The analytical (rigid) energy and force at each increment's L, for the same effects: the
/// run itself when the rigid model answered it. On a sheet, the rigid sheet in the pattern of
/// the rows' branches, at the t of that length nearest the cells' own (read from their
/// creases Y); `None` where a row's cells are not all on one branch, and everywhere when the
/// scene's effects are not the rigid sheet's (fold hinges and strings, with the panels' and the
/// covers' stops).
pub fn rigid_reference(design: &Design, scene: &SimulationSpec, run: &SimulationRun) -> Vec<Option<(f64, f64)>> {
    if run.kind == ModelKind::Rigid {
        return run.increments.iter().map(|step| Some((step.energy(), step.force))).collect();
    }
    if design.tessellation().is_sheet() {
        return sheet_reference(design, scene, run);
    }
    let rigid = RigidModel::new(design, scene);
    run.increments
        .iter()
        .map(|step| {
            let (energies, force) = rigid.state(step.length);
            Some((energies.total(), force))
        })
        .collect()
}

/// See [`rigid_reference`]. With `cover_contact`, the rigid state where its covers keep apart
/// across every crease, its stops unloaded (as `build` stands them back to keep along the path).
fn sheet_reference(design: &Design, scene: &SimulationSpec, run: &SimulationRun) -> Vec<Option<(f64, f64)>> {
    let rigid_effects = scene.effects.iter().all(|effect| {
        effect.is_panel_compliance() || matches!(effect, Effect::FoldHinges | Effect::Strings | Effect::CoverContact)
    });
    if !(rigid_effects && scene.has(Effect::FoldHinges) && scene.has(Effect::Strings)) {
        return vec![None; run.increments.len()];
    }
    let model = SheetModel::of(design);
    let cell = model.cell();
    let pattern = &run.mesh.pattern;
    let covers_apart = |signs: &[f64], t: f64| {
        if scene.cover_sections.is_empty() {
            return true;
        }
        let rows: Vec<_> = signs.iter().map(|&sign| cell.at(sign * t)).collect();
        let (x, _) = sheet_positions(cell, pattern, &rows, signs);
        pattern.creases.iter().zip(&scene.cover_sections).all(|(edge, section)| {
            let [i, j, k, l] = pattern.hinge(edge).map(|vertex| x[vertex].coords);
            section.gap(fold_angle(&i, &j, &k, &l).angle) >= 0.0
        })
    };
    run.increments
        .iter()
        .map(|step| {
            let signs: Vec<f64> = run
                .row_branches(step)
                .into_iter()
                .map(|branch| match branch {
                    RowBranch::Expanded => Some(1.0),
                    RowBranch::Reverted => Some(-1.0),
                    RowBranch::Parted { .. } => None,
                })
                .collect::<Option<_>>()?;
            let cells: Vec<f64> = run
                .mesh
                .y_dihedrals(&step.positions)
                .into_iter()
                .filter_map(|dihedral| cell.s_at_y_dihedral(dihedral))
                .map(f64::abs)
                .collect();
            let near = cells.iter().sum::<f64>() / cells.len().max(1) as f64;
            let t = model.t_at_length(&signs, step.length, near)?;
            let (energy, slope) = model.energy(&signs, t);
            let force = slope / model.length(&signs, t).1;
            (energy.is_finite() && force.is_finite() && covers_apart(&signs, t)).then_some((energy, force))
        })
        .collect()
}

/// The largest deviation of the run from `reference` where it has one, relative to the
/// reference's largest magnitude: (energy, force). Where that magnitude is zero (a scene of
/// panel effects only, which the rigid model holds at no energy), see [`absolute_deviation`].
pub fn deviation(run: &SimulationRun, reference: &[Option<(f64, f64)>]) -> (f64, f64) {
    let [(du, u_scale), (df, f_scale)] = absolute_deviation(run, reference);
    (du / u_scale, df / f_scale)
}

/// The largest deviation of the run's energy (N·mm) and force (N) from `reference` where it has
/// one, each with the reference's largest magnitude.
fn absolute_deviation(run: &SimulationRun, reference: &[Option<(f64, f64)>]) -> [(f64, f64); 2] {
    let known = || run.increments.iter().zip(reference).filter_map(|(step, r)| Some((step, (*r)?)));
    let (u_scale, f_scale) = known().fold((0.0f64, 0.0f64), |(u, f), (_, r)| (u.max(r.0.abs()), f.max(r.1.abs())));
    let (du, df) = known().fold((0.0f64, 0.0f64), |(du, df), (step, r)| {
        (du.max((step.energy() - r.0).abs()), df.max((step.force - r.1).abs()))
    });
    [(du, u_scale), (df, f_scale)]
}

/// A CSV number in scientific notation, 9 decimals; zero without a sign (a negative zero would
/// write `-0.000000000e0`, a push where there is none).
fn sci(value: f64) -> String {
    format!("{:.9e}", value + 0.0)
}

/// One row per increment, with how many creases are folded flat there and how many pairs of
/// panel triangles cross (`contacts`); a sheet's adds, per row (row 1 first, as the pieces
/// number them), how many of its cells are reverted. A rigid reference the sheet has not (a row
/// parted) is left empty.
fn csv(
    scene: &SimulationSpec,
    run: &SimulationRun,
    reference: &[Option<(f64, f64)>],
    contacts: &PanelContacts,
) -> String {
    let [rows, columns] = run.mesh.pattern.shape;
    let sheet = rows * columns > 1;
    let mut out = String::from("increment,L_mm,energy_Nmm");
    for effect in &scene.effects {
        out += &format!(",{}_Nmm", effect.name());
    }
    out += ",force_N,stable,jumps,rigid_energy_Nmm,rigid_force_N,creases_folded_flat,panel_crossings";
    if sheet {
        (1..=rows).for_each(|row| out += &format!(",row{row}_reverted_cells"));
    }
    out += "\n";
    let each_contact = contacts.folded_flat.iter().zip(&contacts.crossings);
    for (n, ((step, reference), (flat, crossings))) in
        run.increments.iter().zip(reference).zip(each_contact).enumerate()
    {
        out += &format!("{n},{:.9},{}", step.length, sci(step.energy()));
        for &effect in &scene.effects {
            out += &format!(",{}", sci(step.energies[effect]));
        }
        out += &format!(",{},{},{}", sci(step.force), u8::from(step.stable), step.jumps.len());
        out += &match reference {
            Some((u, f)) => format!(",{},{}", sci(*u), sci(*f)),
            None => ",,".to_string(),
        };
        out += &format!(",{flat},{crossings}");
        if sheet {
            for cells in step.reverted.chunks(columns) {
                out += &format!(",{}", cells.iter().filter(|&&reverted| reverted).count());
            }
        }
        out += "\n";
    }
    out
}

/// One row per jump, in the loading's order: the increment it happened in, its length, and the
/// energy and reaction force just before and just after it.
fn jumps_csv(run: &SimulationRun) -> String {
    let mut out = String::from("increment,L_mm,energy_before_Nmm,energy_after_Nmm,force_before_N,force_after_N\n");
    for (n, step) in run.increments.iter().enumerate() {
        for jump in &step.jumps {
            out += &format!(
                "{n},{:.9},{},{},{},{}\n",
                jump.length,
                sci(jump.energy_before),
                sci(jump.energy_after),
                sci(jump.force_before),
                sci(jump.force_after)
            );
        }
    }
    out
}

/// One row per snap under a dead weight, in the loading's order: the length it snaps from and
/// lands at, the weight's force, the energy before and after, and the increment it lands in
/// (empty for a cell's landing, which lies off its traced path, or where none was found).
fn dead_load_csv(run: &SimulationRun) -> String {
    let mut out = String::from("from_L_mm,to_L_mm,force_N,energy_before_Nmm,energy_after_Nmm,landing_increment\n");
    for snap in &run.dead_load_snaps {
        let released = run.increments.iter().find(|step| step.length == snap.from);
        let before = released.map_or(String::new(), |step| sci(step.energy()));
        let (to, after, increment) = match &snap.landing {
            Some(landing) => {
                let increment = run.increments.iter().position(|step| step == landing);
                (
                    format!("{:.9}", landing.length),
                    sci(landing.energy()),
                    increment.map_or(String::new(), |n| n.to_string()),
                )
            }
            None => (String::new(), String::new(), String::new()),
        };
        out += &format!("{:.9},{to},{},{before},{after},{increment}\n", snap.from, sci(snap.force));
    }
    out
}

/// The snap's samples: time, L, and the energy balance's terms.
fn snap_csv(snap: &Snap) -> String {
    let mut out = String::from("time_s,L_mm,kinetic_Nmm,potential_Nmm,dissipated_Nmm,balance_Nmm\n");
    for s in &snap.samples {
        out += &format!(
            "{},{:.9},{},{},{},{}\n",
            sci(s.time),
            s.length,
            sci(s.kinetic),
            sci(s.potential),
            sci(s.dissipated),
            sci(s.balance())
        );
    }
    out
}

/// Runs `scene` on `design`, telling `watch` of each increment (when it says stop, the run ends
/// before anything is written), then writes its outputs into `dir` and a summary to `out`.
pub fn simulate(
    design: &Design,
    scene: &SimulationSpec,
    dir: &Path,
    watch: Watch,
    out: &mut dyn std::io::Write,
) -> Result<SimulationRun, Error> {
    let start = std::time::Instant::now();
    let run = run_scene(design, scene, watch)?;
    let elapsed = start.elapsed();
    let reference = rigid_reference(design, scene, &run);
    let contacts = PanelContacts::of(&run, scene);

    let name = design.name();
    let mut files: Vec<OutputFile> = Vec::new();
    if scene.writes(SimulationOutput::Csv) {
        files.push(OutputFile::new(
            format!("{name}-simulation.csv"),
            "csv",
            "simulation",
            csv(scene, &run, &reference, &contacts).into_bytes(),
        ));
        let (jumps, text) = match scene.loading {
            Loading::Displacement => ("jumps", jumps_csv(&run)),
            Loading::Force => ("snaps", dead_load_csv(&run)),
        };
        files.push(OutputFile::new(format!("{name}-{jumps}.csv"), "csv", "simulation", text.into_bytes()));
    }
    if scene.writes(SimulationOutput::Plot) {
        let mut curves = vec![LoadCurve {
            label: "analytical (rigid panels)".into(),
            points: run
                .increments
                .iter()
                .zip(&reference)
                .filter_map(|(s, r)| r.map(|r| (s.length, r.0, r.1)))
                .collect(),
            reference: true,
        }];
        if run.kind != ModelKind::Rigid {
            curves.push(LoadCurve {
                label: format!("bar-and-hinge, K_b/K_f = {}", scene.bending_ratio),
                points: run.load_points(),
                reference: false,
            });
        }
        let shares: Vec<ShareCurve> = scene
            .effects
            .iter()
            .map(|&effect| ShareCurve {
                label: effect.name().into(),
                points: run.increments.iter().map(|s| (s.length, s.energies[effect])).collect(),
            })
            .collect();
        let title = format!("{name}: energy and force along L");
        let axis = if design.tessellation().is_sheet() { "sheet length (mm)" } else { "cell length L (mm)" };
        let svg = load_curves_svg(&title, &curves, &shares, axis, &plot_frames(&run)).map_err(Error::Output)?;
        files.push(OutputFile::new(format!("{name}-simulation.svg"), "svg", "simulation", svg.into_bytes()));
    }
    if scene.writes(SimulationOutput::Fold) {
        files.push(OutputFile::new(
            format!("{name}-simulation.fold"),
            "fold",
            "simulation",
            write_simulation_fold(name, &run),
        ));
    }
    if let Some(snap) = &run.snap {
        files.push(OutputFile::new(format!("{name}-snap.csv"), "csv", "simulation", snap_csv(snap).into_bytes()));
        files.push(OutputFile::new(
            format!("{name}-snap.fold"),
            "fold",
            "simulation",
            write_snap_fold(name, &run.mesh, snap),
        ));
    }
    if scene.writes(SimulationOutput::Viewer) {
        let page = format!("{name}-simulation-viewer.html");
        files.push(super::view::simulation_viewer_file(design, scene, &run, &contacts, &page)?);
    }
    write_output(dir, OutputKind::Simulate, name, &files)?;
    out.write_all(summary(scene, &run, &reference, &contacts, elapsed, dir, &files).as_bytes())
        .map_err(|source| Error::Io { path: "<stdout>".into(), source })?;
    Ok(run)
}

fn summary(
    scene: &SimulationSpec,
    run: &SimulationRun,
    reference: &[Option<(f64, f64)>],
    contacts: &PanelContacts,
    elapsed: std::time::Duration,
    dir: &Path,
    files: &[OutputFile],
) -> String {
    let effects: Vec<&str> = scene.effects.iter().map(|e| e.name()).collect();
    let mut text = format!("morphcut simulate: {}\n  effects: {}\n", run.kind.describe(), effects.join(", "));
    let [from, to] = scene.lengths;
    let control = match scene.loading {
        Loading::Displacement => {
            let steps = scene.steps_per_increment();
            let split = if steps > 1 && run.kind != ModelKind::Rigid {
                format!(" (each followed in {steps} steps of at most {:.3} mm)", scene.longest_step)
            } else {
                String::new()
            };
            format!("L from {from:.3} mm to {to:.3} mm in {} increments{split}", scene.increments)
        }
        Loading::Force => format!(
            "a force along L from {from:.3} mm to {to:.3} mm, arc-length steps of up to {:.3} mm ({} steps)",
            (to - from).abs() / scene.increments as f64,
            run.increments.len() - 1
        ),
    };
    text += &format!(
        "  loading: {control}, {} Newton iterations, {:.1} ms\n",
        run.newton_iterations,
        elapsed.as_secs_f64() * 1e3
    );
    let [rows, columns] = run.mesh.pattern.shape;
    let what = if rows * columns > 1 { "sheet" } else { "cell" };
    let last = run.increments.last().map_or(from, |step| step.length);
    match run.end {
        PathEnd::Reached => {}
        PathEnd::TurnedBack => {
            text += &format!("  end: the path turned back past the loading's start; it ends at L = {last:.3} mm\n")
        }
        PathEnd::NotLanded => {
            text += &format!(
                "  end: the loading ends at L = {last:.3} mm, where the {what} snaps and lands nowhere it can rest\n"
            )
        }
        PathEnd::StepsUsed { steps } => {
            text += &format!(
                "  end: the path ends at L = {last:.3} mm, short of the loading's end, its {steps} arc-length steps ({MAX_ARC_STEPS_PER_INCREMENT} an increment) used up\n"
            )
        }
    }
    if let LeadIn::SetDown { lost_at } = run.lead_in {
        text += &format!(
            "  start: driven from rest, the path was lost at L = {lost_at:.4} mm, where the {what} would snap on the way; it was \
             set down in its rigid shape at L = {from:.3} mm instead and settled there\n"
        );
    }
    let minima = run.energy_minima();
    let states: Vec<String> = minima.iter().map(|length| format!("L = {length:.3} mm")).collect();
    text += &format!(
        "  energy minima along the loading: {} ({})\n",
        if states.is_empty() { "none".to_string() } else { states.join(", ") },
        if minima.len() >= 2 { "bistable" } else { "not bistable along this loading" }
    );
    let unstable = run.increments.iter().filter(|s| !s.stable).count();
    if unstable > 0 {
        let held = match scene.loading {
            Loading::Displacement => "with L held",
            Loading::Force => "under the force",
        };
        text +=
            &format!("  {unstable} increments are unstable {held} (column `stable` = 0): a real {what} jumps there\n");
    }
    let one_cell = run.mesh.pattern.shape == [1, 1];
    if let Some(weight) = run.self_weight {
        let sag = match weight.sag {
            Some(sag) => {
                format!("at rest the {what} sags {sag:.4} mm under it (its largest node displacement)")
            }
            None => "rigid panels do not sag; it adds its potential to the energy".to_string(),
        };
        text += &format!("  gravity: the layers weigh {:.3} mN; {sag}\n", 1e3 * weight.weight);
    }
    for approach in &run.cover_approaches {
        let name = approach.crease.name();
        let crease = match approach.place {
            CreasePlace::Within if one_cell => name.to_string(),
            CreasePlace::Within => format!("the cells' own {name} creases"),
            CreasePlace::BetweenColumns | CreasePlace::BetweenRows => {
                format!("the creases between cells parallel to {name}")
            }
        };
        let stops = if one_cell { "the cell jams there" } else { "they stop each other" };
        text += &match approach.touches_at {
            None => format!(
                "  cover contact across {crease}: closest approach {:.6} mm at L = {:.4} mm\n",
                approach.clearance, approach.length
            ),
            Some(length) => format!(
                "  cover contact across {crease}: the covers touch at L = {length:.4} mm (interpolated between increments) and {stops}; \
                 past it they are pressed up to {:.6} mm into each other\n",
                -approach.clearance
            ),
        };
    }
    for point in &run.limit_points {
        let pressed = if point.force < 0.0 { "push" } else { "pull" };
        let lands = match point.lands_at {
            Some(length) => format!("the {what} jumps to L = {length:.3} mm, where the path carries the same force"),
            None => format!("no state along the loading carries that force: the {what} jumps beyond it"),
        };
        text += &format!(
            "  limit point: a {pressed} of {:.4} N at L = {:.3} mm; {lands}\n",
            point.force.abs(),
            point.length
        );
    }
    for snap in &run.dead_load_snaps {
        text += &dead_load_summary(run, snap, what);
    }
    if let Some(snap) = &run.snap {
        text += &snap_summary(run, snap, what);
    } else if scene.dynamics.is_some() {
        text += "  snap: the loading passes no limit point, so there is no snap to release\n";
    }
    for (n, step) in run.increments.iter().enumerate() {
        for &Jump { length, energy_before, energy_after, force_before, force_after } in &step.jumps {
            text += &format!(
                "  the {what} jumps in increment {n}, at L = {length:.3} mm: its branch ends or turns unstable; energy {energy_before:.4} -> {energy_after:.4} N*mm, force {force_before:.4} -> {force_after:.4} N\n"
            );
        }
    }
    if rows * columns > 1 {
        text += &rows_summary(run);
    }
    text += &folded_flat_summary(scene, run, &contacts.folded_flat);
    text += &crossings_summary(run, contacts);
    // The states a jump leaves and lands on are held too, between the increments' ends: the
    // energy just before a snap is often the loading's highest.
    let jumps = run.increments.iter().flat_map(|step| &step.jumps);
    let states =
        run.increments.iter().map(|s| (s.energy(), s.force)).chain(
            jumps.flat_map(|jump| [(jump.energy_before, jump.force_before), (jump.energy_after, jump.force_after)]),
        );
    let (peak, f_min, f_max) = states.fold((f64::MIN, 0.0f64, 0.0f64), |(peak, low, high), (energy, force)| {
        (peak.max(energy), low.min(force), high.max(force))
    });
    text += &format!("  peak energy {peak:.4} N*mm; force from {f_min:.4} N to {f_max:.4} N\n");
    let compared = reference.iter().flatten().count();
    if run.kind != ModelKind::Rigid && compared == 0 {
        text += "  against the rigid model: no rigid state to compare; the rigid sheet has fold hinges and strings only (and covers kept apart), and a state only where each row's cells are on one branch\n";
    } else if run.kind != ModelKind::Rigid {
        let [energy, force] = absolute_deviation(run, reference);
        let at = if compared < reference.len() {
            format!(
                "; at the {compared} of {} increments the rigid sheet reaches in the rows' pattern",
                reference.len()
            )
        } else {
            String::new()
        };
        // Relative to the rigid model's largest magnitude, unless it has none (panel effects only).
        let within = |(deviation, scale): (f64, f64), unit: &str| {
            if scale > 0.0 {
                format!("{:.2} % (of its largest magnitude)", 100.0 * deviation / scale)
            } else {
                format!("{deviation:.4} {unit} (the rigid model's is zero throughout)")
            }
        };
        text += &format!(
            "  against the rigid model: energy within {}, force within {}{at}\n",
            within(energy, "N*mm"),
            within(force, "N")
        );
    }
    let names: Vec<&str> = files.iter().map(|file| file.name.as_str()).collect();
    text += &format!("wrote {} to {}\n", names.join(", "), dir.display());
    text
}

/// A sheet's lines of the summary: which rows change branch, where, and the force and energy
/// at the ends of the increment it happens in (each jump's own are on the jump's line).
/// Where the cell or sheet (`what`) pressed by a dead weight snaps and lands.
fn dead_load_summary(run: &SimulationRun, snap: &DeadLoadSnap, what: &str) -> String {
    let pressed = if snap.force < 0.0 { "pushed" } else { "pulled" };
    let held = format!(
        "{pressed} by a dead weight of {:.4} N, the {what} snaps from L = {:.3} mm",
        snap.force.abs(),
        snap.from
    );
    match &snap.landing {
        Some(landing) => {
            let rows = if run.mesh.pattern.shape == [1, 1] {
                String::new()
            } else {
                let branches: Vec<String> = run.row_branches(landing).iter().map(RowBranch::to_string).collect();
                format!(", rows {} (row 1 first)", branches.join(", "))
            };
            format!(
                "  dead weight: {held} and lands at L = {:.3} mm{rows}; energy {:.4} N*mm there (the potential with the force held, descended)\n",
                landing.length,
                landing.energy()
            )
        }
        None => match snap.past_flat {
            Some(reached) => format!(
                "  dead weight: {held}; the descent with the force held goes on to L = {reached:.3} mm, past where the {what} folds \
                 flat: the weight presses it through flat, where the model has no contact between panels\n"
            ),
            None => {
                format!("  dead weight: {held}; the descent with the force held found no stable state to land on\n")
            }
        },
    }
}

fn rows_summary(run: &SimulationRun) -> String {
    let snaps = run.row_snaps();
    let mut text = String::new();
    if snaps.is_empty() {
        text += "  rows: no row changes branch along the loading\n";
    }
    for snap in &snaps {
        let rows: Vec<String> = snap.rows.iter().map(|(row, branch)| format!("row {} {branch}", row + 1)).collect();
        text += &format!(
            "  rows: at increment {} (L = {:.3} mm) {}; from the increment before, the force goes from {:.4} N to {:.4} N, the energy from {:.4} to {:.4} N*mm\n",
            snap.increment,
            snap.length,
            rows.join(", "),
            snap.force[0],
            snap.force[1],
            snap.energy[0],
            snap.energy[1]
        );
    }
    if let Some(last) = run.increments.last() {
        let end: Vec<String> = run.row_branches(last).iter().map(RowBranch::to_string).collect();
        text += &format!("  rows at the end, row 1 first: {}\n", end.join(", "));
    }
    text
}

/// The summary's warning on states where panels that share no crease cross (`contacts`), if
/// any: nothing in the model keeps them apart, and no real sheet reaches them. It names the
/// panels that cross first, by their labels on the cut pieces.
fn crossings_summary(run: &SimulationRun, contacts: &PanelContacts) -> String {
    let crossings = &contacts.crossings;
    let Some(span) = counted_span(run, crossings) else { return String::new() };
    format!(
        "  WARNING: panels that share no crease pass through each other {span}, up to {} pairs of their triangles, \
         first {}: the model has no contact between them, so those states are not ones the real {} reaches (column \
         panel_crossings)\n",
        crossings.iter().max().copied().unwrap_or(0),
        contacts.first_crossing_named(&run.mesh.pattern),
        if run.mesh.pattern.shape == [1, 1] { "cell" } else { "sheet" }
    )
}

/// Where along `run` the per-increment `counts` are not zero: "at increment n (L = … mm)", or
/// "at k of the increments from n (L = … mm) to m (L = … mm)"; `None` where they all are.
fn counted_span(run: &SimulationRun, counts: &[usize]) -> Option<String> {
    let counted: Vec<usize> = counts.iter().enumerate().filter(|&(_, &count)| count > 0).map(|(n, _)| n).collect();
    let (&first, &last) = (counted.first()?, counted.last()?);
    let length = |n: usize| run.increments[n].length;
    Some(if first == last {
        format!("at increment {first} (L = {:.3} mm)", length(first))
    } else {
        format!(
            "at {} of the increments from {first} (L = {:.3} mm) to {last} (L = {:.3} mm)",
            counted.len(),
            length(first),
            length(last)
        )
    })
}

/// The summary's line on states with creases folded flat (`folded_flat`, per increment), if
/// any: their panels lie on each other, held apart by nothing the design sets.
fn folded_flat_summary(scene: &SimulationSpec, run: &SimulationRun, folded_flat: &[usize]) -> String {
    let Some(span) = counted_span(run, folded_flat) else { return String::new() };
    let most = folded_flat.iter().max().copied().unwrap_or(0);
    let held = if run.kind == ModelKind::Rigid {
        "the rigid model has no contact between panels, so nothing in it keeps them from passing through each other"
    } else if scene.has(Effect::FoldHinges) {
        "only the fold hinges' stiffening within the contact angle holds them apart, so those states rest on that \
         contact law, not on the design's stiffnesses"
    } else {
        "nothing in the scene holds them apart (the hinges' contact law comes with fold_hinges), so they may pass \
         through each other"
    };
    format!(
        "  creases folded flat: {span}, up to {most} of {} creases are within {:.2}° (contact_angle) of folding flat, \
         their panels on each other; {held} (column creases_folded_flat)\n",
        run.mesh.crease_hinges().count(),
        rad_to_deg(scene.contact_angle)
    )
}

/// The summary's lines on the snap in time of `run`'s cell or sheet (`what`).
fn snap_summary(run: &SimulationRun, snap: &Snap, what: &str) -> String {
    let pressed = if snap.force < 0.0 { "push" } else { "pull" };
    let sheet = run.mesh.pattern.shape != [1, 1];
    let mut text = format!(
        "  snap: released at L = {:.3} mm under a {pressed} of {:.4} N held constant; {} steps, {} Newton iterations\n",
        snap.released_at,
        snap.force.abs(),
        snap.steps,
        snap.newton_iterations
    );
    text += &match (snap.target, snap.reaches_target) {
        (Some(target), Some(time)) => {
            format!(
                "  snap: reaches L = {target:.3} mm, where the dead weight's descent lands, after {:.3} ms\n",
                1e3 * time
            )
        }
        (Some(target), None) => format!("  snap: does not reach L = {target:.3} mm within the simulated time\n"),
        (None, _) => "  snap: the dead weight's descent found no state to land on\n".to_string(),
    };
    if let Some((time, length)) = snap.turns {
        text += &format!(
            "  snap: the {what} travels from L = {:.3} mm to L = {length:.3} mm, where it first turns back, in {:.3} ms\n",
            snap.released_at,
            1e3 * time
        );
    }
    let end = snap.samples.last().expect("the release is sampled");
    text += &format!(
        "  snap: peak speed {:.4} m/s; dissipated {:.4} N*mm; at {:.3} ms L = {:.3} mm, kinetic {:.4e} N*mm; energy balance within {:.1e} N*mm, {:.1e} of the peak kinetic energy\n",
        1e-3 * snap.peak_speed,
        snap.dissipated(),
        1e3 * end.time,
        end.length,
        end.kinetic,
        snap.energy_imbalance,
        snap.energy_error()
    );
    if sheet {
        let reverted = run.mesh.reverted_cells(&end.positions);
        let rows = run.row_branches_of(&reverted).iter().map(RowBranch::to_string).collect::<Vec<_>>();
        text += &format!("  snap: at {:.3} ms the rows are {} (row 1 first)\n", 1e3 * end.time, rows.join(", "));
    }
    if let Some(time) = snap.stopped_at {
        text += &format!(
            "  snap: the time integration stopped at {:.3} ms, its steps down to {:.2e} s: a step would not converge even \
             when halved, or the steps used up {MAX_STEPS_PER_NOMINAL} times the nominal count; try a shorter time_step\n",
            1e3 * time,
            snap.smallest_step
        );
    }
    text
}
