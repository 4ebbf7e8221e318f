//! The energy of a sheet of rows × columns cells and its stable states, barriers and loading,
//! in the paper's rigid model.
//!
//! ## Purpose and design
//!
//! Rows share W, so the sheet's state is one `t = |s|` and a branch per row (expanded, s > 0,
//! or reverted, s < 0): a pattern σ, with row i at s_i = σ_i t ([`crate::pattern::sheet_positions`]).
//! Its energy is every crease, counted once, plus every string segment:
//!
//! - each cell's own four creases and two strings: the cell's model, with the row's strings;
//! - between the cells of a row, the creases parallel to X and Y;
//! - between two rows, the creases parallel to c1 and c2.
//!
//! A crease between cells is a translate of the parallel crease of the upper of its cells' rows
//! with the opposite mountain/valley: it folds to 2π − γ where that crease folds to γ (proved on
//! every pattern of random sheets in `pattern::sheet`'s tests). Every crease springs back
//! to its angle in the rest state, all rows expanded at s0, so each stores what its parallel cell
//! crease stores: the whole sheet costs two cell states, s = ±t, however many cells it has. The
//! creases between two rows depend on the upper row's branch only, so a pattern's energy depends
//! only on how many rows are reverted and whether row 0 (whose lower edge is free) is one of
//! them: its class. The analysis solves each class once. A brute-force count over the whole
//! sheet's vertices with the fold angle checks the sum.

mod row_limits;

pub use row_limits::RowLimit;

use super::{EnergyModel, StationaryKind, StringSet, stationary_points, string_law};
use crate::design::Design;
use crate::numerics::{find_root, minimize_sampled};
use crate::pattern::{Crease, MorphCell};

/// Samples of t over the open path (0, β) before refinement.
const SHEET_SAMPLES: usize = 256;
/// Absolute tolerance on t of stationary points and barrier tops (rad).
const SHEET_T_TOL: f64 = 1e-13;
/// Two states closer than this in t on one pattern are one (rad).
const SAME_STATE_TOL: f64 = 1e-9;
/// Energies this close, relative, are one level: the order of such states is their rows'.
const SAME_ENERGY_REL_TOL: f64 = 1e-9;
/// The path ends a little inside (0, β), where the cell folds flat (fraction of β).
const PATH_END_MARGIN: f64 = 1e-6;

/// The energy of a between-cell crease type and its rate along t.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Term {
    energy: f64,
    slope: f64,
}

impl std::ops::AddAssign<Term> for Term {
    fn add_assign(&mut self, other: Term) {
        self.energy += other.energy;
        self.slope += other.slope;
    }
}

impl std::ops::Mul<Term> for f64 {
    type Output = Term;
    fn mul(self, term: Term) -> Term {
        Term { energy: self * term.energy, slope: self * term.slope }
    }
}

/// The terms of every pattern at one t, each indexed by a row's branch: a cell's hinges, the
/// creases between the cells of a row, and those between a row and the one below it; and every
/// row's strings, which are the same on either branch.
#[derive(Clone)]
struct Terms {
    width: f64,
    /// dW/dt.
    width_rate: f64,
    lengths: [(f64, f64); 2],
    cell_hinges: [Term; 2],
    between_columns: [Term; 2],
    below: [Term; 2],
    /// One cell of each row's strings, summed over the rows.
    strings: Term,
}

/// What fixes a pattern's energy and length: how many rows are reverted, and whether row 0 is.
fn class_of(signs: &[f64]) -> (usize, bool) {
    (signs.iter().filter(|s| **s < 0.0).count(), signs.first().is_some_and(|s| *s < 0.0))
}

/// Index of a branch: 0 expanded (σ = +1), 1 reverted (σ = −1).
fn branch(sign: f64) -> usize {
    usize::from(sign < 0.0)
}

/// The sheet's rigid model.
#[derive(Debug, Clone)]
pub struct SheetModel {
    cell: MorphCell,
    rows: usize,
    columns: usize,
    /// Each row's cell model (hinges and that row's strings).
    row_models: Vec<EnergyModel>,
    /// The rows' distinct strings, each with how many rows carry it.
    distinct_strings: Vec<(StringSet, f64)>,
}

/// A local minimum of the sheet's energy.
#[derive(Debug, Clone, PartialEq)]
pub struct SheetState {
    /// Which rows are reverted.
    pub reverted_rows: Vec<usize>,
    /// |s| of every row (rad).
    pub t: f64,
    /// Width W (mm).
    pub width: f64,
    /// The sheet's length along X − Y, the sum of its rows' (mm).
    pub length: f64,
    /// Energy of the whole sheet (N·mm).
    pub energy: f64,
}

/// The barrier from the expanded sheet to a state, through W1 where every row is at ψmax.
#[derive(Debug, Clone, PartialEq)]
pub struct SheetBarrier {
    /// The state it leads to (its index in [`SheetAnalysis::states`]).
    pub to: usize,
    /// Energy of the top (N·mm).
    pub top: f64,
    /// Height above the expanded sheet (N·mm).
    pub forward: f64,
    /// Height above the state it leads to (N·mm).
    pub reverse: f64,
}

