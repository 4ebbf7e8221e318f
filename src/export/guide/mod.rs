//! The assembly guide (`NAME-assembly.pdf`): what to expect of the cell, what to buy, and how to
//! put it together, step by step, with drawings made from the model and the cut files.

pub(crate) mod drawing;
mod flow;
mod plan;
mod sheet;

pub use sheet::{SheetGuideInput, write_sheet_guide};

use crate::design::Design;
use crate::export::Operation;
use crate::export::OutputFile;
use crate::export::chart::{ChartStyle, draw_line_chart};
use crate::export::landscape_plot::landscape_charts;
use crate::export::pdf_backend::draw_on_page;
use crate::export::pdf_canvas::pdf_bytes;
use crate::layers::AsBuilt;
use crate::layers::polygon::P2;
use crate::layers::{BandFit, Material, Sheet, strands};
use crate::mechanics::{EnergyModel, Stability, is_peak_force};
use crate::report::{CheckReport, decimals_to_tell_apart};
use crate::units::rad_to_deg;
use drawing::{draw_cell, draw_layer_stack, draw_pieces};
use flow::{Area, Flow};

/// The paper size the guide is printed on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Paper {
    /// ISO A4, 210 x 297 mm.
    #[default]
    A4,
    /// US Letter, 8.5 x 11 in.
    Letter,
}

impl Paper {
    /// Short name, for file names.
    pub fn key(self) -> &'static str {
        match self {
            Paper::A4 => "a4",
            Paper::Letter => "letter",
        }
    }

    /// Width and height (mm).
    pub fn size(self) -> [f64; 2] {
        match self {
            Paper::A4 => [210.0, 297.0],
            Paper::Letter => [215.9, 279.4],
        }
    }
}

/// Everything the guide is made from.
pub struct GuideInput<'a> {
    /// The design.
    pub design: &'a Design,
    /// What `check` says about it.
    pub report: &'a CheckReport,
    /// The paper's model, for the energy curves and the 3D views.
    pub model: &'a EnergyModel,
    /// Its stability analysis.
    pub stability: &'a Stability,
    /// The cell as built: pieces, bill of materials, anchors.
    pub built: &'a AsBuilt,
    /// The sheets to cut.
    pub sheets: &'a [Sheet],
    /// The files written for them.
    pub files: &'a [OutputFile],
}

fn fmt(value: f64, decimals: usize) -> String {
    format!("{value:.decimals$}")
}

/// Renders the guide as a PDF on `paper`.
pub fn write_guide(input: &GuideInput, paper: Paper) -> Vec<u8> {
    let mut flow = Flow::new(paper.size());
    summary(&mut flow, input);
    landscape(&mut flow, input);
    materials(&mut flow, input);
    steps_cut_and_stack(&mut flow, input);
    steps_seam_and_layers(&mut flow, input);
    steps_bands_and_test(&mut flow, input);
    assembled(&mut flow, input);
    let title = format!("{} assembly guide", input.design.name());
    pdf_bytes(&title, flow.finish(&title).into_iter().map(|page| page.into_page()).collect())
}

