//! `morphcut tune`: the band length, stiffness or cross-section that gives a wanted barrier or
//! snap force, solved by bracketing, and written back into the design file with its comments.

use crate::Error;
use crate::design::{Design, DesignError, FieldError};
use crate::mechanics::{AnalysisSettings, analyze};
use crate::numerics::{find_root, minimize};
use std::io::Write;
use std::path::Path;

/// Samples of the adjusted parameter's range before bracketing.
const SCAN_SAMPLES: usize = 80;
/// Relative tolerance on the adjusted parameter: the target is then met to far better than 1e-6.
const PARAMETER_REL_TOL: f64 = 1e-13;

/// What to aim at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum TargetKind {
    /// Forward barrier height (N*mm): the energy to snap from rest.
    Barrier,
    /// Reverse barrier height (N*mm): the energy to snap back.
    ReverseBarrier,
    /// Peak push force from rest (N), |force.min|.
    SnapForce,
}

/// The design key to adjust.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Adjust {
    /// strings.rest_length (mm).
    #[value(name = "strings.rest_length")]
    RestLength,
    /// strings.modulus (MPa).
    #[value(name = "strings.modulus")]
    Modulus,
    /// strings.area (mm^2).
    #[value(name = "strings.area")]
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

fn with_value(design: &Design, adjust: Adjust, value: f64) -> Design {
    let mut variant = design.clone();
    match adjust {
        Adjust::RestLength => variant.strings.rest_length = Some(value),
        Adjust::Modulus => variant.strings.modulus = value,
        Adjust::Area => variant.strings.area = value,
    }
    variant
}

fn metric(design: &Design, kind: TargetKind, settings: &AnalysisSettings) -> f64 {
    let stability = analyze(&design.energy_model(), settings);
    match kind {
        TargetKind::Barrier => stability.barrier.map_or(0.0, |b| b.forward),
        TargetKind::ReverseBarrier => stability.barrier.map_or(0.0, |b| b.reverse),
        TargetKind::SnapForce => -stability.force_min.value,
    }
}

/// Solves `metric(adjusted design) = target` over the physical range of the adjusted key.
///
/// The range is scanned, every sign change of `metric − target` is refined with Brent's method,
/// and the root nearest the design's current value wins. When no sample pair brackets the
/// target, the closest value the range reaches is returned, with `reached = false`.
pub fn solve(
    design: &Design,
    kind: TargetKind,
    target: f64,
    adjust: Adjust,
    settings: &AnalysisSettings,
) -> TuneResult {
    let model = design.energy_model();
    let cell = model.cell();
    let current = match adjust {
        Adjust::RestLength => model.strings().rest_length,
        Adjust::Modulus => design.strings.modulus,
        Adjust::Area => design.strings.area,
    };
    // Rest lengths from a quarter of W0 up to W1 (never taut beyond), in plain steps; stiffness
    // and area over six decades, in logarithmic steps.
    let (lo, hi, log) = match adjust {
        Adjust::RestLength => (0.25 * cell.at(cell.rest_s()).width, 2.0 * cell.c() * cell.beta().sin(), false),
        Adjust::Modulus | Adjust::Area => (current * 1e-3, current * 1e3, true),
    };
    let to_value = |t: f64| if log { (lo.ln() + t * (hi.ln() - lo.ln())).exp() } else { lo + t * (hi - lo) };
    let gap = |t: f64| metric(&with_value(design, adjust, to_value(t)), kind, settings) - target;
    let ts: Vec<f64> = (0..=SCAN_SAMPLES).map(|k| k as f64 / SCAN_SAMPLES as f64).collect();
    let gaps: Vec<f64> = ts.iter().map(|&t| gap(t)).collect();
    let mut roots = Vec::new();
    for k in 0..SCAN_SAMPLES {
        if gaps[k] == 0.0 {
            roots.push(ts[k]);
        } else if gaps[k] * gaps[k + 1] < 0.0 {
            roots.push(find_root(&gap, ts[k], ts[k + 1], gaps[k], gaps[k + 1], PARAMETER_REL_TOL));
        }
    }
    let nearest = roots.into_iter().map(to_value).min_by(|a, b| (a - current).abs().total_cmp(&(b - current).abs()));
    let value = match nearest {
        Some(value) => value,
        None => {
            let best = (0..ts.len()).min_by(|&i, &j| gaps[i].abs().total_cmp(&gaps[j].abs())).unwrap_or(0);
            let (a, b) = (ts[best.saturating_sub(1)], ts[(best + 1).min(SCAN_SAMPLES)]);
            to_value(minimize(|t| gap(t).abs(), a, b, PARAMETER_REL_TOL).0)
        }
    };
    let achieved = metric(&with_value(design, adjust, value), kind, settings);
    TuneResult { value, achieved, reached: nearest.is_some() }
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
    let result = solve(design, kind, target, adjust, settings);
    let unit = if kind == TargetKind::SnapForce { "N" } else { "N*mm" };
    let key_unit = match adjust {
        Adjust::RestLength => "mm",
        Adjust::Modulus => "MPa",
        Adjust::Area => "mm^2",
    };
    let mut text = format!(
        "morphcut tune: {}\n  target   {:?} = {target} {unit}\n  strings.{} = {:.6} {key_unit} gives {:.6} {unit}\n",
        design.name,
        kind,
        adjust.key(),
        result.value,
        result.achieved
    );
    if let Some(path) = new_file.filter(|_| result.reached) {
        if path.exists() {
            return Err(Error::Output(format!(
                "{} exists; refusing to replace it: choose another --out",
                path.display()
            )));
        }
        let edited = edited_source(source, adjust, result.value)
            .map_err(|source| Error::Design { path: "<design>".into(), source })?;
        std::fs::write(path, edited).map_err(|source| Error::Io { path: path.into(), source })?;
        text += &format!("  wrote {}\n", path.display());
    }
    out.write_all(text.as_bytes()).map_err(|source| Error::Io { path: "<stdout>".into(), source })?;
    if result.reached {
        Ok(result)
    } else {
        Err(Error::TargetUnreachable(format!(
            "the target {target} {unit} cannot be reached by adjusting strings.{}; the closest is {:.6} {unit} at strings.{} = {:.6} {key_unit}",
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