/// One pattern under a prescribed length, past W1: the force-length curve while the length
/// keeps decreasing.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadingBranch {
    /// The patterns that follow this curve, each by its reverted rows: patterns of one class
    /// store the same energy at every length.
    pub patterns: Vec<Vec<usize>>,
    /// (length, force dU/dΛ, energy) along the branch from W1, while the length decreases (mm,
    /// N, N·mm).
    pub curve: Vec<(f64, f64, f64)>,
}

/// What the rigid model says about a sheet.
#[derive(Debug, Clone, PartialEq)]
pub struct SheetAnalysis {
    /// Rows and columns.
    pub shape: [usize; 2],
    /// Every local minimum over every branch pattern, by energy.
    pub states: Vec<SheetState>,
    /// The expanded sheet (all rows expanded, at rest), an index into `states`.
    pub expanded: Option<usize>,
    /// The barrier from the expanded sheet to every other state.
    pub barriers: Vec<SheetBarrier>,
    /// The state the expanded sheet reaches over the lowest barrier, an index into `states`.
    pub first_reached: Option<usize>,
    /// The sheet's length when every row is at ψmax, where the rows choose their branches (mm).
    pub branch_length: f64,
    /// The patterns a squeezed sheet can follow from W1 with its length still decreasing.
    pub loading: Vec<LoadingBranch>,
    /// The loading branch of least energy, an index into `loading`.
    pub least_energy: Option<usize>,
}

impl SheetAnalysis {
    /// Runs of states alike in energy, width and length (the analysis orders them so), each a
    /// range of indices into `states`: the patterns of a class share each of its minima.
    pub fn levels(&self) -> Vec<std::ops::Range<usize>> {
        let same = |a: f64, b: f64| (a - b).abs() <= SAME_ENERGY_REL_TOL * a.abs().max(b.abs()).max(1.0);
        let mut levels: Vec<std::ops::Range<usize>> = Vec::new();
        for (k, state) in self.states.iter().enumerate() {
            match levels.last_mut() {
                Some(level)
                    if same(self.states[level.start].energy, state.energy)
                        && same(self.states[level.start].width, state.width)
                        && same(self.states[level.start].length, state.length) =>
                {
                    level.end = k + 1
                }
                _ => levels.push(k..k + 1),
            }
        }
        levels
    }

    /// The states to show one by one: all of them when there are at most `max`, else the
    /// first of each level.
    pub fn shown_states(&self, max: usize) -> Vec<usize> {
        if self.states.len() <= max {
            (0..self.states.len()).collect()
        } else {
            self.levels().into_iter().map(|level| level.start).collect()
        }
    }
}

impl SheetModel {
    /// The model of `design`'s sheet: its cell, hinges and each row's strings at the corners.
    pub fn of(design: &Design) -> SheetModel {
        let cell = MorphCell::of(design.pattern());
        let spec = design.tessellation();
        let base = EnergyModel::of(design);
        let rest_width = cell.at(cell.rest_s()).width;
        let row_models: Vec<EnergyModel> = spec
            .row_strings
            .iter()
            .map(|strings| {
                let law = super::OgdenLaw { modulus: strings.modulus, ..string_law(design) };
                let rest_length = strings.rest_length.unwrap_or(rest_width);
                base.with_strings(StringSet::corner_anchored(law, strings.area, rest_length))
            })
            .collect();
        let distinct_strings = distinct_strings(&row_models);
        SheetModel { cell, rows: spec.rows, columns: spec.columns, row_models, distinct_strings }
    }

    /// This sheet with row i's strings `strings[i]` (one set per row): the sheet as built, its
    /// strings at the anchor holes.
    pub fn with_strings_of_rows(&self, strings: Vec<StringSet>) -> SheetModel {
        assert_eq!(strings.len(), self.rows, "one set of strings per row");
        let row_models: Vec<EnergyModel> =
            self.row_models.iter().zip(strings).map(|(model, strings)| model.with_strings(strings)).collect();
        let distinct_strings = distinct_strings(&row_models);
        SheetModel { row_models, distinct_strings, ..self.clone() }
    }

    /// Rows and columns.
    pub fn shape(&self) -> [usize; 2] {
        [self.rows, self.columns]
    }

    /// The cell.
    pub fn cell(&self) -> &MorphCell {
        &self.cell
    }

    /// Row `row`'s strings (each of its cells has this set).
    pub fn row_strings(&self, row: usize) -> &StringSet {
        self.row_models[row].strings()
    }

    /// The terms at `t`, from the cell's creases in the states s = t and s = −t.
    fn terms(&self, t: f64) -> Terms {
        let points = [self.cell.at(t), self.cell.at(-t)];
        let springs = |k: usize| {
            let sign = if k == 0 { 1.0 } else { -1.0 };
            self.row_models[0].crease_springs(&points[k]).map(|(energy, slope)| Term { energy, slope: sign * slope })
        };
        let springs = [springs(0), springs(1)];
        let sum = |k: usize, creases: &[Crease]| {
            creases.iter().fold(Term::default(), |mut total, crease| {
                total += springs[k][crease.index()];
                total
            })
        };
        let (width, width_rate) = (points[0].width, points[0].rate.width);
        Terms {
            width,
            width_rate,
            lengths: [(points[0].length, points[0].rate.length), (points[1].length, -points[1].rate.length)],
            cell_hinges: [0, 1].map(|k| sum(k, &Crease::ALL)),
            between_columns: [0, 1].map(|k| sum(k, &[Crease::X, Crease::Y])),
            below: [0, 1].map(|k| sum(k, &[Crease::C1, Crease::C2])),
            strings: self.strings_term(width, width_rate),
        }
    }

