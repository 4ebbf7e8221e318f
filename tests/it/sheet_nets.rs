//! Cut files for sheets (issue 16): the base sheets read back from the written SVG alone and
//! reassembled into the sheet's crease pattern, by the shapes, bands, holes and labels a maker
//! sees; the expected pattern is the sheet's description and the panel shapes the cell's closed
//! forms, never the net that wrote the files.

use crate::common::svg::{self, Point};
use morphcut::design::Design;
use morphcut::pattern::{MorphCell, Panel, Tessellation};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Panel sides within this of the design (mm), as issue 16 asks.
const SIDE_TOL: f64 = 0.01;
/// Panel angles within this of the design (degrees).
const ANGLE_TOL: f64 = 0.01;
/// Points written to 0.1 µm that are one point (mm).
const SAME_POINT: f64 = 1e-3;

fn template(name: &str) -> String {
    format!("{}/templates/sheets/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

/// Builds template `name` into a folder of its own for test `tag`.
fn build_svg(name: &str, tag: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sheet-nets").join(format!("{name}-{tag}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.parent().unwrap()).unwrap();
    let output = Command::new(env!("CARGO_BIN_EXE_morphcut"))
        .args(["build", &template(name), "--out", dir.to_str().unwrap(), "--format", "svg"])
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    dir
}

fn base_sheets(dir: &Path) -> Vec<svg::Sheet> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.file_name().unwrap().to_string_lossy().contains("-base-"))
        .filter(|p| p.extension().is_some_and(|e| e == "svg"))
        .collect();
    paths.sort();
    assert!(!paths.is_empty(), "base sheets in {}", dir.display());
    paths.iter().map(|p| svg::read(&std::fs::read_to_string(p).unwrap())).collect()
}

fn near(a: Point, b: Point) -> bool {
    (a[0] - b[0]).hypot(a[1] - b[1]) < SAME_POINT
}

fn distance(a: Point, b: Point) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Distance of `p` from the line through `a` and `b`.
fn off_line(p: Point, a: Point, b: Point) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    ((p[0] - a[0]) * dy - (p[1] - a[1]) * dx).abs() / dx.hypot(dy)
}

fn seam_number(text: &str) -> Option<usize> {
    text.strip_prefix('S').and_then(|n| n.parse().ok())
}

/// A panel read back: its label, its corners from its corner at its creases' meeting point
/// (opposite the anchor hole) counter-clockwise.
#[derive(Debug, Clone)]
struct ReadPanel {
    label: String,
    corners: Vec<Point>,
}

/// A join read back: a hinge inside a piece or a seam, between two panels' edges (panel index,
/// corner index where the edge starts counter-clockwise).
#[derive(Debug, Clone, Copy)]
struct Join {
    sides: [(usize, usize); 2],
}

/// One side of a seam read back: the panel, the corner its edge starts at, whether it has the tab.
#[derive(Debug, Clone, Copy)]
struct SeamSide {
    panel: usize,
    edge: usize,
    tab: bool,
}

/// Everything the base sheets say.
struct ReadBack {
    panels: Vec<ReadPanel>,
    hinges: Vec<Join>,
    /// Seam number → its labelled sides.
    seams: HashMap<usize, Vec<SeamSide>>,
}

/// Splits polygon `ring` (indices into `points`) along every chord, recursively.
fn split(ring: Vec<usize>, chords: &[[usize; 2]]) -> Vec<Vec<usize>> {
    for chord in chords {
        let (Some(i), Some(j)) = (ring.iter().position(|&v| v == chord[0]), ring.iter().position(|&v| v == chord[1]))
        else {
            continue;
        };
        let (i, j) = (i.min(j), i.max(j));
        if j - i < 2 || (i == 0 && j == ring.len() - 1) {
            continue;
        }
        let first: Vec<usize> = ring[i..=j].to_vec();
        let second: Vec<usize> = ring[j..].iter().chain(&ring[..=i]).copied().collect();
        let mut faces = split(first, chords);
        faces.extend(split(second, chords));
        return faces;
    }
    vec![ring]
}

