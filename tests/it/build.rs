//! `morphcut build` as a user runs it, with the files checked by independent readers.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn morphcut(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_morphcut")).args(args).output().expect("morphcut runs")
}

/// A fresh, empty folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("build").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.parent().unwrap()).unwrap();
    dir
}

/// Whether an external checker may be skipped: only off CI.
fn require_tool(available: bool, tool: &str) -> bool {
    if !available && std::env::var_os("CI").is_some() {
        panic!("{tool} is required when CI is set; .ci/run installs it");
    }
    if !available {
        eprintln!("skipping: {tool} not installed");
    }
    available
}

fn build_default(dir: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["build", "--out", dir.to_str().unwrap()];
    args.extend_from_slice(extra);
    morphcut(&args)
}

fn manifest(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap()
}

pub(crate) fn read_dxf(path: &Path) -> Option<Value> {
    let available = Command::new("python3").args(["-c", "import ezdxf"]).status().is_ok_and(|s| s.success());
    if !require_tool(available, "python3 with ezdxf") {
        return None;
    }
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/checkers/read_dxf.py");
    let output = Command::new("python3").args([script, path.to_str().unwrap()]).output().unwrap();
    assert!(output.status.success(), "ezdxf rejects {}: {}", path.display(), String::from_utf8_lossy(&output.stderr));
    Some(serde_json::from_slice(&output.stdout).unwrap())
}

pub(crate) fn polygons<'a>(dxf: &'a Value, layer: &'a str) -> impl Iterator<Item = Vec<[f64; 2]>> + 'a {
    dxf["entities"].as_array().unwrap().iter().filter(move |e| e["layer"] == layer && e.get("points").is_some()).map(
        |e| e["points"].as_array().unwrap().iter().map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()]).collect(),
    )
}

fn side_lengths(points: &[[f64; 2]]) -> Vec<f64> {
    (0..points.len())
        .map(|i| {
            let (p, q) = (points[i], points[(i + 1) % points.len()]);
            (q[0] - p[0]).hypot(q[1] - p[1])
        })
        .collect()
}

#[test]
fn builds_every_layer_as_svg_and_dxf_listed_in_the_manifest() {
    let dir = scratch("default");
    let output = build_default(&dir, &[]);
    assert_eq!(output.status.code(), Some(0), "{}", String::from_utf8_lossy(&output.stderr));
    let manifest = manifest(&dir);
    let files = manifest["files"].as_array().unwrap();
    for layer in ["base", "adhesive", "cover", "decorative"] {
        for format in ["svg", "dxf-r2000"] {
            assert!(files.iter().any(|f| f["layer"] == layer && f["format"] == format), "{layer} as {format}");
        }
    }
    for file in files {
        assert!(dir.join(file["file"].as_str().unwrap()).is_file(), "{file}");
    }
    let summary = String::from_utf8(output.stdout).unwrap();
    assert!(summary.contains("as built"), "{summary}");
    assert!(summary.contains("strands"), "{summary}");
    assert_eq!(summary.matches("apart at rest, so as tied it is just straight").count(), 2, "{summary}");
    let bom = std::fs::read_to_string(dir.join("prototype-bom.csv")).unwrap();
    assert!(bom.lines().count() == 8, "4 materials, 2 strings and the bands to buy: {bom}");
    let columns = bom.lines().next().unwrap().split(',').count();
    assert!(bom.lines().all(|line| line.split(',').count() == columns), "{bom}");
    // Bands at the rest width span their holes' spacing at rest exactly: just straight as tied.
    for line in bom.lines().filter(|line| line.starts_with("band ")) {
        let fields: Vec<&str> = line.split(',').collect();
        let (rest, holes): (f64, f64) = (fields[7].parse().unwrap(), fields[9].parse().unwrap());
        assert!(holes > 10.0 && (rest - holes).abs() < 1e-3, "{line}");
    }
}

#[test]
fn two_builds_are_byte_identical() {
    let (first, second) = (scratch("repro-1"), scratch("repro-2"));
    build_default(&first, &["--format", "svg,dxf"]);
    build_default(&second, &["--format", "svg,dxf"]);
    for entry in std::fs::read_dir(&first).unwrap() {
        let name = entry.unwrap().file_name();
        assert_eq!(std::fs::read(first.join(&name)).unwrap(), std::fs::read(second.join(&name)).unwrap(), "{name:?}");
    }
}

