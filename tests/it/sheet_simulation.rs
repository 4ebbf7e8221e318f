//! The bar-and-hinge model on sheets (issue 15): a 1 × 1 sheet is today's cell simulation, very
//! stiff panels follow the rigid sheet model up to the branch point and on through the whole
//! loading, a sheet large enough takes the sparse solver and follows the dense solver's path,
//! and `morphcut simulate` runs a sheet, says which rows snap, and stops on Ctrl-C leaving
//! nothing behind.

use morphcut::commands::rigid_reference;
use morphcut::design::{Design, SimulationTable};
use morphcut::mechanics::SheetModel;
use morphcut::pattern::MorphCell;
use morphcut::simulation::{
    BarHingeModel, Equilibrium, Followed, Increment, PathEnd, PathFollower, RowBranch, RunProgress, SimulationError,
    SimulationRun, SimulationSpec, positions_of, simulate, unwatched,
};
use nalgebra::DVector;
use std::ops::ControlFlow;
use std::path::PathBuf;
use std::process::Command;

/// Stiff panels must match the rigid model this closely (fraction of the largest energy and
/// force along the loading): the 1 %.
const STIFF_PANEL_TOL: f64 = 0.01;

/// Panels stiff enough that the sheet's own compliance stays well inside the tolerance: with
/// K_b/K_f = 1e5 and E_p = 1e6 MPa (enough for one cell) a 2 x 3 sheet is already 2 % softer.
/// Next to W1 the rigid sheet's constraint that its rows share |s| is of second order (W is
/// even in s), and a sheet a hundred times softer than these panels parts its rows there at
/// different |s|, 4.6 % below the rigid energy (see `next_to_the_branch_point_finite_panels_part_their_rows_at_different_s`).
const STIFF: &str = "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\n\
                     bending_ratio = 1e8\npanel_modulus = 1e9\n";

/// Every effect, with panels a hundred times stiffer than the hinges in bending: soft enough
/// for pre-tensioned bands to bend them.
const SOFT_PANELS: &str =
    "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\nbending_ratio = 100\n";

fn sheet_design(rows: usize, columns: usize, extra: &str) -> Design {
    let text = format!(
        "[pattern]\nalpha = 60\nbeta = 45\na = 25\nc = 20\nrest_psi = 60\n[tessellation]\nrows = {rows}\ncolumns = {columns}\n{extra}"
    );
    Design::from_toml(&text, "sheet").unwrap()
}

/// The model of `design`'s whole sheet, at rest, with the scene `keys`.
fn sheet_model(design: &Design, keys: &str) -> BarHingeModel {
    let table: SimulationTable = toml::from_str(keys).unwrap();
    BarHingeModel::of_sheet(design, &SimulationSpec::from_table(&table, design).unwrap())
}

/// Bands shorter than the rest width pull the sheet out of its rest shape: the loading's first
/// state is the equilibrium the sheet relaxes to at its rest length (found here by descending
/// the energy from rest), not the rest shape, which holds more energy.
#[test]
fn pre_tensioned_bands_start_the_loading_from_an_equilibrium() {
    let design = sheet_design(2, 2, "[strings]\nrest_length = 18.0\n");
    let keys = &format!("{SOFT_PANELS}increments = 2\n");
    let model = sheet_model(&design, keys);
    let run = simulate(&design, &spec(&design, keys), &mut unwatched).expect("the pre-tensioned sheet runs");
    let mut solver = PathFollower::new(&model, 1e-9);
    let rest = solver.rest();
    let rest_length = solver.length(&rest);
    let relaxed = solver.settle(rest.coordinates.clone(), rest_length).expect("a stable state at the rest length");
    let start = &run.increments[0];
    assert!(
        rest.energy() > relaxed.energy() + 1.0,
        "the bands do pull: {} against {}",
        rest.energy(),
        relaxed.energy()
    );
    assert!(
        (start.energy() - relaxed.energy()).abs() <= 1e-6 * relaxed.energy(),
        "{} against {}",
        start.energy(),
        relaxed.energy()
    );
    assert!((start.force - solver.force(&relaxed)).abs() <= 1e-6 * solver.force(&relaxed).abs().max(1.0));
    assert!(start.stable);
}

/// Bands 4 mm shorter than the rest width on a 3 × 1 sheet: Newton's method from the rest shape
/// reaches a saddle at the rest length, and the loading starts instead from the stable state the
/// released sheet descends to, of less energy.
#[test]
fn a_pre_tensioned_sheet_starts_its_loading_from_a_stable_state() {
    let design = sheet_design(3, 1, "[strings]\nmodulus = 12.0\narea = 3.0\nrest_length = 16.0\n");
    let keys = &format!("{SOFT_PANELS}increments = 2\n");
    let model = sheet_model(&design, keys);
    let mut solver = PathFollower::new(&model, 1e-9);
    let rest = solver.rest();
    let rest_length = solver.length(&rest);
    let saddle = solver.advance(rest, rest_length).expect("Newton's method converges from rest");
    assert!(!saddle.stable, "the case still reaches a saddle by Newton's method");
    let run = simulate(&design, &spec(&design, keys), &mut unwatched).expect("the pre-tensioned sheet runs");
    let start = &run.increments[0];
    assert!(start.stable);
    assert!(start.energy() < saddle.energy(), "{} against the saddle's {}", start.energy(), saddle.energy());
}

/// Bands 4 mm shorter than the rest width: the 6 × 6 sheet's branch ends within increments,
/// the sheet jumps there, at the length where the branch ended, to a stable state of less energy
/// at that length, and follows its new branch on to the loading's end. When a landing had instead
/// to undercut the old branch's energy at the increment's end, the landing of increment 70,
/// which pulls harder, could not, and the run stopped there with the path lost.
#[test]
fn where_a_branch_ends_within_an_increment_the_sheet_jumps_there_and_goes_on() {
    let design = sheet_design(6, 6, "[strings]\nmodulus = 12.0\narea = 3.0\nrest_length = 16.0\n");
    let keys = SOFT_PANELS;
    let run = simulate(&design, &spec(&design, keys), &mut unwatched).expect("the pre-tensioned sheet runs to the end");
    assert_eq!(run.increments.len(), 121);
    let mut jumps = 0;
    for (n, pair) in run.increments.windows(2).enumerate() {
        let [before, after] = pair else { unreachable!("windows of two") };
        if !after.jumped() {
            continue;
        }
        jumps += after.jumps.len();
        let (shortest, longest) = (before.length.min(after.length), before.length.max(after.length));
        for jump in &after.jumps {
            assert!(shortest <= jump.length && jump.length <= longest, "increment {}: jumps at {}", n + 1, jump.length);
            assert!(jump.energy_after < jump.energy_before, "increment {}: {jump:?}", n + 1);
        }
        assert!(after.stable, "increment {}", n + 1);
    }
    assert!(jumps >= 2, "{jumps} jumps");
}

/// The uniform 4 × 3 template at K_b/K_f = 10⁵, squeezed from rest to reverted in `increments`.
fn squeezed_uniform_template(increments: usize) -> SimulationRun {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/templates/sheets/uniform-4x3.toml")).unwrap();
    let design = Design::from_toml(&text, "uniform-4x3").unwrap();
    let keys = format!(
        "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\n\
         bending_ratio = 1e5\nincrements = {increments}\n"
    );
    simulate(&design, &spec(&design, &keys), &mut unwatched).expect("the sheet runs to the end")
}

/// An increment reports every jump within it, in order. The uniform 4 × 3 template at
/// K_b/K_f = 10⁵, squeezed in 10 increments: in increment 6 row 3's branch ends, the sheet
/// lands on another, and that one ends too before the increment does. Only the last of such
/// jumps used to be kept.
#[test]
fn an_increment_reports_every_jump_within_it_in_order() {
    let run = squeezed_uniform_template(10);
    let mut several = 0;
    for (n, pair) in run.increments.windows(2).enumerate() {
        let [before, after] = pair else { unreachable!("windows of two") };
        several += usize::from(after.jumps.len() > 1);
        let mut at = before.length;
        for jump in &after.jumps {
            // Squeezed: each jump at a shorter length than the last, all within the increment.
            assert!(after.length <= jump.length && jump.length <= at, "increment {}: {:?}", n + 1, after.jumps);
            assert!(jump.energy_after < jump.energy_before, "increment {}: {jump:?}", n + 1);
            at = jump.length;
        }
    }
    assert!(several >= 1, "no increment jumps twice");
}

/// However few increments a loading asks for, it is followed in steps of at most 1/120 of the
/// range from rest to reverted, and reports the jumps a fine loading does. The uniform 4 × 3
/// template at K_b/K_f = 10⁵, squeezed from rest to reverted, used to report no jump in 2, 3, 4
/// or 6 increments, 4 jumps in 10, 2 in 30 and 3 in 60, against 5 in 120 and in 240: a step's
/// energy check allows for a mismatch that grows with the step, and a long step landed on
/// another branch unreported.
#[test]
fn a_coarse_loading_reports_the_jumps_a_fine_one_does() {
    let jumps = |increments: usize| {
        squeezed_uniform_template(increments).increments.into_iter().flat_map(|step| step.jumps).collect::<Vec<_>>()
    };
    let fine = jumps(120);
    assert!(fine.len() >= 4, "{fine:?}");
    for increments in [3, 10] {
        let coarse = jumps(increments);
        assert_eq!(coarse.len(), fine.len(), "{increments} increments: {coarse:?} against {fine:?}");
        for (c, f) in coarse.iter().zip(&fine) {
            assert!((c.length - f.length).abs() < 1e-3, "{increments} increments: {c:?} against {f:?}");
            assert!((c.energy_after - f.energy_after).abs() < 1e-6 * f.energy_after.abs(), "{c:?} against {f:?}");
        }
    }
}

/// The uniform 4 × 3 template on very stiff panels, squeezed in 240 increments: at L = 70.97 mm
/// the rows' branch point ends the branch, the descent from there comes back to it and the rigid
/// sheet's shape lies higher. The run used to stop there with the path lost; the sheet now leaves
/// along its lowest modes, as row 0 reverts, and goes on to the end.
#[test]
fn at_a_stiff_sheets_branch_point_the_sheet_leaves_along_its_lowest_modes() {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/templates/sheets/uniform-4x3.toml")).unwrap();
    let design = Design::from_toml(&text, "uniform-4x3").unwrap();
    let run = simulate(&design, &spec(&design, &format!("{STIFF}increments = 240\n")), &mut unwatched)
        .expect("the stiff sheet runs to the end");
    assert_eq!(run.increments.len(), 241);
    let jumps: Vec<_> = run.increments.iter().flat_map(|step| step.jumps.iter()).collect();
    assert!(jumps.iter().any(|jump| (70.9..71.0).contains(&jump.length)), "{jumps:?}");
    for jump in &jumps {
        assert!(jump.energy_after < jump.energy_before, "{jump:?}");
    }
    assert!(run.increments.iter().all(|step| step.stable));
}

