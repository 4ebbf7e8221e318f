//! Do snaps in time run to the end on designs nobody chose?
//!
//! `cargo run --release --example snap_scan` draws random cells and dynamics scenes from a fixed
//! seed (sector angles, lengths, rest angle, bands, K_b/K_f, time step, duration and mass
//! damping), runs each one's force-controlled loading and snap as `morphcut simulate` does, and
//! writes `docs/snap-scan.md`. The table counts the scenes whose integration stopped early, and
//! gives the worst energy balance over the snaps, in N·mm and over each one's peak kinetic
//! energy. Designs the file check refuses, and loadings with no limit point to release the cell
//! from, are counted and skipped.

use morphcut::design::{Design, SimulationTable};
use morphcut::simulation::{SimulationSpec, simulate, unwatched};
use std::fmt::Write as _;
use std::time::Instant;

/// Scenes drawn.
const SCENES: usize = 120;
/// The generator's seed: the same scenes on every run.
const SEED: u64 = 0x5eed_2026_1225;

/// A xorshift64* generator: enough to draw scenes, and no dependency.
struct Draw(u64);

impl Draw {
    /// A uniform number in [0, 1).
    fn unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }

    fn between(&mut self, low: f64, high: f64) -> f64 {
        low + (high - low) * self.unit()
    }

    fn one_of(&mut self, choices: &[f64]) -> f64 {
        choices[((self.unit() * choices.len() as f64) as usize).min(choices.len() - 1)]
    }
}

/// One random design and scene, as TOML texts.
fn scene(draw: &mut Draw) -> (String, String) {
    let alpha = draw.between(50.0, 75.0);
    let beta = draw.between(30.0, alpha - 5.0);
    let (a, c) = (draw.between(15.0, 35.0), draw.between(12.0, 30.0));
    let rest_psi = draw.between(30.0, 2.0 * beta - 10.0);
    let (modulus, area) = (draw.between(4.0, 30.0), draw.between(1.0, 6.0));
    let design = format!(
        "[pattern]\nalpha = {alpha:.4}\nbeta = {beta:.4}\na = {a:.4}\nc = {c:.4}\nrest_psi = {rest_psi:.4}\n\
         [strings]\nmodulus = {modulus:.4}\narea = {area:.4}\n"
    );
    let ratio = draw.one_of(&[1.0, 10.0, 100.0, 1000.0]);
    let time_step = draw.between(1e-5, 5e-5);
    let duration = draw.one_of(&[0.02, 0.05]);
    let damping = draw.one_of(&[0.0, 0.0, 50.0, 300.0]);
    let keys = format!(
        "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\"]\n\
         bending_ratio = {ratio}\nloading = \"force\"\n[dynamics]\nduration = {duration}\n\
         time_step = {time_step:.4e}\nmass_damping = {damping}\n"
    );
    (design, keys)
}

fn main() {
    let mut draw = Draw(SEED);
    let (mut refused, mut lost, mut without_snap, mut snaps) = (0, 0, 0, 0);
    let mut stopped = Vec::new();
    // The worst balance over its snap's peak kinetic energy, and the worst in N·mm, each with
    // the other measure of the same snap.
    let (mut worst_relative, mut worst_absolute) = ((0.0f64, String::new()), (0.0f64, String::new()));
    let started = Instant::now();
    for n in 0..SCENES {
        let (design_text, keys) = scene(&mut draw);
        let Ok(design) = Design::from_toml(&design_text, "random") else {
            refused += 1;
            continue;
        };
        let table: SimulationTable = toml::from_str(&keys).expect("the scene's keys");
        let Ok(spec) = SimulationSpec::from_table(&table, &design) else {
            refused += 1;
            continue;
        };
        let Ok(run) = simulate(&design, &spec, &mut unwatched) else {
            lost += 1;
            continue;
        };
        let Some(snap) = run.snap.as_ref() else {
            without_snap += 1;
            continue;
        };
        snaps += 1;
        if let Some(time) = snap.stopped_at {
            stopped.push(format!("scene {n}: stopped at {:.3} ms", 1e3 * time));
        }
        assert!(snap.energy_imbalance.is_finite() && snap.peak_kinetic.is_finite(), "scene {n}");
        let peak = snap.peak_kinetic;
        if snap.energy_error() > worst_relative.0 {
            worst_relative = (snap.energy_error(), format!("scene {n}, its kinetic energy peaking at {peak:.1e} N·mm"));
        }
        if snap.energy_imbalance > worst_absolute.0 {
            worst_absolute =
                (snap.energy_imbalance, format!("scene {n}, its kinetic energy peaking at {peak:.1e} N·mm"));
        }
    }
    let seconds = started.elapsed().as_secs_f64();
    let mut out = String::new();
    writeln!(out, "# Snaps on random designs\n").unwrap();
    writeln!(
        out,
        "Written by `cargo run --release --example snap_scan`: {SCENES} random cells and dynamics scenes \
         (alpha 50 to 75°, beta 30° to alpha − 5°, a 15 to 35 mm, c 12 to 30 mm, rest_psi 30° to 2 beta − 10°, bands \
         of 4 to 30 MPa and 1 to 6 mm², K_b/K_f = 1, 10, 100 or 1000, time steps of 1e-5 to 5e-5 s, 20 or 50 ms, mass \
         damping 0, 50 or 300 1/s), each loaded under force control and released just past its first limit point as \
         `morphcut simulate` does, in {seconds:.1} s.\n"
    )
    .unwrap();
    writeln!(out, "| scenes | refused by the checks | loading lost | no snap | snaps | snaps stopped early |").unwrap();
    writeln!(out, "|---|---|---|---|---|---|").unwrap();
    writeln!(out, "| {SCENES} | {refused} | {lost} | {without_snap} | {snaps} | {} |\n", stopped.len()).unwrap();
    for line in &stopped {
        writeln!(out, "- {line}").unwrap();
    }
    writeln!(
        out,
        "The worst energy balance over the snaps: {:.1e} N·mm ({}); over its own peak kinetic energy, {:.1e} \
         ({}). A balance over a peak of a few µN·mm is the potential's round-off: a creep, not a snap.",
        worst_absolute.0, worst_absolute.1, worst_relative.0, worst_relative.1
    )
    .unwrap();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/snap-scan.md");
    std::fs::write(path, &out).expect("docs/ is writable");
    print!("{out}");
    println!("wrote {path}");
}
