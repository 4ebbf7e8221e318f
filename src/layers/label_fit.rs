//! Fitting labels to their piece as it lies on the sheet: as large as the piece allows up to the
//! label's own size, broken into lines where that helps, and never below a readable size.
//!
//! Labels are drawn horizontally on the sheet whatever way the layout turned the piece, so they
//! are fitted after it is turned, to the chords of the piece through the label's centre, and
//! kept [`LABEL_GAP`] clear of the piece's labels fitted before them.

use super::Label;
use super::polygon::{P2, contains};

/// The smallest label on a cut sheet (cap height, mm): text of about 6 pt, readable in the hand.
pub const MIN_LABEL_HEIGHT: f64 = 1.5;
/// Width of one character over the cap height, for sans-serif text drawn at 1.4 × cap height
/// (generous: most characters are narrower).
const CHARACTER_ASPECT: f64 = 0.8;
/// Distance between the baselines of stacked lines over the cap height.
const LINE_PITCH: f64 = 1.9;
/// Fraction of the chord through its centre a label may fill.
const LABEL_FILL: f64 = 0.8;
/// Clear space kept between the boxes of two labels of a piece (mm): over twice a word space at
/// the seam labels' 2.5 mm, so that two labels side by side never read as one ("B1S28").
pub const LABEL_GAP: f64 = 1.0;

/// Half the width and half the height of the box that `lines` lines of text, the longest
/// `longest` characters, take at cap height `size` (mm): each line its cap height tall, their
/// baselines [`LINE_PITCH`] apart.
fn half_extents(longest: usize, lines: usize, size: f64) -> (f64, f64) {
    (0.5 * CHARACTER_ASPECT * size * longest as f64, 0.5 * size * (1.0 + LINE_PITCH * (lines as f64 - 1.0)))
}

/// The half extents of a fitted, one-line `label`'s box (mm).
fn label_half_extents(label: &Label) -> (f64, f64) {
    half_extents(label.text.chars().count(), 1, label.height)
}

/// The largest cap height (mm) at which a block of `lines` lines, the longest `longest`
/// characters, centred at `at`, stays [`LABEL_GAP`] clear of the box of `taken`: apart along one
/// axis or the other, whichever allows more. Zero or less where `at` lies inside the box and gap.
fn largest_clear_of(at: &P2, longest: usize, lines: usize, taken: &Label) -> f64 {
    let (width_per_size, height_per_size) = half_extents(longest, lines, 1.0);
    let (taken_width, taken_height) = label_half_extents(taken);
    let by_width = ((at.x - taken.at.x).abs() - taken_width - LABEL_GAP) / width_per_size;
    let by_height = ((at.y - taken.at.y).abs() - taken_height - LABEL_GAP) / height_per_size;
    by_width.max(by_height)
}

/// How far the outline reaches from `at` along the axis `horizontal` or vertical, both ways: the
/// smaller of the two, so that centred text fits (mm).
fn half_chord(outline: &[P2], at: &P2, horizontal: bool) -> f64 {
    let (origin, level) = along_across(at, horizontal);
    let n = outline.len();
    let (mut before, mut after) = (f64::INFINITY, f64::INFINITY);
    for i in 0..n {
        let (a, b) = (along_across(&outline[i], horizontal), along_across(&outline[(i + 1) % n], horizontal));
        if (a.1 > level) != (b.1 > level) {
            let crossing = a.0 + (level - a.1) / (b.1 - a.1) * (b.0 - a.0);
            if crossing < origin {
                before = before.min(origin - crossing);
            } else {
                after = after.min(crossing - origin);
            }
        }
    }
    before.min(after)
}

fn along_across(p: &P2, horizontal: bool) -> (f64, f64) {
    if horizontal { (p.x, p.y) } else { (p.y, p.x) }
}

/// The words of `text` in `count` lines of as even a length as can be (in characters).
fn lines(words: &[&str], count: usize) -> Vec<String> {
    let total: usize = words.iter().map(|w| w.chars().count() + 1).sum();
    let target = total.div_ceil(count);
    let mut out: Vec<String> = Vec::new();
    for word in words {
        let fits = out.last().is_some_and(|line| line.chars().count() + 1 + word.chars().count() <= target);
        if out.len() < count && !fits || out.is_empty() {
            out.push((*word).to_string());
        } else if let Some(line) = out.last_mut() {
            line.push(' ');
            line.push_str(word);
        }
    }
    out
}