    /// One cell of each row's strings at width `width` (mm), summed over the rows, with the rate
    /// for dW/dt = `width_rate`.
    fn strings_term(&self, width: f64, width_rate: f64) -> Term {
        self.distinct_strings.iter().fold(Term::default(), |mut sum, (strings, rows)| {
            sum += *rows * Term { energy: strings.energy(width), slope: strings.energy_slope(width) * width_rate };
            sum
        })
    }

    /// The energy terms at the analysis's sample nodes.
    fn samples(&self) -> Samples {
        let nodes = self.sample_nodes();
        Samples { terms: nodes.iter().map(|&t| self.terms(t)).collect(), nodes }
    }

    /// `base` (the samples of this sheet with other bands) with this sheet's bands: only the
    /// strings' term depends on them, so the creases' terms are kept.
    fn restrung(&self, base: &Samples) -> Samples {
        let terms = base
            .terms
            .iter()
            .map(|terms| Terms { strings: self.strings_term(terms.width, terms.width_rate), ..terms.clone() })
            .collect();
        Samples { nodes: base.nodes.clone(), terms }
    }

    /// The energy of the sheet in pattern `signs` at `t`, with its rate dU/dt.
    fn pattern_energy(&self, terms: &Terms, signs: &[f64]) -> Term {
        let columns = self.columns as f64;
        let mut total = columns * terms.strings;
        for (i, &sign) in signs.iter().enumerate() {
            let k = branch(sign);
            total += columns * terms.cell_hinges[k];
            total += (columns - 1.0) * terms.between_columns[k];
            if i > 0 {
                total += columns * terms.below[k];
            }
        }
        total
    }

    /// The sheet's length Λ = Σ L(s_i) in pattern `signs`, with dΛ/dt.
    fn pattern_length(terms: &Terms, signs: &[f64]) -> (f64, f64) {
        signs.iter().fold((0.0, 0.0), |(l, dl), &sign| {
            let (length, rate) = terms.lengths[branch(sign)];
            (l + length, dl + rate)
        })
    }

    /// The energy of the sheet (N·mm) with row i at s = `signs[i]`·t, and its rate dU/dt.
    pub fn energy(&self, signs: &[f64], t: f64) -> (f64, f64) {
        let term = self.pattern_energy(&self.terms(t), signs);
        (term.energy, term.slope)
    }

    /// The sheet's length (mm) with row i at `signs[i]`·t, and its rate.
    pub fn length(&self, signs: &[f64], t: f64) -> (f64, f64) {
        SheetModel::pattern_length(&self.terms(t), signs)
    }

    /// The t at which the sheet in pattern `signs` is `length` long (mm), the one nearest `near`
    /// when several are: Λ need not be monotonic in t where rows part. `None` when no t on the
    /// path gives that length. The roots are bracketed on the analysis' grid of t, then refined.
    pub fn t_at_length(&self, signs: &[f64], length: f64, near: f64) -> Option<f64> {
        let end = self.cell.beta() * (1.0 - PATH_END_MARGIN);
        let excess = |t: f64| self.length(signs, t).0 - length;
        let grid: Vec<(f64, f64)> =
            (0..=SHEET_SAMPLES).map(|k| end * k as f64 / SHEET_SAMPLES as f64).map(|t| (t, excess(t))).collect();
        grid.windows(2)
            .filter(|pair| pair[0].1 * pair[1].1 <= 0.0 && pair[0].1 != pair[1].1)
            .map(|pair| find_root(excess, pair[0].0, pair[1].0, pair[0].1, pair[1].1, SHEET_T_TOL))
            .min_by(|a, b| (a - near).abs().total_cmp(&(b - near).abs()))
    }

    /// Every branch pattern: `signs` for rows 0..R, in binary order (all expanded first).
    fn patterns(&self) -> Vec<Vec<f64>> {
        (0..1usize << self.rows)
            .map(|bits| (0..self.rows).map(|i| if bits >> i & 1 == 1 { -1.0 } else { 1.0 }).collect())
            .collect()
    }

    /// The samples of t the analysis starts from: a grid over the open path, the rest state and
    /// every row's string switch points.
    fn sample_nodes(&self) -> Vec<f64> {
        let end = self.cell.beta() * (1.0 - PATH_END_MARGIN);
        let mut nodes: Vec<f64> = (1..SHEET_SAMPLES).map(|k| end * k as f64 / SHEET_SAMPLES as f64).collect();
        nodes.push(self.cell.rest_s());
        for model in &self.row_models {
            nodes.extend(model.taut_switch_points().into_iter().filter(|&s| s > 0.0));
        }
        // A node beyond the outermost, so that a state on it (the rest state near the flat
        // fold) is read from both sides.
        let last = nodes.iter().copied().fold(0.0, f64::max);
        nodes.push(0.5 * (last + end));
        nodes.sort_by(f64::total_cmp);
        nodes.dedup_by(|p, q| (*p - *q).abs() < SAME_STATE_TOL);
        nodes
    }

