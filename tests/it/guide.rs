//! The assembly guide as a person gets it: a valid PDF on the chosen paper, every word on its
//! page, every step there.

use std::path::{Path, PathBuf};
use std::process::Command;

fn tools_present() -> bool {
    let present = ["qpdf", "pdfinfo", "pdftotext"].iter().all(|t| Command::new(t).arg("-v").output().is_ok());
    if !present && std::env::var_os("CI").is_some() {
        panic!("qpdf and poppler-utils are required when CI is set");
    }
    present
}

fn build_guide(paper: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("guide").join(paper);
    let _ = std::fs::remove_dir_all(&dir);
    let output = Command::new(env!("CARGO_BIN_EXE_morphcut"))
        .args(["build", "--format", "pdf", "--paper", paper, "--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    dir.join("prototype-assembly.pdf")
}

/// A word as `pdftotext -bbox` boxes it (pt, y down from the top of its page).
#[derive(Debug)]
struct Word {
    /// Its page (0-based) and the page's width and height.
    page: usize,
    page_size: [f64; 2],
    x0: f64,
    y0: f64,
    x1: f64,
    y1: f64,
    text: String,
}

impl Word {
    fn height(&self) -> f64 {
        self.y1 - self.y0
    }

    fn centre(&self) -> [f64; 2] {
        [0.5 * (self.x0 + self.x1), 0.5 * (self.y0 + self.y1)]
    }

    /// Whether the two boxes overlap by more than `slack` pt each way.
    fn overlaps(&self, other: &Word, slack: f64) -> bool {
        self.page == other.page
            && self.x0 < other.x1 - slack
            && other.x0 < self.x1 - slack
            && self.y0 < other.y1 - slack
            && other.y0 < self.y1 - slack
    }

    /// Distance from `point` to the box (pt), 0 inside it.
    fn distance(&self, [x, y]: [f64; 2]) -> f64 {
        let dx = (self.x0 - x).max(x - self.x1).max(0.0);
        let dy = (self.y0 - y).max(y - self.y1).max(0.0);
        dx.hypot(dy)
    }
}

/// Every word of `pdf`, page by page.
fn words(pdf: &Path) -> Vec<Word> {
    let html =
        String::from_utf8(Command::new("pdftotext").arg("-bbox").arg(pdf).arg("-").output().unwrap().stdout).unwrap();
    let attr = |tag: &str, name: &str| -> f64 {
        let start = tag.find(&format!("{name}=\"")).unwrap() + name.len() + 2;
        tag[start..].split('"').next().unwrap().parse().unwrap()
    };
    let (mut page, mut page_size) = (0, [0.0, 0.0]);
    let mut out = Vec::new();
    for line in html.lines() {
        if line.trim_start().starts_with("<page") {
            if page_size != [0.0, 0.0] {
                page += 1;
            }
            page_size = [attr(line, "width"), attr(line, "height")];
        } else if line.trim_start().starts_with("<word") {
            let text = line.split('>').nth(1).unwrap().split('<').next().unwrap().to_string();
            let [x0, y0, x1, y1] = ["xMin", "yMin", "xMax", "yMax"].map(|name| attr(line, name));
            out.push(Word { page, page_size, x0, y0, x1, y1, text });
        }
    }
    out
}

/// How far two glyph boxes may run into each other and still read (pt).
const GLYPH_SLACK: f64 = 0.5;

/// No word of guide `what` covers another: labels, legends and text each stay readable.
fn assert_no_word_covers_another(what: &str, words: &[Word]) {
    for (k, a) in words.iter().enumerate() {
        for b in &words[k + 1..] {
            assert!(
                !a.overlaps(b, GLYPH_SLACK),
                "{what}: '{}' and '{}' overlap on page {}",
                a.text,
                b.text,
                a.page + 1
            );
        }
    }
}

/// How many base pieces and seams a sheet's build says it cut.
fn base_counts(stdout: &str) -> (usize, usize) {
    let base_line = stdout.lines().find(|l| l.trim_start().starts_with("base:")).expect("the base's summary");
    let words: Vec<&str> = base_line.split_whitespace().collect();
    let count_of = |noun: &str| -> usize {
        let at = words.iter().position(|w| w.trim_end_matches(',') == noun).expect("a count in the summary");
        words[at - 1].parse().unwrap()
    };
    (count_of("pieces"), count_of("seams"))
}

/// Every word of guide `what` inside the text column and on its page: 12 mm, inside the 15 mm
/// margin with room for glyph boxes; only the footer sits in the bottom margin. pdftotext
/// measures y from the top of the page.
fn assert_inside_margins(what: &str, words: &[Word]) {
    let margin = 12.0 * 72.0 / 25.4;
    for Word { page_size: [w, h], x0, y0, x1, y1, text, .. } in words {
        assert!(
            *x0 >= margin && *x1 <= w - margin,
            "{what}: '{text}' runs out of the text column ({x0:.1}..{x1:.1} of {w})"
        );
        assert!(*y0 >= margin && *y1 <= *h, "{what}: '{text}' leaves the page ({y0:.1}..{y1:.1} of {h})");
    }
}

#[test]
fn the_guide_fits_a4_and_letter_with_every_step() {
    if !tools_present() {
        eprintln!("skipping: qpdf and poppler-utils not installed");
        return;
    }
    for (paper, size) in [("a4", "595.276 x 841.89 pts"), ("letter", "612 x 792 pts")] {
        let pdf = build_guide(paper);
        assert!(Command::new("qpdf").arg("--check").arg(&pdf).output().unwrap().status.success(), "{paper}: qpdf");
        let info = String::from_utf8(Command::new("pdfinfo").arg(&pdf).output().unwrap().stdout).unwrap();
        assert!(info.contains(size), "{paper}: {info}");
        let words = words(&pdf);
        assert!(words.len() > 500, "{paper}: only {} words", words.len());
        assert_inside_margins(paper, &words);
        assert_no_word_covers_another(paper, &words);
        let text: Vec<&str> = words.iter().map(|w| w.text.as_str()).collect();
        let joined = text.join(" ");
        for needle in [
            "Will it snap?",
            "energy landscape",
            "Bill of materials",
            "Band cut list",
            "Step 1. Cut the sheets",
            "Step 2. Peel and stack the layers",
            "Step 3. Fold and glue the seam",
            "Step 4. Attach the covers",
            "Step 5. Fit the bands",
            "Step 6. Test the snap",
            "The assembled cell",
            "Clearance:",
        ] {
            assert!(joined.contains(needle), "{paper}: '{needle}' missing");
        }
    }
}

/// A sheet's guide (issue 16, item 4): on the paper, inside the margins, with every step, every
/// base piece and every seam named, on each template.
#[test]
fn issue_16_a_sheet_has_an_assembly_guide_with_its_join_order() {
    if !tools_present() {
        eprintln!("skipping: qpdf and poppler-utils not installed");
        return;
    }
    for name in ["uniform-4x3", "programmed-4x3"] {
        let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("guide").join(name);
        let _ = std::fs::remove_dir_all(&dir);
        let template = format!("{}/templates/sheets/{name}.toml", env!("CARGO_MANIFEST_DIR"));
        let output = Command::new(env!("CARGO_BIN_EXE_morphcut"))
            .args(["build", &template, "--format", "pdf", "--out", dir.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
        let pdf = dir.join(format!("{name}-assembly.pdf"));
        assert!(Command::new("qpdf").arg("--check").arg(&pdf).output().unwrap().status.success(), "{name}: qpdf");
        let info = String::from_utf8(Command::new("pdfinfo").arg(&pdf).output().unwrap().stdout).unwrap();
        assert!(info.contains("595.276 x 841.89 pts"), "{name}: A4: {info}");
        let words = words(&pdf);
        assert_inside_margins(name, &words);
        assert_no_word_covers_another(name, &words);
        let text: Vec<&str> = words.iter().map(|w| w.text.as_str()).collect();
        let joined = text.join(" ");
        // Both templates have as many stable states as built as designed.
        assert!(joined.contains("stable states in the rigid model; as many as designed."), "{name}: {joined}");
        for needle in [
            "What it does",
            "Bill of materials",
            "Step 1. Cut the sheets",
            "Step 2. Find where each piece goes",
            "Step 3. Fold the pieces and join them",
            "Step 4. Put the covers and the decorative paper on",
            "Step 5. Fit the bands, row by row",
            "Step 6. Test the rows",
        ] {
            assert!(joined.contains(needle), "{name}: '{needle}' missing");
        }
        // The bands to buy by the name they are sold under, as the cell's guide and the BOM say.
        assert!(joined.contains("Mobilon Band 55 latex bands (55 mm flat;"), "{name}: {joined}");
        let bands = std::fs::read_to_string(dir.join(format!("{name}-bands.csv"))).unwrap();
        assert!(bands.contains("bands to buy,Mobilon Band 55 latex bands (55 mm flat;"), "{name}: {bands}");
        // As many pieces and seams as the build says it cut.
        let (pieces, seams) = base_counts(&String::from_utf8_lossy(&output.stdout));
        for piece in 1..=pieces {
            assert!(joined.contains(&format!("base piece {piece}")), "{name}: base piece {piece} missing");
        }
        for seam in 1..=seams {
            let label = format!("S{seam}");
            assert!(text.contains(&label.as_str()), "{name}: seam {label} is not in the guide");
        }
        for row in 1..=4 {
            assert!(
                text.windows(2).any(|w| w[0] == row.to_string() && (w[1] == "front" || w[1] == "rear")),
                "{name}: row {row}'s bands"
            );
        }
        // How each row's strings sit as tied: the uniform sheet's at the rest width are straight;
        // the programmed one's rows 2 to 4, W_s of 20.5, 21 and 21.5 mm against W0 = 20 mm, slack.
        let slack = joined.matches("slack by").count();
        assert!(joined.contains("as tied") && joined.contains("just straight"), "{name}: {joined}");
        assert_eq!(slack, if name == "programmed-4x3" { 6 } else { 0 }, "{name}: front and rear of rows 2 to 4");
    }
}

/// The cell's guide says how its strings sit as tied: just straight at the rest width, and
/// stretched by the difference at the holes' spacing where the bands are shorter (W_s = 18 mm
/// against W0 = 20 mm, each string spanning its holes' share of it).
#[test]
fn the_cells_guide_says_how_its_strings_sit_as_tied() {
    if !tools_present() {
        eprintln!("skipping: qpdf and poppler-utils not installed");
        return;
    }
    let text = |extra: &str, name: &str| -> String {
        let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("guide").join(name);
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let template = std::fs::read_to_string(format!("{}/templates/prototype.toml", env!("CARGO_MANIFEST_DIR")));
        let design = dir.join("design.toml");
        std::fs::write(&design, template.unwrap().replacen("\nmodulus = 12.0", &format!("\n{extra}modulus = 12.0"), 1))
            .unwrap();
        let out = dir.join("out");
        let output = Command::new(env!("CARGO_BIN_EXE_morphcut"))
            .args(["build", design.to_str().unwrap(), "--format", "pdf", "--out", out.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
        let pdf = out.join("prototype-assembly.pdf");
        let words: Vec<String> = words(&pdf).into_iter().map(|w| w.text).collect();
        words.join(" ")
    };
    let straight = text("", "strings-straight");
    assert!(straight.contains("The strings should then be just straight, not stretched."), "{straight}");
    let short = text("rest_length = 18.0\n", "strings-short");
    assert!(!short.contains("just straight"), "{short}");
    let stretched: Vec<f64> = short
        .split("stretched by ")
        .skip(1)
        .map(|rest| rest.split_whitespace().next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(stretched.len(), 2, "front and rear: {short}");
    let spacing: Vec<f64> = short
        .split("The holes are ")
        .nth(1)
        .unwrap()
        .split(" mm")
        .take(2)
        .map(|number| number.trim_start_matches(" and ").trim().parse().unwrap())
        .collect();
    for (by, holes) in stretched.iter().zip(&spacing) {
        // A string spans κ·W0 between its holes and is κ·W_s long: stretched by κ·(W0 − W_s).
        let kappa = holes / 20.0;
        // The guide rounds the spacing to 0.1 mm and the stretch to 0.01 mm.
        assert!((by - kappa * 2.0).abs() < 0.011, "stretched by {by} mm at holes {holes} mm apart");
    }
}

/// A sheet too long for one drawing of its plan (issue 16, item 4) gets it in parts of whole
/// columns, each captioned, at a scale where every label reads: no word on any page of the guide
/// covers another, every piece's number sits in its white disc clear of every other word and
/// disc, every piece is numbered, and the guide counts the seams left without their number.
#[test]
fn a_long_sheets_plan_comes_in_parts_with_every_label_clear() {
    if !tools_present() {
        eprintln!("skipping: qpdf and poppler-utils not installed");
        return;
    }
    // The white disc around a piece's number: 0.8 of its 4 mm text (pt).
    const DISC_RADIUS: f64 = 3.2 * 72.0 / 25.4;
    // Text sizes relative to the body's 3.5 mm: a piece's number is 4 mm, a seam's at most 2.8.
    const PIECE_TEXT: f64 = 4.0 / 3.5;
    const LARGEST_SEAM_TEXT: f64 = 2.8 / 3.5;
    let columns = 30;
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("guide").join("long-sheet");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let template = std::fs::read_to_string(format!("{}/templates/sheets/uniform-4x3.toml", env!("CARGO_MANIFEST_DIR")));
    let text = template
        .unwrap()
        .replace("name = \"uniform-4x3\"", "name = \"long\"")
        .replace("rows = 4 ", "rows = 3 ")
        .replace("columns = 3 ", &format!("columns = {columns} "));
    std::fs::write(dir.join("long.toml"), text).unwrap();
    let out = dir.join("out");
    let output = Command::new(env!("CARGO_BIN_EXE_morphcut"))
        .args(["build", dir.join("long.toml").to_str().unwrap(), "--format", "pdf", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let (pieces, seams) = base_counts(&String::from_utf8_lossy(&output.stdout));
    let words = words(&out.join("long-assembly.pdf"));
    assert_inside_margins("long", &words);
    assert_no_word_covers_another("long", &words);

    // Most words are body text: sizes are read against its box height.
    let mut heights: Vec<f64> = words.iter().map(Word::height).collect();
    heights.sort_by(f64::total_cmp);
    let body = heights[heights.len() / 2];
    let numbers: Vec<&Word> = words
        .iter()
        .filter(|w| w.text.chars().all(|c| c.is_ascii_digit()) && (w.height() / body - PIECE_TEXT).abs() < 0.05)
        .collect();
    for (k, number) in numbers.iter().enumerate() {
        let centre = number.centre();
        for other in words.iter().filter(|w| w.page == number.page && !std::ptr::eq(*w, *number)) {
            assert!(
                other.distance(centre) >= DISC_RADIUS - GLYPH_SLACK,
                "piece {}'s disc covers '{}' on page {}",
                number.text,
                other.text,
                number.page + 1
            );
        }
        for other in numbers[k + 1..].iter().filter(|w| w.page == number.page) {
            let [a, b] = [centre, other.centre()];
            let apart = (a[0] - b[0]).hypot(a[1] - b[1]);
            assert!(apart >= 2.0 * DISC_RADIUS, "the discs of pieces {} and {} touch", number.text, other.text);
        }
    }
    let numbered: std::collections::BTreeSet<usize> = numbers.iter().map(|w| w.text.parse().unwrap()).collect();
    assert_eq!(numbered, (1..=pieces).collect(), "every piece numbered on the plan, and nothing else");

    // The parts: captions "columns Ca to Cb", in order, covering every column once.
    let text: Vec<&str> = words.iter().map(|w| w.text.as_str()).collect();
    let column = |word: &str| word.strip_prefix('C').and_then(|n| n.parse::<usize>().ok());
    let parts: Vec<(usize, usize)> = text
        .windows(4)
        .filter(|w| w[0] == "columns" && w[2] == "to")
        .filter_map(|w| Some((column(w[1])?, column(w[3])?)))
        .collect();
    assert!(parts.len() >= 2, "a long sheet's plan in parts: {parts:?}");
    assert!(text.join(" ").contains(&format!("The plan is in {} parts", parts.len())), "the guide says how many");
    let mut next = 1;
    for &(first, last) in &parts {
        assert!(first == next && last >= first, "parts in order, each column once: {parts:?}");
        next = last + 1;
    }
    assert_eq!(next, columns + 1, "the parts cover every column: {parts:?}");

    // The seams with their number on the plan, and the count of the others the guide gives.
    let labelled: std::collections::BTreeSet<&str> = words
        .iter()
        .filter(|w| w.text.starts_with('S') && w.text[1..].parse::<usize>().is_ok())
        .filter(|w| w.height() / body < LARGEST_SEAM_TEXT + 0.05)
        .map(|w| w.text.as_str())
        .collect();
    let said = text.windows(4).find(|w| w[1] == "of" && w[2] == "the" && w[3] == seams.to_string());
    let unlabelled = said.map_or(0, |w| w[0].parse::<usize>().unwrap());
    assert_eq!(labelled.len() + unlabelled, seams, "the guide counts the seams without a number");
}

/// A sheet's guide, viewer and FOLD file give the sheet as built, its strings at the anchor
/// holes and of whole strands, which is what the maker tests: soft bands of one strand on the
/// uniform 4 × 3 template have 11 stable states as designed and 8 as built, and the guide's
/// table, its test, the viewer's summary and the FOLD file's frames are `check`'s as built.
#[test]
fn a_sheets_guide_viewer_and_fold_file_give_the_sheet_as_built() {
    if !tools_present() {
        eprintln!("skipping: qpdf and poppler-utils not installed");
        return;
    }
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("guide").join("sheet-as-built");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let template = std::fs::read_to_string(format!("{}/templates/sheets/uniform-4x3.toml", env!("CARGO_MANIFEST_DIR")));
    let design = dir.join("soft.toml");
    let text = template.unwrap().replace("modulus = 12.0", "modulus = 0.2").replace("area = 3.0", "area = 1.79");
    std::fs::write(&design, text.replace("name = \"uniform-4x3\"", "name = \"soft\"")).unwrap();
    let morphcut = |args: &[&str]| Command::new(env!("CARGO_BIN_EXE_morphcut")).args(args).output().unwrap();
    let check = morphcut(&["check", design.to_str().unwrap(), "--json"]);
    let report: serde_json::Value = serde_json::from_slice(&check.stdout).unwrap();
    let sheet = &report["tessellation"];
    let designed = sheet["stable_states"].as_array().unwrap().len();
    let built = sheet["as_built"]["stable_states"].as_array().unwrap();
    assert_eq!((designed, built.len()), (11, 8), "the counts differ, so the guide must say which");
    let out = dir.join("out");
    let build =
        morphcut(&["build", design.to_str().unwrap(), "--format", "pdf,html,fold", "--out", out.to_str().unwrap()]);
    assert!(build.status.success(), "{}", String::from_utf8_lossy(&build.stderr));
    let guide: Vec<String> = words(&out.join("soft-assembly.pdf")).into_iter().map(|w| w.text).collect();
    let guide = guide.join(" ");
    let said = format!("the sheet has {} stable states in the rigid model; as designed, {designed}.", built.len());
    assert!(guide.contains(&said), "'{said}' missing: {guide}");
    // Each row of the table is a state as built: its number, reverted rows, length and energy.
    for (k, state) in built.iter().enumerate() {
        let rows: Vec<String> =
            state["reverted_rows"].as_array().unwrap().iter().map(|r| (r.as_u64().unwrap() + 1).to_string()).collect();
        let rows = if rows.is_empty() { "none".to_string() } else { rows.join(", ") };
        let length = state["length"].as_f64().unwrap();
        let energy = state["energy"].as_f64().unwrap();
        let row = format!("{} {rows} {length:.2} {energy:.3}", k + 1);
        assert!(guide.contains(&row), "state {} as built, '{row}', missing: {guide}", k + 1);
    }
    let barrier =
        format!("Over the lowest barrier ({:.3} N*mm)", sheet["as_built"]["lowest_barrier"].as_f64().unwrap());
    assert!(guide.contains(&barrier), "'{barrier}' missing: {guide}");
    let page = std::fs::read_to_string(out.join("soft-viewer.html")).unwrap();
    let summary = format!("{} stable states in the rigid model as built", built.len());
    assert!(page.contains(&summary) && page.contains(&format!("; {designed} as designed")), "the viewer's summary");
    // The FOLD file's frames are the same states, numbered as the guide numbers them.
    let fold: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("soft-sheet.fold")).unwrap()).unwrap();
    let frames = fold["file_frames"].as_array().unwrap();
    assert_eq!(frames.len(), built.len(), "a frame per state as built");
    for (k, (frame, state)) in frames.iter().zip(built).enumerate() {
        assert_eq!(frame["morphcut:reverted_rows"], state["reverted_rows"], "state {}", k + 1);
        let title = format!("stable state {}, U = {:.6} N*mm", k + 1, state["energy"].as_f64().unwrap());
        assert_eq!(frame["frame_title"], title.as_str());
    }
}
