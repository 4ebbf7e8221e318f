//! File-system access that treats every path as hostile: inputs are read only from regular files
//! and up to a size limit, output files are created only where nothing exists, and nothing in an
//! output folder is opened through a symbolic link.
//!
//! ## Purpose and design
//!
//! A design, a scene or a manifest may be a FIFO (opening it blocks until a writer comes), a
//! device (`/dev/zero` never ends) or a link to a file elsewhere. Files are therefore opened
//! non-blocking, checked to be regular files on the open handle (not on the path, which could
//! change in between) and read with a limit. New files are created with `create_new` (`O_EXCL`),
//! which never follows a link and never opens an existing path, under unpredictable names.

use std::fs::{File, OpenOptions};
use std::io::{self, Read, Write};
use std::path::{Path, PathBuf};

/// The largest design or scene file read (bytes): a design is a few kB.
pub const DESIGN_SIZE_LIMIT: u64 = 1 << 20;
/// The largest manifest read (bytes): twice what the largest sheet's build writes (12 x 64
/// cells in every format, about 15 MB), so morphcut always reads back its own.
pub const MANIFEST_SIZE_LIMIT: u64 = 32 << 20;
/// Attempts at an unused temporary name before giving up.
const TEMPORARY_NAME_ATTEMPTS: usize = 64;

/// Whether to open the last component of a path even when it is a symbolic link.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Links {
    /// Follow it (input files the user names).
    Follow,
    /// Refuse it (files inside an output folder).
    Refuse,
}

fn invalid(message: String) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidInput, message)
}

/// Opens `path` for reading without blocking on a FIFO or a device, and checks on the open
/// handle that it is a regular file.
pub fn open_regular(path: &Path, links: Links) -> io::Result<File> {
    let mut options = OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        let no_follow = if links == Links::Refuse { libc::O_NOFOLLOW } else { 0 };
        options.custom_flags(libc::O_NONBLOCK | no_follow);
    }
    if links == Links::Refuse && std::fs::symlink_metadata(path)?.file_type().is_symlink() {
        return Err(invalid("is a symbolic link; morphcut does not follow links in its folders".into()));
    }
    let file = options.open(path)?;
    if !file.metadata()?.is_file() {
        return Err(invalid("is not a regular file".into()));
    }
    Ok(file)
}

/// Reads the regular file at `path`, refusing anything larger than `limit` bytes.
pub fn read_regular(path: &Path, links: Links, limit: u64) -> io::Result<Vec<u8>> {
    let file = open_regular(path, links)?;
    let mut bytes = Vec::new();
    file.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(invalid(format!("is larger than {limit} bytes, the most morphcut reads from such a file")));
    }
    Ok(bytes)
}

/// Reads the regular file at `path` as UTF-8 text, up to `limit` bytes.
pub fn read_text(path: &Path, links: Links, limit: u64) -> io::Result<String> {
    String::from_utf8(read_regular(path, links, limit)?).map_err(|_| invalid("is not UTF-8 text".into()))
}

/// A name for a temporary that nobody can guess in advance: the process, the time and a counter
/// through the standard library's randomly keyed hasher.
fn unpredictable_suffix(attempt: usize) -> String {
    use std::hash::{BuildHasher, Hasher};
    let mut hasher = std::collections::hash_map::RandomState::new().build_hasher();
    hasher.write_u32(std::process::id());
    hasher.write_usize(attempt);
    if let Ok(elapsed) = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH) {
        hasher.write_u128(elapsed.as_nanos());
    }
    format!("{:016x}", hasher.finish())
}

/// Creates a new, empty file in `dir` under a hidden name that did not exist (`O_EXCL`), and
/// returns it with its path.
pub fn create_unique(dir: &Path, purpose: &str) -> io::Result<(File, PathBuf)> {
    for attempt in 0..TEMPORARY_NAME_ATTEMPTS {
        let path = dir.join(format!(".morphcut-{purpose}-{}", unpredictable_suffix(attempt)));
        match OpenOptions::new().write(true).create_new(true).open(&path) {
            Ok(file) => return Ok((file, path)),
            Err(err) if err.kind() == io::ErrorKind::AlreadyExists => continue,
            Err(err) => return Err(err),
        }
    }
    Err(io::Error::new(io::ErrorKind::AlreadyExists, "no unused temporary name"))
}

/// Writes `bytes` to a new temporary in `dir`, flushed to disk, and returns its path.
pub fn stage(dir: &Path, bytes: &[u8]) -> io::Result<PathBuf> {
    let (mut file, path) = create_unique(dir, "stage")?;
    let written = file.write_all(bytes).and_then(|()| file.sync_all());
    if let Err(err) = written {
        let _ = std::fs::remove_file(&path);
        return Err(err);
    }
    Ok(path)
}

/// Writes `bytes` as the new file `path`, all at once, and never over anything that exists
/// there (a file, a directory or a link, dangling or not): the bytes are staged beside it and
/// linked into place, which fails if the name is taken.
pub fn write_new_file(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let dir = match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    };
    let staged = stage(dir, bytes)?;
    let linked = std::fs::hard_link(&staged, path);
    let _ = std::fs::remove_file(&staged);
    linked
}

/// Whether `name` is one plain file name: a single normal path component, no separators, no
/// control characters, not hidden, and short enough for every file system.
pub fn is_plain_file_name(name: &str) -> bool {
    let mut components = Path::new(name).components();
    let single = matches!(components.next(), Some(std::path::Component::Normal(part)) if part == name)
        && components.next().is_none();
    single
        && name.len() <= 255
        && !name.starts_with('.')
        && !name.chars().any(|ch| ch.is_control() || matches!(ch, '/' | '\\' | ':'))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_names_are_single_components() {
        for good in ["prototype-base-1.svg", "manifest.json", "a b.csv"] {
            assert!(is_plain_file_name(good), "{good}");
        }
        for bad in ["", ".", "..", "../x", "/etc/passwd", "a/b", "a\\b", ".hidden", "x\n", "C:x", &"x".repeat(256)] {
            assert!(!is_plain_file_name(bad), "{bad:?}");
        }
    }

    #[test]
    fn reading_stops_at_the_limit() {
        let dir = std::env::temp_dir().join(format!("morphcut-safe-fs-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("big.toml");
        std::fs::write(&path, vec![b'#'; 100]).unwrap();
        assert!(read_regular(&path, Links::Follow, 99).is_err());
        assert_eq!(read_regular(&path, Links::Follow, 100).unwrap().len(), 100);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_new_file_never_replaces_anything() {
        let dir = std::env::temp_dir().join(format!("morphcut-safe-fs-new-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("tuned.toml");
        write_new_file(&path, b"first").unwrap();
        assert!(write_new_file(&path, b"second").is_err());
        assert_eq!(std::fs::read(&path).unwrap(), b"first");
        let leftovers = std::fs::read_dir(&dir).unwrap().count();
        assert_eq!(leftovers, 1, "the staged temporary is removed");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