    /// The stable states, barriers and loading of the sheet.
    ///
    /// Patterns of one class ([`class_of`]) have the same energy and length at every t: each
    /// class is solved once and its solution placed on every member pattern.
    pub fn analyze(&self) -> SheetAnalysis {
        self.analyze_on(&self.samples())
    }

    /// [`SheetModel::analyze`] and [`SheetModel::row_limits`] together, sampling the creases once.
    pub fn analyze_with_row_limits(&self) -> (SheetAnalysis, Vec<RowLimit>) {
        let samples = self.samples();
        (self.analyze_on(&samples), self.row_limits_on(&samples))
    }

    fn analyze_on(&self, samples: &Samples) -> SheetAnalysis {
        let patterns = self.patterns();
        let classes: Vec<Class> = self
            .classes(&patterns)
            .into_iter()
            .map(|members| Class { members: members.clone(), ..self.solve_class(samples, &patterns[members[0]]) })
            .collect();
        // Every member's minima: (state, its class, its minimum in the class).
        let mut placed: Vec<(SheetState, usize, usize)> = Vec::new();
        for (c, class) in classes.iter().enumerate() {
            for &p in &class.members {
                for (m, minimum) in class.minima.iter().enumerate() {
                    let state = SheetState {
                        reverted_rows: reverted_rows(&patterns[p]),
                        t: minimum.t,
                        width: minimum.width,
                        length: minimum.length,
                        energy: minimum.energy,
                    };
                    placed.push((state, c, m));
                }
            }
        }
        // By energy; states of equal energy (alike rows reverted) in the order of their rows.
        placed.sort_by(|(a, ..), (b, ..)| {
            if (a.energy - b.energy).abs() <= SAME_ENERGY_REL_TOL * a.energy.abs().max(b.energy.abs()).max(1.0) {
                a.reverted_rows.cmp(&b.reverted_rows)
            } else {
                a.energy.total_cmp(&b.energy)
            }
        });
        let rest = self.cell.rest_s();
        let expanded = (0..placed.len())
            .filter(|&k| placed[k].0.reverted_rows.is_empty())
            .min_by(|&a, &b| (placed[a].0.t - rest).abs().total_cmp(&(placed[b].0.t - rest).abs()));
        let mut barriers = Vec::new();
        if let Some(e) = expanded {
            let (ref home, c, m) = placed[e];
            let leave = classes[c].minima[m].highest_before;
            for (k, (state, c, m)) in placed.iter().enumerate().filter(|(k, _)| *k != e) {
                let top = leave.max(classes[*c].minima[*m].highest_before);
                barriers.push(SheetBarrier { to: k, top, forward: top - home.energy, reverse: top - state.energy });
            }
        }
        let states: Vec<SheetState> = placed.into_iter().map(|(state, ..)| state).collect();
        let first_reached = barriers
            .iter()
            .min_by(|a, b| a.forward.total_cmp(&b.forward).then(states[a.to].energy.total_cmp(&states[b.to].energy)))
            .map(|b| b.to);
        let loading: Vec<LoadingBranch> = classes
            .into_iter()
            // Pattern 0, every row expanded, is a class of its own: the sheet it is loaded from.
            .filter(|class| !class.curve.is_empty() && class.members != [0])
            .map(|class| LoadingBranch {
                patterns: class.members.iter().map(|&p| reverted_rows(&patterns[p])).collect(),
                curve: class.curve,
            })
            .collect();
        let least_energy = least_energy_branch(&loading);
        SheetAnalysis {
            shape: self.shape(),
            states,
            expanded,
            barriers,
            first_reached,
            branch_length: self.rows as f64 * self.cell.at(0.0).length,
            loading,
            least_energy,
        }
    }

    /// The patterns of each class, by index in `patterns`, in the order of their first member.
    fn classes(&self, patterns: &[Vec<f64>]) -> Vec<Vec<usize>> {
        let mut classes: Vec<Vec<usize>> = Vec::new();
        let mut index: std::collections::HashMap<(usize, bool), usize> = std::collections::HashMap::new();
        for (p, signs) in patterns.iter().enumerate() {
            let k = *index.entry(class_of(signs)).or_insert_with(|| {
                classes.push(Vec::new());
                classes.len() - 1
            });
            classes[k].push(p);
        }
        classes
    }

    /// The energy of every class of patterns against the sheet's length over the path, on the
    /// analysis' samples of t: a curve per class, for plots.
    pub fn landscape(&self) -> Vec<PatternCurve> {
        let nodes = self.sample_nodes();
        let terms: Vec<Terms> = nodes.iter().map(|&t| self.terms(t)).collect();
        let patterns = self.patterns();
        self.classes(&patterns)
            .into_iter()
            .map(|members| {
                let signs = &patterns[members[0]];
                PatternCurve {
                    patterns: members.iter().map(|&p| reverted_rows(&patterns[p])).collect(),
                    points: terms
                        .iter()
                        .map(|terms| {
                            let (length, rate) = SheetModel::pattern_length(terms, signs);
                            let energy = self.pattern_energy(terms, signs);
                            (length, energy.energy, energy.slope / rate)
                        })
                        .collect(),
                }
            })
            .collect()
    }

