//! `morphcut tune` hits its target to 1e-6 relative, keeps the user's comments, or says why not.

use std::path::PathBuf;
use std::process::{Command, Output};

/// Relative agreement with the target.
const TARGET_TOL: f64 = 1e-6;

fn morphcut(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_morphcut")).args(args).output().unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("tune").join(name);
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    let _ = std::fs::remove_file(&path);
    path
}

fn checked(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_slice(&morphcut(&["check", "--json", path.to_str().unwrap()]).stdout).unwrap()
}

#[test]
fn a_barrier_target_is_met_by_the_band_length_with_comments_kept() {
    let out = scratch("barrier.toml");
    let output = morphcut(&["tune", "--target", "barrier=40", "--out", out.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(0), "{}", String::from_utf8_lossy(&output.stderr));
    let json = checked(&out);
    let forward = json["barrier"]["forward"].as_f64().unwrap();
    assert!((forward - 40.0).abs() < TARGET_TOL * 40.0, "barrier {forward}");
    let text = std::fs::read_to_string(&out).unwrap();
    let template = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/templates/prototype.toml")).unwrap();
    for line in template.lines().filter(|l| l.trim_start().starts_with('#')) {
        assert!(text.contains(line), "comment kept: {line}");
    }
}

#[test]
fn snap_force_and_reverse_barrier_targets_through_other_keys() {
    for (target, adjust, key, value) in
        [("snap_force=5", "strings.modulus", "min", 5.0), ("reverse_barrier=10", "strings.area", "reverse", 10.0)]
    {
        let out = scratch(&format!("{key}.toml"));
        let output = morphcut(&["tune", "--target", target, "--adjust", adjust, "--out", out.to_str().unwrap()]);
        assert_eq!(output.status.code(), Some(0), "{target}: {}", String::from_utf8_lossy(&output.stderr));
        let said = if key == "min" { "target   snap force = 5 N\n" } else { "target   reverse barrier = 10 N*mm\n" };
        let report = String::from_utf8_lossy(&output.stdout);
        assert!(report.contains(said), "{target}, said as a person says it: {report}");
        let json = checked(&out);
        let achieved = if key == "min" {
            -json["force"]["min"]["value"].as_f64().unwrap()
        } else {
            json["barrier"]["reverse"].as_f64().unwrap()
        };
        assert!((achieved - value).abs() < TARGET_TOL * value, "{target}: {achieved}");
    }
}

/// A reverse barrier near nothing lies between the last bistable sample of the scan and the
/// edge of the bistable range, where it vanishes: 0.001 N·mm by the band's length (27.0342 mm,
/// the edge at 27.0418 mm and the scan's samples 0.29 mm apart) was called unreachable, the
/// "closest" printed as 0.001000 N*mm.
#[test]
fn a_reverse_barrier_near_the_edge_of_bistability_is_reached() {
    for (adjust, target) in [("strings.rest_length", 1e-3), ("strings.modulus", 1e-6)] {
        let out = scratch(&format!("edge-{adjust}.toml"));
        let request = format!("reverse_barrier={target}");
        let output = morphcut(&["tune", "--target", &request, "--adjust", adjust, "--out", out.to_str().unwrap()]);
        assert_eq!(output.status.code(), Some(0), "{adjust}: {}", String::from_utf8_lossy(&output.stderr));
        let reverse = checked(&out)["barrier"]["reverse"].as_f64().unwrap();
        assert!((reverse - target).abs() < TARGET_TOL * target, "{adjust}: reverse barrier {reverse}");
    }
}

#[test]
fn an_unreachable_target_exits_3_with_the_closest_value() {
    let out = scratch("unreachable.toml");
    let output = morphcut(&["tune", "--target", "reverse_barrier=1e6", "--out", out.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(3));
    assert!(
        String::from_utf8_lossy(&output.stderr).contains("cannot be reached"),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(!out.exists(), "nothing written");
    // A target far out of reach is said in a number a person can read, not in 301 digits.
    let output = morphcut(&["tune", "--target", "barrier=1e300"]);
    assert_eq!(output.status.code(), Some(3));
    let (stdout, stderr) = (String::from_utf8_lossy(&output.stdout), String::from_utf8_lossy(&output.stderr));
    assert!(stdout.contains("target   barrier = 1e300 N*mm"), "{stdout}");
    assert!(
        stderr.contains(
            "the target 1e300 N*mm cannot be reached by adjusting strings.rest_length while keeping the cell bistable"
        ),
        "{stderr}"
    );
}

#[test]
fn tune_never_replaces_a_file_and_checks_its_target() {
    let out = scratch("existing.toml");
    std::fs::write(&out, "mine").unwrap();
    let output = morphcut(&["tune", "--target", "barrier=40", "--out", out.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(1));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "mine");
    let orphan = out.with_file_name("no-such-folder").join("tuned.toml");
    let output = morphcut(&["tune", "--target", "barrier=40", "--out", orphan.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("tuned.toml: its folder does not exist"), "{stderr}");
    assert!(!orphan.parent().unwrap().exists(), "no folder created");
    let negative = morphcut(&["tune", "--target", "barrier=-4"]);
    assert_eq!(negative.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&negative.stderr);
    assert!(stderr.contains("--target = -4: must be a positive number") && !stderr.contains("design"), "{stderr}");
    assert_eq!(morphcut(&["tune", "--target", "stiffness=4"]).status.code(), Some(2));
}
