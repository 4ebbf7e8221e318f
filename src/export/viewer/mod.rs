//! `NAME-viewer.html`: one self-contained page that turns the folded cell or sheet in 3D, runs it
//! along its folding path and shows its energy and force, from disk, with no network.
//!
//! The page is `page.html` with `viewer.css` and `viewer.js` inlined and the scene's data
//! ([`ViewerScene`]) embedded as JSON. The renderer is the page's own (a painter's-algorithm
//! projection on a 2D canvas, about 500 lines): a cell or sheet is at most a few thousand
//! polygons, and a 2D canvas draws the same picture in every browser, headless ones without a GPU
//! included, where a WebGL library (three.js is 600 kB minified) would add weight and need a GPU
//! or a software fallback for the same flat-shaded panels.

mod cell_scene;
mod scene;
mod sheet_scene;
mod simulation_scene;

pub use cell_scene::{CellViewInput, cell_scene};
pub use scene::ViewerScene;
pub use sheet_scene::{SheetBuilt, sheet_scene};
pub use simulation_scene::{SimulationViewInput, simulation_scene};

const PAGE: &str = include_str!("page.html");
const STYLE: &str = include_str!("viewer.css");
const SCRIPT: &str = include_str!("viewer.js");

/// The page's bytes for `scene`.
pub fn write_viewer(scene: &ViewerScene) -> Vec<u8> {
    let data = serde_json::to_string(scene).expect("the scene serialises");
    PAGE.replace("{{TITLE}}", &html_text(&scene.title))
        .replace("{{STYLE}}", STYLE)
        .replace("{{SCRIPT}}", SCRIPT)
        .replacen("{{DATA}}", &script_safe(&data), 1)
        .into_bytes()
}

/// `text` escaped for HTML text and attribute values.
fn html_text(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// JSON that cannot end its `<script>` element: `<` only occurs inside JSON strings, where
/// `\u003c` means the same character.
fn script_safe(json: &str) -> String {
    json.replace('<', "\\u003c")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_hostile_name_cannot_leave_the_data_or_the_title() {
        let scene = ViewerScene {
            title: "</script><script>alert(1)</script>&\"'".into(),
            kind: "cell",
            length_axis: scene::CELL_LENGTH_AXIS,
            summary: vec!["</script>".into()],
            faces: Vec::new(),
            creases: Vec::new(),
            strings: Vec::new(),
            parts: Vec::new(),
            layers: None,
            frames: Vec::new(),
            paths: Vec::new(),
            start_path: 0,
        };
        let page = String::from_utf8(write_viewer(&scene)).unwrap();
        let data_start = page.find("id=\"morphcut-data\">").unwrap();
        let data_end = data_start + page[data_start..].find("</script>").unwrap();
        let data = &page[data_start + "id=\"morphcut-data\">".len()..data_end];
        let parsed: serde_json::Value = serde_json::from_str(data).unwrap();
        assert_eq!(parsed["title"], scene.title);
        assert_eq!(parsed["summary"][0], "</script>");
        assert!(page.contains("<title>&lt;/script&gt;&lt;script&gt;alert(1)&lt;/script&gt;&amp;&quot;&#39;</title>"));
        assert_eq!(page.matches("alert(1)</script>").count(), 0);
    }
}
