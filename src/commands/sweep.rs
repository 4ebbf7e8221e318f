//! `morphcut sweep`: a grid of full stability analyses over one or two design keys, in parallel,
//! written as `sweep.csv` and a phase map. On a sheet, each point is the rigid sheet's analysis:
//! whether it is multistable, how many states it holds, and the barrier to the state it reaches
//! first.

use super::Progress;
use crate::Error;
use crate::design::{Design, DesignError, DesignFile};
use crate::export::phase_map::{MapAxis, MapCell, PhaseMap, phase_map_svg};
use crate::export::{OutputFile, OutputKind, round_to, write_output};
use crate::mechanics::{AnalysisSettings, analyze};
use crate::mechanics::{EnergyModel, SheetModel, hinge_stiffness};
use rayon::prelude::*;
use std::path::Path;

/// Analysis settings of a sweep point: the default's refinement on fewer samples, which the
/// accuracy study shows loses nothing on smooth designs (`docs/accuracy.md`, N = 64).
pub const SWEEP_SETTINGS: AnalysisSettings = AnalysisSettings { samples: 64, tolerance: 1e-12 };

/// One varied key: `KEY=FROM:TO:COUNT`.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Dotted design key, e.g. `strings.modulus`.
    pub key: String,
    /// The values, evenly spaced from FROM to TO.
    pub values: Vec<f64>,
}

/// Most values on one axis.
pub const MAX_AXIS_POINTS: usize = 10_000;
/// Most points in a whole grid: at about 250 bytes of output each, the CSV and the phase map stay
/// under 100 MB.
pub const MAX_GRID_POINTS: usize = 250_000;

/// Parses `KEY=FROM:TO:COUNT`.
pub fn parse_axis(text: &str) -> Result<Axis, String> {
    let (key, range) = text.split_once('=').ok_or_else(|| format!("'{text}' is not KEY=FROM:TO:COUNT"))?;
    let parts: Vec<&str> = range.split(':').collect();
    let [from, to, count] = parts.as_slice() else { return Err(format!("'{range}' is not FROM:TO:COUNT")) };
    let number = |s: &str| s.trim().parse::<f64>().map_err(|_| format!("'{s}' is not a number"));
    let (from, to) = (number(from)?, number(to)?);
    if !(from.is_finite() && to.is_finite()) {
        return Err(format!("'{range}': FROM and TO must be finite numbers"));
    }
    if from == to {
        return Err(format!("'{range}': FROM and TO are equal; a sweep axis needs a range"));
    }
    let count: usize = match count.trim().parse::<u64>() {
        Ok(count) if (2..=MAX_AXIS_POINTS as u64).contains(&count) => count as usize,
        _ => return Err(format!("'{count}': COUNT must be a whole number from 2 to {MAX_AXIS_POINTS}")),
    };
    let values = (0..count).map(|k| grid_value(from, to, k as f64 / (count - 1) as f64)).collect();
    Ok(Axis { key: key.trim().to_string(), values })
}

/// Significant digits a sweep's inner values keep: the step 0.025 from 26.9 gives 26.925, not
/// 26.924999999999997, in the CSV and in the design analysed.
const GRID_SIGNIFICANT_DIGITS: usize = 12;

/// The value a fraction `t` of the way from `from` to `to`: the ends exactly, the values between
/// to [`GRID_SIGNIFICANT_DIGITS`]. Weighing the ends, not adding a difference, keeps every value
/// finite between finite ends of opposite sign near the largest `f64`.
fn grid_value(from: f64, to: f64, t: f64) -> f64 {
    if t == 0.0 {
        return from;
    }
    if t == 1.0 {
        return to;
    }
    let value = from * (1.0 - t) + to * t;
    format!("{value:.*e}", GRID_SIGNIFICANT_DIGITS - 1).parse().unwrap_or(value)
}

/// One grid point's result, or where the design is invalid there, why: [`PointResult`] or
/// [`InvalidPoint`].
pub type Point = Result<PointResult, InvalidPoint>;

/// Why a grid point has no result: the design's problems there, as `check` would name them
/// (`pattern.rest_psi = 95°: must be below psi_max …`), on one line.
#[derive(Debug, Clone, PartialEq)]
pub struct InvalidPoint(pub String);

impl InvalidPoint {
    fn of(error: &DesignError) -> InvalidPoint {
        let problems = match error {
            DesignError::Invalid(problems) => problems.iter().map(ToString::to_string).collect(),
            DesignError::Syntax(_) => vec![error.to_string()],
        };
        // One CSV field: every run of white space, line breaks included, a single space.
        InvalidPoint(problems.join("; ").split_whitespace().collect::<Vec<_>>().join(" "))
    }

