//! Fig. 4 of the paper reproduced: the default design's bar-and-hinge model with
//! K_b/K_f = 1, 10, 100 and 1000 against the analytical rigid model, and what the simulation's
//! accuracy costs in time (mesh, increments, Newton tolerance).
//!
//! `cargo run --release --example fig4` writes `docs/fig4.svg`, `docs/simulation-accuracy.md` and
//! `docs/effects.md` (what each effect and each loading costs on the template scene) and prints
//! the tables.

use morphcut::commands::deviation;
use morphcut::design::{Design, Effect, SimulationTable};
use morphcut::export::simulation_plot::{LoadCurve, load_curves_svg};
use morphcut::mechanics::EnergyModel;
use morphcut::simulation::{BarHingeModel, SimulationRun, SimulationSpec, simulate};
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
        let run = simulate(design, scene, &mut |_, _| {}).expect("the solver follows the path");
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
        let (du, df) = deviation(&run, &reference);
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
        curves.push(LoadCurve {
            label: format!("K_b/K_f = {ratio}"),
            points: run.increments.iter().map(|s| (s.length, s.energy(), s.force)).collect(),
            reference: false,
        });
    }
    std::fs::create_dir_all("docs")?;
    let title = "Fig. 4 B-C reproduced: default design, N5B8, E_p = 1000 MPa, A_p = 15 mm^2";
    std::fs::write("docs/fig4.svg", load_curves_svg(title, &curves, &[])?)?;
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
           agree to round-off); the tolerance matters only when loose. ";
    md += "N4B5 is a different model, not a coarser N5B8: its panels bend only along one diagonal, so they are stiffer \
           and its errors against the N5B8 reference measure that difference. morphcut simulates one cell; it does not \
           tessellate, so there is no cost-per-cell figure.\n";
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
    md += "| effects | loading | model | elements (fold hinges, strings, panel bending, panel stretching) | Newton iterations | time (ms) |\n|---|---|---|---|---|---|\n";
    let rows = [
        (r#"["fold_hinges"]"#, "displacement"),
        (r#"["fold_hinges", "strings"]"#, "displacement"),
        (r#"["fold_hinges", "strings"]"#, "force"),
        (r#"["panel_bending", "panel_stretching"]"#, "displacement"),
        (r#"["fold_hinges", "panel_bending", "panel_stretching"]"#, "displacement"),
        (ALL_EFFECTS, "displacement"),
        (ALL_EFFECTS, "force"),
    ];
    for (effects, loading) in rows {
        let table: SimulationTable =
            toml::from_str(&format!("effects = {effects}\nbending_ratio = 100\nloading = \"{loading}\""))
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
        let _ = writeln!(
            md,
            "| {} | {loading} | {model} | {} | {} | {ms:.2} |",
            effects.replace('"', ""),
            counts.join(", "),
            run.newton_iterations
        );
    }
    md += "\nUnder force control the arc-length steps are at most the scheduled increment of L long, measured in all \
           the node coordinates, so a loading takes more steps than displacement control: its cost is per step, not per \
           increment.\n";
    md
}
