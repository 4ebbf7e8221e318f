//! What a maker meets between the files and a working prototype (issue 12), measured from the
//! written files as a maker's tools read them: the faces and handedness of the pieces, the webs
//! the laser must leave, holes that pass the bands, Inkscape layers, home printing, readable
//! labels, the clearance warning and the units of R12.

use crate::common::svg::{self, Point};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The templates every check runs on.
const TEMPLATES: [&str; 2] = ["prototype", "large-panels"];
/// Coordinates are written to 0.1 µm; measured distances may be off by that much twice.
const WRITTEN_TOL: f64 = 1e-3;
/// The default `fabrication.min_web` (mm).
const MIN_WEB: f64 = 1.0;
/// The smallest label cap height (mm) and its font size in the SVG (1.4 × cap height).
const MIN_FONT: f64 = 1.4 * morphcut::layers::MIN_LABEL_HEIGHT;

fn morphcut(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_morphcut")).args(args).output().expect("morphcut runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("maker").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.parent().unwrap()).unwrap();
    dir
}

fn template(name: &str) -> String {
    format!("{}/templates/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

/// Builds `template` into a fresh folder with `extra` arguments.
fn build(template_name: &str, tag: &str, extra: &[&str]) -> PathBuf {
    let dir = scratch(&format!("{template_name}-{tag}"));
    let template = template(template_name);
    let mut args = vec!["build", template.as_str(), "--out", dir.to_str().unwrap()];
    args.extend_from_slice(extra);
    let output = morphcut(&args);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    dir
}

fn sheets(dir: &Path, material: &str) -> Vec<svg::Sheet> {
    let mut found: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            name.ends_with(".svg") && name.contains(&format!("-{material}-"))
        })
        .collect();
    found.sort();
    assert!(!found.is_empty(), "{material} sheets in {}", dir.display());
    found.iter().map(|p| svg::read(&std::fs::read_to_string(p).unwrap())).collect()
}

fn require(available: bool, tool: &str) -> bool {
    if !available {
        assert!(std::env::var_os("CI").is_none(), "{tool} is required when CI is set; .ci/run installs it");
        eprintln!("skipping: {tool} not installed");
    }
    available
}

fn tool(name: &str, version_flag: &str) -> bool {
    Command::new(name).arg(version_flag).output().is_ok()
}

/// The handedness of a parallelogram: whether, going counter-clockwise, the edge leaving an acute
/// corner is the longer one. A mirror image answers the other way; a rhombus or a rectangle has
/// none.
fn longer_leaves_acute(quad: &[Point]) -> Option<bool> {
    let quad = svg::counter_clockwise(quad);
    let corner = (0..quad.len()).find(|&i| svg::corner_angle(&quad, i) < 89.0)?;
    let (leaving, arriving) = (svg::edge_after(&quad, corner), svg::edge_before(&quad, corner));
    ((leaving - arriving).abs() > 0.5).then_some(leaving > arriving)
}

/// The texts inside `polygon`, top line first, joined.
fn label_in(sheet: &svg::Sheet, polygon: &[Point]) -> String {
    let mut texts: Vec<&svg::Text> =
        sheet.layers["ANNOTATE"].texts.iter().filter(|t| svg::contains(polygon, t.at)).collect();
    texts.sort_by(|a, b| b.at[1].total_cmp(&a.at[1]));
    texts.iter().map(|t| t.text.as_str()).collect::<Vec<_>>().join(" ")
}

