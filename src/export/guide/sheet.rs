//! The assembly guide of a sheet (`NAME-assembly.pdf`): what the sheet does, what to buy, the
//! cutting, a plan of the sheet with its pieces and seams, the order to join the pieces, the
//! layers, the bands row by row, and the test.

use super::flow::Flow;
use super::plan::Plan;
use super::{Paper, cut_sheets, fmt, stack_layers};
use crate::design::Design;
use crate::export::OutputFile;
use crate::export::pdf_canvas::pdf_bytes;
use crate::layers::{JoinPlan, Material, Piece, Sheet, SheetBands, SheetBase, SheetLayers, join_plan, strands};
use crate::mechanics::{SheetAnalysis, SheetModel};
use crate::pattern::Tessellation;

/// States listed one by one in the guide; beyond, one per energy level.
const SHOWN_STATES: usize = 8;

/// Everything a sheet's guide is made from.
pub struct SheetGuideInput<'a> {
    /// The design.
    pub design: &'a Design,
    /// The sheet's rigid model.
    pub model: &'a SheetModel,
    /// What the design's rigid model says: the stable states and barriers.
    pub analysis: &'a SheetAnalysis,
    /// What the sheet as built says, its strings at the anchor holes and of whole strands: the
    /// states and barriers the maker will find, which the guide tabulates and tests.
    pub as_built: &'a SheetAnalysis,
    /// The sheet's panels and creases.
    pub pattern: &'a Tessellation,
    /// The base pieces and the net they come from.
    pub base: &'a SheetBase,
    /// The covers, decorative paper and their adhesive.
    pub layers: &'a SheetLayers,
    /// The bands, row by row.
    pub bands: &'a SheetBands,
    /// The laser sheets.
    pub sheets: &'a [Sheet],
    /// The files written for them.
    pub files: &'a [OutputFile],
}

/// Renders a sheet's guide as a PDF on `paper`.
pub fn write_sheet_guide(input: &SheetGuideInput, paper: Paper) -> Vec<u8> {
    let mut flow = Flow::new(paper.size());
    let plan = join_plan(&input.base.net);
    summary(&mut flow, input);
    materials(&mut flow, input);
    cut_sheets(&mut flow, "Step 1. Cut the sheets", input.design.fabrication().kerf, &sheet_files(input.files));
    plan_view(&mut flow, input);
    join_steps(&mut flow, input, &plan);
    layer_steps(&mut flow, input);
    band_and_test_steps(&mut flow, input);
    let title = format!("{} assembly guide", input.design.name());
    pdf_bytes(&title, flow.finish(&title).into_iter().map(|page| page.into_page()).collect())
}

/// One row per laser sheet: its files (their common name, the endings in brackets), material,
/// number.
fn sheet_files(files: &[OutputFile]) -> Vec<Vec<String>> {
    let mut rows: Vec<(String, String, usize, Vec<String>)> = Vec::new();
    for file in files {
        let Some(sheet) = file.sheet else { continue };
        let stem = format!("-{}-{sheet}", file.layer);
        let Some(at) = file.name.find(&stem) else { continue };
        let (name, format) = file.name.split_at(at + stem.len());
        match rows.iter_mut().find(|row| row.0 == name) {
            Some(row) => row.3.push(format.to_string()),
            None => rows.push((name.to_string(), file.material.clone(), sheet, vec![format.to_string()])),
        }
    }
    rows.into_iter()
        .map(|(name, material, sheet, formats)| {
            vec![format!("{name} ({})", formats.join(", ")), material, sheet.to_string()]
        })
        .collect()
}

/// Reverted rows, 1-based, as a table cell.
fn rows_text(rows: &[usize]) -> String {
    if rows.is_empty() { "none".into() } else { crate::report::row_numbers(rows) }
}

/// Reverted rows, 1-based, in a sentence: "no row", "row 2", "rows 1, 3", "rows 1-4".
fn rows_phrase(rows: &[usize]) -> String {
    match rows.len() {
        0 => "no row".into(),
        1 => format!("row {}", rows[0] + 1),
        _ => format!("rows {}", rows_text(rows)),
    }
}

