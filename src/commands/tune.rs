//! `morphcut tune`: the band length, stiffness or cross-section that gives a wanted barrier or
//! snap force, solved by bracketing, and written back into the design file with its comments.

use crate::Error;
use crate::design::{Design, DesignError, DesignFile, FieldError};
use crate::mechanics::EnergyModel;
use crate::mechanics::{AnalysisSettings, analyze};
use crate::numerics::{find_root, minimize_sampled};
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
/// where the value leaves the design's valid range.
fn with_value(file: &DesignFile, name: &str, adjust: Adjust, value: f64) -> Option<Design> {
    let mut file = file.clone();
    match adjust {
        Adjust::RestLength => file.strings.rest_length = Some(value),
        Adjust::Modulus => file.strings.modulus = value,
        Adjust::Area => file.strings.area = value,
    }
    Design::from_file(file, name).ok()
}

/// The target's metric for `design`, from the full stability analysis; `None` when the cell is not
/// bistable, where no barrier or snap exists to tune (the barrier drops to nothing at the
/// bistability limit, which is never a solution).
fn metric(design: &Design, kind: TargetKind, settings: &AnalysisSettings) -> Option<f64> {
    let stability = analyze(&EnergyModel::of(design), settings);
    let barrier = stability.barrier.as_ref()?;
    let value = match kind {
        TargetKind::Barrier => barrier.forward,
        TargetKind::ReverseBarrier => barrier.reverse,
        TargetKind::SnapForce => -stability.force_min.value,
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
    kind: TargetKind,
    target: f64,
    adjust: Adjust,
    settings: &AnalysisSettings,
) -> Result<Option<TuneResult>, Error> {
    let file: DesignFile = toml::from_str(source).map_err(|err| Error::Design {
        path: design.name().to_string(),
        source: DesignError::Syntax(err.to_string()),
    })?;
    let model = EnergyModel::of(design);
    let cell = model.cell();
    let current = match adjust {
        Adjust::RestLength => model.strings().rest_length,
        Adjust::Modulus => design.strings().modulus,
        Adjust::Area => design.strings().area,
    };
    // Rest lengths from a quarter of W0 up to W1 (never taut beyond), in plain steps; stiffness
    // and area over six decades, in logarithmic steps.
    let (lo, hi, log) = match adjust {
        Adjust::RestLength => (0.25 * cell.at(cell.rest_s()).width, cell.max_width(), false),
        Adjust::Modulus | Adjust::Area => (current * 1e-3, current * 1e3, true),
    };
    let to_value = |t: f64| if log { (lo.ln() + t * (hi.ln() - lo.ln())).exp() } else { lo + t * (hi - lo) };
    let achieved_at =
        |t: f64| with_value(&file, design.name(), adjust, to_value(t)).and_then(|d| metric(&d, kind, settings));
    let gap = |t: f64| achieved_at(t).map_or(f64::NAN, |value| value - target);
    let ts: Vec<f64> = (0..=SCAN_SAMPLES).map(|k| k as f64 / SCAN_SAMPLES as f64).collect();
    let gaps: Vec<f64> = ts.iter().map(|&t| gap(t)).collect();
    let meets = |achieved: f64| (achieved - target).abs() <= TARGET_REL_TOL * target;
    let mut roots = Vec::new();
    for k in 0..SCAN_SAMPLES {
        let (g0, g1) = (gaps[k], gaps[k + 1]);
        if !(g0.is_finite() && g1.is_finite()) || g0 * g1 > 0.0 {
            continue;
        }
        let t = if g0 == 0.0 { ts[k] } else { find_root(gap, ts[k], ts[k + 1], g0, g1, PARAMETER_REL_TOL) };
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

/// `design`'s TOML `source` with `strings.<key>` set to `value`, comments and key order kept.
pub fn edited_source(source: &str, adjust: Adjust, value: f64) -> Result<String, DesignError> {
    let mut document: toml_edit::DocumentMut =
        source.parse().map_err(|err: toml_edit::TomlError| DesignError::Syntax(err.to_string()))?;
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
#[allow(clippy::too_many_arguments)]
pub fn tune(
    design: &Design,
    source: &str,
    kind: TargetKind,
    target: f64,
    adjust: Adjust,
    new_file: Option<&Path>,
    settings: &AnalysisSettings,
    out: &mut dyn Write,
) -> Result<TuneResult, Error> {
    super::one_cell_only(design, "tune")?;
    if !(target.is_finite() && target > 0.0) {
        return Err(Error::Design {
            path: "--target".into(),
            source: DesignError::Invalid(vec![FieldError {
                field: "--target".into(),
                value: format!("{target}"),
                reason: "must be a positive number (N*mm for barriers, N for the snap force)".into(),
            }]),
        });
    }
    let unit = if kind == TargetKind::SnapForce { "N" } else { "N*mm" };
    let key_unit = match adjust {
        Adjust::RestLength => "mm",
        Adjust::Modulus => "MPa",
        Adjust::Area => "mm^2",
    };
    let Some(result) = solve(design, source, kind, target, adjust, settings)? else {
        return Err(Error::TargetUnreachable(format!(
            "no value of strings.{} in the range tuned makes the cell bistable, so no {kind:?} can be set; see `morphcut check` for the limits",
            adjust.key()
        )));
    };
    let mut text = format!(
        "morphcut tune: {}\n  target   {:?} = {target} {unit}\n  strings.{} = {:.6} {key_unit} gives {:.6} {unit}\n",
        design.name(),
        kind,
        adjust.key(),
        result.value,
        result.achieved
    );
    if let Some(path) = new_file.filter(|_| result.reached) {
        let edited = edited_source(source, adjust, result.value)
            .map_err(|source| Error::Design { path: "<design>".into(), source })?;
        // The file written must give the target itself, read back as `check` will read it.
        let written = Design::from_toml(&edited, design.name())
            .map_err(|source| Error::Design { path: path.display().to_string(), source })?;
        let achieved = metric(&written, kind, settings);
        if !achieved.is_some_and(|value| (value - target).abs() <= TARGET_REL_TOL * target) {
            return Err(Error::TargetUnreachable(format!(
                "the tuned design, written out, gives {achieved:?} {unit} instead of {target} {unit}; nothing written"
            )));
        }
        crate::safe_fs::write_new_file(path, edited.as_bytes()).map_err(|source| {
            if source.kind() == std::io::ErrorKind::AlreadyExists {
                Error::Output(format!("{} exists; refusing to replace it: choose another --out", path.display()))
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
            "the target {target} {unit} cannot be reached by adjusting strings.{} while the cell stays bistable; the closest is {:.6} {unit} at strings.{} = {:.6} {key_unit}",
            adjust.key(),
            result.achieved,
            adjust.key(),
            result.value
        )))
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