/// `label` fitted to the piece `outline`, clear of the labels `taken` before it: one label per
/// line, no taller than it asked for and no smaller than [`MIN_LABEL_HEIGHT`]. Centred on the
/// original label's centre, unless the taken labels would squeeze it below that size there: it
/// then moves to the nearest spot inside `outline` where it is readable and clear
/// ([`SHIFT_STEP`], [`SHIFT_RINGS`]), or stays, at the readable size, where there is none.
pub fn fit_label(label: &Label, outline: &[P2], taken: &[Label]) -> Vec<Label> {
    let words: Vec<&str> = label.text.split_whitespace().collect();
    if words.is_empty() {
        return vec![label.clone()];
    }
    let readable = MIN_LABEL_HEIGHT.min(label.height);
    let at_centre = largest_lines(label, &label.at, &words, outline, taken);
    let (at, (text_lines, size)) = if at_centre.1 >= readable || taken.is_empty() {
        (label.at, at_centre)
    } else {
        shifted_centres(&label.at)
            .filter(|at| contains(outline, at))
            .map(|at| (at, largest_lines(label, &at, &words, outline, taken)))
            .find(|(_, (_, size))| *size >= readable)
            .unwrap_or((label.at, at_centre))
    };
    let size = size.max(readable);
    let count = text_lines.len() as f64;
    text_lines
        .into_iter()
        .enumerate()
        .map(|(k, text)| {
            let offset = (0.5 * (count - 1.0) - k as f64) * LINE_PITCH * size;
            Label { at: P2::new(at.x, at.y + offset), height: size, text, within: None }
        })
        .collect()
}

/// Step between the spots a squeezed label tries, ring by ring around its centre (mm).
const SHIFT_STEP: f64 = 0.5;
/// Rings of spots a squeezed label tries: up to 4 mm from its centre, about a seam label's width.
const SHIFT_RINGS: usize = 8;
/// Spots on each ring (every 22.5°).
const SPOTS_PER_RING: usize = 16;

/// The spots around `centre`, ring by ring, nearest first.
fn shifted_centres(centre: &P2) -> impl Iterator<Item = P2> + '_ {
    (1..=SHIFT_RINGS).flat_map(move |ring| {
        (0..SPOTS_PER_RING).map(move |spot| {
            let angle = std::f64::consts::TAU * spot as f64 / SPOTS_PER_RING as f64;
            centre + SHIFT_STEP * ring as f64 * nalgebra::Vector2::new(angle.cos(), angle.sin())
        })
    })
}

