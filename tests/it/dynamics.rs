//! The snap in time (`[simulation.dynamics]`): released just past the first limit point of force
//! control on the Fig. 4 scene, it conserves energy without damping, and with damping it comes
//! to rest in a static equilibrium under the force it is held at; a sheet's, released where its
//! path under a dead weight turns unstable, comes to rest where the weight's descent lands.

use crate::common;
use morphcut::design::{Design, SimulationTable};
use morphcut::simulation::{RELEASE_OVERLOAD, SimulationRun, SimulationSpec, Snap, simulate};
use std::path::PathBuf;
use std::process::Command;

/// The issue's energy conservation without damping, relative to the largest kinetic energy.
const ENERGY_CONSERVATION_TOL: f64 = 1e-6;

/// The Fig. 4 scene's keys, under `loading`.
fn fig4(loading: &str) -> String {
    format!(
        "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\nbending_ratio = 100\nloading = \"{loading}\"\n"
    )
}

fn spec(keys: &str) -> (Design, SimulationSpec) {
    let design = Design::default_design();
    let table: SimulationTable = toml::from_str(keys).expect("scene TOML");
    let spec = SimulationSpec::from_table(&table, &design).expect("valid scene");
    (design, spec)
}

fn run(keys: &str) -> (Design, SimulationRun) {
    let (design, spec) = spec(keys);
    let run = simulate(&design, &spec, &mut morphcut::simulation::unwatched).expect("the loading runs");
    (design, run)
}

fn snap_of(run: &SimulationRun) -> &Snap {
    run.snap.as_ref().expect("the loading has a limit point, so there is a snap")
}

#[test]
fn without_damping_the_snap_conserves_energy() {
    let (_, run) = run(&format!("{}[dynamics]\nduration = 0.02\ntime_step = 2e-5", fig4("force")));
    let snap = snap_of(&run);
    let push = &run.limit_points[0];
    assert!((snap.force / push.force - (1.0 + RELEASE_OVERLOAD)).abs() < 1e-12, "released just past the push");
    assert_eq!(snap.stopped_at, None);
    let peak_kinetic = snap.samples.iter().map(|s| s.kinetic).fold(0.0, f64::max);
    assert!(peak_kinetic > 1.0, "the cell snaps: {peak_kinetic} N*mm of kinetic energy");
    let start = snap.samples[0].balance();
    for sample in &snap.samples {
        assert_eq!(sample.dissipated, 0.0);
        let drift = (sample.balance() - start).abs() / peak_kinetic;
        assert!(drift <= ENERGY_CONSERVATION_TOL, "at {} s the energy drifted by {drift:e}", sample.time);
    }
    assert!(snap.energy_error() <= ENERGY_CONSERVATION_TOL, "{:e} over every step", snap.energy_error());
    // It snaps through: the first turn is past the reverted state, on the far side of the barrier.
    let (time, length) = snap.turns.expect("the cell turns back");
    assert!(time > 0.0 && time < 0.02 && length < 11.0, "turns at L = {length} mm after {time} s");
    assert!(snap.peak_speed.is_finite() && snap.peak_speed > 0.0);
    // Samples at the frame rate (2000 Hz) from the release to the end.
    assert_eq!(snap.samples.len(), 41);
    assert!(snap.samples.iter().enumerate().all(|(k, s)| (s.time - k as f64 / 2000.0).abs() < 1e-12));
}

/// Steps of 2.5e-5 s, undamped: the cell folds past its reverted state, its creases near flat,
/// where Newton's method on the midpoint stiffness alone cycled or converged linearly, and the
/// integration stopped at 19.17 ms with its steps halved down to 4e-29 s. With the residual's
/// exact Jacobian it runs to the end and conserves energy.
#[test]
fn the_snap_runs_to_the_end_where_the_potential_is_far_from_quadratic_over_a_step() {
    let (_, run) = run(&format!("{}[dynamics]\nduration = 0.02\ntime_step = 2.5e-5", fig4("force")));
    let snap = snap_of(&run);
    assert_eq!(snap.stopped_at, None, "smallest step {:e} s", snap.smallest_step);
    assert_eq!(snap.samples.len(), 41);
    let (_, length) = snap.turns.expect("the cell turns back");
    assert!(length < 11.0, "past the reverted state: L = {length} mm");
    let peak_kinetic = snap.samples.iter().map(|s| s.kinetic).fold(0.0, f64::max);
    assert!(snap.energy_error() <= ENERGY_CONSERVATION_TOL, "{:e} of {peak_kinetic} N*mm", snap.energy_error());
}

