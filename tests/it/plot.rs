//! `morphcut plot`: a labelled picture, written only over its own files.

use std::path::PathBuf;
use std::process::{Command, Output};

fn morphcut(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_morphcut")).args(args).output().unwrap()
}

fn path(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("plot");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    let _ = std::fs::remove_file(&path);
    path
}

#[test]
fn the_landscape_has_labelled_axes_a_legend_and_key_frames() {
    let out = path("landscape.svg");
    let output = morphcut(&["plot", "--out", out.to_str().unwrap()]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let svg = std::fs::read_to_string(&out).unwrap();
    for text in [
        "cell length L (mm)",
        "energy (N*mm)",
        "dU_T/dL (N)",
        "Poisson",
        "total U_T",
        "hinges",
        "strings",
        "barrier",
        "expanded",
        "reverted",
        "rest (L0)",
        "psi_max (L1)",
        "reverted (L2)",
        "L0",
        "L1",
        "L2",
    ] {
        assert!(svg.contains(text), "'{text}' in the plot");
    }
    // It replaces its own file.
    assert!(morphcut(&["plot", "--out", out.to_str().unwrap()]).status.success());
}

/// The README's picture of the programmed sheet is what `plot` draws today. It had gone stale,
/// its rows numbered from 0 after the plot numbered them from 1. To redraw it:
/// `cargo run --release -- plot templates/sheets/programmed-4x3.toml --out docs/sheet-landscape.svg`.
#[test]
fn the_readmes_sheet_landscape_is_what_plot_draws() {
    let out = path("sheet-landscape.svg");
    let template = concat!(env!("CARGO_MANIFEST_DIR"), "/templates/sheets/programmed-4x3.toml");
    let output = morphcut(&["plot", template, "--out", out.to_str().unwrap()]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let drawn = std::fs::read_to_string(&out).unwrap();
    let shown = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/sheet-landscape.svg")).unwrap();
    assert!(drawn.contains("rows 1-4 reverted"), "rows numbered from 1");
    assert!(drawn == shown, "docs/sheet-landscape.svg is stale: redraw it as this test's doc says");
}

#[test]
fn plot_refuses_foreign_files_and_unknown_formats() {
    let foreign = path("mine.svg");
    std::fs::write(&foreign, "<svg/>").unwrap();
    assert_eq!(morphcut(&["plot", "--out", foreign.to_str().unwrap()]).status.code(), Some(1));
    assert_eq!(std::fs::read_to_string(&foreign).unwrap(), "<svg/>");
    let other = morphcut(&["plot", "--out", path("x.gif").to_str().unwrap()]);
    assert_eq!(other.status.code(), Some(2), "a usage error");
    assert!(String::from_utf8_lossy(&other.stderr).contains(".svg or .png"));
}

#[test]
fn a_png_plot_is_rendered_with_text_at_twice_the_svg_size() {
    let fonts = std::path::Path::new("/usr/share/fonts").is_dir();
    if !fonts {
        assert!(std::env::var_os("CI").is_none(), "a system font is required when CI is set; .ci/run installs one");
        eprintln!("skipping: no system fonts");
        return;
    }
    let out = path("landscape.png");
    let output = morphcut(&["plot", "--out", out.to_str().unwrap()]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let bytes = std::fs::read(&out).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let (w, h) =
        (u32::from_be_bytes(bytes[16..20].try_into().unwrap()), u32::from_be_bytes(bytes[20..24].try_into().unwrap()));
    assert_eq!((w, h), (2000, 3000));
    // The title is text alone, in the top 60 px: with a font found, that band has ink.
    let pixmap = resvg::tiny_skia::Pixmap::decode_png(&bytes).expect("a PNG");
    let inked = (0..60 * w).filter(|&i| pixmap.pixels()[i as usize].red() < 100).count();
    assert!(inked > 500, "the title is drawn ({inked} dark pixels)");
    let manifest = std::fs::read_to_string(out.parent().unwrap().join("manifest.json")).unwrap();
    assert!(manifest.contains("\"landscape.png\""), "recorded as ours in the folder's manifest");
    assert!(morphcut(&["plot", "--out", out.to_str().unwrap()]).status.success(), "replaces its own PNG");
}

#[test]
fn check_reports_poissons_ratio() {
    let json: serde_json::Value = serde_json::from_slice(&morphcut(&["check", "--json"]).stdout).unwrap();
    let nu = json["geometry"]["poisson_ratio_rest"].as_f64().unwrap();
    assert!(nu.is_finite() && nu > 0.0, "{nu}");
}
