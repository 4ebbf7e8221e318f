//! `morphcut tune`: the band length, stiffness or cross-section that gives a wanted barrier or
//! snap force, solved by bracketing, and written back into the design file with its comments.
//! On a sheet, the barrier to or from one stable state (chosen by its reverted rows), adjusting
//! one row's bands or every row's.

use crate::Error;
use crate::design::{Design, DesignError, DesignFile, FieldError, readable};
use crate::mechanics::{AnalysisSettings, EnergyModel, SheetModel, analyze};
use crate::numerics::{bisect, find_root, minimize_sampled};
use std::io::Write;
use std::path::Path;

/// Samples of the adjusted parameter's range before bracketing.
const SCAN_SAMPLES: usize = 80;
/// Relative tolerance on the adjusted parameter: the target is then met to far better than 1e-6.
const PARAMETER_REL_TOL: f64 = 1e-13;

/// What to aim at.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TargetKind {
    /// Forward barrier height (N*mm): the energy to snap from rest.
    Barrier,
    /// Reverse barrier height (N*mm): the energy to snap back.
    ReverseBarrier,
    /// Peak push force from rest (N), |force.min|.
    SnapForce,
}

impl TargetKind {
    /// What it is called in the report, as a person would say it.
    fn name(self) -> &'static str {
        match self {
            TargetKind::Barrier => "barrier",
            TargetKind::ReverseBarrier => "reverse barrier",
            TargetKind::SnapForce => "snap force",
        }
    }
}

/// The design key to adjust.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Adjust {
    /// strings.rest_length (mm).
    RestLength,
    /// strings.modulus (MPa).
    Modulus,
    /// strings.area (mm^2).
    Area,
}

impl Adjust {
    fn key(self) -> &'static str {
        match self {
            Adjust::RestLength => "rest_length",
            Adjust::Modulus => "modulus",
            Adjust::Area => "area",
        }
    }
}

/// What to tune: the target, the key adjusted and, on a sheet, the row and the state.
#[derive(Debug, Clone, PartialEq)]
pub struct TuneRequest {
    /// The metric aimed at.
    pub kind: TargetKind,
    /// Its wanted value (N*mm or N).
    pub target: f64,
    /// The strings key adjusted.
    pub adjust: Adjust,
    /// On a sheet, the row (index from 0) whose key (`tessellation.strings.KEY[row]`) is
    /// adjusted; `None` adjusts `strings.KEY`, which every row without an override of it follows.
    pub row: Option<usize>,
    /// On a sheet, the stable state aimed at, by its reverted rows (indices from 0; its first
    /// minimum).
    pub state: Option<Vec<usize>>,
}

impl TuneRequest {
    /// The adjusted key as the design file spells it, with the row as a person numbers it.
    fn key(&self) -> String {
        match self.row {
            Some(row) => format!("tessellation.strings.{}[{row}] (row {})", self.adjust.key(), row + 1),
            None => format!("strings.{}", self.adjust.key()),
        }
    }
}

/// What `tune` found.
#[derive(Debug, Clone, PartialEq)]
pub struct TuneResult {
    /// The adjusted value (mm, MPa or mm²).
    pub value: f64,
    /// The metric there.
    pub achieved: f64,
    /// Whether the target is met.
    pub reached: bool,
}

/// Relative agreement with the target that counts as reaching it, checked by a full analysis.
pub const TARGET_REL_TOL: f64 = 1e-6;

/// The design of `file` with the adjusted key at `value`, validated like any design: `None`
/// where the value leaves the design's valid range. A row's key is set in its row's entry of the
/// override array, which starts from every row's current value (`rows`) where the file has none.
fn with_value(file: &DesignFile, name: &str, request: &TuneRequest, rows: &[f64], value: f64) -> Option<Design> {
    let mut file = file.clone();
    match request.row {
        Some(row) => {
            let overrides = &mut file.tessellation.strings;
            let array = match request.adjust {
                Adjust::RestLength => &mut overrides.rest_length,
                Adjust::Modulus => &mut overrides.modulus,
                Adjust::Area => &mut overrides.area,
            };
            let values = array.get_or_insert_with(|| rows.to_vec());
            *values.get_mut(row)? = value;
        }
        None => match request.adjust {
            Adjust::RestLength => file.strings.rest_length = Some(value),
            Adjust::Modulus => file.strings.modulus = value,
            Adjust::Area => file.strings.area = value,
        },
    }
    Design::from_file(file, name).ok()
}