/// The panels of the base pieces as laid out, read back: the hinge bands meet at O; from O the
/// outline runs panel by panel (O, crease end, far corner, next crease end).
fn base_panels(dir: &Path) -> Vec<(String, Vec<Point>)> {
    let mut panels = Vec::new();
    for sheet in sheets(dir, "base") {
        let outlines: Vec<&Vec<Point>> = sheet.layers["CUT"].polygons.iter().filter(|p| p.len() > 4).collect();
        for outline in outlines {
            let outline = svg::counter_clockwise(outline);
            let bands: Vec<&Vec<Point>> =
                sheet.layers["ENGRAVE"].polygons.iter().filter(|b| svg::contains(&outline, b[0])).collect();
            // Each band's axis: from the middle of one short side to the other's.
            let axis = |band: &[Point]| {
                let (s0, s1) = (svg::edge_after(band, 0), svg::edge_after(band, 1));
                let (a, b, c, d) = if s0 < s1 { (0, 1, 2, 3) } else { (1, 2, 3, 0) };
                let mid = |p: Point, q: Point| [0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1])];
                (mid(band[a], band[b]), mid(band[c], band[d]))
            };
            let ((p, q), (r, s)) = (axis(bands[0]), axis(bands[1]));
            let denominator = (q[0] - p[0]) * (s[1] - r[1]) - (q[1] - p[1]) * (s[0] - r[0]);
            let t = ((r[0] - p[0]) * (s[1] - r[1]) - (r[1] - p[1]) * (s[0] - r[0])) / denominator;
            let o = [p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])];
            let start = (0..outline.len())
                .min_by(|&i, &j| {
                    let d = |k: usize| (outline[k][0] - o[0]).hypot(outline[k][1] - o[1]);
                    d(i).total_cmp(&d(j))
                })
                .unwrap();
            let at = |k: usize| outline[(start + k) % outline.len()];
            let mut k = 1;
            while k + 2 < outline.len() {
                let (e0, far, e1) = (at(k), at(k + 1), at(k + 2));
                let parallelogram =
                    (far[0] - (e0[0] + e1[0] - at(0)[0])).hypot(far[1] - (e0[1] + e1[1] - at(0)[1])) < 0.01;
                if !parallelogram {
                    break;
                }
                let quad = vec![at(0), e0, far, e1];
                panels.push((label_in(&sheet, &quad), quad));
                k += 2;
            }
        }
    }
    panels
}

#[test]
fn issue_12_item_1_every_piece_has_the_handedness_of_its_face() {
    for name in TEMPLATES {
        let dir = build(name, "faces", &["--format", "svg"]);
        let base = base_panels(&dir);
        assert_eq!(
            base.len(),
            4,
            "{name}: four panels on the base: {:?}",
            base.iter().map(|b| &b.0).collect::<Vec<_>>()
        );
        for material in ["cover", "decorative", "adhesive"] {
            for sheet in sheets(&dir, material) {
                for piece in sheet.layers["CUT"].polygons.iter().filter(|p| p.len() == 4) {
                    let label = label_in(&sheet, piece);
                    if label.contains("reference") || label.starts_with("tab") || label.is_empty() {
                        continue;
                    }
                    let panel = ["A1", "A2", "B1", "B2"].into_iter().find(|p| label.contains(p)).expect("a panel");
                    let face = if label.ends_with("inner") {
                        "inner"
                    } else {
                        assert!(label.ends_with("outer"), "{name} {material}: '{label}' names its face");
                        "outer"
                    };
                    assert_eq!(
                        face == "outer",
                        label.starts_with("cover"),
                        "{name}: '{label}': covers outside, decor inside"
                    );
                    let (_, on_base) = base.iter().find(|(l, _)| l.contains(panel)).expect("its panel on the base");
                    let (Some(piece_hand), Some(base_hand)) =
                        (longer_leaves_acute(piece), longer_leaves_acute(on_base))
                    else {
                        continue;
                    };
                    // The base shows the inner face: inner pieces as laid, outer ones mirrored.
                    assert_eq!(
                        piece_hand == base_hand,
                        face == "inner",
                        "{name} {material} '{label}' has its face's handedness"
                    );
                }
            }
        }
        for (label, _) in &base {
            assert!(label.contains(" inner"), "{name}: base panel '{label}' names the face the base shows");
        }
    }
}

