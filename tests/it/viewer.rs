//! The viewer page (issue 18): its embedded numbers are `check`'s (or `simulate`'s), it is small
//! and needs no network, and in Debian's headless Chromium it draws, follows the slider to the
//! barrier, plays the snap into the reverted state and looks like its golden picture at rest.

use super::common::browser_report;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The largest page for one cell (the limit).
const MAX_CELL_PAGE_BYTES: usize = 2_000_000;
/// The most of the golden picture's pixels that may differ (by more than the checker's
/// per-channel tolerance): antialiasing and font hinting across Chromium builds.
const MAX_GOLDEN_DIFFERENCE: f64 = 0.02;
/// Printed quantities are rounded to 1e-6 in the page.
const PAGE_VALUE_TOL: f64 = 1e-6;
/// Points are written to 1e-3 mm: lengths and distances between them within this (mm).
const PAGE_POINT_TOL: f64 = 5e-3;

fn morphcut(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_morphcut")).args(args).output().unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("viewer").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The JSON embedded in a page.
fn embedded(page: &str) -> Value {
    let open = "<script type=\"application/json\" id=\"morphcut-data\">";
    let start = page.find(open).expect("the page embeds its data") + open.len();
    let end = start + page[start..].find("</script>").unwrap();
    serde_json::from_str(&page[start..end]).unwrap()
}

fn built_page(dir: &Path, args: &[&str]) -> PathBuf {
    let out = dir.to_str().unwrap();
    let mut all = vec!["build", "--format", "html", "--out", out];
    all.extend(args);
    let output = morphcut(&all);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let html: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "html"))
        .collect();
    assert_eq!(html.len(), 1, "one page: {html:?}");
    html[0].clone()
}

fn close(a: &Value, b: f64, what: &str) {
    let a = a.as_f64().unwrap_or_else(|| panic!("{what}: {a}"));
    assert!((a - b).abs() <= PAGE_VALUE_TOL * b.abs().max(1.0), "{what}: page {a}, check {b}");
}

#[test]
fn the_cell_page_shows_checks_numbers_and_needs_no_network() {
    let dir = scratch("cell-data");
    let page_path = built_page(&dir, &[]);
    let bytes = std::fs::read(&page_path).unwrap();
    assert!(bytes.len() < MAX_CELL_PAGE_BYTES, "{} bytes", bytes.len());
    let page = String::from_utf8(bytes).unwrap();
    for remote in ["http:", "https:", "//cdn", "src=\"", "@import"] {
        assert!(!page.contains(remote), "the page loads nothing: found {remote}");
    }
    let data = embedded(&page);
    let check: Value = serde_json::from_slice(&morphcut(&["check", "--json"]).stdout).unwrap();
    let built = &check["as_built"];

    let path = &data["paths"][0];
    let frames: Vec<&Value> =
        path["frames"].as_array().unwrap().iter().map(|k| &data["frames"][k.as_u64().unwrap() as usize]).collect();
    let s: Vec<f64> = frames.iter().map(|f| f["s"].as_f64().unwrap()).collect();
    assert!(s.windows(2).all(|w| w[0] > w[1]), "the slider runs one way along the path");
    let mark = |kind: &str, k: usize| -> &Value {
        let marks: Vec<&Value> = path["marks"].as_array().unwrap().iter().filter(|m| m["kind"] == kind).collect();
        frames[marks[k]["at"].as_u64().unwrap() as usize]
    };
    for (k, state) in built["stable_states"].as_array().unwrap().iter().enumerate() {
        close(&mark("stable", k)["energy"], state["energy"].as_f64().unwrap(), "stable energy");
        close(&mark("stable", k)["length"], state["L"].as_f64().unwrap(), "stable length");
        close(&mark("stable", k)["width"], state["W"].as_f64().unwrap(), "stable width");
    }
    close(&mark("barrier", 0)["energy"], built["barrier"]["energy"].as_f64().unwrap(), "barrier energy");
    close(&mark("barrier", 0)["length"], built["barrier"]["L"].as_f64().unwrap(), "barrier length");
    close(&mark("psi_max", 0)["length"], check["geometry"]["L1"].as_f64().unwrap(), "L1 at psi_max");
    // The peak push as built is the force chart's minimum.
    let push = frames.iter().map(|f| f["force"].as_f64().unwrap()).fold(f64::INFINITY, f64::min);
    let peak = built["force"]["min"]["value"].as_f64().unwrap();
    assert!((push - peak).abs() < 0.01 * peak.abs(), "sampled peak push {push} against {peak}");
    // The strings' stretch is W / W_s; slack at rest.
    let rest_length = check["strings"]["rest_length"].as_f64().unwrap();
    for frame in &frames {
        for stretch in frame["stretch"].as_array().unwrap() {
            close(stretch, frame["width"].as_f64().unwrap() / rest_length, "stretch");
        }
    }
    // Covers on every panel, inside it.
    for face in data["faces"].as_array().unwrap() {
        for corner in face["cover"].as_array().unwrap().iter().chain(face["decor"].as_array().unwrap()) {
            let [u, v] = [0, 1].map(|i| corner[i].as_f64().unwrap());
            assert!(u > 0.0 && u < 1.0 && v > 0.0 && v < 1.0, "{}: {corner}", face["name"]);
        }
    }
}

