//! The human-readable form of a [`CheckReport`]: short, aligned, with units.

use super::precision::decimals_to_tell_apart;
use super::{CheckReport, LandscapeReport};
use crate::mechanics::is_peak_force;
use std::fmt::Write;

/// Renders `report` as a few lines of text for a terminal.
pub fn render_text(report: &CheckReport) -> String {
    let mut out = String::new();
    let g = &report.geometry;
    let s = &report.strings;
    // Writing into a String cannot fail.
    let _ = writeln!(out, "morphcut check: {}", report.name);
    let _ = writeln!(out);
    let _ = writeln!(
        out,
        "geometry   alpha = {:.2}°, beta = {:.2}°, a = {:.3} mm, b = {:.3} mm, c = {:.3} mm",
        g.alpha_deg, g.beta_deg, g.a, g.b, g.c
    );
    let _ =
        writeln!(out, "           rest      psi = {:7.3}°  W0 = {:8.4} mm  L0 = {:8.4} mm", g.rest_psi_deg, g.W0, g.L0);
    let _ =
        writeln!(out, "           psi_max   psi = {:7.3}°  W1 = {:8.4} mm  L1 = {:8.4} mm", g.psi_max_deg, g.W1, g.L1);
    let _ =
        writeln!(out, "           reverted  psi = {:7.3}°  W2 = {:8.4} mm  L2 = {:8.4} mm", g.rest_psi_deg, g.W2, g.L2);
    let _ = writeln!(out, "           Poisson's ratio at rest -(dW/W)/(dL/L) = {:.4}", g.poisson_ratio_rest);
    let _ = writeln!(out, "hinges     K_f = {:.6} N*mm/(mm*rad)", g.k_f);
    let _ = writeln!(
        out,
        "strings    E_s = {} MPa, ogden = [{}, {}], A_s = {} mm^2, W_s = {:.4} mm",
        s.modulus, s.ogden[0], s.ogden[1], s.area, s.rest_length
    );
    let _ = writeln!(out);
    let _ = writeln!(out, "stable states (from rest along the folding path)");
    render_landscape(&mut out, &report.landscape);
    // A limit prints to four decimals, or as many more as tell it from the design's value.
    let decimals = |value: Option<f64>, design: f64| value.map_or(4, |v| decimals_to_tell_apart(design, v, 4));
    let limit = |value: Option<f64>, decimals: usize, unit: &str| match value {
        Some(v) => format!("{v:.decimals$} {unit}"),
        None => "none found".to_string(),
    };
    let l = &report.limits;
    let length_decimals = decimals(l.max_string_rest_length, s.rest_length);
    let _ = writeln!(
        out,
        "limits     longest band that snaps  W_s <= {}  (design {:.length_decimals$} mm)",
        limit(l.max_string_rest_length, length_decimals, "mm"),
        s.rest_length
    );
    let softest = match l.min_string_modulus {
        Some(0.0) => "any: the creases alone hold both states".to_string(),
        min => format!("E_s >= {}", limit(min, decimals(min, s.modulus), "MPa")),
    };
    let _ = writeln!(out, "           softest band that snaps  {softest}  (design {} MPa)", s.modulus);
    let _ = writeln!(out);
    if let Some(b) = &report.as_built {
        let _ = writeln!(
            out,
            "as built   strings at {:.1} mm holes {:.2} / {:.2} mm in (spans {:.4} W front, {:.4} W rear), whole strands A_s = {:.2} mm^2",
            b.anchor_hole, b.anchor_insets[0], b.anchor_insets[1], b.span_factors[0], b.span_factors[1], b.string_area
        );
        render_landscape(&mut out, &b.landscape);
        let c = &b.clearance;
        let _ = writeln!(
            out,
            "clearance  covers come within {:.3} mm of each other across crease {} at L = {:.4} mm",
            c.min, c.crease, c.L
        );
        if let Some(warning) = &c.warning {
            let _ = writeln!(out, "           WARNING: {warning}");
        }
    }
    if let Some(problem) = &report.fabrication_problem {
        let _ = writeln!(out, "as built   cannot be fabricated as specified: {problem}");
    }
    if let Some(sheet) = &report.tessellation {
        render_sheet(&mut out, sheet);
    }
    let _ = writeln!(out);
    let _ = writeln!(out, "verdict    {}", report.verdict);
    if report.as_built.as_ref().is_some_and(|b| !b.bistable) {
        let _ = if report.tessellation.is_some() {
            // A sheet's build sets its covers back from the creases instead (build_sheet.rs).
            writeln!(
                out,
                "           but one cell as built alone does NOT snap (see above); `build` writes the sheet all the \
                 same: it checks the rigid sheet's states, as designed and as built (the `as built` line under \
                 them), and sets the covers back from the creases to keep min_clearance"
            )
        } else {
            writeln!(out, "           but as built the cell does NOT snap (see above): `build` will refuse it")
        };
    }
    if let Some(sheet) = &report.tessellation {
        let single = if !sheet.multistable {
            Some("the sheet has a single stable state in the rigid model")
        } else if sheet.as_built.as_ref().is_some_and(|built| !built.multistable) {
            Some("the sheet as built has a single stable state (the `as built` line above)")
        } else {
            None
        };
        if let Some(single) = single {
            let _ = writeln!(out, "           but {single}: `build` will refuse it");
        }
    }
    out
}

