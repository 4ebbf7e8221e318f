//! What accuracy costs in time: every method and setting of the analysis, measured against a
//! 128-bit reference on the same designs. Writes `docs/accuracy.md` and `docs/accuracy.svg`.
//!
//! Run with `cargo run --release --example accuracy` (about a minute).

mod hp;
mod reference;

use hp::Hp;
use morphcut::design::Design;
use morphcut::mechanics::{AnalysisSettings, EnergyModel, StringSet, analyze, is_bistable, programmability_limits};
use reference::{Reference, limit};
use std::fmt::Write as _;
use std::time::{Duration, Instant};

/// Every reported number of one analysis, in a fixed order.
#[derive(Clone, Debug)]
struct Numbers {
    /// (L, W, energy) of the two stable states.
    states: Vec<[f64; 3]>,
    /// L, W, energy, forward, reverse of the barrier.
    barrier: [f64; 5],
    /// (L, value) of the force minimum and maximum.
    forces: [[f64; 2]; 2],
    /// Longest rest length and softest modulus that still snap.
    limits: [f64; 2],
}

/// Largest relative error per group: stable states, barrier, forces, limits. Energies are
/// relative to the barrier's height, since the rest state's energy is zero.
fn errors(got: &Numbers, want: &Numbers) -> [f64; 4] {
    let scale = want.barrier[3].abs();
    // A method that misses a number (NaN) is infinitely wrong.
    let rel = |g: f64, w: f64, s: f64| {
        let e = (g - w).abs() / s.max(w.abs());
        if e.is_nan() { f64::INFINITY } else { e }
    };
    let states = got
        .states
        .iter()
        .zip(&want.states)
        .flat_map(|(g, w)| [rel(g[0], w[0], 0.0), rel(g[1], w[1], 0.0), rel(g[2], w[2], scale)]);
    let barrier = (0..5).map(|k| rel(got.barrier[k], want.barrier[k], if k >= 2 { scale } else { 0.0 }));
    let forces = (0..2)
        .flat_map(|k| [rel(got.forces[k][0], want.forces[k][0], 0.0), rel(got.forces[k][1], want.forces[k][1], 0.0)]);
    let limits = (0..2).map(|k| rel(got.limits[k], want.limits[k], 0.0));
    let max = |it: &mut dyn Iterator<Item = f64>| it.fold(0.0, f64::max);
    let count_mismatch = if got.states.len() != want.states.len() { f64::INFINITY } else { 0.0 };
    [
        max(&mut states.into_iter()).max(count_mismatch),
        max(&mut barrier.into_iter()),
        max(&mut forces.into_iter()),
        max(&mut limits.into_iter()),
    ]
}

/// The library's analysis with `settings`.
fn refined(model: &EnergyModel, settings: &AnalysisSettings) -> Numbers {
    let stability = analyze(model, settings);
    let limits = programmability_limits(model, settings);
    let barrier = stability.barrier.as_ref().expect("bistable designs");
    Numbers {
        states: stability.stable_states.iter().map(|s| [s.point.length, s.point.width, s.energy]).collect(),
        barrier: [
            barrier.top.point.length,
            barrier.top.point.width,
            barrier.top.energy,
            barrier.forward,
            barrier.reverse,
        ],
        forces: [
            [stability.force_min.length, stability.force_min.value],
            [stability.force_max.length, stability.force_max.value],
        ],
        limits: [limits.max_rest_length.unwrap_or(f64::NAN), limits.min_modulus.unwrap_or(f64::NAN)],
    }
}

