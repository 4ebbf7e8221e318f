//! Nesting pieces by their outlines: a sheet's base pieces are strips and L shapes whose boxes
//! are mostly empty, so packing the boxes in shelves wastes most of the paper.
//!
//! Each sheet's usable area is a grid of square cells. A piece's footprint is the set of cells
//! whose centre lies within `spacing / 2 + cell · √2 / 2` of its outline (or inside it), found
//! row by row and exactly: a row's cells are those on the line through their centres that fall
//! inside the outline or inside the capsule around one of its edges. Two pieces whose
//! footprints share no cell keep at least `spacing` apart: were they closer, the cell holding
//! the midpoint of their closest points would lie in both footprints. Pieces are placed largest
//! first, each at the highest and then leftmost grid position on the first sheet where one of
//! its turns fits, bottom-left fill with the sheet's top edge as the floor.

use super::polygon::P2;
use rayon::prelude::*;

/// Side of the grid's cells (mm). Pieces keep at least `spacing` apart, and where they face
/// each other up to about 3.4 mm more: the footprints' margin and their rounding to whole cells.
/// Half-millimetre cells packed the uniform template's square sheets (docs/sheet-nets.md) onto as
/// many sheets in twice the time.
const CELL: f64 = 1.0;
/// Slack for a piece exactly as wide or tall as the usable area (mm).
const FIT_SLACK: f64 = 1e-9;

/// Which cells a piece covers, placed with the lower left corner of its box at a grid point:
/// for each row of cells (relative to that point), the runs of cells covered.
#[derive(Debug, Clone)]
pub(super) struct Footprint {
    /// `(row, runs)`, rows from the top down, each run an inclusive range of cell columns.
    rows: Vec<(i64, Vec<(i64, i64)>)>,
    /// The box's width and height (mm).
    size: [f64; 2],
    /// Cells whose centres lie inside the box: wherever the piece goes, these are on the grid.
    in_box: i64,
}

impl Footprint {
    /// The footprint of `outline` (its box's lower left corner at the origin, `size` its box)
    /// for pieces kept `spacing` apart.
    pub(super) fn of(outline: &[P2], size: [f64; 2], spacing: f64) -> Footprint {
        let reach = 0.5 * spacing + CELL * std::f64::consts::FRAC_1_SQRT_2;
        let n = outline.len();
        let edges: Vec<(P2, P2)> = (0..n).map(|i| (outline[i], outline[(i + 1) % n])).collect();
        let row_of = |y: f64| (y / CELL - 0.5).floor() as i64;
        let (first, last) = (row_of(-reach), row_of(size[1] + reach) + 1);
        // The edges near each row's centre line: row r's are `near[start[r]..start[r + 1]]`.
        let rows_of = |(a, b): &(P2, P2)| {
            let (lo, hi) = (a.y.min(b.y) - reach, a.y.max(b.y) + reach);
            row_of(lo).max(first)..=(row_of(hi) + 1).min(last)
        };
        let mut start = vec![0; (last - first + 2) as usize];
        for row in edges.iter().flat_map(rows_of) {
            start[(row - first + 1) as usize] += 1;
        }
        for r in 1..start.len() {
            start[r] += start[r - 1];
        }
        let mut filled = start.clone();
        let mut near = vec![0; start[start.len() - 1]];
        for (k, edge) in edges.iter().enumerate() {
            for row in rows_of(edge) {
                let slot = &mut filled[(row - first) as usize];
                near[*slot] = k;
                *slot += 1;
            }
        }
        let mut rows = Vec::new();
        let (mut spans, mut crossings): (Vec<(f64, f64)>, Vec<f64>) = (Vec::new(), Vec::new());
        for row in (first..=last).rev() {
            let y = (row as f64 + 0.5) * CELL;
            spans.clear();
            crossings.clear();
            let r = (row - first) as usize;
            for &k in &near[start[r]..start[r + 1]] {
                let (a, b) = edges[k];
                spans.extend(capsule_span(&a, &b, reach, y));
                if (a.y > y) != (b.y > y) {
                    crossings.push(a.x + (y - a.y) / (b.y - a.y) * (b.x - a.x));
                }
            }
            crossings.sort_by(f64::total_cmp);
            spans.extend(crossings.chunks_exact(2).map(|pair| (pair[0], pair[1])));
            let runs = cell_runs(&mut spans);
            if !runs.is_empty() {
                rows.push((row, runs));
            }
        }
        let last_column = (size[0] / CELL - 0.5).floor() as i64;
        let in_box = rows
            .iter()
            .filter(|(row, _)| (0.0..=size[1]).contains(&((*row as f64 + 0.5) * CELL)))
            .flat_map(|(_, runs)| runs)
            .map(|&(a, b)| (b.min(last_column) - a.max(0) + 1).max(0))
            .sum();
        Footprint { rows, size, in_box }
    }

