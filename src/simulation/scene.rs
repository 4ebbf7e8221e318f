//! A scene validated against its design's cell: the effects, the mesh, the loading and the
//! outputs of `morphcut simulate`, in radians and mm.

use super::effects::{LayerPatch, layer_patches, sheet_layer_patches};
use crate::design::{
    Design, DesignError, Effect, Findings, LengthEnd, Loading, Mesh, SimulationOutput, SimulationTable, Solver,
    readable,
};
use crate::layers::{CoverSection, FabricationError, SheetLayers, fabricate, sheet_anchors, sheet_layers};
use crate::pattern::{Crease, MorphCell, Tessellation};
use crate::units::{deg_to_rad, rad_to_deg};
use nalgebra::Vector3;
use std::f64::consts::PI;

/// `simulation.bending_ratio`, K_b / K_f: the paper uses 1 to 1000, and the tests stand in for
/// rigid panels with 10⁸; the template cell still follows its loading at 10¹² (with
/// `panel_modulus` at 10¹² MPa), and far beyond, the panels' stiffness drowns the creases' in
/// round-off.
const BENDING_RATIO: [f64; 2] = [1e-3, 1e12];
/// `simulation.panel_modulus`, E_p (MPa): the paper's bars take 1000, the tests' rigid panels
/// 10⁹.
const PANEL_MODULUS: [f64; 2] = [1e-3, 1e12];
/// `simulation.bar_area`, A_p (mm²): the paper's bars take 15.
const BAR_AREA: [f64; 2] = [1e-3, 1e6];

/// A validated scene. Angles in radians, lengths in mm, moduli in MPa.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationSpec {
    /// The effects to model, without repeats, in [`Effect::ALL`] order.
    pub effects: Vec<Effect>,
    /// Panel discretisation.
    pub mesh: Mesh,
    /// K_b / K_f (1 when panel bending is not simulated; then unused).
    pub bending_ratio: f64,
    /// E_p of the panel bars (MPa).
    pub panel_modulus: f64,
    /// A_p of the panel bars (mm²).
    pub bar_area: f64,
    /// Contact angle θ_c (rad).
    pub contact_angle: f64,
    /// Which way gravity pulls (a unit vector).
    pub gravity_direction: Vector3<f64>,
    /// The layers' pieces and their weights, with `gravity` or `dynamics` (empty without).
    pub self_weight: Vec<LayerPatch>,
    /// The covers' section across each crease of the pattern, in the order of its
    /// [`Tessellation::creases`] (a cell's in [`Crease::ALL`] order), as `build` cuts them, with
    /// `cover_contact` (empty without it).
    pub cover_sections: Vec<CoverSection>,
    /// Prescribed length or applied force.
    pub loading: Loading,
    /// L where the loading starts and ends (mm).
    pub lengths: [f64; 2],
    /// Number of equal increments of L.
    pub increments: usize,
    /// The longest step (mm) displacement control takes, whatever the increments ask for:
    /// [`LONGEST_STEP_FRACTION`] of the range from rest to reverted.
    pub longest_step: f64,
    /// Newton tolerance on the displacement correction (mm).
    pub tolerance: f64,
    /// Dense or sparse linear algebra.
    pub solver: Solver,
    /// What to write.
    pub outputs: Vec<SimulationOutput>,
    /// Increments written as FOLD frames, ascending.
    pub frames: Vec<usize>,
    /// The snap in time, when the scene asks for it.
    pub dynamics: Option<DynamicsSpec>,
}

/// A validated `[simulation.dynamics]`. Times in seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicsSpec {
    /// Time simulated after the release (s).
    pub duration: f64,
    /// The nominal time step (s).
    pub time_step: f64,
    /// Samples written per second (Hz).
    pub frame_rate: f64,
    /// Rayleigh α (1/s).
    pub mass_damping: f64,
    /// Rayleigh β (s).
    pub stiffness_damping: f64,
}

impl SimulationSpec {
    /// Whether the scene asks for `effect`.
    pub fn has(&self, effect: Effect) -> bool {
        self.effects.contains(&effect)
    }

    /// Whether any listed effect makes the panels compliant (and so needs the bar-and-hinge model).
    pub fn needs_bar_and_hinge(&self) -> bool {
        self.effects.iter().any(|effect| effect.is_panel_compliance())
    }

    /// How many equal steps of at most [`SimulationSpec::longest_step`] each increment of a
    /// displacement-controlled loading is followed in.
    pub fn steps_per_increment(&self) -> usize {
        let [from, to] = self.lengths;
        step_count(0.0, (to - from).abs() / self.increments as f64, self.longest_step)
    }