/// Grid sampling alone: extremes read off `n` evenly spaced samples, limits bisected on the
/// sampled verdict.
fn grid_only(model: &EnergyModel, n: usize) -> Numbers {
    let (lo, hi) = model.cell().path_bounds();
    let sample = |m: &EnergyModel| -> Vec<morphcut::mechanics::EnergyPoint> {
        (0..n).map(|k| m.at(lo + (hi - lo) * (k as f64 + 0.5) / n as f64)).collect()
    };
    let minima = |points: &[morphcut::mechanics::EnergyPoint]| -> Vec<usize> {
        let mut found: Vec<usize> = (1..points.len() - 1)
            .filter(|&k| points[k].energy < points[k - 1].energy && points[k].energy <= points[k + 1].energy)
            .collect();
        found.reverse();
        found
    };
    let points = sample(model);
    let mins = minima(&points);
    if mins.len() < 2 {
        // Too coarse to see the reverted well: the method reports a monostable cell.
        return Numbers {
            states: Vec::new(),
            barrier: [f64::NAN; 5],
            forces: [[f64::NAN; 2]; 2],
            limits: [f64::NAN; 2],
        };
    }
    let (expanded, reverted) = (mins[0], mins.get(1).copied().unwrap_or(mins[0]));
    let top = (reverted..=expanded).max_by(|&i, &j| points[i].energy.total_cmp(&points[j].energy)).unwrap();
    let force_at = |pick: &dyn Fn(f64, f64) -> bool| {
        let mut best = reverted;
        for k in reverted..=expanded {
            if pick(points[k].force, points[best].force) {
                best = k;
            }
        }
        [points[best].point.length, points[best].force]
    };
    let strings = model.strings();
    let bistable = |variant: StringSet| minima(&sample(&model.with_strings(variant))).len() >= 2;
    let bisect = |mut good: f64, mut bad: f64, f: &dyn Fn(f64) -> bool| {
        while (bad - good).abs() > 1e-15 * good.abs() {
            let mid = 0.5 * (good + bad);
            if f(mid) { good = mid } else { bad = mid }
        }
        good
    };
    let w1 = 2.0 * model.cell().c() * model.cell().beta().sin();
    let max_rest = bisect(strings.rest_length, w1, &|w| bistable(StringSet { rest_length: w, ..strings.clone() }));
    let min_modulus = bisect(strings.law.modulus, 0.0, &|e| {
        let mut variant = strings.clone();
        variant.law.modulus = e;
        bistable(variant)
    });
    let state = |k: usize| [points[k].point.length, points[k].point.width, points[k].energy];
    Numbers {
        states: mins.iter().map(|&k| state(k)).collect(),
        barrier: [
            points[top].point.length,
            points[top].point.width,
            points[top].energy,
            points[top].energy - points[expanded].energy,
            points[top].energy - points[reverted].energy,
        ],
        forces: [force_at(&|a, b| a < b), force_at(&|a, b| a > b)],
        limits: [max_rest, min_modulus],
    }
}

