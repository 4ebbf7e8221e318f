//! What `check`, `build`, `sweep` and `simulate` cost on the templates.
//!
//! Run with `cargo bench --bench pipeline`; the README quotes the figures.

use criterion::{Criterion, criterion_group, criterion_main};
use morphcut::commands::{BuildOptions, DxfVersion, Format, assess, build};
use morphcut::design::Design;
use morphcut::export::guide::Paper;
use morphcut::mechanics::{AnalysisSettings, EnergyModel, analyze};
use std::hint::black_box;
use std::path::PathBuf;

fn templates() -> Vec<(String, Design)> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("templates");
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&root)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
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
        let model = EnergyModel::of(&design);
        c.bench_function(&format!("stability analysis/{name}"), |b| {
            b.iter(|| analyze(black_box(&model), &AnalysisSettings::default()))
        });
        c.bench_function(&format!("limits/{name}"), |b| {
            b.iter(|| morphcut::mechanics::programmability_limits(black_box(&model), &AnalysisSettings::default()))
        });
        c.bench_function(&format!("as built (layers, clearance)/{name}"), |b| {
            b.iter(|| morphcut::layers::as_built(black_box(&design), &model))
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
            settings: AnalysisSettings::DEFAULT,
        };
        c.bench_function(&format!("build (all formats, written)/{name}"), |b| {
            b.iter(|| build(black_box(&design), &options, &mut std::io::sink()).unwrap())
        });
    }
}

/// The target: a 200 x 200 sweep of full analyses in under 2 s on two cores.
fn sweep_grid(c: &mut Criterion) {
    let axes = [
        morphcut::commands::parse_axis("strings.modulus=0.1:20:200").unwrap(),
        morphcut::commands::parse_axis("strings.rest_length=18:30:200").unwrap(),
    ];
    let source = morphcut::design::DEFAULT_DESIGN;
    c.bench_function("sweep 200 x 200/prototype", |b| {
        b.iter(|| {
            morphcut::commands::sweep_grid(black_box(source), "prototype", &axes, &morphcut::commands::no_progress)
                .unwrap()
        })
    });
}

/// The target: the default cell's whole path (the template scene, 120 increments) in
/// under 0.2 s; also the rigid answer to a scene without panel effects.
fn simulation(c: &mut Criterion) {
    let (design, scene) = morphcut::commands::load_scene(None).unwrap();
    c.bench_function("simulate bar-and-hinge N5B8, 120 increments/prototype", |b| {
        b.iter(|| {
            morphcut::simulation::simulate(black_box(&design), &scene, &mut morphcut::simulation::unwatched).unwrap()
        })
    });
    let rigid = morphcut::simulation::SimulationSpec {
        effects: vec![morphcut::design::Effect::FoldHinges, morphcut::design::Effect::Strings],
        ..scene.clone()
    };
    c.bench_function("simulate rigid (no panel effects), 120 increments/prototype", |b| {
        b.iter(|| {
            morphcut::simulation::simulate(black_box(&design), &rigid, &mut morphcut::simulation::unwatched).unwrap()
        })
    });
}

/// The sheet issue's targets: `check` of a 10 x 10 sheet of identical rows under 10 ms, of an
/// 8-row sheet with per-row bands (256 branch patterns) under 100 ms.
fn sheets(c: &mut Criterion) {
    let pattern = "[pattern]\nalpha = 60\nbeta = 45\na = 25\nc = 20\nrest_psi = 60\n";
    let uniform = format!("{pattern}[tessellation]\nrows = 10\ncolumns = 10\n");
    let programmed = format!(
        "{pattern}[tessellation]\nrows = 8\ncolumns = 3\n[tessellation.strings]\n\
         rest_length = [19.0, 19.5, 20.0, 20.5, 21.0, 21.5, 22.0, 22.5]\n\
         modulus = [16.0, 14.0, 12.0, 10.0, 9.0, 8.0, 7.0, 6.0]\n"
    );
    for (name, text) in [("10 x 10 identical rows", uniform), ("8 x 3 programmed rows", programmed)] {
        let design = Design::from_toml(&text, "sheet").unwrap();
        c.bench_function(&format!("check sheet (cell and sheet)/{name}"), |b| {
            b.iter(|| assess(black_box(&design), &AnalysisSettings::default()))
        });
        c.bench_function(&format!("sheet analysis and row limits (check's second thread)/{name}"), |b| {
            b.iter(|| morphcut::mechanics::SheetModel::of(black_box(&design)).analyze_with_row_limits())
        });
    }
    let cell = Design::from_toml(pattern, "cell").unwrap();
    c.bench_function("check of the sheets' cell alone (check's first thread)", |b| {
        b.iter(|| assess(black_box(&cell), &AnalysisSettings::default()))
    });
    // The bar-and-hinge model of a 4 x 4 sheet (435 coordinates, sparse): 20 increments of its
    // loading from rest; docs/simulation-scale.md has the larger sheets.
    let sheet = Design::from_toml(&format!("{pattern}[tessellation]\nrows = 4\ncolumns = 4\n"), "sheet").unwrap();
    let keys =
        "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\nbending_ratio = 100\n";
    let table: morphcut::design::SimulationTable = toml::from_str(keys).unwrap();
    let scene = morphcut::simulation::SimulationSpec::from_table(&table, &sheet).unwrap();
    let model = morphcut::simulation::BarHingeModel::of_sheet(&sheet, &scene);
    c.bench_function("bar-and-hinge 4 x 4 sheet, sparse, 20 increments", |b| {
        b.iter(|| {
            let mut solver = morphcut::simulation::PathFollower::new(black_box(&model), 1e-9);
            let mut state = solver.rest();
            let rest = solver.length(&state);
            for k in 1..=20 {
                state = solver.advance(state, rest - 0.2 * k as f64).unwrap();
            }
            state
        })
    });
}

