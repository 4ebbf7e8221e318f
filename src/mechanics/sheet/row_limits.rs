//! The limits per row of a sheet: the longest and the softest band of one row, every other row
//! as designed, for which the sheet still holds the state with that row alone reverted.
//!
//! As for the cell ([`crate::mechanics::programmability_limits`]), a limit is a fold of that
//! pattern's energy, where its minimum and the maximum before it merge: an extremum along the
//! path of the band parameter that makes t stationary. The nearest fold beyond the design's
//! value is kept where the state exists just before it and not just after; otherwise bisection
//! on the state's existence finds the limit. A row can hold its state with a band too long to
//! be taut or too soft to matter, held by its neighbours and the creases: then it has no limit.

use super::{SHEET_T_TOL, Samples, SheetModel, class_of};
use crate::mechanics::StringSet;
use crate::mechanics::limits::{BandAt, confirmed_fold, folds};
use crate::numerics::bisect;

/// Relative tolerance of a limit found by bisection, where no fold confirms.
const ROW_LIMIT_REL_TOL: f64 = 1e-12;
/// The softest band tried, as a fraction of the row's own modulus: below it a band is taken to
/// matter no more.
const SOFTEST_FRACTION: f64 = 1e-9;

/// The limits of one row's bands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RowLimit {
    /// The row, from 0.
    pub row: usize,
    /// Whether the sheet holds the state with this row alone reverted, as designed.
    pub holds: bool,
    /// The longest W_s of this row for which it still does (mm); `None` when it does for any
    /// band up to W1, or does not as designed.
    pub max_rest_length: Option<f64>,
    /// The softest E_s of this row for which it still does (MPa); `None` when it does however
    /// soft the band, or does not as designed.
    pub min_modulus: Option<f64>,
}

impl SheetModel {
    /// The same sheet with row `row`'s strings replaced by `strings`.
    fn with_row_strings(&self, row: usize, strings: StringSet) -> SheetModel {
        let mut every_row: Vec<StringSet> = (0..self.rows).map(|r| self.row_strings(r).clone()).collect();
        every_row[row] = strings;
        self.with_strings_of_rows(every_row)
    }

    /// Whether pattern `signs` has a stable state (the tests' form of [`SheetModel::holds_on`]).
    #[cfg(test)]
    fn holds(&self, signs: &[f64]) -> bool {
        self.holds_on(&self.samples(), signs)
    }

    /// Whether pattern `signs` has a stable state, from this sheet's `samples`.
    fn holds_on(&self, samples: &Samples, signs: &[f64]) -> bool {
        !self.solve_class(samples, signs).minima.is_empty()
    }

    /// Row `row`'s bands in pattern `signs` at `t`: the rest of the sheet's slope dU/dt, W and
    /// dW/dt. At a node of `samples`, its terms are used.
    fn row_band(&self, row: usize, signs: &[f64], samples: &Samples, t: f64) -> (f64, f64, f64) {
        let fresh;
        let terms = match samples.at(t) {
            Some(terms) => terms,
            None => {
                fresh = self.terms(t);
                &fresh
            }
        };
        let total = self.pattern_energy(terms, signs).slope;
        let own = self.columns as f64 * self.row_models[row].strings().energy_slope(terms.width) * terms.width_rate;
        (total - own, terms.width, terms.width_rate)
    }

    /// The limits of every row's bands. Rows whose "alone reverted" patterns share a class and
    /// whose bands are alike have the same limits (a pattern's energy depends on its class and on
    /// the rows' bands as a whole, see [`class_of`]), so each such group is solved once.
    pub fn row_limits(&self) -> Vec<RowLimit> {
        self.row_limits_on(&self.samples())
    }

    /// [`SheetModel::row_limits`] from this sheet's `samples`.
    pub(super) fn row_limits_on(&self, samples: &Samples) -> Vec<RowLimit> {
        let mut solved: Vec<((usize, bool), &StringSet, RowLimit)> = Vec::new();
        (0..self.rows)
            .map(|row| {
                let (class, strings) = (class_of(&self.alone(row)), self.row_models[row].strings());
                if let Some((.., limit)) = solved.iter().find(|(c, s, _)| *c == class && *s == strings) {
                    return RowLimit { row, ..*limit };
                }
                let limit = self.row_limit(row, samples);
                solved.push((class, strings, limit));
                limit
            })
            .collect()
    }

    /// The pattern with row `row` alone reverted.
    fn alone(&self, row: usize) -> Vec<f64> {
        (0..self.rows).map(|i| if i == row { -1.0 } else { 1.0 }).collect()
    }