    /// Cells covered, for ordering pieces largest first.
    pub(super) fn cells(&self) -> i64 {
        self.rows.iter().flat_map(|(_, runs)| runs).map(|(a, b)| b - a + 1).sum()
    }
}

/// The part of the line at height `y` within `reach` of the segment `a b`: the capsule around
/// the segment is convex, the union of the discs at its ends and the rectangle along it, so its
/// section is the interval spanned by theirs.
fn capsule_span(a: &P2, b: &P2, reach: f64, y: f64) -> Option<(f64, f64)> {
    let mut span: Option<(f64, f64)> = None;
    let mut widen = |x0: f64, x1: f64| {
        span = Some(match span {
            Some((lo, hi)) => (lo.min(x0), hi.max(x1)),
            None => (x0, x1),
        });
    };
    for end in [a, b] {
        let dy = y - end.y;
        if dy.abs() <= reach {
            let half = (reach * reach - dy * dy).sqrt();
            widen(end.x - half, end.x + half);
        }
    }
    let along = b - a;
    let length = along.norm();
    if length > 0.0 {
        let normal = nalgebra::Vector2::new(-along.y, along.x) * (reach / length);
        let corners = [a + normal, b + normal, b - normal, a - normal];
        for i in 0..4 {
            let (p, q) = (corners[i], corners[(i + 1) % 4]);
            if (p.y - y) * (q.y - y) <= 0.0 {
                if p.y == q.y {
                    widen(p.x.min(q.x), p.x.max(q.x));
                } else {
                    let x = p.x + (y - p.y) / (q.y - p.y) * (q.x - p.x);
                    widen(x, x);
                }
            }
        }
    }
    span
}

/// The runs of cell columns whose centres lie in the union of `spans` (mm along the row).
fn cell_runs(spans: &mut [(f64, f64)]) -> Vec<(i64, i64)> {
    spans.sort_unstable_by(|p, q| p.0.total_cmp(&q.0));
    let mut runs: Vec<(i64, i64)> = Vec::new();
    for &mut (x0, x1) in spans {
        let (from, to) = ((x0 / CELL - 0.5).ceil() as i64, (x1 / CELL - 0.5).floor() as i64);
        if from > to {
            continue;
        }
        match runs.last_mut() {
            Some(last) if from <= last.1 + 1 => last.1 = last.1.max(to),
            _ => runs.push((from, to)),
        }
    }
    runs
}

/// One sheet's usable area as a grid of cells, each taken or free.
#[derive(Debug, Clone)]
pub(super) struct Grid {
    /// The usable area (mm).
    size: [f64; 2],
    columns: i64,
    rows: i64,
    /// Row by row from the bottom, 64 cells to a word.
    taken: Vec<Vec<u64>>,
    /// Cells not taken.
    free: i64,
}

impl Grid {
    /// The empty grid over a usable area of `size` (mm).
    pub(super) fn new(size: [f64; 2]) -> Grid {
        let columns = (size[0] / CELL).ceil().max(1.0) as i64;
        let rows = (size[1] / CELL).ceil().max(1.0) as i64;
        let words = (columns as usize).div_ceil(64);
        Grid { size, columns, rows, taken: vec![vec![0; words]; rows as usize], free: columns * rows }
    }

