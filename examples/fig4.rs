//! Fig. 4 of the paper reproduced: the default design's bar-and-hinge model with
//! K_b/K_f = 1, 10, 100 and 1000 against the analytical rigid model, and what the simulation's
//! accuracy costs in time (mesh, increments, Newton tolerance).
//!
//! `cargo run --release --example fig4` writes `docs/fig4.svg`, `docs/simulation-accuracy.md` and
//! `docs/effects.md` (what each effect and each loading costs on the template scene) and prints
//! the tables.

use morphcut::commands::deviation;
use morphcut::design::Mesh;
use morphcut::design::{Design, Effect, SimulationTable};
use morphcut::export::simulation_plot::{LoadCurve, load_curves_svg};
use morphcut::layers::{sheet_anchors, sheet_layers};
use morphcut::mechanics::{EnergyModel, SheetModel};
use morphcut::pattern::{CellVertex, Crease, MorphCell, Tessellation, sheet_positions};
use morphcut::simulation::{
    BarHingeModel, CellMesh, SimulationRun, SimulationSpec, nodal_weights, sheet_layer_patches, simulate,
};
use std::fmt::Write as _;
use std::time::Instant;

const ALL_EFFECTS: &str = r#"["fold_hinges", "strings", "panel_bending", "panel_stretching"]"#;
/// Timing repeats; the fastest is reported.
const REPEATS: usize = 5;

fn scene(design: &Design, keys: &str) -> SimulationSpec {
    let table: SimulationTable = toml::from_str(&format!("effects = {ALL_EFFECTS}\n{keys}")).expect("scene TOML");
    SimulationSpec::from_table(&table, design).expect("valid scene")
}

/// The run and its fastest wall time (ms).
fn timed(design: &Design, scene: &SimulationSpec) -> (SimulationRun, f64) {
    let mut best = f64::INFINITY;
    let mut result = None;
    for _ in 0..REPEATS {
        let start = Instant::now();
        let run = simulate(design, scene, &mut morphcut::simulation::unwatched).expect("the solver follows the path");
        best = best.min(start.elapsed().as_secs_f64() * 1e3);
        result = Some(run);
    }
    (result.expect("at least one repeat"), best)
}

fn rigid(design: &Design, run: &SimulationRun) -> Vec<(f64, f64)> {
    let model = EnergyModel::of(design);
    run.increments
        .iter()
        .map(|s| {
            let point = model.at(model.cell().s_at_length(s.length).expect("on the path"));
            (point.energy, point.force)
        })
        .collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let design = Design::default_design();
    let mut table = String::from(
        "| K_b/K_f | max. energy deviation | max. force deviation | energy below the rigid one | time (ms) |\n|---|---|---|---|---|\n",
    );
    let mut curves = Vec::new();
    for ratio in [1.0, 10.0, 100.0, 1000.0] {
        let (run, ms) = timed(&design, &scene(&design, &format!("bending_ratio = {ratio}")));
        let reference = rigid(&design, &run);
        let (du, df) = deviation(&run, &reference.iter().copied().map(Some).collect::<Vec<_>>());
        let below = run.increments.iter().zip(&reference).filter(|(s, r)| s.energy() <= r.0 + 1e-9).count();
        let _ = writeln!(
            table,
            "| {ratio} | {:.1} % | {:.1} % | {below} of {} increments | {ms:.1} |",
            du * 100.0,
            df * 100.0,
            run.increments.len()
        );
        if curves.is_empty() {
            curves.push(LoadCurve {
                label: "analytical (rigid panels)".into(),
                points: run.increments.iter().zip(&reference).map(|(s, r)| (s.length, r.0, r.1)).collect(),
                reference: true,
            });
        }
        curves.push(LoadCurve { label: format!("K_b/K_f = {ratio}"), points: run.load_points(), reference: false });
    }
    std::fs::create_dir_all("docs")?;
    let title = "Fig. 4 B-C reproduced: default design, N5B8, E_p = 1000 MPa, A_p = 15 mm^2";
    std::fs::write("docs/fig4.svg", load_curves_svg(title, &curves, &[], "cell length L (mm)", &[])?)?;
    println!("Deviation from the analytical model (of its largest energy and force magnitude):\n\n{table}");

    let accuracy = accuracy_study(&design);
    std::fs::write("docs/simulation-accuracy.md", &accuracy)?;
    println!("{accuracy}");
    let effects = effects_cost(&design);
    std::fs::write("docs/effects.md", &effects)?;
    println!("{effects}");
    println!("wrote docs/fig4.svg, docs/simulation-accuracy.md and docs/effects.md");
    Ok(())
}

