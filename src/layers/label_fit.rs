//! Fitting labels to their piece as it lies on the sheet: as large as the piece allows up to the
//! label's own size, broken into lines where that helps, and never below a readable size.
//!
//! Labels are drawn horizontally on the sheet whatever way the layout turned the piece, so they
//! are fitted after it is turned, to the chords of the piece through the label's centre.

use super::Label;
use super::polygon::P2;

/// The smallest label on a cut sheet (cap height, mm): text of about 6 pt, readable in the hand.
pub const MIN_LABEL_HEIGHT: f64 = 1.5;
/// Width of one character over the cap height, for sans-serif text drawn at 1.4 × cap height
/// (generous: most characters are narrower).
const CHARACTER_ASPECT: f64 = 0.8;
/// Distance between the baselines of stacked lines over the cap height.
const LINE_PITCH: f64 = 1.9;
/// Fraction of the chord through its centre a label may fill.
const LABEL_FILL: f64 = 0.8;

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

/// `label` fitted to the piece `outline`: one label per line, centred on the original label's
/// centre, no taller than it asked for and no smaller than [`MIN_LABEL_HEIGHT`].
pub fn fit_label(label: &Label, outline: &[P2]) -> Vec<Label> {
    let words: Vec<&str> = label.text.split_whitespace().collect();
    if words.is_empty() {
        return vec![label.clone()];
    }
    let width = 2.0 * half_chord(outline, &label.at, true);
    let height = 2.0 * half_chord(outline, &label.at, false);
    let (text_lines, size) = (1..=words.len())
        .map(|count| {
            let text_lines = lines(&words, count);
            let longest = text_lines.iter().map(|line| line.chars().count()).max().unwrap_or(1) as f64;
            let by_width = LABEL_FILL * width / (CHARACTER_ASPECT * longest);
            let by_height = LABEL_FILL * height / (LINE_PITCH * text_lines.len() as f64);
            let size = label.height.min(by_width).min(by_height);
            (text_lines, size)
        })
        // The largest text; among equals (the label's own size reached), the fewest lines.
        .fold(None::<(Vec<String>, f64)>, |best, candidate| match best {
            Some(best) if best.1 >= candidate.1 => Some(best),
            _ => Some(candidate),
        })
        .expect("at least one line");
    let size = size.max(MIN_LABEL_HEIGHT.min(label.height));
    let count = text_lines.len() as f64;
    text_lines
        .into_iter()
        .enumerate()
        .map(|(k, text)| {
            let offset = (0.5 * (count - 1.0) - k as f64) * LINE_PITCH * size;
            Label { at: P2::new(label.at.x, label.at.y + offset), height: size, text, within: None }
        })
        .collect()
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
        let fitted = fit_label(&label, &rectangle(40.0, 10.0));
        assert_eq!(fitted.len(), 1);
        assert_eq!(fitted[0].height, 2.0);
    }

    #[test]
    fn a_narrow_piece_stacks_the_words_instead_of_shrinking_them() {
        let label = Label { at: P2::new(6.0, 10.0), height: 2.0, text: "cover B2 outer".into(), within: None };
        let fitted = fit_label(&label, &rectangle(12.0, 20.0));
        assert!(fitted.len() > 1, "{fitted:?}");
        assert!(fitted.iter().all(|l| l.height >= MIN_LABEL_HEIGHT));
        let joined: Vec<&str> = fitted.iter().map(|l| l.text.as_str()).collect();
        assert_eq!(joined.join(" "), "cover B2 outer");
    }

    #[test]
    fn text_never_shrinks_below_the_readable_size() {
        let label = Label { at: P2::new(1.0, 1.0), height: 3.0, text: "a-very-long-single-word".into(), within: None };
        assert_eq!(fit_label(&label, &rectangle(2.0, 2.0))[0].height, MIN_LABEL_HEIGHT);
    }
}
