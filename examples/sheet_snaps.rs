//! Do the rows of a compliant sheet snap together or one at a time?
//!
//! `cargo run --release --example sheet_snaps` squeezes the sheet templates (`uniform-4x3`, every
//! row alike, and `programmed-4x3`, each row with its own bands) from rest to every row
//! reverted on the bar-and-hinge model, N5B8 panels with K_b/K_f = 100, 1000 and 10⁵, and writes
//! `docs/sheet-snaps.md`: at which lengths which rows change branch, with the force before and
//! after, and each jump with its own force drop, and `docs/sheet-snaps.svg`: the force and energy against the sheet's length, with the
//! uniform sheet's frames at K_b/K_f = 10⁵, at rest and after each of its snaps.

use morphcut::design::{Design, SimulationTable};
use morphcut::export::mesh_view::{MAX_PLOT_FRAMES, mesh_picture};
use morphcut::export::picture::Picture;
use morphcut::export::simulation_plot::{LoadCurve, load_curves_svg};
use morphcut::simulation::{RowBranch, SimulationRun, SimulationSpec, simulate, unwatched};
use std::fmt::Write as _;
use std::time::Instant;

const TEMPLATES: [&str; 2] = ["uniform-4x3", "programmed-4x3"];
const RATIOS: [f64; 3] = [100.0, 1e3, 1e5];
/// Increments from rest to every row reverted: 0.68 mm of the 4-row sheet's length each.
const INCREMENTS: usize = 120;
/// The ratio whose frames are drawn under the curves: the stiffest, where rows snap whole.
const FRAMES_RATIO: f64 = 1e5;