/// The sheet's stable states by energy, the barriers from the expanded sheet, and its loading.
fn render_sheet(out: &mut String, sheet: &super::TessellationReport) {
    let states = &sheet.stable_states;
    let _ = writeln!(out);
    let _ = writeln!(
        out,
        "sheet      {} row{} x {} column{}: {} stable state{} over {} branch patterns (the cell's figures above are one cell's)",
        sheet.rows,
        if sheet.rows == 1 { "" } else { "s" },
        sheet.columns,
        if sheet.columns == 1 { "" } else { "s" },
        states.len(),
        if states.len() == 1 { "" } else { "s" },
        1usize << sheet.rows
    );
    let groups: Vec<std::ops::Range<usize>> = if states.len() <= LISTED_SHEET_STATES {
        (0..states.len()).map(|k| k..k + 1).collect()
    } else {
        sheet.levels.iter().map(|&[start, end]| start..end).collect()
    };
    if groups.len() < states.len() {
        let _ = writeln!(
            out,
            "           {} states, in {} levels of equal energy (--json lists each)",
            states.len(),
            groups.len()
        );
    }
    for group in groups {
        let first = &states[group.start];
        let barrier = sheet.barriers.iter().find(|b| b.to == group.start);
        let note = match (sheet.expanded == Some(group.start), barrier) {
            (true, _) => " (expanded, at rest)".to_string(),
            (false, Some(b)) => format!(": barrier {:.4} N*mm from expanded, {:.4} N*mm back", b.forward, b.reverse),
            (false, None) => String::new(),
        };
        let (number, who) = if group.len() == 1 {
            (format!("{}", group.start + 1), super::reverted_rows_label(&first.reverted_rows))
        } else {
            (
                format!("{}-{}", group.start + 1, group.end),
                format!("{} like {}", group.len(), super::reverted_rows_label(&first.reverted_rows)),
            )
        };
        let _ = writeln!(
            out,
            "  {number:>9}  W = {:8.4} mm  length = {:9.4} mm  U = {:11.6} N*mm  {who}{note}",
            first.W, first.length, first.energy
        );
    }
    if let Some(first) = sheet.first_reached {
        let _ = writeln!(out, "           over the lowest barrier the expanded sheet reaches state {}", first + 1);
    }
    render_sheet_loading(out, &sheet.loading);
    render_row_limits(out, &sheet.row_limits);
    let _ = writeln!(
        out,
        "sheet      {}",
        if sheet.multistable {
            format!("multistable: {} stable states in the rigid model", states.len())
        } else {
            "not multistable: the sheet has a single stable state in the rigid model".to_string()
        }
    );
    if let Some(built) = &sheet.as_built {
        let states = built.stable_states.len();
        let expanded = if built.expanded.is_some() { "" } else { "; the expanded sheet is NOT one of them" };
        let reached = match (built.first_reached, built.lowest_barrier) {
            (Some(to), Some(barrier)) => format!(
                "; over the lowest barrier, {barrier:.4} N*mm, the expanded sheet reaches {}",
                super::reverted_rows_label(&built.stable_states[to].reverted_rows)
            ),
            _ => String::new(),
        };
        let _ = writeln!(
            out,
            "as built   {states} stable state{} with the strings at the anchor holes, of whole strands{expanded}{reached}",
            if states == 1 { "" } else { "s" }
        );
    }
}