#[test]
fn issue_12_item_2_every_web_is_at_least_min_web() {
    for name in TEMPLATES {
        let dir = build(name, "webs", &["--format", "svg"]);
        assert_every_web_is_at_least_min_web(&dir, name);
    }
}

/// The prototype with alpha = 77 degrees: b = a cos(alpha) / cos(beta) = 7.95 mm, so that its
/// beta panels' covers and decorative paper cannot hold the 2.4 mm anchor hole with 1 mm all
/// round (their webs to the crease edges were 0.94 and 0.44 mm, which the laser burns). They
/// lose their far corner, cut 1 mm clear of the hole, and the build says so; every other layer
/// keeps its hole, and every web on every sheet is at least min_web.
#[test]
fn a_layer_too_narrow_for_its_anchor_hole_has_its_corner_cut_clear_of_it() {
    let narrow = scratch("narrow").with_extension("toml");
    let text = std::fs::read_to_string(template("prototype")).unwrap().replace("alpha = 60.0 ", "alpha = 77.0 ");
    std::fs::write(&narrow, text.replace("name = \"prototype\"", "name = \"narrow\"")).unwrap();
    let dir = scratch("narrow-out");
    let output = morphcut(&["build", narrow.to_str().unwrap(), "--out", dir.to_str().unwrap(), "--format", "svg"]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let stdout = String::from_utf8_lossy(&output.stdout);
    for layer in
        ["cover of panel B1", "decorative paper of panel B1", "cover of panel B2", "decorative paper of panel B2"]
    {
        let note =
            format!("{layer} cannot hold its anchor hole with min_web = 1 mm all round: its far corner is cut off");
        assert!(stdout.contains(&note), "{note}:\n{stdout}");
    }
    assert_eq!(stdout.matches("its far corner is cut off").count(), 4, "{stdout}");
    // Two holes (A1, A2) on each cover and decorative sheet, four on the adhesive's, four on the base's.
    for (material, holes) in [("cover", 2), ("decorative", 2), ("adhesive", 4), ("base", 4)] {
        let found: usize = sheets(&dir, material).iter().map(|sheet| sheet.layers["CUT_INNER"].circles.len()).sum();
        assert_eq!(found, holes, "{material}: anchor holes");
    }
    assert_every_web_is_at_least_min_web(&dir, "narrow");
}

/// Every hinge band, hole and outline on every cut sheet of `dir` keeps `MIN_WEB` from the others.
fn assert_every_web_is_at_least_min_web(dir: &Path, name: &str) {
    for material in ["base", "adhesive", "cover", "decorative"] {
        for (n, sheet) in sheets(dir, material).iter().enumerate() {
            let place = format!("{name} {material} sheet {}", n + 1);
            let outlines = &sheet.layers["CUT"].polygons;
            let bands = &sheet.layers["ENGRAVE"].polygons;
            let holes = &sheet.layers["CUT_INNER"].circles;
            let on_sheet = |p: &Point| (0.0..=sheet.size[0]).contains(&p[0]) && (0.0..=sheet.size[1]).contains(&p[1]);
            assert!(outlines.iter().chain(bands).flatten().all(on_sheet), "{place}: everything on the sheet");
            for (i, a) in bands.iter().enumerate() {
                for b in &bands[i + 1..] {
                    let gap = svg::boundary_distance(a, b);
                    assert!(gap >= MIN_WEB - WRITTEN_TOL, "{place}: two hinge bands {gap:.3} mm apart");
                }
                for outline in outlines {
                    let gap = svg::boundary_distance(a, outline);
                    assert!(gap >= MIN_WEB - WRITTEN_TOL, "{place}: a hinge band {gap:.3} mm from an outline");
                }
                for &(centre, radius) in holes {
                    let gap = svg::point_boundary(a, centre) - radius;
                    assert!(gap >= MIN_WEB - WRITTEN_TOL, "{place}: a hole {gap:.3} mm from a hinge band");
                }
            }
            for (i, &(centre, radius)) in holes.iter().enumerate() {
                for outline in outlines {
                    let gap = svg::point_boundary(outline, centre) - radius;
                    assert!(gap >= MIN_WEB - WRITTEN_TOL, "{place}: a hole {gap:.3} mm from an outline");
                }
                for &(other, r) in &holes[i + 1..] {
                    let gap = (centre[0] - other[0]).hypot(centre[1] - other[1]) - radius - r;
                    assert!(gap >= MIN_WEB - WRITTEN_TOL, "{place}: two holes {gap:.3} mm apart");
                }
            }
            for (i, a) in outlines.iter().enumerate() {
                for b in &outlines[i + 1..] {
                    let gap = svg::boundary_distance(a, b);
                    assert!(gap >= MIN_WEB - WRITTEN_TOL, "{place}: two outlines {gap:.3} mm apart");
                }
            }
        }
    }
}

#[test]
fn issue_12_item_3_holes_pass_their_strands_and_the_bom_says_what_to_buy() {
    let dir = build("prototype", "holes", &["--format", "svg"]);
    // Three 2 x 0.3 mm strands per string, stacked: 2 x 0.9 mm, so at least 2.19 mm + 0.2 mm.
    let needed = morphcut::layers::hole_for_strands(3, [2.0, 0.3]);
    for material in ["base", "adhesive", "cover", "decorative"] {
        for sheet in sheets(&dir, material) {
            for &(_, radius) in &sheet.layers["CUT_INNER"].circles {
                assert!(2.0 * radius >= needed - WRITTEN_TOL, "{material}: a {} mm hole", 2.0 * radius);
            }
        }
    }
    let bom = std::fs::read_to_string(dir.join("prototype-bom.csv")).unwrap();
    let line = bom.lines().find(|l| l.starts_with("bands to buy")).expect("a purchase line");
    // Six strands of about 36.5 mm; a 55 mm band cut open is a 110 mm strip: three strands each.
    assert!(line.contains("Mobilon Band 55") && line.contains(",,2,"), "{line}");
    let small = scratch("small-hole").with_extension("toml");
    std::fs::write(
        &small,
        std::fs::read_to_string(template("prototype")).unwrap() + "\n[fabrication]\nanchor_hole = 1.2\n",
    )
    .unwrap();
    let output = morphcut(&["build", small.to_str().unwrap(), "--out", scratch("small-hole-out").to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("fabrication.anchor_hole = 1.2 mm") && stderr.contains("3 strands"), "{stderr}");
}

/// A band that gives one strand, and a string of one strand, are said in the singular: the
/// summary, the BOM and the guide are read by a person buying and cutting bands.
#[test]
fn one_strand_is_said_in_the_singular() {
    // Strands cut to about 61 mm from a 110 mm strip: one each; A_s = 0.6 mm^2 is one strand.
    let design = scratch("one-strand").with_extension("toml");
    std::fs::write(
        &design,
        "name = \"one-strand\"\n[pattern]\nalpha = 81.698\nbeta = 74.913\na = 42.702\nc = 56.341\n\
         rest_psi = 34.467\n[strings]\nrest_length = 50.018\narea = 0.6\n[fabrication]\ncover_scale = 0.8\n",
    )
    .unwrap();
    let out = scratch("one-strand-out");
    let output = morphcut(&["build", design.to_str().unwrap(), "--out", out.to_str().unwrap(), "--format", "svg,pdf"]);
    let summary = String::from_utf8_lossy(&output.stdout);
    assert_eq!(output.status.code(), Some(0), "{summary}{}", String::from_utf8_lossy(&output.stderr));
    assert!(summary.contains("each gives 1 strand)") && summary.contains("front 1 strand of"), "{summary}");
    assert!(summary.contains("sized for 1 strand of"), "{summary}");
    assert!(!summary.contains("1 strands"), "{summary}");
    let bom = std::fs::read_to_string(out.join("one-strand-bom.csv")).unwrap();
    assert!(bom.contains("each gives 1 strand)") && !bom.contains("1 strands"), "{bom}");
}

#[test]
fn issue_12_item_4_operations_are_inkscape_layers_in_cutting_order() {
    let dir = build("prototype", "layers", &["--format", "svg"]);
    let text = std::fs::read_to_string(dir.join("prototype-base-1.svg")).unwrap();
    let sheet = svg::read(&text);
    assert_eq!(sheet.root["xmlns:inkscape"], "http://www.inkscape.org/namespaces/inkscape");
    let order: Vec<usize> = ["ENGRAVE", "CUT_INNER", "CUT", "ANNOTATE"]
        .iter()
        .map(|id| {
            let layer = &sheet.layers[*id];
            assert_eq!(layer.attributes["inkscape:groupmode"], "layer", "{id}");
            assert!(!layer.attributes["inkscape:label"].is_empty(), "{id} has a label");
            text.find(&format!("id=\"{id}\"")).unwrap()
        })
        .collect();
    assert!(order.windows(2).all(|w| w[0] < w[1]), "engrave, inner cut, outer cut, annotation");
    // The colours stay the operations' own.
    assert!(sheet.layers["ENGRAVE"].polygons.len() == 4 && text.contains("fill=\"#00aa00\""));
}

#[test]
fn issue_12_item_5_tiled_pdfs_print_every_sheet_on_home_paper() {
    let available = tool("pdfinfo", "-v") && tool("qpdf", "--version") && tool("pdftoppm", "-v");
    if !require(available, "poppler-utils and qpdf") {
        return;
    }
    for (paper, size_pt) in [("a4", [595.276, 841.89]), ("letter", [612.0, 792.0])] {
        for name in TEMPLATES {
            let dir = build(name, &format!("tiles-{paper}"), &["--format", "pdf", "--paper", paper]);
            let tiles: Vec<PathBuf> = std::fs::read_dir(&dir)
                .unwrap()
                .map(|e| e.unwrap().path())
                .filter(|p| p.to_string_lossy().ends_with(&format!("-tiles-{paper}.pdf")))
                .collect();
            assert_eq!(tiles.len(), 4, "{name} {paper}: one tiled PDF per sheet");
            for path in &tiles {
                assert!(Command::new("qpdf").arg("--check").arg(path).output().unwrap().status.success());
                let info = String::from_utf8(
                    Command::new("pdfinfo").args(["-f", "1", "-l", "99"]).arg(path).output().unwrap().stdout,
                )
                .unwrap();
                let pages: Vec<[f64; 2]> = info
                    .lines()
                    .filter(|l| l.starts_with("Page") && l.contains("size:"))
                    .map(|l| {
                        let numbers: Vec<f64> = l.split_whitespace().filter_map(|t| t.parse().ok()).collect();
                        [numbers[1], numbers[2]]
                    })
                    .collect();
                assert!(pages.len() >= 2, "{}: a sheet larger than the paper takes pages: {info}", path.display());
                for page in &pages {
                    let upright = (page[0] - size_pt[0]).abs() < 0.5 && (page[1] - size_pt[1]).abs() < 0.5;
                    let turned = (page[0] - size_pt[1]).abs() < 0.5 && (page[1] - size_pt[0]).abs() < 0.5;
                    assert!(upright || turned, "{}: a page of {page:?} pt on {paper}", path.display());
                }
            }
            // Every page carries a 50 mm bar, measured at 10 px per mm on the first page.
            let raster = Command::new("pdftoppm")
                .args(["-r", "254", "-gray", "-f", "1", "-l", "1"])
                .arg(&tiles[0])
                .output()
                .unwrap();
            let measured = bar_length(&raster.stdout);
            assert!(
                (measured - morphcut::export::SCALE_BAR).abs() <= 0.2,
                "{name} {paper}: the bar measures {measured} mm"
            );
        }
    }
}

/// The length of the scale bar on a page rastered at 254 dpi (PGM): the dark run through the
/// bar's middle, 16 mm up from the bottom edge and from the left margin on.
fn bar_length(pgm: &[u8]) -> f64 {
    let header = String::from_utf8_lossy(&pgm[..20]).to_string();
    let mut fields = header.split_whitespace().skip(1);
    let (width, height): (usize, usize) =
        (fields.next().unwrap().parse().unwrap(), fields.next().unwrap().parse().unwrap());
    let start = pgm.windows(4).position(|w| w == b"255\n").unwrap() + 4;
    let pixels = &pgm[start..];
    let row = height - 160;
    let margin = (morphcut::export::TILE_MARGIN * 10.0) as usize;
    // The bar's label starts 3 mm after its end: look no further than 2 mm past it.
    let dark: Vec<usize> = (margin - 20..margin + 520).filter(|&x| pixels[row * width + x] < 128).collect();
    (dark.last().unwrap() - dark.first().unwrap()) as f64 / 10.0
}

#[test]
fn issue_12_item_6_labels_are_readable_and_the_guide_gives_the_files_order() {
    for name in TEMPLATES {
        let dir = build(name, "labels", &["--format", "svg,pdf"]);
        for material in ["base", "adhesive", "cover", "decorative"] {
            for sheet in sheets(&dir, material) {
                for text in &sheet.layers["ANNOTATE"].texts {
                    assert!(
                        text.size >= MIN_FONT - WRITTEN_TOL,
                        "{name} {material}: '{}' at {} mm",
                        text.text,
                        text.size
                    );
                }
            }
        }
        if !require(tool("pdftotext", "-v"), "pdftotext") {
            continue;
        }
        let guide = dir.join(format!("{name}-assembly.pdf"));
        let text = String::from_utf8(Command::new("pdftotext").arg(&guide).arg("-").output().unwrap().stdout).unwrap();
        let at = |needle: &str| text.find(needle).unwrap_or_else(|| panic!("{name}: '{needle}' in the guide"));
        assert!(
            at("1. engrave") < at("2. inner cut") && at("2. inner cut") < at("3. outer cut"),
            "{name}: the files' order"
        );
        assert!(text.contains("drops out"), "{name}: and why");
        assert!(
            text.contains("tab's inner face") && text.contains("outer face of the edge"),
            "{name}: the tab's faces"
        );
    }
}

#[test]
fn issue_12_item_7_a_clearance_below_min_clearance_is_a_warning() {
    let json = |extra: &str| -> serde_json::Value {
        let path = scratch(&format!("clearance-{}", extra.len())).with_extension("toml");
        std::fs::write(&path, std::fs::read_to_string(template("prototype")).unwrap() + extra).unwrap();
        let output = morphcut(&["check", "--json", path.to_str().unwrap()]);
        assert_eq!(output.status.code(), Some(0), "still bistable: {}", String::from_utf8_lossy(&output.stderr));
        serde_json::from_slice(&output.stdout).unwrap()
    };
    let default = json("");
    let clearance = &default["as_built"]["clearance"];
    assert!(clearance["min"].as_f64().unwrap() < 0.5);
    assert!(clearance["warning"].as_str().unwrap().contains("min_clearance = 0.5 mm"), "{clearance}");
    let relaxed = json("\n[fabrication]\nmin_clearance = 0.05\n");
    assert!(relaxed["as_built"]["clearance"]["warning"].is_null());
}

#[test]
fn issue_12_item_8_r12_files_say_they_are_in_millimetres() {
    let dir = build("prototype", "r12", &["--format", "dxf", "--dxf-version", "r12"]);
    let text = std::fs::read_to_string(dir.join("prototype-base-1.dxf")).unwrap();
    let mut lines = text.lines().map(str::trim);
    assert_eq!(lines.next(), Some("999"), "a comment first");
    assert!(lines.next().unwrap().contains("millimetres"));
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    assert!(readme.contains("R12 files are in millimetres"));
}
