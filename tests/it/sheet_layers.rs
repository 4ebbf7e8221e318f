//! A sheet's covers, decorative paper and their adhesive (issue 16, item 2): every panel gets
//! one of each, clear of every hinge band, and the covers across every crease keep
//! `min_clearance` in every state the sheet can take, measured on the sheet's 3D geometry (each
//! crease's fold angle from its vertices, not the rule the layers were cut by) and on the cover
//! outlines as cut.

use crate::common::svg;
use morphcut::design::Design;
use morphcut::layers::polygon::{P2, contains, signed_area};
use morphcut::layers::{Face, FlatPanel, Material, Piece, section_gap, sheet_base, sheet_layers};
use morphcut::pattern::{MorphCell, Tessellation, fold_angle, sheet_positions};
use std::f64::consts::{PI, TAU};
use std::path::PathBuf;
use std::process::Command;

/// Clearances and distances are compared to this round-off (mm).
const ROUND_OFF: f64 = 1e-9;
/// States of each branch pattern sampled from rest to the reverted state.
const STATE_SAMPLES: usize = 120;

fn template(name: &str) -> Design {
    let path = format!("{}/templates/sheets/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    Design::from_toml(&std::fs::read_to_string(path).unwrap(), name).unwrap()
}

/// The distance of a convex piece from the line through `a` and `b` (mm), and whether it lies
/// wholly on the panel's side of it (the left, for a counter-clockwise panel).
fn from_edge(outline: &[P2], a: P2, b: P2) -> (f64, bool) {
    let along = (b - a).normalize();
    let offsets: Vec<f64> = outline.iter().map(|p| along.perp(&(p - a))).collect();
    let nearest = offsets.iter().copied().fold(f64::INFINITY, f64::min);
    (nearest, nearest >= -ROUND_OFF)
}

/// A piece back in its panel's frame: pieces for the outer face (the covers and their adhesive)
/// are cut mirrored, as that face is seen.
fn on_panel(piece: &Piece) -> Vec<P2> {
    if piece.face == Face::Outer {
        piece.outline.iter().rev().map(|p| P2::new(-p.x, p.y)).collect()
    } else {
        piece.outline.clone()
    }
}

/// Every sign pattern of `rows` rows.
fn patterns(rows: usize) -> Vec<Vec<f64>> {
    (0..1usize << rows).map(|bits| (0..rows).map(|i| if bits >> i & 1 == 1 { -1.0 } else { 1.0 }).collect()).collect()
}

/// Each panel's cover and decorative paper, their distance from each of the panel's four edges
/// (in the order of its vertices: first crease, far edges, second crease), and the checks every
/// layer must pass: one of each per panel, inside the panel, clear of the hinge bands, the anchor
/// hole either punched with `min_web` or cleared by it.
fn layer_distances(design: &Design) -> (Vec<[f64; 4]>, Vec<[f64; 4]>) {
    let cell = MorphCell::of(design.pattern());
    let fab = design.fabrication();
    let spec = design.tessellation();
    let pattern = Tessellation::sheet(spec.rows, spec.columns);
    let base = sheet_base(design).unwrap();
    let layers = sheet_layers(&cell, &pattern, fab, &base.anchors).unwrap();
    let mut covers = vec![None; pattern.panels.len()];
    let mut decor = vec![None; pattern.panels.len()];
    let mut adhesive = vec![0; pattern.panels.len()];
    for piece in &layers.pieces {
        assert_eq!(piece.panels.len(), 1, "{} belongs to one panel", piece.name);
        let index = pattern
            .panels
            .iter()
            .position(|face| face.cell == piece.panels[0].cell && face.panel == piece.panels[0].panel)
            .unwrap();
        let face = pattern.panels[index];
        let flat = FlatPanel::laid(&cell, face.panel, P2::origin(), 0.0);
        let corners = flat.outline();
        let outline = on_panel(piece);
        assert!(signed_area(&outline) > 0.0, "{} is counter-clockwise on its panel", piece.name);
        let mut distances = [0.0; 4];
        for (k, distance) in distances.iter_mut().enumerate() {
            let (d, inside) = from_edge(&outline, corners[k], corners[(k + 1) % 4]);
            assert!(inside, "{} lies on its panel", piece.name);
            let [a, b] = [face.vertices[k], face.vertices[(k + 1) % 4]];
            if pattern.crease_between(a, b).is_some() && piece.material != Material::Adhesive {
                assert!(
                    d >= 0.5 * fab.hinge_width - ROUND_OFF,
                    "{} clears the hinge band on edge {k}: {d}",
                    piece.name
                );
            }
            *distance = d;
        }
        // The anchor hole, where the base has it on this panel.
        let hole = flat.anchor(&base.anchors);
        let web = fab.min_web - ROUND_OFF;
        match piece.holes.as_slice() {
            [] => {
                let gap = outline
                    .iter()
                    .enumerate()
                    .map(|(k, p)| {
                        let q = outline[(k + 1) % outline.len()];
                        let t = ((hole.center - p).dot(&(q - p)) / (q - p).norm_squared()).clamp(0.0, 1.0);
                        (hole.center - (p + (q - p) * t)).norm()
                    })
                    .fold(f64::INFINITY, f64::min);
                assert!(!contains(&outline, &hole.center), "{} does not cover its anchor hole unpunched", piece.name);
                assert!(gap - hole.radius >= web, "{} clears the anchor hole by min_web: {gap}", piece.name);
            }
            [punched] => {
                let mirrored = if piece.face == Face::Outer {
                    P2::new(-punched.center.x, punched.center.y)
                } else {
                    punched.center
                };
                assert!((mirrored - hole.center).norm() < ROUND_OFF, "{}'s hole is the base's", piece.name);
                let (p, q) = (outline.iter(), outline.iter().cycle().skip(1));
                let web_around =
                    p.zip(q).map(|(a, b)| (b - a).normalize().perp(&(hole.center - a))).fold(f64::INFINITY, f64::min)
                        - hole.radius;
                assert!(web_around >= web, "{} keeps min_web around its hole: {web_around}", piece.name);
            }
            _ => panic!("{} has one anchor hole at most", piece.name),
        }
        match piece.material {
            Material::Cover => assert!(covers[index].replace(distances).is_none(), "one cover per panel"),
            Material::Decorative => {
                assert!(decor[index].replace(distances).is_none(), "one decorative paper per panel")
            }
            Material::Adhesive => adhesive[index] += 1,
            Material::Base => panic!("no base piece among the layers"),
        }
    }
    assert!(adhesive.iter().all(|&n| n == 2), "an adhesive sheet for each cover and each paper: {adhesive:?}");
    (covers.into_iter().map(Option::unwrap).collect(), decor.into_iter().map(Option::unwrap).collect())
}

/// The covers across every crease of both templates keep `min_clearance` in every branch
/// pattern of the rows, all along the path, wherever the crease closes their side (below π):
/// the creases between rows close to 16° on the covers' face, and the covers there stand back
/// far enough.
#[test]
fn issue_16_covers_keep_their_clearance_across_every_crease_of_the_sheet() {
    for name in ["uniform-4x3", "programmed-4x3"] {
        let design = template(name);
        let cell = MorphCell::of(design.pattern());
        let fab = design.fabrication();
        let spec = design.tessellation();
        let pattern = Tessellation::sheet(spec.rows, spec.columns);
        let (covers, _) = layer_distances(&design);
        let offset = 0.5 * Material::Base.thickness(fab) + Material::Adhesive.thickness(fab);
        let thickness = Material::Cover.thickness(fab);
        // Each crease's covers: the distance of each of its two panels' cover from it.
        let gaps: Vec<[f64; 2]> = pattern
            .creases
            .iter()
            .map(|crease| {
                crease.panels.map(|p| {
                    let vertices = pattern.panels[p].vertices;
                    let k = (0..4)
                        .find(|&k| {
                            let edge = [vertices[k], vertices[(k + 1) % 4]];
                            edge == crease.vertices || edge == [crease.vertices[1], crease.vertices[0]]
                        })
                        .expect("the crease is an edge of its panels");
                    covers[p][k]
                })
            })
            .collect();
        let mut tightest = f64::INFINITY;
        let mut closest_opening = f64::INFINITY;
        for signs in patterns(spec.rows) {
            for k in 1..=STATE_SAMPLES {
                let t = cell.rest_s() * k as f64 / STATE_SAMPLES as f64;
                let rows: Vec<_> = signs.iter().map(|&sign| cell.at(sign * t)).collect();
                let (x, _) = sheet_positions(&cell, &pattern, &rows, &signs);
                for (crease, gaps) in pattern.creases.iter().zip(&gaps) {
                    let [i, j, k, l] = pattern.hinge(crease).map(|v| x[v].coords);
                    // The covers' side of the hinge opens to 2π − γ; from π on they are on its
                    // convex side, the base between them.
                    let opening = TAU - fold_angle(&i, &j, &k, &l).angle;
                    closest_opening = closest_opening.min(opening);
                    if opening >= PI {
                        continue;
                    }
                    let gap = section_gap(opening, *gaps, offset, thickness);
                    tightest = tightest.min(gap);
                    assert!(
                        gap >= fab.min_clearance - ROUND_OFF,
                        "{name} {signs:?} t = {t}: covers across {:?} {} come within {gap} mm",
                        crease.place,
                        crease.crease.name()
                    );
                }
            }
        }
        assert!(closest_opening.to_degrees() < 17.0, "{name}: some crease closes the covers' side to about 16°");
        assert!(tightest < fab.min_clearance + 0.05, "{name}: the tightest crossing is near min_clearance: {tightest}");
    }
}

/// The decorative paper keeps `decor_margin` beyond the hinge band on every crease and inside the
/// sheet's free edges.
#[test]
fn issue_16_decorative_paper_keeps_its_margin_on_every_edge() {
    let design = template("uniform-4x3");
    let fab = design.fabrication();
    let spec = design.tessellation();
    let pattern = Tessellation::sheet(spec.rows, spec.columns);
    let (_, decor) = layer_distances(&design);
    for (face, distances) in pattern.panels.iter().zip(&decor) {
        for (k, d) in distances.iter().enumerate() {
            let [a, b] = [face.vertices[k], face.vertices[(k + 1) % 4]];
            let wanted =
                fab.decor_margin + if pattern.crease_between(a, b).is_some() { 0.5 * fab.hinge_width } else { 0.0 };
            assert!(*d >= wanted - ROUND_OFF, "{face:?} edge {k}: {d} < {wanted}");
        }
    }
}

/// `build` writes cover, adhesive and decorative sheets for a sheet: a cover outline and a
/// decorative outline for every panel, each labelled with its panel, and says how many files.
#[test]
fn issue_16_a_sheet_builds_its_covers_adhesive_and_decorative_paper() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sheet-layers");
    let _ = std::fs::remove_dir_all(&dir);
    let path = format!("{}/templates/sheets/uniform-4x3.toml", env!("CARGO_MANIFEST_DIR"));
    let output = Command::new(env!("CARGO_BIN_EXE_morphcut"))
        .args(["build", &path, "--out", dir.to_str().unwrap(), "--format", "svg"])
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(stdout.contains("back from the creases between cells parallel to c1"), "{stdout}");
    // The last line counts what the folder holds, the manifest with it, as a cell's build does.
    let written = std::fs::read_dir(&dir).unwrap().count();
    let last = format!("wrote {written} files to {}\n", dir.display());
    assert!(stdout.ends_with(&last), "ends with {last:?}: {stdout}");
    let design = template("uniform-4x3");
    let spec = design.tessellation();
    let panels = 4 * spec.rows * spec.columns;
    let count = |material: &str| {
        let mut outlines = 0;
        let mut texts = String::new();
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            let file = path.file_name().unwrap().to_string_lossy().to_string();
            if file.starts_with(&format!("uniform-4x3-{material}-")) && file.ends_with(".svg") {
                let sheet = svg::read(&std::fs::read_to_string(&path).unwrap());
                // Every outline but the reference rectangle.
                outlines += sheet.layers["CUT"].polygons.len() - 1;
                for layer in sheet.layers.values() {
                    for text in &layer.texts {
                        texts += &text.text;
                        texts.push(' ');
                    }
                }
            }
        }
        (outlines, texts)
    };
    let (covers, cover_text) = count("cover");
    let (decor, decor_text) = count("decorative");
    let (adhesive, _) = count("adhesive");
    assert_eq!(covers, panels, "a cover per panel");
    assert_eq!(decor, panels, "a decorative paper per panel");
    assert!(adhesive >= 2 * panels, "adhesive for every cover and paper, and the tabs: {adhesive}");
    for row in 1..=spec.rows {
        for column in 1..=spec.columns {
            let cell = format!("R{row}C{column}");
            assert!(cover_text.contains(&cell) && decor_text.contains(&cell), "{cell} labelled on its layers");
        }
    }
}

