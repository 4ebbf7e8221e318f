//! The rigid model evaluated in 128-bit arithmetic, and every reported number refined in it,
//! starting from brackets the f64 analysis provides. Derivatives are central differences with a
//! step far below f64 resolution, which 128 bits carry exactly enough.

use super::hp::Hp;
use morphcut::design::Design;
use morphcut::mechanics::hinge_stiffness;

/// Central-difference step on the path parameter (rad): truncation ~1e-28, rounding ~1e-24.
const H: f64 = 1e-14;
/// Bracket width at which a root or an extreme counts as found (rad).
const FOUND: f64 = 1e-24;
/// Relative bracket of a limit at which it counts as found.
const LIMIT_FOUND: f64 = 1e-22;

/// One design in 128 bits.
#[derive(Clone)]
pub struct Reference {
    alpha: Hp,
    beta: Hp,
    a: Hp,
    b: Hp,
    c: Hp,
    k_f: Hp,
    rest_dihedral: [Hp; 4],
    modulus: Hp,
    ogden: [Hp; 2],
    area: Hp,
    rest_length: Hp,
    pub rest_s: Hp,
}

type V3 = [Hp; 3];

fn dot(u: &V3, v: &V3) -> Hp {
    &(&u[0] * &v[0]) + &(&(&u[1] * &v[1]) + &(&u[2] * &v[2]))
}

fn cross(u: &V3, v: &V3) -> V3 {
    [&(&u[1] * &v[2]) - &(&u[2] * &v[1]), &(&u[2] * &v[0]) - &(&u[0] * &v[2]), &(&u[0] * &v[1]) - &(&u[1] * &v[0])]
}

fn zero() -> Hp {
    Hp::new(0.0)
}

/// The state at `s`: (L, W, dihedrals).
pub struct State {
    pub length: Hp,
    pub width: Hp,
    dihedral: [Hp; 4],
}

impl Reference {
    /// The reference of `design` with strings of rest length `rest_length` and modulus `modulus`
    /// (f64 inputs are exact binary values; everything derived is computed in 128 bits).
    pub fn new(design: &Design, rest_length: f64, modulus: f64) -> Reference {
        let p = design.pattern();
        let (alpha, beta) = (Hp::new(p.alpha), Hp::new(p.beta));
        let a = Hp::new(p.a);
        let b = &(&a * &alpha.cos()) / &beta.cos();
        let half = Hp::new(0.5) * Hp::new(p.rest_psi);
        let product = &(&beta + &half).sin() * &(&beta - &half).sin();
        let rest_s = Hp::atan2(&product.sqrt(), &beta.cos());
        let mut reference = Reference {
            alpha,
            beta,
            a,
            b,
            c: Hp::new(p.c),
            k_f: Hp::new(hinge_stiffness(design)),
            rest_dihedral: [zero(), zero(), zero(), zero()],
            modulus: Hp::new(modulus),
            ogden: [Hp::new(design.strings().ogden[0]), Hp::new(design.strings().ogden[1])],
            area: Hp::new(design.strings().area),
            rest_length: Hp::new(rest_length),
            rest_s: zero(),
        };
        reference.rest_dihedral = reference.state(&rest_s).dihedral;
        reference.rest_s = rest_s;
        reference
    }

    pub fn with_rest_length(&self, rest_length: &Hp) -> Reference {
        Reference { rest_length: rest_length.clone(), ..self.clone() }
    }

    pub fn with_modulus(&self, modulus: &Hp) -> Reference {
        Reference { modulus: modulus.clone(), ..self.clone() }
    }

    /// The folded state at `s`, with the same closed forms as the crate but in 128 bits.
    pub fn state(&self, s: &Hp) -> State {
        let (sin_s, cos_s) = (s.sin(), s.cos());
        let cos_b = self.beta.cos();
        let sin_half = &(&(&self.beta + s).sin() * &(&self.beta - s).sin()).sqrt() / &cos_s;
        let cos_half = &cos_b / &cos_s;
        let cos_a = self.alpha.cos();
        let cos_f = &(&cos_a / &cos_b) * &cos_s;
        let sin_f = &(&(&(&self.alpha + &self.beta).sin() * &(&self.alpha - &self.beta).sin())
            + &(&(&cos_a * &cos_a) * &(&sin_s * &sin_s)))
            .sqrt()
            / &cos_b;
        let phi = &Hp::atan2(&sin_f, &cos_f) + s;
        let half_phi = (Hp::new(0.5) * phi).sin();
        let ab = &self.a * &self.b;
        let diff = &self.a - &self.b;
        let length = (&(&diff * &diff) + &(&(Hp::new(4.0) * ab) * &(&half_phi * &half_phi))).sqrt();
        let width = &(Hp::new(2.0) * self.c.clone()) * &sin_half;
        let creases: [V3; 4] = [
            [sin_f, zero(), cos_f],
            [zero(), sin_half.clone(), cos_half.clone()],
            [-sin_s, zero(), cos_s],
            [zero(), -sin_half, cos_half],
        ];
        let two_pi = Hp::new(2.0) * Hp::pi();
        let dihedral = std::array::from_fn(|i| {
            let (e, p, n) = (&creases[i], &creases[(i + 3) % 4], &creases[(i + 1) % 4]);
            let y = dot(e, &cross(n, p));
            let x = &dot(p, n) - &(&dot(p, e) * &dot(n, e));
            let angle = Hp::atan2(&y, &x);
            if angle.is_negative() { &angle + &two_pi } else { angle }
        });
        State { length, width, dihedral }
    }