    /// The reason as one CSV field, quoted (RFC 4180): it holds commas and may hold quotes.
    fn csv_field(&self) -> String {
        format!("\"{}\"", self.0.replace('"', "\"\""))
    }
}

/// One grid point's analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointResult {
    /// Whether the cell snaps; for a sheet, whether it holds more than one state.
    pub bistable: bool,
    /// How many stable states.
    pub states: usize,
    /// Forward and reverse barrier heights (N*mm), `None` when there is no barrier (one stable
    /// state); for a sheet, those of the state the expanded sheet reaches first.
    pub barrier: Option<[f64; 2]>,
    /// Force extremes min and max (N); 0 for a sheet, whose CSV has no force columns.
    pub force: [f64; 2],
}

impl PointResult {
    /// The cell's stability analysis at a point.
    fn of_cell(design: &Design) -> PointResult {
        let stability = analyze(&EnergyModel::of(design), &SWEEP_SETTINGS);
        PointResult {
            bistable: stability.is_bistable(),
            states: stability.stable_states.len(),
            barrier: stability.barrier.map(|b| [b.forward, b.reverse]),
            force: [stability.force_min.value, stability.force_max.value],
        }
    }

    /// The rigid sheet's analysis at a point.
    fn of_sheet(design: &Design) -> PointResult {
        let analysis = SheetModel::of(design).analyze();
        let first = analysis.first_reached.and_then(|k| analysis.barriers.iter().find(|b| b.to == k));
        PointResult {
            bistable: analysis.states.len() > 1,
            states: analysis.states.len(),
            barrier: first.map(|b| [b.forward, b.reverse]),
            force: [0.0, 0.0],
        }
    }
}

/// The design's keys that take whole numbers only: a sheet's size.
const WHOLE_NUMBER_KEYS: [&str; 2] = ["tessellation.rows", "tessellation.columns"];