/// Steps of 3e-5 s with α = 300 1/s: at 9.15 mm, past the reverted state, full Newton
/// corrections of 0.037 mm alternated between two points for the 30 iterations allowed, however
/// far the step was halved, and the integration stopped at 27.6 ms. Each correction is now
/// shortened until it lowers the residual, and the snap runs to the end, its energy balanced.
#[test]
fn the_snap_runs_to_the_end_where_full_newton_corrections_cycle() {
    let keys = format!("{}[dynamics]\nduration = 0.03\ntime_step = 3e-5\nmass_damping = 300", fig4("force"));
    let (_, run) = run(&keys);
    let snap = snap_of(&run);
    assert_eq!(snap.stopped_at, None, "smallest step {:e} s", snap.smallest_step);
    assert_eq!(snap.samples.len(), 61, "0 to 30 ms at 2000 Hz");
    assert!(snap.energy_error() <= ENERGY_CONSERVATION_TOL, "{:e}", snap.energy_error());
    assert!(snap.dissipated() > 0.0);
}

#[test]
fn with_damping_the_cell_settles_where_the_static_path_carries_the_force() {
    let damped = format!("{}[dynamics]\nduration = 0.05\ntime_step = 2e-5\nmass_damping = 1000", fig4("force"));
    let (design, run) = run(&damped);
    let snap = snap_of(&run);
    let end = snap.samples.last().unwrap();
    let peak_kinetic = snap.samples.iter().map(|s| s.kinetic).fold(0.0, f64::max);
    assert!(end.kinetic < 1e-9 * peak_kinetic, "at rest: {} of {peak_kinetic} N*mm", end.kinetic);
    let lost = snap.samples[0].potential - end.potential;
    assert!(
        lost > 0.0 && (snap.dissipated() - lost).abs() <= 1e-6 * lost,
        "{} dissipated, {lost} lost",
        snap.dissipated()
    );
    // The state it rests in is the static equilibrium at that L: displacement control there
    // needs the force the cell is held at.
    let table: SimulationTable =
        toml::from_str(&format!("{}to = {}\nincrements = 400", fig4("displacement"), end.length)).unwrap();
    let statics =
        simulate(&design, &SimulationSpec::from_table(&table, &design).unwrap(), &mut morphcut::simulation::unwatched)
            .unwrap();
    let at_rest = statics.increments.last().unwrap();
    assert!(at_rest.stable, "a stable state");
    assert!(
        (at_rest.force - snap.force).abs() <= 1e-3 * snap.force.abs(),
        "{} N against {} N",
        at_rest.force,
        snap.force
    );
    assert!(end.length < 10.5, "in the reverted well, past the barrier: L = {}", end.length);
    // The dead weight's landing, found apart from the snap by descending the potential with the
    // same force held, is the state the damped snap comes to rest in.
    let [dead] = &run.dead_load_snaps[..] else { panic!("one snap: {:?}", run.dead_load_snaps) };
    assert_eq!(dead.force, snap.force, "released alike");
    let landing = dead.landing.as_ref().expect("a stable landing");
    let apart = landing.positions.iter().zip(&end.positions).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max);
    assert!(apart < 1e-6, "the landing and the rest state {apart:e} mm apart");
    assert!((landing.force - snap.force).abs() <= 1e-9 * snap.force.abs(), "{} N held", landing.force);
}