    pub fn energy(&self, s: &Hp) -> Hp {
        let state = self.state(s);
        let lengths = [&self.a, &self.c, &self.b, &self.c];
        let mut hinges = zero();
        for ((gamma, rest), length) in state.dihedral.iter().zip(&self.rest_dihedral).zip(lengths) {
            let turn = gamma - rest;
            hinges = &hinges + &(&(length * &turn) * &turn);
        }
        let hinges = &(Hp::new(0.5) * self.k_f.clone()) * &hinges;
        let stretch = &state.width / &self.rest_length;
        if stretch <= Hp::new(1.0) {
            return hinges;
        }
        let log = stretch.ln();
        let term = |alpha: &Hp| &(&(alpha * &log).exp() - &Hp::new(1.0)) / alpha;
        let density =
            &(&self.modulus / &(&self.ogden[0] - &self.ogden[1])) * &(&term(&self.ogden[0]) - &term(&self.ogden[1]));
        &hinges + &(&(&self.area * &self.rest_length) * &density)
    }

    pub fn slope(&self, s: &Hp) -> Hp {
        let h = Hp::new(H);
        &(&self.energy(&(s + &h)) - &self.energy(&(s - &h))) / &(Hp::new(2.0) * h)
    }

    pub fn force(&self, s: &Hp) -> Hp {
        let h = Hp::new(H);
        let dl = &self.state(&(s + &h)).length - &self.state(&(s - &h)).length;
        &(&self.energy(&(s + &h)) - &self.energy(&(s - &h))) / &dl
    }

    /// A root of the slope near `guess`, by bisection in 128 bits.
    pub fn root(&self, guess: f64) -> Hp {
        let mut delta = 1e-8;
        let (mut lo, mut hi) = loop {
            let (lo, hi) = (Hp::new(guess - delta), Hp::new(guess + delta));
            if self.slope(&lo).is_negative() != self.slope(&hi).is_negative() {
                break (lo, hi);
            }
            delta *= 10.0;
            assert!(delta < 1e-2, "no sign change of dU/ds near s = {guess}");
        };
        let lo_negative = self.slope(&lo).is_negative();
        while (&hi - &lo).to_f64() > FOUND {
            let mid = Hp::new(0.5) * (&lo + &hi);
            if self.slope(&mid).is_negative() == lo_negative { lo = mid } else { hi = mid }
        }
        Hp::new(0.5) * (lo + hi)
    }

    /// The extreme of `sign · f` in `[lo, hi]`, by golden section in 128 bits.
    pub fn extreme(&self, f: impl Fn(&Hp) -> Hp, lo: f64, hi: f64, sign: f64) -> Hp {
        let ratio = Hp::new(0.5) * (Hp::new(5.0).sqrt() - Hp::new(1.0));
        let (mut lo, mut hi) = (Hp::new(lo), Hp::new(hi));
        let objective = |s: &Hp| Hp::new(sign) * f(s);
        while (&hi - &lo).to_f64() > FOUND.sqrt() * 1e-2 {
            let span = &hi - &lo;
            let (x1, x2) = (&hi - &(&ratio * &span), &lo + &(&ratio * &span));
            if objective(&x1) < objective(&x2) { hi = x2 } else { lo = x1 }
        }
        Hp::new(0.5) * (lo + hi)
    }

    /// The largest slope over `[lo, hi]`: the reverted well's bump, positive when it exists.
    pub fn bump(&self, lo: f64, hi: f64) -> Hp {
        let at = self.extreme(|s| self.slope(s), lo, hi, -1.0);
        self.slope(&at)
    }
}

/// The root of an increasing or decreasing `g` between `good` (g > 0) and `bad` (g ≤ 0), by the
/// Illinois variant of regula falsi in 128 bits.
pub fn limit(g: impl Fn(&Hp) -> Hp, good: f64, bad: f64) -> Hp {
    let (mut a, mut b) = (Hp::new(good), Hp::new(bad));
    let (mut ga, mut gb) = (g(&a), g(&b));
    assert!(!ga.is_negative() && gb.is_negative(), "the limit is not bracketed");
    let mut side = 0;
    loop {
        let c = &a - &(&(&ga * &(&b - &a)) / &(&gb - &ga));
        let gc = g(&c);
        if gc == Hp::new(0.0) {
            return c;
        }
        if !gc.is_negative() {
            (a, ga) = (c, gc);
            if side == 1 {
                gb = Hp::new(0.5) * gb;
            }
            side = 1;
        } else {
            (b, gb) = (c, gc);
            if side == -1 {
                ga = Hp::new(0.5) * ga;
            }
            side = -1;
        }
        if ((&b - &a).to_f64() / a.to_f64()).abs() < LIMIT_FOUND {
            return Hp::new(0.5) * (a + b);
        }
    }
}
