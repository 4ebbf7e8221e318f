//! What `check` and `build` cost on the templates.
//!
//! Run with `cargo bench --bench pipeline`; the README quotes the figures.

use criterion::{Criterion, criterion_group, criterion_main};
use morphcut::commands::{Accuracy, BuildOptions, DxfVersion, Format, assess, build};
use morphcut::design::Design;
use morphcut::export::guide::Paper;
use morphcut::mechanics::{AnalysisSettings, analyze};
use std::hint::black_box;
use std::path::PathBuf;

fn templates() -> Vec<(String, Design)> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("templates");
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&root).unwrap().map(|e| e.unwrap().path()).collect();
    paths.sort();
    paths
        .into_iter()
        .map(|path| {
            let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
            let design = Design::from_toml(&std::fs::read_to_string(&path).unwrap(), &stem).unwrap();
            (stem, design)
        })
        .collect()
}

fn pipeline(c: &mut Criterion) {
    for (name, design) in templates() {
        let model = design.energy_model();
        c.bench_function(&format!("stability analysis/{name}"), |b| {
            b.iter(|| analyze(black_box(&model), &AnalysisSettings::default()))
        });
        c.bench_function(&format!("check (analysis, limits, as built)/{name}"), |b| {
            b.iter(|| assess(black_box(&design), &AnalysisSettings::default()))
        });
        let out = std::env::temp_dir().join(format!("morphcut-bench-{name}"));
        let options = BuildOptions {
            out: Some(out),
            formats: vec![Format::Svg, Format::Dxf, Format::Pdf, Format::Fold],
            dxf_version: DxfVersion::R2000,
            force: true,
            paper: Paper::A4,
            accuracy: Accuracy::Default,
        };
        c.bench_function(&format!("build (all formats, written)/{name}"), |b| {
            b.iter(|| build(black_box(&design), &options, &mut std::io::sink()).unwrap())
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30);
    targets = pipeline
}
criterion_main!(benches);