    /// One class's minima, each with the highest energy between it and W1, and its loading
    /// curve, from a member pattern `signs`.
    fn solve_class(&self, samples: &Samples, signs: &[f64]) -> Class {
        let nodes = &samples.nodes;
        let sampled: Vec<Term> = samples.terms.iter().map(|terms| self.pattern_energy(terms, signs)).collect();
        let at = |t: f64| match nodes.binary_search_by(|n| n.total_cmp(&t)) {
            Ok(k) => sampled[k],
            Err(_) => self.pattern_energy(&self.terms(t), signs),
        };
        let minima = stationary_points(|t| at(t).slope, nodes, SHEET_T_TOL)
            .into_iter()
            .filter(|p| p.kind == StationaryKind::Minimum)
            .map(|point| {
                let terms = self.terms(point.s);
                ClassMinimum {
                    t: point.s,
                    width: terms.width,
                    length: SheetModel::pattern_length(&terms, signs).0,
                    energy: self.pattern_energy(&terms, signs).energy,
                    highest_before: self.highest(&at, nodes, point.s),
                }
            })
            .collect();
        let curve = samples
            .terms
            .iter()
            .zip(&sampled)
            .map(|(terms, energy)| (SheetModel::pattern_length(terms, signs), energy))
            .take_while(|((_, rate), _)| *rate < 0.0)
            .map(|((length, rate), energy)| (length, energy.slope / rate, energy.energy))
            .collect();
        Class { members: Vec::new(), minima, curve }
    }

    /// The highest energy for t in [0, `to`] (N·mm) of the pattern whose energy is `at`:
    /// sampled on `nodes`, refined.
    fn highest(&self, at: &impl Fn(f64) -> Term, nodes: &[f64], to: f64) -> f64 {
        let mut window: Vec<f64> = vec![0.0];
        window.extend(nodes.iter().copied().filter(|&t| t > 0.0 && t < to));
        window.push(to);
        let minus = |t: f64| -at(t).energy;
        let values: Vec<f64> = window.iter().map(|&t| minus(t)).collect();
        minimize_sampled(minus, &window, &values, SHEET_T_TOL).map_or(f64::NAN, |(_, value)| -value)
    }
}

/// The rows' distinct strings, each with how many rows carry it.
fn distinct_strings(row_models: &[EnergyModel]) -> Vec<(StringSet, f64)> {
    let mut distinct: Vec<(StringSet, f64)> = Vec::new();
    for row in row_models.iter().map(EnergyModel::strings) {
        match distinct.iter_mut().find(|(strings, _)| strings == row) {
            Some((_, count)) => *count += 1.0,
            None => distinct.push((row.clone(), 1.0)),
        }
    }
    distinct
}

/// The rows on the reverted branch in pattern `signs`.
fn reverted_rows(signs: &[f64]) -> Vec<usize> {
    (0..signs.len()).filter(|&i| signs[i] < 0.0).collect()
}

/// The energy of a class of patterns along the path.
#[derive(Debug, Clone, PartialEq)]
pub struct PatternCurve {
    /// Its patterns, each by its reverted rows.
    pub patterns: Vec<Vec<usize>>,
    /// (sheet length, energy, force dU/dΛ) from W1 (t = 0) towards the flat ends of the path
    /// (mm, N·mm, N); the force is infinite where the length turns.
    pub points: Vec<(f64, f64, f64)>,
}

/// The terms of every pattern on the analysis' samples of t.
struct Samples {
    nodes: Vec<f64>,
    terms: Vec<Terms>,
}

impl Samples {
    /// The terms at `t` when it is one of the nodes.
    fn at(&self, t: f64) -> Option<&Terms> {
        self.nodes.binary_search_by(|n| n.total_cmp(&t)).ok().map(|k| &self.terms[k])
    }
}

/// What one class of patterns shares.
struct Class {
    /// Its patterns, by index in binary order.
    members: Vec<usize>,
    minima: Vec<ClassMinimum>,
    /// (length, force, energy) from W1 while the length decreases (mm, N, N·mm).
    curve: Vec<(f64, f64, f64)>,
}

/// A minimum of a class, and the highest energy between it and W1.
struct ClassMinimum {
    t: f64,
    width: f64,
    length: f64,
    energy: f64,
    highest_before: f64,
}

