//! How well sheets unfold into base pieces, and what cutting them costs.
//!
//! `cargo run --release --example sheet_nets` unfolds the sheet templates and square sheets of
//! the uniform template's cell (2 × 2 up to 12 × 12, the most rows a sheet may have) onto the
//! default 300 × 200 mm laser sheets, and writes `docs/sheet-nets.md`: per sheet the base
//! pieces against the area bound, the seams (and those without room for a tab), the laser sheets
//! and the material used, and the compute time of the base layer and its layout (the median of
//! five runs); for every layer, the laser sheets the layout takes (shelves, or the base nested by
//! outlines) against the best of binpack2d's five MaxRects rules on the pieces' tightest boxes;
//! and `docs/sheet-net.svg`, the uniform template's first base sheet.

use binpack2d::BinPacker;
use binpack2d::binpack::maxrects::{Heuristic, pack_bins};
use binpack2d::dimension::Dimension;
use morphcut::design::Design;
use morphcut::export::write_svg;
use morphcut::layers::polygon::{P2, bounds, rotate};
use morphcut::layers::{Material, Piece, REFERENCE_SIZE, Sheet, layout, sheet_base, sheet_layers};
use morphcut::pattern::{MorphCell, Tessellation};
use std::fmt::Write as _;
use std::time::Instant;

/// Runs timed per sheet; the median is reported.
const RUNS: usize = 5;
/// The square sheets, beside the templates.
const SQUARES: [usize; 5] = [2, 4, 8, 10, 12];
/// binpack2d packs integers: boxes in these units of mm, rounded up.
const PACK_UNITS_PER_MM: f64 = 100.0;
/// Height of the reference rectangle's label on every sheet (mm), as the layout keeps it.
const REFERENCE_LABEL: f64 = 3.0;
/// Turns tried for a piece's tightest box: every degree of a half turn.
const BOX_TURNS: usize = 180;

/// The smallest box of `outline` over [`BOX_TURNS`] turns of a half turn and a quarter turn more
/// (mm) that fits an area of `width` by `height`.
fn tightest_box(outline: &[P2], width: f64, height: f64) -> [f64; 2] {
    (0..BOX_TURNS)
        .map(|k| {
            let (lo, hi) = bounds(rotate(outline, k as f64 * std::f64::consts::PI / BOX_TURNS as f64));
            [hi.x - lo.x, hi.y - lo.y]
        })
        .flat_map(|[w, h]| [[w, h], [h, w]])
        .filter(|&[w, h]| w <= width && h <= height)
        .min_by(|a, b| (a[0] * a[1]).total_cmp(&(b[0] * b[1])))
        .expect("the piece fits the area as it was laid out")
}

/// The fewest sheets of binpack2d's MaxRects rules for the tightest boxes of the pieces on
/// `sheets` of `material`, each box with the spacing on its right and top, in the area the
/// layout uses.
fn max_rects_sheets(sheets: &[Sheet], material: Material, design: &Design) -> usize {
    let fab = design.fabrication();
    let units = |mm: f64| (mm * PACK_UNITS_PER_MM).ceil() as i32;
    let width = fab.sheet[0] - fab.spacing;
    let height = fab.sheet[1] - REFERENCE_SIZE[1] - REFERENCE_LABEL - 2.0 * fab.spacing;
    let boxes: Vec<Dimension> = sheets
        .iter()
        .filter(|s| s.material == material)
        .flat_map(|s| &s.pieces)
        .enumerate()
        .map(|(k, piece)| {
            // One unit less, for the rounding up.
            let room = |side: f64| side - fab.spacing - 1.0 / PACK_UNITS_PER_MM;
            let [w, h] = tightest_box(&piece.outline, room(width), room(height));
            Dimension::with_id(k as isize, units(w + fab.spacing), units(h + fab.spacing), 0)
        })
        .collect();
    [
        Heuristic::BestShortSideFit,
        Heuristic::BestLongSideFit,
        Heuristic::BestAreaFit,
        Heuristic::BottomLeftRule,
        Heuristic::ContactPointRule,
    ]
    .into_iter()
    .map(|rule| {
        let bins = pack_bins(&boxes, units(width), units(height), rule, true).expect("every box fits a sheet");
        assert_eq!(bins.iter().map(|b| b.len()).sum::<usize>(), boxes.len(), "every box placed");
        bins.len()
    })
    .min()
    .unwrap_or(0)
}