/// Every row's current value of the adjusted key (mm, MPa or mm²), row 1 first.
fn row_values(design: &Design, adjust: Adjust) -> Vec<f64> {
    let rest_width = {
        let cell = crate::pattern::MorphCell::of(design.pattern());
        cell.at(cell.rest_s()).width
    };
    design
        .tessellation()
        .row_strings
        .iter()
        .map(|strings| match adjust {
            Adjust::RestLength => strings.rest_length.unwrap_or(rest_width),
            Adjust::Modulus => strings.modulus,
            Adjust::Area => strings.area,
        })
        .collect()
}

/// The target's metric for `design`, from the full stability analysis; `None` when the cell is not
/// bistable, where no barrier or snap exists to tune (the barrier drops to nothing at the
/// bistability limit, which is never a solution).
fn metric(design: &Design, request: &TuneRequest, settings: &AnalysisSettings) -> Option<f64> {
    if let Some(state) = &request.state {
        return sheet_metric(design, request.kind, state);
    }
    let kind = request.kind;
    let stability = analyze(&EnergyModel::of(design), settings);
    let barrier = stability.barrier.as_ref()?;
    let value = match kind {
        TargetKind::Barrier => barrier.forward,
        TargetKind::ReverseBarrier => barrier.reverse,
        TargetKind::SnapForce => -stability.force_min.value,
    };
    value.is_finite().then_some(value)
}

/// The barrier from the expanded sheet to the first stable state with exactly `reverted` rows
/// reverted (forward), or back from it (reverse), in the rigid sheet model; `None` when the sheet
/// has no such state.
fn sheet_metric(design: &Design, kind: TargetKind, reverted: &[usize]) -> Option<f64> {
    let analysis = SheetModel::of(design).analyze();
    let k = analysis.states.iter().position(|state| state.reverted_rows == reverted)?;
    let barrier = analysis.barriers.iter().find(|barrier| barrier.to == k)?;
    let value = match kind {
        TargetKind::Barrier => barrier.forward,
        TargetKind::ReverseBarrier => barrier.reverse,
        TargetKind::SnapForce => return None,
    };
    value.is_finite().then_some(value)
}