#[test]
fn the_cell_page_works_in_headless_chromium() {
    let dir = scratch("cell-browser");
    let page = built_page(&dir, &[]);
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/viewer/prototype-rest.png");
    let shot = dir.join("rest.png");
    let bless = std::env::var_os("MORPHCUT_BLESS").is_some();
    assert!(bless || golden.is_file(), "{} is missing; bless it with MORPHCUT_BLESS=1", golden.display());
    let Some(report) = browser_report(&page, &shot, (!bless).then_some(golden.as_path())) else { return };
    assert_eq!(report["console_errors"], serde_json::json!([]), "{report:#}");
    assert_eq!(report["network_requests"], serde_json::json!([]), "{report:#}");

    let rest = &report["rest"];
    assert!(rest["coloured_fraction"].as_f64().unwrap() > 0.05, "the view is not blank: {rest}");
    assert!(rest["distinct_colours"].as_u64().unwrap() > 50, "shaded, not flat: {rest}");
    assert_eq!(rest["mark"], "stable", "it opens at the expanded state");

    let barrier = &report["barrier"];
    assert_eq!(barrier["mark"], "barrier");
    assert!(barrier["changed_fraction"].as_f64().unwrap() > 0.01, "the picture changes: {barrier}");
    assert_ne!(barrier["marker"], rest["marker"], "the chart's marker follows the slider");
    assert!(barrier["readout"].as_str().unwrap().contains("barrier"));

    let play = &report["play"];
    assert_eq!(play["playing"], "done");
    assert_eq!(play["mark"], "stable");
    assert!(play["end_label"].as_str().unwrap().starts_with("reverted"), "play lands in the reverted state: {play}");
    assert!(report["orbit_changed_fraction"].as_f64().unwrap() > 0.01, "dragging turns the view");
    assert!(report["zoom_changed_fraction"].as_f64().unwrap() > 0.01, "the wheel zooms: {report:#}");
    assert!(report["pan_changed_fraction"].as_f64().unwrap() > 0.01, "a right-button drag pans: {report:#}");

    if bless {
        std::fs::create_dir_all(golden.parent().unwrap()).unwrap();
        std::fs::copy(&shot, &golden).unwrap();
        return;
    }
    let compared = &report["golden"];
    assert_eq!(compared["same_size"], true, "{compared}");
    let differing = compared["differing_fraction"].as_f64().unwrap();
    assert!(
        differing < MAX_GOLDEN_DIFFERENCE,
        "{:.2} % of the pixels differ from {}; the new picture is {} (bless with MORPHCUT_BLESS=1 if meant)",
        100.0 * differing,
        golden.display(),
        shot.display()
    );
}