/// Sets the dotted `key` of a parsed design table to `value`.
fn set_key(table: &mut toml::Table, key: &str, value: f64) -> Result<(), String> {
    let mut parts = key.split('.').peekable();
    let mut current = table;
    while let Some(part) = parts.next() {
        if parts.peek().is_none() {
            current.insert(part.to_string(), toml::Value::Float(value));
            return Ok(());
        }
        let entry = current.entry(part.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
        current = entry.as_table_mut().ok_or_else(|| format!("{part} in {key} is not a table"))?;
    }
    Err(format!("'{key}' is not a key"))
}

/// Evaluates the grid over `axes` (one or two) for the design in `source`.
pub fn sweep_grid(source: &str, name: &str, axes: &[Axis], progress: Progress) -> Result<Vec<Point>, Error> {
    let base: toml::Table = toml::from_str(source).map_err(|err| Error::Design {
        path: name.into(),
        source: crate::design::DesignError::Syntax(err.to_string()),
    })?;
    // A misspelt key fails on every point: catch it once, up front.
    for axis in axes {
        if WHOLE_NUMBER_KEYS.contains(&axis.key.as_str()) {
            return Err(Error::Usage(format!(
                "--vary {}: takes whole numbers, and a sweep steps evenly through real ones; check each size \
                 with `morphcut check`",
                axis.key
            )));
        }
        let mut probe = base.clone();
        set_key(&mut probe, &axis.key, axis.values[0]).map_err(|err| Error::Usage(format!("--vary {err}")))?;
        let file: DesignFile = toml::Value::Table(probe).try_into().map_err(|err: toml::de::Error| {
            Error::Usage(format!("--vary {}: not a numeric design key: {}", axis.key, err.message()))
        })?;
        // A key every row overrides varies nothing: each point would be the same design.
        if let Some(key) = axis.key.strip_prefix("strings.")
            && file.tessellation.strings.sets(key)
        {
            return Err(Error::Usage(format!(
                "--vary {0}: tessellation.strings.{key} gives every row its own value, so {0} changes nothing; \
                 sweep a design without the per-row list, or tune one row (`morphcut tune --row`)",
                axis.key
            )));
        }
    }
    let count: usize = axes.iter().map(|a| a.values.len()).product();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let point = |index: usize| -> Point {
        let mut table = base.clone();
        let mut rest = index;
        for axis in axes.iter().rev() {
            let k = rest % axis.values.len();
            rest /= axis.values.len();
            // Every key was set on the probe above, so this cannot fail; say so if it does.
            set_key(&mut table, &axis.key, axis.values[k]).map_err(InvalidPoint)?;
        }
        let file = toml::Value::Table(table)
            .try_into::<DesignFile>()
            .map_err(|err| InvalidPoint::of(&DesignError::Syntax(err.message().to_string())))?;
        let design = Design::from_file(file, name).map_err(|err| InvalidPoint::of(&err))?;
        let result = if design.tessellation().is_sheet() {
            PointResult::of_sheet(&design)
        } else {
            PointResult::of_cell(&design)
        };
        // A point whose analysis is not finite lies outside the model.
        if result.barrier.iter().flatten().chain(&result.force).all(|v| v.is_finite()) {
            Ok(result)
        } else {
            Err(InvalidPoint("the analysis gives a number that is not finite here".into()))
        }
    };
    let results = (0..count)
        .into_par_iter()
        .map(|index| {
            let result = point(index);
            progress(done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1, count);
            result
        })
        .collect();
    Ok(results)
}

/// The grid as CSV: a column per varied key, then the verdict, barriers and force extremes (for a
/// `sheet`, whether it is multistable, its count of states and the barriers to the state reached
/// first), and last why the design is invalid there; invalid points have empty result columns,
/// valid ones an empty last column, and points with no barrier empty barrier columns.
pub fn to_csv(axes: &[Axis], results: &[Point], sheet: bool) -> String {
    let mut out = axes.iter().map(|a| a.key.clone()).collect::<Vec<_>>().join(",");
    out += if sheet {
        ",multistable,stable_states,barrier_forward,barrier_reverse,invalid\n"
    } else {
        ",bistable,barrier_forward,barrier_reverse,force_min,force_max,invalid\n"
    };
    for (index, result) in results.iter().enumerate() {
        let mut rest = index;
        let mut coords = vec![0.0; axes.len()];
        for (slot, axis) in coords.iter_mut().zip(axes).rev() {
            *slot = axis.values[rest % axis.values.len()];
            rest /= axis.values.len();
        }
        let keys: Vec<String> = coords.iter().map(|v| format!("{v}")).collect();
        // No barrier, no number: empty barrier columns, not a height of zero.
        // A force that rounds to zero writes 0.000000000, not -0.000000000.
        let force = |f: f64| format!("{:.9}", round_to(f, 9));
        let barriers = |r: &PointResult| r.barrier.map_or(",".to_string(), |[f, b]| format!("{f:.9},{b:.9}"));
        let tail = match result {
            Ok(r) if sheet => format!("{},{},{},", r.bistable, r.states, barriers(r)),
            Ok(r) => format!("{},{},{},{},", r.bistable, barriers(r), force(r.force[0]), force(r.force[1])),
            Err(why) if sheet => format!(",,,,{}", why.csv_field()),
            Err(why) => format!(",,,,,{}", why.csv_field()),
        };
        out += &format!("{},{tail}\n", keys.join(","));
    }
    out
}

/// The unit of a design key, for axis labels (the design file's units).
fn unit_of(key: &str) -> &'static str {
    match key.rsplit('.').next().unwrap_or("") {
        "alpha" | "beta" | "rest_psi" => "deg",
        "a" | "c" | "rest_length" | "thickness" | "kerf" | "spacing" | "hinge_width" | "hinge_length" | "tab_depth"
        | "anchor_inset" | "anchor_hole" | "cover_thickness" => "mm",
        "modulus" | "panel_modulus" => "MPa",
        "area" => "mm^2",
        "k_f" => "N*mm/(mm*rad)",
        _ => "",
    }
}

fn axis_label(key: &str) -> String {
    match unit_of(key) {
        "" => key.to_string(),
        unit => format!("{key} ({unit})"),
    }
}

/// The phase map of the grid: its axes with their units, a cell per point.
pub fn phase_map(axes: &[Axis], results: &[Point], design_point: Option<&[f64]>, sheet: bool) -> Result<String, Error> {
    let axis = |axis: &Axis| MapAxis { label: axis_label(&axis.key), values: axis.values.clone() };
    let cells = results
        .iter()
        .map(|result| match result {
            Err(_) => MapCell::Invalid,
            Ok(r) if r.bistable => MapCell::Bistable(r.barrier.map(|[forward, _]| forward)),
            Ok(_) => MapCell::Monostable,
        })
        .collect();
    let map = PhaseMap {
        x: axis(&axes[0]),
        y: axes.get(1).map(axis),
        cells,
        design_point: design_point.map(<[f64]>::to_vec),
        labels: if sheet {
            ["multistable: first barrier".into(), "one state".into(), "expanded not stable".into()]
        } else {
            ["bistable: forward barrier".into(), "monostable".into(), "no barrier".into()]
        },
    };
    phase_map_svg(&map).map_err(Error::Output)
}

