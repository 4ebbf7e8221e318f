//! How the path follower cuts an increment: into equal pieces, solved one after the other,
//! their count doubled where a piece's solve fails.
//!
//! A failed solve is either Newton's method losing a step that is too long, and then the failed
//! length converges when tried again from the piece before it, or the branch's end, and then it
//! never does: trying it again costs a failed solve (25 Newton iterations) at every halving, of
//! twelve. So a failed length is tried again, and where it fails again in pieces of
//! [`BISECT_FROM_PIECES`] or more, the halvings from there on bisect between the last
//! equilibrium and it without trying it again. Only the finest pieces try it once more, so a
//! branch still ends only where the smallest step cannot reach; above them, a solve while
//! bisecting is given fewer Newton iterations (`BISECTING_NEWTON_ITERATIONS` in
//! [`super::path`]), since its failure only narrows the bracket. Once a failed length is passed,
//! each piece reached doubles the next, back to the increment's first size.
//!
//! Where a piece reaches a state past which the path turns unstable (a bifurcation: the
//! stiffness loses its positive definiteness), the halvings bisect between the last stable state
//! and it at once, as towards a branch's end, so that the turn is located to the finest piece.
//!
//! An increment ends: each piece reached advances it by at least one of its finest pieces (at
//! most 4,096 of them), and between two pieces reached at most as many solves fail as the
//! pieces can be halved, and once more where they are the finest and its branch ends.
//!
//! Measured on eight scenes against trying every failed length again and never doubling back
//! (Newton iterations): the template cell 428 and the stiff 4 × 3 sheet 773, as before; the
//! uniform 4 × 3 template at K_b/K_f = 10⁵ 2,305 → 1,826 and at 1000 1,899 → 1,574; the 5 × 5
//! sheet with bands of 16 mm 2,227 → 2,155; the 10 × 10 template at 100 2,305 → 1,980; those
//! with their CSVs byte for byte. The 12 × 64 sheet of `examples/simulation_scale.rs` took 742
//! instead of 805 over its first ten increments. The 6 × 6 sheet with bands of 16 mm took 6,370
//! instead of 6,989 and reports one jump more, in its 46th increment: a fold that trying again
//! stepped over, its stiffness's lowest eigenvalue 2.4e-6 N/mm where the branch ends (1.0e-3
//! for the next), the nodes moving up to 0.66 mm as it snaps, 653.6426 → 653.6421 N·mm; every
//! jump after it is as before. Bisecting from the first failure in four pieces on saved more
//! on the 10 × 10 template (1,939) but cost more where Newton's method loses steps deep in the
//! halvings: 993 on the 12 × 64 sheet.

/// The pieces from which a failed length that fails again is bisected towards, and from which
/// the path follower retries no failed solve along the secant: the steps are short enough for
/// the tangent. Measured for the secant on seven scenes (the cell, the stiff 4 × 3 sheet, the
/// uniform template at 4 × 3 with K_b/K_f = 1000 and 10⁵ and at 10 × 10 with 100, the 5 × 5 and
/// 6 × 6 sheets with bands of 16 mm): every CSV is the same byte for byte as with the secant at
/// every piece, and the sheets take 15 to 31 % fewer Newton iterations; from two pieces on, two
/// of the scenes change their jumps.
pub(super) const BISECT_FROM_PIECES: u32 = 4;

/// An increment's pieces: how many, how many are done, and the end of the last one that failed
/// while it is still ahead.
#[derive(Debug)]
pub(super) struct Pieces {
    count: u32,
    done: u32,
    /// The end of the piece that failed last, in pieces of `count`, until a piece reaches it.
    failed_end: Option<u32>,
    /// Whether that failed length is bisected towards: it failed again, tried from a piece
    /// nearer, in pieces of [`BISECT_FROM_PIECES`] or more.
    bisecting: bool,
    /// The most pieces the increment may be cut into.
    finest: u32,
    halvings: usize,
}

impl Pieces {
    /// One piece, which may be halved while it stays below `finest` pieces: a power of two.
    pub fn new(finest: u32) -> Pieces {
        debug_assert!(finest.is_power_of_two(), "{finest} pieces");
        Pieces { count: 1, done: 0, failed_end: None, bisecting: false, finest, halvings: 0 }
    }

    /// The most pieces an increment of `span` (mm) may be cut into: halvings at most
    /// `max_halvings`, and never of a piece below `tolerance` (mm), since a step below it is no
    /// step (a pre-tensioned sheet's first solve is one, at its rest length).
    pub fn finest(span: f64, tolerance: f64, max_halvings: u32) -> u32 {
        let mut finest = 1u32;
        while finest < 1 << max_halvings && span / f64::from(finest) >= tolerance {
            finest *= 2;
        }
        finest
    }

    /// How many pieces the increment is cut into now.
    pub fn count(&self) -> u32 {
        self.count
    }