/// Reads every base piece: its panels and its hinges, and the seams' two sides by number.
fn read_back(sheets: &[svg::Sheet]) -> ReadBack {
    let mut panels = Vec::new();
    let mut joins = Vec::new();
    let mut seam_sides: HashMap<usize, Vec<SeamSide>> = HashMap::new();
    for sheet in sheets {
        let texts = &sheet.layers["ANNOTATE"].texts;
        let bands = &sheet.layers["ENGRAVE"].polygons;
        let holes = &sheet.layers["CUT_INNER"].circles;
        for outline in sheet.layers["CUT"].polygons.iter().filter(|p| p.len() > 4) {
            let mut ring = svg::counter_clockwise(outline);
            // Tabs: a trapezoid whose root lies on the line of its neighbours, with its seam's
            // number inside. Each is cut off, leaving the seam's edge.
            let mut tabs: Vec<(usize, [Point; 2])> = Vec::new();
            let mut k = 0;
            while k < ring.len() && ring.len() > 6 {
                let n = ring.len();
                let at = |d: usize| ring[(k + d) % n];
                let quad = [at(1), at(2), at(3), at(4)];
                let on_line = off_line(at(1), at(0), at(5)) < SAME_POINT && off_line(at(4), at(0), at(5)) < SAME_POINT;
                let number = texts.iter().find(|t| svg::contains(&quad, t.at)).and_then(|t| seam_number(&t.text));
                if let (true, Some(number)) = (on_line, number) {
                    tabs.push((number, [at(0), at(5)]));
                    let remove: Vec<usize> = (1..=4).map(|d| (k + d) % n).collect();
                    ring = ring.iter().enumerate().filter(|(i, _)| !remove.contains(i)).map(|(_, p)| *p).collect();
                    k = 0;
                } else {
                    k += 1;
                }
            }
            // Creases inside: each hinge band's axis ends at the two corners nearest it on its line.
            let inside: Vec<&Vec<Point>> = bands.iter().filter(|b| svg::contains(outline, b[0])).collect();
            let mut chords = Vec::new();
            for band in inside {
                let (s0, s1) = (distance(band[0], band[1]), distance(band[1], band[2]));
                let (a, b, c, d) = if s0 < s1 { (0, 1, 2, 3) } else { (1, 2, 3, 0) };
                let mid = |p: Point, q: Point| [0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1])];
                let (p, q) = (mid(band[a], band[b]), mid(band[c], band[d]));
                let centre = mid(p, q);
                let along = [q[0] - p[0], q[1] - p[1]];
                let side = |v: Point| (v[0] - centre[0]) * along[0] + (v[1] - centre[1]) * along[1];
                let on: Vec<usize> = (0..ring.len()).filter(|&i| off_line(ring[i], p, q) < SAME_POINT).collect();
                let nearest = |positive: bool| {
                    on.iter()
                        .copied()
                        .filter(|&i| (side(ring[i]) > 0.0) == positive)
                        .min_by(|&i, &j| side(ring[i]).abs().total_cmp(&side(ring[j]).abs()))
                };
                let (Some(i), Some(j)) = (nearest(false), nearest(true)) else {
                    panic!("band at {centre:?} has a corner at each end on its line");
                };
                // A tab's root band lies on the seam's edge, which is the outline: not a chord.
                if (j == (i + 1) % ring.len()) || (i == (j + 1) % ring.len()) {
                    continue;
                }
                chords.push([i, j]);
            }
            let faces = split((0..ring.len()).collect(), &chords);
            let first = panels.len();
            for face in &faces {
                let corners: Vec<Point> = face.iter().map(|&i| ring[i]).collect();
                assert_eq!(corners.len(), 4, "every face is a four-sided panel: {corners:?}");
                let hole =
                    holes.iter().find(|(c, _)| svg::contains(&corners, *c)).expect("an anchor hole in every panel").0;
                let far =
                    (0..4).min_by(|&i, &j| distance(corners[i], hole).total_cmp(&distance(corners[j], hole))).unwrap();
                let corners: Vec<Point> = (0..4).map(|d| corners[(far + 2 + d) % 4]).collect();
                let mut lines: Vec<&svg::Text> =
                    texts.iter().filter(|t| svg::contains(&corners, t.at) && seam_number(&t.text).is_none()).collect();
                lines.sort_by(|a, b| b.at[1].total_cmp(&a.at[1]));
                let label = lines.iter().map(|t| t.text.as_str()).collect::<Vec<_>>().join(" ");
                panels.push(ReadPanel { label, corners });
            }
            // The edge (panel, corner index) running from `a` to `b`, or from `b` to `a`.
            let edge_of = |panels: &[ReadPanel], a: Point, b: Point| {
                (first..panels.len()).find_map(|p| {
                    (0..4).find_map(|k| {
                        let (u, v) = (panels[p].corners[k], panels[p].corners[(k + 1) % 4]);
                        ((near(u, a) && near(v, b)) || (near(u, b) && near(v, a))).then_some((p, k))
                    })
                })
            };
            for chord in &chords {
                let (a, b) = (ring[chord[0]], ring[chord[1]]);
                let mut sides = (first..panels.len()).flat_map(|p| (0..4).map(move |k| (p, k))).filter(|&(p, k)| {
                    let (u, v) = (panels[p].corners[k], panels[p].corners[(k + 1) % 4]);
                    (near(u, a) && near(v, b)) || (near(u, b) && near(v, a))
                });
                let (one, other) = (sides.next().expect("a hinge's side"), sides.next().expect("its other side"));
                joins.push(Join { sides: [one, other] });
            }
            for (number, [a, b]) in tabs {
                let side = edge_of(&panels, a, b).expect("a tab's root is a panel's edge");
                seam_sides.entry(number).or_default().push(SeamSide { panel: side.0, edge: side.1, tab: true });
            }
            for text in texts.iter().filter(|t| svg::contains(&ring, t.at)) {
                let Some(number) = seam_number(&text.text) else { continue };
                // The middle of its capitals (cap height 1/1.4 of the font size) above the baseline.
                let centre = [text.at[0], text.at[1] + 0.5 * text.size / 1.4];
                let (p, k) = (first..panels.len())
                    .filter(|&p| svg::contains(&panels[p].corners, centre))
                    .flat_map(|p| (0..4).map(move |k| (p, k)))
                    .min_by(|&(p, k), &(q, l)| {
                        let d = |p: usize, k: usize| {
                            svg::point_segment(centre, panels[p].corners[k], panels[p].corners[(k + 1) % 4])
                        };
                        d(p, k).total_cmp(&d(q, l))
                    })
                    .expect("a partner label lies in a panel");
                seam_sides.entry(number).or_default().push(SeamSide { panel: p, edge: k, tab: false });
            }
        }
    }
    ReadBack { panels, hinges: joins, seams: seam_sides }
}