/// A random design found among random scenes: the pattern's `alpha`, `beta`, `a`, `c` and
/// `rest_psi`, the bands' `modulus` and `area`, and the sheet's rows and columns.
struct RandomDesign {
    pattern: [f64; 5],
    bands: [f64; 2],
    sheet: [usize; 2],
}

impl RandomDesign {
    fn design(&self) -> Design {
        let ([alpha, beta, a, c, rest_psi], [modulus, area], [rows, columns]) = (self.pattern, self.bands, self.sheet);
        let text = format!(
            "[pattern]\nalpha = {alpha}\nbeta = {beta}\na = {a}\nc = {c}\nrest_psi = {rest_psi}\n\
             [strings]\nmodulus = {modulus}\narea = {area}\n[tessellation]\nrows = {rows}\ncolumns = {columns}\n"
        );
        Design::from_toml(&text, "random").unwrap()
    }
}

/// A scene of every effect on `mesh` panels at K_b/K_f = `bending_ratio`, in `increments`.
fn every_effect(design: &Design, mesh: &str, bending_ratio: f64, increments: usize) -> SimulationSpec {
    let keys = format!(
        "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\n\
         mesh = \"{mesh}\"\nbending_ratio = {bending_ratio}\nincrements = {increments}\n"
    );
    spec(design, &keys)
}

/// A 2 × 1 sheet whose branch ends in its third increment, at 38.778 mm, where neither descent
/// lands lower.
fn random_two_by_one_sheet() -> (Design, SimulationSpec) {
    let design = RandomDesign {
        pattern: [58.00630143718034, 36.81341074983679, 18.612130188143308, 39.30745676079164, 47.18690172424354],
        bands: [44.637873445937736, 3.227383966561083],
        sheet: [2, 1],
    }
    .design();
    let scene = every_effect(&design, "N5B8", 17.30630768510546, 17);
    (design, scene)
}

/// Where a branch ends and neither descent lands lower, the sheet leaves the branch's last state
/// along its lowest modes, held at the length the branch could not reach. It used to be held at
/// the last state's own length, a smallest step short, and landed on the branch itself: lower
/// than the branch's energy at the failed length by the force's work over that step, so
/// `simulate` reported it as a jump that changed nothing. This sheet "jumped" at 38.778 mm from
/// 37.4117 to 37.4107 N·mm with its force, −24.3782 N, unchanged.
#[test]
fn leaving_a_branchs_end_lands_at_the_length_it_could_not_reach() {
    let (design, scene) = random_two_by_one_sheet();
    let model = BarHingeModel::of_sheet(&design, &scene);
    let mut solver = PathFollower::new(&model, 1e-9);
    let rest = solver.rest();
    let held = solver.length(&rest) - 0.05;
    let landing = solver.leave_unstable(&rest, held).expect("a landing next to rest");
    assert!((solver.length(&landing) - held).abs() < 1e-12, "lands at {} mm, not {held} mm", solver.length(&landing));
    let run = simulate(&design, &scene, &mut unwatched).expect("the sheet runs to the end");
    let jumps: Vec<_> = run.increments.iter().flat_map(|step| &step.jumps).collect();
    assert!(jumps.iter().any(|jump| (jump.length - 38.778).abs() < 1e-3), "{jumps:?}");
    for jump in jumps {
        let change = (jump.force_after - jump.force_before).abs();
        assert!(change > 1e-6 * jump.force_before.abs(), "a jump onto its own branch: {jump:?}");
        assert!(jump.energy_after < jump.energy_before, "{jump:?}");
    }
}

/// Where a branch ends so close to its fold that the energy's valley along the fold's mode is
/// flat, and no descent held there finds a lower state, the cell is held farther on, lands, and
/// its landing is followed back. This cell of a random design (found among random scenes, N4B5
/// panels at K_b/K_f = 276) lost its path at 15.670 mm in 20 and in 480 increments, its descents
/// stopped on the fold's point, while in 120 it jumped at 15.664 mm from 1216.6 to 19.1 N·mm. In
/// 20 it now lands on the branch 120 land on: their energies differ by the branch's work
/// between the two lengths.
#[test]
fn a_cell_jumps_where_its_fold_is_too_flat_to_leave() {
    let design = RandomDesign {
        pattern: [73.40421492287943, 53.31681923661619, 22.256809445414035, 33.682778636216945, 21.825482603348274],
        bands: [41.69649728826189, 1.1142650883995664],
        sheet: [1, 1],
    }
    .design();
    let largest_jump = |increments: usize| {
        let scene = every_effect(&design, "N4B5", 275.9776587761192, increments);
        let run = simulate(&design, &scene, &mut unwatched).expect("the cell runs to the end");
        let jumps = run.increments.into_iter().flat_map(|step| step.jumps);
        jumps.max_by(|a, b| (a.energy_before - a.energy_after).total_cmp(&(b.energy_before - b.energy_after)))
    };
    let coarse = largest_jump(20).expect("the cell jumps in 20 increments");
    let fine = largest_jump(120).expect("the cell jumps in 120 increments");
    assert!((coarse.length - 15.670).abs() < 1e-3 && coarse.energy_after < 20.0, "{coarse:?}");
    let work = coarse.force_after * (coarse.length - fine.length);
    assert!(
        ((coarse.energy_after - fine.energy_after) - work).abs() < 1e-3,
        "{coarse:?} against {fine:?}: the landings are {} N·mm apart, the work between them {work} N·mm",
        coarse.energy_after - fine.energy_after
    );
}

/// A cell of a random design (found among random scenes, N5B8 panels at K_b/K_f = 98.56) turns
/// unstable twice on its way, at 24.786 and 15.798 mm, and leaves each time along its unstable
/// modes, however the loading is cut: a step that turns unstable is bisected to the smallest
/// step. Such steps used to be taken whole and the jump reported at their ends: at 24.736 and
/// 15.760 mm in 10 increments, at 24.724 and 15.698 mm in 13.
#[test]
fn a_cell_jumps_where_its_path_turns_unstable_however_the_loading_is_cut() {
    let design =
        RandomDesign { pattern: [65.475, 44.928, 25.317, 30.545, 43.280], bands: [37.32, 1.723], sheet: [1, 1] }
            .design();
    for increments in [10, 13] {
        let scene = every_effect(&design, "N5B8", 98.56, increments);
        let run = simulate(&design, &scene, &mut unwatched).expect("the cell runs to the end");
        let jumps: Vec<_> = run.increments.iter().flat_map(|step| step.jumps.iter()).collect();
        let at = |length: f64| jumps.iter().any(|jump| (jump.length - length).abs() < 1e-3);
        assert!(at(24.786) && at(15.798), "{increments} increments: {jumps:?}");
        assert!(jumps.iter().all(|jump| jump.energy_after < jump.energy_before), "{jumps:?}");
    }
}

/// A descent that comes to rest on a saddle, where the gradient vanishes and a step on the
/// shifted Hessian cannot leave, goes on along the Hessian's lowest mode. Both descents of this
/// 3 × 1 sheet of a random design (found among random scenes) stopped on a saddle 929 N·mm below
/// where its branch ended at 70.291 mm, and the run stopped there with the path lost; it now
/// lands 929 N·mm lower and runs to the end.
#[test]
fn a_descent_goes_on_from_a_saddle_along_its_lowest_mode() {
    let design = RandomDesign {
        pattern: [70.97101849844091, 53.27063638011673, 20.843883235811088, 23.002836637960716, 48.1778517782006],
        bands: [13.307402317385785, 3.1166224788683032],
        sheet: [3, 1],
    }
    .design();
    let scene = every_effect(&design, "N5B8", 6802.208708643956, 22);
    let run = simulate(&design, &scene, &mut unwatched).expect("the sheet runs to the end");
    assert_eq!(run.increments.len(), 23);
    let jumps: Vec<_> = run.increments.iter().flat_map(|step| &step.jumps).collect();
    let first = jumps.first().expect("the sheet jumps");
    assert!((first.length - 70.291).abs() < 1e-3, "{jumps:?}");
    assert!(first.energy_before - first.energy_after > 900.0, "{first:?}");
    for jump in jumps {
        assert!(jump.energy_after < jump.energy_before, "{jump:?}");
    }
    assert!(run.increments.iter().all(|step| step.stable));
}

/// A Newton solve that stalls gives up, and the step is halved, instead of running on to its cap
/// and converging, as it sometimes did, on another branch within the work check's allowance. The
/// stiff sheet squeezed from 72 to 70 mm in 6 increments used to report two jumps, at the ends
/// of its fourth and fifth increments (70.667 and 70.333 mm), where the path had turned
/// unstable; it now finds the rows' branch point where 240 increments do, at 70.97 mm.
#[test]
fn a_coarse_loading_of_a_stiff_sheet_finds_its_branch_point() {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/templates/sheets/uniform-4x3.toml")).unwrap();
    let design = Design::from_toml(&text, "uniform-4x3").unwrap();
    let keys = format!("{STIFF}from = 72.0\nto = 70.0\nincrements = 6\n");
    let run = simulate(&design, &spec(&design, &keys), &mut unwatched).expect("the stiff sheet runs to the end");
    let jumps: Vec<_> = run.increments.iter().flat_map(|step| step.jumps.iter()).collect();
    let first = jumps.first().expect("the sheet jumps");
    assert!((70.9..71.0).contains(&first.length), "{jumps:?}");
    for jump in &jumps {
        assert!(jump.energy_after < jump.energy_before, "{jump:?}");
    }
}

/// However the loading is cut, the stiff sheet's branch ends at its fold, 70.97 mm, and the sheet
/// jumps there: steps the stiffness foretells the fold in are halved before Newton's method can
/// carry them past it onto another branch. From 72 to 70 mm in 3 and in 8 increments, and from
/// rest in 90, the sheet used to jump first at 70.00, 70.75 and 70.76 mm, with no jump reported
/// at the fold; in 2 and 4 it jumped at 70.50 mm, and then, once the fold was foretold, lost its
/// path there, its descents stuck just past the fold until their steps doubled
/// (`ESCAPE_DOUBLINGS` in `path.rs`).
#[test]
fn however_the_loading_is_cut_the_stiff_sheet_jumps_at_its_fold() {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/templates/sheets/uniform-4x3.toml")).unwrap();
    let design = Design::from_toml(&text, "uniform-4x3").unwrap();
    let from_72_mm = [2, 3, 4, 8].map(|increments| format!("from = 72.0\nto = 70.0\nincrements = {increments}\n"));
    for range in from_72_mm.into_iter().chain([String::from("increments = 90\n")]) {
        let run = simulate(&design, &spec(&design, &format!("{STIFF}{range}")), &mut unwatched)
            .expect("the stiff sheet runs to the end");
        let jumps: Vec<_> = run.increments.iter().flat_map(|step| step.jumps.iter()).collect();
        let first = jumps.first().expect("the sheet jumps");
        assert!((70.97..70.975).contains(&first.length), "{range}: {jumps:?}");
    }
}