    /// Whether the scene asks for `output`.
    pub fn writes(&self, output: SimulationOutput) -> bool {
        self.outputs.contains(&output)
    }

    /// Validates `table` for `design`, reporting every problem at once.
    pub fn from_table(table: &SimulationTable, design: &Design) -> Result<SimulationSpec, DesignError> {
        let mut findings = Findings::default();
        let effects = check_effects(table, &mut findings);
        let bending_ratio = check_bending_ratio(table, effects.contains(&Effect::PanelBending), &mut findings);
        findings.within("simulation.panel_modulus", table.panel_modulus, PANEL_MODULUS, " MPa");
        findings.within("simulation.bar_area", table.bar_area, BAR_AREA, " mm^2");
        let cell = MorphCell::of(design.pattern());
        let contact_angle = check_contact_angle(table, &cell, &mut findings);
        let rows = design.tessellation().rows;
        let problems_before_loading = findings.0.len();
        let lengths = check_loading(table, &cell, rows, &mut findings);
        let (increments, frames) = check_increments_and_frames(table, &mut findings);
        // The loading's steps are counted only from ends and increments that are valid.
        let loading_valid = findings.0.len() == problems_before_loading;
        let rest_length = rows as f64 * cell.length_at(cell.rest_s());
        let longest_step =
            LONGEST_STEP_FRACTION * (rest_length - rows as f64 * cell.length_at(cell.reverted_s())).abs();
        let step = match table.loading {
            Loading::Displacement if loading_valid => {
                longest_step.min((lengths[1] - lengths[0]).abs() / increments as f64)
            }
            _ => longest_step,
        };
        let columns = design.tessellation().columns;
        let size = rows.max(columns) as f64 * (cell.a() + cell.c());
        check_tolerance(table.tolerance, size, step, &mut findings);
        let gravity_direction = check_gravity_direction(table, &mut findings);
        let dynamics = table.dynamics.as_ref().map(|d| check_dynamics(d, table, &effects, &mut findings));
        let (self_weight, cover_sections) = check_layers(design, &effects, dynamics.is_some(), &mut findings);
        let steps = |increments| loading_steps(lengths, increments, rest_length, longest_step);
        if table.loading == Loading::Displacement && loading_valid {
            check_loading_steps(steps(increments), longest_step, &mut findings);
        }
        if design.tessellation().is_sheet() {
            check_sheet_scene(&effects, &mut findings);
            let coordinates = sheet_coordinates(design, table.mesh);
            check_dense_size(design, coordinates, table.solver, &mut findings);
            if loading_valid {
                check_sheet_cost(design, coordinates, increments, steps, &mut findings);
            }
        }
        if table.outputs.is_empty() {
            findings.add("simulation.outputs", "[]", "lists nothing to write; name some of csv, plot, fold, viewer");
        }
        let mut outputs = table.outputs.clone();
        outputs.sort_by_key(|output| *output as u8);
        outputs.dedup();

        if !findings.0.is_empty() {
            return Err(DesignError::Invalid(findings.0));
        }
        Ok(SimulationSpec {
            effects,
            mesh: table.mesh,
            bending_ratio,
            panel_modulus: table.panel_modulus,
            bar_area: table.bar_area,
            contact_angle,
            lengths,
            increments,
            longest_step,
            tolerance: table.tolerance,
            solver: table.solver,
            outputs,
            frames,
            loading: table.loading,
            gravity_direction,
            self_weight,
            cover_sections,
            dynamics,
        })
    }
}

/// A coordinate's round-off relative to the largest coordinate, about 45 units in the last
/// place: a Newton correction below it times the model's size is round-off, which no solve can
/// be asked to reach.
const COORDINATE_ROUND_OFF: f64 = 1e-14;
/// Largest Newton tolerance, as a fraction of a step of L: a coarser one cannot tell one step's
/// equilibrium from the next (the template cell lost its path at increment 76 with 0.1 mm
/// against its steps of 0.17 mm).
const MAX_TOLERANCE_PER_STEP: f64 = 0.01;