/// The loading branch of least energy at the shortest length every branch reaches: where a
/// squeezed sheet that went on, not knowing, would be cheapest.
fn least_energy_branch(branches: &[LoadingBranch]) -> Option<usize> {
    let common =
        branches.iter().map(|b| b.curve.last().map_or(f64::INFINITY, |p| p.0)).fold(f64::NEG_INFINITY, f64::max);
    let energy_at = |branch: &LoadingBranch| {
        // The curve's length decreases: find the segment holding `common` and interpolate.
        let curve = &branch.curve;
        let k = curve.iter().position(|p| p.0 <= common)?;
        if k == 0 {
            return Some(curve[0].2);
        }
        let (a, b) = (curve[k - 1], curve[k]);
        let span = a.0 - b.0;
        let f = if span > 0.0 { (a.0 - common) / span } else { 1.0 };
        Some(a.2 + f * (b.2 - a.2))
    };
    branches
        .iter()
        .enumerate()
        .filter_map(|(k, b)| energy_at(b).map(|e| (k, e)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(k, _)| k)
}

#[cfg(test)]
mod tests {
    use super::tests_support::*;

    /// The fast terms against the brute-force count on sheets of one, two and three rows and
    /// columns, two cells, every pattern, across the path.
    #[test]
    fn the_fast_terms_count_every_crease_and_string_of_the_sheet() {
        let other_cell = "[pattern]\nalpha = 75\nbeta = 30\na = 10\nc = 40\nrest_psi = 40\n";
        for (rows, columns) in [(1, 2), (2, 1), (3, 2), (2, 3)] {
            let bands = format!("[tessellation.strings]\nrest_length = {:?}\n", [20.0, 21.0, 22.5][..rows].to_vec());
            let shape = format!("[tessellation]\nrows = {rows}\ncolumns = {columns}\n{bands}");
            let other = Design::from_toml(&format!("{other_cell}{shape}"), "other").unwrap();
            for model in [sheet(rows, columns, &bands), SheetModel::of(&other)] {
                for signs in model.patterns() {
                    for fraction in [0.02, 0.1, 0.35, 0.6, 0.9, 0.98] {
                        let t = fraction * model.cell.beta();
                        let (fast, _) = model.energy(&signs, t);
                        let slow = brute_force(&model, &signs, t);
                        assert!(
                            (fast - slow).abs() <= 1e-9 * slow.abs().max(1.0),
                            "{signs:?} at {t}: {fast} vs {slow}"
                        );
                    }
                }
            }
        }
    }

    /// The hand count of a uniform R × C sheet in the state s, every row alike: R·C cells, each
    /// with its four creases and two strings; R·(C − 1) pairs of cells side by side, each sharing
    /// an X-parallel and a Y-parallel crease; C·(R − 1) pairs of rows' cells, each sharing a
    /// c1-parallel and a c2-parallel crease. In a uniform sheet each shared crease is a translate
    /// of the cell's parallel crease with the opposite mountain/valley: it turns by as much, so it
    /// stores what that crease stores in the cell's model.
    #[test]
    fn a_uniform_sheet_stores_its_hand_count_of_cell_creases_and_strings() {
        let (rows, columns) = (4, 3);
        let model = sheet(rows, columns, "");
        let cell_model = EnergyModel::of(&design(""));
        let rest = cell_model.cell().at(cell_model.cell().rest_s()).dihedral;
        for s in [0.5, 0.2, -0.2, -0.5] {
            let point = cell_model.at(s);
            let crease = |k: usize| {
                let weight =
                    model.row_models[0].hinge_stiffness() * model.cell.crease_length(crate::pattern::Crease::ALL[k]);
                0.5 * weight * (point.point.dihedral[k] - rest[k]).powi(2)
            };
            let (x, c1, y, c2) = (crease(0), crease(1), crease(2), crease(3));
            let (r, c) = (rows as f64, columns as f64);
            let hand = r * c * point.energy + r * (c - 1.0) * (x + y) + c * (r - 1.0) * (c1 + c2);
            let signs = vec![s.signum(); rows];
            let (sheet_energy, _) = model.energy(&signs, s.abs());
            assert!((sheet_energy - hand).abs() <= 1e-9 * hand.max(1.0), "s = {s}: {sheet_energy} vs {hand}");
        }
    }

    #[test]
    fn the_rate_along_t_matches_central_differences() {
        let model = sheet(3, 2, "[tessellation.strings]\nrest_length = [20.0, 21.0, 22.5]\n");
        let h = 1e-6;
        for signs in model.patterns() {
            for t in [0.1, 0.4, 0.7] {
                let (_, slope) = model.energy(&signs, t);
                let fd = (model.energy(&signs, t + h).0 - model.energy(&signs, t - h).0) / (2.0 * h);
                assert!((slope - fd).abs() <= 1e-6 * slope.abs().max(1.0), "{signs:?} at {t}: {slope} vs {fd}");
                let (_, rate) = model.length(&signs, t);
                let fd = (model.length(&signs, t + h).0 - model.length(&signs, t - h).0) / (2.0 * h);
                assert!((rate - fd).abs() <= 1e-6 * rate.abs().max(1.0));
            }
        }
    }

    #[test]
    fn a_one_by_one_sheet_has_the_cells_stable_states() {
        let design = design("");
        let cell = super::super::analyze(&EnergyModel::of(&design), &super::super::AnalysisSettings::DEFAULT);
        let sheet = SheetModel::of(&design).analyze();
        assert_eq!(sheet.states.len(), cell.stable_states.len());
        for state in &cell.stable_states {
            let found =
                sheet.states.iter().find(|s| (s.length - state.point.length).abs() < 1e-9).expect("the same state");
            assert!((found.energy - state.energy).abs() < 1e-9, "{found:?} vs {}", state.energy);
        }
    }
}

#[cfg(test)]
mod verified {
    use super::tests_support::*;

    fn signs_of(model: &SheetModel, reverted: &[usize]) -> Vec<f64> {
        (0..model.rows).map(|i| if reverted.contains(&i) { -1.0 } else { 1.0 }).collect()
    }

    /// The t of a length is the t that gave it, on every pattern of three rows, the root nearest
    /// `near` when the length turns; and there is none for a length no t gives.
    #[test]
    fn the_t_of_a_length_is_the_t_that_gave_it() {
        let model = sheet(3, 2, "");
        for signs in model.patterns() {
            for t in [0.05, 0.3, 0.6] {
                let (length, _) = model.length(&signs, t);
                let found = model.t_at_length(&signs, length, t).expect("a length the pattern reaches");
                assert!((found - t).abs() < 1e-9, "{signs:?} at t = {t}: found {found}");
            }
            assert_eq!(model.t_at_length(&signs, 1e6, 0.3), None, "{signs:?}: no t makes the sheet a kilometre long");
        }
    }

    /// Every barrier's top is the highest energy on the way from the expanded sheet to W1 and
    /// on to its state, found again by a dense scan of the energy.
    #[test]
    fn each_barrier_is_the_highest_energy_on_the_way_through_w1() {
        let model = sheet(4, 3, "[tessellation.strings]\nrest_length = [20.0, 20.5, 21.0, 21.5]\n");
        let analysis = model.analyze();
        let home = &analysis.states[analysis.expanded.unwrap()];
        let highest = |signs: &[f64], to: f64| {
            (0..=20_000).map(|k| model.energy(signs, to * k as f64 / 20_000.0).0).fold(f64::NEG_INFINITY, f64::max)
        };
        let leave = highest(&[1.0; 4], home.t);
        assert_eq!(analysis.barriers.len(), analysis.states.len() - 1);
        for barrier in &analysis.barriers {
            let state = &analysis.states[barrier.to];
            let scanned = leave.max(highest(&signs_of(&model, &state.reverted_rows), state.t));
            assert!(
                scanned <= barrier.top + 1e-9 && barrier.top - scanned < 1e-6 * barrier.top,
                "{barrier:?}: {scanned}"
            );
            assert!((barrier.reverse - (barrier.top - state.energy)).abs() < 1e-9);
        }
    }

    /// Every pattern has as many stable states as a dense scan of its energy has local minima,
    /// each within a grid step of one found; on a sheet of cells that do not snap alone, some
    /// patterns have none.
    #[test]
    fn the_stable_states_are_the_minima_a_dense_scan_finds() {
        let model = sheet(3, 2, "[strings]\nrest_length = 28\n[tessellation.strings]\nmodulus = [14.0, 12.0, 10.0]\n");
        let analysis = model.analyze();
        let end = model.cell.beta() * (1.0 - PATH_END_MARGIN);
        let steps = 20_000;
        let step = end / steps as f64;
        let mut none = 0;
        for signs in model.patterns() {
            let energy: Vec<f64> = (1..steps).map(|k| model.energy(&signs, k as f64 * step).0).collect();
            let scanned: Vec<f64> = (1..energy.len() - 1)
                .filter(|&k| energy[k] < energy[k - 1] && energy[k] <= energy[k + 1])
                .map(|k| (k + 1) as f64 * step)
                .collect();
            let reverted: Vec<usize> = (0..signs.len()).filter(|&i| signs[i] < 0.0).collect();
            let found: Vec<f64> = analysis.states.iter().filter(|s| s.reverted_rows == reverted).map(|s| s.t).collect();
            assert_eq!(found.len(), scanned.len(), "{reverted:?}: {found:?} vs {scanned:?}");
            none += usize::from(scanned.is_empty());
            for t in scanned {
                assert!(found.iter().any(|f| (f - t).abs() <= 2.0 * step), "{reverted:?}: {t} in {found:?}");
            }
        }
        assert!(none > 0 && none < 8, "some patterns hold no state, some do: {none}");
    }

    /// The cheapest loading branch is the one of least energy at the shortest length every
    /// branch reaches, found again by solving each branch's length for that length.
    #[test]
    fn the_cheapest_loading_branch_is_cheapest_at_the_common_length() {
        let model = sheet(4, 3, "[tessellation.strings]\nmodulus = [16.0, 12.0, 10.0, 8.0]\n");
        let analysis = model.analyze();
        assert!(analysis.loading.len() > 1, "several branches to choose from");
        let common = analysis.loading.iter().map(|b| b.curve.last().unwrap().0).fold(f64::NEG_INFINITY, f64::max);
        let energy_at_common = |branch: &LoadingBranch| {
            let signs = signs_of(&model, &branch.patterns[0]);
            // The length decreases along the branch from W1 (t = 0) on: bracket its first
            // crossing of `common` on a grid, then bisect.
            let end = model.cell.beta() * (1.0 - PATH_END_MARGIN);
            let grid: Vec<f64> = (0..=2000).map(|k| end * k as f64 / 2000.0).collect();
            let k = grid.iter().position(|&t| model.length(&signs, t).0 <= common).unwrap();
            let (mut lo, mut hi) = (grid[k.saturating_sub(1)], grid[k]);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if model.length(&signs, mid).0 > common { lo = mid } else { hi = mid }
            }
            model.energy(&signs, 0.5 * (lo + hi)).0
        };
        let energies: Vec<f64> = analysis.loading.iter().map(energy_at_common).collect();
        let cheapest = (0..energies.len()).min_by(|&a, &b| energies[a].total_cmp(&energies[b])).unwrap();
        assert_eq!(analysis.least_energy, Some(cheapest), "{energies:?}");
    }
}

