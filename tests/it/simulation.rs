//! The bar-and-hinge simulation against the analytical model, the issue's physical claims, and
//! `morphcut simulate` as a user runs it.

use crate::common;

use morphcut::design::{Design, Effect, SimulationTable};
use morphcut::mechanics::EnergyModel;
use morphcut::simulation::SimulationSpec;
use morphcut::simulation::{BarHingeModel, LeadIn, ModelKind, PathFollower, SimulationRun, simulate};
use std::path::{Path, PathBuf};
use std::process::Command;

/// With very stiff panels the simulation must match the rigid model this closely along the whole
/// path (fraction of the largest energy and of the largest force magnitude): the issue's 1 %.
const STIFF_PANEL_TOL: f64 = 0.01;
/// Energy that the compliant cell may exceed the rigid one by, as round-off (N·mm).
const ENERGY_ROUNDING: f64 = 1e-9;

const ALL_EFFECTS: &str = r#"["fold_hinges", "strings", "panel_bending", "panel_stretching"]"#;

fn scene_for(design: &Design, keys: &str) -> SimulationSpec {
    let table: SimulationTable = toml::from_str(keys).expect("scene TOML");
    SimulationSpec::from_table(&table, design).expect("valid scene")
}

fn run(design: &Design, keys: &str) -> SimulationRun {
    simulate(design, &scene_for(design, keys), &mut morphcut::simulation::unwatched)
        .expect("the solver follows the path")
}

/// Largest deviation from the paper's analytical model (hinges and strings), relative to the
/// model's largest energy and largest force magnitude along the run.
fn deviation_from_paper_model(design: &Design, run: &SimulationRun) -> (f64, f64) {
    let model = EnergyModel::of(design);
    let reference: Vec<Option<(f64, f64)>> = run
        .increments
        .iter()
        .map(|step| {
            let point = model.at(model.cell().s_at_length(step.length).unwrap());
            Some((point.energy, point.force))
        })
        .collect();
    morphcut::commands::deviation(run, &reference)
}

fn skewed_design() -> Design {
    Design::from_toml("[pattern]\nalpha = 70.0\nbeta = 35.0\na = 15.0\nc = 30.0\nrest_psi = 40.0\n", "skewed").unwrap()
}

#[test]
fn very_stiff_panels_reproduce_the_analytical_model_within_one_percent() {
    for design in [Design::default_design(), skewed_design()] {
        for mesh in ["N5B8", "N4B5"] {
            let keys = format!(
                "effects = {ALL_EFFECTS}\nmesh = \"{mesh}\"\nbending_ratio = 1e5\npanel_modulus = 1e6\nincrements = 100"
            );
            let run = run(&design, &keys);
            let (energy, force) = deviation_from_paper_model(&design, &run);
            assert!(energy < STIFF_PANEL_TOL && force < STIFF_PANEL_TOL, "{} {mesh}: {energy} {force}", design.name());
            // The snap-through is inside the loading: the force changes sign along it.
            assert!(run.increments.iter().any(|s| s.force > 0.0) && run.increments.iter().any(|s| s.force < 0.0));
        }
    }
}

#[test]
fn compliant_panels_lower_energy_and_force_and_converge_from_below_as_they_stiffen() {
    let design = Design::default_design();
    let model = EnergyModel::of(&design);
    let barrier_top = morphcut::mechanics::analyze(&model, &morphcut::mechanics::AnalysisSettings::DEFAULT)
        .barrier
        .expect("the default cell is bistable")
        .top
        .point
        .length;
    let mut previous = (f64::INFINITY, f64::INFINITY);
    for ratio in [1.0, 10.0, 100.0, 1000.0] {
        let run = run(&design, &format!("effects = {ALL_EFFECTS}\nbending_ratio = {ratio}"));
        // Below the rigid energy from rest over the barrier; stiff enough panels (K_b/K_f >= 100)
        // all the way to the reverted state. Softer panels stay on a bent branch near the end
        // (see the README), above the rigid reverted state.
        for step in run.increments.iter().filter(|s| ratio >= 100.0 || s.length >= barrier_top) {
            let rigid = model.at(model.cell().s_at_length(step.length).unwrap()).energy;
            assert!(step.energy() <= rigid + ENERGY_ROUNDING, "K_b/K_f = {ratio}, L = {}", step.length);
        }
        let peak = |pick: fn(f64) -> f64| run.increments.iter().map(|s| pick(s.force)).fold(0.0, f64::max);
        let rigid_peak = |pick: fn(f64) -> f64| {
            run.increments
                .iter()
                .map(|s| pick(model.at(model.cell().s_at_length(s.length).unwrap()).force))
                .fold(0.0, f64::max)
        };
        assert!(peak(|f| f) < rigid_peak(|f| f) && peak(|f| -f) < rigid_peak(|f| -f), "snap forces are lower");
        // The energy's deviation shrinks with every ratio; the force's from K_b/K_f = 10 on (at 1
        // and 10 the bent branch's force near the end dominates it).
        let deviation = deviation_from_paper_model(&design, &run);
        assert!(deviation.0 < previous.0, "K_b/K_f = {ratio}: energy {deviation:?} after {previous:?}");
        assert!(ratio <= 10.0 || deviation.1 < previous.1, "K_b/K_f = {ratio}: force {deviation:?} after {previous:?}");
        previous = deviation;
    }
}

