//! The layering of ARCHITECTURE.md holds: every `crate::…` path in `src/` names a module of the
//! same or a lower layer, so data flows one way and the top-level modules form no cycle. The
//! layers are read from ARCHITECTURE.md itself, so the document and the code cannot drift apart.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// The numbered list of layers in ARCHITECTURE.md, between its two markers: module name → layer.
fn layers() -> HashMap<String, usize> {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/ARCHITECTURE.md")).unwrap();
    let start = text.find("<!-- layers: begin -->").expect("the layer list's start marker");
    let end = text.find("<!-- layers: end -->").expect("the layer list's end marker");
    let mut out = HashMap::new();
    for (rank, line) in text[start..end].lines().filter(|l| l.trim_start().starts_with(char::is_numeric)).enumerate() {
        for module in line.split('`').skip(1).step_by(2) {
            out.insert(module.to_string(), rank);
        }
    }
    assert!(out.len() > 5, "the layer list names the modules: {out:?}");
    out
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The top-level modules a source text refers to through `crate::`, comments left out.
fn referenced(text: &str) -> Vec<String> {
    let code: String = text.lines().map(|line| line.split("//").next().unwrap_or("")).collect::<Vec<_>>().join("\n");
    let mut out = Vec::new();
    let mut rest = code.as_str();
    while let Some(at) = rest.find("crate::") {
        rest = &rest[at + "crate::".len()..];
        let names: Vec<&str> = if let Some(group) = rest.strip_prefix('{') {
            let inner = &group[..group.find('}').unwrap_or(group.len())];
            inner.split(',').map(|item| item.trim().split("::").next().unwrap_or("").trim()).collect()
        } else {
            vec![rest.split(|c: char| !(c.is_alphanumeric() || c == '_')).next().unwrap_or("")]
        };
        out.extend(
            names
                .into_iter()
                .filter(|n| !n.is_empty())
                .map(|n| if n == "Error" { "error".into() } else { n.to_string() }),
        );
    }
    out
}

#[test]
fn every_import_respects_the_layers_of_architecture_md() {
    let layers = layers();
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut violations = Vec::new();
    for file in files {
        let relative = file.strip_prefix(&src).unwrap();
        let first = relative.components().next().unwrap().as_os_str().to_string_lossy().into_owned();
        let module = first.trim_end_matches(".rs").to_string();
        if module == "lib" || module == "main" {
            continue;
        }
        let own = *layers.get(&module).unwrap_or_else(|| panic!("src/{first} is in a layer of ARCHITECTURE.md"));
        for used in referenced(&std::fs::read_to_string(&file).unwrap()) {
            let Some(&theirs) = layers.get(&used) else {
                panic!("{}: crate::{used} is in no layer", relative.display())
            };
            if theirs > own {
                violations.push(format!("{} (layer {own}) uses crate::{used} (layer {theirs})", relative.display()));
            }
        }
    }
    assert!(violations.is_empty(), "imports against the layers:\n{}", violations.join("\n"));
}

#[test]
fn the_reader_sees_grouped_and_plain_paths() {
    let text = "use crate::{Error, design::Design};\nuse crate::layers::Sheet; // crate::commands in a comment\nlet x = crate::units::deg_to_rad(1.0);";
    assert_eq!(referenced(text), ["error", "design", "layers", "units"]);
}
