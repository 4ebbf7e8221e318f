//! `morphcut sweep`: its CSV, its gaps, and a bistable boundary that agrees with `check`'s limits.

use std::path::PathBuf;
use std::process::{Command, Output};

/// Agreement of the swept boundary with the programmability limits (relative).
const BOUNDARY_TOL: f64 = 1e-3;

fn morphcut(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_morphcut")).args(args).output().unwrap()
}

fn sweep(name: &str, vary: &[&str]) -> (Output, Vec<Vec<String>>) {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sweep").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    let mut args = vec!["sweep", "--out", dir.to_str().unwrap()];
    for v in vary {
        args.extend(["--vary", v]);
    }
    let output = morphcut(&args);
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap_or_default();
    let rows = csv.lines().map(fields).collect();
    (output, rows)
}

/// The fields of one CSV line (RFC 4180): a quoted field may hold commas and doubled quotes.
fn fields(line: &str) -> Vec<String> {
    let (mut fields, mut field, mut quoted, mut chars) = (Vec::new(), String::new(), false, line.chars().peekable());
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                field.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => fields.push(std::mem::take(&mut field)),
            _ => field.push(c),
        }
    }
    assert!(!quoted, "a quoted field ends on its line: {line}");
    fields.push(field);
    fields
}

fn limits() -> (f64, f64) {
    let json: serde_json::Value = serde_json::from_slice(&morphcut(&["check", "--json"]).stdout).unwrap();
    (json["limits"]["max_string_rest_length"].as_f64().unwrap(), json["limits"]["min_string_modulus"].as_f64().unwrap())
}

/// The first swept value where the verdict flips, as the midpoint of the two grid values.
fn boundary(rows: &[Vec<String>]) -> f64 {
    let body = &rows[1..];
    let k = (1..body.len()).find(|&k| body[k][1] != body[k - 1][1]).expect("the verdict flips");
    0.5 * (body[k][0].parse::<f64>().unwrap() + body[k - 1][0].parse::<f64>().unwrap())
}