#[test]
fn without_strings_the_cell_is_monostable_and_with_them_bistable() {
    let design = Design::default_design();
    let with = run(&design, &format!("effects = {ALL_EFFECTS}\nbending_ratio = 100"));
    assert_eq!(with.energy_minima().len(), 2, "{:?}", with.energy_minima());
    let without = run(
        &design,
        r#"effects = ["fold_hinges", "panel_bending", "panel_stretching"]
bending_ratio = 100"#,
    );
    assert_eq!(without.energy_minima(), vec![without.increments[0].length], "only the rest state");
    assert!(without.increments.iter().all(|s| s.energies[Effect::Strings] == 0.0), "no string energy");
}

#[test]
fn the_rigid_scene_finds_the_stable_states_check_reports() {
    let design = Design::default_design();
    let run = run(&design, r#"effects = ["fold_hinges", "strings"]"#);
    let stability =
        morphcut::mechanics::analyze(&EnergyModel::of(&design), &morphcut::mechanics::AnalysisSettings::DEFAULT);
    let expected: Vec<f64> = stability.stable_states.iter().map(|state| state.point.length).collect();
    let minima = run.energy_minima();
    assert_eq!(minima.len(), expected.len(), "{minima:?} vs {expected:?}");
    // The reverted state lies between the last two increments, just before L2; the crossing of
    // the force is interpolated to within a tenth of an increment.
    let step = (run.increments[1].length - run.increments[0].length).abs();
    for (found, wanted) in minima.iter().zip(&expected) {
        assert!((found - wanted).abs() < 0.1 * step, "{found} vs {wanted}");
    }
}

/// A loading from the reverted state is driven there from rest. Where the cell would snap on
/// the way, that path is lost, and the loading starts from the cell set down in its rigid
/// reverted shape and settled there, on its compliant reverted state. This steep cell (ψ0 = 21.8°,
/// bands at its rest width) lost its path 0.22 mm short of its reverted state with K_b/K_f = 65,
/// and `simulate` stopped there; with stiff panels the drive from rest gets there.
#[test]
fn a_loading_from_the_reverted_state_starts_there_where_the_drive_from_rest_would_snap() {
    let design = Design::from_toml(
        "[pattern]\nalpha = 63.771\nbeta = 53.438\na = 22.791\nc = 19.719\nrest_psi = 21.801\n\
         [strings]\nmodulus = 5.25\narea = 1.216\n",
        "steep",
    )
    .unwrap();
    let model = EnergyModel::of(&design);
    let cell = model.cell();
    let (rest_length, reverted_length) = (cell.length_at(cell.rest_s()), cell.length_at(cell.reverted_s()));
    let rigid_reverted = model.at(cell.reverted_s()).energy;
    for (bending_ratio, set_down) in [(64.9, true), (1e5, false)] {
        let keys = format!(
            "effects = {ALL_EFFECTS}\nbending_ratio = {bending_ratio}\nincrements = 40\nfrom = \"reverted\"\nto = \"rest\""
        );
        let run = run(&design, &keys);
        match run.lead_in {
            LeadIn::SetDown { lost_at } => {
                assert!(set_down, "K_b/K_f = {bending_ratio}: the drive from rest lost its path at {lost_at} mm");
                assert!(reverted_length < lost_at && lost_at < rest_length, "lost at {lost_at} mm");
            }
            LeadIn::Driven => assert!(!set_down, "K_b/K_f = {bending_ratio}: driven from rest all the way"),
        }
        let start = &run.increments[0];
        assert!((start.length - reverted_length).abs() < 1e-9, "starts at {} mm", start.length);
        assert!(start.stable && start.reverted == [true], "K_b/K_f = {bending_ratio}: {:?}", start.reverted);
        // The compliant reverted state: lower than the rigid one, by its panels' give, and close.
        let energy = start.energies.total();
        assert!(energy < rigid_reverted && energy > 0.98 * rigid_reverted, "{energy} against {rigid_reverted} N*mm");
    }
}

/// Force control from the reverted state pulls the cell back to rest, through its snap back
/// (a pull it cannot hold beyond) and the push it snaps through at, and ends at rest: both of its
/// stable states lie on the loading. Its first arc-length step used to go towards shorter L
/// whichever way the loading went, so that the loading ended at once, with no step, at exit 0;
/// and a force-controlled loading ended at its last step before its end, short of rest.
#[test]
fn force_control_from_the_reverted_state_pulls_the_cell_back_to_rest() {
    let design = Design::default_design();
    let model = EnergyModel::of(&design);
    let cell = model.cell();
    let (rest_length, reverted_length) = (cell.length_at(cell.rest_s()), cell.length_at(cell.reverted_s()));
    let keys = format!("effects = {ALL_EFFECTS}\nbending_ratio = 100\nloading = \"force\"");
    for (from, to, start, end) in
        [("reverted", "rest", reverted_length, rest_length), ("rest", "reverted", rest_length, reverted_length)]
    {
        let run = run(&design, &format!("{keys}\nfrom = \"{from}\"\nto = \"{to}\""));
        let lengths: Vec<f64> = run.increments.iter().map(|s| s.length).collect();
        assert!(lengths.len() > 100, "from {from}: {} states", lengths.len());
        assert!((lengths[0] - start).abs() < 1e-9 && (lengths[lengths.len() - 1] - end).abs() < 1e-9, "from {from}");
        assert!((lengths[1] - lengths[0]) * (end - start) > 0.0, "from {from}: the first step goes the loading's way");
        // A pull the cell cannot hold beyond, and a push.
        assert!(run.limit_points.iter().any(|point| point.force > 0.0), "from {from}: {:?}", run.limit_points);
        assert!(run.limit_points.iter().any(|point| point.force < 0.0), "from {from}: {:?}", run.limit_points);
        let minima = run.energy_minima();
        assert_eq!(minima.len(), 2, "from {from}: {minima:?}");
        assert!(minima.iter().any(|&length| (length - rest_length).abs() < 1e-6), "from {from}: {minima:?}");
    }
}

#[test]
fn the_ends_of_a_partial_loading_are_not_stable_states() {
    let design = Design::default_design();
    // From L = 25 mm (loaded, F < 0) over the barrier to L = 12 mm (F > 0): the energy is lower at
    // both ends than next to them, but neither end is at rest, and the loading holds no minimum.
    let run = run(&design, "effects = [\"fold_hinges\", \"strings\"]\nfrom = 25.0\nto = 12.0\nincrements = 40");
    assert!(run.increments[0].force.abs() > 1.0 && run.increments[40].force.abs() > 1.0);
    assert!(run.energy_minima().is_empty(), "{:?}", run.energy_minima());
}

#[test]
fn without_panel_effects_the_answer_is_the_rigid_model_itself() {
    let design = Design::default_design();
    let model = EnergyModel::of(&design);
    let run = run(&design, r#"effects = ["fold_hinges", "strings"]"#);
    assert_eq!(run.kind, ModelKind::Rigid);
    assert_eq!(run.newton_iterations, 0, "no bar-and-hinge model is solved");
    for step in &run.increments {
        let point = model.at(model.cell().s_at_length(step.length).unwrap());
        assert!((step.energies[Effect::FoldHinges] - point.hinge_energy).abs() <= 1e-9 * point.energy.abs().max(1.0));
        assert!((step.energies[Effect::Strings] - point.string_energy).abs() <= 1e-9 * point.energy.abs().max(1.0));
        assert!((step.force - point.force).abs() <= 1e-9 * point.force.abs().max(1.0));
    }
    // Strings alone: hinge energy is neither stored nor counted.
    let strings_only = run_strings_only(&design);
    assert!(strings_only.increments.iter().all(|s| s.energies[Effect::FoldHinges] == 0.0));
}

fn run_strings_only(design: &Design) -> SimulationRun {
    run(design, r#"effects = ["strings"]"#)
}

#[test]
fn the_scene_validation_names_the_field_and_what_to_change() {
    let design = Design::default_design();
    let invalid = |keys: &str| {
        let table: SimulationTable = toml::from_str(keys).expect("scene TOML");
        SimulationSpec::from_table(&table, &design).unwrap_err().to_string()
    };
    let message = invalid(r#"effects = ["panel_bending"]"#);
    assert!(message.contains("simulation.effects") && message.contains("add panel_stretching"), "{message}");
    assert!(message.contains("simulation.bending_ratio") && message.contains("(missing)"), "{message}");
    let message = invalid("effects = []\nincrements = 0\ncontact_angle = 80\nfrom = 100.0");
    for expected in [
        "lists nothing",
        "simulation.increments = 0",
        "simulation.contact_angle = 80°",
        "crease X is 70.53°",
        "simulation.from = 100 mm",
    ] {
        assert!(message.contains(expected), "{expected}: {message}");
    }
    let message = invalid(r#"effects = ["strings", "strings"]"#);
    assert!(message.contains("twice"), "{message}");
    let message = invalid("effects = [\"strings\"]\noutputs = []");
    assert!(message.contains("simulation.outputs = []: lists nothing to write"), "{message}");
    let unknown: Result<SimulationTable, _> = toml::from_str(r#"effects = ["friction"]"#);
    assert!(unknown.unwrap_err().to_string().contains("friction"));
    assert!(scene_for(&design, r#"effects = ["strings"]"#).has(Effect::Strings));
}

fn hard_design(alpha: f64, beta: f64, rest_psi: f64, strings: &str) -> Design {
    let text = format!(
        "[pattern]\nalpha = {alpha}\nbeta = {beta}\na = 25\nc = 20\nrest_psi = {rest_psi}\n[strings]\n{strings}\n"
    );
    Design::from_toml(&text, "hard").unwrap()
}

/// The hard cases of `tests/hard_cases.rs` that the bar-and-hinge model meets: α − β = 0.5°,
/// α + β = 178° (a nearly developable vertex), rest 0.05° from ψmax, strings 1e4 MPa, slack
/// strings, soft strings.
fn hard_designs() -> Vec<(&'static str, Design)> {
    vec![
        ("alpha - beta = 0.5", hard_design(45.5, 45.0, 60.0, "")),
        ("alpha + beta = 178", hard_design(89.5, 88.5, 120.0, "")),
        ("rest by psi_max", hard_design(60.0, 45.0, 89.95, "")),
        ("stiff strings", hard_design(60.0, 45.0, 60.0, "modulus = 1e4")),
        ("slack strings", hard_design(60.0, 45.0, 60.0, "rest_length = 24.0")),
        ("soft strings", hard_design(60.0, 45.0, 60.0, "modulus = 0.01")),
    ]
}

#[test]
fn hard_designs_run_to_the_end_with_finite_results_and_jumps_that_release_energy() {
    for (name, design) in hard_designs() {
        for ratio in [1.0, 100.0] {
            let run = run(&design, &format!("effects = {ALL_EFFECTS}\nbending_ratio = {ratio}\ncontact_angle = 0.5"));
            for (n, step) in run.increments.iter().enumerate() {
                assert!(step.energy().is_finite() && step.force.is_finite(), "{name}, {ratio}: increment {n}");
                for jump in &step.jumps {
                    assert!(jump.energy_after < jump.energy_before, "{name}, {ratio}: a jump must release energy");
                    assert!(step.stable, "{name}, {ratio}: a jump lands on a stable state");
                }
            }
        }
    }
    // The nearly developable vertex: its soft panels leave the first branch with a jump.
    let (_, flat_vertex) = &hard_designs()[1];
    let run = run(flat_vertex, &format!("effects = {ALL_EFFECTS}\nbending_ratio = 1\ncontact_angle = 0.5"));
    assert!(run.increments.iter().any(|s| s.jumped()));
}

/// The sparse stiffness and its LDLᵀ follow the path the dense matrices follow, jumps and
/// force control included: the same increments, the same verdicts, the same numbers.
#[test]
fn the_sparse_solver_follows_the_dense_solvers_path_with_its_jumps() {
    let prototype = Design::from_toml(morphcut::design::DEFAULT_DESIGN, "prototype").unwrap();
    let mut scenes = vec![
        (prototype.clone(), format!("effects = {ALL_EFFECTS}\nbending_ratio = 100")),
        (prototype, format!("effects = {ALL_EFFECTS}\nbending_ratio = 100\nloading = \"force\"")),
    ];
    // The hard cases with panels a hundred times stiffer than the hinges, but not the stiff
    // strings: with them, and with softer panels, some unstable branches end where the energy
    // descent that leaves them meets a minimum with a singular Hessian, which no shift short of
    // zero clears, and whether it lands within its capped iterations turns on round-off, in
    // either solver.
    for (name, design) in hard_designs().into_iter().filter(|(name, _)| *name != "stiff strings") {
        scenes.push((design, format!("# {name}\neffects = {ALL_EFFECTS}\nbending_ratio = 100")));
    }
    let mut jumps = 0;
    for (design, keys) in &scenes {
        let dense = run(design, &format!("{keys}\nsolver = \"dense\""));
        let sparse = run(design, &format!("{keys}\nsolver = \"sparse\""));
        assert_eq!(dense.increments.len(), sparse.increments.len(), "{keys}");
        let scale = dense.increments.iter().map(|s| s.energy().abs().max(s.force.abs())).fold(1.0, f64::max);
        for (n, (a, b)) in dense.increments.iter().zip(&sparse.increments).enumerate() {
            let what = format!("{keys}: increment {n}");
            assert_eq!((a.stable, a.jumped()), (b.stable, b.jumped()), "{what}");
            assert!((a.length - b.length).abs() <= 1e-9 * scale, "{what}");
            assert!((a.energy() - b.energy()).abs() <= 1e-9 * scale, "{what}: {} vs {}", a.energy(), b.energy());
            assert!((a.force - b.force).abs() <= 1e-9 * scale, "{what}: {} vs {}", a.force, b.force);
        }
        jumps += sparse.increments.iter().filter(|s| s.jumped()).count();
    }
    assert!(jumps > 0, "some scene jumps");
}

#[test]
fn very_stiff_panels_match_the_analytical_model_on_hard_designs_with_moderate_loads() {
    // Stiff strings (1e4 MPa) bend even K_b = 1e5 K_f panels, and the nearly developable vertex
    // takes another branch: both are physics, not numerics, and are left out here.
    for (name, design) in
        hard_designs().into_iter().filter(|(name, _)| !matches!(*name, "stiff strings" | "alpha + beta = 178"))
    {
        let run = run(
            &design,
            &format!("effects = {ALL_EFFECTS}\nbending_ratio = 1e5\npanel_modulus = 1e6\ncontact_angle = 0.5"),
        );
        let (energy, force) = deviation_from_paper_model(&design, &run);
        assert!(energy < STIFF_PANEL_TOL && force < STIFF_PANEL_TOL, "{name}: {energy} {force}");
    }
}

// ---- the command line ----

fn morphcut(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_morphcut")).args(args).output().expect("morphcut runs")
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("simulate").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn template(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("templates").join(name).display().to_string()
}

#[test]
fn simulate_on_the_template_scene_writes_csv_plot_and_fold_frames() {
    let out = temp_dir("template").join("out");
    let output = morphcut(&["simulate", &template("scenes/fig4.toml"), "--out", out.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{stdout}{}", String::from_utf8_lossy(&output.stderr));
    assert!(stdout.contains("bar-and-hinge model, N5B8") && stdout.contains("(bistable)"), "{stdout}");
    assert!(!stdout.contains("creases folded flat"), "the prototype's creases stay clear of folding flat: {stdout}");

    let csv = std::fs::read_to_string(out.join("prototype-simulation.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[..3], ["increment", "L_mm", "energy_Nmm"]);
    for column in ["panel_bending_Nmm", "force_N", "stable", "rigid_force_N"] {
        assert!(header.contains(&column), "{column}");
    }
    // The force at rest is zero, written without a sign (it read -0.000000000e0).
    assert!(csv.split([',', '\n']).all(|field| !field.starts_with("-0.000000000")), "{csv}");
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 121, "increments 0 to 120");
    for row in &rows {
        let parts: f64 = row[3..7].iter().sum();
        assert!((parts - row[2]).abs() <= 1e-8 * row[2].abs().max(1.0), "the effects' shares add up to the energy");
    }

    let svg = std::fs::read_to_string(out.join("prototype-simulation.svg")).unwrap();
    for text in ["analytical (rigid panels)", "K_b/K_f = 100", "share of the simulated energy", "panel_stretching"] {
        assert!(svg.contains(text), "{text}");
    }
    // The scene's five frames under the curves, from the expanded cell to the reverted one.
    assert_eq!(svg.matches("<polygon").count(), 5 * 16, "five frames of the cell's 16 triangles");
    assert!(svg.contains("mm: expanded") && svg.contains("mm: reverted"), "the first and last frames' captions");
    let fold: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("prototype-simulation.fold")).unwrap()).unwrap();
    assert_eq!(fold["file_spec"], 1.2);
    assert_eq!(fold["file_frames"].as_array().unwrap().len(), 4, "five frames in all");
    assert_eq!(fold["vertices_coords"].as_array().unwrap().len(), 13);
    assert_eq!(fold["faces_vertices"].as_array().unwrap().len(), 16);
    if let Some(report) = common::npm_fold_report(&out.join("prototype-simulation.fold")) {
        assert!(report.contains(r#""frames":5"#), "{report}");
    }
}

/// A cell whose reverted state folds two creases to 3.8° of flat (its covers would touch
/// there, `check` says): the rigid model's summary says where, and that nothing in it keeps the
/// panels apart, and the CSV counts them. A scene of panel effects only, which the rigid model
/// holds at no energy and no force, is compared with it in N·mm and N: relative to its largest
/// magnitude, the comparison read "within inf %".
#[test]
fn creases_folded_flat_and_a_rigid_model_without_energy_are_reported_in_finite_terms() {
    let dir = temp_dir("folded-flat");
    let pattern = "[pattern]\nalpha = 53.094\nbeta = 43.941\na = 27.160\nc = 22.605\nrest_psi = 23.995\n\
                   [strings]\nmodulus = 11.25\narea = 1.747\n[simulation]\noutputs = [\"csv\"]\nincrements = 40\n";
    for (name, effects, says) in [
        ("rigid", r#"["fold_hinges", "strings"]"#, "the rigid model has no contact between panels"),
        ("panels", r#"["panel_bending", "panel_stretching"]"#, "nothing in the scene holds them apart"),
    ] {
        let design = dir.join(format!("{name}.toml"));
        std::fs::write(&design, format!("{pattern}effects = {effects}\nbending_ratio = 100\n")).unwrap();
        let out = dir.join(format!("{name}-out"));
        let output = morphcut(&["simulate", design.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        let stdout = String::from_utf8_lossy(&output.stdout);
        assert!(output.status.success(), "{stdout}{}", String::from_utf8_lossy(&output.stderr));
        let line = stdout.lines().find(|line| line.contains("creases folded flat:")).expect(&stdout);
        assert!(line.contains("at increment 40 (L = 6.109 mm)") && line.contains(says), "{name}: {line}");
        for word in ["inf", "NaN"] {
            assert!(!stdout.split(|c: char| !c.is_alphanumeric()).any(|token| token == word), "{name}: {stdout}");
        }
        let csv = std::fs::read_to_string(out.join(format!("{name}-simulation.csv"))).unwrap();
        let mut lines = csv.lines();
        let at = lines.next().unwrap().split(',').position(|h| h == "creases_folded_flat").expect("the column");
        let counts: Vec<usize> = lines.map(|line| line.split(',').nth(at).unwrap().parse().unwrap()).collect();
        assert!(counts[0] == 0 && counts[40] > 0, "{name}: {counts:?}");
        if name == "panels" {
            assert!(stdout.contains("(the rigid model's is zero throughout)"), "{stdout}");
        }
    }
}

#[test]
fn a_design_with_its_own_simulation_table_is_a_scene_and_rigid_scenes_say_so() {
    let dir = temp_dir("inline");
    let design = dir.join("cell.toml");
    std::fs::write(
        &design,
        "[pattern]\nalpha = 60.0\nbeta = 45.0\na = 25.0\nc = 20.0\nrest_psi = 60.0\n\n[simulation]\neffects = [\"fold_hinges\", \"strings\"]\noutputs = [\"csv\"]\n",
    )
    .unwrap();
    let out = dir.join("out");
    let output = morphcut(&["simulate", design.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{stdout}{}", String::from_utf8_lossy(&output.stderr));
    assert!(stdout.contains("analytical rigid model: the scene lists no panel compliance"), "{stdout}");
    assert!(out.join("cell-simulation.csv").is_file() && !out.join("cell-simulation.svg").exists());
}

#[test]
fn bad_scenes_exit_2_naming_the_field_and_write_nothing() {
    let dir = temp_dir("bad");
    std::fs::write(
        dir.join("flat.toml"),
        "[pattern]\nalpha = 60.0\nbeta = 45.0\na = -25.0\nc = 20.0\nrest_psi = 60.0\n",
    )
    .unwrap();
    // (file, text, the error's heading, what it names): a scene's own mistakes are headed as
    // the scene's, and a mistake in the design it names as the design's.
    let cases = [
        (
            "missing-design.toml",
            "design = \"nowhere.toml\"\n[simulation]\neffects = [\"strings\"]\n",
            "missing-design.toml: invalid scene (1 problem)",
            "design = \"nowhere.toml\"",
        ),
        (
            "bending-alone.toml",
            format!(
                "design = \"{}\"\n[simulation]\neffects = [\"panel_bending\"]\nbending_ratio = 10\n",
                template("prototype.toml").replace('\\', "/")
            )
            .leak(),
            "bending-alone.toml: invalid scene (1 problem)",
            "add panel_stretching",
        ),
        (
            "no-table.toml",
            "[pattern]\nalpha = 60.0\nbeta = 45.0\na = 25.0\nc = 20.0\nrest_psi = 60.0\n",
            "no-table.toml: invalid scene (1 problem)",
            "simulation = (missing)",
        ),
        (
            "bad-design.toml",
            "design = \"flat.toml\"\n[simulation]\neffects = [\"strings\"]\n",
            "flat.toml: invalid design",
            "pattern.a = -25",
        ),
    ];
    for (file, text, heading, expected) in cases {
        let path = dir.join(file);
        std::fs::write(&path, text).unwrap();
        let out = dir.join(format!("{file}-out"));
        let output = morphcut(&["simulate", path.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{file}: {stderr}");
        assert!(stderr.contains(heading), "{file}: {stderr}");
        assert!(stderr.contains(expected), "{file}: {stderr}");
        assert!(!out.exists(), "{file}: nothing written");
    }
}

#[test]
fn simulate_into_a_build_folder_keeps_every_file_of_the_build() {
    let dir = temp_dir("over-a-build").join("out");
    let build = morphcut(&["build", "--format", "svg", "--out", dir.to_str().unwrap()]);
    assert!(build.status.success(), "{}", String::from_utf8_lossy(&build.stderr));
    let contents = |dir: &Path| -> Vec<(std::ffi::OsString, Vec<u8>)> {
        let mut files: Vec<_> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap())
            .filter(|e| e.file_name() != "manifest.json")
            .map(|e| (e.file_name(), std::fs::read(e.path()).unwrap()))
            .collect();
        files.sort();
        files
    };
    let before = contents(&dir);
    let output = morphcut(&["simulate", "--out", dir.to_str().unwrap()]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let after = contents(&dir);
    for file in &before {
        assert!(after.contains(file), "{:?} is untouched", file.0);
    }
    assert_eq!(
        after.len(),
        before.len() + 5,
        "the simulation's CSV, jumps' CSV, plot, FOLD and viewer beside the build"
    );
    // Building again replaces the build's files and leaves the simulation's alone.
    assert!(morphcut(&["build", "--format", "svg", "--out", dir.to_str().unwrap()]).status.success());
    assert_eq!(contents(&dir), after);
}

/// The peak push the issue names for the default design (N), and how closely force control on
/// stiff panels must find it (relative).
const PEAK_PUSH_REL_TOL: f64 = 1e-3;

#[test]
fn force_control_on_stiff_panels_follows_the_analytical_curve_through_the_snap() {
    let design = Design::default_design();
    let check: serde_json::Value = serde_json::from_slice(
        &Command::new(env!("CARGO_BIN_EXE_morphcut")).args(["check", "--json"]).output().unwrap().stdout,
    )
    .unwrap();
    let peak_push = check["force"]["min"]["value"].as_f64().unwrap();
    for mesh in ["N5B8", "N4B5"] {
        let keys = format!(
            "effects = {ALL_EFFECTS}\nmesh = \"{mesh}\"\nbending_ratio = 1e7\npanel_modulus = 1e8\nincrements = 100\nloading = \"force\""
        );
        let run = run(&design, &keys);
        let (energy, force) = deviation_from_paper_model(&design, &run);
        assert!(energy < STIFF_PANEL_TOL && force < STIFF_PANEL_TOL, "{mesh}: {energy} {force}");
        // Both sides of the snap: the push and the pull, and the path past both force extremes.
        let lengths: Vec<f64> = run.increments.iter().map(|s| s.length).collect();
        let (shortest, longest) = (lengths.iter().cloned().fold(f64::INFINITY, f64::min), lengths[0]);
        assert!(longest > 30.0 && shortest < 10.4, "{mesh}: L from {longest} to {shortest}");
        let push = run.limit_points.iter().find(|p| p.force < 0.0).expect("a peak push");
        assert!(
            (push.force - peak_push).abs() < PEAK_PUSH_REL_TOL * peak_push.abs(),
            "{mesh}: limit point {push:?}, check's peak push {peak_push}"
        );
        assert!(run.limit_points.iter().any(|p| p.force > 0.0), "and a peak pull: {:?}", run.limit_points);
        // Past the peak push the cell is unstable under force control; the reverted state holds.
        assert!(run.increments.iter().any(|s| !s.stable) && run.increments.last().unwrap().stable);
        assert_eq!(run.energy_minima().len(), 2, "{mesh}: the expanded and reverted states: {:?}", run.energy_minima());
    }
}

#[test]
fn force_control_without_panel_effects_is_the_analytical_curve_read_the_other_way() {
    let design = Design::default_design();
    let check: serde_json::Value = serde_json::from_slice(
        &Command::new(env!("CARGO_BIN_EXE_morphcut")).args(["check", "--json"]).output().unwrap().stdout,
    )
    .unwrap();
    let run = run(&design, "effects = [\"fold_hinges\", \"strings\"]\nloading = \"force\"\nincrements = 200");
    assert_eq!(run.kind, ModelKind::Rigid);
    assert_eq!(run.newton_iterations, 0, "no bar-and-hinge model is built");
    let [push, pull] = [run.limit_points[0], run.limit_points[1]];
    for (point, key) in [(push, "min"), (pull, "max")] {
        let expected = &check["force"][key];
        let (force, length) = (expected["value"].as_f64().unwrap(), expected["L"].as_f64().unwrap());
        assert!((point.force - force).abs() < PEAK_PUSH_REL_TOL * force.abs(), "{point:?} against {expected}");
        assert!((point.length - length).abs() < 0.01, "{point:?} against {expected}");
    }
    // Pushed harder than its peak push, the default cell folds past its reverted state: no
    // state along the loading carries that push again.
    assert_eq!(push.lands_at, None);
}

#[test]
fn force_control_on_hard_designs_runs_to_the_end_with_finite_results() {
    for (name, design) in hard_designs() {
        for ratio in [1.0, 100.0] {
            let keys =
                format!("effects = {ALL_EFFECTS}\nbending_ratio = {ratio}\ncontact_angle = 0.5\nloading = \"force\"");
            let run = simulate(&design, &scene_for(&design, &keys), &mut morphcut::simulation::unwatched)
                .unwrap_or_else(|error| panic!("{name}, {ratio}: {error}"));
            assert!(run.increments.len() > 1, "{name}, {ratio}: it moves");
            for (n, step) in run.increments.iter().enumerate() {
                assert!(step.energy().is_finite() && step.force.is_finite(), "{name}, {ratio}: step {n}");
            }
            assert!(run.limit_points.iter().all(|p| p.force.is_finite() && p.length.is_finite()));
        }
    }
}

/// On one branch a step's energy changes by the force's work, to the trapezoidal rule's error,
/// and the follower sets that error against the largest work the force could do over the step.
/// Set against the work itself, which vanishes where the force changes sign, the template's
/// snap-through was halved on one branch, at L = 17.69 mm, where the force goes from −1.94 to
/// 4.37 N in one increment. The only steps halved are those the stiffness foretells a fold in
/// (`PathFollower::fold_ahead`), where its lowest eigenvalue dips.
#[test]
fn the_cells_snap_through_is_followed_in_whole_increments() {
    let design = Design::default_design();
    let scene = scene_for(&design, &format!("effects = {ALL_EFFECTS}\nbending_ratio = 100.0\n"));
    let run = simulate(&design, &scene, &mut morphcut::simulation::unwatched).expect("the cell runs");
    assert!(run.increments.iter().all(|step| !step.jumped()), "the template's cell does not jump");
    let model = BarHingeModel::new(&design, &scene);
    let mut solver = PathFollower::new(&model, scene.tolerance);
    let mut state = solver.rest();
    for step in &run.increments[1..] {
        state = solver.advance(state, step.length).expect("the cell follows its loading");
        assert!((state.energy() - step.energy()).abs() <= 1e-9 * step.energy().abs().max(1.0), "at {} mm", step.length);
    }
    assert_eq!(solver.halvings, solver.folds_foretold, "{} Newton iterations", solver.newton_iterations);
}

/// A loading is followed in steps of at most 1/120 of the design's range from rest to reverted,
/// so a cell resting next to W1 has tiny steps: one resting 1e-7° from ψmax would take 188,640
/// of them to 20 mm. The scene is refused, naming the loading's end, and the same cell's loading
/// from rest to reverted is fine.
#[test]
fn a_loading_of_endless_steps_is_refused() {
    let design =
        Design::from_toml("[pattern]\nalpha = 60\nbeta = 45\na = 25\nc = 20\nrest_psi = 89.9999999\n", "next to W1")
            .unwrap();
    let keys = format!("effects = {ALL_EFFECTS}\nbending_ratio = 100\n");
    let table: SimulationTable = toml::from_str(&format!("{keys}to = 20.0\n")).unwrap();
    let err = SimulationSpec::from_table(&table, &design).expect_err("too many steps").to_string();
    assert!(err.contains("simulation.to") && err.contains("188640 steps of L"), "{err}");
    assert!(err.contains("shorten it"), "{err}");
    scene_for(&design, &keys);
}
