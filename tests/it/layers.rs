//! Geometric invariants of the fabrication pieces and their sheet layout.

use morphcut::design::Design;
use morphcut::layers::polygon::{bounds, convex_overlap, inside_convex, signed_area};
use morphcut::layers::{LABEL_GAP, Material, fabricate, layout};
use morphcut::pattern::MorphCell;

/// Agreement of measured lengths (mm).
const LENGTH_TOL: f64 = 1e-9;

fn design(fabrication: &str) -> Design {
    let text =
        format!("[pattern]\nalpha = 60\nbeta = 45\na = 60\nc = 50\nrest_psi = 60\n[fabrication]\n{fabrication}\n");
    Design::from_toml(&text, "big").expect("valid")
}

#[test]
fn covers_are_the_scaled_panels_inside_them_when_the_panels_are_large() {
    let design = design("");
    let fabrication = fabricate(&design).unwrap();
    assert!(fabrication.warnings.iter().all(|w| !w.contains("trimmed")), "{:?}", fabrication.warnings);
    let covers: Vec<_> = fabrication.pieces.iter().filter(|p| p.material == Material::Cover).collect();
    assert_eq!(covers.len(), 4);
    let cell = MorphCell::of(design.pattern());
    for cover in covers {
        let sides: Vec<f64> = (0..4).map(|i| (cover.outline[(i + 1) % 4] - cover.outline[i]).norm()).collect();
        let (long, short) = if cover.name.contains('A') { (cell.a(), cell.c()) } else { (cell.c(), cell.b()) };
        let expected = [0.925 * long.max(short), 0.925 * long.min(short)];
        let (max, min) = (sides.iter().cloned().fold(0.0, f64::max), sides.iter().cloned().fold(f64::MAX, f64::min));
        assert!(
            (max - expected[0]).abs() < LENGTH_TOL && (min - expected[1]).abs() < LENGTH_TOL,
            "{}: {sides:?}",
            cover.name
        );
    }
}

#[test]
fn small_panels_get_covers_trimmed_clear_of_the_hinges_with_a_note() {
    let design = Design::default_design();
    let fabrication = fabricate(&design).unwrap();
    assert!(fabrication.warnings.iter().any(|w| w.contains("trimmed") && w.contains("mm")));
    let base = &fabrication.pieces[0];
    for cover in fabrication.pieces.iter().filter(|p| p.material == Material::Cover) {
        // Covers are cut mirrored, for the outer face; unmirror to lay them on the base.
        let on_base: Vec<_> = cover.outline.iter().rev().map(|p| nalgebra::Point2::new(-p.x, p.y)).collect();
        for band in &base.engraved {
            assert!(!convex_overlap(&on_base, band, 1e-9), "{} overlaps a hinge band", cover.name);
        }
    }
}

#[test]
fn the_tab_forces_two_base_pieces_when_the_fan_leaves_no_room() {
    let text = "[pattern]\nalpha = 89\nbeta = 88\na = 40\nc = 30\nrest_psi = 90\n";
    let design = Design::from_toml(text, "wide").unwrap();
    let fabrication = fabricate(&design).unwrap();
    let bases: Vec<_> = fabrication.pieces.iter().filter(|p| p.name.starts_with("base")).collect();
    assert_eq!(bases.len(), 2, "{:?}", bases.iter().map(|p| &p.name).collect::<Vec<_>>());
    let labels: Vec<&str> = bases.iter().flat_map(|p| p.labels.iter().map(|l| l.text.as_str())).collect();
    for seam in ["S1", "S2"] {
        assert_eq!(labels.iter().filter(|l| **l == seam).count(), 2, "{seam} pairs up: {labels:?}");
    }
}