/// Past its fold the stiff sheet lands on a branch that turns unstable at 70.756 mm, where its
/// rows go on snapping, the last at 70.593 mm; however the loading is cut, it leaves each branch
/// where it turns unstable, located by halving the step as a branch's end is. Before, the path
/// went on along the unstable branch to the step's end and jumped there: from 71.2 to 70 mm in
/// 2 increments at 70.600 mm, from 71.443 to 70.083 mm (the 76th and 77th of 120 from rest) at
/// 70.083 mm, where 6, 8, 10 and 12 increments from 72 mm jump at 70.756 mm.
#[test]
fn however_the_loading_is_cut_the_stiff_sheets_rows_snap_where_their_branches_turn_unstable() {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/templates/sheets/uniform-4x3.toml")).unwrap();
    let design = Design::from_toml(&text, "uniform-4x3").unwrap();
    for (from, to, increments) in [(71.2, 70.0, 2), (71.4434508, 70.082623196, 2)] {
        let range = format!("from = {from}\nto = {to}\nincrements = {increments}\n");
        let run = simulate(&design, &spec(&design, &format!("{STIFF}{range}")), &mut unwatched)
            .expect("the stiff sheet runs to the end");
        let jumps: Vec<f64> =
            run.increments.iter().flat_map(|step| step.jumps.iter().map(|jump| jump.length)).collect();
        let [fold, turn, .., last] = jumps[..] else { panic!("{range}: jumps at {jumps:?} mm") };
        assert!((70.97..70.975).contains(&fold), "{range}: jumps at {jumps:?} mm");
        assert!((70.755..70.757).contains(&turn), "{range}: jumps at {jumps:?} mm");
        assert!((70.593..70.595).contains(&last), "{range}: jumps at {jumps:?} mm");
        assert!(run.increments.iter().all(|step| step.stable), "{range}: every increment ends stable");
    }
}

/// A wide sheet without strings, squeezed between the plates, buckles at about 1 % of its
/// length: the eigenvalue of its stiffness nearest zero, a near mechanism's, dips there. The
/// steps that dip foretells a fold in are halved (`PathFollower::fold_ahead`), and the path
/// keeps to the stable, buckled branch. Without that, Newton's method took the 8 × 24
/// sheet from its sixth increment on to states past the buckling, unstable and higher in energy
/// (1.3380 against 1.3320 N·mm at the sixth), and the 32 × 32 sheet of
/// `examples/simulation_scale.rs` from its fourth (117 of its 120 states unstable).
#[test]
fn a_wide_sheet_without_strings_is_followed_on_its_stable_branch_where_it_buckles() {
    let rows = 8;
    let design = sheet_design(rows, 24, "");
    let keys = "effects = [\"fold_hinges\", \"panel_bending\", \"panel_stretching\"]\nbending_ratio = 100\n";
    let (model, scene) = (sheet_model(&design, keys), spec(&design, keys));
    let mut solver = PathFollower::new(&model, scene.tolerance);
    let mut state = solver.rest();
    let rest = solver.length(&state);
    // 0.05 mm a row and an increment, as the example loads its sheets: the buckling comes in
    // the sixth.
    for increment in 1..=8 {
        let length = rest - 0.05 * rows as f64 * increment as f64;
        state = solver.advance(state, length).expect("the sheet follows its loading");
        assert!(state.stable, "increment {increment}, L = {length:.3} mm, energy {} N*mm", state.energy());
    }
    assert!(solver.folds_foretold > 0, "the dip foretells a fold");
}

