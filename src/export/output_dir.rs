//! Writing a command's output into its folder: all or nothing, one run at a time, and never over,
//! through or outside anything morphcut did not write.
//!
//! ## Purpose and design
//!
//! The folder and everything in it are untrusted: the manifest may have been edited, a file may
//! have been replaced by the user, a name may be a link, and another morphcut may be writing into
//! the same folder. So:
//!
//! - the folder is locked (an advisory lock on the folder itself, held for the whole write) and
//!   a second run waits for it, up to [`LOCK_WAIT`], then says the folder is busy;
//! - a file is morphcut's only if the manifest lists it under a plain name and its bytes still
//!   hash to what was written; only such files are replaced or removed, and never through a link;
//! - every new file is staged as a new hidden file (`O_EXCL`, unpredictable name), then all are
//!   renamed into place, each replaced file kept aside until the whole set is in; if one rename
//!   fails, the ones done are undone, so the folder is as before or complete;
//! - the manifest goes in last, and files of the same command that this run no longer writes are
//!   removed only after it.

use super::manifest::{MANIFEST_FILE, Manifest, ManifestEntry, OutputFile, OutputKind, StoredManifest, sha256_hex};
use crate::Error;
use crate::safe_fs::{self, Links};
use std::collections::HashSet;
use std::fs::{File, OpenOptions};
use std::io;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The lock file a writing command holds in its folder where a folder cannot be locked itself.
pub const LOCK_FILE: &str = ".morphcut.lock";
/// How long a run waits for another run to finish with the folder.
pub const LOCK_WAIT: Duration = Duration::from_secs(30);
/// How often a waiting run tries the lock again.
const LOCK_POLL: Duration = Duration::from_millis(50);
/// The largest file read back to check that it is still what morphcut wrote (bytes).
const OWNED_SIZE_LIMIT: u64 = 1 << 30;

fn io_error(path: &Path) -> impl FnOnce(io::Error) -> Error + '_ {
    move |source| Error::Io { path: path.to_path_buf(), source }
}

/// Writes `files` for `design` as the output of command `kind` into `dir`, with its manifest.
///
/// A file that exists in `dir` and is not morphcut's (see the module docs) is never replaced:
/// that is an error naming it, and nothing is written. When `kind` replaces its set, files the
/// same command wrote before and does not write now are removed; files of other commands stay.
pub fn write_output(dir: &Path, kind: OutputKind, design: &str, files: &[OutputFile]) -> Result<(), Error> {
    check_names(files)?;
    let dir = if dir.as_os_str().is_empty() { Path::new(".") } else { dir };
    let created = prepare_folder(dir)?;
    let result = lock_folder(dir).and_then(|_lock| write_locked(dir, kind, design, files, &mut rename));
    if result.is_err() && created {
        // Leave no empty folder behind; `remove_dir` refuses a folder that holds anything else.
        if cfg!(not(unix)) {
            let _ = std::fs::remove_file(dir.join(LOCK_FILE));
        }
        let _ = std::fs::remove_dir(dir);
    }
    result
}

fn rename(from: &Path, to: &Path) -> io::Result<()> {
    std::fs::rename(from, to)
}

/// Every name plain, none twice, none of the folder's own files.
fn check_names(files: &[OutputFile]) -> Result<(), Error> {
    let mut seen = HashSet::new();
    for file in files {
        if !safe_fs::is_plain_file_name(&file.name) || file.name == MANIFEST_FILE {
            return Err(Error::Output(format!("{:?} is not a plain file name morphcut can write", file.name)));
        }
        if !seen.insert(file.name.as_str()) {
            return Err(Error::Output(format!("{} would be written twice", file.name)));
        }
    }
    Ok(())
}

/// Makes sure `dir` is a real folder (not a link, not a file); returns whether it was created.
fn prepare_folder(dir: &Path) -> Result<bool, Error> {
    match std::fs::symlink_metadata(dir) {
        Ok(meta) if meta.file_type().is_symlink() => Err(Error::Output(format!(
            "{} is a symbolic link; morphcut writes only into a real folder: give the folder itself",
            dir.display()
        ))),
        Ok(meta) if meta.is_dir() => Ok(false),
        Ok(_) => Err(Error::Output(format!("{} exists and is not a folder", dir.display()))),
        Err(err) if err.kind() == io::ErrorKind::NotFound => {
            std::fs::create_dir_all(dir).map_err(io_error(dir))?;
            Ok(true)
        }
        Err(source) => Err(Error::Io { path: dir.into(), source }),
    }
}

/// What the folder's lock is held on: the folder itself where the system can lock a folder
/// (Unix), so no lock file is left behind; elsewhere a hidden lock file in it.
#[cfg(unix)]
fn lock_handle(dir: &Path) -> Result<(File, PathBuf), Error> {
    use std::os::unix::fs::OpenOptionsExt;
    let file = OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_DIRECTORY | libc::O_NOFOLLOW)
        .open(dir)
        .map_err(io_error(dir))?;
    Ok((file, dir.to_path_buf()))
}