/// The words of `label` broken into the lines that take the largest text centred at `at`, inside
/// `outline` and clear of `taken`, and that cap height (mm; below the readable size, or even
/// zero or less, where nothing fits).
fn largest_lines(label: &Label, at: &P2, words: &[&str], outline: &[P2], taken: &[Label]) -> (Vec<String>, f64) {
    let width = 2.0 * half_chord(outline, at, true);
    let height = 2.0 * half_chord(outline, at, false);
    (1..=words.len())
        .map(|count| {
            let text_lines = lines(words, count);
            let longest = text_lines.iter().map(|line| line.chars().count()).max().unwrap_or(1);
            let by_width = LABEL_FILL * width / (CHARACTER_ASPECT * longest as f64);
            let by_height = LABEL_FILL * height / (LINE_PITCH * text_lines.len() as f64);
            let clear = taken
                .iter()
                .map(|other| largest_clear_of(at, longest, text_lines.len(), other))
                .fold(f64::INFINITY, f64::min);
            let size = label.height.min(by_width).min(by_height).min(clear);
            (text_lines, size)
        })
        // The largest text; among equals (the label's own size reached), the fewest lines.
        .fold(None::<(Vec<String>, f64)>, |best, candidate| match best {
            Some(best) if best.1 >= candidate.1 => Some(best),
            _ => Some(candidate),
        })
        .expect("at least one line")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rectangle(w: f64, h: f64) -> Vec<P2> {
        vec![P2::new(0.0, 0.0), P2::new(w, 0.0), P2::new(w, h), P2::new(0.0, h)]
    }

    #[test]
    fn a_label_that_fits_keeps_its_size_on_one_line() {
        let label = Label { at: P2::new(20.0, 5.0), height: 2.0, text: "cover A1 outer".into(), within: None };
        let fitted = fit_label(&label, &rectangle(40.0, 10.0), &[]);
        assert_eq!(fitted.len(), 1);
        assert_eq!(fitted[0].height, 2.0);
    }

    #[test]
    fn a_narrow_piece_stacks_the_words_instead_of_shrinking_them() {
        let label = Label { at: P2::new(6.0, 10.0), height: 2.0, text: "cover B2 outer".into(), within: None };
        let fitted = fit_label(&label, &rectangle(12.0, 20.0), &[]);
        assert!(fitted.len() > 1, "{fitted:?}");
        assert!(fitted.iter().all(|l| l.height >= MIN_LABEL_HEIGHT));
        let joined: Vec<&str> = fitted.iter().map(|l| l.text.as_str()).collect();
        assert_eq!(joined.join(" "), "cover B2 outer");
    }

    #[test]
    fn text_never_shrinks_below_the_readable_size() {
        let label = Label { at: P2::new(1.0, 1.0), height: 3.0, text: "a-very-long-single-word".into(), within: None };
        assert_eq!(fit_label(&label, &rectangle(2.0, 2.0), &[])[0].height, MIN_LABEL_HEIGHT);
    }

    /// Whether the boxes of `a` and `b` are at least `gap` (mm) apart along one axis.
    fn apart(a: &Label, b: &Label, gap: f64) -> bool {
        let ((aw, ah), (bw, bh)) = (label_half_extents(a), label_half_extents(b));
        (a.at.x - b.at.x).abs() >= aw + bw + gap || (a.at.y - b.at.y).abs() >= ah + bh + gap
    }

    #[test]
    fn a_label_shrinks_to_stay_clear_of_one_fitted_before_it() {
        let seam = Label { at: P2::new(30.0, 5.0), height: 2.5, text: "S28".into(), within: None };
        let label = Label { at: P2::new(20.0, 5.0), height: 4.0, text: "R1C2 B1".into(), within: None };
        let alone = fit_label(&label, &rectangle(40.0, 10.0), &[]);
        assert!(!alone.iter().all(|line| apart(line, &seam, LABEL_GAP)), "the test needs a collision: {alone:?}");
        let fitted = fit_label(&label, &rectangle(40.0, 10.0), std::slice::from_ref(&seam));
        assert!(fitted.iter().all(|line| apart(line, &seam, LABEL_GAP)), "{fitted:?}");
        assert!(fitted.iter().all(|line| line.height >= MIN_LABEL_HEIGHT), "{fitted:?}");
        // As large as the gap allows: the box's edge within round-off of the gap, on one axis.
        let (width, _) = label_half_extents(&fitted[0]);
        let (seam_width, _) = label_half_extents(&seam);
        let tight = (seam.at.x - fitted[0].at.x).abs() - width - seam_width - LABEL_GAP;
        assert!(fitted.len() > 1 || tight.abs() < 1e-9, "{fitted:?}: {tight} mm to spare");
    }

    #[test]
    fn a_label_squeezed_below_the_readable_size_moves_to_the_nearest_clear_spot() {
        let seam = Label { at: P2::new(20.0, 5.0), height: 2.5, text: "S28".into(), within: None };
        let label = Label { at: P2::new(21.0, 5.5), height: 2.0, text: "R1C2 B1".into(), within: None };
        let room = rectangle(40.0, 12.0);
        let fitted = fit_label(&label, &room, std::slice::from_ref(&seam));
        assert!(fitted.iter().all(|line| apart(line, &seam, LABEL_GAP)), "{fitted:?}");
        assert!(fitted.iter().all(|line| line.height >= MIN_LABEL_HEIGHT && contains(&room, &line.at)), "{fitted:?}");
        let moved = (fitted[0].at - label.at).norm();
        assert!(moved > 0.0 && moved <= SHIFT_STEP * SHIFT_RINGS as f64 + 1e-9, "moved {moved} mm: {fitted:?}");
        // With nowhere clear (a room no larger than the seam label), it stays at the readable size.
        let cramped = rectangle(6.0, 3.0);
        let seam = Label { at: P2::new(3.0, 1.5), ..seam };
        let stayed = fit_label(&Label { at: P2::new(3.0, 1.5), ..label }, &cramped, std::slice::from_ref(&seam));
        assert_eq!(stayed[0].at.x, 3.0, "{stayed:?}");
        assert_eq!(stayed.iter().map(|line| line.height).fold(f64::INFINITY, f64::min), MIN_LABEL_HEIGHT);
    }
}