fn template(name: &str) -> String {
    let path = format!("{}/templates/sheets/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(path).expect("the template")
}

/// The uniform template with `rows` × `columns` cells.
fn square(rows: usize) -> Design {
    let text: String = template("uniform-4x3")
        .lines()
        .map(|line| match line.split_whitespace().next() {
            Some("rows") => format!("rows = {rows}"),
            Some("columns") => format!("columns = {rows}"),
            Some("name") => format!("name = \"uniform-{rows}x{rows}\""),
            _ => line.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\n");
    Design::from_toml(&text, "square").expect("a valid sheet")
}

fn main() {
    let mut designs: Vec<(String, Design)> = ["uniform-4x3", "programmed-4x3"]
        .into_iter()
        .map(|name| (name.to_string(), Design::from_toml(&template(name), name).expect("a valid template")))
        .collect();
    designs.extend(SQUARES.iter().map(|&n| (format!("uniform {n} x {n}"), square(n))));
    let mut table = String::from(
        "| sheet | panels | base pieces | fewest possible (area bound) | seams | seams without a tab | laser sheets | material used | compute (ms) |\n\
         |---|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    let mut packing = String::from(
        "| sheet | layer | pieces | laser sheets | laser sheets (MaxRects on the tightest boxes, best of 5 rules) | material used |\n\
         |---|---|---:|---:|---:|---:|\n",
    );
    // Each sheet's base sheets against MaxRects'.
    let mut against_max_rects: Vec<(String, std::cmp::Ordering)> = Vec::new();
    for (name, design) in &designs {
        let mut times = Vec::new();
        let mut result = None;
        for _ in 0..RUNS {
            let start = Instant::now();
            let base = sheet_base(design).expect("the sheet unfolds");
            let sheets = layout(&base.pieces, design.fabrication()).expect("the pieces fit the sheets");
            times.push(start.elapsed().as_secs_f64() * 1e3);
            result = Some((base, sheets));
        }
        times.sort_by(f64::total_cmp);
        let (base, sheets) = result.expect("at least one run");
        let base_sheets: Vec<_> = sheets.iter().filter(|s| s.material == Material::Base).collect();
        let piece_area: f64 = base_sheets.iter().flat_map(|s| &s.pieces).map(Piece::area).sum();
        let sheet_area: f64 = base_sheets.iter().map(|s| s.size[0] * s.size[1]).sum();
        let panels: usize = base.net.pieces.iter().map(|p| p.panels.len()).sum();
        let untabbed = base.net.seams.iter().filter(|s| s.tab_shape.is_none()).count();
        writeln!(
            table,
            "| {name} | {panels} | {} | {} | {} | {untabbed} | {} | {:.0} % | {:.1} |",
            base.net.pieces.len(),
            base.bounds.pieces,
            base.net.seams.len(),
            base_sheets.len(),
            100.0 * piece_area / sheet_area,
            times[RUNS / 2]
        )
        .expect("writing to a string");
        // Every layer, laid out as `build` lays it out.
        let cell = MorphCell::of(design.pattern());
        let spec = design.tessellation();
        let pattern = Tessellation::sheet(spec.rows, spec.columns);
        let layers = sheet_layers(&cell, &pattern, design.fabrication(), &base.anchors).expect("the layers are cut");
        let every: Vec<Piece> = base.pieces.iter().chain(&layers.pieces).cloned().collect();
        let all_sheets = layout(&every, design.fabrication()).expect("every piece fits a sheet");
        for material in Material::ALL {
            let on: Vec<&Sheet> = all_sheets.iter().filter(|s| s.material == material).collect();
            let area: f64 = on.iter().flat_map(|s| &s.pieces).map(Piece::area).sum();
            let used: f64 = on.iter().map(|s| s.size[0] * s.size[1]).sum();
            let max_rects = max_rects_sheets(&all_sheets, material, design);
            writeln!(
                packing,
                "| {name} | {} | {} | {} | {max_rects} | {:.0} % |",
                material.key(),
                on.iter().map(|s| s.pieces.len()).sum::<usize>(),
                on.len(),
                100.0 * area / used
            )
            .expect("writing to a string");
            if material == Material::Base {
                against_max_rects.push((name.clone(), on.len().cmp(&max_rects)));
            }
        }
        if name == "uniform-4x3" {
            let svg = write_svg(base_sheets[0]);
            std::fs::write(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/sheet-net.svg"), svg).expect("docs/ is writable");
        }
    }
    let listed = |order: std::cmp::Ordering| {
        let names: Vec<&str> =
            against_max_rects.iter().filter(|(_, o)| *o == order).map(|(name, _)| name.as_str()).collect();
        if names.is_empty() { "none".to_string() } else { names.join(", ") }
    };
    let (fewer, as_many, more) =
        (listed(std::cmp::Ordering::Less), listed(std::cmp::Ordering::Equal), listed(std::cmp::Ordering::Greater));
    let doc = format!(
        "# Sheets unfolded into base pieces\n\n\
         Written by `cargo run --release --example sheet_nets` (release build, this machine, the median of {RUNS} runs \
         of the base layer and its layout). The default fabrication: 300 x 200 mm laser sheets, 3 mm spacing, 6 mm tabs.\n\n\
         {table}\n\
         The area bound is the panels' total area over one laser sheet's usable area: no net can have fewer pieces. It is \
         weak (every piece must also fit a sheet whole), so the pieces above are an upper bound on how far from the best \
         the greedy lands, not a measured gap. Material used is the base pieces' area over the base sheets' area.\n\n\
         ## Packing every layer\n\n\
         The layout packs each piece's box (turned to its tightest, then flat) in shelves. A sheet's base pieces are \
         strips and L shapes with tabs, whose boxes are mostly empty: where it takes fewer sheets, they are nested by \
         their outlines instead (`src/layers/nesting.rs`), largest first, each at 48 turns (24 from its tightest box \
         and 24 from the way it was drawn, 15 degrees apart), at the highest and then leftmost place on a 1 mm grid of \
         the first sheet where it keeps the spacing from every piece there. A rectangle bin-packing crate (binpack2d's \
         MaxRects, its five placement rules, on the pieces' tightest boxes in the same area) is the comparison: a strong \
         packing of the same boxes.\n\n\
         {packing}\n\
         On the base, nesting takes fewer sheets than MaxRects packs the tightest boxes into on {fewer}, as \
         many on {as_many}, and more on {more}. Each sheet cuts the net that costs least, a laser sheet counted as \
         `fabrication.seams_per_sheet` seams, 10 by default (`src/layers/sheet_base.rs`). On the other layers, \
         covers, decorative paper and adhesive cut to the panels, MaxRects saves at most a sheet of adhesive on the \
         largest sheet, so they keep their shelves and the layout no packing crate. Of the Rust crates for nesting, \
         jagua-rs is a collision-detection engine that leaves the optimiser to its user, and u-nesting a 0.x crate of \
         many recent releases; morphcut nests on its own grid.\n\n\
         The uniform template's first base sheet (`docs/sheet-net.svg`):\n\n![Base sheet 1 of uniform-4x3](sheet-net.svg)\n"
    );
    std::fs::write(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/sheet-nets.md"), doc).expect("docs/ is writable");
    print!("{table}");
}
