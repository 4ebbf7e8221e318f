//! Brent's root finder on a sign-changing bracket.

/// Most steps of one root search.
pub const MAX_ROOT_ITERATIONS: usize = 2000;

/// Finds a root of `f` in `[a, b]`, where `fa = f(a)` and `fb = f(b)` have opposite signs (or one
/// of them is zero).
///
/// Brent–Dekker: inverse quadratic interpolation and secant steps, falling back to bisection, so
/// it always converges and never leaves the bracket. It stops when the bracket is narrower than
/// `4·ε·|x| + abs_tol`, or after [`MAX_ROOT_ITERATIONS`] steps (far more than any bracket of
/// finite numbers needs: bisection alone halves it to ε in about 1100), returning the best
/// estimate so far. A non-finite `f` ends the search at once.
pub fn find_root(mut f: impl FnMut(f64) -> f64, a: f64, b: f64, fa: f64, fb: f64, abs_tol: f64) -> f64 {
    debug_assert!(fa * fb <= 0.0, "find_root needs a sign change: f({a}) = {fa}, f({b}) = {fb}");
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    if fa == 0.0 {
        return a;
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..MAX_ROOT_ITERATIONS {
        if fb == 0.0 || !fb.is_finite() {
            return b;
        }
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * abs_tol;
        let half = 0.5 * (c - b);
        if half.abs() <= tol {
            return b;
        }
        if e.abs() < tol || fa.abs() <= fb.abs() {
            d = half;
            e = half;
        } else {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * half * s;
                q = 1.0 - s;
            } else {
                let qa = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * half * qa * (qa - r) - (b - a) * (r - 1.0));
                q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * half * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = half;
                e = half;
            }
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(half) };
        fb = f(b);
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_a_simple_root_to_full_precision() {
        let root = find_root(|x| x * x - 2.0, 0.0, 2.0, -2.0, 2.0, 0.0);
        assert!((root - 2f64.sqrt()).abs() <= 4.0 * f64::EPSILON);
    }

    #[test]
    fn finds_a_root_at_a_kink() {
        let f = |x: f64| if x < 0.3 { x - 0.3 } else { 5.0 * (x - 0.3) };
        let root = find_root(f, -1.0, 1.0, f(-1.0), f(1.0), 1e-15);
        assert!((root - 0.3).abs() < 1e-14);
    }

    #[test]
    fn ends_on_a_function_that_turns_non_finite() {
        let root = find_root(|x| if x > 0.5 { f64::NAN } else { x - 0.75 }, 0.0, 1.0, -0.75, 0.25, 0.0);
        assert!(root.is_finite());
    }

    #[test]
    fn returns_an_endpoint_that_is_already_a_root() {
        assert_eq!(find_root(|x| x, 0.0, 1.0, 0.0, 1.0, 0.0), 0.0);
        assert_eq!(find_root(|x| x - 1.0, 0.0, 1.0, -1.0, 0.0, 0.0), 1.0);
    }
}