    /// Row `row`'s limits, from this sheet's samples `base`: only the strings' terms change
    /// with the band, so the creases' are sampled once.
    fn row_limit(&self, row: usize, base: &Samples) -> RowLimit {
        let signs = self.alone(row);
        if !self.holds_on(base, &signs) {
            return RowLimit { row, holds: false, max_rest_length: None, min_modulus: None };
        }
        let strings = self.row_models[row].strings().clone();
        let nodes = &base.nodes;
        let band = |t: f64, strings: &StringSet, pick: fn(&BandAt) -> Option<f64>| {
            let (other, width, width_rate) = self.row_band(row, &signs, base, t);
            pick(&BandAt { other, strings, weight: self.columns as f64, width, width_rate })
        };
        let holds_with = |strings: StringSet| {
            let variant = self.with_row_strings(row, strings);
            variant.holds_on(&variant.restrung(base), &signs)
        };

        let longest_taut = self.cell.max_width();
        let with_rest_length = |w: f64| StringSet { rest_length: w, ..strings.clone() };
        let max_rest_length =
            (strings.rest_length < longest_taut && !holds_with(with_rest_length(longest_taut))).then(|| {
                let folds = folds(nodes, SHEET_T_TOL, |t| band(t, &strings, |b| b.stationary_rest_length()));
                let holds = |w: f64| holds_with(with_rest_length(w));
                confirmed_fold(&folds, strings.rest_length, longest_taut, holds)
                    .unwrap_or_else(|| bisect(strings.rest_length, longest_taut, ROW_LIMIT_REL_TOL, holds))
            });
        let with_modulus = |e: f64| {
            let mut variant = strings.clone();
            variant.law.modulus = e;
            variant
        };
        let softest = SOFTEST_FRACTION * strings.law.modulus;
        let min_modulus = (!holds_with(with_modulus(softest))).then(|| {
            let folds = folds(nodes, SHEET_T_TOL, |t| band(t, &strings, |b| b.stationary_modulus()));
            let holds = |e: f64| holds_with(with_modulus(e));
            confirmed_fold(&folds, strings.law.modulus, softest, holds)
                .unwrap_or_else(|| bisect(strings.law.modulus, softest, ROW_LIMIT_REL_TOL, holds))
        });
        RowLimit { row, holds: true, max_rest_length, min_modulus }
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests_support::sheet;
    use super::*;

    /// Each row's limits: the state with that row alone reverted holds a relative 1e-9 on the
    /// design's side of a limit and not beyond it; the limits found by the fold solve are folds
    /// of that pattern's energy (its slope and curvature vanish there, by central differences).
    #[test]
    fn each_rows_limits_are_where_its_state_vanishes() {
        let model = sheet(1, 3, "");
        let limits = model.row_limits();
        assert_eq!(limits.len(), 1);
        for limit in &limits {
            assert!(limit.holds, "{limit:?}");
            let signs: Vec<f64> = (0..model.rows).map(|i| if i == limit.row { -1.0 } else { 1.0 }).collect();
            let strings = model.row_models[limit.row].strings().clone();
            let w = limit.max_rest_length.expect("a longest band");
            let with_w = |w: f64| model.with_row_strings(limit.row, StringSet { rest_length: w, ..strings.clone() });
            assert!(with_w(w * (1.0 - 1e-9)).holds(&signs) && !with_w(w * (1.0 + 1e-9)).holds(&signs), "{limit:?}");
            let e = limit.min_modulus.expect("a softest band");
            let with_e = |e: f64| {
                let mut variant = strings.clone();
                variant.law.modulus = e;
                model.with_row_strings(limit.row, variant)
            };
            assert!(with_e(e * (1.0 + 1e-9)).holds(&signs) && !with_e(e * (1.0 - 1e-9)).holds(&signs), "{limit:?}");
            // The longest band is a fold: there the pattern's slope and its rate vanish.
            let samples = model.samples();
            let folds = folds(&samples.nodes, SHEET_T_TOL, |t| {
                let (other, width, width_rate) = model.row_band(limit.row, &signs, &samples, t);
                BandAt { other, strings: &strings, weight: model.columns as f64, width, width_rate }
                    .stationary_rest_length()
            });
            let fold = folds.iter().find(|f| f.value == w).expect("the limit is a fold");
            let at_limit = with_w(w);
            let slope = |t: f64| at_limit.energy(&signs, t).1;
            let (t, h) = (fold.s, 1e-6);
            let scale = (slope(t + 0.05) - slope(t - 0.05)).abs() / 0.1;
            let curvature = (slope(t + h) - slope(t - h)) / (2.0 * h);
            assert!(slope(t).abs() < 1e-9 * scale && curvature.abs() < 1e-4 * scale, "{limit:?}: at {t}");
        }
        // The creases between the cells of the row stiffen it: its band must be shorter than
        // one cell's.
        let cell = crate::mechanics::programmability_limits(&model.row_models[0], &Default::default());
        assert!(limits[0].max_rest_length.unwrap() < cell.max_rest_length.unwrap());
    }

    /// Rows solved once for their group get the limits they would get alone.
    #[test]
    fn alike_rows_share_their_limits() {
        for extra in ["", "[tessellation.strings]\nrest_length = [20.0, 20.0, 21.0, 20.0]\n"] {
            let model = sheet(4, 2, extra);
            let shared = model.row_limits();
            for (row, limit) in shared.iter().enumerate() {
                assert_eq!(*limit, model.row_limit(row, &model.samples()), "row {row} of {extra:?}");
            }
        }
    }

    /// With more than one row, a row reverted alone is held by the other rows' bands, which
    /// pull on the same W: its own band may be slack or of no stiffness at all.
    #[test]
    fn in_a_sheet_of_rows_the_neighbours_hold_a_reverted_row() {
        let model = sheet(3, 2, "[tessellation.strings]\nrest_length = [20.0, 20.5, 21.0]\n");
        for limit in model.row_limits() {
            assert!(limit.holds && limit.max_rest_length.is_none() && limit.min_modulus.is_none(), "{limit:?}");
            let signs: Vec<f64> = (0..3).map(|i| if i == limit.row { -1.0 } else { 1.0 }).collect();
            let mut slack = model.row_models[limit.row].strings().clone();
            slack.rest_length = model.cell.max_width();
            slack.law.modulus *= 1e-9;
            assert!(model.with_row_strings(limit.row, slack).holds(&signs), "{limit:?}");
        }
    }
}