/// The sheet's panels by label ("R2C3 A1"), and its creases as sets of (panel, its edge).
fn expected(design: &Design) -> (HashMap<String, usize>, Tessellation) {
    let spec = design.tessellation();
    let pattern = Tessellation::sheet(spec.rows, spec.columns);
    let labels = pattern
        .panels
        .iter()
        .enumerate()
        .map(|(k, face)| (format!("R{}C{} {}", face.cell[0] + 1, face.cell[1] + 1, face.panel.name()), k))
        .collect();
    (labels, pattern)
}

fn check_reassembly(name: &str) {
    let dir = build_svg(name, "reassembly");
    let text = std::fs::read_to_string(template(name)).unwrap();
    let design = Design::from_toml(&text, name).unwrap();
    let cell = MorphCell::of(design.pattern());
    let (labels, pattern) = expected(&design);
    let ReadBack { panels, hinges: joins, seams } = read_back(&base_sheets(&dir));
    // Every panel exactly once, in its own shape.
    let mut face_of = Vec::new();
    let mut seen = vec![false; pattern.panels.len()];
    for panel in &panels {
        let &face = labels.get(&panel.label).unwrap_or_else(|| panic!("{name}: '{}' names a panel", panel.label));
        assert!(!seen[face], "{name}: {} appears once", panel.label);
        seen[face] = true;
        let kind = pattern.panels[face].panel;
        let [first, second] = kind.creases();
        let sector = if matches!(kind, Panel::A1 | Panel::A2) { cell.alpha() } else { cell.beta() };
        let c = &panel.corners;
        let (l0, l1) = (distance(c[0], c[1]), distance(c[0], c[3]));
        assert!((l0 - cell.crease_length(first)).abs() < SIDE_TOL, "{name} {}: first side {l0}", panel.label);
        assert!((l1 - cell.crease_length(second)).abs() < SIDE_TOL, "{name} {}: second side {l1}", panel.label);
        assert!((distance(c[1], c[2]) - l1).abs() < SIDE_TOL && (distance(c[2], c[3]) - l0).abs() < SIDE_TOL);
        let angle = svg::corner_angle(c, 0);
        assert!((angle - sector.to_degrees()).abs() < ANGLE_TOL, "{name} {}: angle {angle}", panel.label);
        face_of.push(face);
    }
    let missing: Vec<&String> = labels.iter().filter(|&(_, &k)| !seen[k]).map(|(l, _)| l).collect();
    assert!(missing.is_empty(), "{name}: every panel is cut; missing {missing:?}");
    // Every crease exactly once: a hinge or one seam, between the right edges of the right panels.
    let crease_at = |(p, k): (usize, usize)| {
        let face = &pattern.panels[face_of[p]];
        let ends = [face.vertices[k], face.vertices[(k + 1) % 4]];
        pattern
            .creases
            .iter()
            .position(|c| c.panels.contains(&face_of[p]) && (c.vertices == ends || c.vertices == [ends[1], ends[0]]))
    };
    let mut joined = vec![0; pattern.creases.len()];
    for join in &joins {
        let [one, other] = join.sides.map(|side| crease_at(side).expect("a hinge lies on a crease"));
        assert_eq!(one, other, "{name}: a hinge joins the two sides of one crease");
        joined[one] += 1;
    }
    for (number, sides) in &seams {
        assert_eq!(sides.len(), 2, "{name}: seam S{number} is labelled on both sides: {sides:?}");
        assert_eq!(sides.iter().filter(|s| s.tab).count(), 1, "{name}: seam S{number} has one tab");
        let [one, other] = [sides[0], sides[1]].map(|s| crease_at((s.panel, s.edge)).expect("a seam lies on a crease"));
        assert_eq!(one, other, "{name}: seam S{number} joins the two sides of one crease");
        assert_ne!(face_of[sides[0].panel], face_of[sides[1].panel], "{name}: seam S{number} joins two panels");
        joined[one] += 1;
    }
    for (k, &count) in joined.iter().enumerate() {
        assert_eq!(count, 1, "{name}: crease {k} ({:?}) is joined once", pattern.creases[k]);
    }
}