/// Solves `metric(adjusted design) = target` over the physical range of the adjusted key.
///
/// The range is scanned; every pair of neighbouring bistable samples between which the metric
/// crosses the target is refined with Brent's method, and each root is kept only if a full
/// analysis there is bistable and meets the target to [`TARGET_REL_TOL`]. The verified root
/// nearest the design's current value wins. Otherwise the closest bistable value is returned
/// with `reached = false`, or `None` when no value in the range makes the cell bistable.
pub fn solve(
    design: &Design,
    source: &str,
    request: &TuneRequest,
    settings: &AnalysisSettings,
) -> Result<Option<TuneResult>, Error> {
    let (adjust, target) = (request.adjust, request.target);
    let file: DesignFile = toml::from_str(source).map_err(|err| Error::Design {
        path: design.name().to_string(),
        source: DesignError::Syntax(err.to_string()),
    })?;
    if request.row.is_none() && file.tessellation.strings.sets(adjust.key()) {
        return Err(Error::Usage(format!(
            "tessellation.strings.{0} gives every row its own value, so strings.{0} changes nothing: choose a row with --row",
            adjust.key()
        )));
    }
    let model = EnergyModel::of(design);
    let cell = model.cell();
    let rows = row_values(design, adjust);
    let current = match (request.row, adjust) {
        (Some(row), _) => rows[row],
        (None, Adjust::RestLength) => model.strings().rest_length,
        (None, Adjust::Modulus) => design.strings().modulus,
        (None, Adjust::Area) => design.strings().area,
    };
    // Rest lengths from a quarter of W0 up to W1 (never taut beyond), in plain steps; stiffness
    // and area over six decades, in logarithmic steps.
    let (lo, hi, log) = match adjust {
        Adjust::RestLength => (0.25 * cell.at(cell.rest_s()).width, cell.max_width(), false),
        Adjust::Modulus | Adjust::Area => (current * 1e-3, current * 1e3, true),
    };
    let to_value = |t: f64| if log { (lo.ln() + t * (hi.ln() - lo.ln())).exp() } else { lo + t * (hi - lo) };
    let achieved_at = |t: f64| {
        with_value(&file, design.name(), request, &rows, to_value(t)).and_then(|d| metric(&d, request, settings))
    };
    let gap = |t: f64| achieved_at(t).map_or(f64::NAN, |value| value - target);
    let ts: Vec<f64> = (0..=SCAN_SAMPLES).map(|k| k as f64 / SCAN_SAMPLES as f64).collect();
    let gaps: Vec<f64> = ts.iter().map(|&t| gap(t)).collect();
    let meets = |achieved: f64| (achieved - target).abs() <= TARGET_REL_TOL * target;
    let mut roots = Vec::new();
    for k in 0..SCAN_SAMPLES {
        // Where the scan steps out of the bistable range, its edge between the two samples is
        // where the reverse barrier vanishes: a target below the last sample's lies beyond it.
        let (a, g_a, b, g_b) = match (gaps[k].is_finite(), gaps[k + 1].is_finite()) {
            (true, true) => (ts[k], gaps[k], ts[k + 1], gaps[k + 1]),
            (true, false) => {
                let edge = bisect(ts[k], ts[k + 1], PARAMETER_REL_TOL, |t| gap(t).is_finite());
                (ts[k], gaps[k], edge, gap(edge))
            }
            (false, true) => {
                let edge = bisect(ts[k + 1], ts[k], PARAMETER_REL_TOL, |t| gap(t).is_finite());
                (edge, gap(edge), ts[k + 1], gaps[k + 1])
            }
            (false, false) => continue,
        };
        if g_a * g_b > 0.0 {
            continue;
        }
        let t = if g_a == 0.0 { a } else { find_root(gap, a, b, g_a, g_b, PARAMETER_REL_TOL) };
        if let Some(achieved) = achieved_at(t).filter(|&achieved| meets(achieved)) {
            roots.push(TuneResult { value: to_value(t), achieved, reached: true });
        }
    }
    let nearest = roots.into_iter().min_by(|a, b| (a.value - current).abs().total_cmp(&(b.value - current).abs()));
    if nearest.is_some() {
        return Ok(nearest);
    }
    let distances: Vec<f64> = gaps.iter().map(|g| g.abs()).collect();
    let Some((t, _)) = minimize_sampled(|t| gap(t).abs(), &ts, &distances, PARAMETER_REL_TOL) else {
        return Ok(None);
    };
    Ok(achieved_at(t).map(|achieved| TuneResult { value: to_value(t), achieved, reached: meets(achieved) }))
}

