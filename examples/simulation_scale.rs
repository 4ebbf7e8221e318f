//! What the bar-and-hinge model costs at sheet scale, dense against sparse.
//!
//! `cargo run --release --example simulation_scale` writes `docs/simulation-scale.md`: for
//! sheets of 1 × 1 to 12 × 64 cells on the N5B8 mesh (a design has at most 12 rows, for
//! `check`'s 2^rows patterns, so 12 × 21 stands for 16 × 16 and 12 × 64 is the largest sheet
//! there is), their coordinates and stored entries, the time of one Newton iteration (assembly,
//! factorization, solve) with the dense and the sparse solver, the time per increment of a stiff
//! sheet's loading, how many of its states are unstable, and the process's peak memory; the
//! fitted growth of the sparse iteration's time with the coordinates; square sheets up to
//! 32 × 32 cells, past a design's rows, without strings, and the largest one's whole loading; a
//! 10 × 10 sheet's loading in 55 increments beside MERLIN2's time for a 10 × 10 Miura sheet; and
//! the uniform template's whole loading at 10 × 10 cells in 120 increments.

use morphcut::design::MAX_ROWS;
use morphcut::design::{Design, SimulationTable};
use morphcut::pattern::{MorphCell, Tessellation, sheet_positions};
use morphcut::simulation::{
    BarHingeModel, CellMesh, PathFollower, SPARSE_FROM_DOFS, SimulationRun, SimulationSpec, simulate, unwatched,
};
use std::fmt::Write as _;
use std::time::Instant;

/// The scene: every panel effect, panels a hundred times stiffer than the hinges.
const KEYS: &str = "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\n\
                    bending_ratio = 100\n";
/// Each increment shortens every row by this much (mm): the loading of an issue's 120
/// increments covers 6 mm per row, from rest towards the branch point.
const STEP_PER_ROW: f64 = 0.05;
/// The sheets timed, rows × columns, and the increments timed on each (fewer on the largest).
/// The Newton iterations an increment takes change along the loading (on the 12 × 21 sheet,
/// 22 and 53 for the first two, then 11, 10, 9 and 8), so a few increments would not tell a
/// loading's cost.
const SHEETS: [([usize; 2], usize); 6] =
    [([1, 1], 20), ([2, 2], 20), ([4, 4], 20), ([8, 8], 20), ([12, 21], 20), ([12, 64], 10)];
/// The square sheets built past a design's rows, and the increments timed on each.
const SQUARE_SHEETS: [usize; 4] = [4, 8, 16, 32];
/// See [`SQUARE_SHEETS`].
const SQUARE_INCREMENTS: usize = 10;
/// Increments of the largest square sheet's whole loading, the issue's.
const WHOLE_LOADING_INCREMENTS: usize = 120;
/// Largest sheet the dense solver is timed on: its factorization grows as the cube.
const DENSE_UP_TO_DOFS: usize = 2500;
/// The crossover is searched on sheets this small.
const CROSSOVER_SHEETS: [[usize; 2]; 5] = [[1, 1], [1, 2], [2, 2], [2, 3], [3, 3]];

fn design(rows: usize, columns: usize) -> Design {
    let text = format!(
        "[pattern]\nalpha = 60\nbeta = 45\na = 25\nc = 20\nrest_psi = 60\n[tessellation]\nrows = {rows}\ncolumns = {columns}\n"
    );
    Design::from_toml(&text, "sheet").expect("a valid sheet")
}

/// The model of a `side` × `side` sheet of `cell_design`'s cell at rest, with every effect of
/// [`KEYS`] but the strings, whose bands a design holds for at most [`MAX_ROWS`] rows.
fn stringless_sheet(cell_design: &Design, side: usize) -> BarHingeModel {
    let keys = format!("{}solver = \"sparse\"\nincrements = 1\n", KEYS.replace("\"strings\", ", ""));
    let table: SimulationTable = toml::from_str(&keys).expect("scene TOML");
    let scene = SimulationSpec::from_table(&table, cell_design).expect("valid scene");
    let cell = MorphCell::of(cell_design.pattern());
    let pattern = Tessellation::sheet(side, side);
    let (vertices, _) = sheet_positions(&cell, &pattern, &vec![cell.at(cell.rest_s()); side], &vec![1.0; side]);
    let mesh = CellMesh::of(pattern, &vertices, scene.mesh);
    let positions = mesh.node_positions(&vertices);
    BarHingeModel::on_mesh(cell_design, &scene, mesh, positions)
}