fn summary(flow: &mut Flow, input: &SheetGuideInput) {
    let (design, analysis) = (input.design, input.as_built);
    let [rows, columns] = analysis.shape;
    let cell = input.model.cell();
    flow.heading(&format!("Assembly guide: {} ({rows} x {columns} sheet)", design.name()), 40.0);
    flow.paragraph(&format!(
        "This guide turns the cut files morphcut wrote into a sheet of {rows} rows x {columns} columns of Morph \
         origami-string cells: {} parallelogram panels, with an elastic band across each cell's front and rear corners. \
         No vertex of the sheet is flat, so its base is cut as {} pieces, joined again at {} numbered seams with glue \
         tabs. Each row rests expanded or reverted. Read it once through before cutting.",
        input.pattern.panels.len(),
        input.base.net.pieces.len(),
        input.base.net.seams.len()
    ));
    flow.heading("The design", 50.0);
    let table = vec![
        vec![
            "cell".into(),
            format!(
                "alpha = {} deg, beta = {} deg; a = {} mm, b = {} mm, c = {} mm",
                fmt(cell.alpha().to_degrees(), 2),
                fmt(cell.beta().to_degrees(), 2),
                fmt(cell.a(), 3),
                fmt(cell.b(), 3),
                fmt(cell.c(), 3)
            ),
        ],
        vec![
            "sheet".into(),
            format!(
                "{rows} rows along the length, {columns} columns across; W1 at L = {} mm",
                fmt(analysis.branch_length, 2)
            ),
        ],
        vec![
            "covers".into(),
            format!(
                "{} % of each panel, {} mm thick, clear of every crease (see step 4)",
                100.0 * design.fabrication().cover_scale,
                design.fabrication().cover_thickness
            ),
        ],
    ];
    flow.table(&["", "value"], &table, &[30.0, flow.width() - 30.0]);
    flow.heading("What it does", 60.0);
    let (built, designed) = (analysis.states.len(), input.analysis.states.len());
    let designed =
        if built == designed { "as many as designed".to_string() } else { format!("as designed, {designed}") };
    flow.paragraph(&format!(
        "As built, its strings at the anchor holes and of whole strands, the sheet has {built} stable states in the rigid \
         model; {designed}. The table below and the test in step 6 are the sheet's as built. Rows are mode-locked: each \
         row is expanded or reverted, and a row changes branch only where the whole sheet passes W1, every row at \
         psi_max."
    ));
    let barrier = |to: usize| analysis.barriers.iter().find(|b| b.to == to);
    let states: Vec<Vec<String>> = analysis
        .shown_states(SHOWN_STATES)
        .into_iter()
        .map(|k| {
            let state = &analysis.states[k];
            vec![
                (k + 1).to_string(),
                rows_text(&state.reverted_rows),
                fmt(state.length, 2),
                fmt(state.energy, 3),
                barrier(k).map_or("-".into(), |b| fmt(b.forward, 3)),
            ]
        })
        .collect();
    let w = flow.width();
    flow.table(
        &["state", "reverted rows", "L mm", "energy N*mm", "barrier from expanded N*mm"],
        &states,
        &[w * 0.12, w * 0.3, w * 0.16, w * 0.18, w * 0.24],
    );
}

fn materials(flow: &mut Flow, input: &SheetGuideInput) {
    let fab = input.design.fabrication();
    flow.heading("Bill of materials", 60.0);
    let rows: Vec<Vec<String>> = Material::ALL
        .iter()
        .filter_map(|&material| {
            let sheets: Vec<&Sheet> = input.sheets.iter().filter(|s| s.material == material).collect();
            let pieces: Vec<&Piece> = sheets.iter().flat_map(|s| &s.pieces).collect();
            (!sheets.is_empty()).then(|| {
                vec![
                    material.key().into(),
                    material.description().into(),
                    fmt(material.thickness(fab), 2),
                    sheets.len().to_string(),
                    pieces.len().to_string(),
                ]
            })
        })
        .collect();
    let w = flow.width();
    flow.table(&["layer", "material", "mm", "sheets", "pieces"], &rows, &[24.0, w - 24.0 - 48.0, 16.0, 16.0, 16.0]);
    let buy = &input.bands.purchase;
    flow.paragraph(&format!(
        "Bands: {} Mobilon Band {} latex bands ({} mm flat; cut open, each gives {} of {} x {} mm), for the cut list \
         in step 5.",
        buy.bands,
        fmt(buy.flat_length, 0),
        fmt(buy.flat_length, 0),
        strands(buy.strands_per_band),
        fab.band_section[0],
        fab.band_section[1]
    ));
}