/// `design`'s TOML `source` with the adjusted key set to `value`, comments and key order kept:
/// `strings.<key>`, or a row's entry of `tessellation.strings.<key>`, which is written with every
/// row's current value (`rows`) where the file has no such array.
pub fn edited_source(source: &str, request: &TuneRequest, rows: &[f64], value: f64) -> Result<String, DesignError> {
    let mut document: toml_edit::DocumentMut =
        source.parse().map_err(|err: toml_edit::TomlError| DesignError::Syntax(err.to_string()))?;
    let adjust = request.adjust;
    if let Some(row) = request.row {
        let not_a_table = |field: &str| {
            DesignError::Invalid(vec![FieldError {
                field: field.into(),
                value: String::new(),
                reason: "must be a table to be tuned".into(),
            }])
        };
        let sheet = document
            .entry("tessellation")
            .or_insert(toml_edit::table())
            .as_table_like_mut()
            .ok_or_else(|| not_a_table("tessellation"))?;
        let strings = sheet
            .entry("strings")
            .or_insert(toml_edit::table())
            .as_table_like_mut()
            .ok_or_else(|| not_a_table("tessellation.strings"))?;
        let existing = strings.get_mut(adjust.key()).and_then(|item| item.as_array_mut());
        match existing {
            Some(array) if row < array.len() => {
                let decor = array.get(row).map(|v| v.decor().clone());
                array.replace(row, value);
                if let (Some(decor), Some(v)) = (decor, array.get_mut(row)) {
                    *v.decor_mut() = decor;
                }
            }
            _ => {
                let mut array = toml_edit::Array::new();
                for (k, &current) in rows.iter().enumerate() {
                    array.push(if k == row { value } else { current });
                }
                strings.insert(adjust.key(), toml_edit::value(array));
            }
        }
        return Ok(document.to_string());
    }
    let strings = document.entry("strings").or_insert(toml_edit::table());
    let Some(table) = strings.as_table_like_mut() else {
        return Err(DesignError::Invalid(vec![FieldError {
            field: "strings".into(),
            value: strings.to_string(),
            reason: "must be a table to be tuned".into(),
        }]));
    };
    match table.get_mut(adjust.key()) {
        Some(item) => {
            // Replace the number, keep the comment and spacing around it.
            let decor = item.as_value().map(|v| v.decor().clone());
            *item = toml_edit::value(value);
            if let (Some(decor), Some(v)) = (decor, item.as_value_mut()) {
                *v.decor_mut() = decor;
            }
        }
        None => {
            table.insert(adjust.key(), toml_edit::value(value));
        }
    }
    Ok(document.to_string())
}

/// Runs `tune`: solves, reports to `out`, and writes the tuned design to `new_file` when given
/// (never over an existing file).
pub fn tune(
    design: &Design,
    source: &str,
    request: &TuneRequest,
    new_file: Option<&Path>,
    settings: &AnalysisSettings,
    out: &mut dyn Write,
) -> Result<TuneResult, Error> {
    check_request(design, request)?;
    let (kind, target, adjust) = (request.kind, request.target, request.adjust);
    if !(target.is_finite() && target > 0.0) {
        return Err(Error::Usage(format!(
            "--target = {}: must be a positive number (N*mm for barriers, N for the snap force)",
            readable(target)
        )));
    }
    let unit = if kind == TargetKind::SnapForce { "N" } else { "N*mm" };
    let key_unit = match adjust {
        Adjust::RestLength => "mm",
        Adjust::Modulus => "MPa",
        Adjust::Area => "mm^2",
    };
    let key = request.key();
    // What the tuned value must keep, said after "makes" and after "while".
    let (makes, keeping) = if request.state.is_some() {
        ("the sheet have that stable state", "keeping that stable state of the sheet")
    } else {
        ("the cell bistable", "keeping the cell bistable")
    };
    let Some(result) = solve(design, source, request, settings)? else {
        return Err(Error::TargetUnreachable(format!(
            "no value of {key} in the range tuned makes {makes}, so no {} can be set; see `morphcut check`",
            kind.name()
        )));
    };
    let state = match &request.state {
        Some(rows) => format!(" of the state with {}", crate::report::reverted_rows_label(rows)),
        None => String::new(),
    };
    // A value that misses the target prints with the decimals that show it missing.
    let decimals = if result.reached { 6 } else { crate::report::decimals_to_tell_apart(result.achieved, target, 6) };
    let mut text = format!(
        "morphcut tune: {}\n  target   {}{state} = {} {unit}\n  {key} = {:.6} {key_unit} gives {:.decimals$} {unit}\n",
        design.name(),
        kind.name(),
        readable(target),
        result.value,
        result.achieved
    );
    if let Some(path) = new_file.filter(|_| result.reached) {
        let edited = edited_source(source, request, &row_values(design, adjust), result.value)
            .map_err(|source| Error::Design { path: "<design>".into(), source })?;
        // The file written must give the target itself, read back as `check` will read it.
        let written = Design::from_toml(&edited, design.name())
            .map_err(|source| Error::Design { path: path.display().to_string(), source })?;
        let achieved = metric(&written, request, settings);
        if !achieved.is_some_and(|value| (value - target).abs() <= TARGET_REL_TOL * target) {
            return Err(Error::TargetUnreachable(format!(
                "the tuned design, written out, gives {} instead of {} {unit}; nothing written",
                achieved.map_or("no value".to_string(), |value| format!("{value:.6} {unit}")),
                readable(target)
            )));
        }
        crate::safe_fs::write_new_file(path, edited.as_bytes()).map_err(|source| {
            if source.kind() == std::io::ErrorKind::AlreadyExists {
                Error::Output(format!("{} exists; refusing to replace it: choose another --out", path.display()))
            } else if source.kind() == std::io::ErrorKind::NotFound {
                Error::Output(format!(
                    "{}: its folder does not exist; morphcut creates no folders for --out: create it or choose another",
                    path.display()
                ))
            } else {
                Error::Io { path: path.into(), source }
            }
        })?;
        text += &format!("  wrote {}\n", path.display());
    }
    out.write_all(text.as_bytes()).map_err(|source| Error::Io { path: "<stdout>".into(), source })?;
    if result.reached {
        Ok(result)
    } else {
        Err(Error::TargetUnreachable(format!(
            "the target {} {unit} cannot be reached by adjusting {key} while {keeping}; the closest is {:.decimals$} {unit} at {key} = {:.6} {key_unit}",
            readable(target),
            result.achieved,
            result.value
        )))
    }
}