fn summary(flow: &mut Flow, input: &GuideInput) {
    let (design, report) = (input.design, input.report);
    let g = &report.geometry;
    flow.heading(&format!("Assembly guide: {}", design.name()), 40.0);
    flow.paragraph(
        "This guide turns the cut files morphcut wrote into a snapping Morph origami-string cell: four parallelogram panels \
         around one vertex, closed at a glued seam, with elastic bands across the front and rear corners. Read it once \
         through before cutting.",
    );
    flow.heading("The design", 60.0);
    let s = &report.strings;
    let rows = vec![
        vec!["sector angles".into(), format!("alpha = {} deg, beta = {} deg", fmt(g.alpha_deg, 2), fmt(g.beta_deg, 2))],
        vec![
            "crease lengths".into(),
            format!("a = {} mm, b = {} mm, c = {} mm", fmt(g.a, 3), fmt(g.b, 3), fmt(g.c, 3)),
        ],
        vec![
            "rest state".into(),
            format!("psi = {} deg, W0 = {} mm, L0 = {} mm", fmt(g.rest_psi_deg, 2), fmt(g.W0, 3), fmt(g.L0, 3)),
        ],
        vec![
            "reverted state".into(),
            format!(
                "W2 = {} mm, L2 = {} mm (psi_max = {} deg at L1 = {} mm)",
                fmt(g.W2, 3),
                fmt(g.L2, 3),
                fmt(g.psi_max_deg, 1),
                fmt(g.L1, 3)
            ),
        ],
        vec![
            "hinges".into(),
            format!("K_f = {} N*mm/(mm*rad), bands {} mm wide", fmt(g.k_f, 5), design.fabrication().hinge_width),
        ],
        vec![
            "strings".into(),
            format!(
                "E_s = {} MPa, Ogden [{}, {}], A_s = {} mm^2, W_s = {} mm",
                s.modulus,
                s.ogden[0],
                s.ogden[1],
                s.area,
                fmt(s.rest_length, 3)
            ),
        ],
        vec![
            "covers".into(),
            format!(
                "{} % of each panel, {} mm thick",
                100.0 * design.fabrication().cover_scale,
                design.fabrication().cover_thickness
            ),
        ],
    ];
    flow.table(&["", "value"], &rows, &[40.0, flow.width() - 40.0]);

    flow.heading("Will it snap?", 60.0);
    flow.paragraph(&format!("Verdict: {}.", report.verdict));
    // A peak is a force the cell turns to, not a zero's round-off at rest.
    let peak = |force: f64, length: f64| {
        if is_peak_force(force) { format!("{} at L = {}", fmt(force, 3), fmt(length, 2)) } else { "none".to_string() }
    };
    let landscape_rows = |landscape: &crate::report::LandscapeReport| -> Vec<String> {
        let barrier = landscape.barrier.as_ref();
        vec![
            barrier.map_or("none".into(), |b| format!("{} / {}", fmt(b.forward, 3), fmt(b.reverse, 3))),
            peak(-landscape.force.min.value, landscape.force.min.L),
            peak(landscape.force.max.value, landscape.force.max.L),
        ]
    };
    let ideal = landscape_rows(&report.landscape);
    let built = input.report.as_built.as_ref().map(|b| landscape_rows(&b.landscape)).unwrap_or_default();
    let names = ["barrier forward / reverse (N*mm)", "peak push from rest (N)", "peak pull back (N)"];
    let rows: Vec<Vec<String>> = names
        .iter()
        .enumerate()
        .map(|(k, name)| vec![name.to_string(), ideal[k].clone(), built.get(k).cloned().unwrap_or_default()])
        .collect();
    let third = (flow.width() - 62.0) / 2.0;
    flow.table(&["", "paper's model", "as built"], &rows, &[62.0, third, third]);
    let l = &report.limits;
    // A limit prints to three decimals, or as many more as tell it from the design's value.
    let decimals = |v: Option<f64>, design: f64| v.map_or(3, |v| decimals_to_tell_apart(design, v, 3));
    let limit = |v: Option<f64>, decimals: usize, unit: &str| {
        v.map_or("none found".to_string(), |v| format!("{} {unit}", fmt(v, decimals)))
    };
    let length_decimals = decimals(l.max_string_rest_length, s.rest_length);
    let softest = match l.min_string_modulus {
        Some(0.0) => "any stiffness snaps it, the creases alone holding both states".to_string(),
        min => format!("the softest is E_s = {}", limit(min, decimals(min, s.modulus), "MPa")),
    };
    flow.paragraph(&format!(
        "Limits: the longest band that still snaps is W_s = {} (this design {} mm); {softest} (this design {} MPa). \
         'As built' ties the bands at the anchor holes and uses whole strands; that is the cell you will make.",
        limit(l.max_string_rest_length, length_decimals, "mm"),
        fmt(s.rest_length, length_decimals),
        s.modulus
    ));
    if let Some(b) = &report.as_built {
        let c = &b.clearance;
        let mut text = format!(
            "Clearance: from rest to reverted, the covers come within {} mm of each other, across crease {} at L = {} mm.",
            fmt(c.min, 3),
            c.crease,
            fmt(c.L, 2)
        );
        if let Some(warning) = &c.warning {
            text += &format!(" WARNING: {warning}.");
        }
        flow.paragraph(&text);
    }
}

