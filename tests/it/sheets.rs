//! The commands on sheets of cells (issue 14): `check` (the `tessellation` object, validation
//! naming the field and the row, a 1 x 1 sheet that is the cell bit for bit), `plot`, `tune`,
//! `sweep` and the FOLD file of `build`, and `simulate` refusing a sheet without compliant
//! panels rather than answering for rigid ones.

use serde_json::Value;
use std::path::PathBuf;
use std::process::{Command, Output};

fn morphcut(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_morphcut")).args(args).output().unwrap()
}

fn template(name: &str) -> String {
    format!("{}/templates/sheets/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

fn file(name: &str, text: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sheets");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

const PATTERN: &str = "[pattern]\nalpha = 60\nbeta = 45\na = 25\nc = 20\nrest_psi = 60\n";

#[test]
fn check_reports_every_branch_pattern_of_a_sheet() {
    for name in ["uniform-4x3", "programmed-4x3"] {
        let output = morphcut(&["check", "--json", &template(name)]);
        assert_eq!(output.status.code(), Some(0), "{}", String::from_utf8_lossy(&output.stderr));
        let json: Value = serde_json::from_slice(&output.stdout).unwrap();
        let sheet = &json["tessellation"];
        assert_eq!((sheet["rows"].as_u64(), sheet["columns"].as_u64()), (Some(4), Some(3)));
        let states = sheet["stable_states"].as_array().unwrap();
        assert_eq!(states.len(), 16, "{name}: a stable state on every pattern of this sheet");
        let expanded = sheet["expanded"].as_u64().unwrap() as usize;
        assert!(states[expanded]["reverted_rows"].as_array().unwrap().is_empty());
        assert_eq!(sheet["barriers"].as_array().unwrap().len(), 15, "a barrier to every other state");
        let energies: Vec<f64> = states.iter().map(|s| s["energy"].as_f64().unwrap()).collect();
        assert!(energies.windows(2).all(|w| w[0] <= w[1] + 1e-9), "by energy");
        // The sheet's length is the sum of its rows': at rest, 4 L0 of the cell, at W0.
        let rest = &states[expanded];
        let (l0, w0) = (json["geometry"]["L0"].as_f64().unwrap(), json["geometry"]["W0"].as_f64().unwrap());
        assert!((rest["length"].as_f64().unwrap() - 4.0 * l0).abs() < 1e-9, "{name}: 4 L0");
        assert!((rest["W"].as_f64().unwrap() - w0).abs() < 1e-9);
        assert!(rest["energy"].as_f64().unwrap().abs() < 1e-20, "stress-free at rest");
        let branch = sheet["loading"]["branch_length"].as_f64().unwrap();
        assert!((branch - 4.0 * json["geometry"]["L1"].as_f64().unwrap()).abs() < 1e-9, "4 L1");
    }
}

/// A sheet of cells resting towards their flat fold keeps its expanded state: at β = 80°, a
/// 3 × 2 sheet resting at ψ = 15° or 20° had 7 stable states, the expanded one missing (its rest
/// state lay beyond the analysis' last sample node), and so no barrier from it.
#[test]
fn a_sheet_resting_towards_its_flat_fold_keeps_its_expanded_state() {
    for rest_psi in [15, 20] {
        let text = format!(
            "[pattern]\nalpha = 85\nbeta = 80\na = 25\nc = 20\nrest_psi = {rest_psi}\n[tessellation]\nrows = 3\ncolumns = 2\n"
        );
        let path = file(&format!("towards-flat-{rest_psi}.toml"), &text);
        let output = morphcut(&["check", "--json", path.to_str().unwrap()]);
        let json: Value = serde_json::from_slice(&output.stdout).unwrap();
        let sheet = &json["tessellation"];
        assert_eq!(sheet["stable_states"].as_array().unwrap().len(), 8, "ψ = {rest_psi}°: a state on every pattern");
        let expanded = sheet["expanded"].as_u64().expect("the expanded state") as usize;
        let state = &sheet["stable_states"][expanded];
        assert!(
            state["reverted_rows"].as_array().unwrap().is_empty() && state["energy"].as_f64() == Some(0.0),
            "{state}"
        );
        assert_eq!(sheet["barriers"].as_array().unwrap().len(), 7, "a barrier to every other state");
    }
}

#[test]
fn a_one_by_one_sheet_is_the_cell_bit_for_bit() {
    let cell = morphcut(&["check", "--json"]);
    let prototype = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/templates/prototype.toml")).unwrap();
    let one = file("prototype.toml", &format!("{prototype}\n[tessellation]\nrows = 1\ncolumns = 1\n"));
    let sheet = morphcut(&["check", "--json", one.to_str().unwrap()]);
    assert_eq!(sheet.status.code(), Some(0));
    assert_eq!(String::from_utf8_lossy(&sheet.stdout), String::from_utf8_lossy(&cell.stdout));
}

#[test]
fn invalid_sheets_name_the_field_and_the_row() {
    for (text, needles) in [
        (format!("{PATTERN}[tessellation]\nrows = 0\n"), vec!["tessellation.rows = 0", "1..=12"]),
        (format!("{PATTERN}[tessellation]\ncolumns = 100\n"), vec!["tessellation.columns = 100"]),
        (
            format!("{PATTERN}[tessellation]\nrows = 3\n[tessellation.strings]\nrest_length = [20.0, 21.0]\n"),
            vec!["tessellation.strings.rest_length", "one value per row: 3"],
        ),
        (
            format!("{PATTERN}[tessellation]\nrows = 2\n[tessellation.strings]\nmodulus = [12.0, -1.0]\n"),
            vec!["tessellation.strings.modulus[1] = -1 MPa"],
        ),
        (
            format!("{PATTERN}[tessellation]\nrows = 2\n[tessellation.strings]\nrest_length = [20.0, 1e300]\n"),
            vec!["tessellation.strings.rest_length[1] = 1e300 mm"],
        ),
        (
            format!("{PATTERN}[tessellation]\nrows = 2\n[tessellation.strings]\nrest_length = [20.0]\n"),
            vec!["tessellation.strings.rest_length = (1 value): must give one value per row: 2"],
        ),
    ] {
        let path = file("invalid.toml", &text);
        let output = morphcut(&["check", path.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{stderr}");
        for needle in needles {
            assert!(stderr.contains(needle), "{needle:?} in {stderr}");
        }
    }
}

/// A row count out of range is refused alone: the per-row lists are not counted against a
/// number of rows the file does not give, though their values are still checked.
#[test]
fn an_invalid_row_count_is_refused_without_miscounting_the_per_row_lists() {
    for rows in ["0", "-2", "13"] {
        let text = format!(
            "{PATTERN}[tessellation]\nrows = {rows}\n[tessellation.strings]\nrest_length = [20.0, 21.0]\nmodulus = [12.0, -1.0]\n"
        );
        let path = file("invalid-rows.toml", &text);
        let output = morphcut(&["check", path.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains(&format!("tessellation.rows = {rows}: must lie in 1..=12")), "{stderr}");
        assert!(stderr.contains("tessellation.strings.modulus[1] = -1 MPa"), "{stderr}");
        assert!(!stderr.contains("one value per row"), "{stderr}");
        assert!(stderr.contains("(2 problems)"), "{stderr}");
    }
}

#[test]
fn simulate_asks_a_sheet_for_compliant_panels() {
    let sheet = template("uniform-4x3");
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sheets").join("refused");
    let _ = std::fs::remove_dir_all(&out);
    let scene = file(
        "sheet-scene.toml",
        &format!(
            "{}\n[simulation]\neffects = [\"fold_hinges\", \"strings\"]\n",
            std::fs::read_to_string(&sheet).unwrap()
        ),
    );
    {
        let args = ["simulate", scene.to_str().unwrap(), "--out", out.to_str().unwrap()];
        let output = morphcut(&args);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {}", String::from_utf8_lossy(&output.stderr));
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(stderr.contains("simulation.effects") && stderr.contains("a sheet is simulated with compliant panels"));
        assert!(!out.exists());
    }
}

/// A sheet of many states prints a line per level of equal energy, and the levels hold every
/// state, in order; too many rows is refused, naming the limit.
#[test]
fn a_large_sheet_prints_its_states_by_energy_level() {
    let path = file("eight.toml", &format!("{PATTERN}[tessellation]\nrows = 8\ncolumns = 2\n"));
    let output = morphcut(&["check", path.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(0));
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(text.contains("256 stable states over 256 branch patterns"), "{text}");
    let mut next = 1;
    for line in text.lines().filter(|l| l.contains(" N*mm  ") && l.contains("length =")) {
        let number = line.split_whitespace().next().unwrap();
        let (first, last) = number.split_once('-').unwrap_or((number, number));
        assert_eq!(first.parse::<usize>().unwrap(), next, "{line}");
        next = last.parse::<usize>().unwrap() + 1;
    }
    assert_eq!(next, 257, "the levels hold every state once");
    assert!(text.lines().count() < 80, "a line per level, not per state: {text}");
    let path = file("thirteen.toml", &format!("{PATTERN}[tessellation]\nrows = 13\n"));
    let output = morphcut(&["check", path.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("tessellation.rows = 13"));
}

/// `plot` draws a sheet's energy as a curve per class of patterns (every class in the legend,
/// the stable states marked by number) and the force to squeeze it.
#[test]
fn plot_draws_a_curve_per_class_of_patterns() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sheets").join("plot");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("programmed.svg");
    let output = morphcut(&["plot", &template("programmed-4x3"), "--out", out.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(0), "{}", String::from_utf8_lossy(&output.stderr));
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(svg.contains("4 x 3 Morph sheet"));
    // Four rows: 2 x 4 classes (how many reverted, whether row 1 is), one legend entry each.
    let texts: Vec<&str> = svg
        .split("<text")
        .skip(1)
        .filter_map(|t| t.split_once('>').and_then(|(_, rest)| rest.split_once("</text>")).map(|(text, _)| text.trim()))
        .collect();
    for legend in ["none reverted", "row 1 reverted", "row 2 reverted and 2 alike", "rows 1-4 reverted"] {
        assert!(texts.contains(&legend), "{legend} in the legend: {texts:?}");
    }
    let entries =
        texts.iter().filter(|t| t.ends_with("reverted") || t.ends_with("alike") || t.ends_with("to W1")).count();
    assert_eq!(entries, 8 + 4, "8 energy curves and 4 squeezing curves in the legends: {texts:?}");
    // States of one class lie on one point; the first of each is numbered, and classes whose
    // points lie too close to label apart share one marker.
    for marker in ["1", "2, 3", "6, 9", "12, 15", "16"] {
        assert!(texts.contains(&marker), "states {marker} marked: {texts:?}");
    }
    let tree = usvg::Tree::from_str(&svg, &usvg::Options::default()).expect("a valid SVG");
    assert!(tree.size().width() >= 1000.0);
}

fn built_sheet_fold(source: &str, name: &str) -> Value {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sheets").join(format!("fold-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    let output = morphcut(&["build", source, "--format", "fold", "--out", dir.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(0), "{}", String::from_utf8_lossy(&output.stderr));
    let path = dir.join(format!("{name}-sheet.fold"));
    if let Some(report) = crate::common::npm_fold_report(&path) {
        assert!(report.contains(r#""ok":true"#), "{report}");
    }
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn point(frame: &Value, v: u64) -> [f64; 3] {
    let c = frame["vertices_coords"][v as usize].as_array().unwrap();
    [0, 1, 2].map(|k| c[k].as_f64().unwrap())
}

/// `build --format fold` writes the sheet at rest and a frame per stable state; read back, every
/// frame keeps every edge at its rest length (the panels are rigid), and a 1 x 1 sheet's fold
/// angles are the cell file's.
#[test]
fn the_sheets_fold_file_is_isometric_in_every_stable_state() {
    let uniform = built_sheet_fold(&template("uniform-4x3"), "uniform-4x3");
    let frames = uniform["file_frames"].as_array().unwrap();
    assert_eq!(frames.len(), 16, "a frame per stable state");
    let edges = uniform["edges_vertices"].as_array().unwrap();
    let length = |frame: &Value, e: &Value| {
        let (p, q) = (point(frame, e[0].as_u64().unwrap()), point(frame, e[1].as_u64().unwrap()));
        ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
    };
    for frame in frames {
        for e in edges {
            let (rest, here) = (length(&uniform, e), length(frame, e));
            assert!((rest - here).abs() < 1e-5, "{}: edge {e} {rest} vs {here}", frame["frame_title"]);
        }
        // Each cell's own creases come first, four a cell, cells row by row; its Y (the third)
        // is a valley seen from inside while the row is expanded and a mountain once reverted.
        let reverted: Vec<u64> =
            frame["morphcut:reverted_rows"].as_array().unwrap().iter().map(|r| r.as_u64().unwrap()).collect();
        for cell in 0..12u64 {
            let y = &frame["edges_assignment"][(4 * cell + 2) as usize];
            let expected = if reverted.contains(&(cell / 3)) { "M" } else { "V" };
            assert_eq!(y, expected, "{}: cell {cell}'s Y", frame["frame_title"]);
        }
    }

    // A 1 x 1 design is the cell and builds as one; the sheet writer gives it the cell's angles.
    let design = morphcut::design::Design::default_design();
    let model = morphcut::mechanics::SheetModel::of(&design);
    let bytes = morphcut::export::write_sheet_fold("prototype", &model, &model.analyze());
    let sheet: Value = serde_json::from_slice(&bytes).unwrap();
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sheets").join("fold-cell");
    let _ = std::fs::remove_dir_all(&dir);
    assert!(morphcut(&["build", "--format", "fold", "--out", dir.to_str().unwrap()]).status.success());
    let cell: Value = serde_json::from_str(&std::fs::read_to_string(dir.join("prototype-cell.fold")).unwrap()).unwrap();
    for k in 0..4 {
        assert_eq!(sheet["edges_vertices"][k], cell["edges_vertices"][k]);
        let (a, b) = (sheet["edges_foldAngle"][k].as_f64().unwrap(), cell["edges_foldAngle"][k].as_f64().unwrap());
        assert!((a - b).abs() < 1e-5, "crease {k}: {a} vs {b}");
    }
}

fn reverse_barrier(path: &std::path::Path, reverted: &[u64]) -> f64 {
    let output = morphcut(&["check", "--json", path.to_str().unwrap()]);
    let json: Value = serde_json::from_slice(&output.stdout).unwrap();
    let sheet = &json["tessellation"];
    let states = sheet["stable_states"].as_array().unwrap();
    let rows =
        |s: &Value| s["reverted_rows"].as_array().unwrap().iter().map(|r| r.as_u64().unwrap()).collect::<Vec<_>>();
    let k = states.iter().position(|s| rows(s) == reverted).expect("the state") as u64;
    let barrier = sheet["barriers"].as_array().unwrap().iter().find(|b| b["to"].as_u64() == Some(k)).unwrap();
    barrier["reverse"].as_f64().unwrap()
}

/// `tune` on a sheet sets one row's bands for the reverse barrier of a chosen state; `check`
/// of the written file gives it, the file keeps its comments, and only that row changes. A
/// sheet without overrides gains the array, every other row at its current value. `--state`
/// and `--row` number rows from 1, as the pieces do (R1); `check --json` gives indices from 0.
#[test]
fn tune_sets_a_rows_bands_for_a_states_reverse_barrier() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sheets").join("tune");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let before = reverse_barrier(std::path::Path::new(&template("programmed-4x3")), &[1]);
    let target = before - 5.0;
    let out = dir.join("programmed.toml");
    let output = morphcut(&[
        "tune",
        &template("programmed-4x3"),
        "--target",
        &format!("reverse_barrier={target}"),
        "--state",
        "2",
        "--row",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(output.status.code(), Some(0), "{}", String::from_utf8_lossy(&output.stderr));
    let achieved = reverse_barrier(&out, &[1]);
    assert!((achieved - target).abs() <= 1e-6 * target, "{achieved} vs {target}");
    let written = std::fs::read_to_string(&out).unwrap();
    let line = written.lines().find(|l| l.starts_with("rest_length = [")).unwrap();
    assert!(line.starts_with("rest_length = [20.0, ") && line.contains(", 21.0, 21.5]"), "{line}");
    assert!(line.ends_with("# W_s of each row (mm), row 1 first"), "{line}");
    assert!(!line.contains(" 20.5,"), "row 2 moved: {line}");

    let out = dir.join("uniform.toml");
    let output = morphcut(&[
        "tune",
        &template("uniform-4x3"),
        "--target",
        "reverse_barrier=1100",
        "--state",
        "1,3",
        "--row",
        "3",
        "--adjust",
        "strings.modulus",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(output.status.code(), Some(0), "{}", String::from_utf8_lossy(&output.stderr));
    assert!((reverse_barrier(&out, &[0, 2]) - 1100.0).abs() <= 1e-6 * 1100.0);
    let written = std::fs::read_to_string(&out).unwrap();
    let line = written.lines().find(|l| l.starts_with("modulus = [")).expect("the override array");
    assert!(line.starts_with("modulus = [12.0, 12.0, ") && line.ends_with(", 12.0]"), "{line}");

    for (args, needle) in [
        (vec!["tune", &template("uniform-4x3"), "--target", "barrier=1000"], "--state"),
        (vec!["tune", "--target", "barrier=40", "--state", "1"], "one cell"),
        (
            vec!["tune", &template("uniform-4x3"), "--target", "barrier=1000", "--state", "1", "--row", "5"],
            "--row 5: the sheet has rows 1 to 4",
        ),
        (
            vec!["tune", &template("uniform-4x3"), "--target", "barrier=1000", "--state", "1", "--row", "0"],
            "numbered from 1",
        ),
        (vec!["tune", &template("uniform-4x3"), "--target", "barrier=1000", "--state", "0,2"], "numbered from 1"),
        (vec!["tune", &template("uniform-4x3"), "--target", "barrier=1000", "--state", "2,1"], "ascending"),
        (vec!["tune", &template("programmed-4x3"), "--target", "barrier=1000", "--state", "1"], "--row"),
    ] {
        let output = morphcut(&args);
        assert_eq!(output.status.code(), Some(2), "{args:?}");
        assert!(
            String::from_utf8_lossy(&output.stderr).contains(needle),
            "{args:?}: {}",
            String::from_utf8_lossy(&output.stderr)
        );
    }
}

/// A sheet can hold hybrid states when one cell alone does not snap: the expanded rows keep a
/// reverted one away from W1. `check` says so, and its exit code stays the cell's verdict.
#[test]
fn a_sheet_of_cells_that_do_not_snap_can_still_hold_hybrid_states() {
    let path = file(
        "monostable-cells.toml",
        &format!("{PATTERN}[strings]\nrest_length = 28\n[tessellation]\nrows = 3\ncolumns = 2\n"),
    );
    let output = morphcut(&["check", "--json", path.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(3), "the cell does not snap");
    let json: Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(json["bistable"], false);
    let sheet = &json["tessellation"];
    assert_eq!(sheet["multistable"], true);
    let states = sheet["stable_states"].as_array().unwrap();
    let hybrid = states.iter().find(|s| s["reverted_rows"] == serde_json::json!([0])).expect("row 0 reverted holds");
    let w1 = json["geometry"]["W1"].as_f64().unwrap();
    assert!(hybrid["W"].as_f64().unwrap() < w1 - 1.0, "held away from W1");
    assert!(states.iter().all(|s| s["reverted_rows"].as_array().unwrap().len() < 3), "all reverted does not hold");
    let text = morphcut(&["check", path.to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&text.stdout).contains("sheet      multistable: 4 stable states"));
}

/// Rows are numbered from 1 wherever a person reads them, as on the pieces (R1): `check` names
/// the state `--json` lists with reverted row index 0 "row 1 reverted", and its row limits run
/// from row 1 to the last row. No text says "row 0".
#[test]
fn check_numbers_rows_from_1_as_the_pieces_do() {
    let path = template("programmed-4x3");
    let json: Value = serde_json::from_slice(&morphcut(&["check", "--json", &path]).stdout).unwrap();
    let states = json["tessellation"]["stable_states"].as_array().unwrap();
    let first = states.iter().position(|s| s["reverted_rows"] == serde_json::json!([0])).expect("row index 0 reverted");
    let text = String::from_utf8_lossy(&morphcut(&["check", &path]).stdout).into_owned();
    let line =
        text.lines().find(|l| l.trim_start().starts_with(&format!("{}  W =", first + 1))).expect("the state's line");
    assert!(line.contains("row 1 reverted"), "{line}");
    assert!(text.contains("row limits row 1:") && text.contains("           row 4:"), "{text}");
    assert!(!text.contains("row 0") && !text.contains("rows 0"), "{text}");
}

/// `sweep` on a sheet: a row per point with whether it is multistable, its count of states and
/// the barriers to the state reached first, each what `check` says of that point.
#[test]
fn sweep_analyses_the_sheet_at_every_point() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sheets").join("sweep");
    let _ = std::fs::remove_dir_all(&dir);
    let text = format!("{PATTERN}[strings]\nrest_length = 26\n[tessellation]\nrows = 3\ncolumns = 2\n");
    let design = file("sweep.toml", &text);
    let output = morphcut(&[
        "sweep",
        design.to_str().unwrap(),
        "--vary",
        "strings.rest_length=20:29:4",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(output.status.code(), Some(0), "{}", String::from_utf8_lossy(&output.stderr));
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("strings.rest_length,multistable,stable_states,barrier_forward,barrier_reverse,invalid")
    );
    let mut counts = Vec::new();
    for line in lines {
        let fields: Vec<&str> = line.split(',').collect();
        let point = file(
            "point.toml",
            &format!("{PATTERN}[strings]\nrest_length = {}\n[tessellation]\nrows = 3\ncolumns = 2\n", fields[0]),
        );
        let json: Value =
            serde_json::from_slice(&morphcut(&["check", "--json", point.to_str().unwrap()]).stdout).unwrap();
        let sheet = &json["tessellation"];
        let states = sheet["stable_states"].as_array().unwrap().len();
        assert_eq!(fields[2].parse::<usize>().unwrap(), states, "{line}");
        assert_eq!(fields[1] == "true", sheet["multistable"].as_bool().unwrap(), "{line}");
        let first = sheet["first_reached"].as_u64().unwrap();
        let barrier = sheet["barriers"].as_array().unwrap().iter().find(|b| b["to"].as_u64() == Some(first)).unwrap();
        let forward = barrier["forward"].as_f64().unwrap();
        assert!((fields[3].parse::<f64>().unwrap() - forward).abs() < 1e-6 * forward.max(1.0), "{line}");
        counts.push(states);
    }
    assert_eq!(counts.len(), 4);
    assert!(counts.windows(2).any(|w| w[0] != w[1]), "longer bands lose states: {counts:?}");
}

/// `check` gives each row's band limits: a single row has them, a row among others is held by
/// their bands whatever its own.
#[test]
fn check_reports_each_rows_band_limits() {
    let one_row = file("one-row.toml", &format!("{PATTERN}[tessellation]\nrows = 1\ncolumns = 5\n"));
    let json: Value =
        serde_json::from_slice(&morphcut(&["check", "--json", one_row.to_str().unwrap()]).stdout).unwrap();
    let limit = &json["tessellation"]["row_limits"][0];
    let (w, e) = (limit["max_string_rest_length"].as_f64().unwrap(), limit["min_string_modulus"].as_f64().unwrap());
    // The creases between the cells stiffen the row: a shorter, stiffer band than one cell's.
    assert!(w < json["limits"]["max_string_rest_length"].as_f64().unwrap());
    assert!(e > json["limits"]["min_string_modulus"].as_f64().unwrap());
    let json: Value =
        serde_json::from_slice(&morphcut(&["check", "--json", &template("programmed-4x3")]).stdout).unwrap();
    let limits = json["tessellation"]["row_limits"].as_array().unwrap();
    assert_eq!(limits.len(), 4);
    for limit in limits {
        assert_eq!(limit["holds"], true);
        assert!(limit["max_string_rest_length"].is_null() && limit["min_string_modulus"].is_null(), "{limit}");
    }
}

/// The sheet as built has each row's strings as `build` cuts them: on the uniform template, the
/// strings of one cell as built alone (at the anchor holes, of whole strands), row by row; on
/// the programmed one each row keeps its own band, its area rounded to whole strands.
#[test]
fn the_sheet_as_built_strings_its_rows_as_a_cell_is_built() {
    use morphcut::design::Design;
    use morphcut::layers::{as_built, sheet_anchors, sheet_as_built, strands_per_string};
    use morphcut::mechanics::{EnergyModel, SheetModel};
    let load = |name: &str| Design::from_toml(&std::fs::read_to_string(template(name)).unwrap(), name).unwrap();
    let uniform = load("uniform-4x3");
    let cell = as_built(&uniform, &EnergyModel::of(&uniform)).unwrap();
    let sheet = sheet_as_built(&uniform, &SheetModel::of(&uniform), &sheet_anchors(&uniform).unwrap());
    for row in 0..4 {
        assert_eq!(sheet.row_strings(row), cell.model.strings(), "row {}", row + 1);
    }
    let programmed = load("programmed-4x3");
    let ideal = SheetModel::of(&programmed);
    let built = sheet_as_built(&programmed, &ideal, &sheet_anchors(&programmed).unwrap());
    let section = programmed.fabrication().band_section;
    for row in 0..4 {
        let (designed, strung) = (ideal.row_strings(row), built.row_strings(row));
        assert_eq!((strung.rest_length, strung.law), (designed.rest_length, designed.law), "row {}", row + 1);
        let strands = strands_per_string(designed.total_area(), section) as f64;
        assert!((strung.total_area() - 2.0 * strands * section[0] * section[1]).abs() < 1e-12, "row {}", row + 1);
        assert!(strung.strands.iter().all(|strand| strand.span_factor < 1.0), "the holes are inside the corners");
    }
}

/// A sheet whose rigid model has two stable states but, its strings at the anchor holes and of
/// whole strands (1 strand where A_s = 1.79 mm^2 asks for 1.49), only one: `check` reports both
/// and says `build` will refuse it, and `build` does (exit 3, nothing written) unless --force.
/// Its one cell as built alone still snaps, so `check`'s exit code, the cell's verdict, is 0.
#[test]
fn a_sheet_with_one_stable_state_as_built_is_refused() {
    let design = file(
        "one-state-as-built.toml",
        &format!(
            "name = \"one-state-as-built\"\n{PATTERN}[strings]\nmodulus = 1.2\narea = 1.79\n[tessellation]\nrows = 1\ncolumns = 2\n"
        ),
    );
    let json = morphcut(&["check", design.to_str().unwrap(), "--json"]);
    assert_eq!(json.status.code(), Some(0), "{}", String::from_utf8_lossy(&json.stderr));
    let report: Value = serde_json::from_slice(&json.stdout).unwrap();
    let sheet = &report["tessellation"];
    assert_eq!(sheet["stable_states"].as_array().unwrap().len(), 2);
    assert_eq!(sheet["as_built"]["stable_states"].as_array().unwrap().len(), 1);
    assert_eq!(sheet["as_built"]["multistable"], false);
    let text = String::from_utf8_lossy(&morphcut(&["check", design.to_str().unwrap()]).stdout).to_string();
    assert!(text.contains("as built   1 stable state with the strings at the anchor holes"), "{text}");
    assert!(text.contains("but the sheet as built has a single stable state"), "{text}");
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sheets").join("one-state-as-built-out");
    let _ = std::fs::remove_dir_all(&out);
    let refused = morphcut(&["build", design.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(refused.status.code(), Some(3));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("as built, its strings at the anchor holes"));
    assert!(!out.exists(), "nothing written");
    let forced = morphcut(&["build", design.to_str().unwrap(), "--out", out.to_str().unwrap(), "--force"]);
    assert!(forced.status.success(), "{}", String::from_utf8_lossy(&forced.stderr));
    assert!(String::from_utf8_lossy(&forced.stdout).contains("2 stable states in the rigid model, 1 as built"));
}