/// Step 2: the sheet from above, each piece in its colour, the seams in red with their numbers.
fn plan_view(flow: &mut Flow, input: &SheetGuideInput) {
    let plan = Plan::new(input.model.cell(), input.pattern, &input.base.net, flow.width());
    // The heading, its paragraph and the first drawing on one page.
    flow.heading("Step 2. Find where each piece goes", plan.parts[0].height() + 40.0);
    let mut text = "The sheet at rest, seen from above: the inner face, the face the base sheets show, with the labels. \
                    Each base piece is one colour, numbered as it is on its sheet (base piece N); the red lines are the \
                    seams, with their numbers, and every other line a hinge engraved in a piece. Rows run along the \
                    length (R1 at the left), columns across (C1 at the bottom)."
        .to_string();
    if plan.parts.len() > 1 {
        text += &format!(
            " The plan is in {} parts, each a band of columns; a piece in two parts is numbered in both.",
            plan.parts.len()
        );
    }
    let seams = input.base.net.seams.len();
    let unlabelled = seams - plan.labelled_seams();
    if unlabelled > 0 {
        text += &format!(
            " {unlabelled} of the {seams} seams have no room for their number here: both sides of every seam are \
             labelled on the pieces."
        );
    }
    flow.paragraph(&text);
    for part in &plan.parts {
        flow.drawing(part.height(), |canvas, area| plan.draw(canvas, area, part));
    }
}

/// Step 3: each piece's own seams, then the pieces one at a time.
fn join_steps(flow: &mut Flow, input: &SheetGuideInput, plan: &JoinPlan) {
    flow.heading("Step 3. Fold the pieces and join them", 80.0);
    flow.paragraph(
        "Fold every engraved hinge gently both ways first. Each seam is glued as on a single cell: put the tab adhesive on \
         the tab's inner face (the labelled face), fold the tab under, and press it to the outer face of the edge with the \
         same label, so that the panels meet at the seam's crease with the tab's hinge as the fold. Some seams join a \
         piece to itself: close those first, then add the pieces in the order of the table, each along every seam listed.",
    );
    let mut rows: Vec<Vec<String>> = Vec::new();
    for (piece, seams) in plan.own_seams.iter().enumerate().filter(|(_, s)| !s.is_empty()) {
        rows.push(vec!["close".into(), format!("base piece {}", piece + 1), "itself".into(), seam_list(seams)]);
    }
    for (k, step) in plan.steps.iter().enumerate() {
        let onto = if step.onto.is_empty() {
            "start here".into()
        } else {
            step.onto.iter().map(|p| (p + 1).to_string()).collect::<Vec<_>>().join(", ")
        };
        rows.push(vec![(k + 1).to_string(), format!("base piece {}", step.piece + 1), onto, seam_list(&step.seams)]);
    }
    let w = flow.width();
    flow.table(&["step", "add", "to pieces", "glue seams"], &rows, &[w * 0.1, w * 0.2, w * 0.15, w * 0.55]);
    for seam in input.base.net.seams.iter().filter(|s| s.tab_shape.is_none()) {
        flow.paragraph(&format!(
            "Seam S{} has no tab: join it with a strip of paper glued across it on the outer face.",
            seam.number
        ));
    }
}

fn seam_list(seams: &[usize]) -> String {
    seams.iter().map(|n| format!("S{n}")).collect::<Vec<_>>().join(" ")
}