/// The Newton tolerance `tolerance` (mm): positive, above the round-off of coordinates as large
/// as `size` (mm), and at most [`MAX_TOLERANCE_PER_STEP`] of the loading's steps of `step` (mm).
fn check_tolerance(tolerance: f64, size: f64, step: f64, findings: &mut Findings) {
    const FIELD: &str = "simulation.tolerance";
    if !findings.positive(FIELD, tolerance, " mm") {
        return;
    }
    let (finest, coarsest) = (COORDINATE_ROUND_OFF * size, MAX_TOLERANCE_PER_STEP * step);
    let value = format!("{} mm", readable(tolerance));
    if tolerance < finest {
        findings.add(
            FIELD,
            value,
            format!(
                "is below the round-off of coordinates as large as this model's (about {size:.0} mm), which no \
                 Newton solve can reach; use at least {finest:.1e} mm"
            ),
        );
    } else if tolerance > coarsest {
        findings.add(
            FIELD,
            value,
            format!(
                "is more than {:.0} % of the loading's steps of {step:.3} mm, too coarse to tell one step's \
                 equilibrium from the next; use at most {coarsest:.1e} mm",
                100.0 * MAX_TOLERANCE_PER_STEP
            ),
        );
    }
}

/// The listed effects, each once, in [`Effect::ALL`] order; bending and stretching together.
fn check_effects(table: &SimulationTable, findings: &mut Findings) -> Vec<Effect> {
    let effects: Vec<Effect> = Effect::ALL.into_iter().filter(|effect| table.effects.contains(effect)).collect();
    let listed = format!("{:?}", table.effects.iter().map(|effect| effect.name()).collect::<Vec<_>>());
    if effects.is_empty() {
        findings.add(
            "simulation.effects",
            listed.clone(),
            "lists nothing to simulate; name some of fold_hinges, strings, panel_bending, panel_stretching, gravity, cover_contact",
        );
    }
    if effects.len() != table.effects.len() {
        findings.add("simulation.effects", listed.clone(), "names an effect twice; list each once");
    }
    let has = |effect| effects.contains(&effect);
    if has(Effect::PanelStretching) && !has(Effect::PanelBending) {
        findings.add(
            "simulation.effects",
            listed.clone(),
            "panel_stretching without panel_bending leaves every panel free to fold along its internal edges; add panel_bending",
        );
    }
    if has(Effect::PanelBending) && !has(Effect::PanelStretching) {
        findings.add(
            "simulation.effects",
            listed,
            "panel_bending without panel_stretching has no bars to give the panels their shape; add panel_stretching",
        );
    }
    effects
}

/// K_b / K_f: required with panel bending, 1 (unused) without.
fn check_bending_ratio(table: &SimulationTable, bending: bool, findings: &mut Findings) -> f64 {
    match (table.bending_ratio, bending) {
        (Some(ratio), _) => {
            findings.within("simulation.bending_ratio", ratio, BENDING_RATIO, "");
            ratio
        }
        (None, true) => {
            findings.add(
                "simulation.bending_ratio",
                "(missing)",
                "panel_bending needs K_b/K_f, the panels' bending stiffness as a multiple of the creases' (the paper uses 1 to 1000)",
            );
            1.0
        }
        (None, false) => 1.0,
    }
}

