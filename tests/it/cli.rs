//! The `morphcut` binary as a user runs it: exit codes, messages and the JSON shape.

use std::path::PathBuf;
use std::process::{Command, Output};

fn morphcut(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_morphcut")).args(args).output().expect("morphcut runs")
}

/// Writes `text` to a design file named after the test and returns its path.
fn design_file(name: &str, text: &str) -> PathBuf {
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("{name}.toml"));
    std::fs::write(&path, text).expect("temp file written");
    path
}

fn valid_pattern() -> &'static str {
    "[pattern]\nalpha = 60.0\nbeta = 45.0\na = 25.0\nc = 20.0\nrest_psi = 60.0\n"
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

#[test]
fn default_design_is_bistable_and_exits_zero() {
    let output = morphcut(&["check"]);
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    let text = String::from_utf8(output.stdout).unwrap();
    assert!(text.contains("stable states"), "{text}");
    assert!(text.contains("verdict    bistable"), "{text}");
}

#[test]
fn json_has_the_documented_shape() {
    let output = morphcut(&["check", "--json"]);
    assert_eq!(output.status.code(), Some(0));
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).expect("valid JSON");
    assert_eq!(json["name"], "prototype");
    assert_eq!(json["bistable"], true);
    for key in ["b", "W0", "L0", "W1", "L1", "L2", "psi_max_deg", "k_f"] {
        assert!(json["geometry"][key].is_f64(), "geometry.{key}");
    }
    let states = json["stable_states"].as_array().unwrap();
    assert_eq!(states.len(), 2);
    assert!(states[0]["L"].as_f64() > states[1]["L"].as_f64(), "ordered from rest along the path");
    for key in ["L", "W", "energy", "forward", "reverse"] {
        assert!(json["barrier"][key].is_f64(), "barrier.{key}");
    }
    assert!(json["force"]["min"]["value"].as_f64().unwrap() < 0.0);
    assert!(json["force"]["max"]["value"].as_f64().unwrap() > 0.0);
    assert!(json["limits"]["max_string_rest_length"].is_f64());
    assert!(json["limits"]["min_string_modulus"].is_f64());
    let built = &json["as_built"];
    assert_eq!(built["bistable"], true);
    assert!(built["span_factors"][0].as_f64().unwrap() < 1.0, "holes inset from the corners shorten the span");
    assert_eq!(built["stable_states"].as_array().unwrap().len(), 2);
    assert!(built["barrier"]["forward"].is_f64());
}

#[test]
fn the_template_is_the_embedded_default() {
    let template = concat!(env!("CARGO_MANIFEST_DIR"), "/templates/prototype.toml");
    assert_eq!(morphcut(&["check", "--json", template]).stdout, morphcut(&["check", "--json"]).stdout);
}

#[test]
fn a_monostable_design_exits_3_and_says_which_limit_it_crossed() {
    let path = design_file("monostable", &format!("{}[strings]\nrest_length = 27.5\n", valid_pattern()));
    let output = morphcut(&["check", "--json", path.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(3));
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).expect("JSON still printed");
    assert_eq!(json["bistable"], false);
    assert!(json["barrier"].is_null());
    let message = stderr(&output);
    assert!(message.contains("strings.rest_length = 27.500 mm"), "{message}");
    assert!(message.contains("longer than the longest band that still snaps"), "{message}");
}