/// Increments of the coarsest loading in the study; every other loading is a multiple of it, so
/// all runs share its lengths and are compared there.
const SHARED_POINTS: usize = 30;

/// Energy and force at the shared lengths.
fn at_shared_lengths(run: &SimulationRun) -> Vec<(f64, f64)> {
    let stride = (run.increments.len() - 1) / SHARED_POINTS;
    run.increments.iter().step_by(stride).map(|s| (s.energy(), s.force)).collect()
}

/// The largest energy and the two force extremes among a run's increments.
fn sampled_peaks(run: &SimulationRun) -> [f64; 3] {
    let energy = run.increments.iter().map(|s| s.energy()).fold(f64::MIN, f64::max);
    let (push, pull) = run.increments.iter().fold((0.0f64, 0.0f64), |(a, b), s| (a.min(s.force), b.max(s.force)));
    [energy, push, pull]
}

/// The study: each setting against a reference run (N5B8, 1920 increments, tolerance 1e-12 mm),
/// compared at the lengths all runs share, so the error is the path following's, not sampling's.
fn accuracy_study(design: &Design) -> String {
    let base = "bending_ratio = 100";
    let (reference, reference_ms) =
        timed(design, &scene(design, &format!("{base}\nincrements = 1920\ntolerance = 1e-12")));
    let reference_points = at_shared_lengths(&reference);
    let scale = |pick: fn(&(f64, f64)) -> f64| reference_points.iter().map(|p| pick(p).abs()).fold(0.0, f64::max);
    let (energy_scale, force_scale) = (scale(|p| p.0), scale(|p| p.1));
    let reference_peaks = sampled_peaks(&reference);
    let mut md = String::from("# What the simulation's accuracy costs in time\n\n");
    let _ = writeln!(
        md,
        "Written by `cargo run --release --example fig4` (fastest of {REPEATS} runs, this machine). The default design with \
         K_b/K_f = 100, driven from L0 to L2. Each row changes one setting of the template scene (N5B8, 120 increments, \
         tolerance 1e-9 mm) and is compared with a reference run of N5B8, 1920 increments and tolerance 1e-12 mm \
         ({reference_ms:.1} ms). Errors are the largest differences from the reference at the {} lengths every run \
         shares (L0 to L2 in {SHARED_POINTS} steps), relative to the reference's largest energy and force magnitude. The sampled peaks are the \
         largest energy and the force extremes among a run's increments, relative to the reference's.\n",
        SHARED_POINTS + 1
    );
    md += "| setting | energy error | force error | sampled peak energy | sampled push | sampled pull | Newton iterations | time (ms) | per increment (µs) | per Newton iteration (µs) |\n|---|---|---|---|---|---|---|---|---|---|\n";
    let rows: Vec<(String, String)> = [
        ("N5B8, 30 increments", "increments = 30"),
        ("N5B8, 60 increments", "increments = 60"),
        ("N5B8, 120 increments (template)", "increments = 120"),
        ("N5B8, 240 increments", "increments = 240"),
        ("N5B8, 480 increments", "increments = 480"),
        ("N4B5, 120 increments", "increments = 120\nmesh = \"N4B5\""),
        ("N4B5, 480 increments", "increments = 480\nmesh = \"N4B5\""),
        ("tolerance 1e-3 mm", "tolerance = 1e-3"),
        ("tolerance 1e-6 mm", "tolerance = 1e-6"),
        ("tolerance 1e-12 mm", "tolerance = 1e-12"),
    ]
    .into_iter()
    .map(|(label, keys)| (label.to_string(), format!("{base}\n{keys}")))
    .collect();
    for (label, keys) in rows {
        let spec = scene(design, &keys);
        let (run, ms) = timed(design, &spec);
        let points = at_shared_lengths(&run);
        let error = |pick: fn(&(f64, f64)) -> f64, scale: f64| {
            points.iter().zip(&reference_points).map(|(p, r)| (pick(p) - pick(r)).abs()).fold(0.0, f64::max) / scale
        };
        let peaks = sampled_peaks(&run);
        let peak_error = |k: usize| ((peaks[k] - reference_peaks[k]) / reference_peaks[k]).abs();
        let _ = writeln!(
            md,
            "| {label} | {:.1e} | {:.1e} | {:.1e} | {:.1e} | {:.1e} | {} | {ms:.2} | {:.0} | {:.1} |",
            error(|p| p.0, energy_scale),
            error(|p| p.1, force_scale),
            peak_error(0),
            peak_error(1),
            peak_error(2),
            run.newton_iterations,
            ms * 1e3 / spec.increments as f64,
            ms * 1e3 / run.newton_iterations as f64
        );
    }
    md += "\nAt a given L the equilibrium does not depend on the step that reached it (the path stays on one branch), so \
           the increments only set how finely the curves are sampled, and with them how closely the sampled peaks \
           approach the true ones (where the reference's peak falls on a run's own grid, as for 480 increments here, the two \
           agree to round-off); the tolerance matters only when loose. Fewer than 120 increments from L0 to L2 cost \
           about what 120 do: every increment is followed in steps of at most 1/120 of that range, since a longer step \
           can land on another branch without a report. ";
    md += "N4B5 is a different model, not a coarser N5B8: its panels bend only along one diagonal, so they are stiffer \
           and its errors against the N5B8 reference measure that difference. What a sheet of cells costs is in \
           [simulation-scale.md](simulation-scale.md).\n";
    md
}