/// The contact angle (rad): positive, and short of every crease at rest, so the hinges are
/// stress-free there.
fn check_contact_angle(table: &SimulationTable, cell: &MorphCell, findings: &mut Findings) -> f64 {
    let rest = cell.at(cell.rest_s());
    let contact_angle = deg_to_rad(table.contact_angle);
    if findings.positive("simulation.contact_angle", table.contact_angle, "°") {
        let (crease, closest) = Crease::ALL
            .into_iter()
            .map(|crease| {
                let dihedral = rest.dihedral[crease.index()];
                (crease, dihedral.min(2.0 * PI - dihedral))
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .expect("four creases");
        if contact_angle >= closest {
            findings.add(
                "simulation.contact_angle",
                format!("{}°", table.contact_angle),
                format!(
                    "reaches the rest state, where crease {} is {:.2}° from folding flat; use a smaller angle so the hinges are stress-free at rest",
                    crease.name(),
                    rad_to_deg(closest)
                ),
            );
        }
    }
    contact_angle
}

/// What the effects that read the prototype's layers need of them: the layers' weights for
/// `gravity` and the masses of `dynamics`, the covers' sections for `cover_contact` (a sheet's
/// from the sheet's own covers); an error naming the fabrication key when the prototype cannot
/// be laid out.
fn check_layers(
    design: &Design,
    effects: &[Effect],
    dynamics: bool,
    findings: &mut Findings,
) -> (Vec<LayerPatch>, Vec<CoverSection>) {
    let gravity = effects.contains(&Effect::Gravity) || dynamics;
    let contact = effects.contains(&Effect::CoverContact);
    if !(gravity || contact) {
        return (Vec::new(), Vec::new());
    }
    let sheet = design.tessellation().is_sheet();
    let laid_out = || -> Result<(Vec<LayerPatch>, Vec<CoverSection>), FabricationError> {
        if sheet {
            let spec = design.tessellation();
            let pattern = Tessellation::sheet(spec.rows, spec.columns);
            let cell = MorphCell::of(design.pattern());
            let layers = sheet_layers(&cell, &pattern, design.fabrication(), &sheet_anchors(design)?)?;
            let weights = if gravity { sheet_layer_patches(design, &layers) } else { Vec::new() };
            let sections = if contact { sheet_cover_sections(design, &pattern, &layers) } else { Vec::new() };
            return Ok((weights, sections));
        }
        let fabrication = fabricate(design)?;
        let weights = if gravity { layer_patches(design, &fabrication) } else { Vec::new() };
        let sections = if contact {
            Crease::ALL.map(|crease| CoverSection::across(crease, &fabrication, design.fabrication())).to_vec()
        } else {
            Vec::new()
        };
        Ok((weights, sections))
    };
    match laid_out() {
        Ok(layers) => layers,
        Err(problem) => {
            findings.add(
                &problem.field,
                problem.value,
                format!("{} (gravity and cover_contact read the layers)", problem.reason),
            );
            (Vec::new(), Vec::new())
        }
    }
}

/// The covers' section across every crease of `pattern`, `design`'s sheet, in its order, from
/// the covers `build` cuts for it (`layers`).
fn sheet_cover_sections(design: &Design, pattern: &Tessellation, layers: &SheetLayers) -> Vec<CoverSection> {
    let fab = design.fabrication();
    pattern
        .creases
        .iter()
        .map(|edge| CoverSection::across_sheet_crease(pattern, edge, &layers.cover_edges, fab))
        .collect()
}

/// Most time steps one snap may take, halvings included: a bound that keeps it to minutes.
const MAX_DYNAMIC_STEPS: f64 = 200_000.0;
/// The simulated time after the release (s): a snap lasts milliseconds.
const DYNAMIC_DURATION: [f64; 2] = [1e-6, 10.0];
/// Most samples one snap writes (see [`MAX_FRAMES`]).
const MAX_DYNAMIC_SAMPLES: f64 = 1_000.0;

/// `[simulation.dynamics]`: force control on compliant panels (the snap starts at a limit
/// point of the force), positive times, bounded step and sample counts, non-negative damping.
fn check_dynamics(
    d: &crate::design::DynamicsTable,
    table: &SimulationTable,
    effects: &[Effect],
    findings: &mut Findings,
) -> DynamicsSpec {
    if table.loading != Loading::Force || !effects.iter().any(|e| e.is_panel_compliance()) {
        findings.add(
            "simulation.dynamics",
            "(present)",
            "the snap is released at a limit point of force control on compliant panels; set loading = \"force\" and list panel_bending and panel_stretching",
        );
    }
    let ok = findings.within("simulation.dynamics.duration", d.duration, DYNAMIC_DURATION, " s")
        & findings.positive("simulation.dynamics.time_step", d.time_step, " s")
        & findings.positive("simulation.dynamics.frame_rate", d.frame_rate, " Hz");
    if ok && d.duration / d.time_step > MAX_DYNAMIC_STEPS {
        findings.add(
            "simulation.dynamics.time_step",
            format!("{} s", readable(d.time_step)),
            format!(
                "takes more than {MAX_DYNAMIC_STEPS} steps over the duration of {} s; use a longer step",
                readable(d.duration)
            ),
        );
    }
    if ok && d.duration * d.frame_rate > MAX_DYNAMIC_SAMPLES {
        findings.add(
            "simulation.dynamics.frame_rate",
            format!("{} Hz", readable(d.frame_rate)),
            format!("writes more than {MAX_DYNAMIC_SAMPLES} frames over {} s; use a lower rate", readable(d.duration)),
        );
    }
    for (field, value, unit) in [
        ("simulation.dynamics.mass_damping", d.mass_damping, " 1/s"),
        ("simulation.dynamics.stiffness_damping", d.stiffness_damping, " s"),
    ] {
        if !(value.is_finite() && value >= 0.0) {
            findings.add(
                field,
                format!("{}{unit}", readable(value)),
                "must be a finite number, 0 or more (0: no damping)",
            );
        }
    }
    DynamicsSpec {
        duration: d.duration,
        time_step: d.time_step,
        frame_rate: d.frame_rate,
        mass_damping: d.mass_damping,
        stiffness_damping: d.stiffness_damping,
    }
}

/// The direction of gravity, normalised: finite and not zero.
fn check_gravity_direction(table: &SimulationTable, findings: &mut Findings) -> Vector3<f64> {
    let direction = Vector3::from(table.gravity_direction);
    let norm = direction.norm();
    if !(norm.is_finite() && norm > 0.0) {
        findings.add(
            "simulation.gravity_direction",
            format!("{:?}", table.gravity_direction),
            "must be a finite, non-zero vector [x, y, z]; [0, 0, -1] pulls from the crease ends towards O",
        );
        return -Vector3::z();
    }
    direction / norm
}

/// What a sheet's scene needs: the bar-and-hinge model (the rigid sheet is `morphcut check`'s).
fn check_sheet_scene(effects: &[Effect], findings: &mut Findings) {
    let listed = format!("{:?}", effects.iter().map(|effect| effect.name()).collect::<Vec<_>>());
    if !effects.iter().any(|effect| effect.is_panel_compliance()) {
        findings.add(
            "simulation.effects",
            listed,
            "a sheet is simulated with compliant panels; add panel_bending and panel_stretching (`morphcut check` analyses the rigid sheet)",
        );
    }
}

/// The longest step of displacement control, as a fraction of the loading's natural range (from
/// rest to reverted), whatever the increments ask for: each increment is followed in as many
/// equal steps as that needs. A longer step can land on another branch with a mismatch of energy
/// and work inside the step's allowance ([`super::path`]'s `BRANCH_WORK_FRACTION`, which grows
/// with the step), and the sheet then hops without a report. Measured on the uniform 4 × 3
/// template at K_b/K_f = 10⁵, squeezed from rest to reverted: 2, 3, 4 and 6 increments reported
/// no jump, 10 increments 4, 30 increments 2, 60 increments 3, and 120 and 240 increments the
/// same 5, at the same lengths to 0.001 mm.
pub(crate) const LONGEST_STEP_FRACTION: f64 = 1.0 / 120.0;
/// A span longer than a whole number of longest steps by this fraction of one step or less
/// takes that number: the round-off of a loading split into exactly that many increments.
const STEP_ROUND_OFF: f64 = 1e-9;

/// How many longest steps the range from rest to reverted is: 1 / [`LONGEST_STEP_FRACTION`].
fn steps_per_range() -> u32 {
    (1.0 / LONGEST_STEP_FRACTION).round() as u32
}

/// How many equal steps of at most `longest` (mm) take L from `start` to `end`: none for no
/// span, else at least one.
pub(crate) fn step_count(start: f64, end: f64, longest: f64) -> usize {
    let span = (end - start).abs();
    if span == 0.0 || !longest.is_finite() || longest <= 0.0 {
        return usize::from(span > 0.0);
    }
    ((span / longest - STEP_ROUND_OFF).ceil() as usize).max(1)
}

/// The steps a displacement-controlled loading from `lengths[0]` to `lengths[1]` in `increments`
/// takes, each at most `longest` (mm): the lead-in from `rest_length` in steps no longer than an
/// increment, then every increment's.
fn loading_steps(lengths: [f64; 2], increments: usize, rest_length: f64, longest: f64) -> usize {
    let increment = (lengths[1] - lengths[0]).abs() / increments as f64;
    let lead_in = step_count(rest_length, lengths[0], longest.min(increment));
    lead_in + increments * step_count(0.0, increment, longest)
}

/// Steps of L any displacement-controlled loading may take: on a cell, seconds to a minute. A
/// cell that rests next to W1 has a short range from rest to reverted, and so short steps.
const MAX_LOADING_STEPS: usize = 100_000;

/// A loading within [`MAX_LOADING_STEPS`] steps of at most `longest` (mm).
fn check_loading_steps(steps: usize, longest: f64, findings: &mut Findings) {
    if steps > MAX_LOADING_STEPS {
        findings.add(
            "simulation.to",
            format!("({steps} steps of L)"),
            format!(
                "makes the loading longer than {MAX_LOADING_STEPS} steps of at most {longest:.3e} mm, 1/{} of this \
                 design's range from rest to reverted; shorten it with simulation.from and simulation.to",
                steps_per_range()
            ),
        );
    }
}

/// Coordinates × steps a sheet's scene may ask for: an increment of a large pressed sheet cost
/// up to 470 µs per coordinate on a 2-core machine (docs/simulation-scale.md: 9.0 s for a
/// 12 × 64 sheet's 18,891, its steps halved), so this keeps a run to about 20 minutes, enough
/// for that sheet's whole loading from rest to reverted.
const MAX_COORDINATE_STEPS: usize = 2_500_000;

/// A sheet's scene within [`MAX_COORDINATE_STEPS`] for its mesh's `coordinates`, with `steps`
/// the steps of the loading in a number of increments.
fn check_sheet_cost(
    design: &Design,
    coordinates: usize,
    increments: usize,
    steps: impl Fn(usize) -> usize,
    findings: &mut Findings,
) {
    let sheet = design.tessellation();
    if coordinates * steps(increments) <= MAX_COORDINATE_STEPS {
        return;
    }
    // A loading takes at least as many steps as increments, so none above this count fits.
    let fitting =
        (1..=MAX_COORDINATE_STEPS / coordinates).rev().find(|&n| coordinates * steps(n) <= MAX_COORDINATE_STEPS);
    let advice = match fitting {
        Some(most) => format!("ask for at most {most}"),
        None => format!(
            "even one increment does (the loading is followed in steps of at most 1/{} of the range from rest to \
             reverted); shorten it with simulation.from and simulation.to",
            steps_per_range()
        ),
    };
    findings.add(
        "simulation.increments",
        increments.to_string(),
        format!(
            "takes {} steps of L, more than a {} x {} sheet's {coordinates} coordinates can take in about 20 minutes; {advice}",
            steps(increments),
            sheet.rows,
            sheet.columns,
        ),
    );
}

/// The coordinates of a sheet's mesh: three per vertex, and per panel centre on N5B8.
fn sheet_coordinates(design: &Design, mesh: Mesh) -> usize {
    let sheet = design.tessellation();
    let pattern = Tessellation::sheet(sheet.rows, sheet.columns);
    let centres = if mesh == Mesh::N5B8 { pattern.panels.len() } else { 0 };
    3 * (pattern.vertex_count + centres)
}

/// The most coordinates a scene may ask the dense solver for. It is there to check the sparse
/// one on models both solve quickly: on the 8 × 8 sheet's 1,635 coordinates a dense iteration
/// took 39 ms against the sparse one's 1.1 ms (docs/simulation-scale.md), and the dense
/// matrix grows as the square of the coordinates and its factorization as the cube. A 12 × 64
/// sheet's 18,891 took more than 8 GB within a minute.
const DENSE_UP_TO_COORDINATES: usize = 2_000;

/// A sheet's scene that asks for the dense `solver` within [`DENSE_UP_TO_COORDINATES`], for its
/// mesh's `coordinates`.
fn check_dense_size(design: &Design, coordinates: usize, solver: Solver, findings: &mut Findings) {
    if solver == Solver::Dense && coordinates > DENSE_UP_TO_COORDINATES {
        let sheet = design.tessellation();
        findings.add(
            "simulation.solver",
            "\"dense\"",
            format!(
                "a {} x {} sheet has {coordinates} coordinates, more than the {DENSE_UP_TO_COORDINATES} the dense \
                 solver is for (its matrix alone would take {:.0} MB, each factorization far longer than the \
                 sparse one's); use \"auto\" or \"sparse\"",
                sheet.rows,
                sheet.columns,
                (coordinates * coordinates * 8) as f64 / 1e6,
            ),
        );
    }
}

/// The loading's ends as lengths (mm): named states or lengths on the path, not equal. On a
/// sheet of `rows` rows the length is the sheet's, the sum of its rows' L, and a named state is
/// every row's.
fn check_loading(table: &SimulationTable, cell: &MorphCell, rows: usize, findings: &mut Findings) -> [f64; 2] {
    let (low, high) = cell.path_bounds();
    let folds_flat =
        if rows > 1 { "the sheet's length, where its rows fold flat" } else { "where the cell folds flat" };
    let rows = rows as f64;
    let (shortest, longest) = (rows * cell.length_at(low), rows * cell.length_at(high));
    let mut resolve = |field: &str, end: &LengthEnd| -> f64 {
        match end {
            LengthEnd::State(name) if name == "rest" => rows * cell.length_at(cell.rest_s()),
            LengthEnd::State(name) if name == "reverted" => rows * cell.length_at(cell.reverted_s()),
            LengthEnd::State(name) => {
                findings.add(field, format!("{name:?}"), "must be \"rest\", \"reverted\" or a length L in mm");
                f64::NAN
            }
            LengthEnd::Length(length) => {
                if !(length.is_finite() && *length > shortest && *length < longest) {
                    findings.add(
                        field,
                        format!("{} mm", readable(*length)),
                        format!("must lie between {shortest:.3} mm and {longest:.3} mm, {folds_flat}"),
                    );
                }
                *length
            }
        }
    };
    let lengths = [resolve("simulation.from", &table.from), resolve("simulation.to", &table.to)];
    if lengths[0] == lengths[1] {
        findings.add(
            "simulation.to",
            format!("{} mm", lengths[1]),
            "equals simulation.from; the loading needs a range",
        );
    }
    lengths
}

/// Each increment costs a Newton solve and a CSV row, each frame a copy of the mesh in the
/// FOLD file: bounds that keep a scene to minutes and its files to megabytes.
const MAX_INCREMENTS: i64 = 10_000;
/// See [`MAX_INCREMENTS`].
const MAX_FRAMES: usize = 1_000;

/// The increments, and the frames to write (ascending, each once, each an increment).
fn check_increments_and_frames(table: &SimulationTable, findings: &mut Findings) -> (usize, Vec<usize>) {
    let increments = table.increments;
    let increments_valid = (1..=MAX_INCREMENTS).contains(&increments);
    if !increments_valid {
        findings.add("simulation.increments", increments.to_string(), format!("must lie in 1..={MAX_INCREMENTS}"));
    }
    let increments = increments.clamp(1, MAX_INCREMENTS) as usize;
    let mut frames: Vec<usize> = match &table.frames {
        None => (0..=4).map(|quarter| quarter * increments / 4).collect(),
        Some(frames) => {
            if frames.len() > MAX_FRAMES {
                findings.add(
                    "simulation.frames",
                    format!("({} frames)", frames.len()),
                    format!("lists more than {MAX_FRAMES} frames; write fewer"),
                );
            }
            // Frames are judged against a valid loading only: against an invalid one they would
            // be refused for the increments' fault, with a range the scene does not have.
            let judged = if increments_valid { MAX_FRAMES + 1 } else { 0 };
            for &frame in frames.iter().take(judged) {
                if frame < 0 || frame as usize > increments {
                    findings.add(
                        "simulation.frames",
                        frame.to_string(),
                        format!("is not an increment of this loading (0 to {increments})"),
                    );
                }
            }
            frames.iter().take(MAX_FRAMES).filter(|&&frame| frame >= 0).map(|&frame| frame as usize).collect()
        }
    };
    frames.sort_unstable();
    frames.dedup();
    (increments, frames)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::FieldError;

    /// The default loading, rest to reverted in 120 increments, is one step an increment however
    /// its lengths round; an increment a hair longer than two steps takes three.
    #[test]
    fn a_loading_in_longest_steps_takes_one_step_an_increment() {
        let design =
            Design::from_toml("[pattern]\nalpha = 60\nbeta = 45\na = 25\nc = 20\nrest_psi = 60\n", "cell").unwrap();
        let table: SimulationTable = toml::from_str(
            "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\nbending_ratio = 100\n",
        )
        .unwrap();
        let scene = SimulationSpec::from_table(&table, &design).unwrap();
        let [from, to] = scene.lengths;
        for n in 1..=scene.increments {
            let (start, end) = (from + (to - from) * (n - 1) as f64 / 120.0, from + (to - from) * n as f64 / 120.0);
            assert_eq!(step_count(start, end, scene.longest_step), 1, "increment {n}");
        }
        assert_eq!(loading_steps(scene.lengths, 120, from, scene.longest_step), 120);
        assert_eq!(loading_steps(scene.lengths, 7, from, scene.longest_step), 7 * 18, "120/7 = 17.1 steps each");
        let step = scene.longest_step;
        assert_eq!(step_count(1.0, 1.0 + 2.0 * step * (1.0 + 1e-6), step), 3);
        assert_eq!((step_count(1.0, 1.0, step), step_count(1.0, 1.0 + 1e-12, step)), (0, 1));
    }

    /// The problems `keys` (added to a compliant scene of the template's cell) make, by field.
    fn problems(keys: &str) -> Vec<FieldError> {
        let design =
            Design::from_toml("[pattern]\nalpha = 60\nbeta = 45\na = 25\nc = 20\nrest_psi = 60\n", "cell").unwrap();
        let text = format!(
            "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\nbending_ratio = 100\n{keys}"
        );
        let table: SimulationTable = toml::from_str(&text).unwrap();
        match SimulationSpec::from_table(&table, &design) {
            Ok(_) => Vec::new(),
            Err(DesignError::Invalid(problems)) => problems,
            Err(other) => panic!("{other}"),
        }
    }

    /// Frames are checked against the loading's increments; where those are invalid, only the
    /// increments are refused, not every frame with a range the scene does not have.
    #[test]
    fn frames_outside_the_loading_are_refused_and_an_invalid_loading_refuses_only_its_increments() {
        let found = problems("increments = 10\nframes = [0, 10, 11, -1]");
        let refused: Vec<(&str, &str)> = found.iter().map(|p| (p.field.as_str(), p.value.as_str())).collect();
        assert_eq!(refused, [("simulation.frames", "11"), ("simulation.frames", "-1")], "{found:?}");
        assert!(found[0].reason.contains("(0 to 10)"), "{}", found[0].reason);
        for bad in ["0", "-1", "10001"] {
            let found = problems(&format!("increments = {bad}\nframes = [0, 30, 120]"));
            let fields: Vec<&str> = found.iter().map(|p| p.field.as_str()).collect();
            assert_eq!(fields, ["simulation.increments"], "increments = {bad}: {found:?}");
            assert_eq!(found[0].value, bad);
        }
        let many = format!("frames = [{}]", vec!["0"; MAX_FRAMES + 1].join(", "));
        let found = problems(&many);
        assert_eq!(found.len(), 1, "{found:?}");
        assert_eq!((found[0].field.as_str(), found[0].value.as_str()), ("simulation.frames", "(1001 frames)"));
    }

    /// A tolerance below the coordinates' round-off never converges, and one near a step of L
    /// converges on anything: both are refused with the bound they break. Measured on this cell
    /// before the bounds: 1e-300 mm and 0.1 mm lost the path, 1e-12 mm and 1e-3 mm ran through.
    #[test]
    fn a_newton_tolerance_out_of_reach_or_too_coarse_is_refused() {
        for good in ["tolerance = 1e-12", "tolerance = 1e-3", "tolerance = 1e-9\nincrements = 1920"] {
            assert_eq!(problems(good), Vec::new(), "{good}");
        }
        for (bad, reason) in [
            ("tolerance = 1e-300", "below the round-off"),
            ("tolerance = 1e-13", "below the round-off"),
            ("tolerance = 0.01", "more than 1 % of the loading's steps of 0.170 mm"),
            ("tolerance = 1e-3\nincrements = 1920", "more than 1 % of the loading's steps of 0.011 mm"),
        ] {
            let found = problems(bad);
            assert_eq!(found.len(), 1, "{bad}: {found:?}");
            assert_eq!(found[0].field, "simulation.tolerance");
            assert!(found[0].reason.contains(reason), "{bad}: {}", found[0].reason);
        }
    }

    /// A loading end out of range is one problem, said in a number a person can read, and no
    /// count of steps is made up from it.
    #[test]
    fn an_end_far_out_of_range_is_one_readable_problem() {
        let found = problems("from = 1e300");
        assert_eq!(found.len(), 1, "{found:?}");
        assert_eq!((found[0].field.as_str(), found[0].value.as_str()), ("simulation.from", "1e300 mm"));
    }

    /// Panels stiffer than double precision can balance against the creases, or softer than
    /// anything that holds a shape, are refused with the field and its range, not run until the
    /// path is lost: K_b/K_f = 1e300 used to lose it in the first increment with the advice
    /// that the panels may be too soft.
    #[test]
    fn panel_stiffness_outside_the_modelled_range_is_refused() {
        for good in ["panel_modulus = 1e12\nbar_area = 1e6", "panel_modulus = 1e-3\nbar_area = 1e-3"] {
            assert_eq!(problems(good), Vec::new(), "{good}");
        }
        for (bad, field) in [
            ("panel_modulus = 1e300", "simulation.panel_modulus"),
            ("panel_modulus = 1e-30", "simulation.panel_modulus"),
            ("bar_area = 1e7", "simulation.bar_area"),
        ] {
            let found = problems(bad);
            assert_eq!(found.len(), 1, "{bad}: {found:?}");
            assert_eq!(found[0].field, field);
            assert!(found[0].reason.contains("the range morphcut models"), "{bad}: {}", found[0].reason);
        }
        let design =
            Design::from_toml("[pattern]\nalpha = 60\nbeta = 45\na = 25\nc = 20\nrest_psi = 60\n", "cell").unwrap();
        for (ratio, accepted) in [("1e12", true), ("1e-3", true), ("1e300", false), ("1e-9", false)] {
            let text = format!(
                "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\nbending_ratio = {ratio}\n"
            );
            let table: SimulationTable = toml::from_str(&text).unwrap();
            match SimulationSpec::from_table(&table, &design) {
                Ok(_) => assert!(accepted, "K_b/K_f = {ratio} passed"),
                Err(DesignError::Invalid(found)) => {
                    assert!(!accepted, "K_b/K_f = {ratio}: {found:?}");
                    assert_eq!(found.len(), 1, "{found:?}");
                    assert_eq!(found[0].field, "simulation.bending_ratio");
                }
                Err(other) => panic!("{other}"),
            }
        }
    }
}