    /// The grid point (column, row) of the highest, then leftmost, place where `footprint`
    /// takes no taken cell and its box stays inside the area; `None` if there is none.
    pub(super) fn place(&self, footprint: &Footprint) -> Option<[i64; 2]> {
        let last = |axis: usize| ((self.size[axis] - footprint.size[axis]) / CELL + FIT_SLACK).floor() as i64;
        let (last_column, last_row) = (last(0), last(1));
        let runs: Vec<(i64, i64, i64)> =
            footprint.rows.iter().flat_map(|(dy, runs)| runs.iter().map(move |&(a, b)| (*dy, a, b))).collect();
        // The run that met a taken cell last is tried first: the next place along is likeliest
        // to fail on it too. Which run fails first changes how far a failure skips, never
        // which place is found.
        let mut first = 0;
        for row in (0..=last_row).rev() {
            let mut column = 0;
            'columns: while column <= last_column {
                for k in (first..runs.len()).chain(0..first) {
                    let (dy, a, b) = runs[k];
                    let y = row + dy;
                    if !(0..self.rows).contains(&y) {
                        continue;
                    }
                    let (from, to) = ((column + a).max(0), (column + b).min(self.columns - 1));
                    if let Some(taken) = self.last_taken(y, from, to) {
                        // No place further left than past this cell can hold this run.
                        column = taken - a + 1;
                        first = k;
                        continue 'columns;
                    }
                }
                return Some([column, row]);
            }
        }
        None
    }

    /// Marks the cells of `footprint` placed at `at` taken.
    pub(super) fn take(&mut self, footprint: &Footprint, at: [i64; 2]) {
        for (dy, runs) in &footprint.rows {
            let y = at[1] + dy;
            if !(0..self.rows).contains(&y) {
                continue;
            }
            for &(a, b) in runs {
                for x in (at[0] + a).max(0)..=(at[0] + b).min(self.columns - 1) {
                    let word = &mut self.taken[y as usize][(x / 64) as usize];
                    let bit = 1 << (x % 64);
                    if *word & bit == 0 {
                        *word |= bit;
                        self.free -= 1;
                    }
                }
            }
        }
    }

    /// The last taken cell of row `y` from column `from` to `to` (inclusive).
    fn last_taken(&self, y: i64, from: i64, to: i64) -> Option<i64> {
        if from > to {
            return None;
        }
        let row = &self.taken[y as usize];
        let (first_word, last_word) = (from / 64, to / 64);
        for word in (first_word..=last_word).rev() {
            let mut bits = row[word as usize];
            if word == last_word && to % 64 != 63 {
                bits &= (1u64 << (to % 64 + 1)) - 1;
            }
            if word == first_word {
                bits &= !0u64 << (from % 64);
            }
            if bits != 0 {
                return Some(word * 64 + 63 - i64::from(bits.leading_zeros()));
            }
        }
        None
    }

    /// Where the grid point `at` lies, from the usable area's lower left corner (mm).
    pub(super) fn offset(at: [i64; 2]) -> [f64; 2] {
        [at[0] as f64 * CELL, at[1] as f64 * CELL]
    }
}

/// Where [`nest`] puts a piece: on which sheet (from 0), turned which of its ways, with the lower
/// left corner of its box how far from the usable area's (mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Nested {
    /// The sheet, from 0 in the order they were started.
    pub sheet: usize,
    /// The piece, as an index into the ways [`nest`] was given.
    pub piece: usize,
    /// Which of the piece's ways it lies.
    pub turn: usize,
    /// Its box's lower left corner from the usable area's (mm).
    pub offset: [f64; 2],
}