/// The 128-bit reference numbers of `design`, from brackets given by the f64 exact analysis.
fn reference_numbers(design: &Design) -> Numbers {
    let model = EnergyModel::of(design);
    let exact = AnalysisSettings::EXACT;
    let stability = analyze(&model, &exact);
    let strings = model.strings();
    let hp = Reference::new(design, strings.rest_length, strings.law.modulus);
    let state = |s: &Hp, reference: &Reference| {
        let st = reference.state(s);
        [st.length.to_f64(), st.width.to_f64(), reference.energy(s).to_f64()]
    };
    let states: Vec<[f64; 3]> = stability.stable_states.iter().map(|p| state(&hp.root(p.point.s), &hp)).collect();
    let (expanded_energy, reverted_energy) = (states[0][2], states[1][2]);
    let barrier_s = hp.root(stability.barrier.as_ref().unwrap().top.point.s);
    let top = state(&barrier_s, &hp);
    let window = (stability.stable_states[1].point.s, stability.stable_states[0].point.s);
    let force = |guess: f64, sign: f64| {
        let (lo, hi) = ((guess - 1e-5).max(window.0), (guess + 1e-5).min(window.1));
        let s = hp.extreme(|s| hp.force(s), lo, hi, sign);
        [hp.state(&s).length.to_f64(), hp.force(&s).to_f64()]
    };
    let forces = [force(stability.force_min.s, 1.0), force(stability.force_max.s, -1.0)];
    // Limits: where the reverted well's bump in dU/ds touches zero.
    let limits = programmability_limits(&model, &exact);
    let bump_region = |variant: &EnergyModel| {
        let near = analyze(variant, &exact);
        let (r, b) = (near.stable_states[1].point.s, near.barrier.as_ref().unwrap().top.point.s);
        (r - 0.5 * (b - r), b)
    };
    let w_star = limits.max_rest_length.unwrap();
    let region = bump_region(&model.with_strings(StringSet { rest_length: w_star * (1.0 - 1e-7), ..strings.clone() }));
    let max_rest =
        limit(|w| hp.with_rest_length(w).bump(region.0, region.1), w_star * (1.0 - 1e-6), w_star * (1.0 + 1e-6))
            .to_f64();
    let e_star = limits.min_modulus.unwrap();
    let mut softer = strings.clone();
    softer.law.modulus = e_star * (1.0 + 1e-7);
    let region = bump_region(&model.with_strings(softer));
    let min_modulus =
        limit(|e| hp.with_modulus(e).bump(region.0, region.1), e_star * (1.0 + 1e-6), e_star * (1.0 - 1e-6)).to_f64();
    Numbers {
        states,
        barrier: [top[0], top[1], top[2], top[2] - expanded_energy, top[2] - reverted_energy],
        forces,
        limits: [max_rest, min_modulus],
    }
}

/// Median wall time of `f` over repeated runs totalling at least 0.3 s.
fn time(mut f: impl FnMut()) -> Duration {
    let mut runs = Vec::new();
    let start = Instant::now();
    while start.elapsed() < Duration::from_millis(300) || runs.len() < 3 {
        let t = Instant::now();
        f();
        runs.push(t.elapsed());
    }
    runs.sort();
    runs[runs.len() / 2]
}

fn designs() -> Vec<(&'static str, Design)> {
    let pattern = |alpha: f64, beta: f64, a: f64, c: f64, psi: f64, strings: &str| {
        Design::from_toml(
            &format!(
                "[pattern]\nalpha = {alpha}\nbeta = {beta}\na = {a}\nc = {c}\nrest_psi = {psi}\n[strings]\n{strings}\n"
            ),
            "d",
        )
        .unwrap()
    };
    let prototype = Design::default_design();
    let w0 = EnergyModel::of(&prototype).strings().rest_length;
    let critical =
        programmability_limits(&EnergyModel::of(&prototype), &AnalysisSettings::EXACT).max_rest_length.unwrap();
    vec![
        ("prototype", prototype),
        (
            "skewed, pre-tensioned",
            pattern(
                75.0,
                30.0,
                10.0,
                40.0,
                20.0,
                &format!("rest_length = {}", 0.95 * 2.0 * 40.0 * 10f64.to_radians().sin()),
            ),
        ),
        (
            "near-critical band",
            pattern(60.0, 45.0, 25.0, 20.0, 60.0, &format!("rest_length = {}", w0 + 0.98 * (critical - w0))),
        ),
    ]
}

struct Row {
    method: String,
    setting: String,
    errors: [f64; 4],
    analysis: Duration,
    check: Duration,
}