#[test]
fn issue_16_the_uniform_sheet_reassembles_from_its_svg() {
    check_reassembly("uniform-4x3");
}

#[test]
fn issue_16_the_programmed_sheet_reassembles_from_its_svg() {
    check_reassembly("programmed-4x3");
}

/// Whether two simple polygons share any area or cross: an edge crossing, or one's vertex inside
/// the other.
fn overlap(a: &[Point], b: &[Point]) -> bool {
    svg::boundary_distance(a, b) == 0.0
        || a.iter().any(|p| svg::contains(b, *p))
        || b.iter().any(|p| svg::contains(a, *p))
}

#[test]
fn issue_16_no_two_pieces_overlap_and_everything_stays_on_its_sheet() {
    for name in ["uniform-4x3", "programmed-4x3"] {
        let dir = build_svg(name, "overlap");
        for sheet in base_sheets(&dir) {
            let cuts = &sheet.layers["CUT"].polygons;
            let on = |p: &Point| (0.0..=sheet.size[0]).contains(&p[0]) && (0.0..=sheet.size[1]).contains(&p[1]);
            assert!(cuts.iter().flatten().all(on), "{name}: every cut on its sheet");
            for (i, a) in cuts.iter().enumerate() {
                for b in &cuts[i + 1..] {
                    assert!(!overlap(a, b), "{name}: two pieces overlap");
                }
            }
        }
    }
}

/// Spacing kept within this of the fabrication's (mm).
const SPACING_TOL: f64 = 1e-9;

/// A large sheet's base pieces are nested by their outlines, their boxes over each other, and
/// still keep the fabrication's spacing from each other, from the reference rectangle and from
/// the sheet's edges: measured between the outlines as cut (grown by half the kerf).
#[test]
fn nested_base_pieces_keep_their_spacing() {
    use morphcut::layers::polygon::{P2, boundary_distance, bounds, contains};
    use morphcut::layers::{Material, layout, sheet_base};
    for fabrication in ["", "\n[fabrication]\nkerf = 0.2\nspacing = 1.5\n"] {
        let text = std::fs::read_to_string(template("uniform-4x3"))
            .unwrap()
            .replace("rows = 4 ", "rows = 8 ")
            .replace("columns = 3 ", "columns = 8 ")
            + fabrication;
        let design = Design::from_toml(&text, "uniform 8 x 8").unwrap();
        let fab = design.fabrication();
        let base = sheet_base(&design).unwrap();
        let sheets = layout(&base.pieces, fab).unwrap();
        let mut boxes_over_each_other = 0;
        for sheet in sheets.iter().filter(|s| s.material == Material::Base) {
            let [width, height] = sheet.size;
            for (i, piece) in sheet.pieces.iter().enumerate() {
                let within = |p: &P2| {
                    p.x >= fab.spacing - SPACING_TOL
                        && p.x <= width - fab.spacing + SPACING_TOL
                        && p.y <= height - fab.spacing + SPACING_TOL
                };
                assert!(piece.outline.iter().all(within), "{} reaches the edge of sheet {}", piece.name, sheet.number);
                let gap = boundary_distance(&piece.outline, &sheet.reference);
                assert!(gap >= fab.spacing - SPACING_TOL, "{} is {gap} mm from the reference rectangle", piece.name);
                for other in &sheet.pieces[i + 1..] {
                    let gap = boundary_distance(&piece.outline, &other.outline);
                    assert!(gap >= fab.spacing - SPACING_TOL, "{} and {} are {gap} mm apart", piece.name, other.name);
                    assert!(
                        !contains(&piece.outline, &other.outline[0]) && !contains(&other.outline, &piece.outline[0])
                    );
                    let (a, b) = (bounds(piece.outline.iter().copied()), bounds(other.outline.iter().copied()));
                    if a.0.x < b.1.x && b.0.x < a.1.x && a.0.y < b.1.y && b.0.y < a.1.y {
                        boxes_over_each_other += 1;
                    }
                }
            }
        }
        assert!(boxes_over_each_other > 0, "{fabrication}: the base pieces are nested, not packed by their boxes");
    }
}

mod random_sheets {
    use morphcut::design::Design;
    use morphcut::layers::polygon::{P2, contains, is_simple};
    use morphcut::layers::{Piece, fabricate, layout, sheet_base, sheet_layers};
    use morphcut::pattern::{MorphCell, Tessellation};
    use proptest::prelude::*;