/// Refuses a request that does not fit the design: a state or a row on a single cell, a sheet
/// without a state, a row past the last, a snap force on a sheet.
fn check_request(design: &Design, request: &TuneRequest) -> Result<(), Error> {
    let sheet = design.tessellation();
    let usage = |message: String| Err(Error::Usage(message));
    match (&request.state, sheet.is_sheet()) {
        (Some(_), false) => return usage("--state: the design is one cell; --state chooses a sheet's state".into()),
        (None, true) => {
            return usage(format!(
                "tessellation = {} x {}: tune a sheet's state, e.g. --state 1,3 (its reverted rows, as `morphcut check` lists them)",
                sheet.rows, sheet.columns
            ));
        }
        _ => {}
    }
    if let Some(state) = &request.state {
        if let Some(&row) = state.iter().find(|&&row| row >= sheet.rows) {
            return usage(format!("--state {}: the sheet has rows 1 to {}", row + 1, sheet.rows));
        }
        if state.windows(2).any(|pair| pair[0] >= pair[1]) {
            let typed: Vec<String> = state.iter().map(|row| (row + 1).to_string()).collect();
            return usage(format!("--state {}: list each reverted row once, in ascending order", typed.join(",")));
        }
        if state.is_empty() {
            return usage("--state: the expanded sheet has no barrier of its own; name the reverted rows".into());
        }
        if request.kind == TargetKind::SnapForce {
            return usage("--target snap_force: on a sheet, tune barrier or reverse_barrier".into());
        }
    }
    match request.row {
        Some(_) if !sheet.is_sheet() => usage("--row: the design is one cell; --row chooses a sheet's row".into()),
        Some(row) if row >= sheet.rows => usage(format!("--row {}: the sheet has rows 1 to {}", row + 1, sheet.rows)),
        _ => Ok(()),
    }
}

/// Parses a row as a person numbers it, from 1 (R1 on the pieces), into its index from 0.
pub fn parse_row(text: &str) -> Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(row) if row >= 1 => Ok(row - 1),
        _ => Err(format!("'{text}' is not a row: rows are numbered from 1, as on the pieces (R1)")),
    }
}

/// Parses `--target KIND=VALUE`, with KIND one of `barrier`, `reverse_barrier`, `snap_force`.
pub fn parse_target(text: &str) -> Result<(TargetKind, f64), String> {
    let (kind, value) = text.split_once('=').ok_or_else(|| format!("'{text}' is not KIND=VALUE, e.g. barrier=40"))?;
    let kind = match kind.trim() {
        "barrier" => TargetKind::Barrier,
        "reverse_barrier" => TargetKind::ReverseBarrier,
        "snap_force" => TargetKind::SnapForce,
        other => return Err(format!("unknown target '{other}': use barrier, reverse_barrier or snap_force")),
    };
    let value: f64 = value.trim().parse().map_err(|_| format!("'{value}' is not a number"))?;
    Ok((kind, value))
}