/// Soft sheets of many cells crawl down their energy after a jump. An 11 × 6 sheet found among
/// random scenes (K_b/K_f = 33, bands of 6.3 MPa, its cells resting at ψ = 20.1°) needs up to
/// 681 descent steps over its loading; with 500 allowed, every descent stopped at the cap at
/// 261.60 mm, in its fifth increment, and the path was lost there. It jumps there now, from
/// 910.58 to 122.38 N·mm. The loading is stopped after its fifth increment, as Ctrl-C would.
#[test]
fn a_soft_sheets_descents_land_where_they_need_more_than_500_steps() {
    let cell = "alpha = 60.49294018753987\nbeta = 44.058738950670744\na = 25.66114497227624\nc = 26.022274817385963\n\
                rest_psi = 20.11186824233667\n[strings]\nmodulus = 6.342214842868731\narea = 4.578422447147538\n";
    let design =
        Design::from_toml(&format!("[pattern]\n{cell}[tessellation]\nrows = 11\ncolumns = 6\n"), "soft").unwrap();
    let keys = "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\n\
                bending_ratio = 33.24799623995249\nincrements = 10\n";
    let mut after_five = |progress: RunProgress| {
        if progress.done == 5 { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
    };
    let stopped = simulate(&design, &spec(&design, keys), &mut after_five).map(|_| ());
    assert_eq!(stopped, Err(SimulationError::Interrupted { increment: 5, total: 10 }));
}

/// A step that lands far from the tangent's prediction has its energy held to the work more
/// tightly, so a hop onto another branch is found where the branch ends, as a finer loading finds
/// it. The 5 × 5 sheet with bands of 16 mm in 120 increments used to report its first two jumps at
/// 114.50 and 78.39 mm: its steps landed 2.7 and 3.3 times farther off the prediction than it
/// moved, their energies 0.17 and 0.22 of the largest work off it, inside the allowance of a half.
/// In 480 increments, as now in 120, they are at 115.48 and 82.02 mm.
#[test]
fn a_loading_finds_the_jumps_a_four_times_finer_one_does() {
    let design = sheet_design(5, 5, "[strings]\nmodulus = 12.0\narea = 3.0\nrest_length = 16.0\n");
    let jumps = |increments: usize| {
        let keys = format!("{SOFT_PANELS}increments = {increments}\n");
        let run = simulate(&design, &spec(&design, &keys), &mut unwatched).expect("the sheet runs to the end");
        run.increments.into_iter().flat_map(|step| step.jumps).collect::<Vec<_>>()
    };
    let (coarse, fine) = (jumps(120), jumps(480));
    assert!(coarse.len() >= 2 && fine.len() >= 2, "{coarse:?} against {fine:?}");
    for (c, f) in coarse.iter().zip(&fine).take(2) {
        assert!((c.length - f.length).abs() < 1e-3, "{c:?} against {f:?}");
        assert!((c.energy_before - f.energy_before).abs() < 1e-3 * f.energy_before, "{c:?} against {f:?}");
    }
}

#[test]
fn a_sheet_leaves_its_branch_only_by_a_reported_jump() {
    // With bands of 16 mm a 5 x 5 sheet's branch ends in increment 45. Newton's method used to
    // wander from there, in and out of definiteness, onto a stable state of another branch, and
    // the loading went on as if on one branch: in increment 46 the energy fell by 0.6 N·mm while
    // the press did 11.8 N·mm of work on the sheet.
    let design = sheet_design(5, 5, "[strings]\nmodulus = 12.0\narea = 3.0\nrest_length = 16.0\n");
    let run = simulate(&design, &spec(&design, SOFT_PANELS), &mut unwatched).expect("the sheet runs to the end");
    assert!(run.increments.iter().any(|step| step.jumped()), "the branch ends on the way");
    for (n, pair) in run.increments.windows(2).enumerate() {
        let [before, after] = pair else { unreachable!("windows of two") };
        if after.jumped() {
            continue;
        }
        // On one branch the energy grows by the work of the force, dU/dL (trapezoidal rule).
        let work = 0.5 * (before.force + after.force) * (after.length - before.length);
        let change = after.energy() - before.energy();
        assert!(
            (change - work).abs() <= 0.5 * work.abs(),
            "increment {}: energy {change} N·mm, work {work} N·mm",
            n + 1
        );
    }
}

/// A step is checked against the force's work from every converged state. The check used to be
/// skipped from any state with more than a micronewton on a free coordinate, meant for a
/// pre-tensioned sheet's rest state only. On very stiff panels the round-off of a converged state
/// is above that, the check never ran, and the 4 × 3 sheet at K_b/K_f = 10⁷ hopped without a
/// report in increment 46 of 60: its energy rose from 105 to 1,061 N·mm while the press did
/// 163 N·mm of work.
#[test]
fn every_converged_state_is_in_balance_and_a_pulled_rest_is_not() {
    let design = sheet_design(4, 3, "");
    let model = sheet_model(&design, &format!("{STIFF}increments = 60\n"));
    let mut solver = PathFollower::new(&model, 1e-9);
    let rest = solver.rest();
    assert!(rest.balanced, "nothing is stressed at rest");
    let length = solver.length(&rest) - 20.0;
    let state = solver.advance(rest, length).expect("the stiff sheet follows the loading");
    assert!(state.balanced);
    // The reason no force can tell a converged state: the round-off of an assembly there exceeds
    // a micronewton.
    let round_off = solver.out_of_balance(&assembled_afresh(&model, &state));
    assert!(round_off > 1e-6, "round-off of {round_off} N");

    let design = sheet_design(2, 2, "[strings]\nrest_length = 18.0\n");
    let model = sheet_model(&design, SOFT_PANELS);
    let rest = PathFollower::new(&model, 1e-9).rest();
    assert!(!rest.balanced, "the bands pull the sheet out of its rest shape");
}

/// `state` with its assembly made afresh at its coordinates.
fn assembled_afresh(model: &BarHingeModel, state: &Equilibrium) -> Equilibrium {
    let assembled = model.assemble(&positions_of(&state.coordinates));
    Equilibrium { coordinates: state.coordinates.clone(), assembled, stable: state.stable, balanced: true }
}

/// Newton's method ends on its last correction without assembling again
/// (`PathFollower::newton`): the state keeps the assembly it solved from, its gradient carried
/// across the correction. On panels this stiff, the force of a gradient not carried was 3.4e-3
/// of itself off that of a fresh assembly at the state's coordinates over these ten steps;
/// carried, 3.8e-7, within the round-off of the stiff bars' forces.
#[test]
fn an_equilibrium_holds_the_force_and_energy_of_its_own_coordinates() {
    let design = sheet_design(4, 3, "");
    let model = sheet_model(&design, STIFF);
    let mut solver = PathFollower::new(&model, 1e-9);
    let mut state = solver.rest();
    let rest_length = solver.length(&state);
    let mut worst: f64 = 0.0;
    for k in 1..=10 {
        state = solver.advance(state, rest_length - 2.0 * k as f64).expect("the stiff sheet follows the loading");
        let fresh = assembled_afresh(&model, &state);
        let force = solver.force(&fresh);
        worst = worst.max((solver.force(&state) - force).abs() / force.abs());
        assert!((state.energy() - fresh.energy()).abs() <= 1e-9 * fresh.energy(), "step {k}");
    }
    assert!(worst <= 2e-6, "the force is off by {worst:e} of itself");
}

#[test]
fn a_step_below_the_tolerance_fails_once_and_is_not_halved() {
    // The pre-tensioned 6 x 6 sheet is out of balance at rest, and Newton's method from there, at
    // the rest length, finds no equilibrium: the release settles by descent instead. Halving
    // that zero step would repeat the same failed solve twelve times more.
    let design = sheet_design(6, 6, "[strings]\nmodulus = 12.0\narea = 3.0\nrest_length = 16.0\n");
    let model = sheet_model(&design, SOFT_PANELS);
    let mut solver = PathFollower::new(&model, 1e-9);
    let rest = solver.rest();
    let length = solver.length(&rest);
    match solver.follow(rest, length) {
        Followed::Ended { failed_at, smallest_step, .. } => assert_eq!((failed_at, smallest_step), (length, 0.0)),
        Followed::Reached(state) | Followed::TurnedUnstable(state) => {
            panic!("Newton's method reached a state at rest, of energy {}", state.energy())
        }
    }
    // One solve: at most 25 Newton iterations (MAX_NEWTON_ITERATIONS), no secant without a trail.
    assert!(solver.newton_iterations <= 25, "{} Newton iterations", solver.newton_iterations);
}

/// A 1 × 1 sheet's model is the cell's: followed through the same lengths, from rest to
/// 20 mm in 20 increments, the two give the same energy and force to 1e-9.
#[test]
fn a_one_by_one_sheet_is_the_cells_simulation() {
    let design = sheet_design(1, 1, "");
    let keys = format!("{STIFF}increments = 20\nto = 20.0");
    let sheet = sheet_model(&design, &keys);
    let table: SimulationTable = toml::from_str(&keys).unwrap();
    let cell = BarHingeModel::new(&design, &SimulationSpec::from_table(&table, &design).unwrap());
    let (mut a, mut b) = (PathFollower::new(&cell, 1e-9), PathFollower::new(&sheet, 1e-9));
    let (mut x, mut y) = (a.rest(), b.rest());
    let rest = a.length(&x);
    assert!((b.length(&y) - rest).abs() < 1e-12, "the same length at rest");
    for k in 1..=20 {
        let length = rest + (20.0 - rest) * k as f64 / 20.0;
        x = a.advance(x, length).expect("the cell follows the loading");
        y = b.advance(y, length).expect("the 1 x 1 sheet follows the loading");
        assert!((x.energy() - y.energy()).abs() <= 1e-9 * x.energy().abs().max(1.0), "L = {length}");
        assert!((a.force(&x) - b.force(&y)).abs() <= 1e-9 * a.force(&x).abs().max(1.0), "L = {length}");
    }
}

#[test]
fn stiff_panels_follow_the_rigid_sheet_up_to_the_branch_point() {
    // The last sheet's rows have their own bands (per-row strings in both models).
    let programmed = "[tessellation.strings]\nrest_length = [19.5, 20.0, 21.0]\nmodulus = [14.0, 12.0, 10.0]\n";
    for (rows, columns, extra) in [(2, 2, ""), (2, 3, ""), (3, 2, programmed)] {
        let design = sheet_design(rows, columns, extra);
        let model = sheet_model(&design, STIFF);
        let rigid = SheetModel::of(&design);
        let cell = MorphCell::of(design.pattern());
        let expanded = vec![1.0; rows];
        // From rest to a fifth of the way from the branch point (t = 0) to rest, in 40 steps.
        let ts: Vec<f64> = (0..=40).map(|k| cell.rest_s() * (1.0 - 0.8 * k as f64 / 40.0)).collect();
        let reference: Vec<(f64, f64, f64)> = ts
            .iter()
            .map(|&t| {
                let (energy, slope) = rigid.energy(&expanded, t);
                let (length, rate) = rigid.length(&expanded, t);
                (length, energy, slope / rate)
            })
            .collect();
        let largest = |pick: fn(&(f64, f64, f64)) -> f64| reference.iter().map(|r| pick(r).abs()).fold(0.0, f64::max);
        let (energy_scale, force_scale) = (largest(|r| r.1), largest(|r| r.2));
        let mut solver = PathFollower::new(&model, 1e-9);
        let mut state = solver.rest();
        assert!((solver.length(&state) - reference[0].0).abs() < 1e-9, "the sheet's length at rest");
        for &(length, energy, force) in &reference[1..] {
            state = solver.advance(state, length).expect("the stiff sheet follows the loading");
            let (du, df) =
                ((state.energy() - energy).abs() / energy_scale, (solver.force(&state) - force).abs() / force_scale);
            assert!(du < STIFF_PANEL_TOL && df < STIFF_PANEL_TOL, "{rows}x{columns} at {length} mm: {du:e} {df:e}");
            assert!(state.stable, "{rows}x{columns} at {length} mm");
        }
    }
}

/// Gravity on a sheet: the sheet carries the layers `build` cuts for it, so a 4 x 3 sheet of the
/// large-panel design weighs its base panels, covers and papers with their adhesive, less than
/// twelve cells (its covers stand back further from the creases between cells); held as a cell
/// is, it sags under that weight at rest. Its anchor holes sit 5 mm in, so that the covers
/// between cells, standing back, have their far corners cut off clear of the holes: the weight
/// counts the covers as cut.
#[test]
fn a_large_panel_sheet_weighs_the_layers_cut_for_it_and_sags_at_rest() {
    use morphcut::layers::polygon::P2;
    use morphcut::layers::{FlatPanel, Material, sheet_anchors, sheet_layers};
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/templates/large-panels.toml"))
        .unwrap()
        .replace("anchor_inset = 3.0 ", "anchor_inset = 5.0 ");
    let single = Design::from_toml(&text, "large-panels").unwrap();
    let sheet = Design::from_toml(&format!("{text}\n[tessellation]\nrows = 4\ncolumns = 3\n"), "large-panels").unwrap();
    let keys = "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\", \"gravity\"]\n\
                bending_ratio = 1000\n";
    let table: SimulationTable = toml::from_str(keys).unwrap();
    let cell_weight =
        simulate(&single, &SimulationSpec::from_table(&table, &single).unwrap(), &mut morphcut::simulation::unwatched)
            .unwrap()
            .self_weight
            .unwrap()
            .weight;
    // The sheet's layers by hand: the large-panel design's grammages (g/m^2) times g, over each
    // piece's outline as cut (its anchor hole counted, as the lumped loads count it).
    let g = 9.806_65e-9;
    let cell = MorphCell::of(sheet.pattern());
    let pattern = morphcut::pattern::Tessellation::sheet(4, 3);
    let layers = sheet_layers(&cell, &pattern, sheet.fabrication(), &sheet_anchors(&sheet).unwrap()).unwrap();
    assert!(layers.notes.iter().any(|note| note.contains("far corner cut off")), "cut corners are weighed as cut");
    let base: f64 = pattern
        .panels
        .iter()
        .map(|face| {
            let flat = FlatPanel::laid(&cell, face.panel, P2::origin(), 0.0);
            flat.lengths[0] * flat.lengths[1] * flat.sector.sin()
        })
        .sum();
    let outlines = |material: Material| -> f64 {
        let pieces = layers.pieces.iter().filter(|piece| piece.material == material);
        pieces
            .map(|piece| {
                piece.area() + piece.holes.iter().map(|h| std::f64::consts::PI * h.radius * h.radius).sum::<f64>()
            })
            .sum()
    };
    let by_hand = g
        * (200.0 * base + (690.0 + 94.0) * outlines(Material::Cover) + (130.0 + 94.0) * outlines(Material::Decorative));
    let model = sheet_model(&sheet, keys);
    let gravity = model.assemble(model.rest_positions()).gradient;
    // At rest every other effect is stress-free (the strings just taut, W_s = W0), so the
    // gradient is gravity's: −f, the weight along +z for gravity along −z.
    let sheet_weight: f64 = gravity.as_slice().chunks_exact(3).map(|g| g[2]).sum();
    assert!((sheet_weight - by_hand).abs() < 1e-9 * by_hand, "{sheet_weight} N against {by_hand} N by hand");
    assert!(sheet_weight < 12.0 * cell_weight, "{sheet_weight} N against 12 x {cell_weight} N");
    let mut solver = PathFollower::new(&model, 1e-9);
    let rest = solver.rest();
    let length = solver.length(&rest);
    let settled = solver.advance(rest, length).expect("the sheet settles under its weight");
    let sag = settled.positions().iter().zip(model.rest_positions()).map(|(x, r)| (x - r).norm()).fold(0.0, f64::max);
    // Held at two corners of its first column, as Fig. 4A holds a cell, the sheet hangs on its
    // paper hinges: measured 5.8 mm, against 0.0026 mm for one cell held the same way.
    assert!(sag.is_finite() && sag > 1.0, "a sag of {sag} mm");
    assert!(settled.stable && settled.energy().is_finite());
}

/// A sheet large enough for the sparse solver by default follows, with it, the path the dense
/// solver follows, and the rest state's inertia is read alike: stable.
#[test]
fn a_sheet_takes_the_sparse_solver_and_follows_the_dense_path() {
    let design = sheet_design(3, 3, "");
    let keys =
        "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\nbending_ratio = 100\n";
    let sparse = sheet_model(&design, keys);
    let dense = sheet_model(&design, &format!("{keys}solver = \"dense\"\n"));
    assert!(3 * sparse.mesh().node_count >= morphcut::simulation::SPARSE_FROM_DOFS);
    assert!(sparse.pattern().is_some() && dense.pattern().is_none(), "auto picks sparse for a 3 x 3 sheet");
    let (mut a, mut b) = (PathFollower::new(&dense, 1e-9), PathFollower::new(&sparse, 1e-9));
    let (mut x, mut y) = (a.rest(), b.rest());
    assert!(x.stable && y.stable);
    let rest = a.length(&x);
    for k in 1..=10 {
        let length = rest - 0.2 * k as f64;
        x = a.advance(x, length).expect("dense");
        y = b.advance(y, length).expect("sparse");
        let scale = x.energy().abs().max(1.0);
        assert!((x.energy() - y.energy()).abs() <= 1e-9 * scale, "{length} mm: {} vs {}", x.energy(), y.energy());
        assert!((a.force(&x) - b.force(&y)).abs() <= 1e-9 * a.force(&x).abs().max(1.0), "{length} mm");
        assert_eq!(x.stable, y.stable, "{length} mm");
    }
}

fn spec(design: &Design, keys: &str) -> SimulationSpec {
    SimulationSpec::from_table(&toml::from_str(keys).unwrap(), design).unwrap()
}

/// Very stiff panels follow the rigid sheet through the whole loading, from rest to every row
/// reverted, with the rows changing branch on the way.
///
/// At every increment where the rigid sheet reaches the length in the pattern of the rows'
/// branches, the energy is within 1 % of the largest, and so is the force but where rows have
/// just changed branch. A snap lands next to W1 or next to the shortest length of a parted
/// pattern, and there dΛ/dt vanishes (at W1, on a pattern with as many rows reverted as
/// expanded): the rigid force dU/dΛ is the ratio of two rates, and a sheet a hair softer than
/// rigid, a hair away in t, has a force far from it while its energy is not. A sheet with every
/// row on one branch always has its rigid state; past the shortest length of a parted pattern
/// the rigid sheet has none, and the compliant one is pressed until its expanded rows snap.
/// With the covers' stops the same holds: `build` stands the covers back to keep apart along the
/// rigid path, so the rigid sheet's stops are unloaded, and the stiff sheet's too.
#[test]
fn stiff_panels_follow_the_rigid_sheet_through_the_whole_loading() {
    let with_stops = STIFF.replace("\"panel_stretching\"]", "\"panel_stretching\", \"cover_contact\"]");
    for (rows, columns, effects) in [(2, 2, STIFF), (4, 3, STIFF), (4, 3, with_stops.as_str())] {
        let design = sheet_design(rows, columns, "");
        let scene = spec(&design, &format!("{effects}increments = 60\n"));
        assert_eq!(scene.has(morphcut::design::Effect::CoverContact), effects != STIFF);
        let run = simulate(&design, &scene, &mut unwatched).expect("the stiff sheet runs");
        let reference = rigid_reference(&design, &scene, &run);
        let branches: Vec<Vec<RowBranch>> = run.increments.iter().map(|step| run.row_branches(step)).collect();
        let uniform = |n: usize| {
            branches[n].iter().all(|&b| b == RowBranch::Expanded || b == RowBranch::Reverted)
                && branches[n].iter().all(|&b| b == branches[n][0])
        };
        let known: Vec<usize> = (0..run.increments.len()).filter(|&n| reference[n].is_some()).collect();
        let (energy_scale, force_scale) = known
            .iter()
            .filter_map(|&n| reference[n])
            .fold((0.0f64, 0.0f64), |(u, f), r| (u.max(r.0.abs()), f.max(r.1.abs())));
        let mut forces_compared = 0;
        for &n in &known {
            let (step, (energy, force)) = (&run.increments[n], reference[n].unwrap());
            let du = (step.energy() - energy).abs() / energy_scale;
            assert!(du < STIFF_PANEL_TOL, "{rows}x{columns} at {} mm: energy off by {du:e}", step.length);
            if n == 0 || branches[n] == branches[n - 1] {
                let df = (step.force - force).abs() / force_scale;
                assert!(df < STIFF_PANEL_TOL, "{rows}x{columns} at {} mm: force off by {df:e}", step.length);
                forces_compared += 1;
            }
        }
        for n in (0..run.increments.len()).filter(|&n| reference[n].is_none()) {
            assert!(!uniform(n), "{rows}x{columns}: increment {n} has every row on one branch and no rigid state");
        }
        let snaps = run.row_snaps();
        assert!(!snaps.is_empty() && forces_compared + snaps.len() + 3 > run.increments.len(), "{rows}x{columns}");
        assert!(branches[0].iter().all(|&b| b == RowBranch::Expanded), "{rows}x{columns} starts expanded");
        assert!(branches.last().unwrap().iter().all(|&b| b == RowBranch::Reverted), "{rows}x{columns} ends reverted");
    }
}

/// Next to W1 the rigid sheet's rows must share |s|, but there that constraint is of second
/// order (a row's width is even in s), so a sheet of finite stiffness can part its rows at
/// different |s| and take the widths' mismatch in its panels, for less energy than the rigid
/// sheet has in that pattern. The 4 × 3 sheet with panels a hundred times softer than
/// [`STIFF`] does so at L = 70.76 mm, where it lands from a jump: rows 0 and 1 reverted at
/// |s| ≈ 0.154 and 0.147, rows 2 and 3 expanded at 0.136 and 0.129, 4.6 % below the rigid sheet
/// (whose one state there is at t = 0.039). That is the panels' compliance, not an error of
/// either model: the deviation shrinks as the panels stiffen, faster than the panels' compliance
/// (measured 4.6 %, 1.38 % and 1.06e-4 of the largest energy, at K_b/K_f = 10⁶, 10⁷ and 10⁸).
/// At ten times softer than [`STIFF`], 60 increments snap where 120, 240 and 480 do, at 71.41,
/// 70.85 and 70.37 mm, landing at 1,137.68 N·mm from the second, 2.7 % lower. On [`STIFF`]
/// panels the rows part as (reverted, reverted, reverted, expanded), and the sheet lies 1.06e-4
/// of the largest energy below the rigid one at 62.60 mm, nearing that pattern's jam at
/// 61.24 mm. Until a turn to instability within a step was bisected, 60 and 120 increments
/// carried the path past the second snap onto unstable states, jumped at 70.76 and 70.51 mm
/// and parted the stiffest sheet's rows otherwise, 3e-5 below the rigid sheet, and the test
/// asked that of it; before Newton's solves gave up once they stalled, the loading stepped over
/// the fold at 71.41 mm.
#[test]
fn next_to_the_branch_point_finite_panels_part_their_rows_at_different_s() {
    let design = sheet_design(4, 3, "");
    let cell = MorphCell::of(design.pattern());
    let effects = "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\n";
    let mut deviations = Vec::new();
    for (ratio, modulus) in [(1e6, 1e7), (1e7, 1e8), (1e8, 1e9)] {
        let scene =
            spec(&design, &format!("{effects}bending_ratio = {ratio}\npanel_modulus = {modulus}\nincrements = 60\n"));
        let run = simulate(&design, &scene, &mut unwatched).expect("the sheet runs");
        let reference = rigid_reference(&design, &scene, &run);
        let (energy, _) = morphcut::commands::deviation(&run, &reference);
        if ratio == 1e6 {
            let scale = reference.iter().flatten().map(|r| r.0.abs()).fold(0.0, f64::max);
            let worst = (0..run.increments.len())
                .filter_map(|n| Some((n, (run.increments[n].energy() - reference[n]?.0).abs())))
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(n, _)| n)
                .unwrap();
            let step = &run.increments[worst];
            assert!((step.energy() - reference[worst].unwrap().0) / scale < -STIFF_PANEL_TOL, "below the rigid sheet");
            let columns = run.mesh.pattern.shape[1];
            let row_s: Vec<f64> = run
                .mesh
                .y_dihedrals(&step.positions)
                .chunks(columns)
                .map(|row| row.iter().map(|&d| cell.s_at_y_dihedral(d).unwrap().abs()).sum::<f64>() / columns as f64)
                .collect();
            let spread =
                row_s.iter().fold(0.0f64, |m, &s| m.max(s)) - row_s.iter().fold(f64::INFINITY, |m, &s| m.min(s));
            assert!(spread > 0.005, "rows at |s| = {row_s:?} at {} mm", step.length);
            let branches = run.row_branches(step);
            assert!(branches.contains(&RowBranch::Expanded) && branches.contains(&RowBranch::Reverted), "{branches:?}");
        }
        deviations.push(energy);
    }
    assert!(deviations.windows(2).all(|pair| pair[1] < pair[0]), "the deviation shrinks: {deviations:?}");
    // Ten times stiffer panels, ten times less compliance: the deviation at least as much less.
    assert!(deviations[0] > STIFF_PANEL_TOL && 10.0 * deviations[2] < deviations[1], "{deviations:?}");
}

