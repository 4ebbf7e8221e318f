//! The `cover_contact` effect against the build's clearance check: the same closest approach on
//! the default design, and a cell with thick covers that jams where they touch instead of
//! folding through them.

use morphcut::design::{Design, Effect, SimulationTable};
use morphcut::layers::{clearance, fabricate};
use morphcut::pattern::{Crease, CreasePlace, MorphCell, fold_angle};
use morphcut::simulation::{CoverApproach, ModelKind, SimulationRun, SimulationSpec, simulate};

/// Agreement of the simulated closest approach with the clearance check (mm): the issue's.
const CLEARANCE_TOL_MM: f64 = 1e-6;
/// How far near-rigid panels (K_b/K_f = 10⁵) may take the covers inside the clearance the build
/// cut them for (mm).
const STIFF_SHEET_CLEARANCE_TOL_MM: f64 = 1e-3;

fn run(design: &Design, keys: &str) -> SimulationRun {
    let table: SimulationTable = toml::from_str(keys).expect("scene TOML");
    let scene = SimulationSpec::from_table(&table, design).expect("valid scene");
    simulate(design, &scene, &mut morphcut::simulation::unwatched).expect("the loading runs")
}

fn across(run: &SimulationRun, crease: Crease) -> CoverApproach {
    *run.cover_approaches.iter().find(|a| a.crease == crease).expect("every crease is reported")
}

fn thick_covers() -> Design {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/templates/prototype.toml")).unwrap();
    Design::from_toml(&format!("{text}\n[fabrication]\ncover_thickness = 1.0\n"), "thick").unwrap()
}

#[test]
fn on_the_default_design_the_closest_approach_is_the_clearance_check() {
    let design = Design::default_design();
    let cell = MorphCell::of(design.pattern());
    let check = clearance(&cell, &fabricate(&design).unwrap(), design.fabrication());
    let tightest = check.tightest();
    assert_eq!(tightest.crease, Crease::Y);
    assert!((tightest.clearance - 0.106).abs() < 5e-4, "today's figure: {}", tightest.clearance);
    let stiff = "panel_bending\", \"panel_stretching\", \"cover_contact\"]\nbending_ratio = 1e7\npanel_modulus = 1e8";
    for (keys, kind) in [
        ("effects = [\"fold_hinges\", \"strings\", \"cover_contact\"]".to_string(), ModelKind::Rigid),
        (format!("effects = [\"fold_hinges\", \"strings\", \"{stiff}"), ModelKind::BarAndHinge(Default::default())),
    ] {
        let run = run(&design, &keys);
        assert_eq!(run.kind, kind);
        for hinge in &check.hinges {
            let simulated = across(&run, hinge.crease);
            assert_eq!(simulated.touches_at, None, "{:?}", hinge.crease);
            assert!(
                (simulated.clearance - hinge.clearance).abs() <= CLEARANCE_TOL_MM,
                "{kind:?} across {}: {} mm against the check's {} mm",
                hinge.crease.name(),
                simulated.clearance,
                hinge.clearance
            );
        }
        assert!((across(&run, Crease::Y).length - tightest.length).abs() < 1e-9);
    }
}

#[test]
fn thick_covers_jam_the_cell_where_they_touch_instead_of_folding_through() {
    let design = thick_covers();
    let cell = MorphCell::of(design.pattern());
    let check = clearance(&cell, &fabricate(&design).unwrap(), design.fabrication());
    assert!(check.blocks_folding(), "1 mm covers touch across Y: {:?}", check.tightest());
    // Where the covers touch along the rigid path, to the root.
    let section = morphcut::layers::CoverSection::across(Crease::Y, &fabricate(&design).unwrap(), design.fabrication());
    let gap_at = |s: f64| section.gap(cell.at(s).dihedral[Crease::Y.index()]);
    let (mut expanded, mut jammed) = (cell.rest_s(), cell.reverted_s());
    assert!(gap_at(expanded) > 0.0 && gap_at(jammed) < 0.0);
    for _ in 0..100 {
        let middle = 0.5 * (expanded + jammed);
        if gap_at(middle) > 0.0 { expanded = middle } else { jammed = middle }
    }
    let touch_length = cell.at(expanded).length;

    let rigid = run(&design, "effects = [\"fold_hinges\", \"strings\", \"cover_contact\"]\nincrements = 400");
    let touches = across(&rigid, Crease::Y).touches_at.expect("the covers touch");
    // The report interpolates the gap linearly between increments: within a twentieth of one.
    let step = (rigid.increments[1].length - rigid.increments[0].length).abs();
    assert!((touches - touch_length).abs() < 0.05 * step, "touch at {touches} mm, the root at {touch_length} mm");
    // The rigid cell's new reverted state is the jam: a minimum of the energy at the touch.
    let minima = rigid.energy_minima();
    assert!(minima.iter().any(|&l| (l - touch_length).abs() < step), "{minima:?} near {touch_length}");

    // Compliant panels: without the stop the covers fold through each other; with it they are
    // held apart while the panels give way.
    let compliant = "\"panel_bending\", \"panel_stretching\"]\nbending_ratio = 100\nincrements = 120";
    let through = run(&design, &format!("effects = [\"fold_hinges\", \"strings\", {compliant}"));
    assert!(through.cover_approaches.is_empty(), "no stops, no report");
    let held = run(&design, &format!("effects = [\"fold_hinges\", \"strings\", \"cover_contact\", {compliant}"));
    let y = across(&held, Crease::Y);
    assert!(y.touches_at.is_some());
    assert!(y.clearance > -1e-3, "the stop holds the covers within a micrometre: {} mm", y.clearance);
    assert!(held.increments.iter().all(|s| s.energy().is_finite() && s.force.is_finite()));
}