#[test]
fn refuses_a_cell_that_would_not_snap_and_writes_nothing() {
    let dir = scratch("monostable");
    let design = dir.with_extension("toml");
    std::fs::write(
        &design,
        "[pattern]\nalpha = 60\nbeta = 45\na = 25\nc = 20\nrest_psi = 60\n[strings]\nrest_length = 27.5\n",
    )
    .unwrap();
    let output = morphcut(&["build", design.to_str().unwrap(), "--out", dir.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(3));
    assert!(!dir.exists(), "nothing written");
    let forced = morphcut(&["build", design.to_str().unwrap(), "--out", dir.to_str().unwrap(), "--force"]);
    assert_eq!(forced.status.code(), Some(0));
    assert!(dir.join("manifest.json").is_file());
}

#[test]
fn never_replaces_a_file_it_did_not_write() {
    let dir = scratch("foreign");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("prototype-base-1.svg"), "mine").unwrap();
    let output = build_default(&dir, &[]);
    assert_eq!(output.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&output.stderr).contains("was not written by morphcut"));
    assert_eq!(std::fs::read_to_string(dir.join("prototype-base-1.svg")).unwrap(), "mine");
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1, "no half-written files left");
    // Its own earlier output it does replace.
    let own = scratch("own");
    assert_eq!(build_default(&own, &[]).status.code(), Some(0));
    assert_eq!(build_default(&own, &[]).status.code(), Some(0));
}