#[test]
fn sheets_hold_every_piece_without_overlap() {
    for fab in ["sheet = [160, 160]", "sheet = [300, 200]\nkerf = 0.2"] {
        let design = design(fab);
        let fabrication = fabricate(&design).unwrap();
        let sheets = layout(&fabrication.pieces, design.fabrication()).unwrap();
        let placed: usize = sheets.iter().map(|s| s.pieces.len()).sum();
        assert_eq!(placed, fabrication.pieces.len());
        for sheet in &sheets {
            let mut boxes = vec![bounds(sheet.reference.iter().copied())];
            for piece in &sheet.pieces {
                assert_eq!(piece.material, sheet.material);
                let (lo, hi) = bounds(piece.outline.iter().copied());
                assert!(
                    lo.x >= 0.0 && lo.y >= 0.0 && hi.x <= sheet.size[0] && hi.y <= sheet.size[1],
                    "{} off the sheet",
                    piece.name
                );
                for hole in &piece.holes {
                    assert!(hole.radius > 0.0);
                }
                boxes.push((lo, hi));
            }
            for i in 0..boxes.len() {
                for j in i + 1..boxes.len() {
                    let (a, b) = (boxes[i], boxes[j]);
                    let apart = a.1.x <= b.0.x || b.1.x <= a.0.x || a.1.y <= b.0.y || b.1.y <= a.0.y;
                    assert!(apart, "{fab}: boxes {i} and {j} overlap on {:?} sheet {}", sheet.material, sheet.number);
                }
            }
        }
    }
}

#[test]
fn kerf_grows_outlines_by_half_of_it_and_shrinks_holes() {
    let plain = design("");
    let kerfed = design("kerf = 0.2");
    let cut = |d: &Design| {
        let fabrication = fabricate(d).unwrap();
        let sheets = layout(&fabrication.pieces, d.fabrication()).unwrap();
        let pieces: Vec<_> = sheets.iter().flat_map(|s| &s.pieces).cloned().collect();
        (
            pieces.iter().find(|p| p.name.starts_with("cover A1")).unwrap().clone(),
            pieces.iter().find(|p| p.name.starts_with("base")).unwrap().clone(),
        )
    };
    let ((a, base_a), (b, base_b)) = (cut(&plain), cut(&kerfed));
    let perimeter: f64 = (0..4).map(|i| (a.outline[(i + 1) % 4] - a.outline[i]).norm()).sum();
    let grown = signed_area(&b.outline) - signed_area(&a.outline);
    assert!((grown - 0.1 * perimeter).abs() < 0.01 * grown, "area grows by about kerf/2 x perimeter: {grown}");
    assert!((base_a.holes[0].radius - base_b.holes[0].radius - 0.1).abs() < 1e-12);
    let centre = b.outline.iter().fold(nalgebra::Vector2::zeros(), |sum, p| sum + p.coords) / 4.0;
    assert!(inside_convex(&b.outline, &nalgebra::Point2::from(centre), 1.0));
}

#[test]
fn a_piece_larger_than_the_sheet_is_a_clear_error() {
    let design = design("sheet = [110, 40]");
    let fabrication = fabricate(&design).unwrap();
    let err = layout(&fabrication.pieces, design.fabrication()).unwrap_err();
    assert_eq!(err.field, "fabrication.sheet");
    assert!(err.reason.contains("cannot hold piece"), "{err}");
}

#[test]
fn an_anchor_hole_near_a_cover_edge_is_moved_in_with_a_note() {
    // a = 60: the 92.5 % cover's edge lies 1.95 mm in from the panel edge; a 2.4 mm hole 2.5 mm
    // in would cut through it, so it moves to 1.95 + 1.2 + 1.0 (min_web) = 4.15 mm.
    let design = design("");
    let fabrication = fabricate(&design).unwrap();
    let noted: Vec<_> = fabrication.warnings.iter().filter(|w| w.contains("sit 4.15 mm from the far edges")).collect();
    assert_eq!(noted.len(), 1, "{:?}", fabrication.warnings);
    let web = design.fabrication().min_web;
    for piece in fabrication.pieces.iter().filter(|p| !p.name.starts_with("tab")) {
        assert!(!piece.holes.is_empty(), "{}: every layer carries its anchor hole", piece.name);
        for hole in &piece.holes {
            let gap = (0..piece.outline.len())
                .map(|i| {
                    let (a, b) = (piece.outline[i], piece.outline[(i + 1) % piece.outline.len()]);
                    morphcut::layers::polygon::point_segment(&hole.center, &a, &b)
                })
                .fold(f64::INFINITY, f64::min);
            assert!(gap - hole.radius >= web - 1e-9, "{}: web {} around its hole", piece.name, gap - hole.radius);
        }
    }
}