fn design(name: &str) -> Design {
    let path = format!("{}/templates/sheets/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    Design::from_toml(&std::fs::read_to_string(path).expect("the template"), name).expect("a valid template")
}

fn scene(design: &Design, ratio: f64) -> SimulationSpec {
    let keys = format!(
        "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\n\
         bending_ratio = {ratio}\nincrements = {INCREMENTS}\n"
    );
    let table: SimulationTable = toml::from_str(&keys).expect("scene TOML");
    SimulationSpec::from_table(&table, design).expect("a valid scene")
}

/// The table's cells for a run: each change of the rows' branches, and how the rows went.
fn describe(run: &SimulationRun) -> (String, String) {
    let snaps = run.row_snaps();
    let events: Vec<String> = snaps
        .iter()
        .map(|snap| {
            let rows: Vec<String> = snap.rows.iter().map(|(row, to)| format!("row {} {to}", row + 1)).collect();
            format!(
                "L = {:.2} mm: {}; F {:.2} → {:.2} N, U {:.1} → {:.1} N·mm",
                snap.length,
                rows.join(", "),
                snap.force[0],
                snap.force[1],
                snap.energy[0],
                snap.energy[1]
            )
        })
        .collect();
    let together = snaps.iter().filter(|snap| snap.rows.len() > 1).count();
    let how = match (snaps.len(), together) {
        (0, _) => "no row changes branch".to_string(),
        (n, 0) => format!("one at a time, in {n} snaps"),
        (n, k) => format!("{n} changes, {k} of them of several rows at once"),
    };
    (events.join("<br>"), how)
}

/// The table's cell of a run's jumps: where each branch ends, the energy and the reaction force
/// just before and just after, at that length.
fn jumps(run: &SimulationRun) -> String {
    let jumps: Vec<String> = run
        .increments
        .iter()
        .flat_map(|step| &step.jumps)
        .map(|jump| {
            format!(
                "L = {:.2} mm: F {:.2} → {:.2} N, U {:.1} → {:.1} N·mm",
                jump.length, jump.force_before, jump.force_after, jump.energy_before, jump.energy_after
            )
        })
        .collect();
    jumps.join("<br>")
}

/// From which length on panels that share no crease pass through each other, which the model
/// does not prevent, and the most pairs of their triangles that cross; "none" where none do.
fn crossings(run: &SimulationRun) -> String {
    let crossings: Vec<usize> = run.panel_crossings().iter().map(Vec::len).collect();
    match crossings.iter().position(|&count| count > 0) {
        Some(first) => format!(
            "from L = {:.2} mm on (up to {} triangle pairs): not physical past there",
            run.increments[first].length,
            crossings.iter().max().copied().unwrap_or(0)
        ),
        None => "none".to_string(),
    }
}

fn main() {
    let mut out = String::new();
    writeln!(out, "# Do the rows of a compliant sheet snap one at a time?\n").unwrap();
    writeln!(
        out,
        "Written by `cargo run --release --example sheet_snaps`. Each 4 × 3 sheet template is squeezed on \
         the bar-and-hinge model (N5B8 panels, E_p = 1000 MPa) from rest to the length of every row reverted, \
         in {INCREMENTS} increments of its length; a row counts as reverted when its cells' creases Y have turned \
         past flat. Each change of the rows' branches between two increments is listed with the reaction force \
         (negative: the sheet pushes back) and the energy at both; with the length prescribed, a drop of \
         the energy is a snap. Each jump is listed at its own length, where the branch ended, with the \
         force and the energy just before and just after it: the snap's own force drop, which the \
         increments' ends blur by the loading over the rest of the increment.\n\n\
         The sheet is pressed as between two plates: the X ends of its last row held in x (the first \
         cell's also in y and z), the Y ends of its first row driven in x together (the first cell's \
         held in y and z), the first cell's O in the symmetry plane. The snaps are found by the loading \
         itself: where a branch ends or turns unstable, the sheet jumps to the stable state of least \
         energy it reaches by descending the energy, from where it was, from the rigid sheet, or along \
         each of its unstable modes. The model has no contact between panels that share no crease: the \
         column of crossing panels says from which length on their mid-surfaces pass through each other, \
         states no real sheet reaches.\n"
    )
    .unwrap();
    writeln!(
        out,
        "| template | K_b/K_f | changes of the rows' branches | jumps | how the rows snap | rows at the end | panels crossing | time |"
    )
    .unwrap();
    writeln!(out, "|---|---|---|---|---|---|---|---|").unwrap();
    let mut curves = Vec::new();
    let mut frames: Vec<Picture> = Vec::new();
    for name in TEMPLATES {
        let design = design(name);
        for ratio in RATIOS {
            let start = Instant::now();
            let result = simulate(&design, &scene(&design, ratio), &mut unwatched);
            let seconds = start.elapsed().as_secs_f64();
            match result {
                Ok(run) => {
                    let (events, how) = describe(&run);
                    let end: Vec<String> = run
                        .row_branches(run.increments.last().expect("a run has increments"))
                        .iter()
                        .map(RowBranch::to_string)
                        .collect();
                    let jumps = jumps(&run);
                    writeln!(
                        out,
                        "| {name} | {ratio} | {events} | {jumps} | {how} | {} | {} | {seconds:.1} s |",
                        end.join(", "),
                        crossings(&run)
                    )
                    .unwrap();
                    println!("{name} at {ratio}: {how} ({seconds:.1} s)");
                    if name == "uniform-4x3" && ratio == FRAMES_RATIO {
                        let snapped = run.row_snaps().into_iter().map(|snap| snap.increment);
                        frames = std::iter::once(0)
                            .chain(snapped)
                            .take(MAX_PLOT_FRAMES)
                            .map(|n| mesh_picture(&run.mesh, &run.increments[n]))
                            .collect();
                    }
                    if name == "uniform-4x3" {
                        curves.push(LoadCurve {
                            label: format!("{name}, K_b/K_f = {ratio}"),
                            points: run.load_points(),
                            reference: false,
                        });
                    }
                }
                Err(err) => {
                    writeln!(out, "| {name} | {ratio} | the run stopped: {err} | — | — | — | — | {seconds:.1} s |")
                        .unwrap();
                    println!("{name} at {ratio}: {err}");
                }
            }
        }
    }
    writeln!(
        out,
        "\n![Force and energy of the uniform 4 × 3 sheet against its length, and its frames at K_b/K_f = 10⁵](sheet-snaps.svg)\n\n\
         Under the curves, the uniform sheet at K_b/K_f = 10⁵ at rest and after each of its snaps, \
         seen from above and in front, row 1 at the left, the cells on the reverted branch \
         in darker shades.\n\n\
         `morphcut simulate` of the same scene writes these curves with the rigid sheet's beside them, the \
         rows' reverted cells per increment in its CSV, and the sheet's shape at every increment in its \
         FOLD frames and viewer page."
    )
    .unwrap();
    let docs = concat!(env!("CARGO_MANIFEST_DIR"), "/docs");
    std::fs::write(format!("{docs}/sheet-snaps.md"), out).expect("docs/sheet-snaps.md");
    let svg = load_curves_svg(
        "uniform-4x3 squeezed: energy and force along the sheet's length; frames at K_b/K_f = 100000",
        &curves,
        &[],
        "sheet length (mm)",
        &frames,
    )
    .expect("the chart");
    std::fs::write(format!("{docs}/sheet-snaps.svg"), svg).expect("docs/sheet-snaps.svg");
}