#[test]
fn dynamics_needs_force_control_on_compliant_panels_and_bounded_steps() {
    let design = Design::default_design();
    let invalid = |keys: &str| {
        let table: SimulationTable = toml::from_str(keys).expect("scene TOML");
        SimulationSpec::from_table(&table, &design).unwrap_err().to_string()
    };
    let message = invalid("effects = [\"strings\"]\n[dynamics]\n");
    assert!(message.contains("simulation.dynamics") && message.contains("loading = \"force\""), "{message}");
    let message = invalid(&format!("{}[dynamics]\ntime_step = 1e-9\nmass_damping = -1", fig4("force")));
    assert!(message.contains("simulation.dynamics.time_step = 1e-9 s"), "said as written, not in zeros: {message}");
    assert!(message.contains("simulation.dynamics.mass_damping = -1 1/s"), "{message}");
    let message = invalid(&format!("{}[dynamics]\nduration = 1e-3\ntime_step = 1e-300", fig4("force")));
    assert!(message.contains("simulation.dynamics.time_step = 1e-300 s: takes more than"), "{message}");
    let message = invalid(&format!("{}[dynamics]\nduration = 1.0\nframe_rate = 1e4", fig4("force")));
    assert!(message.contains("simulation.dynamics.frame_rate") && message.contains("more than 1000"), "{message}");
}