/// The most sheet states `check` lists one by one; more are shown a line per energy level.
const LISTED_SHEET_STATES: usize = 32;

/// Each row's band limits, a line per row.
fn render_row_limits(out: &mut String, limits: &[super::RowLimitReport]) {
    for (k, limit) in limits.iter().enumerate() {
        let head = if k == 0 { "row limits" } else { "          " };
        let text = match (limit.holds, limit.max_string_rest_length, limit.min_string_modulus) {
            (false, ..) => "the sheet does not hold it reverted alone".to_string(),
            (true, None, None) => "held reverted alone by the other rows whatever its own band".to_string(),
            (true, w, e) => {
                let w = w.map_or("any W_s up to W1".to_string(), |w| format!("W_s <= {w:.4} mm"));
                let e = e.map_or("any E_s".to_string(), |e| format!("E_s >= {e:.4} MPa"));
                format!("held reverted alone with {w} and {e}")
            }
        };
        let _ = writeln!(out, "{head} row {}: {text}", limit.row + 1);
    }
}

/// Where a squeezed sheet's rows choose their branches, and the branch of least energy.
fn render_sheet_loading(out: &mut String, loading: &super::LoadingReport) {
    let patterns: usize = loading.branches.iter().map(|b| b.patterns.len()).sum();
    let _ = writeln!(
        out,
        "loading    squeezed, every row reaches psi_max together at length {:.4} mm (W1): the rows are mode-locked, so in the rigid model they snap together; then {patterns} branch pattern{} in {} energy curve{} {} on with the length decreasing",
        loading.branch_length,
        if patterns == 1 { "" } else { "s" },
        loading.branches.len(),
        if loading.branches.len() == 1 { "" } else { "s" },
        if patterns == 1 { "goes" } else { "go" },
    );
    if let Some(least) = loading.least_energy.and_then(|k| loading.branches.get(k)) {
        let like = least.patterns.first().map_or_else(String::new, |rows| super::reverted_rows_label(rows));
        let others = least.patterns.len() - 1;
        let _ = writeln!(
            out,
            "           the cheapest to squeeze on: {like}{}",
            if others > 0 {
                format!(" (and {others} pattern{} alike)", if others == 1 { "" } else { "s" })
            } else {
                String::new()
            }
        );
    }
}

/// Stable states, barrier and forces, one per line.
fn render_landscape(out: &mut String, landscape: &LandscapeReport) {
    for (i, state) in landscape.stable_states.iter().enumerate() {
        let label = match i {
            0 => "expanded",
            1 => "reverted",
            _ => "",
        };
        let _ = writeln!(
            out,
            "  {}  L = {:8.4} mm  W = {:8.4} mm  psi = {:7.3}°  U = {:.6} N*mm  {label}",
            i + 1,
            state.L,
            state.W,
            state.psi_deg,
            state.energy
        );
    }
    match &landscape.barrier {
        Some(b) => {
            let _ = writeln!(out, "barrier    L = {:8.4} mm  W = {:8.4} mm  U = {:.6} N*mm", b.L, b.W, b.energy);
            let _ = writeln!(
                out,
                "           forward {:.6} N*mm (to snap), reverse {:.6} N*mm (to snap back)",
                b.forward, b.reverse
            );
        }
        None => {
            let _ = writeln!(out, "barrier    none: the cell has a single stable state");
        }
    }
    let f = &landscape.force;
    // A monostable cell's largest force can be its rest state's zero, -1e-16 by round-off: no
    // pull, not a pull of -0.000000 N.
    let _ = if is_peak_force(f.min.value) {
        writeln!(out, "force      peak push {:+.6} N at L = {:.4} mm", f.min.value, f.min.L)
    } else {
        writeln!(out, "force      peak push none: the force never turns negative along the path")
    };
    let _ = if is_peak_force(f.max.value) {
        writeln!(out, "           peak pull {:+.6} N at L = {:.4} mm", f.max.value, f.max.L)
    } else {
        writeln!(out, "           peak pull none: the force never turns positive along the path")
    };
}
