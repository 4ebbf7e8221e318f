//! How well sheets unfold into base pieces, and what cutting them costs.
//!
//! `cargo run --release --example sheet_nets` unfolds the sheet templates and square sheets of
//! the uniform template's cell (2 × 2 up to 12 × 12, the most rows a sheet may have) onto the
//! default 300 × 200 mm laser sheets, and writes `docs/sheet-nets.md`: per sheet the base
//! pieces against the area bound, the seams (and those without room for a tab), the laser sheets
//! and the material used, and the compute time of the base layer and its layout (the median of
//! five runs); and `docs/sheet-net.svg`, the uniform template's first base sheet.

use morphcut::design::Design;
use morphcut::export::write_svg;
use morphcut::layers::{Material, Piece, layout, sheet_base};
use std::fmt::Write as _;
use std::time::Instant;

/// Runs timed per sheet; the median is reported.
const RUNS: usize = 5;
/// The square sheets, beside the templates.
const SQUARES: [usize; 5] = [2, 4, 8, 10, 12];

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
        if name == "uniform-4x3" {
            let svg = write_svg(base_sheets[0]);
            std::fs::write(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/sheet-net.svg"), svg).expect("docs/ is writable");
        }
    }
    let doc = format!(
        "# Sheets unfolded into base pieces\n\n\
         Written by `cargo run --release --example sheet_nets` (release build, this machine, the median of {RUNS} runs \
         of the base layer and its layout). The default fabrication: 300 x 200 mm laser sheets, 3 mm spacing, 6 mm tabs.\n\n\
         {table}\n\
         The area bound is the panels' total area over one laser sheet's usable area: no net can have fewer pieces. It is \
         weak (every piece must also fit a sheet whole), so the pieces above are an upper bound on how far from the best \
         the greedy lands, not a measured gap. Material used is the base pieces' area over the base sheets' area.\n\n\
         The uniform template's first base sheet (`docs/sheet-net.svg`):\n\n![Base sheet 1 of uniform-4x3](sheet-net.svg)\n"
    );
    std::fs::write(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/sheet-nets.md"), doc).expect("docs/ is writable");
    print!("{table}");
}