fn main() {
    let cases: Vec<(&str, Design, Numbers)> = designs()
        .into_iter()
        .map(|(name, design)| {
            eprintln!("128-bit reference: {name}");
            let numbers = reference_numbers(&design);
            (name, design, numbers)
        })
        .collect();
    let mut rows: Vec<Row> = Vec::new();
    let mut measure =
        |method: &str, setting: String, run: &dyn Fn(&EnergyModel) -> Numbers, analysis_only: &dyn Fn(&EnergyModel)| {
            let mut worst = [0.0f64; 4];
            let (mut analysis, mut check) = (Duration::ZERO, Duration::ZERO);
            for (_, design, want) in &cases {
                let model = EnergyModel::of(design);
                let got = run(&model);
                for (w, e) in worst.iter_mut().zip(errors(&got, want)) {
                    *w = w.max(e);
                }
                analysis += time(|| analysis_only(&model));
                check += time(|| {
                    run(&model);
                });
            }
            let n = cases.len() as u32;
            eprintln!("{method} {setting}: {worst:?}");
            rows.push(Row { method: method.into(), setting, errors: worst, analysis: analysis / n, check: check / n });
        };
    for n in [50, 100, 1_000, 10_000, 100_000] {
        measure("grid sampling alone", format!("N = {n}"), &|m| grid_only(m, n), &|m| {
            let (lo, hi) = m.cell().path_bounds();
            for k in 0..n {
                std::hint::black_box(m.at(lo + (hi - lo) * (k as f64 + 0.5) / n as f64));
            }
        });
    }
    let preset = |settings: &AnalysisSettings| match *settings {
        s if s == AnalysisSettings::FAST => " (`--accuracy fast`)",
        s if s == AnalysisSettings::DEFAULT => " (`--accuracy default`)",
        s if s == AnalysisSettings::EXACT => " (`--accuracy exact`)",
        _ => "",
    };
    for (samples, tolerance) in [
        (512, 1e-3),
        (512, 1e-6),
        (512, 1e-9),
        (512, 1e-12),
        (512, 1e-14),
        (512, 0.0),
        (128, 1e-9),
        (128, 1e-12),
        (64, 1e-12),
        (4096, 0.0),
    ] {
        let settings = AnalysisSettings { samples, tolerance };
        measure(
            "grid + bracketed refinement",
            format!("N = {samples}, tol = {tolerance:e}{}", preset(&settings)),
            &|m| refined(m, &settings),
            &|m| {
                std::hint::black_box(analyze(m, &settings));
                std::hint::black_box(is_bistable(m, &settings));
            },
        );
    }
    write_report(&rows, &cases.iter().map(|c| c.0).collect::<Vec<_>>());
}

fn write_report(rows: &[Row], designs: &[&str]) {
    let mut md = String::new();
    let _ = writeln!(md, "# What accuracy costs in time\n");
    let _ = writeln!(
        md,
        "Generated by `cargo run --release --example accuracy` on this project's 2-core machine; do not edit by hand.\n\n\
         Each row is one method and setting of the rigid-model analysis, run on {} designs ({}). Errors are the largest \
         relative error of each group of reported numbers against a 128-bit reference (astro-float) that refines every \
         root, extreme and limit from the same starting brackets; energies are relative to the barrier's height, since the \
         rest state's energy is zero. Times are medians per design: *analysis* is the stability analysis alone, *check* \
         adds the two programmability limits, as `morphcut check` runs them.\n",
        designs.len(),
        designs.join(", ")
    );
    let _ = writeln!(md, "| method | setting | stable states | barrier | forces | limits | analysis | check |");
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|");
    let e = |x: f64| {
        if x == 0.0 {
            "0".to_string()
        } else if x.is_finite() {
            format!("{x:.1e}")
        } else {
            "wrong count".into()
        }
    };
    for row in rows {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {:.3} ms | {:.2} ms |",
            row.method,
            row.setting,
            e(row.errors[0]),
            e(row.errors[1]),
            e(row.errors[2]),
            e(row.errors[3]),
            row.analysis.as_secs_f64() * 1e3,
            row.check.as_secs_f64() * 1e3
        );
    }
    let _ = writeln!(md, "\n![error against time](accuracy.svg)\n");
    let _ = writeln!(
        md,
        "Reading it: a grid alone converges only like the square of its spacing, misses the reverted well when it is too \
         coarse, and pays for its samples again in every step of the limit search. Bracketed refinement reaches the \
         reference to a few ulps once its tolerance is 1e-12 or below, whatever the sampling density, so density buys \
         only robustness and the default samples 128 points. Force extremes are located as roots of dF/ds (a \
         fourth-order stencil of the analytic force), which bounds them near 4e-11; a minimiser alone stops at \
         sqrt(epsilon), about 5e-9. The presets of `--accuracy fast|default|exact` (for `check` and `build`) are marked \
         in the table; `default` keeps every reported number within 1e-9 (here 4e-11) with the stability analysis well \
         under a millisecond, and the two limits, which repeat it some fifty times each, take a few milliseconds more."
    );
    let _ = writeln!(
        md,
        "\nThe bar-and-hinge simulation's study (mesh, increments, Newton tolerance) is in \
         [simulation-accuracy.md](simulation-accuracy.md), written by `cargo run --release --example fig4`."
    );
    std::fs::create_dir_all("docs").unwrap();
    std::fs::write("docs/accuracy.md", md).unwrap();
    std::fs::write("docs/accuracy.svg", plot(rows)).unwrap();
    eprintln!("wrote docs/accuracy.md and docs/accuracy.svg");
}

