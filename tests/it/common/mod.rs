//! Helpers shared by the integration tests: the npm `fold` check, and a reader for the SVG sheets.

pub mod svg;

use std::path::Path;
use std::process::Command;

/// Validates a FOLD file with the npm `fold` library (`tests/checkers/check_fold.js`) and returns
/// its report, or `None` when node or the library is missing on a laptop. With `CI` set, a
/// missing checker fails the test.
pub fn npm_fold_report(path: &Path) -> Option<String> {
    let node_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/npm/node_modules");
    let available = node_path.join("fold").is_dir() && Command::new("node").arg("--version").output().is_ok();
    if !available {
        assert!(std::env::var_os("CI").is_none(), "node and npm `fold` in target/npm are required when CI is set");
        eprintln!("skipping: run `npm install --prefix target/npm fold` to enable");
        return None;
    }
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/checkers/check_fold.js");
    let output = Command::new("node").arg(script).arg(path).env("NODE_PATH", &node_path).output().unwrap();
    let report = String::from_utf8_lossy(&output.stdout).into_owned();
    assert!(output.status.success(), "{report}{}", String::from_utf8_lossy(&output.stderr));
    Some(report)
}