fn model(design: &Design, solver: &str) -> BarHingeModel {
    // The loading is driven here, increment by increment; the scene's own increments only have
    // to pass its time limit on the largest sheet.
    let keys = format!("{KEYS}solver = \"{solver}\"\nincrements = 1\n");
    let table: SimulationTable = toml::from_str(&keys).expect("scene TOML");
    let scene = SimulationSpec::from_table(&table, design).expect("valid scene");
    BarHingeModel::of_sheet(design, &scene)
}

/// `simulate` of `design` with the scene `keys`, as the command runs it: the run, its seconds
/// and its jumps.
fn timed_simulation(design: &Design, keys: &str) -> (SimulationRun, f64, usize) {
    let table: SimulationTable = toml::from_str(keys).expect("scene TOML");
    let scene = SimulationSpec::from_table(&table, design).expect("valid scene");
    let start = Instant::now();
    let run = simulate(design, &scene, &mut unwatched).expect("the sheet's loading runs");
    let seconds = start.elapsed().as_secs_f64();
    let jumps = run.increments.iter().map(|step| step.jumps.len()).sum();
    (run, seconds, jumps)
}

/// A loading's cost and how many of its states are unstable.
struct Timed {
    /// Seconds per Newton iteration.
    per_iteration: f64,
    /// Seconds per increment.
    per_increment: f64,
    iterations: usize,
    /// States reached at the increments' ends that the stiffness calls unstable: the path the
    /// time is of has left the sheet's stable branch there.
    unstable: usize,
}

/// The cost of `increments` increments of the loading, from rest, and its states' stability.
fn loading(model: &BarHingeModel, rows: usize, increments: usize) -> Timed {
    let mut solver = PathFollower::new(model, 1e-9);
    let mut state = solver.rest();
    let rest = solver.length(&state);
    let mut unstable = 0;
    let start = Instant::now();
    for k in 1..=increments {
        let length = rest - STEP_PER_ROW * rows as f64 * k as f64;
        state = solver.advance(state, length).expect("the stiff sheet follows the loading");
        unstable += usize::from(!state.stable);
    }
    let seconds = start.elapsed().as_secs_f64();
    let iterations = solver.newton_iterations.max(1);
    Timed {
        per_iteration: seconds / iterations as f64,
        per_increment: seconds / increments as f64,
        iterations,
        unstable,
    }
}

/// A sparse sheet's size and the cost of its first `increments` increments, with the process's
/// peak memory after them.
struct SheetTiming {
    dofs: usize,
    entries: usize,
    per_iteration: f64,
    per_increment: f64,
    iterations_per_increment: f64,
    unstable: usize,
    memory: String,
}

impl SheetTiming {
    fn of(model: &BarHingeModel, rows: usize, increments: usize) -> SheetTiming {
        let Timed { per_iteration, per_increment, iterations, unstable } = loading(model, rows, increments);
        SheetTiming {
            dofs: 3 * model.mesh().node_count,
            entries: model.pattern().map_or(0, |p| p.entries()),
            per_iteration,
            per_increment,
            iterations_per_increment: iterations as f64 / increments as f64,
            unstable,
            memory: peak_memory_mib().map_or("—".to_string(), |m| format!("{m:.0} MiB")),
        }
    }
}

/// The process's peak resident memory (MiB), from /proc.
fn peak_memory_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|line| line.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}

/// The least-squares slope of ln(time) against ln(dofs).
fn growth_exponent(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (sx, sy) = points.iter().fold((0.0, 0.0), |(a, b), (x, y)| (a + x.ln(), b + y.ln()));
    let (mx, my) = (sx / n, sy / n);
    let (num, den) = points
        .iter()
        .fold((0.0, 0.0), |(num, den), (x, y)| (num + (x.ln() - mx) * (y.ln() - my), den + (x.ln() - mx).powi(2)));
    num / den
}