#[cfg(test)]
mod programming {
    use super::tests_support::*;

    /// The strings of a cell span its far corners, W apart whatever its branch: so a row's
    /// strings store the same energy whether the row is expanded or reverted, and swapping the
    /// rows' strings changes no pattern's energy. In the rigid, mode-locked sheet per-row bands
    /// shift every pattern alike; they cannot reorder the hybrid states.
    #[test]
    fn per_row_strings_cannot_tell_which_rows_are_reverted() {
        let rising = sheet(
            4,
            2,
            "[tessellation.strings]\nrest_length = [19.0, 20.0, 20.5, 21.0]\nmodulus = [6.0, 12.0, 18.0, 24.0]\n",
        );
        let falling = sheet(
            4,
            2,
            "[tessellation.strings]\nrest_length = [21.0, 20.5, 20.0, 19.0]\nmodulus = [24.0, 18.0, 12.0, 6.0]\n",
        );
        for signs in rising.patterns() {
            for t in [0.05, 0.3, 0.6] {
                let (a, b) = (brute_force(&rising, &signs, t), brute_force(&falling, &signs, t));
                assert!((a - b).abs() <= 1e-9 * a.abs().max(1.0), "{signs:?} at {t}: {a} vs {b}");
            }
        }
    }

    /// Between two rows, the crease angle depends on the upper row's branch only: X is even in
    /// s, so a reverted row below an expanded one meets it as an expanded row does. Hybrids with
    /// as many reverted rows store the same energy unless row 0, whose lower edge is free, is
    /// among them.
    #[test]
    fn hybrids_differ_only_by_their_count_and_whether_row_zero_reverts() {
        let model = sheet(4, 3, "");
        let t = 0.4;
        let class = |signs: &[f64]| (signs.iter().filter(|s| **s < 0.0).count(), signs[0] < 0.0);
        let patterns = model.patterns();
        for a in &patterns {
            for b in &patterns {
                if class(a) == class(b) {
                    let (ea, eb) = (brute_force(&model, a, t), brute_force(&model, b, t));
                    assert!((ea - eb).abs() <= 1e-9 * ea.abs().max(1.0), "{a:?} and {b:?}");
                }
            }
        }
        let (one_at_zero, one_above) =
            (brute_force(&model, &[-1.0, 1.0, 1.0, 1.0], t), brute_force(&model, &[1.0, -1.0, 1.0, 1.0], t));
        assert!(one_above > one_at_zero + 1e-3, "row 0's free edge makes its reverting cheaper");
    }
}