/// Step 4: the covers and papers, each on its panel.
fn layer_steps(flow: &mut Flow, input: &SheetGuideInput) {
    stack_layers(flow, "Step 4. Put the covers and the decorative paper on");
    let fab = input.design.fabrication();
    let mut text = "Every panel has one cover and one decorative paper, labelled with its row, column and panel (R2C3 A1 \
                    is row 2, column 3, panel A1), as the base is. Covers go on the outer face and are cut mirrored: lay \
                    each label up on the outer face. The decorative paper goes on the inner face, printed side up."
        .to_string();
    let set: Vec<String> = input
        .layers
        .standoffs
        .iter()
        .filter(|s| s.set_by_clearance)
        .map(|s| {
            let place = if s.within { "the cells' own" } else { "the creases between cells parallel to" };
            format!("{} mm from {place} {} creases", fmt(s.standoff, 2), s.crease.name())
        })
        .collect();
    if !set.is_empty() {
        text += &format!(
            " Across some creases the covers' face closes: the covers stand back from them so that they keep {} mm apart \
             all the way to the reverted state ({}). Keep each cover as far from its panel's edges as its cut shows.",
            fab.min_clearance,
            set.join("; ")
        );
    }
    flow.paragraph(&text);
}

/// Steps 5 and 6: the bands row by row, then the test.
fn band_and_test_steps(flow: &mut Flow, input: &SheetGuideInput) {
    flow.heading("Step 5. Fit the bands, row by row", 60.0);
    let bands = input.bands;
    flow.paragraph(&format!(
        "With the sheet at rest (unpressed), tie each cell's front string between the holes of its A1 and A2 panels and \
         its rear string between B1 and B2: mark the rest length on the strand unstretched and knot it at the marks. The \
         cut length adds {} mm at each end for the knot. The last column says how each string sits as tied, the sheet \
         still at rest: a string shorter than its holes' spacing is stretched and then draws the sheet in, a longer one \
         hangs slack until the sheet is pressed.",
        fmt(bands.tie_allowance, 1)
    ));
    let rows: Vec<Vec<String>> = bands
        .rows
        .iter()
        .map(|b| {
            vec![
                (b.row + 1).to_string(),
                b.position.name().into(),
                b.strings.to_string(),
                b.strands.to_string(),
                fmt(b.rest_length, 2),
                fmt(b.cut_length, 2),
                fmt(b.hole_spacing, 2),
                b.fit().to_string(),
            ]
        })
        .collect();
    let w = flow.width();
    flow.table(
        &["row", "string", "how many", "strands", "rest length mm", "cut length mm", "holes at rest mm", "as tied"],
        &rows,
        &[w * 0.06, w * 0.09, w * 0.11, w * 0.09, w * 0.14, w * 0.14, w * 0.16, w * 0.21],
    );
    flow.heading("Step 6. Test the rows", 60.0);
    let analysis = input.as_built;
    let mut text = format!(
        "Squeeze the sheet along its length. The rows stay expanded until the sheet is pressed through W1 (L = {} mm, \
         every row at psi_max); there the rows choose their branch.",
        fmt(analysis.branch_length, 2)
    );
    if let Some(first) = analysis.first_reached {
        let state = &analysis.states[first];
        let barrier = analysis.barriers.iter().find(|b| b.to == first);
        text += &format!(
            " Over the lowest barrier ({} N*mm) it reaches state {}, {} reverted, at L = {} mm.",
            barrier.map_or("-".into(), |b| fmt(b.forward, 3)),
            first + 1,
            rows_phrase(&state.reverted_rows),
            fmt(state.length, 2)
        );
    }
    if let Some(least) = analysis.least_energy {
        let patterns = &analysis.loading[least].patterns;
        let shown: Vec<String> = patterns.iter().take(4).map(|p| rows_phrase(p)).collect();
        text += &if patterns.iter().any(|p| p.is_empty()) {
            " Pressed further past W1, the pattern of least energy keeps every row expanded.".to_string()
        } else {
            format!(
                " Pressed further past W1, the pattern of least energy reverts {}{}.",
                shown.join("; or "),
                if patterns.len() > shown.len() { " (or another pattern of its class)" } else { "" }
            )
        };
    }
    text += " Release it: every stable state in the table of 'What it does' stays put.";
    flow.paragraph(&text);
}
