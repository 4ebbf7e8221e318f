//! `check` agrees with an independent implementation of the same model to 1e-6 relative.
//!
//! The reference below shares no code with the crate's mechanics: it takes the cell length L as
//! the independent variable, gets φ from Eq. 6, the dihedrals from Eqs. 9, 11 and 12 (which
//! carry the branch of γ3 past ψmax in the sign of cos(γ3/2)), W from Eq. 13, evaluates the
//! corrected Eq. 16 with `powf`, differentiates by central differences in L, and finds extrema
//! by dense sampling and golden-section search.

use morphcut::commands::check;
use morphcut::design::Design;
use morphcut::report::CheckReport;
use std::f64::consts::PI;

/// Agreement required between the two implementations (relative), and the absolute floor for
/// values that are zero in exact arithmetic (N·mm or N).
const AGREEMENT: f64 = 1e-6;
const ZERO_FLOOR: f64 = 1e-9;
/// Finite-difference step in L (mm), with fourth-order stencils: truncation error ~h⁴, rounding
/// ~ε·U/h, both far below the agreement required.
const FD_STEP: f64 = 1e-3;
/// Samples of the dense reference grid.
const SAMPLES: usize = 4000;

#[derive(Clone, Copy)]
struct Reference {
    alpha: f64,
    beta: f64,
    a: f64,
    b: f64,
    c: f64,
    k_f: f64,
    rest_gamma: [f64; 4],
    modulus: f64,
    ogden: [f64; 2],
    area: f64,
    rest_length: f64,
    l_rest: f64,
    l_flat: f64,
    l_reverted: f64,
    l_bounds: (f64, f64),
    /// Lengths where the strings turn taut (W = W_s), where U'' jumps; NaN where there is none.
    switches: [f64; 2],
}

impl Reference {
    fn new(alpha_deg: f64, beta_deg: f64, a: f64, c: f64, rest_psi_deg: f64) -> Reference {
        let (alpha, beta) = (alpha_deg.to_radians(), beta_deg.to_radians());
        let b = a * alpha.cos() / beta.cos();
        let half = (0.5 * rest_psi_deg).to_radians();
        let phi_f = (alpha.cos() / half.cos()).acos();
        let phi_r = (beta.cos() / half.cos()).acos();
        let length = |phi: f64| (a * a + b * b - 2.0 * a * b * phi.cos()).sqrt();
        let mut reference = Reference {
            alpha,
            beta,
            a,
            b,
            c,
            k_f: 1.5 / a * 1000.0 * 0.2f64.powi(3) / (12.0 * (1.0 - 0.09)),
            rest_gamma: [0.0; 4],
            modulus: 12.0,
            ogden: [5.0, 1.0],
            area: 3.0,
            rest_length: 2.0 * c * half.sin(),
            l_rest: length(phi_f + phi_r),
            l_flat: length((alpha.cos() / beta.cos()).acos()),
            l_reverted: length(phi_f - phi_r),
            l_bounds: (length(alpha - beta), length(alpha + beta)),
            switches: [f64::NAN; 2],
        };
        reference.rest_gamma = reference.dihedrals(reference.l_rest);
        reference.with_rest_length(reference.rest_length)
    }

    fn phi(&self, length: f64) -> f64 {
        ((self.a * self.a + self.b * self.b - length * length) / (2.0 * self.a * self.b)).acos()
    }

    fn dihedrals(&self, length: f64) -> [f64; 4] {
        let (alpha, beta, phi) = (self.alpha, self.beta, self.phi(length));
        let g1 = 2.0 * ((beta.cos() - alpha.cos() * phi.cos()) / (alpha.sin() * phi.sin())).acos();
        let g2 = ((phi.cos() - alpha.cos() * beta.cos()) / (alpha.sin() * beta.sin())).acos();
        let g3 = 2.0 * ((alpha.cos() - beta.cos() * phi.cos()) / (beta.sin() * phi.sin())).acos();
        [g1, g2, g3, g2]
    }