#[test]
fn svg_sheets_render_at_their_size_in_millimetres() {
    let dir = scratch("svg");
    build_default(&dir, &["--format", "svg"]);
    let svg = std::fs::read_to_string(dir.join("prototype-base-1.svg")).unwrap();
    assert!(
        svg.contains(r#"width="300mm""#)
            && svg.contains(r#"height="200mm""#)
            && svg.contains(r#"viewBox="0 0 300 200""#)
    );
    let available = Command::new("rsvg-convert").arg("--version").output().is_ok();
    if !require_tool(available, "rsvg-convert") {
        return;
    }
    let png = dir.join("base.png");
    let status = Command::new("rsvg-convert")
        .args([
            "-d",
            "254",
            "-p",
            "254",
            "-o",
            png.to_str().unwrap(),
            dir.join("prototype-base-1.svg").to_str().unwrap(),
        ])
        .status()
        .unwrap();
    assert!(status.success());
    let bytes = std::fs::read(&png).unwrap();
    let (width, height) =
        (u32::from_be_bytes(bytes[16..20].try_into().unwrap()), u32::from_be_bytes(bytes[20..24].try_into().unwrap()));
    assert_eq!((width, height), (3000, 2000), "10 px per mm");
}

#[test]
fn dxf_files_pass_ezdxf_and_carry_the_design_dimensions() {
    for version in ["r2000", "r12"] {
        let dir = scratch(&format!("dxf-{version}"));
        let output = build_default(&dir, &["--format", "dxf", "--dxf-version", version]);
        assert_eq!(output.status.code(), Some(0));
        let Some(base) = read_dxf(&dir.join("prototype-base-1.dxf")) else { return };
        assert_eq!(base["audit_errors"], 0, "{version}");
        for (layer, colour) in [("CUT", 7), ("CUT_INNER", 5), ("ENGRAVE", 3), ("ANNOTATE", 1)] {
            assert_eq!(base["layers"][layer], colour, "{version} layer {layer}");
        }
        if version == "r2000" {
            assert_eq!(base["version"], "AC1015");
            assert_eq!(base["insunits"], 4);
            assert_eq!(base["measurement"], 1);
        } else {
            assert_eq!(base["version"], "AC1009");
        }
        // Hinge bands: three folds inside the fan and one at the tab's root, each 1.5 mm wide.
        let bands: Vec<_> = polygons(&base, "ENGRAVE").collect();
        assert_eq!(bands.len(), 4, "{version}: every crease once, as a hinge band or a seam");
        for band in &bands {
            let sides = side_lengths(band);
            assert!((sides[1] - 1.5).abs() < 0.01 && (sides[3] - 1.5).abs() < 0.01, "{version}: {sides:?}");
        }
        // The fan outline holds every panel edge: a = 25, b = 17.678, c = 20 (to 0.01 mm).
        let outline = polygons(&base, "CUT").find(|p| p.len() > 4).expect("the base outline");
        let sides = side_lengths(&outline);
        for expected in [25.0, 17.677_67, 20.0] {
            assert!(sides.iter().any(|s| (s - expected).abs() < 0.01), "{version}: edge {expected} in {sides:?}");
        }
        // Anchor holes: one per panel, 2.4 mm across, sized for three 2 x 0.3 mm strands.
        let holes: Vec<_> = base["entities"].as_array().unwrap().iter().filter(|e| e["type"] == "CIRCLE").collect();
        assert_eq!(holes.len(), 4);
        assert!(holes.iter().all(|h| (h["radius"].as_f64().unwrap() - 1.2).abs() < 1e-9));
        let texts: Vec<&str> = base["entities"].as_array().unwrap().iter().filter_map(|e| e["text"].as_str()).collect();
        assert_eq!(texts.iter().filter(|t| **t == "S1").count(), 2, "seam labels pair up: {texts:?}");
        for panel in ["A1 inner", "A2 inner", "B1 inner", "B2 inner"] {
            assert!(texts.contains(&panel), "panel {panel} named with the face the base shows");
        }
    }
}

fn dist(p: [f64; 2], q: [f64; 2]) -> f64 {
    (q[0] - p[0]).hypot(q[1] - p[1])
}

fn angle_deg(o: [f64; 2], p: [f64; 2], q: [f64; 2]) -> f64 {
    let (u, v) = ([p[0] - o[0], p[1] - o[1]], [q[0] - o[0], q[1] - o[1]]);
    ((u[0] * v[0] + u[1] * v[1]) / (u[0].hypot(u[1]) * v[0].hypot(v[1]))).acos().to_degrees()
}

/// Distance from `p` to the line through `a` and `b`.
fn line_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    ((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])).abs() / dist(a, b)
}

fn bbox(points: &[[f64; 2]]) -> [f64; 4] {
    points.iter().fold([f64::MAX, f64::MAX, f64::MIN, f64::MIN], |b, p| {
        [b[0].min(p[0]), b[1].min(p[1]), b[2].max(p[0]), b[3].max(p[1])]
    })
}

/// What an independent reader measures in the written DXF files of a cell with large panels
/// (no cover is trimmed): panel shapes, cover scale, anchor positions, and the layout.
#[test]
fn an_independent_reader_measures_what_the_design_asks_for() {
    let dir = scratch("measured");
    let design = dir.with_extension("toml");
    std::fs::write(
        &design,
        "[pattern]\nalpha = 60\nbeta = 45\na = 60\nc = 50\nrest_psi = 60\n[fabrication]\nsheet = [400, 300]\nanchor_inset = 5\n",
    )
    .unwrap();
    let output = morphcut(&["build", design.to_str().unwrap(), "--out", dir.to_str().unwrap(), "--format", "dxf"]);
    assert_eq!(output.status.code(), Some(0), "{}", String::from_utf8_lossy(&output.stderr));
    let (a, c) = (60.0, 50.0);
    let b = a * 60f64.to_radians().cos() / 45f64.to_radians().cos();
    let Some(base) = read_dxf(&dir.join("measured-base-1.dxf")) else { return };

    // Panels from the fan outline O, E0, F0, E1, F1, …: sides and corner angles of the model.
    let outline = polygons(&base, "CUT").find(|p| p.len() > 4).expect("the base outline");
    let o = outline[0];
    let expected = [(c, a, 60.0), (a, c, 60.0), (c, b, 45.0), (b, c, 45.0)]; // A2, A1, B1, B2
    for (k, (first, second, corner)) in expected.iter().enumerate() {
        let (e0, far, e1) = (outline[1 + 2 * k], outline[2 + 2 * k], outline[3 + 2 * k]);
        assert!((dist(o, e0) - first).abs() < 0.01 && (dist(o, e1) - second).abs() < 0.01, "panel {k} sides");
        assert!((angle_deg(o, e0, e1) - corner).abs() < 0.01, "panel {k} corner angle {}", angle_deg(o, e0, e1));
        assert!(
            (dist(e0, far) - second).abs() < 0.01 && (dist(e1, far) - first).abs() < 0.01,
            "panel {k} is a parallelogram"
        );
        // Its anchor hole: 5 mm from both edges at the far corner, as asked (far enough in that
        // every layer keeps its web around the hole, so it is not moved).
        let hole = base["entities"].as_array().unwrap().iter().filter(|e| e["type"] == "CIRCLE").find(|h| {
            let centre = [h["center"][0].as_f64().unwrap(), h["center"][1].as_f64().unwrap()];
            dist(centre, far) < 20.0
        });
        let centre = hole
            .map(|h| [h["center"][0].as_f64().unwrap(), h["center"][1].as_f64().unwrap()])
            .expect("a hole near the far corner");
        assert!(
            (line_distance(centre, e0, far) - 5.0).abs() < 0.01 && (line_distance(centre, e1, far) - 5.0).abs() < 0.01,
            "panel {k} anchor"
        );
    }

    // Covers: 92.5 % of their panel's sides, as parallelograms with the panel's angle.
    let Some(covers) = read_dxf(&dir.join("measured-cover-1.dxf")) else { return };
    let mut found: Vec<(f64, f64, f64)> = polygons(&covers, "CUT")
        .filter(|p| p.len() == 4 && (dist(p[0], p[1]) - 100.0).abs() > 0.01)
        .map(|p| {
            let (s0, s1) = (dist(p[0], p[1]), dist(p[1], p[2]));
            (s0.max(s1), s0.min(s1), angle_deg(p[0], p[1], p[3]).min(180.0 - angle_deg(p[0], p[1], p[3])))
        })
        .collect();
    found.sort_by(|x, y| x.0.total_cmp(&y.0));
    assert_eq!(found.len(), 4);
    for (long, short, angle) in &found {
        let (want_long, want_short, want_angle) =
            if (*long - 0.925 * a).abs() < 0.01 { (a, c, 60.0) } else { (c, b, 45.0) };
        assert!(
            (long - 0.925 * want_long).abs() < 0.01 && (short - 0.925 * want_short).abs() < 0.01,
            "cover {long} x {short}"
        );
        assert!((angle - want_angle).abs() < 0.01, "cover angle {angle}");
    }

    // Every sheet: pieces inside it and apart from each other.
    let manifest = manifest(&dir);
    for file in manifest["files"].as_array().unwrap().iter().filter(|f| f["format"] == "dxf-r2000") {
        let Some(sheet) = read_dxf(&dir.join(file["file"].as_str().unwrap())) else { return };
        let boxes: Vec<[f64; 4]> = polygons(&sheet, "CUT").map(|p| bbox(&p)).collect();
        for (i, bi) in boxes.iter().enumerate() {
            assert!(
                bi[0] >= 0.0 && bi[1] >= 0.0 && bi[2] <= 400.0 && bi[3] <= 300.0,
                "{file}: piece {i} off the sheet"
            );
            for bj in &boxes[i + 1..] {
                assert!(bi[2] <= bj[0] || bj[2] <= bi[0] || bi[3] <= bj[1] || bj[3] <= bi[1], "{file}: pieces overlap");
            }
        }
    }
}

/// usvg 0.50 reads every written SVG at its stated size: mm converted at its 96 px per inch.
#[test]
fn usvg_reads_every_svg_at_its_size_in_millimetres() {
    const PX_PER_MM: f64 = 96.0 / 25.4;
    let dir = scratch("usvg");
    let design = dir.with_extension("toml");
    std::fs::write(
        &design,
        "[pattern]\nalpha = 60\nbeta = 45\na = 25\nc = 20\nrest_psi = 60\n[fabrication]\nsheet = [210, 148]\n",
    )
    .unwrap();
    let output = morphcut(&["build", design.to_str().unwrap(), "--out", dir.to_str().unwrap(), "--format", "svg"]);
    assert_eq!(output.status.code(), Some(0), "{}", String::from_utf8_lossy(&output.stderr));
    let files = manifest(&dir)["files"].as_array().unwrap().clone();
    let svgs: Vec<_> = files.iter().filter(|f| f["format"] == "svg").collect();
    assert_eq!(svgs.len(), 4);
    for file in svgs {
        let bytes = std::fs::read(dir.join(file["file"].as_str().unwrap())).unwrap();
        let tree = usvg::Tree::from_data(&bytes, &usvg::Options::default()).expect("usvg parses it");
        let size = tree.size();
        assert!((size.width() as f64 - 210.0 * PX_PER_MM).abs() < 1e-3, "{file}: width {}", size.width());
        assert!((size.height() as f64 - 148.0 * PX_PER_MM).abs() < 1e-3, "{file}: height {}", size.height());
        let bounds = tree.root().abs_bounding_box().expect("the sheet has content");
        assert!(bounds.left() >= 0.0 && bounds.top() >= 0.0, "{file}: drawing starts on the sheet");
        // The 100 mm reference rectangle spans at least 100 mm of the drawing, in the same px.
        assert!(bounds.width() as f64 >= 100.0 * PX_PER_MM, "{file}: bounds {bounds:?} are in px");
        assert!(
            bounds.right() as f64 <= 210.0 * PX_PER_MM && bounds.bottom() as f64 <= 148.0 * PX_PER_MM,
            "{file}: drawing ends on the sheet"
        );
    }
}

fn tool_present(program: &str, arg: &str) -> bool {
    Command::new(program).arg(arg).output().is_ok()
}

/// LibreCAD, a second, independent DXF reader, opens both dialects and draws the sheet; for R2000
/// it sizes its paper from the file's limits, which are the sheet in mm.
#[test]
fn librecad_draws_both_dxf_versions() {
    let available =
        tool_present("librecad", "--version") && tool_present("pdftoppm", "-v") && tool_present("pdfinfo", "-v");
    if !require_tool(available, "librecad and poppler-utils") {
        return;
    }
    for version in ["r2000", "r12"] {
        let dir = scratch(&format!("librecad-{version}"));
        build_default(&dir, &["--format", "dxf", "--dxf-version", version]);
        let dxf = dir.join("prototype-base-1.dxf");
        let run = |args: &[&str]| {
            Command::new("librecad").args(args).env("QT_QPA_PLATFORM", "offscreen").current_dir(&dir).output().unwrap()
        };
        let pdf = dir.join("prototype-base-1.pdf");
        if version == "r2000" {
            assert!(run(&["dxf2pdf", dxf.to_str().unwrap()]).status.success());
            let info = String::from_utf8(Command::new("pdfinfo").arg(&pdf).output().unwrap().stdout).unwrap();
            assert!(info.contains("850 x 567 pts"), "paper is the 300 x 200 mm sheet: {info}");
        }
        assert!(run(&["dxf2pdf", "-a", dxf.to_str().unwrap()]).status.success(), "{version}");
        let raster = Command::new("pdftoppm").args(["-r", "50", "-gray"]).arg(&pdf).output().unwrap();
        assert!(raster.status.success());
        // A binary PGM: header "P5\nW H\n255\n", then one byte per pixel.
        let data = raster.stdout;
        let header_end = data.windows(4).position(|w| w == b"255\n").expect("a PGM header") + 4;
        let dark = data[header_end..].iter().filter(|&&v| v < 128).count();
        assert!(dark > 1000, "{version}: LibreCAD drew only {dark} dark pixels");
    }
}

/// Every PDF sheet passes qpdf, has the sheet as its page, and prints the reference rectangle at
/// 100 mm.
#[test]
fn pdf_sheets_are_one_to_one() {
    let available =
        tool_present("qpdf", "--version") && tool_present("pdfinfo", "-v") && tool_present("pdftoppm", "-v");
    if !require_tool(available, "qpdf and poppler-utils") {
        return;
    }
    let dir = scratch("pdf");
    let output = build_default(&dir, &["--format", "pdf"]);
    assert_eq!(output.status.code(), Some(0), "{}", String::from_utf8_lossy(&output.stderr));
    let pdfs: Vec<String> = manifest(&dir)["files"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|f| f["format"] == "pdf" && f["sheet"].is_u64())
        .map(|f| f["file"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(pdfs.len(), 4, "one PDF per sheet, besides the assembly guide");
    for pdf in &pdfs {
        let path = dir.join(pdf);
        assert!(
            Command::new("qpdf").arg("--check").arg(&path).output().unwrap().status.success(),
            "qpdf --check {pdf}"
        );
        let info = String::from_utf8(Command::new("pdfinfo").arg(&path).output().unwrap().stdout).unwrap();
        // 300 x 200 mm at 72/25.4 pt per mm.
        assert!(info.contains("Page size:       850.394 x 566.929 pts"), "{pdf}: {info}");
        assert!(info.contains("Pages:           1"), "{pdf}: one page per sheet");
    }
    // At 254 dpi, 10 px per mm: the reference rectangle, 3 mm from the left and bottom edges.
    let raster =
        Command::new("pdftoppm").args(["-r", "254", "-gray"]).arg(dir.join("prototype-base-1.pdf")).output().unwrap();
    let data = raster.stdout;
    let header = String::from_utf8_lossy(&data[..20]).to_string();
    let mut fields = header.split_whitespace().skip(1);
    let (width, height): (usize, usize) =
        (fields.next().unwrap().parse().unwrap(), fields.next().unwrap().parse().unwrap());
    let start = data.windows(4).position(|w| w == b"255\n").unwrap() + 4;
    let pixels = &data[start..];
    let row = height - 80; // 8 mm up from the bottom edge: through the rectangle's sides
    let dark: Vec<usize> = (0..width).filter(|&x| pixels[row * width + x] < 250).collect();
    let (left, right) = (*dark.first().unwrap(), *dark.last().unwrap());
    let measured = (right - left) as f64 / 10.0;
    assert!((measured - 100.0).abs() <= 0.2, "reference rectangle measures {measured} mm ({left}..{right} px)");
}