#[cfg(test)]
mod tests_support {
    pub use super::*;
    pub use crate::pattern::{PathPoint, Tessellation, fold_angle, sheet_positions};

    /// The energy of every crease and string of the whole sheet, from the vertex positions alone:
    /// the slow, general count the fast terms must agree with.
    pub fn brute_force(model: &SheetModel, signs: &[f64], t: f64) -> f64 {
        let pattern = Tessellation::sheet(model.rows, model.columns);
        let rest_rows = vec![model.cell.at(model.cell.rest_s()); model.rows];
        let rows: Vec<PathPoint> = signs.iter().map(|&sign| model.cell.at(sign * t)).collect();
        let ones = vec![1.0; model.rows];
        let (x, _) = sheet_positions(&model.cell, &pattern, &rows, signs);
        let (x0, _) = sheet_positions(&model.cell, &pattern, &rest_rows, &ones);
        let angle = |x: &[nalgebra::Point3<f64>], crease| {
            let [i, j, k, l] = pattern.hinge(crease).map(|n| x[n].coords);
            fold_angle(&i, &j, &k, &l).angle
        };
        let creases: f64 = pattern
            .creases
            .iter()
            .map(|crease| {
                let turn = angle(&x, crease) - angle(&x0, crease);
                0.5 * model.row_models[0].hinge_stiffness() * model.cell.crease_length(crease.crease) * turn * turn
            })
            .sum();
        let strings: f64 = pattern
            .strings
            .iter()
            .map(|segment| {
                let [a, b] = segment.anchors.map(|n| x[n]);
                let set = model.row_models[segment.cell[0]].strings();
                let half = StringSet { strands: vec![set.strands[segment.pair as usize].clone()], ..set.clone() };
                half.energy((b - a).norm())
            })
            .sum();
        creases + strings
    }

    pub fn design(extra: &str) -> Design {
        let text = format!("[pattern]\nalpha = 60\nbeta = 45\na = 25\nc = 20\nrest_psi = 60\n{extra}");
        Design::from_toml(&text, "sheet").unwrap()
    }

    pub fn sheet(rows: usize, columns: usize, extra: &str) -> SheetModel {
        SheetModel::of(&design(&format!("[tessellation]\nrows = {rows}\ncolumns = {columns}\n{extra}")))
    }
}