#[cfg(not(unix))]
fn lock_handle(dir: &Path) -> Result<(File, PathBuf), Error> {
    let path = dir.join(LOCK_FILE);
    let file =
        OpenOptions::new().read(true).write(true).create(true).truncate(false).open(&path).map_err(io_error(&path))?;
    if !file.metadata().map_err(io_error(&path))?.is_file() {
        return Err(Error::Output(format!("{} is not a regular file; remove it", path.display())));
    }
    Ok((file, path))
}

/// Takes the folder's lock, waiting up to [`LOCK_WAIT`] for another run to let it go.
fn lock_folder(dir: &Path) -> Result<File, Error> {
    let (file, path) = lock_handle(dir)?;
    let deadline = Instant::now() + LOCK_WAIT;
    loop {
        match file.try_lock() {
            Ok(()) => return Ok(file),
            Err(std::fs::TryLockError::WouldBlock) if Instant::now() < deadline => std::thread::sleep(LOCK_POLL),
            Err(std::fs::TryLockError::WouldBlock) => {
                return Err(Error::Output(format!(
                    "{} is busy: another morphcut has been writing into it for {} s; try again when it is done",
                    dir.display(),
                    LOCK_WAIT.as_secs()
                )));
            }
            Err(std::fs::TryLockError::Error(source)) => return Err(Error::Io { path, source }),
        }
    }
}

/// The entries of the folder's manifest that parse and name a plain file; an unreadable or
/// foreign manifest is an error, since the folder then belongs to someone else.
fn read_manifest(dir: &Path) -> Result<Vec<ManifestEntry>, Error> {
    let path = dir.join(MANIFEST_FILE);
    if let Err(err) = std::fs::symlink_metadata(&path) {
        return if err.kind() == io::ErrorKind::NotFound { Ok(Vec::new()) } else { Err(io_error(&path)(err)) };
    }
    let foreign = |why: String| {
        Error::Output(format!("{} {why}; it is not a morphcut manifest: choose another folder", path.display()))
    };
    let bytes = safe_fs::read_regular(&path, Links::Refuse, safe_fs::MANIFEST_SIZE_LIMIT)
        .map_err(|err| foreign(err.to_string()))?;
    let stored: StoredManifest =
        serde_json::from_slice(&bytes).map_err(|err| foreign(format!("does not parse ({err})")))?;
    Ok(stored
        .files
        .into_iter()
        .filter_map(|value| serde_json::from_value::<ManifestEntry>(value).ok())
        .filter(|entry| safe_fs::is_plain_file_name(&entry.file) && entry.file != MANIFEST_FILE)
        .collect())
}

/// Whether the file `entry` names is still exactly what morphcut wrote: a regular file (not a
/// link) whose bytes hash to the entry's.
fn is_owned(dir: &Path, entry: &ManifestEntry) -> bool {
    safe_fs::read_regular(&dir.join(&entry.file), Links::Refuse, OWNED_SIZE_LIMIT)
        .is_ok_and(|bytes| sha256_hex(&bytes) == entry.sha256)
}

fn exists(path: &Path) -> bool {
    std::fs::symlink_metadata(path).is_ok()
}

fn write_locked(
    dir: &Path,
    kind: OutputKind,
    design: &str,
    files: &[OutputFile],
    rename: &mut dyn FnMut(&Path, &Path) -> io::Result<()>,
) -> Result<(), Error> {
    let previous = read_manifest(dir)?;
    let owned: Vec<&ManifestEntry> = previous.iter().filter(|entry| is_owned(dir, entry)).collect();
    for file in files {
        let target = dir.join(&file.name);
        if exists(&target) && !owned.iter().any(|entry| entry.file == file.name) {
            return Err(Error::Output(format!(
                "{} exists and was not written by morphcut (or it changed since); refusing to replace it: move it away or choose another folder",
                target.display()
            )));
        }
    }
    let writing: HashSet<&str> = files.iter().map(|file| file.name.as_str()).collect();
    let (stale, kept): (Vec<&ManifestEntry>, Vec<&ManifestEntry>) = owned
        .into_iter()
        .filter(|entry| !writing.contains(entry.file.as_str()))
        .partition(|entry| kind.replaces_its_set() && entry.command == kind);
    let manifest = Manifest {
        files: kept.into_iter().cloned().chain(files.iter().map(|file| file.entry(kind, design))).collect(),
    };
    let mut manifest_bytes = serde_json::to_vec_pretty(&manifest).expect("the manifest serialises");
    manifest_bytes.push(b'\n');
    let all: Vec<(&str, &[u8])> = files
        .iter()
        .map(|file| (file.name.as_str(), file.bytes.as_slice()))
        .chain(std::iter::once((MANIFEST_FILE, manifest_bytes.as_slice())))
        .collect();
    commit(dir, &all, rename)?;
    for entry in stale {
        // Checked again: the file is removed only if it is still exactly what was written.
        if is_owned(dir, entry) {
            let _ = std::fs::remove_file(dir.join(&entry.file));
        }
    }
    Ok(())
}

/// A file moved into place, and where the file it replaced waits until the set is complete.
struct Placed {
    target: PathBuf,
    replaced: Option<PathBuf>,
}