/// Worst error against time per check, log-log, one marker per row.
fn plot(rows: &[Row]) -> String {
    use svg::node::element::{Circle, Line, Text};
    let (w, h, left, bottom) = (720.0, 420.0, 70.0, 50.0);
    let worst = |r: &Row| r.errors.iter().copied().fold(0.0, f64::max).clamp(1e-17, 1.0);
    let (t0, t1) = (-5.0f64, 1.0f64); // log10 seconds
    let (e0, e1) = (-17.0f64, 0.0f64);
    let x = |t: f64| left + (t.log10() - t0) / (t1 - t0) * (w - left - 20.0);
    let y = |e: f64| (h - bottom) - (e.log10() - e0) / (e1 - e0) * (h - bottom - 20.0);
    let mut doc = svg::Document::new()
        .set("width", w)
        .set("height", h)
        .set("viewBox", (0, 0, w, h))
        .set("font-family", "sans-serif")
        .set("font-size", 12);
    doc = doc.add(
        Line::new()
            .set("x1", left)
            .set("y1", h - bottom)
            .set("x2", w - 20.0)
            .set("y2", h - bottom)
            .set("stroke", "black"),
    );
    doc =
        doc.add(Line::new().set("x1", left).set("y1", 20).set("x2", left).set("y2", h - bottom).set("stroke", "black"));
    for p in (t0 as i32)..=(t1 as i32) {
        let px = x(10f64.powi(p));
        doc = doc
            .add(Text::new(format!("1e{p} s")).set("x", px).set("y", h - bottom + 18.0).set("text-anchor", "middle"));
    }
    for p in ((e0 as i32)..=(e1 as i32)).step_by(3) {
        let py = y(10f64.powi(p));
        doc = doc.add(Text::new(format!("1e{p}")).set("x", left - 8.0).set("y", py + 4.0).set("text-anchor", "end"));
    }
    doc = doc.add(
        Text::new("time per check (analysis + limits)")
            .set("x", 0.5 * (left + w))
            .set("y", h - 10.0)
            .set("text-anchor", "middle"),
    );
    doc = doc.add(
        Text::new("worst relative error")
            .set("x", 14)
            .set("y", 0.5 * h)
            .set("transform", format!("rotate(-90 14 {})", 0.5 * h))
            .set("text-anchor", "middle"),
    );
    for row in rows {
        let color = if row.method.starts_with("grid sampling") { "#d62728" } else { "#1f77b4" };
        let (cx, cy) = (x(row.check.as_secs_f64()), y(worst(row)));
        doc = doc.add(Circle::new().set("cx", cx).set("cy", cy).set("r", 4).set("fill", color));
        doc = doc.add(
            Text::new(row.setting.clone()).set("x", cx + 6.0).set("y", cy - 4.0).set("font-size", 9).set("fill", color),
        );
    }
    doc = doc.add(
        Text::new("red: grid alone; blue: grid + bracketed refinement")
            .set("x", left + 10.0)
            .set("y", h - bottom - 10.0)
            .set("font-size", 11),
    );
    doc.to_string()
}
