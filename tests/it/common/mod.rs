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

/// Opens a viewer page in Debian's headless Chromium through playwright-core
/// (`tests/checkers/check_viewer.js`), writing the picture at rest to `screenshot` and comparing it
/// with `golden` when given, and returns its JSON report; `None` when Chromium or playwright-core
/// is missing on a laptop. With `CI` set, a missing browser fails the test.
pub fn browser_report(page: &Path, screenshot: &Path, golden: Option<&Path>) -> Option<serde_json::Value> {
    let node_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/npm/node_modules");
    let chromium = Path::new("/usr/bin/chromium");
    let available = node_path.join("playwright-core").is_dir()
        && chromium.is_file()
        && Command::new("node").arg("--version").output().is_ok();
    if !available {
        assert!(
            std::env::var_os("CI").is_none(),
            "Debian's chromium and playwright-core in target/npm are required when CI is set (.ci/run installs them)"
        );
        eprintln!(
            "skipping: install Debian's chromium and `npm install --prefix target/npm playwright-core` to enable"
        );
        return None;
    }
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/checkers/check_viewer.js");
    let mut command = Command::new("node");
    command.arg(script).arg(page).arg(screenshot);
    if let Some(golden) = golden {
        command.arg(golden);
    }
    let output = command.env("NODE_PATH", &node_path).output().unwrap();
    let report = String::from_utf8_lossy(&output.stdout).into_owned();
    assert!(output.status.success(), "{report}{}", String::from_utf8_lossy(&output.stderr));
    Some(serde_json::from_str(&report).unwrap())
}