fn uniform_sheet() -> Design {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/templates/sheets/uniform-4x3.toml");
    Design::from_toml(&std::fs::read_to_string(path).unwrap(), "uniform-4x3").unwrap()
}

/// A sheet squeezed from rest to reverted with its covers' stops, at K_b/K_f = `bending_ratio`.
fn squeezed_sheet(bending_ratio: f64, effects: &str) -> (SimulationSpec, SimulationRun) {
    let keys = format!(
        "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"{effects}]\n\
         bending_ratio = {bending_ratio}\nfrom = \"rest\"\nto = \"reverted\"\nincrements = 40"
    );
    let design = uniform_sheet();
    let table: SimulationTable = toml::from_str(&keys).expect("scene TOML");
    let scene = SimulationSpec::from_table(&table, &design).expect("valid scene");
    let run = simulate(&design, &scene, &mut morphcut::simulation::unwatched).expect("the loading runs");
    (scene, run)
}

/// Near-rigid panels keep the sheet on the rigid path, along which `build` stands every cover
/// back far enough to keep `min_clearance` across every kind of crease: the stops never engage,
/// and the simulated approach is the build's.
#[test]
fn a_stiff_sheets_covers_keep_the_clearance_the_build_cut_them_for() {
    let (_, run) = squeezed_sheet(1e5, ", \"cover_contact\"");
    let min_clearance = uniform_sheet().fabrication().min_clearance;
    // The cells' own four creases, and those between cells parallel to each.
    assert_eq!(run.cover_approaches.len(), 8, "{:?}", run.cover_approaches);
    for approach in &run.cover_approaches {
        assert_eq!(approach.touches_at, None, "{approach:?}");
        assert!(approach.clearance >= min_clearance - STIFF_SHEET_CLEARANCE_TOL_MM, "{approach:?}");
    }
    let tightest = run.cover_approaches.iter().map(|a| a.clearance).fold(f64::INFINITY, f64::min);
    assert!(tightest < min_clearance + STIFF_SHEET_CLEARANCE_TOL_MM, "some cover is cut to the clearance: {tightest}");
    assert!(run.increments.iter().all(|s| s.energies[Effect::CoverContact] == 0.0));
}

/// Softer panels let the rows bend off the rigid path, and the covers across the creases between
/// rows meet: without the stops they pass through each other, with them they are held apart.
#[test]
fn a_soft_sheets_covers_stop_each_other_instead_of_passing_through() {
    let (with_stops, held) = squeezed_sheet(1000.0, ", \"cover_contact\"");
    let (_, through) = squeezed_sheet(1000.0, "");
    assert!(through.cover_approaches.is_empty(), "no stops, no report");
    // The covers' gap across every crease between rows over the loading without the stops, from
    // the sections the stops are made of.
    let mesh = &through.mesh;
    let deepest = mesh
        .crease_hinges()
        .filter_map(|hinge| {
            let index = mesh.pattern_crease(hinge)?;
            (mesh.pattern.creases[index].place == CreasePlace::BetweenRows).then_some((hinge.nodes, index))
        })
        .flat_map(|([i, j, k, l], index)| {
            let section = with_stops.cover_sections[index];
            through.increments.iter().map(move |s| {
                let x = &s.positions;
                section.gap(fold_angle(&x[i], &x[j], &x[k], &x[l]).angle)
            })
        })
        .fold(f64::INFINITY, f64::min);
    assert!(deepest < -0.1, "without stops the covers pass through each other: {deepest} mm");
    let between_rows: Vec<&CoverApproach> =
        held.cover_approaches.iter().filter(|a| a.place == CreasePlace::BetweenRows).collect();
    assert_eq!(between_rows.len(), 2);
    for approach in between_rows {
        assert!(approach.touches_at.is_some(), "{approach:?}");
        assert!(approach.clearance > -1e-3, "the stop holds the covers within a micrometre: {approach:?}");
    }
    assert!(held.increments.iter().any(|s| s.energies[Effect::CoverContact] > 0.0));
    assert!(held.increments.iter().all(|s| s.energy().is_finite() && s.force.is_finite()));
}
