//! Loading a design: from a file, or the embedded default.

use crate::Error;
use crate::design::{DEFAULT_DESIGN, DEFAULT_SCENE, Design, DesignError, FieldError, SceneFile};
use crate::safe_fs::{DESIGN_SIZE_LIMIT, Links, read_text};
use crate::simulation::SimulationSpec;
use std::path::Path;

/// The text of a design or scene file: only a regular file, and at most
/// [`DESIGN_SIZE_LIMIT`] bytes of UTF-8.
fn read_input(path: &Path) -> Result<String, Error> {
    read_text(path, Links::Follow, DESIGN_SIZE_LIMIT).map_err(|source| Error::Io { path: path.into(), source })
}

/// Reads and validates the design at `path`, or the embedded default (the paper's prototype)
/// when `path` is `None`.
pub fn load_design(path: Option<&Path>) -> Result<Design, Error> {
    load_design_source(path).map(|(design, _)| design)
}

/// The design and its TOML source text (the embedded default's when `path` is `None`), for
/// commands that edit or re-parse the file. The file is read once.
pub fn load_design_source(path: Option<&Path>) -> Result<(Design, String), Error> {
    let (source, origin, stem) = match path {
        None => (DEFAULT_DESIGN.to_string(), "<embedded default>".to_string(), "prototype"),
        Some(path) => {
            let text = read_input(path)?;
            let stem = path.file_stem().and_then(|stem| stem.to_str()).unwrap_or("design");
            (text, path.display().to_string(), stem)
        }
    };
    let design = Design::from_toml(&source, stem).map_err(|source| Error::Design { path: origin, source })?;
    Ok((design, source))
}

/// Reads a scene: a design file with a `[simulation]` table, or a scene file whose `design` key
/// names a design file relative to it. The embedded default scene (the paper's Fig. 4 on the
/// default design) when `path` is `None`.
pub fn load_scene(path: Option<&Path>) -> Result<(Design, SimulationSpec), Error> {
    let (source, origin) = match path {
        None => (DEFAULT_SCENE.to_string(), "<embedded default scene>".to_string()),
        Some(path) => (read_input(path)?, path.display().to_string()),
    };
    let invalid = |source: DesignError| Error::Scene { path: origin.clone(), source };
    let table: toml::Table = toml::from_str(&source).map_err(|err| invalid(DesignError::Syntax(err.to_string())))?;
    if !table.contains_key("design") {
        let (design, _) = load_design_source(path)?;
        let table = design.simulation().cloned().ok_or_else(|| {
            invalid(DesignError::Invalid(vec![FieldError {
                field: "simulation".into(),
                value: "(missing)".into(),
                reason: "this design has no [simulation] table; add one (see templates/scenes/fig4.toml), or pass a scene file with design = \"...\"".into(),
            }]))
        })?;
        let spec = SimulationSpec::from_table(&table, &design).map_err(invalid)?;
        return Ok((design, spec));
    }
    let scene: SceneFile = toml::Value::Table(table)
        .try_into()
        .map_err(|err: toml::de::Error| invalid(DesignError::Syntax(err.to_string())))?;
    let design = match path {
        None => Design::default_design(),
        Some(path) => {
            let design_path = path.parent().unwrap_or(Path::new(".")).join(&scene.design);
            if !design_path.is_file() {
                return Err(invalid(DesignError::Invalid(vec![FieldError {
                    field: "design".into(),
                    value: format!("{:?}", scene.design),
                    reason: format!(
                        "{} is not a file; the path is relative to the scene file's folder",
                        design_path.display()
                    ),
                }])));
            }
            load_design(Some(&design_path))?
        }
    };
    let spec = SimulationSpec::from_table(&scene.simulation, &design).map_err(invalid)?;
    Ok((design, spec))
}