    /// Whether two simple polygons cross or one holds a corner of the other.
    fn overlap(a: &[P2], b: &[P2]) -> bool {
        let crossing = |p0: &P2, p1: &P2, q0: &P2, q1: &P2| {
            let side = |o: &P2, a: &P2, b: &P2| (a - o).perp(&(b - o));
            side(q0, q1, p0) * side(q0, q1, p1) < 0.0 && side(p0, p1, q0) * side(p0, p1, q1) < 0.0
        };
        let edges = |p: &[P2]| (0..p.len()).map(|i| (p[i], p[(i + 1) % p.len()])).collect::<Vec<_>>();
        edges(a).iter().any(|(p0, p1)| edges(b).iter().any(|(q0, q1)| crossing(p0, p1, q0, q1)))
            || a.iter().any(|p| contains(b, p))
            || b.iter().any(|p| contains(a, p))
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

        /// Any sheet of 2 to 9 cells of a design whose cell can be cut unfolds into
        /// pieces that hold every panel once and every crease once (a hinge or a seam), its
        /// other layers are cut (or refused, naming the key), and the pieces of every material
        /// lie on their sheets without overlapping.
        #[test]
        fn random_sheets_unfold_into_pieces_that_do_not_overlap(
            beta in 30.0f64..60.0,
            alpha_over in 5.0f64..25.0,
            a in 15.0f64..35.0,
            c in 15.0f64..35.0,
            rows in 1usize..4,
            columns in 1usize..4,
        ) {
            prop_assume!(rows * columns > 1);
            let alpha = (beta + alpha_over).min(85.0);
            let text = format!(
                "name = \"random\"\n[pattern]\nalpha = {alpha}\nbeta = {beta}\na = {a}\nc = {c}\nrest_psi = {beta}\n\
                 [strings]\nmodulus = 12.0\narea = 3.0\n[tessellation]\nrows = {rows}\ncolumns = {columns}\n"
            );
            let design = Design::from_toml(&text, "random").expect("a valid sheet");
            // Designs whose one cell can be cut (its holes fit its shortest edge, its bands
            // their webs): those a sheet must cut too.
            prop_assume!(fabricate(&design).is_ok());
            let base = sheet_base(&design).map_err(|e| TestCaseError::fail(e.to_string()))?;
            let pattern = Tessellation::sheet(rows, columns);
            let mut laid = vec![0; pattern.panels.len()];
            for piece in &base.net.pieces {
                for panel in &piece.panels {
                    laid[panel.face] += 1;
                }
            }
            prop_assert!(laid.iter().all(|&n| n == 1), "every panel once: {:?}", laid);
            let mut joined = vec![0; pattern.creases.len()];
            for k in base.net.pieces.iter().flat_map(|p| &p.hinges).chain(base.net.seams.iter().map(|s| &s.crease)) {
                joined[*k] += 1;
            }
            prop_assert!(joined.iter().all(|&n| n == 1), "every crease once: {:?}", joined);
            // The other layers are cut, or refused naming the key that leaves nothing of one.
            let cell = MorphCell::of(design.pattern());
            let mut pieces = base.pieces.clone();
            match sheet_layers(&cell, &pattern, design.fabrication(), &base.anchors) {
                Ok(layers) => pieces.extend(layers.pieces),
                Err(e) => prop_assert!(
                    ["fabrication.cover_thickness", "fabrication.decor_margin"].contains(&e.field.as_str()),
                    "{e}"
                ),
            }
            prop_assert!(pieces.iter().all(|p: &Piece| is_simple(&p.outline)), "every layer simple");
            let sheets = layout(&pieces, design.fabrication()).map_err(|e| TestCaseError::fail(e.to_string()))?;
            for sheet in &sheets {
                let inside = |p: &P2| (0.0..=sheet.size[0]).contains(&p.x) && (0.0..=sheet.size[1]).contains(&p.y);
                let mut outlines: Vec<&Vec<P2>> = sheet.pieces.iter().map(|p| &p.outline).collect();
                outlines.push(&sheet.reference);
                for (i, a) in outlines.iter().enumerate() {
                    prop_assert!(is_simple(a) && a.iter().all(inside), "a simple outline on the sheet");
                    for b in &outlines[i + 1..] {
                        prop_assert!(!overlap(a, b), "two pieces overlap on {:?} sheet {}", sheet.material, sheet.number);
                    }
                }
            }
        }
    }
}