    fn width(&self, length: f64) -> f64 {
        let g1 = self.dihedrals(length)[0];
        2.0 * self.c * self.alpha.sin() * (0.5 * g1).sin()
    }

    fn energy(&self, length: f64) -> f64 {
        let gamma = self.dihedrals(length);
        let lengths = [self.a, self.c, self.b, self.c];
        let hinges: f64 = (0..4).map(|i| 0.5 * self.k_f * lengths[i] * (gamma[i] - self.rest_gamma[i]).powi(2)).sum();
        let stretch = self.width(length) / self.rest_length;
        let [a1, a2] = self.ogden;
        let density = if stretch >= 1.0 {
            self.modulus / (a1 - a2) * ((stretch.powf(a1) - 1.0) / a1 - (stretch.powf(a2) - 1.0) / a2)
        } else {
            0.0
        };
        hinges + self.area * self.rest_length * density
    }

    fn switch_lengths(&self) -> [f64; 2] {
        let (lo, hi) = self.l_bounds;
        let f = |x: f64| self.width(x) - self.rest_length;
        [(lo + 1e-9, self.l_flat), (self.l_flat, hi - 1e-9)].map(|(mut a, mut b)| {
            if f(a) * f(b) >= 0.0 {
                return f64::NAN;
            }
            while b - a > 1e-13 * b {
                let m = 0.5 * (a + b);
                if f(a) * f(m) <= 0.0 { b = m } else { a = m }
            }
            0.5 * (a + b)
        })
    }

    /// dU/dL by a fourth-order stencil that never straddles a slack/taut switch.
    fn force(&self, length: f64) -> f64 {
        let h = FD_STEP;
        let u = |k: f64| self.energy(length + k * h);
        let near = self.switches.into_iter().find(|&x| (x - length).abs() < 4.0 * h);
        match near {
            None => (8.0 * (u(1.0) - u(-1.0)) - (u(2.0) - u(-2.0))) / (12.0 * h),
            Some(switch) => {
                let side = if length >= switch { 1.0 } else { -1.0 };
                side * (-25.0 * u(0.0) + 48.0 * u(side) - 36.0 * u(2.0 * side) + 16.0 * u(3.0 * side)
                    - 3.0 * u(4.0 * side))
                    / (12.0 * h)
            }
        }
    }

    fn grid(&self, lo: f64, hi: f64) -> Vec<f64> {
        (0..=SAMPLES).map(|i| lo + (hi - lo) * i as f64 / SAMPLES as f64).collect()
    }

    /// Local minima (sign = 1) or maxima (sign = -1) of `f` over the open L range.
    fn extrema(&self, f: impl Fn(f64) -> f64, sign: f64) -> Vec<f64> {
        let (lo, hi) = self.l_bounds;
        let margin = 1e-3 * (hi - lo);
        let xs = self.grid(lo + margin, hi - margin);
        let ys: Vec<f64> = xs.iter().map(|&x| sign * f(x)).collect();
        (1..xs.len() - 1)
            .filter(|&i| ys[i] < ys[i - 1] && ys[i] <= ys[i + 1])
            .map(|i| golden(|x| sign * f(x), xs[i - 1], xs[i + 1]))
            .collect()
    }

    /// Largest force on the reverted side of ψmax: positive exactly when a reverted well exists.
    fn reverted_bump(&self) -> f64 {
        let (lo, hi) = self.l_bounds;
        let xs = self.grid(lo + 1e-3 * (hi - lo), self.l_flat);
        let i = (0..xs.len()).max_by(|&i, &j| self.force(xs[i]).total_cmp(&self.force(xs[j]))).unwrap();
        let x = golden(|x| -self.force(x), xs[i.saturating_sub(1)], xs[(i + 1).min(xs.len() - 1)]);
        self.force(x)
    }

