//! What `check` says about a sheet: its stable states over every branch pattern, the barriers
//! from the expanded sheet, and what a squeezed sheet can follow past W1.

use crate::mechanics::{RowLimit, SheetAnalysis};
use serde::Serialize;

/// Rows (indices from 0) numbered from 1 as on the pieces, a run of three or more as its ends:
/// "1, 2", "1-4, 7", "2, 5-10". A pattern of a 10-row sheet stays short enough to read on a
/// chart's legend or under a simulation's frame.
pub fn row_numbers(rows: &[usize]) -> String {
    let mut parts = Vec::new();
    let mut start = 0;
    while start < rows.len() {
        let mut end = start;
        while end + 1 < rows.len() && rows[end + 1] == rows[end] + 1 {
            end += 1;
        }
        let (first, last) = (rows[start] + 1, rows[end] + 1);
        match end - start {
            0 => parts.push(first.to_string()),
            1 => parts.extend([first.to_string(), last.to_string()]),
            _ => parts.push(format!("{first}-{last}")),
        }
        start = end + 1;
    }
    parts.join(", ")
}

/// "none reverted", "row 2 reverted", "rows 1, 4 reverted", "rows 1-9 reverted": a pattern by its
/// reverted rows (indices from 0), numbered from 1 as on the pieces (R1 is row 1).
pub fn reverted_rows_label(rows: &[usize]) -> String {
    match rows {
        [] => "none reverted".to_string(),
        [row] => format!("row {} reverted", row + 1),
        _ => format!("rows {} reverted", row_numbers(rows)),
    }
}

/// The `tessellation` object of `check --json`. Lengths mm, energies N·mm for the whole sheet,
/// forces N.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TessellationReport {
    /// Rows, along crease X.
    pub rows: usize,
    /// Columns, across the width.
    pub columns: usize,
    /// Whether the sheet has more than one stable state.
    pub multistable: bool,
    /// Every local minimum over every branch pattern, by energy.
    pub stable_states: Vec<SheetStateReport>,
    /// Index (in `stable_states`) of the expanded sheet, every row at rest.
    pub expanded: Option<usize>,
    /// The barrier from the expanded sheet to each other state, through W1.
    pub barriers: Vec<SheetBarrierReport>,
    /// Runs of states alike in energy, width and length, each `[first, end)` in
    /// `stable_states`: the patterns of one class share each of its minima.
    pub levels: Vec<[usize; 2]>,
    /// Index of the state the expanded sheet reaches over the lowest barrier.
    pub first_reached: Option<usize>,
    /// Squeezing the sheet: where its rows choose their branches, and the branches that go on
    /// with the length decreasing.
    pub loading: LoadingReport,
    /// Each row's bands: how long and how soft they may be while the sheet holds that row
    /// reverted alone.
    pub row_limits: Vec<RowLimitReport>,
    /// The sheet as built (each row's strings at the anchor holes, of whole strands); `null`
    /// where its anchor holes cannot be laid out.
    pub as_built: Option<SheetAsBuiltReport>,
}

/// The rigid sheet as built: its strings at the anchor holes and of whole strands.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SheetAsBuiltReport {
    /// Whether it has more than one stable state.
    pub multistable: bool,
    /// Every local minimum over every branch pattern, by energy.
    pub stable_states: Vec<SheetStateReport>,
    /// Index (in `stable_states`) of the expanded sheet, every row at rest.
    pub expanded: Option<usize>,
    /// Index of the state the expanded sheet reaches over the lowest barrier.
    pub first_reached: Option<usize>,
    /// That barrier's height above the expanded sheet (N·mm).
    pub lowest_barrier: Option<f64>,
}

/// The limits of one row's bands, all else as designed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RowLimitReport {
    /// The row, from 0.
    pub row: usize,
    /// Whether the sheet holds the state with this row alone reverted.
    pub holds: bool,
    /// The longest W_s of this row for which it still does (mm); `null` when any band up to W1
    /// does (the other rows hold it), or it does not hold as designed.
    pub max_string_rest_length: Option<f64>,
    /// The softest E_s of this row for which it still does (MPa); `null` likewise.
    pub min_string_modulus: Option<f64>,
}

/// A stable state of the sheet.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct SheetStateReport {
    /// The rows on the reverted branch, from 0.
    pub reverted_rows: Vec<usize>,
    /// The sheet's width (mm).
    pub W: f64,
    /// Its length along X − Y, the sum of its rows' (mm).
    pub length: f64,
    /// The whole sheet's energy (N·mm).
    pub energy: f64,
}

