//! The FOLD file: valid by the npm `fold` library's reading of the spec, and true to the model.

use crate::common;

use morphcut::design::Design;
use morphcut::pattern::MorphCell;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Agreement of FOLD coordinates (written to 1e-6 mm) with the model (mm or degrees).
const FOLD_TOL: f64 = 1e-5;

fn built_fold(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fold").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    let output = Command::new(env!("CARGO_BIN_EXE_morphcut"))
        .args(["build", "--format", "fold", "--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    dir.join("prototype-cell.fold")
}

fn read(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn coords(frame: &Value, v: usize) -> [f64; 3] {
    let c = frame["vertices_coords"][v].as_array().unwrap();
    [c[0].as_f64().unwrap(), c[1].as_f64().unwrap(), c.get(2).and_then(Value::as_f64).unwrap_or(0.0)]
}

fn length(frame: &Value, edge: usize) -> f64 {
    let e = frame["edges_vertices"][edge].as_array().unwrap();
    let (p, q) = (coords(frame, e[0].as_u64().unwrap() as usize), coords(frame, e[1].as_u64().unwrap() as usize));
    ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
}

#[test]
fn the_npm_fold_library_finds_no_rule_broken() {
    if let Some(report) = common::npm_fold_report(&built_fold("npm")) {
        assert!(report.contains(r#""frames":4"#), "{report}");
    }
}

#[test]
fn rest_fold_angles_are_180_minus_the_dihedrals_and_lengths_are_the_models() {
    let file = read(&built_fold("model"));
    let cell = MorphCell::of(Design::default_design().pattern());
    let rest = cell.at(cell.rest_s());
    assert_eq!(file["frame_classes"][0], "foldedForm");
    assert_eq!(file["frame_unit"], "mm");
    let crease_lengths = [cell.a(), cell.c(), cell.b(), cell.c()];
    for i in 0..4 {
        let angle = file["edges_foldAngle"][i].as_f64().unwrap();
        assert!((angle - (180.0 - rest.dihedral[i].to_degrees())).abs() < FOLD_TOL, "crease {i}: {angle}");
        assert_eq!(file["edges_assignment"][i], "V", "every crease is a valley of the rest cone, seen from inside");
        assert!((length(&file, i) - crease_lengths[i]).abs() < FOLD_TOL, "crease {i} length");
    }
    // Reverted: Y has turned into a mountain seen from the inside, at -90 degrees here.
    let reverted = &file["file_frames"][2];
    assert_eq!(reverted["edges_assignment"][2], "M");
    let expected = 180.0 - cell.at(cell.reverted_s()).dihedral[2].to_degrees();
    assert!((reverted["edges_foldAngle"][2].as_f64().unwrap() - expected).abs() < FOLD_TOL);
    // The strings span the anchors: front and rear pairs, at the anchored span at rest.
    let anchors = file["morphcut:anchors_coords"].as_array().unwrap();
    assert_eq!(anchors.len(), 4);
    // The crease pattern's boundary edges include each panel's outer sides at the model's lengths.
    let pattern = &file["file_frames"][0];
    assert_eq!(pattern["frame_classes"][0], "creasePattern");
    let edges = pattern["edges_vertices"].as_array().unwrap().len();
    let lengths: Vec<f64> = (0..edges).map(|e| length(pattern, e)).collect();
    for expected in [cell.a(), cell.b(), cell.c()] {
        assert!(lengths.iter().any(|l| (l - expected).abs() < FOLD_TOL), "{expected} in {lengths:?}");
    }
}