/// Stages every file, then renames them into place in order; on any failure, undoes what was
/// done and removes what was staged.
fn commit(
    dir: &Path,
    files: &[(&str, &[u8])],
    rename: &mut dyn FnMut(&Path, &Path) -> io::Result<()>,
) -> Result<(), Error> {
    let mut staged: Vec<(PathBuf, PathBuf)> = Vec::new();
    for (name, bytes) in files {
        match safe_fs::stage(dir, bytes) {
            Ok(path) => staged.push((path, dir.join(name))),
            Err(source) => {
                for (path, _) in &staged {
                    let _ = std::fs::remove_file(path);
                }
                return Err(Error::Io { path: dir.join(name), source });
            }
        }
    }
    let mut placed: Vec<Placed> = Vec::new();
    for (index, (temporary, target)) in staged.iter().enumerate() {
        match place(dir, temporary, target, rename) {
            Ok(done) => placed.push(done),
            Err(source) => {
                for done in placed.iter().rev() {
                    let _ = match &done.replaced {
                        Some(aside) => rename(aside, &done.target),
                        None => std::fs::remove_file(&done.target),
                    };
                }
                for (temporary, _) in &staged[index..] {
                    let _ = std::fs::remove_file(temporary);
                }
                return Err(Error::Io { path: target.clone(), source });
            }
        }
    }
    for done in placed {
        if let Some(aside) = done.replaced {
            let _ = std::fs::remove_file(aside);
        }
    }
    Ok(())
}

/// Moves `temporary` to `target`, first setting aside the file it replaces.
fn place(
    dir: &Path,
    temporary: &Path,
    target: &Path,
    rename: &mut dyn FnMut(&Path, &Path) -> io::Result<()>,
) -> io::Result<Placed> {
    let replaced = if exists(target) {
        let (_, aside) = safe_fs::create_unique(dir, "replaced")?;
        if let Err(err) = rename(target, &aside) {
            let _ = std::fs::remove_file(&aside);
            return Err(err);
        }
        Some(aside)
    } else {
        None
    };
    if let Err(err) = rename(temporary, target) {
        if let Some(aside) = &replaced {
            let _ = rename(aside, target);
        }
        return Err(err);
    }
    Ok(Placed { target: target.to_path_buf(), replaced })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn folder(tag: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("morphcut-output-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    fn files(content: &str) -> Vec<OutputFile> {
        ["a.svg", "b.svg", "c.svg"]
            .iter()
            .map(|name| OutputFile::new(*name, "svg", "base", format!("{name} {content}").into_bytes()))
            .collect()
    }

    fn listing(dir: &Path) -> Vec<(String, Vec<u8>)> {
        let mut all: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
            .unwrap()
            .map(|entry| {
                let path = entry.unwrap().path();
                (path.file_name().unwrap().to_string_lossy().into_owned(), std::fs::read(&path).unwrap())
            })
            .collect();
        all.sort();
        all
    }

    #[test]
    fn a_rename_failing_midway_leaves_the_folder_as_it_was() {
        let dir = folder("rollback");
        write_output(&dir, OutputKind::Build, "one", &files("first")).unwrap();
        let before = listing(&dir);
        // The third rename fails: the first file is in place and the second set aside by then.
        for failing in 1..=6 {
            let mut calls = 0;
            let mut flaky = |from: &Path, to: &Path| {
                calls += 1;
                if calls == failing { Err(io::Error::other("injected")) } else { std::fs::rename(from, to) }
            };
            let _lock = lock_folder(&dir).unwrap();
            let result = write_locked(&dir, OutputKind::Build, "one", &files("second"), &mut flaky);
            assert!(result.is_err(), "rename {failing} fails");
            assert_eq!(listing(&dir), before, "after a failure at rename {failing}");
        }
        write_output(&dir, OutputKind::Build, "one", &files("second")).unwrap();
        assert_eq!(std::fs::read(dir.join("b.svg")).unwrap(), b"b.svg second");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_second_run_removes_only_its_own_commands_stale_files() {
        let dir = folder("stale");
        write_output(&dir, OutputKind::Build, "one", &files("first")).unwrap();
        let plot = OutputFile::new("plot.svg", "svg", "plot", b"plot".to_vec());
        write_output(&dir, OutputKind::Plot, "one", std::slice::from_ref(&plot)).unwrap();
        write_output(&dir, OutputKind::Build, "one", &files("first")[..1]).unwrap();
        assert!(dir.join("a.svg").exists() && !dir.join("b.svg").exists() && !dir.join("c.svg").exists());
        assert!(dir.join("plot.svg").exists(), "another command's file stays");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn duplicate_and_unsafe_names_are_refused_before_anything_is_written() {
        let dir = folder("names");
        let mut twice = files("x");
        twice.push(twice[0].clone());
        assert!(write_output(&dir, OutputKind::Build, "one", &twice).is_err());
        let escape = [OutputFile::new("../escape.svg", "svg", "base", Vec::new())];
        assert!(write_output(&dir, OutputKind::Build, "one", &escape).is_err());
        assert!(!dir.exists(), "no folder left behind");
    }
}