/// The default `build` of a sheet writes its base sheets in every cut format, the DXF holding
/// what the SVG holds (ezdxf reads it), and its assembly guide.
#[test]
fn issue_16_a_sheet_builds_its_base_in_svg_dxf_and_pdf() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sheet-nets").join("default-build");
    let _ = std::fs::remove_dir_all(&dir);
    let output = Command::new(env!("CARGO_BIN_EXE_morphcut"))
        .args(["build", &template("uniform-4x3"), "--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let stdout = String::from_utf8_lossy(&output.stdout);
    let manifest = std::fs::read_to_string(dir.join("manifest.json")).unwrap();
    assert!(manifest.contains("\"uniform-4x3-assembly.pdf\""), "the guide among the files: {manifest}");
    assert!(dir.join("uniform-4x3-assembly.pdf").is_file(), "the guide written");
    // A sheet has hundreds of bands and panels: the summary says what was done to them once.
    assert!(stdout.contains("hinge bands are shortened at their ends"), "{stdout}");
    assert!(!stdout.contains("hinge band is shortened"), "no line per band: {stdout}");
    assert!(stdout.lines().count() < 30, "a summary a person reads: {stdout}");
    let sheets = base_sheets(&dir);
    // The net cut takes fewer laser sheets than the net of fewest pieces would, and the summary
    // says what that costs.
    let passed_over =
        stdout.lines().find(|line| line.contains("the net of fewest pieces")).expect("the net passed over");
    let would_take: usize = passed_over
        .split("would take ")
        .nth(1)
        .and_then(|rest| rest.split(' ').next())
        .and_then(|count| count.parse().ok())
        .unwrap_or_else(|| panic!("a count of sheets: {passed_over}"));
    assert!(would_take > sheets.len(), "{would_take} sheets passed over for {}: {stdout}", sheets.len());
    assert!(passed_over.ends_with("this one has 1 piece and 1 seam more"), "{passed_over}");
    for (k, sheet) in sheets.iter().enumerate() {
        let stem = dir.join(format!("uniform-4x3-base-{}", k + 1));
        for extension in ["pdf", "dxf"] {
            assert!(stem.with_extension(extension).is_file(), "base sheet {} as {extension}", k + 1);
        }
        let pdf = std::fs::read(stem.with_extension("pdf")).unwrap();
        // One page of 300 x 200 mm: 850.39 x 566.93 pt.
        assert!(String::from_utf8_lossy(&pdf).contains("MediaBox[0 0 850.39"), "base sheet {} at 1:1", k + 1);
        let Some(dxf) = crate::build::read_dxf(&stem.with_extension("dxf")) else { return };
        assert_eq!(dxf["audit_errors"], 0);
        let count = |layer: &str| crate::build::polygons(&dxf, layer).count();
        assert_eq!(count("ENGRAVE"), sheet.layers["ENGRAVE"].polygons.len(), "the same hinge bands");
        assert_eq!(count("CUT"), sheet.layers["CUT"].polygons.len(), "the same outlines");
        let circles = dxf["entities"].as_array().unwrap().iter().filter(|e| e["type"] == "CIRCLE").count();
        assert_eq!(circles, sheet.layers["CUT_INNER"].circles.len(), "the same anchor holes");
    }
}

/// `NAME-bom.csv` lists every piece of every sheet once, on the sheet whose SVG draws it, with
/// that outline's bounding box, and the base pieces hold every panel once; `manifest.json` lists
/// the same pieces with each sheet's file.
#[test]
fn issue_16_the_bill_says_where_every_piece_lies() {
    let dir = build_svg("uniform-4x3", "pieces");
    let csv = std::fs::read_to_string(dir.join("uniform-4x3-bom.csv")).unwrap();
    // The piece rows: those with a sheet. Columns: name, material, sheet, x, y, width, height,
    // area, panels.
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|r| !r[7].is_empty())
        .map(|r| vec![r[0], r[1], r[7], r[8], r[9], r[10], r[11], r[5], r[12]])
        .collect();
    let mut listed_count = 0;
    for material in ["base", "adhesive", "cover", "decorative"] {
        let mut paths: Vec<PathBuf> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| {
                p.to_string_lossy().contains(&format!("-{material}-")) && p.extension().is_some_and(|e| e == "svg")
            })
            .collect();
        paths.sort();
        for (k, path) in paths.iter().enumerate() {
            let sheet = svg::read(&std::fs::read_to_string(path).unwrap());
            let listed: Vec<&Vec<&str>> =
                rows.iter().filter(|r| r[1] == material && r[2] == (k + 1).to_string()).collect();
            // Every outline but the reference rectangle is a listed piece.
            let outlines = &sheet.layers["CUT"].polygons;
            assert_eq!(listed.len() + 1, outlines.len(), "{material} sheet {}", k + 1);
            listed_count += listed.len();
            for row in listed {
                let [x, y, w, h] = [3, 4, 5, 6].map(|i| row[i].parse::<f64>().unwrap());
                let drawn = outlines.iter().any(|outline| {
                    let lo = [0, 1].map(|a| outline.iter().map(|p| p[a]).fold(f64::INFINITY, f64::min));
                    let hi = [0, 1].map(|a| outline.iter().map(|p| p[a]).fold(f64::NEG_INFINITY, f64::max));
                    [lo[0] - x, lo[1] - y, hi[0] - lo[0] - w, hi[1] - lo[1] - h].iter().all(|d| d.abs() < 0.01)
                });
                assert!(drawn, "{} lies where the list says on {material} sheet {}", row[0], k + 1);
            }
        }
    }
    assert_eq!(listed_count, rows.len(), "every listed piece is on a sheet");
    let mut panels: Vec<String> = rows
        .iter()
        .filter(|r| r[0].starts_with("base piece"))
        .flat_map(|r| r[8].split(' ').collect::<Vec<_>>().chunks(2).map(|pair| pair.join(" ")).collect::<Vec<_>>())
        .collect();
    panels.sort();
    let count = panels.len();
    panels.dedup();
    assert_eq!((count, panels.len()), (48, 48), "every panel in one base piece");
    // manifest.json lists the same pieces under each cut sheet's files, at the same places.
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap();
    let mut in_manifest = 0;
    for entry in manifest["files"].as_array().unwrap().iter().filter(|e| e["format"] == "svg") {
        let (layer, sheet) = (entry["layer"].as_str().unwrap(), entry["sheet"].as_u64().unwrap().to_string());
        let listed: Vec<&Vec<&str>> = rows.iter().filter(|r| r[1] == layer && r[2] == sheet).collect();
        let pieces = entry["pieces"].as_array().unwrap();
        assert_eq!(pieces.len(), listed.len(), "{layer} sheet {sheet}: the same pieces");
        for (piece, row) in pieces.iter().zip(listed) {
            assert_eq!(piece["name"], row[0]);
            let [x, y] = [3, 4].map(|i| row[i].parse::<f64>().unwrap());
            assert!(
                (piece["x_mm"].as_f64().unwrap() - x).abs() < 0.01
                    && (piece["y_mm"].as_f64().unwrap() - y).abs() < 0.01
            );
        }
        in_manifest += pieces.len();
    }
    assert_eq!(in_manifest, rows.len(), "every piece in the manifest");
}