#[test]
fn the_swept_boundary_is_checks_limit() {
    let (max_rest, min_modulus) = limits();
    let (output, rows) = sweep("rest", &["strings.rest_length=26:28:801"]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    assert_eq!(
        rows[0],
        ["strings.rest_length", "bistable", "barrier_forward", "barrier_reverse", "force_min", "force_max", "invalid"]
    );
    assert_eq!(rows.len(), 802);
    // The grid's values read as typed steps of 0.0025 mm, not with the round-off of adding them.
    let values: Vec<&str> = rows[1..].iter().map(|row| row[0].as_str()).collect();
    assert_eq!(values[..4], ["26", "26.0025", "26.005", "26.0075"]);
    assert_eq!(values[800], "28");
    assert!(values.iter().all(|value| value.len() <= 7), "{values:?}");
    // A monostable point has no barrier, and says so with empty columns, not a height of zero.
    for row in &rows[1..] {
        let barriers_given = !row[2].is_empty() && !row[3].is_empty();
        assert_eq!(row[1] == "true", barriers_given, "{row:?}");
        assert!(row[4].parse::<f64>().is_ok() && row[5].parse::<f64>().is_ok(), "{row:?}");
        assert!(!row[4].starts_with("-0.000000000") && !row[5].starts_with("-0.000000000"), "{row:?}");
    }
    let found = boundary(&rows);
    assert!((found - max_rest).abs() < BOUNDARY_TOL * max_rest, "sweep {found}, check {max_rest}");
    let (_, rows) = sweep("modulus", &["strings.modulus=0.3:0.4:801"]);
    let found = boundary(&rows);
    assert!((found - min_modulus).abs() < BOUNDARY_TOL * min_modulus, "sweep {found}, check {min_modulus}");
}

#[test]
fn two_axes_give_a_grid_and_a_phase_map_and_stay_quiet_when_piped() {
    let (output, rows) = sweep("grid", &["strings.modulus=1:20:7", "strings.rest_length=18:30:5"]);
    assert!(output.status.success());
    assert!(output.stderr.is_empty(), "no progress bar when not on a terminal");
    assert_eq!(rows[0][..2], ["strings.modulus".to_string(), "strings.rest_length".to_string()]);
    assert_eq!(rows.len(), 1 + 35);
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sweep").join("grid");
    let svg = std::fs::read_to_string(dir.join("phase-map.svg")).unwrap();
    for label in
        ["strings.modulus (MPa)", "strings.rest_length (mm)", "monostable", "forward barrier", "N*mm", "this design"]
    {
        assert!(svg.contains(label), "{label} on the map");
    }
}

#[test]
fn invalid_points_are_gaps_not_crashes() {
    let (output, rows) = sweep("gaps", &["pattern.rest_psi=80:100:21"]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let invalid: Vec<&Vec<String>> = rows[1..].iter().filter(|r| r[1].is_empty()).collect();
    // rest_psi >= 2 * beta = 90 is invalid: 90, 91, ..., 100.
    assert_eq!(invalid.len(), 11);
    // Each row has every column, and an invalid one says why as `check` would, naming the key,
    // its value and the limit; a valid one leaves the column empty.
    for row in &rows[1..] {
        assert_eq!(row.len(), 7, "{row:?}");
        let why = format!("pattern.rest_psi = {}°: must be below psi_max = 2*beta = 90°", row[0]);
        assert_eq!(row[6].starts_with(&why), row[1].is_empty(), "{row:?}");
        assert_eq!(row[6].is_empty(), !row[1].is_empty(), "{row:?}");
    }
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        stdout.contains("11 invalid (the CSV's column invalid says why; the first: pattern.rest_psi = 90°"),
        "{stdout}"
    );
}

/// A monostable cell's largest force is its rest state's zero: written 0.000000000, where it
/// read -0.000000000 (at rest_psi = 80° and E_s = 2 MPa).
#[test]
fn a_force_that_rounds_to_zero_has_no_minus_sign() {
    let (output, rows) = sweep("zero", &["pattern.rest_psi=80:85:2", "strings.modulus=2:5:2"]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    assert_eq!(rows[1][..3], ["80", "2", "false"]);
    assert_eq!(rows[1][6], "0.000000000", "{:?}", rows[1]);
    assert!(rows.iter().flatten().all(|field| !field.starts_with("-0.000000000")), "{rows:?}");
}

#[test]
fn a_misspelt_key_is_an_error() {
    let (output, _) = sweep("typo", &["strings.modulu=1:2:3"]);
    assert!(!output.status.success());
    assert!(String::from_utf8_lossy(&output.stderr).contains("modulu"));
    assert_eq!(morphcut(&["sweep", "--vary", "strings.modulus=1:2"]).status.code(), Some(2));
}

/// A key the design overrides row by row varies nothing: the programmed template's
/// `tessellation.strings.modulus` gave every point of a `strings.modulus` sweep the same
/// barriers (923.103 N·mm), as if the bands' stiffness did not matter. Such a sweep, and one of a
/// sheet's size, which takes whole numbers, are refused with the key and the reason; a key the
/// rows share still sweeps.
#[test]
fn a_key_that_varies_nothing_or_takes_whole_numbers_is_refused() {
    let programmed = concat!(env!("CARGO_MANIFEST_DIR"), "/templates/sheets/programmed-4x3.toml");
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sweep").join("overridden");
    let run = |vary: &str| {
        let _ = std::fs::remove_dir_all(&dir);
        morphcut(&["sweep", programmed, "--vary", vary, "--out", dir.to_str().unwrap()])
    };
    for (vary, reason) in [
        ("strings.modulus=1:30:5", "tessellation.strings.modulus gives every row its own value"),
        ("strings.rest_length=18:24:3", "tessellation.strings.rest_length gives every row its own value"),
        ("tessellation.rows=1:3:3", "takes whole numbers"),
    ] {
        let output = run(vary);
        assert_eq!(output.status.code(), Some(2), "{vary}");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(stderr.contains(reason), "{vary}: {stderr}");
        assert!(!dir.exists(), "{vary}: nothing written");
    }
    let output = run("strings.area=1:5:3");
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    let barriers: Vec<&str> = csv.lines().skip(1).map(|row| row.split(',').nth(3).unwrap()).collect();
    assert!(barriers.windows(2).all(|pair| pair[0] != pair[1]), "the area changes the barrier: {barriers:?}");
}

/// A sheet's barriers spanning decades (2.6e6 to 20 N·mm as its rest angle goes from 10° to
/// 85°) sit on a logarithmic ramp, and every point has its expanded state and a barrier from it.
#[test]
fn a_sheets_barriers_over_decades_sit_on_a_log_ramp() {
    let uniform = concat!(env!("CARGO_MANIFEST_DIR"), "/templates/sheets/uniform-4x3.toml");
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sweep").join("decades");
    let _ = std::fs::remove_dir_all(&dir);
    let output = morphcut(&["sweep", uniform, "--vary", "pattern.rest_psi=10:85:16", "--out", dir.to_str().unwrap()]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv.lines().skip(1).map(|row| row.split(',').collect()).collect();
    assert_eq!(rows.len(), 16);
    assert!(rows.iter().all(|row| row[1..3] == ["true", "16"] && row[3].parse::<f64>().is_ok()), "{rows:?}");
    let svg = std::fs::read_to_string(dir.join("phase-map.svg")).unwrap();
    assert!(svg.contains("ramp: log scale") && !svg.contains("expanded not stable"), "{svg}");
}