#[test]
fn simulate_writes_the_snap_as_csv_and_fold_frames() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("dynamics");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("snap.toml");
    let design = format!("{}/templates/prototype.toml", env!("CARGO_MANIFEST_DIR"));
    std::fs::write(
        &scene,
        format!(
            "design = {design:?}\n[simulation]\n{}outputs = [\"csv\"]\n[simulation.dynamics]\nduration = 0.01\n",
            fig4("force")
        ),
    )
    .unwrap();
    let out = dir.join("out");
    let output = Command::new(env!("CARGO_BIN_EXE_morphcut"))
        .args(["simulate", scene.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    let summary = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{summary}{}", String::from_utf8_lossy(&output.stderr));
    assert!(summary.contains("snap: released at L =") && summary.contains("first turns back"), "{summary}");
    let csv = std::fs::read_to_string(out.join("prototype-snap.csv")).unwrap();
    let rows: Vec<Vec<f64>> =
        csv.lines().skip(1).map(|line| line.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 21, "0 to 10 ms at 2000 Hz");
    assert!(rows.iter().flatten().all(|v| v.is_finite()));
    // The balance is given in N·mm and over the peak kinetic energy, which is at least the
    // samples' (column 2), to the two digits printed.
    let balance = summary.split("energy balance within ").nth(1).expect("the balance is reported");
    let (absolute, relative) = balance.split_once(" N*mm, ").expect("in N*mm, then relative");
    let relative = relative.split(' ').next().unwrap();
    let (absolute, relative): (f64, f64) = (absolute.parse().unwrap(), relative.parse().unwrap());
    let sampled_peak = rows.iter().map(|row| row[2]).fold(0.0, f64::max);
    assert!(absolute > 0.0 && relative > 0.0 && absolute / relative >= 0.9 * sampled_peak, "{balance}");
    let fold: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("prototype-snap.fold")).unwrap()).unwrap();
    assert_eq!(fold["file_frames"].as_array().unwrap().len(), 20);
    assert_eq!(fold["file_frames"][19]["morphcut:time_s"].as_f64().unwrap(), 0.01);
    if let Some(report) = common::npm_fold_report(&out.join("prototype-snap.fold")) {
        assert!(report.contains(r#""frames":21"#), "{report}");
    }
}

/// Snaps that slam a crease shut: random scans' designs and scenes, in which, under MERLIN2's
/// contact law (its energy growing as the logarithm of the distance to flat), the snap's kinetic
/// energy drove a crease on towards flat until no step converged, even halved to 1e-19 s and
/// below, and the integration stopped between 2.8 and 17.4 ms. Each: alpha, beta, a, c,
/// rest_psi (degrees, mm), the bands' modulus (MPa) and area (mm²), K_b/K_f, the duration and
/// time step (s) and the mass damping (1/s).
const SLAMMED_SHUT: [[f64; 11]; 9] = [
    [52.84, 31.11, 29.74, 22.72, 51.57, 19.77, 3.73, 10.0, 0.02, 2e-5, 0.0],
    [71.04, 34.37, 31.88, 24.12, 54.03, 28.76, 3.895, 1.0, 0.02, 1.145e-5, 0.0],
    [52.55, 35.65, 21.68, 27.0, 43.72, 26.24, 1.846, 100.0, 0.02, 3.968e-5, 300.0],
    [70.87, 40.51, 34.94, 23.73, 38.21, 9.246, 3.194, 1000.0, 0.05, 1.147e-5, 300.0],
    [56.21, 48.87, 31.62, 20.97, 31.83, 10.61, 2.212, 10.0, 0.05, 4.089e-5, 50.0],
    [55.27, 47.71, 33.0, 28.64, 48.66, 21.08, 4.997, 100.0, 0.02, 4.259e-5, 50.0],
    [66.88, 49.84, 20.71, 28.91, 41.78, 24.64, 4.375, 1.0, 0.02, 1.308e-5, 50.0],
    [52.23, 46.11, 32.31, 21.86, 45.68, 27.63, 3.862, 100.0, 0.02, 4.392e-5, 300.0],
    [60.5933, 37.3761, 24.0274, 16.1981, 39.0236, 24.7322, 1.4054, 1000.0, 0.05, 3.5054e-5, 300.0],
];

/// Under a contact energy growing as the inverse square of the distance to flat, each of
/// [`SLAMMED_SHUT`] runs to the end with its energy balanced, and in its samples (at 2000 Hz)
/// a crease comes within the 5° contact angle of flat and stays more than 1e-4 rad clear of it.
#[test]
fn creases_slammed_shut_turn_back_short_of_flat() {
    let contact_angle = 5f64.to_radians();
    for [alpha, beta, a, c, rest_psi, modulus, area, ratio, duration, time_step, damping] in SLAMMED_SHUT {
        let text = format!(
            "[pattern]\nalpha = {alpha}\nbeta = {beta}\na = {a}\nc = {c}\nrest_psi = {rest_psi}\n\
             [strings]\nmodulus = {modulus}\narea = {area}\n"
        );
        let design = Design::from_toml(&text, "slammed").expect("the design");
        let keys = format!(
            "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\n\
             bending_ratio = {ratio}\nloading = \"force\"\n[dynamics]\nduration = {duration}\ntime_step = {time_step}\n\
             mass_damping = {damping}"
        );
        let table: SimulationTable = toml::from_str(&keys).expect("scene TOML");
        let spec = SimulationSpec::from_table(&table, &design).expect("valid scene");
        let run = simulate(&design, &spec, &mut morphcut::simulation::unwatched).expect("the loading runs");
        let snap = snap_of(&run);
        let case = format!("alpha = {alpha}, K_b/K_f = {ratio}, time step {time_step} s");
        assert_eq!(snap.stopped_at, None, "{case}: smallest step {:e} s", snap.smallest_step);
        assert_eq!(snap.samples.len(), (duration * 2000.0).round() as usize + 1, "{case}");
        assert!(snap.energy_error() <= ENERGY_CONSERVATION_TOL, "{case}: {:e}", snap.energy_error());
        let folded_within =
            |angle: f64| snap.samples.iter().any(|sample| run.mesh.creases_folded_flat(&sample.positions, angle) > 0);
        assert!(
            folded_within(contact_angle) && !folded_within(1e-4),
            "{case}: a crease within 1e-4 rad of flat, or none within 5°"
        );
    }
}

/// A sheet's snap in time is released where its path under a dead weight first turns unstable,
/// and, damped, comes to rest in the state the weight's descent lands on, with its energy
/// balanced: the uniform template at K_b/K_f = 1000, pressed from rest, snaps its first row
/// alone (its plate's ends move as one unknown, the sheet stored sparse).
#[test]
fn with_damping_a_pressed_sheet_comes_to_rest_where_the_dead_weight_lands() {
    use morphcut::simulation::RowBranch::{Expanded, Reverted};
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/templates/sheets/uniform-4x3.toml")).unwrap();
    let design = Design::from_toml(&text, "uniform-4x3").unwrap();
    let keys = "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\nbending_ratio = 1000\n\
                loading = \"force\"\nto = \"reverted\"\nincrements = 30\n\
                [dynamics]\nduration = 0.2\ntime_step = 1e-4\nmass_damping = 400\nstiffness_damping = 1e-5\n";
    let table: SimulationTable = toml::from_str(keys).unwrap();
    let spec = SimulationSpec::from_table(&table, &design).expect("a sheet may ask for the snap in time");
    let run = simulate(&design, &spec, &mut morphcut::simulation::unwatched).expect("the loading runs");
    let snap = snap_of(&run);
    let first = run.dead_load_snaps.first().expect("the sheet snaps under the weight");
    assert_eq!((snap.force, snap.released_at), (first.force, first.from), "released as the first dead-weight snap");
    let landing = first.landing.as_ref().expect("a landing");
    let end = snap.samples.last().unwrap();
    assert!(snap.stopped_at.is_none() && end.time == 0.2, "runs to the end");
    assert!(end.kinetic < 1e-9 * snap.peak_kinetic, "at rest: {} of {} N*mm", end.kinetic, snap.peak_kinetic);
    assert!(snap.energy_error() <= ENERGY_CONSERVATION_TOL, "{:e}", snap.energy_error());
    // Measured 3.3e-6 mm: at rest to 1e-9 of the peak kinetic energy, the sheet still drifts
    // along its softest mode, far softer than the cell's.
    let apart = landing.positions.iter().zip(&end.positions).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max);
    assert!(apart < 1e-5, "the landing and the rest state {apart:e} mm apart");
    let rows = run.row_branches_of(&run.mesh.reverted_cells(&end.positions));
    assert_eq!(rows, [Reverted, Expanded, Expanded, Expanded], "the first row snapped alone");
}