/// A sheet's page draws the sheet as built, its strings at the anchor holes: a path to each of
/// `check`'s stable states as built, ending at its energy and length.
#[test]
fn the_sheet_page_lists_every_stable_state_with_its_path() {
    let dir = scratch("sheet");
    let template = format!("{}/templates/sheets/programmed-4x3.toml", env!("CARGO_MANIFEST_DIR"));
    let page = built_page(&dir, &[&template]);
    let data = embedded(&std::fs::read_to_string(&page).unwrap());
    let check: Value = serde_json::from_slice(&morphcut(&["check", "--json", &template]).stdout).unwrap();
    let states = check["tessellation"]["as_built"]["stable_states"].as_array().unwrap();
    let paths = data["paths"].as_array().unwrap();
    assert_eq!(paths.len(), states.len(), "a path per stable state");
    assert_eq!(data["length_axis"], "sheet length (mm)");
    let frames = data["frames"].as_array().unwrap();
    for (path, state) in paths.iter().zip(states) {
        let last = &frames[path["frames"].as_array().unwrap().last().unwrap().as_u64().unwrap() as usize];
        let reverted = state["reverted_rows"].as_array().unwrap();
        if !reverted.is_empty() {
            close(&last["energy"], state["energy"].as_f64().unwrap(), "the path ends in its state");
            close(&last["length"], state["length"].as_f64().unwrap(), "at its length");
        }
        let w1 = path["marks"].as_array().unwrap().iter().find(|m| m["kind"] == "psi_max").unwrap();
        let at = &frames[path["frames"][w1["at"].as_u64().unwrap() as usize].as_u64().unwrap() as usize];
        close(&at["width"], check["geometry"]["W1"].as_f64().unwrap(), "W1");
    }
    let shot = dir.join("rest.png");
    let Some(report) = browser_report(&page, &shot, None) else { return };
    assert_eq!(report["console_errors"], serde_json::json!([]), "{report:#}");
    let opened = report["paths"].as_array().unwrap();
    assert_eq!(opened.len(), states.len());
    for (k, path) in opened.iter().enumerate() {
        assert_eq!(path["path"], k);
        assert!(path["coloured_fraction"].as_f64().unwrap() > 0.02, "state {} is drawn: {path}", k + 1);
    }
    assert_eq!(report["play"]["mark"], "stable", "play ends in a stable state");
}

/// A sheet's page carries every panel's cover and decorative paper as `build` cuts them: on each
/// panel, inside it, and in the sheet at rest as large as the piece cut for it.
#[test]
fn the_sheet_page_draws_every_panels_cover_and_decorative_paper() {
    use morphcut::design::Design;
    use morphcut::layers::polygon::{P2, signed_area};
    use morphcut::layers::{Material, sheet_anchors, sheet_layers};
    use morphcut::pattern::{MorphCell, Tessellation};
    let dir = scratch("sheet-layers");
    let template = format!("{}/templates/sheets/programmed-4x3.toml", env!("CARGO_MANIFEST_DIR"));
    let data = embedded(&std::fs::read_to_string(built_page(&dir, &[&template])).unwrap());
    assert!(data["layers"]["cover"].as_f64().unwrap() > 0.0, "the layers' thicknesses: {}", data["layers"]);
    let design = Design::from_toml(&std::fs::read_to_string(&template).unwrap(), "programmed-4x3").unwrap();
    let spec = design.tessellation();
    let cell = MorphCell::of(design.pattern());
    let pattern = Tessellation::sheet(spec.rows, spec.columns);
    let layers = sheet_layers(&cell, &pattern, design.fabrication(), &sheet_anchors(&design).unwrap()).unwrap();
    let rest = &data["frames"][0]["points"];
    let faces = data["faces"].as_array().unwrap();
    assert_eq!(faces.len(), pattern.panels.len());
    for (face, panel) in faces.iter().zip(&pattern.panels) {
        let corner = |k: usize| -> [f64; 3] {
            let v = face["vertices"][k].as_u64().unwrap() as usize;
            [0, 1, 2].map(|i| rest[v][i].as_f64().unwrap())
        };
        let [o, first, second] = [corner(0), corner(1), corner(3)];
        let [e1, e2] = [first, second].map(|p| [0, 1, 2].map(|i| p[i] - o[i]));
        let cross = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]];
        let panel_area = cross.iter().map(|c| c * c).sum::<f64>().sqrt();
        for (key, material) in [("cover", Material::Cover), ("decor", Material::Decorative)] {
            let outline: Vec<P2> = face[key]
                .as_array()
                .unwrap_or_else(|| panic!("{}: no {key}", face["name"]))
                .iter()
                .map(|c| P2::new(c[0].as_f64().unwrap(), c[1].as_f64().unwrap()))
                .collect();
            for p in &outline {
                assert!(
                    p.x > 0.0 && p.x < 1.0 && p.y > 0.0 && p.y < 1.0,
                    "{} {key}: {p} leaves the panel",
                    face["name"]
                );
            }
            let cut = layers
                .pieces
                .iter()
                .find(|piece| {
                    piece.material == material
                        && piece.panels[0].cell == panel.cell
                        && piece.panels[0].panel == panel.panel
                })
                .expect("a piece for every panel");
            let drawn = signed_area(&outline).abs() * panel_area;
            let piece = signed_area(&cut.outline).abs();
            assert!((drawn - piece).abs() < 1e-4 * piece, "{} {key}: {drawn} mm² drawn, {piece} mm² cut", face["name"]);
        }
    }
}