/// The uniform template at 10 × 10 cells.
fn ten_by_ten() -> Design {
    let template = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/templates/sheets/uniform-4x3.toml"))
        .unwrap()
        .replace("rows = 4 ", "rows = 10 ")
        .replace("columns = 3 ", "columns = 10 ");
    let design = Design::from_toml(&template, "uniform-10x10").unwrap();
    assert_eq!((design.tessellation().rows, design.tessellation().columns), (10, 10));
    design
}

/// The target case: the uniform template at 10 × 10 cells, squeezed from rest to the
/// length of every row reverted in 120 increments, as `simulate` runs it (each run takes
/// seconds, so ten samples).
fn sheet_loading(c: &mut Criterion) {
    let design = ten_by_ten();
    let keys = "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\n\
                bending_ratio = 100\nincrements = 120\noutputs = [\"csv\"]\n";
    let table: morphcut::design::SimulationTable = toml::from_str(keys).unwrap();
    let scene = morphcut::simulation::SimulationSpec::from_table(&table, &design).unwrap();
    c.bench_function("bar-and-hinge 10 x 10 template, whole loading, 120 increments", |b| {
        b.iter(|| {
            morphcut::simulation::simulate(black_box(&design), &scene, &mut morphcut::simulation::unwatched).unwrap()
        })
    });
}

/// One assembly of the 10 × 10 template's energy, gradient and sparse stiffness (the first part
/// of every Newton iteration), away from rest; and the fold-angle Hessian alone, the largest
/// per-hinge kernel in it.
fn assembly(c: &mut Criterion) {
    let design = ten_by_ten();
    let keys =
        "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\nbending_ratio = 100\n";
    let table: morphcut::design::SimulationTable = toml::from_str(keys).unwrap();
    let scene = morphcut::simulation::SimulationSpec::from_table(&table, &design).unwrap();
    let model = morphcut::simulation::BarHingeModel::of_sheet(&design, &scene);
    // Every node moved by up to 0.3 mm, so that every hinge is folded and every bar stretched.
    let moved: Vec<_> = model
        .rest_positions()
        .iter()
        .enumerate()
        .map(|(n, p)| p + nalgebra::Vector3::new(0.2 * (1.3 * n as f64).cos(), 0.0, 0.3 * (0.7 * n as f64).sin()))
        .collect();
    c.bench_function("assembly of the 10 x 10 template's stiffness", |b| b.iter(|| model.assemble(black_box(&moved))));
    let hinges: Vec<[nalgebra::Vector3<f64>; 4]> =
        model.mesh().hinges.iter().map(|hinge| hinge.nodes.map(|node| moved[node])).collect();
    c.bench_function("fold-angle Hessian, every hinge of the 10 x 10 template", |b| {
        b.iter(|| {
            hinges.iter().map(|[i, j, k, l]| morphcut::simulation::fold_angle_hessian(i, j, k, l)[(4, 7)]).sum::<f64>()
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30);
    targets = pipeline, simulation, sheets, assembly
}
criterion_group! {
    name = sweeps;
    config = Criterion::default().sample_size(10);
    targets = sweep_grid
}
criterion_group! {
    name = loadings;
    config = Criterion::default().sample_size(10);
    targets = sheet_loading
}
criterion_main!(benches, sweeps, loadings);