fn tightest_clearance(design: &Design) -> morphcut::layers::HingeClearance {
    let fabrication = fabricate(design).unwrap();
    *morphcut::layers::clearance(&MorphCell::of(design.pattern()), &fabrication, design.fabrication()).tightest()
}

#[test]
fn the_default_covers_clear_every_hinge_from_rest_to_reverted() {
    let tightest = tightest_clearance(&Design::default_design());
    assert!(tightest.clearance > 0.0, "{tightest:?}");
    // The tightest hinge is Y, turned to a right-angle valley in the reverted state.
    assert_eq!(tightest.crease, morphcut::pattern::Crease::Y);
}

#[test]
fn thick_covers_on_small_panels_are_flagged() {
    let text =
        "[pattern]\nalpha = 60\nbeta = 45\na = 25\nc = 20\nrest_psi = 60\n[fabrication]\ncover_thickness = 2.0\n";
    let tightest = tightest_clearance(&Design::from_toml(text, "thick").unwrap());
    assert!(tightest.clearance < 0.0, "2 mm covers collide: {tightest:?}");
}

#[test]
fn clearance_grows_with_the_gap_left_at_the_hinge() {
    let with_width = |width: f64| {
        let text = format!(
            "[pattern]\nalpha = 60\nbeta = 45\na = 25\nc = 20\nrest_psi = 60\n[fabrication]\nhinge_width = {width}\n"
        );
        tightest_clearance(&Design::from_toml(&text, "w").unwrap()).clearance
    };
    assert!(with_width(1.5) < with_width(2.5) && with_width(2.5) < with_width(3.5));
}

/// Width of a character over the cap height that a label box is taken to have: the label
/// fitter's own, generous, estimate (`label_fit.rs`).
const CHARACTER_ASPECT: f64 = 0.8;

/// The box a label's text covers, centred on it (mm): its cap height tall.
fn label_box(label: &morphcut::layers::Label) -> [f64; 4] {
    let half_width = 0.5 * CHARACTER_ASPECT * label.height * label.text.chars().count() as f64;
    let half_height = 0.5 * label.height;
    [label.at.x - half_width, label.at.x + half_width, label.at.y - half_height, label.at.y + half_height]
}

#[test]
fn the_labels_of_a_piece_stand_apart_so_that_none_reads_into_another() {
    let template = |path: &str| {
        let text = std::fs::read_to_string(format!("{}/templates/{path}", env!("CARGO_MANIFEST_DIR"))).unwrap();
        Design::from_toml(&text, path).unwrap()
    };
    let sheet_pieces = |sheet: &Design| {
        let base = morphcut::layers::sheet_base(sheet).unwrap();
        let pattern = morphcut::pattern::Tessellation::sheet(sheet.tessellation().rows, sheet.tessellation().columns);
        let layers = morphcut::layers::sheet_layers(
            &MorphCell::of(sheet.pattern()),
            &pattern,
            sheet.fabrication(),
            &base.anchors,
        )
        .unwrap();
        [base.pieces, layers.pieces].concat()
    };
    let cells = [Design::default_design(), template("large-panels.toml")];
    let sheets = [template("sheets/programmed-4x3.toml"), template("sheets/uniform-4x3.toml")];
    let designs = cells
        .iter()
        .map(|cell| (cell, fabricate(cell).unwrap().pieces))
        .chain(sheets.iter().map(|sheet| (sheet, sheet_pieces(sheet))));
    for (design, pieces) in designs {
        let name = design.name();
        let sheets = layout(&pieces, design.fabrication()).unwrap();
        for piece in sheets.iter().flat_map(|sheet| &sheet.pieces) {
            for (i, a) in piece.labels.iter().enumerate() {
                for b in &piece.labels[i + 1..] {
                    let ([a0, a1, a2, a3], [b0, b1, b2, b3]) = (label_box(a), label_box(b));
                    // Apart by the gap, less round-off, along one axis or the other.
                    let gap = LABEL_GAP - 1e-9;
                    let apart = a1 + gap <= b0 || b1 + gap <= a0 || a3 + gap <= b2 || b3 + gap <= a2;
                    assert!(
                        apart,
                        "{name}: '{}' and '{}' of piece '{}' are not {LABEL_GAP} mm apart",
                        a.text, b.text, piece.name
                    );
                }
            }
        }
    }
}