    fn with_rest_length(&self, rest_length: f64) -> Reference {
        let mut variant = Reference { rest_length, ..*self };
        variant.switches = variant.switch_lengths();
        variant
    }

    fn with_modulus(&self, modulus: f64) -> Reference {
        Reference { modulus, ..*self }
    }
}

fn golden(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    while hi - lo > 1e-11 * hi.abs() {
        let (x1, x2) = (hi - ratio * (hi - lo), lo + ratio * (hi - lo));
        if f(x1) < f(x2) { hi = x2 } else { lo = x1 }
    }
    0.5 * (lo + hi)
}

/// Bisection for the root of a function that is positive at `good` and not at `bad`.
fn bisect(f: impl Fn(f64) -> f64, mut good: f64, mut bad: f64) -> f64 {
    while (bad - good).abs() > 1e-10 * good.abs() {
        let mid = 0.5 * (good + bad);
        if f(mid) > 0.0 { good = mid } else { bad = mid }
    }
    0.5 * (good + bad)
}

fn assert_agrees(what: &str, ours: f64, reference: f64) {
    let tolerance = AGREEMENT * reference.abs() + ZERO_FLOOR;
    assert!((ours - reference).abs() <= tolerance, "{what}: morphcut {ours}, reference {reference}");
}

fn compare(toml: &str, reference: &Reference) {
    let design = Design::from_toml(toml, "case").expect("valid design");
    let report: CheckReport = check(&design, true, &Default::default(), &mut Vec::new()).expect("a report");
    let landscape = &report.landscape;
    let g = &report.geometry;
    assert_agrees("b", g.b, reference.b);
    assert_agrees("L0", g.L0, reference.l_rest);
    assert_agrees("L1", g.L1, reference.l_flat);
    assert_agrees("L2", g.L2, reference.l_reverted);
    assert_agrees("W0", g.W0, reference.width(reference.l_rest));
    assert_agrees("W1", g.W1, reference.width(reference.l_flat));
    assert_agrees("k_f", g.k_f, reference.k_f);

    let mut minima = reference.extrema(|x| reference.energy(x), 1.0);
    minima.reverse(); // from rest (long) to reverted (short)
    let maxima = reference.extrema(|x| reference.energy(x), -1.0);
    assert_eq!(landscape.stable_states.len(), minima.len(), "number of stable states");
    for (state, &length) in landscape.stable_states.iter().zip(&minima) {
        assert_agrees("stable L", state.L, length);
        assert_agrees("stable W", state.W, reference.width(length));
        assert_agrees("stable energy", state.energy, reference.energy(length));
    }
    let bistable = minima.len() >= 2;
    assert_eq!(report.bistable, bistable);
    let window = if bistable { (minima[1], minima[0]) } else { (reference.l_reverted, minima[0]) };
    if bistable {
        let top = maxima.iter().copied().find(|&x| window.0 < x && x < window.1).expect("a barrier");
        let barrier = landscape.barrier.as_ref().expect("barrier reported");
        assert_agrees("barrier L", barrier.L, top);
        assert_agrees("barrier W", barrier.W, reference.width(top));
        assert_agrees("barrier energy", barrier.energy, reference.energy(top));
        assert_agrees("barrier forward", barrier.forward, reference.energy(top) - reference.energy(minima[0]));
        assert_agrees("barrier reverse", barrier.reverse, reference.energy(top) - reference.energy(minima[1]));
    } else {
        assert!(landscape.barrier.is_none());
    }
    let xs = reference.grid(window.0, window.1);
    let arg = |sign: f64| {
        let i = (0..xs.len())
            .min_by(|&i, &j| (sign * reference.force(xs[i])).total_cmp(&(sign * reference.force(xs[j]))))
            .unwrap();
        golden(|x| sign * reference.force(x), xs[i.saturating_sub(1)], xs[(i + 1).min(xs.len() - 1)])
    };
    let (at_min, at_max) = (arg(1.0), arg(-1.0));
    assert_agrees("force min", landscape.force.min.value, reference.force(at_min));
    assert_agrees("force min L", landscape.force.min.L, at_min);
    assert_agrees("force max", landscape.force.max.value, reference.force(at_max));
    assert_agrees("force max L", landscape.force.max.L, at_max);

    let w1 = reference.width(reference.l_flat);
    let longest = bisect(|w| reference.with_rest_length(w).reverted_bump(), 0.5 * reference.rest_length.min(w1), w1);
    assert_agrees("max_string_rest_length", report.limits.max_string_rest_length.unwrap(), longest);
    let mut stiff = reference.modulus;
    while reference.with_modulus(stiff).reverted_bump() <= 0.0 {
        stiff *= 2.0;
    }
    let softest = bisect(|e| reference.with_modulus(e).reverted_bump(), stiff, 1e-9 * stiff);
    assert_agrees("min_string_modulus", report.limits.min_string_modulus.unwrap(), softest);
}