fn main() {
    let mut out = String::new();
    writeln!(out, "# What the bar-and-hinge model costs at sheet scale\n").unwrap();
    writeln!(
        out,
        "Written by `cargo run --release --example simulation_scale` on this project's 2-core machine. \
         Scene: fold hinges, strings, panel bending (K_b/K_f = 100) and stretching, N5B8 mesh; the sheet \
         pressed as between two plates, from rest, every row shortened by {STEP_PER_ROW} mm per increment, \
         Newton to 1e-9 mm. \
         One Newton iteration is an assembly, a factorization and a solve.\n"
    )
    .unwrap();

    writeln!(out, "## Dense or sparse: the crossover\n").unwrap();
    writeln!(out, "| sheet | coordinates | dense, per iteration | sparse, per iteration |").unwrap();
    writeln!(out, "|---|---|---|---|").unwrap();
    let mut crossover = None;
    for [rows, columns] in CROSSOVER_SHEETS {
        let design = design(rows, columns);
        let (dense, sparse) = (model(&design, "dense"), model(&design, "sparse"));
        let dofs = 3 * dense.mesh().node_count;
        // Best of five, 20 increments each.
        let best = |model: &BarHingeModel| {
            (0..5).map(|_| loading(model, rows, 20).per_iteration).fold(f64::INFINITY, f64::min)
        };
        let (d, s) = (best(&dense), best(&sparse));
        if s < d && crossover.is_none() {
            crossover = Some(dofs);
        }
        writeln!(out, "| {rows} × {columns} | {dofs} | {:.3} ms | {:.3} ms |", d * 1e3, s * 1e3).unwrap();
        println!("crossover {rows}x{columns}: {dofs} dofs, dense {:.3} ms, sparse {:.3} ms", d * 1e3, s * 1e3);
    }
    match crossover {
        Some(dofs) => writeln!(
            out,
            "\nThe sparse solver is the faster from {dofs} coordinates on in this run. Run to run, the sheets \
             near the crossover come out either way; `solver = \"auto\"` turns sparse at {SPARSE_FROM_DOFS} coordinates.\n"
        )
        .unwrap(),
        None => writeln!(out, "\nThe dense solver is the faster on every sheet above.\n").unwrap(),
    }

    writeln!(out, "## Sheets\n").unwrap();
    writeln!(
        out,
        "| sheet | coordinates | stored entries | dense, per iteration | sparse, per iteration | sparse, per increment | iterations per increment | unstable states | sparse, 120 increments (estimated) | peak memory |"
    )
    .unwrap();
    writeln!(out, "|---|---|---|---|---|---|---|---|---|---|").unwrap();
    let mut growth = Vec::new();
    for ([rows, columns], increments) in SHEETS {
        let design = design(rows, columns);
        let sparse = model(&design, "sparse");
        let dense = if 3 * sparse.mesh().node_count <= DENSE_UP_TO_DOFS {
            format!("{:.3} ms", loading(&model(&design, "dense"), rows, 2).per_iteration * 1e3)
        } else {
            "—".to_string()
        };
        let SheetTiming { dofs, entries, per_iteration, per_increment, iterations_per_increment, unstable, memory } =
            SheetTiming::of(&sparse, rows, increments);
        if rows >= 4 {
            growth.push((dofs as f64, per_iteration));
        }
        writeln!(
            out,
            "| {rows} × {columns} | {dofs} | {entries} | {dense} | {:.3} ms | {:.3} ms | {iterations_per_increment:.1} | {unstable} of {increments} | {:.2} s | {memory} |",
            per_iteration * 1e3,
            per_increment * 1e3,
            per_increment * 120.0
        )
        .unwrap();
        println!(
            "{rows}x{columns}: {dofs} dofs, {:.3} ms per iteration, {:.3} ms per increment",
            per_iteration * 1e3,
            per_increment * 1e3
        );
    }
    writeln!(
        out,
        "\nPeak memory is the process's (VmHWM), measured after each sheet, so it holds the largest sheet so far. \
         A state is counted unstable where its stiffness has a negative eigenvalue: the loading here goes on from \
         it along its branch, where `morphcut simulate` would jump, so a sheet's iterations per increment there \
         are those of a path `simulate` does not follow, and its time per iteration is the sheet's all the same. \
         The sparse iteration's time grows as DOF^{:.2} from 4 × 4 to 12 × 64 (least squares on ln t against ln DOF).\n",
        growth_exponent(&growth)
    )
    .unwrap();

    writeln!(out, "## Square sheets up to 32 × 32, without strings\n").unwrap();
    writeln!(
        out,
        "A design has at most {MAX_ROWS} rows, each with its bands, so no design makes a 16 × 16 or 32 × 32 sheet. \
         Their bar-and-hinge models are built here from the cell's pattern on the sheet's mesh \
         (`BarHingeModel::on_mesh`), with every effect but the strings, and loaded as above, \
         {SQUARE_INCREMENTS} increments each.\n"
    )
    .unwrap();
    writeln!(
        out,
        "| sheet | coordinates | stored entries | sparse, per iteration | sparse, per increment | iterations per increment | unstable states | peak memory |"
    )
    .unwrap();
    writeln!(out, "|---|---|---|---|---|---|---|---|").unwrap();
    let cell_design = design(1, 1);
    let mut square_growth = Vec::new();
    for side in SQUARE_SHEETS {
        let model = stringless_sheet(&cell_design, side);
        let SheetTiming { dofs, entries, per_iteration, per_increment, iterations_per_increment, unstable, memory } =
            SheetTiming::of(&model, side, SQUARE_INCREMENTS);
        square_growth.push((dofs as f64, per_iteration));
        writeln!(
            out,
            "| {side} × {side} | {dofs} | {entries} | {:.3} ms | {:.3} ms | {iterations_per_increment:.1} | {unstable} of {SQUARE_INCREMENTS} | {memory} |",
            per_iteration * 1e3,
            per_increment * 1e3
        )
        .unwrap();
        println!("{side}x{side} without strings: {dofs} dofs, {:.3} ms per iteration", per_iteration * 1e3);
    }
    writeln!(
        out,
        "\nThe iteration's time grows as DOF^{:.2} from 4 × 4 to 32 × 32.\n",
        growth_exponent(&square_growth)
    )
    .unwrap();
    // The target is the whole loading, whose increments cost unlike its first ones.
    let side = SQUARE_SHEETS[SQUARE_SHEETS.len() - 1];
    let largest = stringless_sheet(&cell_design, side);
    let Timed { per_increment, iterations, unstable, .. } = loading(&largest, side, WHOLE_LOADING_INCREMENTS);
    let seconds = per_increment * WHOLE_LOADING_INCREMENTS as f64;
    writeln!(
        out,
        "The {side} × {side} sheet's whole loading, {WHOLE_LOADING_INCREMENTS} increments as above: {iterations} Newton \
         iterations, {seconds:.1} s, against the 30 s aimed at, {unstable} of its states unstable; the process peaked \
         at {}.\n",
        peak_memory_mib().map_or("—".to_string(), |m| format!("{m:.0} MiB"))
    )
    .unwrap();
    println!("{side}x{side} without strings, {WHOLE_LOADING_INCREMENTS} increments: {seconds:.1} s");

    writeln!(out, "## A 10 × 10 sheet in 55 increments\n").unwrap();
    let design = design(10, 10);
    let sparse = model(&design, "sparse");
    let dofs = 3 * sparse.mesh().node_count;
    let follower = PathFollower::new(&sparse, 1e-9);
    let rest = follower.length(&follower.rest());
    // The same loading as above, 0.05 mm per row and increment, run as `simulate` runs it: the
    // pressed sheet's branch ends on the way, and the run jumps there.
    let keys = format!("{KEYS}solver = \"sparse\"\nincrements = 55\nto = {}\n", rest - 55.0 * 10.0 * STEP_PER_ROW);
    let (run, seconds, jumps) = timed_simulation(&design, &keys);
    writeln!(
        out,
        "{dofs} coordinates, 55 increments as `simulate` runs them ({jumps} of them jumps), {} Newton iterations: \
         {seconds:.2} s. MERLIN2 (sparse MATLAB/Octave) took 95 s for a 10 × 10 Miura sheet of 2,523 coordinates \
         in 55 increments on this kind of machine, as the issue reports: as many coordinates on the same mesh, \
         another pattern and loading.",
        run.newton_iterations
    )
    .unwrap();
    println!("10x10, 55 increments: {seconds:.2} s");

    writeln!(out, "\n## A 10 × 10 sheet's whole loading in 120 increments\n").unwrap();
    let template = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/templates/sheets/uniform-4x3.toml"))
        .expect("the uniform template");
    let ten = template.replace("rows = 4 ", "rows = 10 ").replace("columns = 3 ", "columns = 10 ");
    let design = Design::from_toml(&ten, "uniform-10x10").expect("the template at 10 x 10");
    let shape = (design.tessellation().rows, design.tessellation().columns);
    assert_eq!(shape, (10, 10), "the template's rows and columns replaced");
    let (run, seconds, jumps) = timed_simulation(&design, &format!("{KEYS}increments = 120\n"));
    writeln!(
        out,
        "The uniform template (`templates/sheets/uniform-4x3.toml`) at 10 rows and 10 columns, {} coordinates, \
         squeezed from rest to the length of every row reverted in 120 increments as `simulate` runs it ({jumps} jumps; \
         the loading went back to {} of them, where the descent from the rigid shape behind the path landed lower; \
         at most {} such descents behind the path at once), {} Newton iterations: {seconds:.2} s, against the 1 s \
         aimed at.",
        3 * run.mesh.node_count,
        run.jumps_gone_back,
        run.descents_behind_at_most,
        run.newton_iterations
    )
    .unwrap();
    println!("10x10 template, 120 increments: {seconds:.2} s");

    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/simulation-scale.md");
    std::fs::write(path, out).expect("docs/simulation-scale.md written");
    println!("wrote {path}");
}