fn landscape(flow: &mut Flow, input: &GuideInput) {
    flow.heading("The energy landscape", 180.0);
    flow.paragraph(
        "Energy stored in the cell (top) and the force along its length (bottom) as it is pushed from the rest state \
         (right, long) through psi_max to the reverted state (left, short); the paper's rigid model. The cell rests in \
         the wells; pushing it over the barrier makes it snap.",
    );
    // The same charts as `morphcut plot` draws, on the page.
    let [energy, force, _] = landscape_charts(input.model, input.stability);
    for (chart, height) in [(energy, 95.0), (force, 75.0)] {
        flow.drawing(height, |canvas, area| {
            // A chart the drawing code cannot lay out is left blank rather than failing the guide.
            let _ = draw_on_page(canvas, P2::new(area.x, area.y), (area.w, area.h), |root| {
                draw_line_chart(root, &chart, &ChartStyle::PAGE)
            });
        });
    }
}

fn materials(flow: &mut Flow, input: &GuideInput) {
    let bom = &input.built.bom;
    flow.heading("Bill of materials", 60.0);
    let rows: Vec<Vec<String>> = bom
        .materials
        .iter()
        .map(|m| {
            vec![
                m.material.key().into(),
                m.material.description().into(),
                fmt(m.thickness, 2),
                m.pieces.to_string(),
                fmt(m.area, 0),
            ]
        })
        .collect();
    let w = flow.width();
    flow.table(
        &["layer", "material", "mm", "pieces", "area mm^2"],
        &rows,
        &[24.0, w - 24.0 - 16.0 - 16.0 - 24.0, 16.0, 16.0, 24.0],
    );
    flow.heading("Band cut list", 40.0);
    let rows: Vec<Vec<String>> = bom
        .bands
        .iter()
        .map(|b| {
            vec![
                b.position.name().into(),
                b.strands.to_string(),
                fmt(b.strand_area, 2),
                fmt(b.rest_length, 2),
                fmt(b.cut_length, 2),
            ]
        })
        .collect();
    flow.table(&["string", "strands", "mm^2 each", "rest length mm", "cut length mm"], &rows, &[w / 5.0; 5]);
    let buy = &bom.purchase;
    flow.paragraph(&format!(
        "Each strand is a piece of latex band ({} x {} mm section). The rest length is measured between the anchor holes \
         with the cell at rest; the cut length adds {} mm at each end for the knot. Buy {} Mobilon Band {} bands ({} mm \
         flat): cut open, each gives {}. The anchor holes are {} mm across, wide enough for a string's strands \
         stacked flat.",
        input.design.fabrication().band_section[0],
        input.design.fabrication().band_section[1],
        bom.tie_allowance,
        buy.bands,
        fmt(buy.flat_length, 0),
        fmt(buy.flat_length, 0),
        strands(buy.strands_per_band),
        fmt(2.0 * input.built.fabrication.anchors.radius, 1)
    ));
}

/// Steps 1 and 2: cut the sheets in the files' order, then stack the layers.
fn steps_cut_and_stack(flow: &mut Flow, input: &GuideInput) {
    let rows: Vec<Vec<String>> = input
        .files
        .iter()
        .filter(|f| f.sheet.is_some() && f.format != "pdf")
        .map(|f| vec![f.name.clone(), f.material.clone(), f.sheet.map(|n| n.to_string()).unwrap_or_default()])
        .collect();
    cut_sheets(flow, "Step 1. Cut the sheets", input.design.fabrication().kerf, &rows);
    stack_layers(flow, "Step 2. Peel and stack the layers");
}