    /// Whether the pieces bisect towards a failed length and are not the finest yet: a failed
    /// solve then only narrows the bracket, and the finest pieces try again.
    pub fn bisecting(&self) -> bool {
        self.bisecting && !self.are_finest()
    }

    /// Whether the pieces are the finest: a failure in them ends the branch.
    pub fn are_finest(&self) -> bool {
        self.count == self.finest
    }

    /// Halvings so far, the ones bisecting without a solve included.
    pub fn halvings(&self) -> usize {
        self.halvings
    }

    /// Where the next piece to solve ends, on the increment from `start` to `end` (mm); `None`
    /// when every piece is done. While the failed length is bisected towards, a piece that would
    /// end there is halved first, unless the pieces are the finest.
    pub fn next_end(&mut self, start: f64, end: f64) -> Option<f64> {
        if self.done == self.count {
            return None;
        }
        if self.bisecting && self.failed_end == Some(self.done + 1) && !self.are_finest() {
            self.halve();
        }
        Some(start + (end - start) * f64::from(self.done + 1) / f64::from(self.count))
    }

    /// The piece [`Pieces::next_end`] gave was reached. Past the failed length, the next piece is
    /// twice as long, where the pieces done allow.
    pub fn reached(&mut self) {
        self.done += 1;
        if self.failed_end.is_some_and(|failed| self.done >= failed) {
            self.failed_end = None;
            self.bisecting = false;
        }
        if self.failed_end.is_none() && self.count > 1 && self.done.is_multiple_of(2) {
            self.count /= 2;
            self.done /= 2;
        }
    }

    /// The piece [`Pieces::next_end`] gave failed: the pieces are halved, unless they are the
    /// finest already (false).
    pub fn failed(&mut self) -> bool {
        if self.count >= self.finest {
            return false;
        }
        if self.count >= BISECT_FROM_PIECES && self.failed_end == Some(self.done + 1) {
            self.bisecting = true;
        }
        self.failed_end = Some(self.done + 1);
        self.halve();
        true
    }

    /// The piece [`Pieces::next_end`] gave was reached, but on a state past where the path turns
    /// unstable: the pieces bisect towards its end from here on without trying it again, since
    /// the path does not change from a nearer start, unless they are the finest already (false).
    pub fn turned_unstable(&mut self) -> bool {
        if self.count >= self.finest {
            return false;
        }
        self.bisecting = true;
        self.failed_end = Some(self.done + 1);
        self.halve();
        true
    }

    /// The length of one piece of the increment `span` (mm) long.
    pub fn step(&self, span: f64) -> f64 {
        span / f64::from(self.count)
    }