fn scene_file(name: &str, text: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sheet-simulation");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

const SHEET_PATTERN: &str = "[pattern]\nalpha = 60\nbeta = 45\na = 25\nc = 20\nrest_psi = 60\n";

/// The values of the column `name` of `csv`, row by row.
fn csv_column(csv: &str, name: &str) -> Vec<f64> {
    let mut lines = csv.lines();
    let at = lines.next().unwrap().split(',').position(|h| h == name).expect(name);
    lines.map(|line| line.split(',').nth(at).unwrap().parse().unwrap()).collect()
}

/// `morphcut simulate SCENE --out DIR` into a fresh folder `name`: its output and the folder.
fn simulate_into(scene: &std::path::Path, name: &str) -> (std::process::Output, PathBuf) {
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sheet-simulation").join(name);
    let _ = std::fs::remove_dir_all(&out);
    let output = Command::new(env!("CARGO_BIN_EXE_morphcut"))
        .args(["simulate", scene.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    (output, out)
}

/// States where panels that share no crease pass through each other are reported, since the
/// model has no contact between them: the uniform 4 × 3 template pressed with panels a hundred
/// times stiffer than its hinges in bending bends until, past L = 74 mm, cells' panels cross
/// those of other rows (by 8 mm at its end, measured from its FOLD frames); with panels 10⁵
/// times stiffer it snaps instead, and nothing crosses.
#[test]
fn states_with_panels_passing_through_each_other_are_reported() {
    let template = concat!(env!("CARGO_MANIFEST_DIR"), "/templates/sheets/uniform-4x3.toml").replace('\\', "/");
    for (ratio, crosses) in [(100.0, true), (1e5, false)] {
        let scene = scene_file(
            &format!("crossing-{ratio}.toml"),
            &format!(
                "design = \"{template}\"\n[simulation]\n\
                 effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\n\
                 bending_ratio = {ratio}\nincrements = 120\noutputs = [\"csv\", \"viewer\"]\n"
            ),
        );
        let (output, out) = simulate_into(&scene, &format!("crossing-{ratio}-out"));
        let stdout = String::from_utf8_lossy(&output.stdout);
        assert!(output.status.success(), "{stdout}{}", String::from_utf8_lossy(&output.stderr));
        let warned = stdout.lines().find(|line| line.contains("WARNING: panels that share no crease pass through"));
        let csv = std::fs::read_to_string(out.join("uniform-4x3-simulation.csv")).unwrap();
        let crossings = csv_column(&csv, "panel_crossings");
        assert_eq!(crossings.len(), 121);
        assert_eq!(crossings[0], 0.0, "nothing crosses at rest");
        if crosses {
            let warned = warned.expect("the summary warns");
            assert!(warned.contains("the model has no contact between them"), "{warned}");
            // It names the panels that cross first by their labels on the cut pieces.
            let named = warned.split(", first ").nth(1).and_then(|rest| rest.split(':').next()).expect("named");
            let pairs: Vec<&str> = named.split(", ").collect();
            assert!(!pairs.is_empty() && pairs.len() <= 4, "{named}");
            for pair in pairs.iter().filter(|pair| !pair.ends_with("more pairs")) {
                let labels: Vec<&str> = pair.split(" and ").collect();
                assert_eq!(labels.len(), 2, "{pair}");
                for label in labels {
                    let (cell, panel) = label.split_once(' ').expect("R_C_ and the panel");
                    let (row, column) = cell.trim_start_matches('R').split_once('C').expect("R_C_");
                    assert!((1..=4).contains(&row.parse::<usize>().unwrap()), "{label}");
                    assert!((1..=3).contains(&column.parse::<usize>().unwrap()), "{label}");
                    assert!(["A1", "A2", "B1", "B2"].contains(&panel), "{label}");
                }
            }
            assert!(crossings[120] > 0.0, "{crossings:?}");
            let page = std::fs::read_to_string(out.join("uniform-4x3-simulation-viewer.html")).unwrap();
            assert!(
                page.contains("WARNING: panels that share no crease pass through each other"),
                "the page says so too"
            );
            assert!(page.contains(&format!(", first {named}: the model")), "and names the same panels");
            let first = crossings.iter().position(|&count| count > 0.0).unwrap();
            assert!(warned.contains(&format!("from {first} (L = ")), "{warned}");
            let marked =
                format!("panels pass through each other from L = {:.3} mm on", csv_column(&csv, "L_mm")[first]);
            assert!(page.contains(&marked), "the path marks where: {marked}");
        } else {
            assert!(warned.is_none(), "{stdout}");
            assert!(crossings.iter().all(|&count| count == 0.0), "{crossings:?}");
        }
    }
}

/// States with creases folded flat, their panels on each other, are reported: the summary says
/// where and how many, and the CSV's column counts them at each increment as the FOLD frames'
/// crease angles do (within the 5° contact angle of ±180°), and the viewer's page says so too.
/// This 2 × 2 sheet (a random scene's), from every row reverted back to its rest length, starts
/// folded nearly flat (its rigid reverted state folds creases to 3.8° of flat, where `check`
/// says its covers would touch) and jumps at 45.0 mm onto a branch with creases pressed flat,
/// 100 N·mm in its hinges where the rigid sheet's pattern has no state, a branch the hinges'
/// contact law holds until the last jump, at 72.5 mm, lets them go.
#[test]
fn states_with_creases_folded_flat_are_reported() {
    let scene = scene_file(
        "folded-flat.toml",
        "[pattern]\nalpha = 53.094\nbeta = 43.941\na = 27.160\nc = 22.605\nrest_psi = 23.995\n\
         [strings]\nmodulus = 11.25\narea = 1.747\n[tessellation]\nrows = 2\ncolumns = 2\n[simulation]\n\
         effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\n\
         outputs = [\"csv\", \"fold\", \"viewer\"]\nbending_ratio = 12741.6\nincrements = 120\nfrom = \"reverted\"\nto = \"rest\"\n",
    );
    let (output, out) = simulate_into(&scene, "folded-flat-out");
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{stdout}{}", String::from_utf8_lossy(&output.stderr));
    let said = stdout.lines().find(|line| line.contains("creases folded flat:")).expect("the summary says so");
    assert!(said.contains("of 24 creases are within 5.00° (contact_angle) of folding flat"), "{said}");
    assert!(said.contains("holds them apart"), "{said}");
    let csv = std::fs::read_to_string(out.join("folded-flat-simulation.csv")).unwrap();
    let counts = csv_column(&csv, "creases_folded_flat");
    assert_eq!(counts.len(), 121);
    assert!(counts[0] > 0.0, "it starts folded nearly flat: {counts:?}");
    let increments_folded_flat = counts.iter().filter(|&&count| count > 0.0).count();
    assert!(said.contains(&format!("at {increments_folded_flat} of the increments")), "{said}");
    let fold: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("folded-flat-simulation.fold")).unwrap()).unwrap();
    let assignments = fold["edges_assignment"].as_array().unwrap().clone();
    let frames = std::iter::once(&fold).chain(fold["file_frames"].as_array().unwrap());
    let (mut compared, mut frames_folded_flat) = (0, 0);
    for frame in frames {
        let increment = frame["morphcut:increment"].as_u64().unwrap() as usize;
        let flat = frame["edges_foldAngle"]
            .as_array()
            .unwrap()
            .iter()
            .zip(&assignments)
            .filter(|(angle, kind)| {
                ["M", "V"].contains(&kind.as_str().unwrap()) && angle.as_f64().unwrap().abs() > 175.0
            })
            .count();
        assert_eq!(flat as f64, counts[increment], "increment {increment}");
        compared += 1;
        frames_folded_flat += usize::from(flat > 0);
    }
    assert_eq!(compared, 5);
    assert!(frames_folded_flat >= 2, "the frames compared include states folded flat: {counts:?}");
    let page = std::fs::read_to_string(out.join("folded-flat-simulation-viewer.html")).unwrap();
    assert!(
        page.contains(&format!("creases folded flat, panels on each other: at {increments_folded_flat} increments")),
        "the viewer says so"
    );
}

/// `morphcut simulate` of a 2 x 2 sheet writes its files, a column per row of reverted cells,
/// and says which rows snap and in which state the rows end.
#[test]
fn simulate_runs_a_sheet_and_says_which_rows_snap() {
    let scene = scene_file(
        "two-by-two.toml",
        &format!(
            "{SHEET_PATTERN}[tessellation]\nrows = 2\ncolumns = 2\n[simulation]\n\
             effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\n\
             bending_ratio = 1e5\nincrements = 40\n"
        ),
    );
    let (output, out) = simulate_into(&scene, "two-by-two-out");
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{stdout}{}", String::from_utf8_lossy(&output.stderr));
    assert!(stdout.contains("rows at the end, row 1 first: reverted, reverted"), "{stdout}");
    // Rest to reverted is 40.8 mm: increments of 1.02 mm, each in three steps of 1/120 of that.
    assert!(stdout.contains("in 40 increments (each followed in 3 steps of at most 0.340 mm)"), "{stdout}");
    assert!(stdout.contains("rows: at increment"), "{stdout}");
    let csv = std::fs::read_to_string(out.join("two-by-two-simulation.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    // Rows numbered from 1, as the pieces and the summary number them.
    assert!(header.ends_with(",row1_reverted_cells,row2_reverted_cells"), "{header}");
    let last = csv.lines().last().unwrap();
    assert!(last.ends_with(",2,2"), "every cell reverted at the end: {last}");
    // No crease of these stiff panels comes near folding flat.
    assert!(csv_column(&csv, "creases_folded_flat").iter().all(|&count| count == 0.0), "{csv}");
    assert!(!stdout.contains("creases folded flat"), "{stdout}");
    // Each jump the summary lists is a row of the jumps' CSV, at the same length and energies.
    let jumps = std::fs::read_to_string(out.join("two-by-two-jumps.csv")).unwrap();
    let mut rows = jumps.lines();
    assert_eq!(rows.next(), Some("increment,L_mm,energy_before_Nmm,energy_after_Nmm,force_before_N,force_after_N"));
    let rows: Vec<Vec<f64>> = rows.map(|row| row.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    let listed: Vec<&str> = stdout.lines().filter(|line| line.contains("the sheet jumps in increment")).collect();
    assert!(!rows.is_empty() && rows.len() == listed.len(), "{jumps}{stdout}");
    for (row, line) in rows.iter().zip(&listed) {
        let said = format!(
            "jumps in increment {}, at L = {:.3} mm: its branch ends or turns unstable; energy {:.4} -> {:.4} N*mm, force {:.4} -> {:.4} N",
            row[0], row[1], row[2], row[3], row[4], row[5]
        );
        assert!(line.ends_with(&said), "{line} against {said}");
        assert!(row[3] < row[2], "a jump releases energy: {row:?}");
    }
    // The viewer marks each jump with its length and its force drop.
    let page = std::fs::read_to_string(out.join("two-by-two-simulation-viewer.html")).unwrap();
    for row in &rows {
        let mark = format!("jump at L = {:.3} mm, force {:.2} N to {:.2} N", row[1], row[4], row[5]);
        assert!(page.contains(&mark), "{mark}");
    }
    for name in ["two-by-two-simulation.svg", "two-by-two-simulation.fold", "two-by-two-simulation-viewer.html"] {
        assert!(out.join(name).is_file(), "{name}");
    }
    // Under the curves, the five frames (start, quarters, end), a triangle per polygon: 4 cells
    // of 4 panels of 4 triangles each.
    let svg = std::fs::read_to_string(out.join("two-by-two-simulation.svg")).unwrap();
    assert_eq!(svg.matches("<polygon").count(), 5 * 4 * 4 * 4, "five frames of the sheet's 64 triangles");
    assert!(
        svg.contains("mm: all expanded") && svg.contains("mm: all reverted"),
        "the first and last frames' captions"
    );
}

/// Ctrl-C stops a long sheet simulation: exit 130, a message saying nothing was written, and
/// no output folder.
#[cfg(unix)]
#[test]
fn ctrl_c_stops_a_sheet_simulation_leaving_no_output() {
    let scene = scene_file(
        "long.toml",
        &format!(
            "{SHEET_PATTERN}[tessellation]\nrows = 4\ncolumns = 4\n[simulation]\n\
             effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\n\
             bending_ratio = 100\nincrements = 4000\n"
        ),
    );
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sheet-simulation").join("long-out");
    let _ = std::fs::remove_dir_all(&out);
    let child = Command::new(env!("CARGO_BIN_EXE_morphcut"))
        .args(["simulate", scene.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Long enough for the run to be under way: 4000 increments of a 4 x 4 sheet take minutes.
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let kill = Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    assert!(kill.success());
    let output = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("interrupted after increment") && stderr.contains("nothing was written"), "{stderr}");
    assert!(!out.exists(), "no output folder after Ctrl-C");
}

/// A sheet's scene is bounded by its cost, the steps of L it takes: a 12 × 64 sheet may not ask
/// for a thousand increments (hours of computing), and is told how many it may; the same count
/// on a 2 × 2 sheet is fine. Squeezed past reverted to 90 mm, the 12 × 64 sheet's loading is too
/// long in any number of increments, and it is told to shorten it.
#[test]
fn a_large_sheet_cannot_ask_for_hours_of_increments() {
    let keys = "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\n\
                bending_ratio = 100\nincrements = 1000\n";
    let table: SimulationTable = toml::from_str(keys).unwrap();
    let large = sheet_design(12, 64, "");
    let err = SimulationSpec::from_table(&table, &large).expect_err("too many increments for the sheet").to_string();
    assert!(err.contains("simulation.increments") && err.contains("1000"), "{err}");
    // 12 x 64 on N5B8 has 18,891 coordinates (docs/simulation-scale.md): 2.5e6 / 18,891 = 132.3,
    // and 132 increments from rest to reverted are 132 steps.
    assert!(err.contains("18891 coordinates") && err.contains("ask for at most 132"), "{err}");
    assert!(SimulationSpec::from_table(&table, &sheet_design(2, 2, "")).is_ok());
    // From 400 mm, past rest, to 110 mm, past reverted (the path runs from 109.8 to 409.8 mm),
    // the loading is 160 steps of at most 1/120 of the range from rest to reverted, its lead-in
    // from rest included (16 + 2 × 72), however few increments it asks for: more than the
    // sheet's 132. (An end off the path is its own problem, and no steps are counted from it.)
    let few = |from: f64, to: f64| -> SimulationTable {
        let keys = keys.replace("increments = 1000", "increments = 2");
        toml::from_str(&format!("{keys}from = {from}\nto = {to}\n")).unwrap()
    };
    let err = SimulationSpec::from_table(&few(400.0, 110.0), &large).expect_err("too long a loading").to_string();
    assert!(err.contains("takes 160 steps of L") && err.contains("shorten it with simulation.from"), "{err}");
    assert!(SimulationSpec::from_table(&few(367.0, 200.0), &large).is_ok(), "a shorter loading of it fits");
}

/// The dense solver is for checking the sparse one on small models: a sheet beyond its
/// coordinates is refused, naming the field, the size and what to use, rather than run for
/// hours on gigabytes (a 12 x 64 sheet's dense run took 8 GB within its first minute).
#[test]
fn a_large_sheet_cannot_ask_for_the_dense_solver() {
    let keys = |solver: &str, mesh: &str| -> SimulationTable {
        toml::from_str(&format!(
            "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\n\
             bending_ratio = 100\nincrements = 10\nsolver = \"{solver}\"\nmesh = \"{mesh}\"\n"
        ))
        .unwrap()
    };
    // 8 x 8 on N5B8 has 1,635 coordinates and 10 x 10 2,523 (docs/simulation-scale.md).
    assert!(SimulationSpec::from_table(&keys("dense", "N5B8"), &sheet_design(8, 8, "")).is_ok());
    let ten = sheet_design(10, 10, "");
    let err = SimulationSpec::from_table(&keys("dense", "N5B8"), &ten).expect_err("too large for dense").to_string();
    assert!(err.contains("simulation.solver = \"dense\"") && err.contains("2523 coordinates"), "{err}");
    assert!(err.contains("use \"auto\" or \"sparse\""), "{err}");
    for fits in [keys("sparse", "N5B8"), keys("auto", "N5B8")] {
        assert!(SimulationSpec::from_table(&fits, &ten).is_ok());
    }
    // Without panel centres (N4B5) the same sheet has 1,323 coordinates, within the bound; at
    // 12 x 12 it has 1,875, and 13 rows are refused as too many anyway.
    assert!(SimulationSpec::from_table(&keys("dense", "N4B5"), &ten).is_ok());
    assert!(SimulationSpec::from_table(&keys("dense", "N4B5"), &sheet_design(12, 12, "")).is_ok());
    let wide = sheet_design(12, 20, "");
    let err = SimulationSpec::from_table(&keys("dense", "N4B5"), &wide).expect_err("12 x 20 on N4B5").to_string();
    assert!(err.contains("a 12 x 20 sheet has"), "{err}");
}

/// Without fold hinges nothing keeps a sheet's creases from folding its panels flat onto each
/// other: two rows squeezed with strings and panels only fold so at no energy (1.7e-25 N·mm at
/// 43.2 mm, 4 of its 10 creases flat) and the path is lost soon after. The error says the hinges
/// are missing, beside the panels' stiffness it names for any lost path; with them the same
/// sheet runs to its end.
#[test]
fn a_sheet_without_fold_hinges_that_loses_its_path_says_they_are_missing() {
    let design = sheet_design(2, 1, "");
    let keys = |effects: &str| {
        format!(
            "effects = [{effects}\"strings\", \"panel_bending\", \"panel_stretching\"]\nbending_ratio = 1000\nincrements = 20\n"
        )
    };
    let err = simulate(&design, &spec(&design, &keys("")), &mut unwatched).expect_err("the path is lost");
    assert!(matches!(err, SimulationError::LostPath { creases_free: true, .. }), "{err:?}");
    assert!(err.to_string().ends_with("The scene lists no fold_hinges, so nothing keeps its creases from folding the panels flat onto each other, as a sheet's rows can at no energy; add fold_hinges"), "{err}");
    let run = simulate(&design, &spec(&design, &keys("\"fold_hinges\", ")), &mut unwatched).expect("with fold hinges");
    assert_eq!(run.increments.len(), 21);
}

/// A sheet's loading ends are its length, the sum of its rows' L: a length beyond the range its
/// rows fold flat at either end of is refused with the sheet's range, named as the sheet's.
#[test]
fn a_sheet_loading_end_beyond_its_range_is_refused_with_the_sheets_range() {
    let design = sheet_design(3, 2, "");
    let cell = MorphCell::of(design.pattern());
    let (low, high) = cell.path_bounds();
    let (shortest, longest) = (3.0 * cell.length_at(low), 3.0 * cell.length_at(high));
    let keys = |from: f64| -> SimulationTable {
        toml::from_str(&format!("{SOFT_PANELS}increments = 10\nfrom = {from}\nto = \"reverted\"\n")).unwrap()
    };
    // A length inside one cell's range but short of the sheet's.
    let short = shortest - 1.0;
    assert!(short > cell.length_at(low) && short < cell.length_at(high));
    let err = SimulationSpec::from_table(&keys(short), &design).expect_err("short of the sheet's range").to_string();
    let range =
        format!("must lie between {shortest:.3} mm and {longest:.3} mm, the sheet's length, where its rows fold flat");
    assert!(err.contains("simulation.from") && err.contains(&range), "{err}");
    assert!(SimulationSpec::from_table(&keys(0.5 * (shortest + longest)), &design).is_ok());
}

/// A sheet's scene with an effect the rigid sheet has not (gravity) is not compared with it: the
/// summary says so rather than print a deviation of nothing, and the CSV's rigid columns are
/// empty.
#[test]
fn a_sheet_with_gravity_has_no_rigid_reference_and_says_so() {
    let scene = scene_file(
        "gravity.toml",
        &format!(
            "{SHEET_PATTERN}[tessellation]\nrows = 2\ncolumns = 2\n[simulation]\n\
             effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\", \"gravity\"]\n\
             bending_ratio = 1e5\nincrements = 4\nto = 55.0\n"
        ),
    );
    let (output, out) = simulate_into(&scene, "gravity-out");
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{stdout}{}", String::from_utf8_lossy(&output.stderr));
    assert!(stdout.contains("against the rigid model: no rigid state to compare"), "{stdout}");
    assert!(!stdout.contains("within 0.00 %"), "{stdout}");
    let csv = std::fs::read_to_string(out.join("gravity-simulation.csv")).unwrap();
    assert!(csv.lines().skip(1).all(|line| line.contains(",,")), "{csv}");
}

/// A jump reports the force of the state it lands on: with the length held, the energy along
/// the branch landed on changes by the force's work, so from the landing to the increment's end
/// the energy changes by the trapezoid of the landing's force and the end's, to the rule's
/// error. The uniform 4 × 3 template at K_b/K_f = 10⁵ in 120 increments: within 0.12 % at its
/// five jumps; the force the sheet left would be off by 30 to 350 %.
#[test]
fn a_jump_reports_the_force_of_the_state_it_lands_on() {
    let run = squeezed_uniform_template(120);
    let mut checked = 0;
    for after in run.increments.iter().filter(|step| step.jumps.len() == 1) {
        let jump = after.jumps[0];
        assert!(jump.force_before.is_finite() && jump.force_after.is_finite(), "{jump:?}");
        let step = after.length - jump.length;
        let work = 0.5 * (jump.force_after + after.force) * step;
        let largest_work = jump.force_after.abs().max(after.force.abs()) * step.abs();
        let change = after.energy() - jump.energy_after;
        assert!((change - work).abs() <= 0.01 * largest_work, "{jump:?}: {change} N*mm against the work {work} N*mm");
        checked += 1;
    }
    assert!(checked >= 4, "{checked} increments with one jump");
}

/// The summary's peak energy is the loading's highest, the states just before its jumps
/// included: the uniform 4 × 3 template at K_b/K_f = 10⁵ holds 1178.1 N·mm just before its last
/// snap, at 57.33 mm, between two increments' ends, and the summary said 1073.5 N·mm, the highest
/// of those ends.
#[test]
fn the_peak_energy_counts_the_states_just_before_the_jumps() {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/templates/sheets/uniform-4x3.toml")).unwrap();
    let scene = scene_file(
        "uniform-stiff-panels.toml",
        &format!(
            "{text}\n[simulation]\neffects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\n\
             bending_ratio = 1e5\noutputs = [\"csv\"]\n"
        ),
    );
    let (output, out) = simulate_into(&scene, "uniform-stiff-panels-out");
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{stdout}{}", String::from_utf8_lossy(&output.stderr));
    let column = |file: &str, name: &str| csv_column(&std::fs::read_to_string(out.join(file)).unwrap(), name);
    let held = column("uniform-4x3-simulation.csv", "energy_Nmm");
    let before_jumps = column("uniform-4x3-jumps.csv", "energy_before_Nmm");
    let highest_end = held.iter().copied().fold(f64::MIN, f64::max);
    let highest = before_jumps.iter().copied().fold(highest_end, f64::max);
    assert!(highest > highest_end, "a state before a jump is the highest here: {highest} against {highest_end}");
    let said = stdout.lines().find_map(|line| line.trim().strip_prefix("peak energy ")).expect("the peak energy");
    let said: f64 = said.split_whitespace().next().unwrap().parse().unwrap();
    assert!((said - highest).abs() < 1e-4, "peak energy {said} N*mm against {highest} N*mm");
}

/// The load curves pass through each jump's states, so that a plotted curve drops at the snap's
/// own length: squeezed, the lengths never grow along them, and each jump is a vertical step
/// from the energy it left to the one it landed on.
#[test]
fn the_load_curve_drops_at_each_jumps_own_length() {
    let run = squeezed_uniform_template(120);
    let points = run.load_points();
    let jumps: Vec<_> = run.increments.iter().flat_map(|step| &step.jumps).collect();
    assert!(jumps.len() >= 4, "{jumps:?}");
    assert_eq!(points.len(), run.increments.len() + 2 * jumps.len());
    assert!(points.windows(2).all(|pair| pair[1].0 <= pair[0].0), "squeezed: the length never grows");
    for jump in jumps {
        let at = points.iter().position(|p| p.0 == jump.length && p.1 == jump.energy_before).expect("the state left");
        assert_eq!(points[at + 1], (jump.length, jump.energy_after, jump.force_after));
        assert_eq!(points[at].2, jump.force_before);
    }
}

/// The uniform 4 × 3 template with panels `bending_ratio` times stiffer than its hinges in
/// bending, pressed by a force from rest to `to` (a length in mm, or "reverted") in 30
/// increments: the design, the scene's
/// keys without the loading, and the run.
fn pressed_uniform_template(bending_ratio: f64, to: &str) -> (Design, String, SimulationRun) {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/templates/sheets/uniform-4x3.toml")).unwrap();
    let design = Design::from_toml(&text, "uniform-4x3").unwrap();
    let keys = format!(
        "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\nbending_ratio = {bending_ratio}\n"
    );
    let scene = spec(&design, &format!("{keys}loading = \"force\"\nto = {to}\nincrements = 30\n"));
    let run = simulate(&design, &scene, &mut unwatched).expect("the pressed sheet runs");
    (design, keys, run)
}

/// A sheet pressed by a force across its width, its first row's Y ends moving together, passes
/// through the states its length prescribed holds: at every step of the force-controlled path up
/// to its snap, the displacement-controlled one at the same length carries the same force and
/// energy, to the solvers' tolerance. The stiff uniform template's push peaks at 104.2 mm, 24 mm
/// before its first row snaps with L held: the sheet under a weight snaps there, at the largest
/// push its length prescribed meets (0.1 % beyond it, as released), and with L held the push
/// falls beyond.
#[test]
fn a_sheet_pressed_by_a_force_follows_the_states_its_length_holds() {
    let (design, keys, pressed) = pressed_uniform_template(1e5, "100");
    let model = sheet_model(&design, &keys);
    let mut held = PathFollower::new(&model, 1e-9);
    let mut state = held.rest();
    let [snap] = &pressed.dead_load_snaps[..] else { panic!("one snap: {:?}", pressed.dead_load_snaps) };
    let weight = -snap.force;
    let largest_energy = pressed.increments.iter().map(|step| step.energies.total().abs()).fold(0.0, f64::max);
    let before_snap = pressed.increments.iter().take_while(|step| step.length >= snap.from).skip(1);
    let mut largest_push: f64 = 0.0;
    for step in before_snap {
        state = held.advance(state, step.length).expect("the length holds the branch");
        assert!(state.stable && step.stable, "stable at {} mm", step.length);
        let (force, energy) = (held.force(&state), state.energy());
        assert!(
            (force - step.force).abs() <= 1e-6 * weight,
            "{} mm: {force} N held, {} N pressed",
            step.length,
            step.force
        );
        assert!(
            (energy - step.energies.total()).abs() <= 1e-6 * largest_energy,
            "{} mm: {energy} N·mm held, {} N·mm pressed",
            step.length,
            step.energies.total()
        );
        largest_push = largest_push.max(-force);
    }
    assert!((snap.from - 104.2).abs() < 0.1, "the sheet snaps from {} mm", snap.from);
    assert!(weight >= largest_push && weight <= largest_push * (1.0 + 1.1e-3), "{weight} N against {largest_push} N");
    let beyond = held.advance(state, snap.from - 0.5).expect("the length holds the branch on");
    assert!(-held.force(&beyond) < largest_push, "the push falls beyond the snap: {} N", held.force(&beyond));
}

/// A sheet pressed by a dead weight from rest to its reverted length snaps wherever its path
/// turns unstable under the weight, and lands on a state stable under it, of lower potential
/// `U − P·L`, carrying it, and held there with its length prescribed as well: with L held there
/// the sheet stays in that state and needs the weight's force. The loading goes on from each
/// landing, so that the weight only grows. Measured, not assumed: with panels 10⁵ times stiffer
/// than the hinges in bending, 32.1 N reverts every row at once, past the reverted length; with
/// panels 1000 times stiffer, the rows snap one at a time, the first at 24.6 N, then the third
/// and the fourth, and the weight that reverts the second, 120.2 N, presses the sheet through
/// flat: its descent goes on to 36.32 mm, short of the 36.60 mm where the rows fold flat.
#[test]
fn a_sheet_pressed_by_a_dead_weight_lands_where_the_weight_is_carried() {
    use RowBranch::{Expanded as E, Reverted as R};
    let one_at_a_time = vec![[R, E, E, E], [R, E, R, E], [R, E, R, R]];
    for (bending_ratio, rows_landed, through_flat) in [(1e5, vec![[R; 4]], false), (1e3, one_at_a_time, true)] {
        let (design, keys, pressed) = pressed_uniform_template(bending_ratio, "\"reverted\"");
        assert!(pressed.limit_points.is_empty(), "a sheet's snaps are its landings");
        let (landings, last) = match through_flat {
            true => (&pressed.dead_load_snaps[..pressed.dead_load_snaps.len() - 1], pressed.dead_load_snaps.last()),
            false => (&pressed.dead_load_snaps[..], None),
        };
        if let Some(last) = last {
            assert_eq!(pressed.end, PathEnd::NotLanded);
            let cell = MorphCell::of(design.pattern());
            let shortest = 4.0 * cell.length_at(cell.path_bounds().0);
            assert!(
                last.landing.is_none() && last.past_flat.is_some_and(|l| l < shortest),
                "{last:?} past {shortest} mm"
            );
        } else {
            assert_eq!(pressed.end, PathEnd::Reached);
        }
        let landed: Vec<Vec<RowBranch>> = landings
            .iter()
            .map(|snap| pressed.row_branches(snap.landing.as_ref().expect("a stable landing")))
            .collect();
        assert_eq!(landed, rows_landed, "{bending_ratio}: the rows landed on, row 1 first, snap by snap");
        let model = sheet_model(&design, &keys);
        let mut held = PathFollower::new(&model, 1e-9);
        let mut weight = 0.0;
        for snap in landings {
            let landing = snap.landing.as_ref().unwrap();
            assert!(-snap.force > weight, "{bending_ratio}: the weight grows, {} N after {weight} N", -snap.force);
            weight = -snap.force;
            assert!(landing.stable, "{bending_ratio}: stable under the weight at {} mm", landing.length);
            assert!(
                (landing.force - snap.force).abs() <= 1e-9 * weight,
                "{} N against {} N",
                landing.force,
                snap.force
            );
            let released =
                pressed.increments.iter().find(|step| step.length == snap.from).expect("released from a step");
            assert!(released.stable, "released from a stable state");
            let potential = |step: &Increment| step.energy() - snap.force * step.length;
            assert!(potential(landing) < potential(released), "the potential falls");
            let coordinates = DVector::from_iterator(
                3 * landing.positions.len(),
                landing.positions.iter().flat_map(|p| p.iter().copied()),
            );
            let state = held.settle(coordinates, landing.length).expect("a state with L held");
            let moved =
                state.positions().iter().zip(&landing.positions).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max);
            assert!(state.stable && moved < 1e-6, "{bending_ratio}: with L held the landing moves {moved:e} mm");
            assert!((held.force(&state) - snap.force).abs() <= 1e-6 * weight, "{} N with L held", held.force(&state));
        }
        assert!(
            pressed.increments.iter().all(|step| step.stable),
            "{bending_ratio}: only stable states under the weight"
        );
    }
}

/// A weight more than any state short of folding flat carries presses the sheet through flat,
/// and the loading says so instead of reporting the descent's state: a random 3 × 1 sheet
/// (found by a scan of small sheets under force) turns unstable under 3.19 N 1.6 mm from rest,
/// where its rows start to part, and its descent goes on past where its rows fold flat, to
/// negative L. With L held, the sheet carries that much push nowhere more than a millimetre
/// further on but where its panels pass through each other.
#[test]
fn a_weight_no_state_short_of_flat_carries_presses_the_sheet_through_flat() {
    let design = "[pattern]\nalpha = 52.149\nbeta = 37.171\na = 19.813\nc = 21.919\nrest_psi = 32.030\n\
                  [tessellation]\nrows = 3\ncolumns = 1\n";
    let scene = |loading: &str| {
        format!(
            "[simulation]\neffects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\n\
             bending_ratio = 100\nincrements = 30\nloading = \"{loading}\"\noutputs = [\"csv\"]\n"
        )
    };
    let (output, out) =
        simulate_into(&scene_file("through-flat.toml", &format!("{design}{}", scene("force"))), "through-flat");
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{stdout}{}", String::from_utf8_lossy(&output.stderr));
    assert!(
        stdout.contains("past where the sheet folds flat") && stdout.contains("lands nowhere it can rest"),
        "{stdout}"
    );
    let snaps = std::fs::read_to_string(out.join("through-flat-snaps.csv")).unwrap();
    let [snap] = snaps.lines().skip(1).collect::<Vec<_>>()[..] else { panic!("{snaps}") };
    let fields: Vec<&str> = snap.split(',').collect();
    let (from, weight): (f64, f64) = (fields[0].parse().unwrap(), -fields[2].parse::<f64>().unwrap());
    assert_eq!(fields[1], "", "no landing: {snap}");
    let (output, out) = simulate_into(
        &scene_file("through-flat-held.toml", &format!("{design}{}", scene("displacement"))),
        "through-flat-held",
    );
    assert!(output.status.success());
    let csv = std::fs::read_to_string(out.join("through-flat-held-simulation.csv")).unwrap();
    let (lengths, forces, crossings) =
        (csv_column(&csv, "L_mm"), csv_column(&csv, "force_N"), csv_column(&csv, "panel_crossings"));
    for ((length, force), crossing) in lengths.iter().zip(&forces).zip(&crossings) {
        if *length < from - 1.0 && -force >= weight {
            assert!(*crossing > 0.0, "at {length} mm a state carries {} N of the {weight} N weight", -force);
        }
    }
}