/// What each effect and each loading costs on the template scene: the elements each listed
/// effect adds (an unlisted one adds none), the model that answers, the Newton iterations and the
/// time.
fn effects_cost(design: &Design) -> String {
    let mut md = String::from("# What each effect costs\n\n");
    let _ = writeln!(
        md,
        "Written by `cargo run --release --example fig4` (fastest of {REPEATS} runs, this machine): the template scene \
         (default design, N5B8, K_b/K_f = 100, 120 increments from L0 to L2, tolerance 1e-9 mm) with the effects and \
         loading of each row. An effect the scene does not list has no elements and costs nothing; a scene without \
         panel effects is answered by the analytical rigid model, with no bar-and-hinge model built.\n"
    );
    let names: Vec<String> = Effect::ALL.iter().map(|effect| effect.name().replace('_', " ")).collect();
    let _ = writeln!(
        md,
        "| effects | loading | model | elements ({}) | Newton iterations | time (ms) |\n|---|---|---|---|---|---|",
        names.join(", ")
    );
    // The snap in time: 20 ms after the release at the push's limit point, undamped.
    let snap = "\n[dynamics]\nduration = 0.02\ntime_step = 2e-5";
    let rows = [
        (r#"["fold_hinges"]"#, "displacement", ""),
        (r#"["fold_hinges", "strings"]"#, "displacement", ""),
        (r#"["fold_hinges", "strings"]"#, "force", ""),
        (r#"["panel_bending", "panel_stretching"]"#, "displacement", ""),
        (r#"["fold_hinges", "panel_bending", "panel_stretching"]"#, "displacement", ""),
        (ALL_EFFECTS, "displacement", ""),
        (ALL_EFFECTS, "force", ""),
        (ALL_EFFECTS, "force", snap),
        (r#"["fold_hinges", "strings", "gravity"]"#, "displacement", ""),
        (r#"["fold_hinges", "strings", "panel_bending", "panel_stretching", "gravity"]"#, "displacement", ""),
        (r#"["fold_hinges", "strings", "cover_contact"]"#, "displacement", ""),
        (r#"["fold_hinges", "strings", "panel_bending", "panel_stretching", "cover_contact"]"#, "displacement", ""),
    ];
    for (effects, loading, extra) in rows {
        let table: SimulationTable =
            toml::from_str(&format!("effects = {effects}\nbending_ratio = 100\nloading = \"{loading}\"{extra}"))
                .expect("scene TOML");
        let spec = SimulationSpec::from_table(&table, design).expect("valid scene");
        let (run, ms) = timed(design, &spec);
        let counts: Vec<String> = if spec.needs_bar_and_hinge() {
            let model = BarHingeModel::new(design, &spec);
            Effect::ALL.iter().map(|&effect| model.element_count(effect).to_string()).collect()
        } else {
            vec!["-".into(); Effect::ALL.len()]
        };
        let model = if spec.needs_bar_and_hinge() { "bar-and-hinge" } else { "rigid (analytical)" };
        let (loading, iterations) = match &run.snap {
            Some(snap) => (
                format!("{loading}, then 20 ms of the snap ({} time steps)", snap.steps),
                format!("{} + {}", run.newton_iterations, snap.newton_iterations),
            ),
            None => (loading.to_string(), run.newton_iterations.to_string()),
        };
        let _ = writeln!(
            md,
            "| {} | {loading} | {model} | {} | {iterations} | {ms:.2} |",
            effects.replace('"', ""),
            counts.join(", ")
        );
    }
    md += "\nUnder force control the arc-length steps are at most the scheduled increment of L long, measured in all \
           the node coordinates, so a loading takes more steps than displacement control: its cost is per step, not per \
           increment.\n";
    md += &gravity_and_contact();
    md
}

/// Samples of each branch of the rigid sheet's path (expanded, then reverted) for its barrier.
const SHEET_PATH_SAMPLES: usize = 4000;

/// The rigid 4 × 3 sheet of the large-panel design from all rows expanded to all reverted
/// through W1: its barrier with and without the potential of its layers' weight (gravity along
/// −z, the sheet held at the last row's X end as the bar-and-hinge supports hold it), sampled.
fn sheet_barrier_under_gravity(large_text: &str) -> String {
    let (rows, columns) = (4, 3);
    let design =
        Design::from_toml(&format!("{large_text}\n[tessellation]\nrows = {rows}\ncolumns = {columns}\n"), "sheet")
            .expect("valid sheet");
    let sheet = SheetModel::of(&design);
    let cell = MorphCell::of(design.pattern());
    let pattern = Tessellation::sheet(rows, columns);
    let positions = |signs: &[f64], t: f64| {
        let points: Vec<_> = signs.iter().map(|&sign| cell.at(sign * t)).collect();
        sheet_positions(&cell, &pattern, &points, signs).0
    };
    let (expanded, reverted) = (vec![1.0; rows], vec![-1.0; rows]);
    let rest_vertices = positions(&expanded, cell.rest_s());
    let mesh = CellMesh::of(pattern.clone(), &rest_vertices, Mesh::N5B8);
    let rest = mesh.node_positions(&rest_vertices);
    let anchors = sheet_anchors(&design).expect("the large panels' holes fit");
    let layers = sheet_layers(&cell, &pattern, design.fabrication(), &anchors).expect("the sheet can be made");
    let weights = nodal_weights(&mesh, &rest, &sheet_layer_patches(&design, &layers));
    let x_end = CellVertex::ALL.iter().position(|v| *v == CellVertex::End(Crease::X)).expect("one of the nine");
    let fixed = pattern.cell_vertices[(rows - 1) * columns][x_end];
    // −Σ f·x with f = (0, 0, −w): Σ w z, the sheet shifted so that its fixed end stays put.
    let gravity = |signs: &[f64], t: f64| {
        let x = mesh.node_positions(&positions(signs, t));
        let shift = rest[fixed] - x[fixed];
        weights.iter().zip(&x).map(|(w, p)| w * (p + shift).z).sum::<f64>()
    };
    let path: Vec<(&[f64], f64)> = (0..=SHEET_PATH_SAMPLES)
        .map(|k| (expanded.as_slice(), cell.rest_s() * (1.0 - k as f64 / SHEET_PATH_SAMPLES as f64)))
        .chain(
            (1..=SHEET_PATH_SAMPLES)
                .map(|k| (reverted.as_slice(), cell.rest_s() * k as f64 / SHEET_PATH_SAMPLES as f64)),
        )
        .collect();
    let barrier = |with_gravity: bool| {
        let energy = |(signs, t): &(&[f64], f64)| {
            sheet.energy(signs, *t).0 + if with_gravity { gravity(signs, *t) } else { 0.0 }
        };
        let start = energy(&path[0]);
        path.iter().map(energy).fold(f64::MIN, f64::max) - start
    };
    let (without, with) = (barrier(false), barrier(true));
    format!(
        "\nThe rigid {rows} × {columns} sheet of the same design ({:.2} mN of layers), from every row expanded to every row \
         reverted through W1, sampled at {SHEET_PATH_SAMPLES} points per branch: barrier {without:.4} N*mm without gravity, \
         {with:.4} N*mm with it ({:+.2} %).\n",
        1e3 * weights.iter().sum::<f64>(),
        100.0 * (with - without) / without
    )
}

/// What gravity and the covers' contact change: the large-panel design's sag and barrier under
/// its own weight, and where 1 mm covers jam the default cell.
fn gravity_and_contact() -> String {
    let large_text = std::fs::read_to_string("templates/large-panels.toml").expect("the large-panel template");
    let large = Design::from_toml(&large_text, "large-panels").expect("the template is valid");
    let run_of = |design: &Design, keys: &str| {
        let table: SimulationTable = toml::from_str(keys).expect("scene TOML");
        let spec = SimulationSpec::from_table(&table, design).expect("valid scene");
        simulate(design, &spec, &mut morphcut::simulation::unwatched).expect("the loading runs")
    };
    // The barrier from the expanded state: the highest energy along the loading less the start's.
    let barrier = |run: &SimulationRun| {
        let start = run.increments[0].energy();
        run.increments.iter().map(|s| s.energy()).fold(f64::MIN, f64::max) - start
    };
    let mut md = String::from("\n## Gravity on the large-panel design\n\n");
    md += "The large-panel template (a = 60 mm, c = 50 mm) with the default areal densities, gravity along -z \
           (from the crease ends towards O), 120 increments from L0 to L2:\n\n\
           | scene | weight (mN) | sag at rest (mm) | barrier from the expanded state (N*mm) |\n|---|---|---|---|\n";
    for (label, effects, panels) in [
        ("rigid, without gravity", r#"["fold_hinges", "strings"]"#, ""),
        ("rigid, with gravity", r#"["fold_hinges", "strings", "gravity"]"#, ""),
        (
            "K_b/K_f = 1000, with gravity",
            r#"["fold_hinges", "strings", "panel_bending", "panel_stretching", "gravity"]"#,
            "bending_ratio = 1000",
        ),
        (
            "K_b/K_f = 1000, without gravity",
            r#"["fold_hinges", "strings", "panel_bending", "panel_stretching"]"#,
            "bending_ratio = 1000",
        ),
    ] {
        let run = run_of(&large, &format!("effects = {effects}\n{panels}"));
        let weight = run.self_weight.map_or("-".to_string(), |w| format!("{:.2}", 1e3 * w.weight));
        let sag = match run.self_weight.map(|w| w.sag) {
            Some(Some(sag)) => format!("{sag:.5}"),
            Some(None) => "(rigid)".to_string(),
            None => "-".to_string(),
        };
        let _ = writeln!(md, "| {label} | {weight} | {sag} | {:.4} |", barrier(&run));
    }
    md += &sheet_barrier_under_gravity(&large_text);
    md += "\n## Covers that touch\n\n";
    let text = std::fs::read_to_string("templates/prototype.toml").expect("the default template");
    let mut reverted = None;
    for thickness in [0.5, 1.0] {
        let design = Design::from_toml(&format!("{text}\n[fabrication]\ncover_thickness = {thickness}\n"), "covers")
            .expect("valid design");
        let run = run_of(&design, r#"effects = ["fold_hinges", "strings", "cover_contact"]"#);
        let y = run.cover_approaches.iter().find(|a| a.crease.name() == "Y").expect("Y is reported");
        let second_minimum = run.energy_minima().get(1).copied();
        let _ = match (y.touches_at, reverted) {
            (None, _) => writeln!(
                md,
                "- {thickness} mm covers (rigid cell): closest approach across Y {:.6} mm at L = {:.4} mm, the build's \
                 clearance figure; they never touch, and the reverted state is at L = {:.3} mm.",
                y.clearance,
                y.length,
                second_minimum.unwrap_or(f64::NAN)
            ),
            (Some(length), Some(free)) => writeln!(
                md,
                "- {thickness} mm covers (rigid cell): the covers across Y touch at L = {length:.4} mm and the cell jams \
                 there: the loading's second energy minimum moves from L = {free:.3} mm to {:.3} mm (interpolated \
                 between increments of {:.3} mm).",
                second_minimum.unwrap_or(f64::NAN),
                (run.increments[1].length - run.increments[0].length).abs()
            ),
            (Some(length), None) => {
                writeln!(md, "- {thickness} mm covers: the covers across Y touch at L = {length:.4} mm.")
            }
        };
        reverted = reverted.or(second_minimum);
    }
    md
}
