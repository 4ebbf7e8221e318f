//! Every one of the paper's Eqs. 1–15 holds along the whole folding path, ψmax included, for
//! several cells; and the 3D vertices agree with the closed forms.

use approx::relative_eq;
use morphcut::pattern::{CellVertices, MorphCell, Panel};
use std::f64::consts::PI;

/// Agreement of both sides of an equation (dimensionless, or mm for lengths of about 10–40 mm).
const EQ_TOL: f64 = 1e-12;

fn deg(x: f64) -> f64 {
    x.to_radians()
}

fn cells() -> Vec<MorphCell> {
    vec![
        MorphCell::new(deg(60.0), deg(45.0), 25.0, 20.0, deg(60.0)),
        MorphCell::new(deg(80.0), deg(20.0), 12.0, 30.0, deg(10.0)),
        MorphCell::new(deg(45.5), deg(45.0), 25.0, 20.0, deg(89.9)),
        MorphCell::new(deg(89.0), deg(88.0), 40.0, 5.0, deg(100.0)),
    ]
}

/// Points along the path: near both flat ends, the rest and reverted states, and ψmax (s = 0).
fn path_samples(cell: &MorphCell) -> Vec<f64> {
    let beta = cell.beta();
    let mut samples: Vec<f64> =
        [-0.99, -0.7, -0.3, -1e-9, 0.0, 1e-9, 0.3, 0.7, 0.99].iter().map(|t| t * beta).collect();
    samples.extend([cell.rest_s(), cell.reverted_s()]);
    samples
}

fn assert_close(what: &str, s: f64, left: f64, right: f64) {
    assert!(relative_eq!(left, right, epsilon = EQ_TOL, max_relative = EQ_TOL), "{what} at s = {s}: {left} vs {right}");
}

#[test]
fn equations_1_to_4_orthorhombic_cell() {
    for cell in cells() {
        let (alpha, beta, a, b) = (cell.alpha(), cell.beta(), cell.a(), cell.b());
        assert_close("Eq. 4", 0.0, a / b, (beta.cos() / alpha.cos()).abs());
        for s in path_samples(&cell) {
            let p = cell.at(s);
            let (half, phi_f, phi_r) = (0.5 * p.psi, p.phi_front, s);
            assert_close("Eq. 1", s, a / b, (phi_r.cos() / phi_f.cos()).abs());
            assert_close("Eq. 2", s, alpha.cos(), half.cos() * phi_f.cos());
            assert_close("Eq. 3", s, beta.cos(), half.cos() * phi_r.cos());
            assert_close("phi = phiF + phiR", s, p.phi, phi_f + phi_r);
        }
    }
}

#[test]
fn equations_5_and_6_width_and_length_from_the_vertices() {
    for cell in cells() {
        for s in path_samples(&cell) {
            let p = cell.at(s);
            let v = CellVertices::new(&cell, &p);
            let front = (v.far_corners[Panel::A1.index()] - v.far_corners[Panel::A2.index()]).norm();
            let rear = (v.far_corners[Panel::B1.index()] - v.far_corners[Panel::B2.index()]).norm();
            assert_close("Eq. 5", s, p.width, 2.0 * cell.c() * (0.5 * p.psi).sin());
            assert_close("front span", s, front, p.width);
            assert_close("rear span", s, rear, p.width);
            let (a, b) = (cell.a(), cell.b());
            assert_close("Eq. 6", s, p.length, (a * a + b * b - 2.0 * a * b * p.phi.cos()).sqrt());
            let period = v.crease_ends[0] - v.crease_ends[2];
            assert_close("L is the period", s, period.norm(), p.length);
            assert!(period.z.abs() < EQ_TOL * p.length, "period vector is horizontal at s = {s}: {period:?}");
        }
    }
}

#[test]
fn equations_7_to_10_spherical_cosine_laws() {
    for cell in cells() {
        let (alpha, beta) = (cell.alpha(), cell.beta());
        for s in path_samples(&cell) {
            let p = cell.at(s);
            let [g1, g2, g3, g4] = p.dihedral;
            assert_close("Eq. 7", s, p.psi.cos(), alpha.cos().powi(2) + alpha.sin().powi(2) * g1.cos());
            assert_close("Eq. 8", s, p.psi.cos(), beta.cos().powi(2) + beta.sin().powi(2) * g3.cos());
            let mixed = alpha.cos() * beta.cos();
            assert_close("Eq. 9", s, p.phi.cos(), mixed + alpha.sin() * beta.sin() * g2.cos());
            assert_close("Eq. 10", s, p.phi.cos(), mixed + alpha.sin() * beta.sin() * g4.cos());
        }
    }
}

#[test]
fn equations_11_to_15_symmetry_relations_and_configuration_space() {
    for cell in cells() {
        let (alpha, beta) = (cell.alpha(), cell.beta());
        for s in path_samples(&cell) {
            let p = cell.at(s);
            let [g1, _, g3, _] = p.dihedral;
            let (sp, cp) = p.phi.sin_cos();
            assert_close("Eq. 11", s, beta.cos(), alpha.cos() * cp + alpha.sin() * sp * (0.5 * g1).cos());
            assert_close("Eq. 12", s, alpha.cos(), beta.cos() * cp + beta.sin() * sp * (0.5 * g3).cos());
            let half_psi = (0.5 * p.psi).sin();
            assert_close("Eq. 13 (alpha)", s, half_psi, alpha.sin() * (0.5 * g1).sin());
            assert_close("Eq. 13 (beta)", s, half_psi, beta.sin() * (0.5 * g3).sin());
            let numerator = 2.0 * (beta.cos() - alpha.cos() * cp).powi(2);
            assert_close("Eq. 14", s, g1.cos(), numerator / (alpha.sin().powi(2) * sp * sp) - 1.0);
            assert_close("Eq. 15", s, p.psi.cos(), (2.0 * alpha).cos() + numerator / (sp * sp));
        }
    }
}

#[test]
fn panels_have_the_design_shape_and_dihedrals_match_their_normals() {
    for cell in cells() {
        for s in path_samples(&cell) {
            let p = cell.at(s);
            let v = CellVertices::new(&cell, &p);
            for panel in Panel::ALL {
                let [o, first, far, second] = v.panel_corners(panel);
                let (u, w) = (first - o, second - o);
                let corner = (u.dot(&w) / (u.norm() * w.norm())).acos();
                let expected = if matches!(panel, Panel::A1 | Panel::A2) { cell.alpha() } else { cell.beta() };
                assert_close("sector angle", s, corner, expected);
                assert_close("parallelogram", s, (far - second).norm(), u.norm());
            }
            // Interior dihedral from the panel normals (outward = first × second edge).
            for i in 0..4 {
                let before = v.panel_corners(Panel::ALL[(i + 3) % 4]);
                let after = v.panel_corners(Panel::ALL[i]);
                let n_before = (before[1] - before[0]).cross(&(before[3] - before[0])).normalize();
                let n_after = (after[1] - after[0]).cross(&(after[3] - after[0])).normalize();
                let gamma = p.dihedral[i];
                assert_close("dihedral from normals", s, n_before.dot(&n_after), -gamma.cos());
            }
            let y_valley = p.dihedral[2] > PI;
            assert_eq!(y_valley, s < 0.0, "crease Y is a valley exactly past psi_max (s = {s})");
        }
    }
}
