//! Brent's one-dimensional minimiser on a bracket.

/// Most steps of one minimisation: golden sections alone shrink any bracket of finite numbers
/// to ε in under 1600.
pub const MAX_MINIMIZE_ITERATIONS: usize = 2000;

/// Finds a local minimum of `f` in `[a, b]` and returns `(x, f(x))`.
///
/// Golden-section search accelerated by parabolic interpolation (Brent, *Algorithms for
/// Minimization without Derivatives*, ch. 5). It needs no derivatives, so it also handles the
/// kinks that tension-only strings put into the force curve. The location is found to about
/// `sqrt(ε)·|x| + abs_tol`, the limit for any minimiser, while the minimum value itself is accurate
/// to a few ε. It stops after [`MAX_MINIMIZE_ITERATIONS`] steps whatever `f` does (a NaN
/// compares false and would otherwise keep it going), returning the best point found.
pub fn minimize(mut f: impl FnMut(f64) -> f64, a: f64, b: f64, abs_tol: f64) -> (f64, f64) {
    const GOLDEN: f64 = 0.381_966_011_250_105_1; // (3 - sqrt 5) / 2
    let sqrt_eps = f64::EPSILON.sqrt();
    let (mut a, mut b) = if a < b { (a, b) } else { (b, a) };
    let mut x = a + GOLDEN * (b - a);
    let (mut w, mut v) = (x, x);
    let mut fx = f(x);
    let (mut fw, mut fv) = (fx, fx);
    let (mut d, mut e): (f64, f64) = (0.0, 0.0);
    for _ in 0..MAX_MINIMIZE_ITERATIONS {
        let mid = 0.5 * (a + b);
        let tol1 = sqrt_eps * x.abs() + abs_tol / 3.0;
        let tol2 = 2.0 * tol1;
        if (x - mid).abs() <= tol2 - 0.5 * (b - a) {
            return (x, fx);
        }
        let mut parabolic = false;
        if e.abs() > tol1 {
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            } else {
                q = -q;
            }
            let e_prev = e;
            if p.abs() < (0.5 * q * e_prev).abs() && p > q * (a - x) && p < q * (b - x) {
                e = d;
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = tol1.copysign(mid - x);
                }
                parabolic = true;
            }
        }
        if !parabolic {
            e = if x < mid { b - x } else { a - x };
            d = GOLDEN * e;
        }
        let u = if d.abs() >= tol1 { x + d } else { x + tol1.copysign(d) };
        let fu = f(u);
        if fu <= fx {
            if u < x {
                b = x;
            } else {
                a = x;
            }
            (v, fv, w, fw, x, fx) = (w, fw, x, fx, u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                (v, fv, w, fw) = (w, fw, u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    (x, fx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_minimum_of_a_parabola() {
        let (x, fx) = minimize(|x| (x - 0.7).powi(2) + 3.0, -2.0, 5.0, 0.0);
        assert!((x - 0.7).abs() < 1e-7, "x = {x}");
        assert!((fx - 3.0).abs() < 1e-14);
    }

    #[test]
    fn finds_the_minimum_at_a_kink() {
        let (x, _) = minimize(|x: f64| (x - 0.25).abs(), 0.0, 1.0, 0.0);
        assert!((x - 0.25).abs() < 1e-7, "x = {x}");
    }

    #[test]
    fn ends_on_a_function_that_is_nan() {
        let (x, _) = minimize(|_| f64::NAN, 0.0, 1.0, 0.0);
        assert!((0.0..=1.0).contains(&x));
    }

    #[test]
    fn stays_inside_the_bracket_for_a_monotone_function() {
        let (x, _) = minimize(|x| x, 1.0, 2.0, 0.0);
        assert!((1.0..=2.0).contains(&x));
        assert!(x - 1.0 < 1e-7);
    }
}