/// The snap in time tells the run's watch of every sample and stops when told: a Ctrl-C during
/// a long snap ends the run as interrupted, before anything is written.
#[test]
fn a_snap_in_time_stops_when_its_watch_says_so() {
    let (design, spec) = spec(&format!("{}[dynamics]\nduration = 0.02\ntime_step = 2e-5", fig4("force")));
    assert_stopped_after_the_loading(&design, &spec, 10);
}

/// `spec` run on `design` with a watch that stops it once told `calls` times of the loading's
/// last increment (a snap's samples and a landing's descent are told so): the run ends as
/// interrupted there.
fn assert_stopped_after_the_loading(design: &Design, spec: &SimulationSpec, calls: usize) {
    let mut at_the_end = 0;
    let mut watch = |progress: morphcut::simulation::RunProgress| {
        at_the_end += usize::from(progress.done == progress.total);
        if at_the_end > calls { std::ops::ControlFlow::Break(()) } else { std::ops::ControlFlow::Continue(()) }
    };
    let stopped = simulate(design, spec, &mut watch);
    let total = spec.increments;
    assert_eq!(stopped.err(), Some(morphcut::simulation::SimulationError::Interrupted { increment: total, total }));
    assert!(at_the_end > calls, "stopped after the loading, not before");
}

/// So does the descent that lands a dead weight's snap, which runs after the loading's last
/// increment: told to stop during it, the run ends as interrupted.
#[test]
fn a_dead_weights_descent_stops_when_its_watch_says_so() {
    let (design, spec) = spec(&fig4("force"));
    assert_stopped_after_the_loading(&design, &spec, 5);
    let run = simulate(&design, &spec, &mut morphcut::simulation::unwatched).expect("runs when not stopped");
    assert!(run.dead_load_snaps[0].landing.is_some(), "the descent it stopped lands when let run");
}