/// A barrier from the expanded sheet.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SheetBarrierReport {
    /// The state it leads to, an index into `stable_states`.
    pub to: usize,
    /// Height above the expanded sheet: the energy to snap to that state (N·mm).
    pub forward: f64,
    /// Height above that state: the energy to snap back (N·mm).
    pub reverse: f64,
}

/// A squeezed sheet: every row reaches ψmax together, at `branch_length`, where the rigid model
/// lets the rows choose their branches.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoadingReport {
    /// The sheet's length with every row at ψmax (mm). The rows are mode-locked: in the rigid
    /// model no row changes branch but here, all at once, so a squeezed sheet's rows snap
    /// together.
    pub branch_length: f64,
    /// The branches a sheet can follow from W1 with its length still decreasing.
    pub branches: Vec<LoadingBranchReport>,
    /// The branch of least energy at the shortest length every branch reaches, an index into
    /// `branches`.
    pub least_energy: Option<usize>,
}

/// One branch a squeezed sheet can follow.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoadingBranchReport {
    /// The patterns on it, each by its reverted rows: they store the same energy at every
    /// length.
    pub patterns: Vec<Vec<usize>>,
    /// The sheet's length along the branch (mm), decreasing.
    pub length: Vec<f64>,
    /// The force dU/dΛ there (N).
    pub force: Vec<f64>,
    /// The energy there (N·mm).
    pub energy: Vec<f64>,
}

impl TessellationReport {
    /// The report of `analysis`, with its `row_limits` and the analysis of the sheet as `built`.
    pub fn new(analysis: &SheetAnalysis, row_limits: &[RowLimit], built: Option<&SheetAnalysis>) -> TessellationReport {
        let [rows, columns] = analysis.shape;
        TessellationReport {
            rows,
            columns,
            multistable: analysis.states.len() > 1,
            stable_states: state_reports(analysis),
            expanded: analysis.expanded,
            barriers: analysis
                .barriers
                .iter()
                .map(|barrier| SheetBarrierReport {
                    to: barrier.to,
                    forward: barrier.forward,
                    reverse: barrier.reverse,
                })
                .collect(),
            levels: analysis.levels().into_iter().map(|level| [level.start, level.end]).collect(),
            first_reached: analysis.first_reached,
            loading: LoadingReport {
                branch_length: analysis.branch_length,
                branches: analysis
                    .loading
                    .iter()
                    .map(|branch| LoadingBranchReport {
                        patterns: branch.patterns.clone(),
                        length: branch.curve.iter().map(|p| p.0).collect(),
                        force: branch.curve.iter().map(|p| p.1).collect(),
                        energy: branch.curve.iter().map(|p| p.2).collect(),
                    })
                    .collect(),
                least_energy: analysis.least_energy,
            },
            row_limits: row_limits
                .iter()
                .map(|limit| RowLimitReport {
                    row: limit.row,
                    holds: limit.holds,
                    max_string_rest_length: limit.max_rest_length,
                    min_string_modulus: limit.min_modulus,
                })
                .collect(),
            as_built: built.map(|built| SheetAsBuiltReport {
                multistable: built.states.len() > 1,
                stable_states: state_reports(built),
                expanded: built.expanded,
                first_reached: built.first_reached,
                lowest_barrier: built
                    .first_reached
                    .and_then(|to| built.barriers.iter().find(|barrier| barrier.to == to))
                    .map(|barrier| barrier.forward),
            }),
        }
    }
}

/// Every stable state of `analysis`, by energy.
fn state_reports(analysis: &SheetAnalysis) -> Vec<SheetStateReport> {
    analysis
        .states
        .iter()
        .map(|state| SheetStateReport {
            reverted_rows: state.reverted_rows.clone(),
            W: state.width,
            length: state.length,
            energy: state.energy,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_of_three_rows_or_more_are_written_as_their_ends() {
        assert_eq!(row_numbers(&[]), "");
        assert_eq!(row_numbers(&[0]), "1");
        assert_eq!(row_numbers(&[0, 1]), "1, 2");
        assert_eq!(row_numbers(&[0, 1, 2, 3, 6]), "1-4, 7");
        assert_eq!(row_numbers(&[1, 4, 5, 6, 7, 8, 9]), "2, 5-10");
        assert_eq!(row_numbers(&[0, 2, 4]), "1, 3, 5");
        assert_eq!(row_numbers(&[0, 2, 3, 4, 5, 7, 8]), "1, 3-6, 8, 9");
        assert_eq!(reverted_rows_label(&(0..9).collect::<Vec<_>>()), "rows 1-9 reverted");
        assert_eq!(reverted_rows_label(&[2]), "row 3 reverted");
    }
}
