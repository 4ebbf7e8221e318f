//! Test support: an element's Hessian against second central differences of its energy alone,
//! so the check does not lean on the analytic gradient.

/// Step of the second differences (mm): large enough that rounding (≈ ε·E/h²) stays far below
/// the tolerance for the energies here, small enough that the O(h²) truncation does too.
pub const SECOND_DIFFERENCE_STEP: f64 = 1e-4;
/// Agreement with second differences, relative to the Hessian's largest entry.
pub const SECOND_DIFFERENCE_REL_TOL: f64 = 1e-5;

/// Asserts that `hessian(i, j)` matches the second central difference of `energy` at `x` for
/// every pair of coordinates.
pub fn assert_hessian_matches_energy(
    energy: impl Fn(&[f64]) -> f64,
    hessian: impl Fn(usize, usize) -> f64,
    x: &[f64],
    what: &str,
) {
    let n = x.len();
    let h = SECOND_DIFFERENCE_STEP;
    let scale = (0..n * n).map(|k| hessian(k / n, k % n).abs()).fold(0.0, f64::max).max(1e-12);
    let at = |di: (usize, f64), dj: (usize, f64)| {
        let mut y = x.to_vec();
        y[di.0] += di.1;
        y[dj.0] += dj.1;
        energy(&y)
    };
    for i in 0..n {
        for j in 0..n {
            let fd =
                (at((i, h), (j, h)) - at((i, h), (j, -h)) - at((i, -h), (j, h)) + at((i, -h), (j, -h))) / (4.0 * h * h);
            let analytic = hessian(i, j);
            assert!(
                (fd - analytic).abs() <= SECOND_DIFFERENCE_REL_TOL * scale,
                "{what}: d2E/dx{i}dx{j} = {analytic}, second difference {fd}"
            );
        }
    }
}