/// The design's own value of a dotted key, for marking it on the map: as written, or the default
/// the design takes when the file omits it; `None` for a key with no single value.
pub fn design_value(source: &str, key: &str, design: &Design) -> Option<f64> {
    let file: DesignFile = toml::from_str(source).ok()?;
    let filled = toml::Value::try_from(&file).ok()?;
    let mut value = Some(&filled);
    for part in key.split('.') {
        value = value.and_then(|v| v.get(part));
    }
    match (value, key) {
        (Some(toml::Value::Float(f)), _) => Some(*f),
        (Some(toml::Value::Integer(i)), _) => Some(*i as f64),
        // Omitted keys with derived defaults: W_s = W0, K_f from Eq. 22.
        (None, "strings.rest_length") => Some(EnergyModel::of(design).strings().rest_length),
        (None, "hinges.k_f") => Some(hinge_stiffness(design)),
        _ => None,
    }
}

/// Runs `sweep`: evaluates, writes `sweep.csv` and `phase-map.svg` into `dir`.
pub fn sweep(
    design: &Design,
    source: &str,
    axes: &[Axis],
    dir: &Path,
    progress: Progress,
    out: &mut dyn std::io::Write,
) -> Result<(), Error> {
    if axes.is_empty() || axes.len() > 2 {
        return Err(Error::Usage("give one or two --vary KEY=FROM:TO:COUNT".into()));
    }
    if axes.len() == 2 && axes[0].key == axes[1].key {
        return Err(Error::Usage(format!("--vary {} is given twice; vary two different keys", axes[0].key)));
    }
    let points = axes.iter().map(|axis| axis.values.len()).product::<usize>();
    if points > MAX_GRID_POINTS {
        return Err(Error::Usage(format!(
            "the grid has {points} points; morphcut sweeps at most {MAX_GRID_POINTS} (for example 500 x 500)"
        )));
    }
    let sheet = design.tessellation().is_sheet();
    let start = std::time::Instant::now();
    let results = sweep_grid(source, design.name(), axes, progress)?;
    let elapsed = start.elapsed();
    let point: Option<Vec<f64>> = axes.iter().map(|a| design_value(source, &a.key, design)).collect();
    let files = [
        OutputFile::new("sweep.csv", "csv", "sweep", to_csv(axes, &results, sheet).into_bytes()),
        OutputFile::new(
            "phase-map.svg",
            "svg",
            "sweep",
            phase_map(axes, &results, point.as_deref(), sheet)?.into_bytes(),
        ),
    ];
    write_output(dir, OutputKind::Sweep, design.name(), &files)?;
    let bistable = results.iter().flatten().filter(|r| r.bistable).count();
    let invalid = results.iter().filter(|r| r.is_err()).count();
    let (many, one) = if sheet { ("multistable", "with one state") } else { ("bistable", "monostable") };
    // The first invalid point's reason, so that a sweep of gaps says why without the CSV.
    let why = match results.iter().find_map(|r| r.as_ref().err()) {
        Some(InvalidPoint(reason)) => format!(" (the CSV's column invalid says why; the first: {reason})"),
        None => String::new(),
    };
    let text = format!(
        "morphcut sweep: {} points in {:.2} s: {bistable} {many}, {} {one}, {invalid} invalid{why}\nwrote sweep.csv and phase-map.svg to {}\n",
        results.len(),
        elapsed.as_secs_f64(),
        results.len() - bistable - invalid,
        dir.display()
    );
    out.write_all(text.as_bytes()).map_err(|source| Error::Io { path: "<stdout>".into(), source })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An invalid point's reason is one CSV field: quoted, its quotes doubled, its lines joined.
    #[test]
    fn an_invalid_points_reason_is_one_csv_field() {
        let error = DesignError::Syntax("unknown key \"k\", line 2\n  |\n2 | k = 1".into());
        let field = InvalidPoint::of(&error).csv_field();
        assert_eq!(field, r#""unknown key ""k"", line 2 | 2 | k = 1""#);
    }

    #[test]
    fn an_axis_reads_as_its_steps_and_ends_where_it_was_told() {
        let axis = parse_axis("strings.rest_length=26.9:27.1:9").unwrap();
        let printed: Vec<String> = axis.values.iter().map(|v| v.to_string()).collect();
        assert_eq!(printed, ["26.9", "26.925", "26.95", "26.975", "27", "27.025", "27.05", "27.075", "27.1"]);
        let axis = parse_axis("strings.rest_length=27.1:-9.55:2").unwrap();
        assert_eq!(axis.values, [27.1, -9.55], "27.1 + (-9.55 - 27.1) ends at -9.550000000000004");
    }

    #[test]
    fn an_axis_between_the_largest_numbers_stays_finite() {
        let axis = parse_axis("strings.modulus=-1.7e308:1.7e308:5").unwrap();
        assert!(axis.values.iter().all(|v| v.is_finite()), "{:?}", axis.values);
        assert_eq!(axis.values[2], 0.0);
    }
}