    fn halve(&mut self) {
        self.count *= 2;
        self.done *= 2;
        self.failed_end = self.failed_end.map(|failed| 2 * failed);
        self.halvings += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Follows the unit increment with the pieces, a solve from `from` reaching `end` exactly
    /// where `reaches(from, end)` says: the ends tried, whether each was reached, and the pieces.
    fn follow(finest: u32, mut reaches: impl FnMut(f64, f64) -> bool) -> (Vec<(f64, bool)>, Pieces) {
        let mut pieces = Pieces::new(finest);
        let (mut tried, mut from) = (Vec::new(), 0.0);
        // The loop ends: each piece reached advances the pieces done, each failure halves them.
        for _ in 0..100_000 {
            let Some(end) = pieces.next_end(0.0, 1.0) else { break };
            let reached = reaches(from, end);
            tried.push((end, reached));
            if reached {
                from = end;
                pieces.reached();
            } else if !pieces.failed() {
                break;
            }
        }
        (tried, pieces)
    }

    #[test]
    fn an_increment_without_failures_is_one_piece() {
        let (tried, pieces) = follow(4096, |_, _| true);
        assert_eq!(tried, vec![(1.0, true)]);
        assert_eq!(pieces.halvings(), 0);
    }

    /// The failed lengths of `tried`, in order.
    fn failures(tried: &[(f64, bool)]) -> Vec<f64> {
        tried.iter().filter(|(_, reached)| !*reached).map(|(end, _)| *end).collect()
    }

    /// Newton's method loses any step longer than an eighth of the increment.
    fn loses_long_steps(from: f64, end: f64) -> bool {
        end - from <= 0.125 + 1e-12
    }

    #[test]
    fn a_branch_end_is_bisected_once_a_failed_length_fails_again() {
        let (branch_end, finest) = (0.3, 4096);
        let (tried, pieces) = follow(finest, |_, end| end <= branch_end);
        let (last_reached, failed_at) = (tried.iter().rev().find(|(_, ok)| *ok).unwrap().0, tried.last().unwrap().0);
        assert!(!tried.last().unwrap().1, "it ends on a failure");
        assert!(last_reached <= branch_end && branch_end < failed_at, "{last_reached} .. {failed_at}");
        assert_eq!(pieces.count(), finest);
        assert_eq!(failed_at - last_reached, 1.0 / f64::from(finest), "the finest step");
        // Half the increment fails from the start and, in four pieces, from a quarter: from
        // there on the halvings bisect, and no failed length is tried again. Tried again at
        // every halving, 13 solves would fail.
        let failures = failures(&tried);
        let tried_twice: Vec<f64> = failures.windows(2).filter(|w| w[0] == w[1]).map(|w| w[0]).collect();
        assert_eq!(tried_twice, vec![0.5], "{failures:?}");
        assert_eq!(failures.len(), 9, "{failures:?}");
    }

    #[test]
    fn a_turn_to_instability_is_bisected_to_the_finest_piece_trying_no_length_twice() {
        let (turn, finest) = (0.3, 4096);
        let mut pieces = Pieces::new(finest);
        let (mut stable_up_to, mut tried) = (0.0, Vec::new());
        let first_unstable = loop {
            let end = pieces.next_end(0.0, 1.0).expect("the bisection ends on an unstable state");
            tried.push(end);
            if end <= turn {
                stable_up_to = end;
                pieces.reached();
            } else if !pieces.turned_unstable() {
                break end;
            }
        };
        assert_eq!(pieces.count(), finest);
        assert!(stable_up_to <= turn && turn < first_unstable, "{stable_up_to} .. {first_unstable}");
        assert_eq!(first_unstable - stable_up_to, 1.0 / f64::from(finest), "the finest step");
        // One solve at each of the 13 counts of pieces, 1 to 4,096, and at most one more in the
        // finest, where the piece before the turn is reached first. Tried again at every
        // halving, as a failed length is, it would take two a halving.
        assert!((13..=14).contains(&tried.len()), "{tried:?}");
        let mut distinct = tried.clone();
        distinct.sort_by(f64::total_cmp);
        distinct.dedup();
        assert_eq!(distinct.len(), tried.len(), "no length tried twice: {tried:?}");
    }

    #[test]
    fn in_many_pieces_a_failed_length_that_converges_from_nearer_is_not_bisected() {
        let (tried, pieces) = follow(4096, loses_long_steps);
        assert_eq!(tried[..5], [(1.0, false), (0.5, false), (0.25, false), (0.125, true), (0.25, true)]);
        assert_eq!(tried.last(), Some(&(1.0, true)));
        assert!(tried.iter().all(|(end, _)| (end * 8.0).fract() == 0.0), "never below eighths: {tried:?}");
        assert!(pieces.halvings() <= failures(&tried).len());
    }

    #[test]
    fn past_a_failed_length_the_next_piece_is_twice_as_long() {
        let (tried, _) = follow(4096, loses_long_steps);
        // A quarter, failed from the start, is reached in eighths; the next piece is a quarter.
        assert_eq!(tried[4..6], [(0.25, true), (0.5, false)]);
    }

    #[test]
    fn few_pieces_try_a_failed_length_again_from_the_piece_before_it() {
        // A solve fails only from the start of the increment, as a too long Newton step does.
        let mut first = true;
        let (tried, pieces) = follow(4096, |_, _| !std::mem::replace(&mut first, false));
        assert_eq!(tried, vec![(1.0, false), (0.5, true), (1.0, true)]);
        assert_eq!(pieces.halvings(), 1);
    }

    #[test]
    fn the_finest_pieces_are_not_bisecting_whatever_failed_before() {
        let mut pieces = Pieces::new(16);
        let next = |pieces: &mut Pieces| pieces.next_end(0.0, 1.0).expect("a piece left");
        assert_eq!(next(&mut pieces), 1.0);
        assert!(pieces.failed());
        assert_eq!(next(&mut pieces), 0.5);
        assert!(pieces.failed());
        assert_eq!(next(&mut pieces), 0.25);
        pieces.reached();
        // Half the increment, tried again from a quarter in four pieces, fails again.
        assert_eq!(next(&mut pieces), 0.5);
        assert!(!pieces.bisecting());
        assert!(pieces.failed());
        assert_eq!(next(&mut pieces), 0.375);
        assert!(pieces.bisecting(), "eighths bisect");
        assert!(pieces.failed());
        assert_eq!(pieces.count(), 16);
        assert_eq!(next(&mut pieces), 0.3125);
        assert!(!pieces.bisecting(), "sixteenths are the finest");
        assert!(!pieces.failed());
    }

    #[test]
    fn pieces_stop_at_the_finest() {
        assert_eq!(Pieces::finest(1.7, 1e-9, 12), 4096);
        assert_eq!(Pieces::finest(1e-6, 1e-9, 12), 1024, "no piece below the tolerance");
        assert_eq!(Pieces::finest(1e-10, 1e-9, 12), 1, "a step below the tolerance is not halved");
        assert_eq!(Pieces::finest(f64::NAN, 1e-9, 12), 1);
        let (tried, pieces) = follow(8, |_, _| false);
        assert_eq!(tried.iter().map(|(end, _)| *end).collect::<Vec<_>>(), vec![1.0, 0.5, 0.25, 0.125]);
        assert_eq!(pieces.count(), 8);
    }
}