/// Nests pieces onto as many usable areas of `usable` (mm) as it takes, `spacing` apart: each
/// piece is given as the ways it may lie, `(outline, box size)` with the box's lower left corner
/// at the origin, each fitting the area. The largest pieces go first. `None` if a piece has no
/// way that fits an empty area, or once they need more than `at_most` areas: a piece never
/// leaves an area it was put on, so the count only grows.
pub(super) fn nest(
    ways: &[Vec<(&[P2], [f64; 2])>],
    usable: [f64; 2],
    spacing: f64,
    at_most: usize,
) -> Option<Vec<Nested>> {
    let footprints: Vec<Vec<Footprint>> = ways
        .par_iter()
        .map(|turns| turns.iter().map(|&(outline, size)| Footprint::of(outline, size, spacing)).collect())
        .collect();
    let mut order: Vec<usize> = (0..ways.len()).collect();
    let largest = |k: usize| footprints[k].iter().map(Footprint::cells).min().unwrap_or(0);
    order.sort_by_key(|&k| std::cmp::Reverse(largest(k)));
    let mut grids: Vec<Grid> = Vec::new();
    let mut nested = Vec::with_capacity(ways.len());
    for piece in order {
        let best_on = |grid: &Grid| {
            footprints[piece]
                .par_iter()
                .enumerate()
                .filter_map(|(turn, footprint)| grid.place(footprint).map(|at| (turn, at)))
                .max_by(|(t0, a0), (t1, a1)| a0[1].cmp(&a1[1]).then(a1[0].cmp(&a0[0])).then(t1.cmp(t0)))
        };
        // A sheet with fewer free cells than any way of the piece covers inside its box cannot
        // hold it.
        let needs = footprints[piece].iter().map(|footprint| footprint.in_box).min().unwrap_or(0);
        let found = grids
            .iter()
            .enumerate()
            .filter(|(_, grid)| grid.free >= needs)
            .find_map(|(sheet, grid)| best_on(grid).map(|place| (sheet, place)));
        let (sheet, (turn, at)) = match found {
            Some(found) => found,
            None if grids.len() == at_most => return None,
            None => {
                let grid = Grid::new(usable);
                let place = best_on(&grid)?;
                grids.push(grid);
                (grids.len() - 1, place)
            }
        };
        grids[sheet].take(&footprints[piece][turn], at);
        nested.push(Nested { sheet, piece, turn, offset: Grid::offset(at) });
    }
    Some(nested)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layers::polygon::{boundary_distance, contains};

    fn square(side: f64) -> Vec<P2> {
        vec![P2::new(0.0, 0.0), P2::new(side, 0.0), P2::new(side, side), P2::new(0.0, side)]
    }

    /// An L `width` wide and `height` tall, its arms `thickness` thick, its corner at the origin.
    fn ell(width: f64, height: f64, thickness: f64) -> Vec<P2> {
        vec![
            P2::new(0.0, 0.0),
            P2::new(width, 0.0),
            P2::new(width, thickness),
            P2::new(thickness, thickness),
            P2::new(thickness, height),
            P2::new(0.0, height),
        ]
    }

    #[test]
    fn a_footprint_holds_every_cell_near_its_outline_and_no_cell_far_from_it() {
        let outline = ell(30.0, 20.0, 5.0);
        let spacing = 3.0;
        let footprint = Footprint::of(&outline, [30.0, 20.0], spacing);
        let reach = 0.5 * spacing + CELL * std::f64::consts::FRAC_1_SQRT_2;
        let covered = |column: i64, row: i64| {
            footprint.rows.iter().any(|(r, runs)| *r == row && runs.iter().any(|(a, b)| (*a..=*b).contains(&column)))
        };
        let n = outline.len();
        for row in -10..60 {
            for column in -10..80 {
                let centre = P2::new((column as f64 + 0.5) * CELL, (row as f64 + 0.5) * CELL);
                let distance = (0..n)
                    .map(|i| crate::layers::polygon::point_segment(&centre, &outline[i], &outline[(i + 1) % n]))
                    .fold(f64::INFINITY, f64::min);
                let near = contains(&outline, &centre) || distance <= reach;
                assert_eq!(covered(column, row), near, "cell ({column}, {row}) at {distance} mm");
            }
        }
    }

    #[test]
    fn two_ls_interlock_where_their_boxes_could_not_and_keep_their_spacing() {
        // An L 60 mm wide and tall with arms 10 mm thick, and the same L turned half a turn: their
        // boxes cannot share an area 75 mm square, but the Ls fit into each other.
        let l = ell(60.0, 60.0, 10.0);
        let turned: Vec<P2> = l.iter().map(|p| P2::new(60.0 - p.x, 60.0 - p.y)).collect();
        let spacing = 3.0;
        let mut grid = Grid::new([75.0, 75.0]);
        let mut placed = Vec::new();
        for outline in [&l, &turned] {
            let footprint = Footprint::of(outline, [60.0, 60.0], spacing);
            let at = grid.place(&footprint).expect("the L fits");
            grid.take(&footprint, at);
            let [dx, dy] = Grid::offset(at);
            placed.push(outline.iter().map(|p| P2::new(p.x + dx, p.y + dy)).collect::<Vec<_>>());
        }
        assert!(boundary_distance(&placed[0], &placed[1]) >= spacing);
        assert!(!contains(&placed[0], &placed[1][0]) && !contains(&placed[1], &placed[0][0]));
        for outline in &placed {
            assert!(outline.iter().all(|p| (0.0..=75.0).contains(&p.x) && (0.0..=75.0).contains(&p.y)));
        }
        // The square between their arms is less than 40 mm.
        assert_eq!(grid.place(&Footprint::of(&square(40.0), [40.0, 40.0], spacing)), None);
    }

    #[test]
    fn the_highest_then_leftmost_place_is_taken() {
        let mut grid = Grid::new([100.0, 50.0]);
        let footprint = Footprint::of(&square(10.0), [10.0, 10.0], 2.0);
        let first = grid.place(&footprint).expect("room");
        assert_eq!(Grid::offset(first), [0.0, 40.0], "in the upper left corner");
        grid.take(&footprint, first);
        let second = grid.place(&footprint).expect("room");
        assert_eq!(second[1], first[1], "beside the first, at the top");
        let gap = Grid::offset(second)[0] - 10.0;
        let reach = 1.0 + CELL * std::f64::consts::FRAC_1_SQRT_2;
        assert!(gap >= 2.0 && gap <= 2.0 * (reach + CELL), "{gap} mm from the first");
    }

    #[test]
    fn a_grid_counts_its_free_cells_and_a_box_holds_the_cells_a_piece_needs_anywhere() {
        let mut grid = Grid::new([40.0, 30.0]);
        assert_eq!(grid.free, 40 * 30);
        // A 10 mm square at the upper left corner: its footprint reaches past the grid's edges,
        // which take only the cells on the grid; the 100 cells of its box are always on it.
        let footprint = Footprint::of(&square(10.0), [10.0, 10.0], 2.0);
        assert_eq!(footprint.in_box, 100);
        let at = grid.place(&footprint).expect("room");
        grid.take(&footprint, at);
        let on_grid: i64 = footprint
            .rows
            .iter()
            .filter(|(row, _)| (0..grid.rows).contains(&(at[1] + row)))
            .flat_map(|(_, runs)| runs)
            .map(|&(a, b)| (b + at[0]).min(grid.columns - 1) - (a + at[0]).max(0) + 1)
            .sum();
        assert!(on_grid < footprint.cells(), "the footprint reaches past the edges");
        assert_eq!(grid.free, 40 * 30 - on_grid);
        // Taking the same cells again frees none and takes none.
        grid.take(&footprint, at);
        assert_eq!(grid.free, 40 * 30 - on_grid);
    }

    /// Whether `footprint` placed at `at` covers only free cells, cell by cell.
    fn fits_at(grid: &Grid, footprint: &Footprint, at: [i64; 2]) -> bool {
        footprint.rows.iter().all(|(dy, runs)| {
            let y = at[1] + dy;
            !(0..grid.rows).contains(&y)
                || runs.iter().all(|&(a, b)| {
                    ((at[0] + a).max(0)..=(at[0] + b).min(grid.columns - 1))
                        .all(|x| grid.taken[y as usize][(x / 64) as usize] & (1 << (x % 64)) == 0)
                })
        })
    }

    #[test]
    fn a_place_is_the_first_free_one_a_cell_by_cell_search_finds_from_the_top_left() {
        // An L whose arms catch on what is taken at different rows, on a grid cluttered with
        // squares and Ls: the search that skips past a taken cell, from whichever run met one
        // last, finds the place that trying every grid point in turn finds.
        let l = ell(24.0, 18.0, 4.0);
        let shapes = [(square(7.0), [7.0, 7.0]), (l, [24.0, 18.0]), (square(3.0), [3.0, 3.0])];
        let footprints: Vec<Footprint> = shapes.iter().map(|(o, size)| Footprint::of(o, *size, 2.0)).collect();
        let mut grid = Grid::new([90.0, 70.0]);
        let mut placed = 0;
        for k in 0..40 {
            let footprint = &footprints[k % 3];
            let last = |axis: usize| ((grid.size[axis] - footprint.size[axis]) / CELL).floor() as i64;
            let searched = (0..=last(1))
                .rev()
                .flat_map(|row| (0..=last(0)).map(move |column| [column, row]))
                .find(|&at| fits_at(&grid, footprint, at));
            assert_eq!(grid.place(footprint), searched, "piece {k}");
            let Some(at) = searched else { continue };
            grid.take(footprint, at);
            placed += 1;
        }
        assert!((10..40).contains(&placed), "{placed} of 40 pieces placed: the grid filled up");
    }

    #[test]
    fn nesting_gives_up_once_it_needs_more_areas_than_allowed() {
        // Three squares of which no two fit one area.
        let outline = square(30.0);
        let ways: Vec<Vec<(&[P2], [f64; 2])>> = vec![vec![(outline.as_slice(), [30.0, 30.0])]; 3];
        assert!(nest(&ways, [50.0, 40.0], 2.0, 2).is_none());
        let nested = nest(&ways, [50.0, 40.0], 2.0, 3).expect("one area each");
        let mut sheets: Vec<usize> = nested.iter().map(|at| at.sheet).collect();
        sheets.sort_unstable();
        assert_eq!(sheets, [0, 1, 2]);
    }
}
