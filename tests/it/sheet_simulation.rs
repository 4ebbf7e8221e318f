//! The bar-and-hinge model on sheets (issue 15, so far): a 1 × 1 sheet is today's cell
//! simulation, very stiff panels follow the rigid sheet model along the loading of an
//! all-expanded sheet, up to the branch point where its rows could part, and a sheet large
//! enough takes the sparse solver and follows the dense solver's path.

use morphcut::design::{Design, SimulationTable};
use morphcut::mechanics::SheetModel;
use morphcut::pattern::MorphCell;
use morphcut::simulation::{BarHingeModel, PathFollower, SimulationSpec, simulate};

/// Stiff panels must match the rigid model this closely (fraction of the largest energy and
/// force along the loading): the 1 %.
const STIFF_PANEL_TOL: f64 = 0.01;

/// Panels stiff enough that the sheet's own compliance stays well inside the tolerance: with
/// K_b/K_f = 1e5 and E_p = 1e6 MPa (enough for one cell) a 2 x 3 sheet is already 2 % softer,
/// with these 2e-4 of the largest force.
const STIFF: &str = "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\n\
                     bending_ratio = 1e7\npanel_modulus = 1e8\n";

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

#[test]
fn a_one_by_one_sheet_is_the_cells_simulation() {
    let design = sheet_design(1, 1, "");
    let keys = format!("{STIFF}increments = 20\nto = 20.0");
    let model = sheet_model(&design, &keys);
    let table: SimulationTable = toml::from_str(&keys).unwrap();
    let cell_run = simulate(&design, &SimulationSpec::from_table(&table, &design).unwrap(), &mut |_, _| {}).unwrap();
    let mut solver = PathFollower::new(&model, 1e-9);
    let mut state = solver.rest();
    for step in &cell_run.increments[1..] {
        state = solver.advance(state, step.length).unwrap();
        assert!((state.energy() - step.energy()).abs() <= 1e-9 * step.energy().abs().max(1.0), "L = {}", step.length);
        assert!((solver.force(&state) - step.force).abs() <= 1e-9 * step.force.abs().max(1.0), "L = {}", step.length);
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

/// Gravity on a sheet: every cell carries its layers, so a 4 x 3 sheet of the large-panel design
/// weighs twelve of its cells; held as a cell is, it sags under that weight at rest.
#[test]
fn a_large_panel_sheet_weighs_twelve_cells_and_sags_at_rest() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/templates/large-panels.toml")).unwrap();
    let single = Design::from_toml(&text, "large-panels").unwrap();
    let sheet = Design::from_toml(&format!("{text}\n[tessellation]\nrows = 4\ncolumns = 3\n"), "large-panels").unwrap();
    let keys = "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\", \"gravity\"]\n\
                bending_ratio = 1000\n";
    let table: SimulationTable = toml::from_str(keys).unwrap();
    let cell_weight = simulate(&single, &SimulationSpec::from_table(&table, &single).unwrap(), &mut |_, _| {})
        .unwrap()
        .self_weight
        .unwrap()
        .weight;
    let model = sheet_model(&sheet, keys);
    let gravity = model.assemble(model.rest_positions()).gradient;
    // At rest every other effect is stress-free (the strings just taut, W_s = W0), so the
    // gradient is gravity's: −f, the weight along +z for gravity along −z.
    let sheet_weight: f64 = gravity.as_slice().chunks_exact(3).map(|g| g[2]).sum();
    assert!((sheet_weight / cell_weight - 12.0).abs() < 1e-9, "{sheet_weight} N against 12 x {cell_weight} N");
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