/// The step that stacks each panel's layers: what goes on which face, and how to peel.
fn stack_layers(flow: &mut Flow, heading: &str) {
    flow.heading(heading, 70.0);
    flow.paragraph(
        "Each panel is a sandwich. On the outer face: the plastic cover on its adhesive sheet. On the inner face (the face \
         the base sheet shows, with the labels): the decorative paper on its adhesive sheet. Peel one liner of an adhesive \
         piece, press it onto its cover or paper, then peel the second liner when you place it on the base. Keep every \
         layer clear of the engraved hinge bands, or the hinges cannot fold.",
    );
    flow.drawing(45.0, draw_layer_stack);
}

/// The step that cuts every sheet: the files (`rows` of file, material, sheet), and the laser's
/// operations in the order the files hold them, with room for the laser's settings.
fn cut_sheets(flow: &mut Flow, heading: &str, kerf: f64, rows: &[Vec<String>]) {
    let w = flow.width();
    flow.heading(heading, 80.0);
    flow.paragraph(&format!(
        "Cut each sheet from its material. Every sheet has a 100 x 10 mm reference rectangle: measure it before cutting \
         anything else. Kerf compensation in the files: {kerf} mm. Fill in your laser's settings per colour below."
    ));
    flow.table(&["file", "material", "sheet"], rows, &[w * 0.45, w * 0.45, w * 0.1]);
    flow.paragraph(
        "The files list the operations in the order to run them, and a laser that cuts in file order runs them so: \
         engrave the hinge bands first, while the sheet is whole and lies flat; then cut the holes, before the outlines, \
         because a piece that drops out of the sheet first leaves its holes uncut; then the outlines. Never cut the labels.",
    );
    let ops: Vec<Vec<String>> = Operation::ALL
        .iter()
        .enumerate()
        .map(|(k, op)| {
            vec![
                format!("{}. {}", k + 1, op.layer_label()),
                format!("{} / {}", op.svg_color(), op.dxf_layer()),
                "______".into(),
                "______".into(),
            ]
        })
        .collect();
    flow.table(&["operation", "colour / DXF layer", "power", "speed"], &ops, &[w * 0.4, w * 0.3, w * 0.15, w * 0.15]);
}

/// Steps 3 and 4: close the seam, then put each layer on its face.
fn steps_seam_and_layers(flow: &mut Flow, input: &GuideInput) {
    flow.heading("Step 3. Fold and glue the seam", 110.0);
    let seams = input.built.fabrication.fans.len();
    flow.paragraph(&format!(
        "Fold every engraved hinge gently both ways. The cell is not flat: it closes at {} seam{} marked S1{}. Put the tab \
         adhesive on each tab's inner face (the face the base sheet shows, with the labels), fold the tab under, and press \
         it to the outer face of the edge with the same label, so the panels meet at the seam's crease with the tab's \
         hinge as the fold.",
        seams,
        if seams == 1 { "" } else { "s" },
        if seams == 1 { "" } else { " and S2" },
    ));
    let base: Vec<&crate::layers::Piece> =
        input.sheets.iter().filter(|s| s.material == Material::Base).flat_map(|s| s.pieces.iter()).collect();
    flow.drawing(80.0, |canvas, area| draw_pieces(canvas, area, &base, &[], "#000000"));

    flow.heading("Step 4. Attach the covers and the decorative paper", 110.0);
    flow.paragraph(
        "Covers go on the outer face, centred on their panel (drawn in blue on the inner-face view below). They are cut \
         mirrored, as they are seen from the other side: lay each with its label up on the outer face. The decorative \
         paper goes on the inner face inside the panel outline; it is cut as the base sheet shows it, so a printed paper \
         goes printed side up. Each piece is labelled with its panel and the face it goes on.",
    );
    let fabrication = &input.built.fabrication;
    let unmirror = |points: &[P2]| points.iter().rev().map(|p| P2::new(-p.x, p.y)).collect::<Vec<_>>();
    let first_base = fabrication.pieces.iter().find(|p| p.material == Material::Base).expect("a base piece");
    let covers: Vec<Vec<P2>> = fabrication
        .pieces
        .iter()
        .filter(|p| p.material == Material::Cover)
        .filter(|p| p.panels.iter().all(|panel| first_base.panels.contains(panel)))
        .map(|p| unmirror(&p.outline))
        .collect();
    flow.drawing(80.0, |canvas, area| {
        draw_pieces(canvas, area, &[first_base], &covers, Operation::InnerCut.svg_color())
    });
}

