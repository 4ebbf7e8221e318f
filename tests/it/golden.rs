//! Golden files: every template's build, byte for byte.
//!
//! A change to the output shows up here as a diff to review. After checking the new output
//! (render it, read it back with ezdxf), regenerate the references with
//! `MORPHCUT_BLESS=1 cargo test golden` and commit them with the change.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

fn names(dir: &Path) -> BTreeSet<String> {
    std::fs::read_dir(dir)
        .map(|entries| entries.map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect())
        .unwrap_or_default()
}

fn build(template: &Path, out: &Path, extra: &[&str]) {
    let _ = std::fs::remove_dir_all(out);
    let mut args = vec!["build".to_string(), template.display().to_string(), "--out".into(), out.display().to_string()];
    args.extend(extra.iter().map(|s| s.to_string()));
    let output = Command::new(env!("CARGO_BIN_EXE_morphcut")).args(&args).output().unwrap();
    assert!(output.status.success(), "{}: {}", template.display(), String::from_utf8_lossy(&output.stderr));
}

#[test]
fn every_template_builds_to_its_golden_files() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let bless = std::env::var_os("MORPHCUT_BLESS").is_some();
    let mut templates: Vec<PathBuf> = std::fs::read_dir(root.join("templates"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    templates.sort();
    assert!(!templates.is_empty());
    for template in templates {
        let stem = template.file_stem().unwrap().to_string_lossy().into_owned();
        for (variant, extra) in [("", &[][..]), ("-r12", &["--format", "dxf", "--dxf-version", "r12"][..])] {
            let golden = root.join("tests/golden").join(format!("{stem}{variant}"));
            let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("golden").join(format!("{stem}{variant}"));
            build(&template, &out, extra);
            if bless {
                let _ = std::fs::remove_dir_all(&golden);
                std::fs::create_dir_all(&golden).unwrap();
                for name in names(&out) {
                    std::fs::copy(out.join(&name), golden.join(&name)).unwrap();
                }
                continue;
            }
            assert_eq!(names(&out), names(&golden), "{stem}{variant}: the set of files differs from tests/golden");
            for name in names(&out) {
                let (new, old) = (std::fs::read(out.join(&name)).unwrap(), std::fs::read(golden.join(&name)).unwrap());
                assert!(
                    new == old,
                    "{stem}{variant}/{name} differs from its golden file; see tests/it/golden.rs to regenerate"
                );
            }
        }
    }
}
