//! morphcut used by a hostile or careless user: edited manifests, links, FIFOs, two runs at once,
//! a full disk, absurd numbers. One test per item of issue 11, each run on the binary as a user
//! runs it. See tests/README.md.

use serde_json::Value;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

/// How long any command may take here before it counts as hanging: every one of them ends in
/// well under a second on this machine.
const HANG_LIMIT: Duration = Duration::from_secs(60);

fn morphcut_command(args: &[&str]) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_morphcut"));
    command.args(args);
    command
}

/// Runs morphcut to the end, failing the test if it runs past [`HANG_LIMIT`].
fn morphcut_in(dir: &Path, args: &[&str]) -> Output {
    let child = morphcut_command(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    finish(child, args)
}

fn morphcut(args: &[&str]) -> Output {
    morphcut_in(Path::new(env!("CARGO_TARGET_TMPDIR")), args)
}

fn finish(mut child: Child, args: &[&str]) -> Output {
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > HANG_LIMIT {
            child.kill().unwrap();
            panic!("morphcut {args:?} did not end within {HANG_LIMIT:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// A fresh, empty folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("hostile").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn write(path: &Path, text: &str) -> PathBuf {
    std::fs::write(path, text).unwrap();
    path.to_path_buf()
}

const PATTERN: &str = "[pattern]\nalpha = 60\nbeta = 45\na = 25\nc = 20\nrest_psi = 60\n";

/// A design file `name.toml` in `dir` with the default pattern and `extra` appended.
fn design(dir: &Path, name: &str, extra: &str) -> PathBuf {
    write(&dir.join(format!("{name}.toml")), &format!("{PATTERN}{extra}"))
}

fn manifest(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap()
}

/// Every file in `dir` (name and bytes), sorted.
fn listing(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|entry| {
            let path = entry.unwrap().path();
            let bytes = std::fs::read(&path).unwrap_or_default();
            (path.file_name().unwrap().to_string_lossy().into_owned(), bytes)
        })
        .collect();
    files.sort();
    files
}

/// The folder holds exactly what its manifest lists, each file with the bytes it records.
fn assert_consistent(dir: &Path) {
    let manifest = manifest(dir);
    let listed: Vec<&Value> = manifest["files"].as_array().unwrap().iter().collect();
    for entry in &listed {
        let name = entry["file"].as_str().unwrap();
        let bytes = std::fs::read(dir.join(name)).unwrap_or_else(|_| panic!("{name} is listed and exists"));
        assert_eq!(morphcut::export::sha256_hex(&bytes), entry["sha256"].as_str().unwrap(), "{name} matches its hash");
    }
    for (name, _) in listing(dir) {
        assert!(
            name == "manifest.json" || listed.iter().any(|entry| entry["file"] == name.as_str()),
            "{name} is in the folder but not in its manifest"
        );
    }
}

fn mkfifo(path: &Path) {
    assert!(Command::new("mkfifo").arg(path).status().unwrap().success(), "mkfifo {}", path.display());
}

// 1. An edited manifest cannot make morphcut remove or replace anything it did not write.
#[test]
fn issue_11_item_1_an_edited_manifest_deletes_nothing() {
    let root = scratch("manifest");
    let victim_outside = write(&root.join("victim.txt"), "outside");
    let victim_absolute = write(&root.join("absolute.txt"), "absolute");
    for (command, args) in [
        ("build", vec!["build", "--format", "svg"]),
        ("sweep", vec!["sweep", "--vary", "strings.modulus=5:15:3"]),
        ("simulate", vec!["simulate"]),
    ] {
        let dir = root.join(command);
        let mut first = args.clone();
        first.extend(["--out", dir.to_str().unwrap()]);
        assert!(morphcut(&first).status.success(), "{command}");
        let notes = write(&dir.join("notes.txt"), "my notes");
        let mut edited = manifest(&dir);
        let files = edited["files"].as_array_mut().unwrap();
        let template = files[0].clone();
        for (name, hash) in [
            (victim_absolute.to_str().unwrap(), morphcut::export::sha256_hex(b"absolute")),
            ("../victim.txt", morphcut::export::sha256_hex(b"outside")),
            ("notes.txt", "0".repeat(64)),
        ] {
            let mut entry = template.clone();
            entry["file"] = name.into();
            entry["sha256"] = hash.into();
            files.push(entry);
        }
        // An entry as older morphcut wrote them, without a hash.
        files.push(
            serde_json::json!({"file": "notes.txt", "format": "txt", "layer": "base", "material": "", "sheet": null}),
        );
        std::fs::write(dir.join("manifest.json"), serde_json::to_vec(&edited).unwrap()).unwrap();
        let output = morphcut(&first);
        assert!(output.status.success(), "{command} again: {}", stderr(&output));
        assert_eq!(std::fs::read_to_string(&victim_outside).unwrap(), "outside", "{command}");
        assert_eq!(std::fs::read_to_string(&victim_absolute).unwrap(), "absolute", "{command}");
        assert_eq!(std::fs::read_to_string(&notes).unwrap(), "my notes", "{command}");
        // A file changed since morphcut wrote it is no longer morphcut's: not replaced.
        let own = manifest(&dir)["files"][0]["file"].as_str().unwrap().to_string();
        write(&dir.join(&own), "edited by the user");
        let refused = morphcut(&first);
        assert_eq!(refused.status.code(), Some(1), "{command}");
        assert!(stderr(&refused).contains("was not written by morphcut"), "{}", stderr(&refused));
        assert_eq!(std::fs::read_to_string(dir.join(&own)).unwrap(), "edited by the user");
    }
}

// 2. A link where a temporary, an output file or `--out` goes is never written through.
#[test]
fn issue_11_item_2_links_are_never_followed() {
    let dir = scratch("links");
    let target = write(&dir.join("target.txt"), "keep me");
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    // The temporary names of older morphcut, and the output file itself.
    std::os::unix::fs::symlink(&target, out.join(".prototype-base-1.svg.morphcut-tmp")).unwrap();
    std::os::unix::fs::symlink(&target, out.join("prototype-cover-1.svg")).unwrap();
    let output = morphcut(&["build", "--format", "svg", "--out", out.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(1), "a link at an output name is not morphcut's file");
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "keep me");
    std::fs::remove_file(out.join("prototype-cover-1.svg")).unwrap();
    assert!(morphcut(&["build", "--format", "svg", "--out", out.to_str().unwrap()]).status.success());
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "keep me");
    let written = std::fs::symlink_metadata(out.join("prototype-base-1.svg")).unwrap();
    assert!(written.file_type().is_file(), "the output is a file, not a link");
    // The output folder itself as a link.
    let linked = dir.join("linked-out");
    std::os::unix::fs::symlink(&out, &linked).unwrap();
    assert_eq!(morphcut(&["build", "--format", "svg", "--out", linked.to_str().unwrap()]).status.code(), Some(1));
    // A dangling link as plot's or tune's --out.
    for (args, name) in
        [(vec!["plot", "--out"], "plot.svg"), (vec!["tune", "--target", "barrier=40", "--out"], "tuned.toml")]
    {
        let link = dir.join(name);
        let nowhere = dir.join(format!("nowhere-{name}"));
        std::os::unix::fs::symlink(&nowhere, &link).unwrap();
        let mut args = args.clone();
        args.push(link.to_str().unwrap());
        let output = morphcut(&args);
        assert_ne!(output.status.code(), Some(0), "{args:?}: {}", stderr(&output));
        assert!(!nowhere.exists(), "{args:?} wrote through the link");
    }
}

// 3. plot decides what is its own by the manifest, not by what a file contains.
#[test]
fn issue_11_item_3_plot_replaces_only_its_own_pictures() {
    let dir = scratch("plot");
    let user_svg = write(&dir.join("mine.svg"), "<!-- written by morphcut plot -->\n<svg/> morphcut plot");
    let output = morphcut(&["plot", "--out", user_svg.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
    assert!(std::fs::read_to_string(&user_svg).unwrap().starts_with("<!-- written by morphcut plot"));
    let user_tmp = write(&dir.join("landscape.morphcut-tmp"), "user data");
    let plot = dir.join("landscape.svg");
    assert!(morphcut(&["plot", "--out", plot.to_str().unwrap()]).status.success());
    assert!(morphcut(&["plot", "--out", plot.to_str().unwrap()]).status.success(), "it replaces its own");
    assert_eq!(std::fs::read_to_string(&user_tmp).unwrap(), "user data");
    let listed: Vec<Value> = manifest(&dir)["files"].as_array().unwrap().clone();
    assert_eq!(listed.len(), 1, "only the plot is morphcut's");
    assert_eq!(listed[0]["file"], "landscape.svg");
}

// 4. Two builds into one folder at once: one waits for the other, and the folder ends whole.
#[test]
fn issue_11_item_4_concurrent_runs_leave_a_whole_folder() {
    let dir = scratch("concurrent");
    let out = dir.join("p");
    let large = concat!(env!("CARGO_MANIFEST_DIR"), "/templates/large-panels.toml");
    for round in 0..20 {
        let spawn =
            |args: &[&str]| morphcut_command(args).stdout(Stdio::null()).stderr(Stdio::piped()).spawn().unwrap();
        let first = spawn(&["build", "--out", out.to_str().unwrap()]);
        let second = spawn(&["build", large, "--out", out.to_str().unwrap()]);
        for child in [first, second] {
            let output = finish(child, &["build"]);
            assert!(output.status.success(), "round {round}: {}", stderr(&output));
        }
        assert_consistent(&out);
        let designs: Vec<String> = manifest(&out)["files"]
            .as_array()
            .unwrap()
            .iter()
            .map(|entry| entry["design"].as_str().unwrap().to_string())
            .collect();
        assert!(designs.windows(2).all(|w| w[0] == w[1]), "round {round}: one build's files, not a mix");
    }
}

// 5. All or nothing: a rename that fails midway leaves the folder as it was; duplicate formats
// are a usage error; and nothing a failed run staged is left to block the next one.
#[test]
fn issue_11_item_5_a_failed_build_leaves_the_folder_as_it_was() {
    let dir = scratch("all-or-nothing");
    let output = morphcut(&["build", "--format", "svg,svg", "--out", dir.join("twice").to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(2), "{}", stderr(&output));
    assert!(stderr(&output).contains("--format lists svg twice"), "named as it was given: {}", stderr(&output));
    assert!(!dir.join("twice").exists());

    let out = dir.join("out");
    assert!(morphcut(&["build", "--format", "svg,dxf", "--out", out.to_str().unwrap()]).status.success());
    let before = listing(&out);
    let pinned = out.join("prototype-cover-1.svg");
    let immutable = Command::new("chattr").arg("+i").arg(&pinned).status().is_ok_and(|s| s.success());
    if !immutable {
        eprintln!("skipping the immutable-file case: chattr +i is not allowed here (it needs root and ext4 or xfs)");
        return;
    }
    let design = design(&dir, "prototype", "[strings]\nrest_length = 21.0\n");
    let failed = morphcut(&["build", design.to_str().unwrap(), "--format", "svg,dxf", "--out", out.to_str().unwrap()]);
    let after = listing(&out);
    Command::new("chattr").arg("-i").arg(&pinned).status().unwrap();
    assert_eq!(failed.status.code(), Some(1), "{}", stderr(&failed));
    assert_eq!(after, before, "the folder is as it was, temporaries removed");
    let again = morphcut(&["build", design.to_str().unwrap(), "--format", "svg,dxf", "--out", out.to_str().unwrap()]);
    assert!(again.status.success(), "the next build is not blocked: {}", stderr(&again));
    assert_consistent(&out);
}

// 5 (disk full). A full disk stops the build with the folder as it was.
#[test]
fn issue_11_item_5_a_full_disk_leaves_the_folder_as_it_was() {
    let dir = scratch("disk-full");
    let mounted = Command::new("mount")
        .args(["-t", "tmpfs", "-o", "size=512k", "tmpfs"])
        .arg(&dir)
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if !mounted {
        eprintln!("skipping: mounting a 512 kB tmpfs is not allowed here (it needs root)");
        return;
    }
    let out = dir.join("out");
    let first = morphcut(&["build", "--out", out.to_str().unwrap()]);
    let before = listing(&out);
    let second_design = design(&dir.join("."), "prototype", "[strings]\nrest_length = 21.0\n");
    let second = morphcut(&["build", second_design.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let after = listing(&out);
    let tiny = dir.join("tiny");
    let third = morphcut(&["build", "--out", tiny.to_str().unwrap()]);
    Command::new("umount").arg(&dir).status().unwrap();
    assert!(first.status.success(), "the first build fits: {}", stderr(&first));
    assert_eq!(second.status.code(), Some(1), "the second build cannot stage: {}", stderr(&second));
    assert!(stderr(&second).contains("No space left"), "{}", stderr(&second));
    assert_eq!(after, before, "the first build is intact, nothing staged is left");
    assert_eq!(third.status.code(), Some(1));
}

// 6. A design's name is one plain file name.
#[test]
fn issue_11_item_6_names_cannot_leave_the_output_folder() {
    let dir = scratch("names");
    let long = "n".repeat(250);
    for (file, text) in [
        ("dotdot.toml", format!("name = \"..\"\n{PATTERN}")),
        ("dot.toml", format!("name = \".\"\n{PATTERN}")),
        ("slash.toml", format!("name = \"a/b\"\n{PATTERN}")),
        ("long.toml", format!("name = \"{long}\"\n{PATTERN}")),
        ("...toml", PATTERN.to_string()),
    ] {
        let path = write(&dir.join(file), &text);
        let before = listing(&dir);
        let output = morphcut_in(&dir, &["build", path.to_str().unwrap()]);
        assert_eq!(output.status.code(), Some(2), "{file}: {}", stderr(&output));
        assert!(stderr(&output).contains("name = "), "{file} names the field: {}", stderr(&output));
        assert_eq!(listing(&dir), before, "{file}: nothing written in the working folder");
        assert!(!dir.join("morphcut-out").exists(), "{file}: no output folder");
    }
}

// 7. Designs that used to spin forever now end, with an error naming the field.
#[test]
fn issue_11_item_7_every_command_ends() {
    let dir = scratch("ends");
    for (name, extra, field) in [
        ("ogden", "[strings]\nogden = [100.0, 2.0]\nrest_length = 0.001\n", "strings.ogden"),
        ("tiny_a", "", "pattern.a"),
    ] {
        let path = if name == "tiny_a" {
            write(&dir.join("tiny_a.toml"), &PATTERN.replace("a = 25", "a = 1e-307"))
        } else {
            design(&dir, name, extra)
        };
        for command in ["check", "plot", "build"] {
            let output = morphcut_in(&dir, &[command, path.to_str().unwrap()]);
            assert_eq!(output.status.code(), Some(2), "{name} {command}: {}", stderr(&output));
            assert!(stderr(&output).contains(field), "{name} {command}: {}", stderr(&output));
        }
    }
}

// 8. Only regular files are read, and only so much of them.
#[test]
fn issue_11_item_8_fifos_and_devices_are_refused_without_blocking() {
    let dir = scratch("fifo");
    let fifo = dir.join("design.toml");
    mkfifo(&fifo);
    for args in
        [vec!["check", fifo.to_str().unwrap()], vec!["check", "/dev/zero"], vec!["simulate", fifo.to_str().unwrap()]]
    {
        let output = morphcut(&args);
        assert_eq!(output.status.code(), Some(1), "{args:?}: {}", stderr(&output));
        assert!(stderr(&output).contains("not a regular file"), "{args:?}: {}", stderr(&output));
    }
    // A FIFO as the manifest, or at an old temporary name, in the output folder.
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    mkfifo(&out.join(".prototype-base-1.svg.morphcut-tmp"));
    assert!(morphcut(&["build", "--format", "svg", "--out", out.to_str().unwrap()]).status.success());
    std::fs::remove_file(out.join("manifest.json")).unwrap();
    mkfifo(&out.join("manifest.json"));
    let output = morphcut(&["build", "--format", "svg", "--out", out.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
    assert!(stderr(&output).contains("not a morphcut manifest"), "{}", stderr(&output));
}

// 9. A sweep grid is capped before anything is allocated.
#[test]
fn issue_11_item_9_huge_sweeps_are_usage_errors() {
    let dir = scratch("sweep-cap");
    for axis in ["strings.modulus=1:2:1000000000", "strings.modulus=1:2:18446744073709551615", "strings.modulus=1:2:-3"]
    {
        let output = morphcut(&["sweep", "--vary", axis, "--out", dir.join("out").to_str().unwrap()]);
        assert_eq!(output.status.code(), Some(2), "{axis}: {}", stderr(&output));
        assert!(stderr(&output).contains("10000"), "{axis} says the cap: {}", stderr(&output));
    }
    let grid = morphcut(&["sweep", "--vary", "strings.modulus=1:2:1000", "--vary", "strings.area=1:2:1000"]);
    assert_eq!(grid.status.code(), Some(2), "{}", stderr(&grid));
    assert!(stderr(&grid).contains("250000"), "{}", stderr(&grid));
    assert!(!dir.join("out").exists());
}

// 10. A closed or full standard stream does not change the exit code or panic.
#[test]
fn issue_11_item_10_closed_and_full_streams() {
    let full = || std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
    let missing = morphcut_command(&["check", "missing.toml"]).stderr(full()).status().unwrap();
    assert_eq!(missing.code(), Some(1));
    let check = morphcut_command(&["check"]).stdout(full()).stderr(Stdio::null()).status().unwrap();
    assert_eq!(check.code(), Some(0));
    // `morphcut check | head -1`: the reader goes away before morphcut writes.
    let mut child = morphcut_command(&["check"]).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    drop(child.stdout.take());
    let output = finish(child, &["check"]);
    assert_eq!(output.status.code(), Some(0));
    assert!(output.stderr.is_empty(), "quiet on a broken pipe: {}", stderr(&output));
}

// 11. What a scene or a file can ask for is bounded.
#[test]
fn issue_11_item_11_scenes_and_files_are_bounded() {
    let dir = scratch("bounded");
    let frames: Vec<String> = (0..=100_000).map(|k| k.to_string()).collect();
    let scene = design(
        &dir,
        "frames",
        &format!("[simulation]\neffects = [\"fold_hinges\"]\nincrements = 100000\nframes = [{}]\n", frames.join(",")),
    );
    let output = morphcut(&["simulate", scene.to_str().unwrap(), "--out", dir.join("out").to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(2), "{}", stderr(&output));
    assert!(stderr(&output).contains("simulation.increments") && stderr(&output).contains("simulation.frames"));
    let big = dir.join("big.toml");
    let mut file = std::fs::File::create(&big).unwrap();
    file.write_all(PATTERN.as_bytes()).unwrap();
    for k in 0..1_500_000 {
        writeln!(file, "# padding {k}").unwrap();
    }
    drop(file);
    let output = morphcut(&["check", big.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
    assert!(stderr(&output).contains("larger than"), "{}", stderr(&output));
}

// 12. tune answers only with a verified, bistable solution.
#[test]
fn issue_11_item_12_tune_never_reports_the_bistability_cliff() {
    let dir = scratch("tune");
    for args in
        [vec!["tune", "--target", "barrier=1"], vec!["tune", "--target", "barrier=5", "--adjust", "strings.modulus"]]
    {
        let out = dir.join(format!("{}.toml", args.len()));
        let mut with_out = args.clone();
        with_out.extend(["--out", out.to_str().unwrap()]);
        let output = morphcut(&with_out);
        if output.status.code() == Some(0) {
            // A solution must be what check then reports.
            let json: Value =
                serde_json::from_slice(&morphcut(&["check", "--json", out.to_str().unwrap()]).stdout).unwrap();
            let target: f64 = args[2].split('=').nth(1).unwrap().parse().unwrap();
            let forward = json["barrier"]["forward"].as_f64().expect("bistable");
            assert!((forward - target).abs() <= 1e-6 * target, "{args:?}: {forward}");
        } else {
            assert_eq!(output.status.code(), Some(3), "{args:?}: {}", stderr(&output));
            assert!(!out.exists(), "{args:?}: nothing written");
        }
    }
    // The barrier drops from about 4 N*mm to nothing at the longest band that snaps: 1 is out of reach.
    assert_eq!(morphcut(&["tune", "--target", "barrier=1"]).status.code(), Some(3));
}

// 13. Covers that collide before the reverted state make the cell not bistable as built.
#[test]
fn issue_11_item_13_colliding_covers_are_not_bistable() {
    let dir = scratch("covers");
    let thick = design(&dir, "thick", "[fabrication]\ncover_thickness = 1.0\n");
    let check = morphcut(&["check", thick.to_str().unwrap()]);
    assert_eq!(check.status.code(), Some(3), "{}", stderr(&check));
    assert!(
        String::from_utf8_lossy(&check.stdout).contains("as built the cell does NOT snap"),
        "{}",
        String::from_utf8_lossy(&check.stdout)
    );
    let out = dir.join("out");
    assert_eq!(morphcut(&["build", thick.to_str().unwrap(), "--out", out.to_str().unwrap()]).status.code(), Some(3));
    assert!(!out.exists(), "build refuses it");
    assert!(morphcut(&["build", thick.to_str().unwrap(), "--out", out.to_str().unwrap(), "--force"]).status.success());
    // As a sheet, whose build sets the covers back from the creases instead, check says so
    // rather than that build refuses it, and build writes it.
    let sheet =
        design(&dir, "thick-sheet", "[fabrication]\ncover_thickness = 1.0\n[tessellation]\nrows = 2\ncolumns = 2\n");
    let check = morphcut(&["check", sheet.to_str().unwrap()]);
    let said = String::from_utf8_lossy(&check.stdout);
    assert_eq!(check.status.code(), Some(3), "the exit code stays the cell's verdict: {said}");
    assert!(said.contains("one cell as built alone does NOT snap") && !said.contains("will refuse"), "{said}");
    let out = dir.join("sheet-out");
    let build = morphcut(&["build", sheet.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(build.status.success(), "{}", stderr(&build));
    assert!(String::from_utf8_lossy(&build.stdout).contains("to keep min_clearance"), "the covers set back");
    let absurd = design(&dir, "absurd", "[fabrication]\ncover_thickness = 1e100\n");
    let output = morphcut(&["check", absurd.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(2));
    assert!(stderr(&output).contains("fabrication.cover_thickness"), "{}", stderr(&output));
}

// 14. Fabrication keys that would write impossible geometry are refused, naming the key.
#[test]
fn issue_11_item_14_impossible_geometry_is_refused() {
    let dir = scratch("geometry");
    for (name, extra, field) in [
        ("kerf2", "kerf = 2.0", "fabrication.kerf"),
        ("kerf12", "kerf = 1.2", "fabrication.kerf"),
        ("kerf10", "kerf = 10", "fabrication.kerf"),
        ("hinge30", "hinge_width = 30", "fabrication.hinge_width"),
        ("hinge_end0", "hinge_end_clearance = 0", "fabrication.hinge_end_clearance = 0 mm"),
        ("hinge_end30", "hinge_end_clearance = 30", "fabrication.hinge_end_clearance = 30 mm: at both ends"),
        (
            "sheet_hinge_end30",
            "hinge_end_clearance = 30\n[tessellation]\nrows = 2\ncolumns = 2",
            "fabrication.hinge_end_clearance = 30 mm: at both ends leaves no hinge band",
        ),
        ("hinge_long", "hinge_length = 100", "fabrication.hinge_length = 100 mm: is longer than the shortest crease"),
        ("cover_tiny", "cover_scale = 1e-300", "fabrication.cover_scale"),
        ("sheet_huge", "sheet = [1e300, 1e300]", "fabrication.sheet"),
        ("seams_negative", "seams_per_sheet = -1", "fabrication.seams_per_sheet"),
        ("seams_nan", "seams_per_sheet = nan", "fabrication.seams_per_sheet"),
        ("seams_huge", "seams_per_sheet = 1e9", "fabrication.seams_per_sheet"),
    ] {
        let path = design(&dir, name, &format!("[fabrication]\n{extra}\n"));
        let out = dir.join(format!("{name}-out"));
        let output = morphcut(&["build", path.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        assert_eq!(output.status.code(), Some(2), "{name}: {}", stderr(&output));
        assert!(stderr(&output).contains(field), "{name}: {}", stderr(&output));
        assert!(!out.exists(), "{name}: nothing written");
    }
    // What is accepted is drawable: every SVG number finite.
    let out = dir.join("kerf-ok");
    let path = design(&dir, "kerf_ok", "[fabrication]\nkerf = 0.5\n");
    assert!(
        morphcut(&["build", path.to_str().unwrap(), "--format", "svg", "--out", out.to_str().unwrap()])
            .status
            .success()
    );
    for (name, bytes) in listing(&out).into_iter().filter(|(name, _)| name.ends_with(".svg")) {
        let text = String::from_utf8(bytes).unwrap();
        assert!(!text.contains("NaN") && !text.contains("inf") && !text.contains("r=\"-"), "{name}");
    }
}

// 15. Every key has a physical range, and nothing non-finite is called an answer.
#[test]
fn issue_11_item_15_absurd_magnitudes_are_refused() {
    let dir = scratch("magnitudes");
    for (name, text, field) in [
        ("huge_a", PATTERN.replace("a = 25", "a = 1e307"), "pattern.a"),
        ("huge_area", format!("{PATTERN}[strings]\narea = 1e307\n"), "strings.area"),
        ("soft_panels", format!("{PATTERN}[hinges]\npanel_modulus = 1e-250\n"), "hinges.panel_modulus"),
    ] {
        let path = write(&dir.join(format!("{name}.toml")), &text);
        let out = dir.join("out");
        for args in [
            vec!["check", path.to_str().unwrap()],
            vec!["build", path.to_str().unwrap(), "--out", out.to_str().unwrap()],
        ] {
            let output = morphcut_in(&dir, &args);
            let command = args[0];
            assert_eq!(output.status.code(), Some(2), "{name} {command}: {}", stderr(&output));
            assert!(stderr(&output).contains(field), "{name} {command}: {}", stderr(&output));
        }
    }
    assert!(!dir.join("out").exists());
}

// 16. sweep refuses what makes no sense, as usage errors.
#[test]
fn issue_11_item_16_sweep_refuses_nonsense() {
    let dir = scratch("sweep-nonsense");
    let out = dir.join("out");
    for args in [
        vec!["--vary", "strings.modulus=1:5:4", "--vary", "strings.modulus=1:5:4"],
        vec!["--vary", "strings.modulus=5:5:10"],
        vec!["--vary", "name=1:5:4"],
        vec!["--vary", "strings.modulos=1:5:4"],
        vec!["--vary", "pattern=1:5:4"],
    ] {
        let mut full = vec!["sweep"];
        full.extend(&args);
        full.extend(["--out", out.to_str().unwrap()]);
        let output = morphcut(&full);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {}", stderr(&output));
        assert!(!out.exists(), "{args:?}");
    }
    // A key the design file omits is marked at its default, not at NaN.
    let output = morphcut(&["sweep", "--vary", "fabrication.kerf=0:0.4:5", "--out", out.to_str().unwrap()]);
    assert!(output.status.success(), "{}", stderr(&output));
    let map = std::fs::read_to_string(out.join("phase-map.svg")).unwrap();
    assert!(!map.contains("NaN") && !map.contains("inf"), "finite phase map");
    assert!(map.contains("<circle"), "the design's kerf 0 is on the map");
}

// 17. Two builds give the same bytes whatever the time zone.
#[test]
fn issue_11_item_17_dxf_bytes_do_not_depend_on_the_time_zone() {
    let zones = Path::new("/usr/share/zoneinfo/Australia/Sydney").exists();
    if !zones {
        assert!(std::env::var_os("CI").is_none(), "the time-zone database (tzdata) is required when CI is set");
        eprintln!("skipping: no time-zone database");
        return;
    }
    let dir = scratch("time-zone");
    let files: Vec<Vec<u8>> = ["UTC", "Australia/Sydney", "America/St_Johns", "Asia/Kathmandu"]
        .iter()
        .enumerate()
        .map(|(k, zone)| {
            let out = dir.join(format!("zone-{k}"));
            let output = morphcut_command(&["build", "--format", "dxf", "--out", out.to_str().unwrap()])
                .env("TZ", zone)
                .output()
                .unwrap();
            assert!(output.status.success());
            std::fs::read(out.join("prototype-base-1.dxf")).unwrap()
        })
        .collect();
    assert!(files.windows(2).all(|pair| pair[0] == pair[1]));
    let text = String::from_utf8_lossy(&files[0]);
    let lines: Vec<&str> = text.lines().map(str::trim).collect();
    let at = lines.iter().position(|line| *line == "$TDCREATE").expect("a creation date");
    assert_eq!(lines[at + 2], "2451545.0", "the pinned date");
}