/// Steps 5 and 6: tie the bands, then test the snap.
fn steps_bands_and_test(flow: &mut Flow, input: &GuideInput) {
    let fabrication = &input.built.fabrication;
    flow.heading("Step 5. Fit the bands", 100.0);
    let bands = &input.built.bom.bands;
    let fits = [0, 1].map(|k| bands[k].fit());
    let sit = if fits.iter().all(|fit| *fit == BandFit::Straight) {
        "The strings should then be just straight, not stretched.".to_string()
    } else {
        format!(
            "The holes are {} mm and {} mm apart at rest, so as tied the front string is {} and the rear one {}: a \
             string shorter than its holes' spacing then pulls the cell in, a longer one hangs slack until the cell is \
             pressed.",
            fmt(bands[0].hole_spacing, 1),
            fmt(bands[1].hole_spacing, 1),
            fits[0],
            fits[1]
        )
    };
    flow.paragraph(&format!(
        "With the cell in its rest state (unpressed), tie the front string ({}) between the holes of A1 and A2 and \
         the rear string ({}) between B1 and B2, each at its rest length between the knots (mark it on the strand \
         unstretched): front {} mm, rear {} mm (cut {} mm and {} mm). {sit}",
        strands(bands[0].strands),
        strands(bands[1].strands),
        fmt(bands[0].rest_length, 1),
        fmt(bands[1].rest_length, 1),
        fmt(bands[0].cut_length, 1),
        fmt(bands[1].cut_length, 1)
    ));
    let model = input.model;
    let cell = model.cell();
    let anchors = &fabrication.anchors;
    let rest = cell.at(cell.rest_s());
    flow.drawing(75.0, |canvas, area| draw_cell(canvas, area, cell, &rest, anchors, "rest state, strings in red"));

    flow.heading("Step 6. Test the snap", 100.0);
    let report = input.report;
    let test = match report.as_built.as_ref().and_then(|b| b.landscape.barrier.as_ref().map(|bar| (b, bar))) {
        Some((b, barrier)) => format!(
            "Push the cell along its length (shorten L). It resists with up to about {} N, then snaps to the reverted state \
             and stays there. It takes {} N*mm to snap and {} N*mm to snap back; pull with up to about {} N to bring it back.",
            fmt(-b.landscape.force.min.value, 1),
            fmt(barrier.forward, 1),
            fmt(barrier.reverse, 1),
            fmt(b.landscape.force.max.value, 1)
        ),
        None => "The model says this cell will not stay reverted: it springs back when released. See 'Will it snap?'."
            .to_string(),
    };
    flow.paragraph(&test);
    let reverted = cell.at(cell.reverted_s());
    flow.drawing(70.0, |canvas, area| {
        let half = Area { w: 0.5 * area.w, ..area };
        draw_cell(canvas, half, cell, &rest, anchors, "before: rest");
        draw_cell(canvas, Area { x: area.x + 0.5 * area.w, ..half }, cell, &reverted, anchors, "after: reverted");
    });
}

fn assembled(flow: &mut Flow, input: &GuideInput) {
    let cell = input.model.cell();
    let anchors = &input.built.fabrication.anchors;
    flow.new_page();
    flow.heading("The assembled cell", 200.0);
    let (rest, reverted) = (cell.at(cell.rest_s()), cell.at(cell.reverted_s()));
    flow.paragraph(&format!(
        "Drawn from the model: at rest (psi = {} deg, L = {} mm) and reverted (L = {} mm, crease Y turned from mountain to \
         valley). Blue panels are A1 and A2 (angle alpha), yellow B1 and B2 (angle beta).",
        fmt(rad_to_deg(rest.psi), 1),
        fmt(rest.length, 2),
        fmt(reverted.length, 2)
    ));
    flow.drawing(105.0, |canvas, area| draw_cell(canvas, area, cell, &rest, anchors, "rest state"));
    flow.drawing(105.0, |canvas, area| draw_cell(canvas, area, cell, &reverted, anchors, "reverted state"));
}