/// A monostable cell whose force never turns positive has no peak pull: its largest force is its
/// rest state's zero, -1.3e-16 N by round-off, which the report printed as a pull of -0.000000 N
/// and the plot marked as its peak pull.
#[test]
fn a_cell_that_never_pulls_back_has_no_peak_pull() {
    let path = design_file(
        "never-pulls",
        "[pattern]\nalpha = 60.0\nbeta = 45.0\na = 25.0\nc = 20.0\nrest_psi = 80.0\n[strings]\nmodulus = 2.0\n",
    );
    let json: serde_json::Value =
        serde_json::from_slice(&morphcut(&["check", "--json", path.to_str().unwrap()]).stdout).unwrap();
    assert!(json["force"]["max"]["value"].as_f64().unwrap().abs() < 1e-12, "{}", json["force"]);
    let output = morphcut(&["check", path.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(text.contains("peak pull none: the force never turns positive along the path"), "{text}");
    assert!(text.contains("peak push -0.522649 N"), "{text}");
    assert!(!text.contains("-0.000000"), "{text}");
    // The plot marks the peak push alone.
    let svg = path.with_extension("svg");
    let plotted = morphcut(&["plot", path.to_str().unwrap(), "--out", svg.to_str().unwrap()]);
    assert!(plotted.status.success(), "{}", stderr(&plotted));
    let svg = std::fs::read_to_string(svg).unwrap();
    assert!(svg.contains("peak push") && !svg.contains("peak pull"), "the plot's markers");
}

/// Each way a design can be invalid: exit code 2 and a message naming the field.
#[test]
fn invalid_designs_exit_2_naming_the_field_and_reason() {
    let pattern = |alpha: &str, beta: &str, rest_psi: &str| {
        format!("[pattern]\nalpha = {alpha}\nbeta = {beta}\na = 25.0\nc = 20.0\nrest_psi = {rest_psi}\n")
    };
    let cases: Vec<(&str, String, &[&str])> = vec![
        ("alpha_below_beta", pattern("40", "45", "30"), &["pattern.alpha = 40°", "swap"]),
        ("alpha_equals_beta", pattern("45", "45", "30"), &["pattern.alpha = 45°", "equals pattern.beta"]),
        ("rest_beyond_psi_max", pattern("60", "45", "95"), &["pattern.rest_psi = 95°", "psi_max = 2*beta = 90°"]),
        ("rest_at_psi_max", pattern("60", "45", "90"), &["pattern.rest_psi = 90°"]),
        ("no_orthorhombic_cell", pattern("100", "30", "30"), &["pattern.alpha = 100°", "cos(alpha)*cos(beta)"]),
        ("huge_alpha_readable", pattern("1e300", "30", "30"), &["pattern.alpha = 1e300°", "keep alpha below 90°"]),
        ("huge_beta_readable", pattern("60", "1e300", "30"), &["pattern.beta = 1e300°", "swap"]),
        ("huge_rest_psi_readable", pattern("60", "45", "1e300"), &["pattern.rest_psi = 1e300°", "psi_max"]),
        (
            "huge_poisson_readable",
            format!("{}[hinges]\npoisson = 1e300\n", valid_pattern()),
            &["hinges.poisson = 1e300: must lie in (-1, 0.5]"],
        ),
        (
            "negative_length",
            valid_pattern().replace("a = 25.0", "a = -3.0"),
            &["pattern.a = -3 mm", "must lie in [0.1, 10000] mm"],
        ),
        ("zero_c", valid_pattern().replace("c = 20.0", "c = 0.0"), &["pattern.c = 0 mm", "must lie in"]),
        ("nan_angle", pattern("nan", "45", "30"), &["pattern.alpha = NaN", "not a finite number"]),
        ("zero_modulus", format!("{}[strings]\nmodulus = 0.0\n", valid_pattern()), &["strings.modulus = 0 MPa"]),
        (
            "negative_panel_modulus",
            format!("{}[hinges]\npanel_modulus = -5\n", valid_pattern()),
            &["hinges.panel_modulus"],
        ),
        (
            "equal_ogden",
            format!("{}[strings]\nogden = [2.0, 2.0]\n", valid_pattern()),
            &["strings.ogden", "must differ"],
        ),
        (
            "negative_rest_length",
            format!("{}[strings]\nrest_length = -1.0\n", valid_pattern()),
            &["strings.rest_length"],
        ),
        (
            "default_band_stretched_past_breaking",
            valid_pattern().replace("rest_psi = 60.0", "rest_psi = 5.0"),
            &["strings.rest_length = not set", "W0 = 1.7448 mm", "stretch 16.2x", "at least 2.8284 mm"],
        ),
        ("unknown_key", valid_pattern().replace("alpha", "alph"), &["unknown field `alph`"]),
        ("syntax_error", format!("{}[strings\nmodulus = 3\n", valid_pattern()), &["line 7"]),
        ("wrong_type", valid_pattern().replace("a = 25.0", "a = \"long\""), &["invalid type", "line 4"]),
    ];
    for (name, text, needles) in cases {
        let path = design_file(name, &text);
        let output = morphcut(&["check", path.to_str().unwrap()]);
        let message = stderr(&output);
        assert_eq!(output.status.code(), Some(2), "{name}: {message}");
        assert!(message.contains(path.to_str().unwrap()), "{name} names the file: {message}");
        for needle in needles {
            assert!(message.contains(needle), "{name}: expected {needle:?} in {message}");
        }
    }
}

#[test]
fn every_problem_is_reported_at_once() {
    let path = design_file(
        "many_problems",
        &format!("{}[strings]\nmodulus = -1\narea = 0\n", valid_pattern().replace("c = 20.0", "c = -1")),
    );
    let message = stderr(&morphcut(&["check", path.to_str().unwrap()]));
    assert!(message.contains("3 problems"), "{message}");
    for field in ["pattern.c", "strings.modulus", "strings.area"] {
        assert!(message.contains(field), "{field} in {message}");
    }
}

#[test]
fn a_missing_file_exits_1_and_usage_errors_exit_2() {
    let output = morphcut(&["check", "/nonexistent/design.toml"]);
    assert_eq!(output.status.code(), Some(1));
    assert!(stderr(&output).contains("/nonexistent/design.toml"));
    assert_eq!(morphcut(&["check", "--bogus"]).status.code(), Some(2));
}

#[test]
fn a_design_that_cannot_be_fabricated_is_still_analysed() {
    // b = 10·cos 75° / cos 30° = 2.99 mm: too short for the default anchor holes.
    let path = design_file("tiny_b", "[pattern]\nalpha = 75\nbeta = 30\na = 10\nc = 40\nrest_psi = 20\n");
    let output = morphcut(&["check", "--json", path.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert!(json["as_built"].is_null());
    assert!(json["fabrication_problem"].as_str().unwrap().contains("fabrication.anchor_inset"));
    let build = morphcut(&["build", path.to_str().unwrap(), "--out", env!("CARGO_TARGET_TMPDIR")]);
    assert_eq!(build.status.code(), Some(2), "build refuses it as a design error");
    assert!(stderr(&build).contains("fabrication.anchor_inset"));
}

#[test]
fn check_warns_when_thick_covers_would_collide() {
    let path = design_file("thick_covers", &format!("{}[fabrication]\ncover_thickness = 2.0\n", valid_pattern()));
    let output = morphcut(&["check", path.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(text.contains("WARNING: the covers across crease"), "{text}");
    let json: serde_json::Value =
        serde_json::from_slice(&morphcut(&["check", "--json", path.to_str().unwrap()]).stdout).unwrap();
    assert_eq!(json["as_built"]["clearance"]["blocks_folding"], true);
    let default: serde_json::Value = serde_json::from_slice(&morphcut(&["check", "--json"]).stdout).unwrap();
    assert_eq!(default["as_built"]["clearance"]["blocks_folding"], false);
    assert!(default["as_built"]["clearance"]["min"].as_f64().unwrap() > 0.0);
}

/// A cell whose creases alone hold two states (α = 89.5°, β = 81.4°: hinges only, a barrier of
/// hundreds of N·mm) snaps with bands of any stiffness. Its softest band was printed as
/// "E_s >= 0.0000 MPa", reached by halving the modulus down to zero; it is now said in words, and
/// the JSON's limit is exactly 0.
#[test]
fn a_cell_its_creases_alone_snap_takes_bands_of_any_stiffness() {
    let path = design_file(
        "creases_alone",
        "[pattern]\nalpha = 89.509\nbeta = 81.361\na = 25\nc = 11.033\nrest_psi = 34.199\n[strings]\nmodulus = 1.4813\n",
    );
    let output = morphcut(&["check", path.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(
        text.contains("softest band that snaps  any: the creases alone hold both states  (design 1.4813 MPa)"),
        "{text}"
    );
    let output = morphcut(&["check", "--json", path.to_str().unwrap()]);
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(json["limits"]["min_string_modulus"].as_f64(), Some(0.0));
    // With no band stiffness at all the analysis agrees: still bistable.
    let bare = design_file(
        "creases_alone_bare",
        "[pattern]\nalpha = 89.509\nbeta = 81.361\na = 25\nc = 11.033\nrest_psi = 34.199\n[strings]\nmodulus = 0.001\n",
    );
    let json: serde_json::Value =
        serde_json::from_slice(&morphcut(&["check", "--json", bare.to_str().unwrap()]).stdout).unwrap();
    assert_eq!(json["bistable"].as_bool(), Some(true), "{json}");
}