/// `NAME-nets.fold` is the nets as cut: it passes the npm `fold` library, holds every panel once
/// at the assembled sheet's edge lengths, and each crease once as a hinge at the assembled
/// sheet's rest fold angle or as a seam's two boundary edges.
#[test]
fn issue_16_the_nets_fold_file_is_the_cut_sheet() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sheet-nets").join("fold");
    let _ = std::fs::remove_dir_all(&dir);
    let output = Command::new(env!("CARGO_BIN_EXE_morphcut"))
        .args(["build", &template("uniform-4x3"), "--format", "fold", "--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let nets_path = dir.join("uniform-4x3-nets.fold");
    if let Some(report) = crate::common::npm_fold_report(&nets_path) {
        assert!(report.contains(r#""ok":true"#), "{report}");
    }
    let read =
        |path: PathBuf| -> serde_json::Value { serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap() };
    let (nets, sheet) = (read(nets_path), read(dir.join("uniform-4x3-sheet.fold")));
    let text = std::fs::read_to_string(template("uniform-4x3")).unwrap();
    let (labels, pattern) = expected(&Design::from_toml(&text, "uniform-4x3").unwrap());
    let coords = |fold: &serde_json::Value, v: &serde_json::Value| -> Vec<f64> {
        fold["vertices_coords"][v.as_u64().unwrap() as usize]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c.as_f64().unwrap())
            .collect()
    };
    let length = |p: &[f64], q: &[f64]| p.iter().zip(q).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt();
    let faces = nets["faces_vertices"].as_array().unwrap();
    let mut seen = vec![false; pattern.panels.len()];
    for (k, face) in faces.iter().enumerate() {
        let label = nets["morphcut:faces_panel"][k].as_str().unwrap();
        let index = labels[label];
        assert!(!std::mem::replace(&mut seen[index], true), "{label} once");
        let assembled = &sheet["faces_vertices"][index];
        for e in 0..4 {
            let flat = length(&coords(&nets, &face[e]), &coords(&nets, &face[(e + 1) % 4]));
            let folded = length(&coords(&sheet, &assembled[e]), &coords(&sheet, &assembled[(e + 1) % 4]));
            assert!((flat - folded).abs() < 1e-5, "{label} edge {e}: {flat} flat, {folded} assembled");
        }
    }
    assert!(seen.iter().all(|&s| s), "every panel in the nets");
    let mut hinges = vec![0; pattern.creases.len()];
    let mut seam_sides = vec![0; pattern.creases.len()];
    for (e, assignment) in nets["edges_assignment"].as_array().unwrap().iter().enumerate() {
        let Some(crease) = nets["morphcut:edges_crease"][e].as_u64().map(|c| c as usize) else { continue };
        if assignment == "B" {
            assert!(nets["morphcut:edges_seam"][e].is_u64(), "a cut crease is a numbered seam");
            seam_sides[crease] += 1;
        } else {
            hinges[crease] += 1;
            let angle = nets["edges_foldAngle"][e].as_f64().unwrap();
            let rest = sheet["edges_foldAngle"][crease].as_f64().unwrap();
            assert!((angle - rest).abs() < 1e-6, "crease {crease} folds as assembled: {angle} vs {rest}");
        }
    }
    for k in 0..pattern.creases.len() {
        assert!(
            (hinges[k], seam_sides[k]) == (1, 0) || (hinges[k], seam_sides[k]) == (0, 2),
            "crease {k}: {} hinge edges, {} seam sides",
            hinges[k],
            seam_sides[k]
        );
    }
}

/// `NAME-bands.csv` cuts each row's strands from that row's own W_s (the programmed template's
/// `[tessellation.strings] rest_length`), at the same span factor in every row, one string per
/// cell and position, gives the holes' spacing at rest each spans, and buys enough bands for
/// all of them.
#[test]
fn issue_16_the_band_cut_list_follows_each_rows_rest_length() {
    let dir = build_svg("programmed-4x3", "bands");
    let csv = std::fs::read_to_string(dir.join("programmed-4x3-bands.csv")).unwrap();
    let lines: Vec<Vec<&str>> = csv.lines().skip(1).map(|l| l.split(',').collect()).collect();
    let rest_lengths = [20.0, 20.5, 21.0, 21.5];
    let mut kappa: HashMap<String, f64> = HashMap::new();
    let mut strands = 0;
    for line in lines.iter().filter(|l| l[0].parse::<usize>().is_ok()) {
        let row: usize = line[0].parse().unwrap();
        let (count, each) = (line[2].parse::<usize>().unwrap(), line[3].parse::<usize>().unwrap());
        let (rest, cut) = (line[4].parse::<f64>().unwrap(), line[5].parse::<f64>().unwrap());
        assert_eq!(count, 3, "one string per cell of row {row}");
        assert!((cut - rest - 20.0).abs() < 2e-3, "10 mm per end to tie");
        let factor = rest / rest_lengths[row - 1];
        assert!(factor > 0.5 && factor < 1.0, "holes inset from the corners shorten the span: {factor}");
        // The holes are the same span factor of the rest width W0 = 20 mm apart in every row.
        let holes: f64 = line[6].parse().unwrap();
        assert!((holes - factor * 20.0).abs() < 2e-3, "row {row} {}: holes {holes} mm apart", line[1]);
        let known = *kappa.entry(line[1].to_string()).or_insert(factor);
        assert!((known - factor).abs() < 1e-4, "row {row} {}: the same span factor in every row", line[1]);
        strands += count * each;
    }
    assert_eq!(kappa.len(), 2, "front and rear strings");
    let buy = lines.last().unwrap();
    let per_band: usize = buy[1].split("gives ").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap();
    assert_eq!(buy[2].parse::<usize>().unwrap(), strands.div_ceil(per_band), "bands for every strand");
}

/// A design's name is the user's text and may hold a comma: the bill keeps its columns.
#[test]
fn issue_16_a_name_with_a_comma_keeps_the_bill_in_its_columns() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sheet-nets").join("comma");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let text =
        std::fs::read_to_string(template("uniform-4x3")).unwrap().replace("name = \"uniform-4x3\"", "name = \"a,b\"");
    let design = dir.join("comma.toml");
    std::fs::write(&design, text).unwrap();
    let out = dir.join("out");
    let output = Command::new(env!("CARGO_BIN_EXE_morphcut"))
        .args(["build", design.to_str().unwrap(), "--out", out.to_str().unwrap(), "--format", "svg"])
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    for file in ["a,b-bom.csv", "a,b-bands.csv"] {
        let csv = std::fs::read_to_string(out.join(file)).unwrap();
        let columns = csv.lines().next().unwrap().split(',').count();
        assert!(csv.lines().all(|line| line.split(',').count() == columns), "{file}: {csv}");
    }
}

/// The largest sheet a design may ask for, with the longest name, builds in every format, and
/// builds again into its own folder: morphcut reads back the manifest it wrote, replaces its own
/// files and leaves nothing else.
#[test]
fn the_largest_sheet_builds_again_into_its_own_folder() {
    use morphcut::design::{MAX_COLUMNS, MAX_NAME_LEN, MAX_ROWS};
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sheet-nets").join("largest");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let name = "L".repeat(MAX_NAME_LEN);
    let text = std::fs::read_to_string(template("uniform-4x3")).unwrap();
    let text = text
        .replace("name = \"uniform-4x3\"", &format!("name = \"{name}\""))
        .replace("rows = 4 ", &format!("rows = {MAX_ROWS} "))
        .replace("columns = 3 ", &format!("columns = {MAX_COLUMNS} "));
    let design = dir.join("largest.toml");
    std::fs::write(&design, &text).unwrap();
    let out = dir.join("out");
    let mut written = Vec::new();
    for run in ["first", "second"] {
        let output = Command::new(env!("CARGO_BIN_EXE_morphcut"))
            .args(["build", design.to_str().unwrap(), "--out", out.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(output.status.success(), "{run} build: {}", String::from_utf8_lossy(&output.stderr));
        let stdout = String::from_utf8_lossy(&output.stdout).into_owned();
        assert!(stdout.contains(&format!("({MAX_ROWS} rows x {MAX_COLUMNS} columns)")), "{stdout}");
        written.push(stdout.lines().last().unwrap().to_string());
    }
    assert_eq!(written[0], written[1], "the second build writes what the first did");
    let files = std::fs::read_dir(&out).unwrap().count();
    assert_eq!(written[1], format!("wrote {files} files to {}", out.display()), "nothing else in the folder");
}