fn design(alpha: f64, beta: f64, a: f64, c: f64, rest_psi: f64, strings: &str) -> String {
    format!(
        "[pattern]\nalpha = {alpha}\nbeta = {beta}\na = {a}\nc = {c}\nrest_psi = {rest_psi}\n[strings]\n{strings}\n"
    )
}

#[test]
fn the_paper_prototype() {
    compare(&design(60.0, 45.0, 25.0, 20.0, 60.0, ""), &Reference::new(60.0, 45.0, 25.0, 20.0, 60.0));
}

#[test]
fn a_skewed_cell() {
    compare(&design(75.0, 30.0, 10.0, 40.0, 20.0, ""), &Reference::new(75.0, 30.0, 10.0, 40.0, 20.0));
}

#[test]
fn pre_tensioned_strings() {
    let reference = Reference::new(60.0, 45.0, 25.0, 20.0, 60.0);
    let reference = reference.with_rest_length(0.92 * reference.rest_length);
    compare(&design(60.0, 45.0, 25.0, 20.0, 60.0, &format!("rest_length = {}", reference.rest_length)), &reference);
}

#[test]
fn very_stiff_strings() {
    let reference = Reference::new(60.0, 45.0, 25.0, 20.0, 60.0).with_modulus(2000.0);
    compare(&design(60.0, 45.0, 25.0, 20.0, 60.0, "modulus = 2000.0"), &reference);
}

#[test]
fn alpha_close_to_beta() {
    compare(&design(46.0, 45.0, 25.0, 20.0, 60.0, ""), &Reference::new(46.0, 45.0, 25.0, 20.0, 60.0));
}

#[test]
fn rest_state_close_to_psi_max() {
    compare(&design(60.0, 45.0, 25.0, 20.0, 89.0, ""), &Reference::new(60.0, 45.0, 25.0, 20.0, 89.0));
}

#[test]
fn near_critical_strings_on_both_sides() {
    let base = Reference::new(60.0, 45.0, 25.0, 20.0, 60.0);
    let w1 = base.width(base.l_flat);
    let critical = bisect(|w| base.with_rest_length(w).reverted_bump(), base.rest_length, w1);
    for factor in [0.999, 1.001] {
        let reference = base.with_rest_length(factor * critical);
        let strings = format!("rest_length = {}", reference.rest_length);
        compare(&design(60.0, 45.0, 25.0, 20.0, 60.0, &strings), &reference);
    }
}

#[test]
fn reference_sanity_dihedral_branch() {
    // The reference's own branch handling: γ3 passes π exactly at L1.
    let reference = Reference::new(60.0, 45.0, 25.0, 20.0, 60.0);
    assert!((reference.dihedrals(reference.l_flat)[2] - PI).abs() < 1e-7);
    assert!(reference.dihedrals(reference.l_reverted)[2] > PI);
}
