//! Writing a build into its folder: all or nothing, and never over a file morphcut did not write.

use super::manifest::{MANIFEST_FILE, Manifest, ManifestEntry};
use crate::Error;
use std::path::{Path, PathBuf};

/// The command whose output a manifest lists: `sweep` and `simulate` mark every entry with their
/// name as its layer; a build's entries carry the prototype's layers.
fn output_kind(entries: &[ManifestEntry]) -> &'static str {
    match entries.first().map(|entry| entry.layer.as_str()) {
        Some("sweep") => "sweep",
        Some("simulation") => "simulate",
        _ => "build",
    }
}

/// Writes `files` (name, bytes) and `manifest` into `dir`.
///
/// Every file is first written beside its target as a hidden temporary, then all are renamed
/// into place; on any failure the temporaries are removed and nothing is replaced. A file that
/// exists in `dir` but is not listed in the folder's previous manifest is never replaced: that
/// is an error naming it. Files listed in the previous manifest and not written now are removed,
/// so the folder holds exactly one build.
pub fn write_output_dir(dir: &Path, files: &[(String, Vec<u8>)], manifest: &Manifest) -> Result<(), Error> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| Error::Io { path, source }
    };
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let manifest_path = dir.join(MANIFEST_FILE);
    let previous: Vec<ManifestEntry> = match std::fs::read_to_string(&manifest_path) {
        Ok(text) => serde_json::from_str::<Manifest>(&text).map(|m| m.files).map_err(|err| {
            Error::Output(format!(
                "{} exists but is not a morphcut manifest ({err}); choose another --out folder",
                manifest_path.display()
            ))
        })?,
        Err(_) if !manifest_path.exists() => Vec::new(),
        Err(source) => return Err(Error::Io { path: manifest_path, source }),
    };
    // One folder holds one kind of output: a build's cut files are not swept away by a
    // simulation written over them, nor the other way round.
    if !previous.is_empty() && output_kind(&previous) != output_kind(&manifest.files) {
        return Err(Error::Output(format!(
            "{} holds the output of morphcut {}; writing {} there would remove it: choose another --out folder",
            dir.display(),
            output_kind(&previous),
            output_kind(&manifest.files)
        )));
    }
    let previous: Vec<String> = previous.into_iter().map(|entry| entry.file).collect();
    for (name, _) in files {
        let target = dir.join(name);
        if target.exists() && !previous.contains(name) {
            return Err(Error::Output(format!(
                "{} exists and was not written by morphcut; refusing to replace it: move it away or choose another --out folder",
                target.display()
            )));
        }
    }
    let mut manifest_bytes = serde_json::to_vec_pretty(manifest).expect("the manifest serialises");
    manifest_bytes.push(b'\n');
    let all: Vec<(&str, &[u8])> = files
        .iter()
        .map(|(name, bytes)| (name.as_str(), bytes.as_slice()))
        .chain(std::iter::once((MANIFEST_FILE, manifest_bytes.as_slice())))
        .collect();

    let temporary = |name: &str| dir.join(format!(".{name}.morphcut-tmp"));
    let mut written: Vec<PathBuf> = Vec::new();
    for (name, bytes) in &all {
        let path = temporary(name);
        if let Err(source) = std::fs::write(&path, bytes) {
            for path in written.iter().chain(std::iter::once(&path)) {
                let _ = std::fs::remove_file(path);
            }
            return Err(Error::Io { path, source });
        }
        written.push(path);
    }
    for (name, _) in &all {
        std::fs::rename(temporary(name), dir.join(name)).map_err(io(&dir.join(name)))?;
    }
    for stale in previous.iter().filter(|old| !files.iter().any(|(name, _)| name == *old)) {
        let _ = std::fs::remove_file(dir.join(stale));
    }
    Ok(())
}
