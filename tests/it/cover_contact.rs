//! The `cover_contact` effect against the build's clearance check: the same closest approach on
//! the default design, and a cell with thick covers that jams where they touch instead of
//! folding through them.

use morphcut::design::{Design, SimulationTable};
use morphcut::layers::{clearance, fabricate};
use morphcut::pattern::{Crease, MorphCell};
use morphcut::simulation::{CoverApproach, ModelKind, SimulationRun, SimulationSpec, simulate};

/// Agreement of the simulated closest approach with the clearance check (mm): the issue's.
const CLEARANCE_TOL_MM: f64 = 1e-6;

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