/// The large-panel design's anchor holes sit where its cell's covers keep exactly `min_web`
/// from them; the covers at a 4 x 3 sheet's two edges (the B panels of row 1, the A panels of
/// row 4), cut as the cell's, hold them with that web. Round-off once took the web for less and
/// cut the corners of the six A covers.
#[test]
fn a_cover_that_keeps_exactly_min_web_holds_its_anchor_hole() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/templates/large-panels.toml")).unwrap();
    let design =
        Design::from_toml(&format!("{text}\n[tessellation]\nrows = 4\ncolumns = 3\n"), "large-panels").unwrap();
    let fab = design.fabrication();
    let base = sheet_base(&design).unwrap();
    let layers =
        sheet_layers(&MorphCell::of(design.pattern()), &Tessellation::sheet(4, 3), fab, &base.anchors).unwrap();
    assert!(layers.notes.iter().all(|note| !note.contains("far corner cut off")), "{:?}", layers.notes);
    let holding: Vec<&Piece> =
        layers.pieces.iter().filter(|piece| piece.material == Material::Cover && !piece.holes.is_empty()).collect();
    let names: Vec<&str> = holding.iter().map(|piece| piece.name.as_str()).collect();
    assert_eq!(holding.len(), 12, "{names:?}");
    for column in 1..=3 {
        for panel in ["A1", "A2"] {
            let name = format!("cover R4C{column} {panel} outer");
            assert!(names.contains(&name.as_str()), "{name} holds its hole: {names:?}");
        }
    }
    for piece in holding {
        let hole = &piece.holes[0];
        let n = piece.outline.len();
        let web = (0..n)
            .map(|k| {
                morphcut::layers::polygon::point_segment(&hole.center, &piece.outline[k], &piece.outline[(k + 1) % n])
            })
            .fold(f64::INFINITY, f64::min)
            - hole.radius;
        assert!(web >= fab.min_web - ROUND_OFF, "{}: a web of {web} mm", piece.name);
    }
}