/// A sheet `build` that cuts the layers hands them to its page, which is the page `view` writes,
/// where they are cut again.
#[test]
fn a_sheet_builds_page_with_its_cut_files_is_views_page() {
    let dir = scratch("sheet-build-and-view");
    let template = format!("{}/templates/sheets/programmed-4x3.toml", env!("CARGO_MANIFEST_DIR"));
    let built = dir.join("built");
    let output = morphcut(&["build", "--format", "svg,html", "--out", built.to_str().unwrap(), &template]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    assert!(built.join("programmed-4x3-base-1.svg").exists(), "the cut files are written beside the page");
    let viewed = dir.join("viewed.html");
    let output = morphcut(&["view", "--out", viewed.to_str().unwrap(), &template]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let from_build = embedded(&std::fs::read_to_string(built.join("programmed-4x3-viewer.html")).unwrap());
    let from_view = embedded(&std::fs::read_to_string(&viewed).unwrap());
    assert!(from_build["faces"][0]["cover"].is_array(), "the page carries the cut covers");
    assert_eq!(from_build, from_view);
}

/// A sheet's strings run through the anchor holes as `build` cuts them: in every frame each hole
/// lies in its panel, as far from both far edges as the plan's inset, and each string spans its
/// span factor times the far corners' distance, as the mechanics has it.
#[test]
fn the_sheet_pages_strings_run_through_the_anchor_holes() {
    use morphcut::design::Design;
    use morphcut::layers::sheet_anchors;
    type P = [f64; 3];
    let sub = |a: P, b: P| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let norm = |a: P| a.iter().map(|c| c * c).sum::<f64>().sqrt();
    let cross = |a: P, b: P| [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
    // Distance of `p` from the line through `a` and `b`.
    let off_line = |p: P, a: P, b: P| norm(cross(sub(p, a), sub(b, a))) / norm(sub(b, a));
    let dir = scratch("sheet-holes");
    let template = format!("{}/templates/sheets/uniform-4x3.toml", env!("CARGO_MANIFEST_DIR"));
    let data = embedded(&std::fs::read_to_string(built_page(&dir, &[&template])).unwrap());
    let design = Design::from_toml(&std::fs::read_to_string(&template).unwrap(), "uniform-4x3").unwrap();
    let plan = sheet_anchors(&design).unwrap();
    let faces = data["faces"].as_array().unwrap();
    let face_named = |name: &str| faces.iter().find(|f| f["name"] == name).unwrap_or_else(|| panic!("no face {name}"));
    let strings = data["strings"].as_array().unwrap();
    assert!(!strings.is_empty());
    for frame in data["frames"].as_array().unwrap() {
        let at = |k: &Value| -> P {
            let point = &frame["points"][k.as_u64().unwrap() as usize];
            [0, 1, 2].map(|i| point[i].as_f64().unwrap())
        };
        for string in strings {
            let name = string["name"].as_str().unwrap();
            let cell = name.split(" of ").nth(1).unwrap();
            let (panels, kind) = if name.starts_with("front") { (["A1", "A2"], 0) } else { (["B1", "B2"], 1) };
            let mut far = Vec::new();
            for (end, panel) in panels.iter().enumerate() {
                let face = face_named(&format!("{panel} of {cell}"));
                let [corner, first, far_corner, second] = [0, 1, 2, 3].map(|k| at(&face["vertices"][k]));
                let hole = at(&string["anchors"][end]);
                let normal = cross(sub(first, corner), sub(second, corner));
                let height = sub(hole, corner).iter().zip(normal).map(|(d, n)| d * n).sum::<f64>() / norm(normal);
                assert!(height.abs() < PAGE_POINT_TOL, "{name}: the hole is {height} mm off panel {panel}");
                for edge_end in [first, second] {
                    let inset = off_line(hole, far_corner, edge_end);
                    assert!(
                        (inset - plan.insets[kind]).abs() < PAGE_POINT_TOL,
                        "{name}: the hole {inset} mm from a far edge of {panel}"
                    );
                }
                far.push(far_corner);
            }
            let span = norm(sub(at(&string["anchors"][0]), at(&string["anchors"][1])));
            let width = norm(sub(far[0], far[1]));
            let expected = plan.span_factors[kind] * width;
            assert!((span - expected).abs() < PAGE_POINT_TOL, "{name}: spans {span} mm, the mechanics {expected} mm");
        }
    }
    // Holes that cannot be cut: the strings run between the far corners, and the page says why.
    let inset = dir.join("inset.toml");
    std::fs::write(
        &inset,
        format!("{}\n[fabrication]\nanchor_inset = 40\n", std::fs::read_to_string(&template).unwrap()),
    )
    .unwrap();
    let page = dir.join("inset.html");
    let output = morphcut(&["view", inset.to_str().unwrap(), "--out", page.to_str().unwrap()]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let data = embedded(&std::fs::read_to_string(&page).unwrap());
    let said = data["summary"].as_array().unwrap().iter().filter_map(Value::as_str).collect::<Vec<_>>().join("\n");
    assert!(
        said.contains(
            "strings drawn between the far corners: the holes cannot be cut (fabrication.anchor_inset = 40 mm"
        ),
        "{said}"
    );
    let far_corners: Vec<&Value> = data["faces"].as_array().unwrap().iter().map(|face| &face["vertices"][2]).collect();
    for string in data["strings"].as_array().unwrap() {
        assert!(string["anchors"].as_array().unwrap().iter().all(|end| far_corners.contains(&end)), "{string}");
    }
}

#[test]
fn view_writes_the_page_alone_and_only_to_an_html_file() {
    let dir = scratch("view");
    let target = dir.join("cell.html");
    let output = morphcut(&["view", "--out", target.to_str().unwrap()]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let page = std::fs::read_to_string(&target).unwrap();
    assert_eq!(embedded(&page)["kind"], "cell");
    let refused = morphcut(&["view", "--out", dir.join("cell.svg").to_str().unwrap()]);
    assert_eq!(refused.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&refused.stderr).contains(".html"));
    // A link where the page goes is not followed.
    let outside = dir.join("outside.html");
    std::fs::write(&outside, "mine").unwrap();
    std::os::unix::fs::symlink(&outside, dir.join("link.html")).unwrap();
    let linked = morphcut(&["view", "--out", dir.join("link.html").to_str().unwrap()]);
    assert!(!linked.status.success());
    assert_eq!(std::fs::read_to_string(&outside).unwrap(), "mine");
}

/// A cell that cannot be cut, its bands too short for one strand, is still shown as designed:
/// its panels bare, its strings between the far corners, its stable states those of `check`'s
/// corner-anchored model; the page and the command say why. `view` refused it before (exit 2).
#[test]
fn a_cell_that_cannot_be_cut_is_shown_as_designed_and_says_why() {
    let dir = scratch("uncut");
    let design = dir.join("short-bands.toml");
    let template = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/templates/prototype.toml")).unwrap();
    std::fs::write(&design, format!("{template}\n[fabrication]\nband_flat_length = 15\n")).unwrap();
    let page_path = dir.join("cell.html");
    let output = morphcut(&["view", design.to_str().unwrap(), "--out", page_path.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{stdout}{}", String::from_utf8_lossy(&output.stderr));
    let why = "fabrication.band_flat_length = 15 mm: cut open, a band is a 30 mm strip, shorter than one strand";
    assert!(stdout.contains("the page shows the cell as designed") && stdout.contains(why), "{stdout}");
    let data = embedded(&std::fs::read_to_string(&page_path).unwrap());
    assert!(data["title"].as_str().unwrap().ends_with("as designed"), "{}", data["title"]);
    let summary: Vec<&str> = data["summary"].as_array().unwrap().iter().map(|line| line.as_str().unwrap()).collect();
    assert!(summary.iter().any(|line| line.contains("cannot be cut") && line.contains(why)), "{summary:?}");
    assert!(data["layers"].is_null(), "no layers to draw");
    for face in data["faces"].as_array().unwrap() {
        assert!(face["cover"].is_null() && face["decor"].is_null(), "bare: {face}");
    }
    // Strings between the far corners: vertices of the cell, no hole points after them.
    let vertices = data["frames"][0]["points"].as_array().unwrap().len();
    let corners: Vec<u64> = data["faces"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|f| f["vertices"].as_array().unwrap().clone())
        .map(|v| v.as_u64().unwrap())
        .collect();
    assert_eq!(corners.iter().max().map(|&v| v as usize + 1), Some(vertices), "every point is a vertex");
    for string in data["strings"].as_array().unwrap() {
        assert!(string["anchors"].as_array().unwrap().iter().all(|a| (a.as_u64().unwrap() as usize) < vertices));
    }
    // The stable states are the corner-anchored model's.
    let check: Value =
        serde_json::from_slice(&morphcut(&["check", "--json", design.to_str().unwrap()]).stdout).unwrap();
    let path = &data["paths"][0];
    let stable: Vec<&Value> = path["marks"].as_array().unwrap().iter().filter(|m| m["kind"] == "stable").collect();
    let states = check["stable_states"].as_array().unwrap();
    assert_eq!(stable.len(), states.len());
    for (mark, state) in stable.iter().zip(states) {
        let frame = &data["frames"][path["frames"][mark["at"].as_u64().unwrap() as usize].as_u64().unwrap() as usize];
        close(&frame["energy"], state["energy"].as_f64().unwrap(), "stable energy");
        close(&frame["length"], state["L"].as_f64().unwrap(), "stable length");
    }
}

#[test]
fn the_simulation_page_shows_every_increment_as_simulated() {
    let dir = scratch("simulation");
    let page_path = dir.join("sim.html");
    let output = morphcut(&["view", "--scene", "--out", page_path.to_str().unwrap()]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let simulated = dir.join("simulate");
    let output = morphcut(&["simulate", "--out", simulated.to_str().unwrap()]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let page = std::fs::read_to_string(&page_path).unwrap();
    let data = embedded(&page);
    assert_eq!(data["kind"], "simulation");
    assert_eq!(data["length_axis"], "cell length L (mm)");
    let from_simulate = std::fs::read_to_string(simulated.join("prototype-simulation-viewer.html")).unwrap();
    assert_eq!(embedded(&from_simulate), data, "`simulate` writes the same page as `view --scene`");

    // Every increment of the CSV, with its energy, each effect's share and its force.
    let csv = std::fs::read_to_string(simulated.join("prototype-simulation.csv")).unwrap();
    let mut rows = csv.lines();
    let header: Vec<&str> = rows.next().unwrap().split(',').collect();
    let column = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let frames = data["frames"].as_array().unwrap();
    let parts: Vec<&str> = data["parts"].as_array().unwrap().iter().map(|p| p.as_str().unwrap()).collect();
    let rows: Vec<Vec<f64>> = rows.map(|r| r.split(',').map(|x| x.parse().unwrap()).collect()).collect();
    assert_eq!(frames.len(), rows.len(), "a frame per increment");
    for (frame, row) in frames.iter().zip(&rows) {
        close(&frame["length"], row[column("L_mm")], "L");
        close(&frame["energy"], row[column("energy_Nmm")], "energy");
        close(&frame["force"], row[column("force_N")], "force");
        for (k, part) in parts.iter().enumerate() {
            close(&frame["parts"][k], row[column(&format!("{part}_Nmm"))], part);
        }
    }
    // The panels are drawn as the mesh's triangles, so a bent panel shows bent.
    assert!(data["faces"].as_array().unwrap().iter().all(|f| f["vertices"].as_array().unwrap().len() == 3));

    let shot = dir.join("rest.png");
    let Some(report) = browser_report(&page_path, &shot, None) else { return };
    assert_eq!(report["console_errors"], serde_json::json!([]), "{report:#}");
    assert!(report["rest"]["coloured_fraction"].as_f64().unwrap() > 0.05);
    assert!(report["barrier"]["changed_fraction"].as_f64().unwrap() > 0.01);
    assert_eq!(report["play"]["mark"], "stable", "play lands in the reverted energy minimum: {report:#}");
}

/// A sheet's simulation page: a frame per increment with every node of the sheet's mesh, each
/// string segment stretched against its own row's W_s (rows with bands of their own), and it
/// draws in headless Chromium without an error.
#[test]
fn a_sheet_simulation_page_shows_every_node_and_each_rows_bands() {
    let dir = scratch("sheet-simulation");
    let scene = dir.join("sheet.toml");
    std::fs::write(
        &scene,
        "[pattern]\nalpha = 60\nbeta = 45\na = 25\nc = 20\nrest_psi = 60\n\
         [tessellation]\nrows = 2\ncolumns = 2\n[tessellation.strings]\nrest_length = [20.0, 21.0]\n\
         [simulation]\neffects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\n\
         bending_ratio = 1e5\nincrements = 40\n",
    )
    .unwrap();
    let page_path = dir.join("sheet.html");
    let output = morphcut(&["view", "--scene", scene.to_str().unwrap(), "--out", page_path.to_str().unwrap()]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let data = embedded(&std::fs::read_to_string(&page_path).unwrap());
    assert_eq!(data["length_axis"], "sheet length (mm)", "the charts run along the sheet's length");
    let frames = data["frames"].as_array().unwrap();
    assert_eq!(frames.len(), 41, "a frame per increment");
    // A 2 x 2 sheet: 4 centres O, 6 crease ends along each lattice, 9 far corners, and the 16
    // panels' centre nodes.
    assert!(frames.iter().all(|f| f["points"].as_array().unwrap().len() == 41));
    // At rest W = W0 = 2 c sin(ψ0/2) = 20 mm: row 0's bands just taut, row 1's 20/21 of theirs.
    let stretch: Vec<f64> = frames[0]["stretch"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    assert_eq!(stretch.len(), 8, "two segments per cell");
    let (row0, row1) = stretch.split_at(4);
    assert!(row0.iter().all(|s| (s - 1.0).abs() < 1e-6), "{stretch:?}");
    assert!(row1.iter().all(|s| (s - 20.0 / 21.0).abs() < 1e-6), "{stretch:?}");

    let Some(report) = browser_report(&page_path, &dir.join("rest.png"), None) else { return };
    assert_eq!(report["console_errors"], serde_json::json!([]), "{report:#}");
    assert!(report["rest"]["coloured_fraction"].as_f64().unwrap() > 0.05, "{report:#}");
}
