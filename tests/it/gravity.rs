//! The `gravity` effect: the layers' weight by hand, the rigid model's added potential against
//! the stiff bar-and-hinge model, and the sag it reports.

use morphcut::design::{Design, Effect, Mesh, SimulationTable};
use morphcut::layers::fabricate;
use morphcut::pattern::{MorphCell, Panel};
use morphcut::simulation::{CellMesh, ModelKind, SimulationSpec, layer_patches, nodal_weights, simulate};
use nalgebra::Vector3;

/// Agreement of the lumped loads with the hand calculation, relative.
const HAND_CALC_TOL: f64 = 1e-9;

fn large_panels() -> Design {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/templates/large-panels.toml")).unwrap();
    Design::from_toml(&text, "large-panels").unwrap()
}

fn scene_for(design: &Design, keys: &str) -> SimulationSpec {
    let table: SimulationTable = toml::from_str(keys).expect("scene TOML");
    SimulationSpec::from_table(&table, design).expect("valid scene")
}

/// Panel A1 of the large-panel design, by hand. Its covers clear the hinge bands untrimmed, so
/// every layer is a parallelogram in the panel's oblique coordinates (u along crease X, a = 60
/// mm; v along c1, c = 50 mm; sector α = 60°), of area Δu·Δv·sin α, centred at its (ū, v̄):
/// - base: the whole panel, 200 g/m²;
/// - cover: 92.5 % about the centre, u in [0.0375 a, 0.9625 a], v likewise, 690 g/m² (0.5 mm
///   of PET at 1.38 g/cm³) on 94 g/m² of adhesive;
/// - decorative paper: from the hinge band's half width plus the 0.5 mm margin (1.25 mm) to
///   0.5 mm short of the free edges, both measured across the panel (divide by sin α for u and
///   v), 130 g/m² on 94 g/m² of adhesive.
///
/// A g/m² weighs 9.80665e-9 N/mm². The loads on the panel's nodes must add up to the layers'
/// weight and put its centre where the layers' is.
#[test]
fn the_loads_on_one_panel_match_a_hand_calculation() {
    let design = large_panels();
    let fabrication = fabricate(&design).unwrap();
    assert!(!fabrication.warnings.iter().any(|w| w.contains("trimmed")), "the covers are untrimmed");
    let (a, c, sin) = (60.0, 50.0, 60f64.to_radians().sin());
    let g = 9.806_65e-9;
    let cover_range = |length: f64| [0.0375 * length, 0.9625 * length];
    let decor_range = |length: f64| [1.25 / sin, length - 0.5 / sin];
    let layers = [
        ([0.0, a], [0.0, c], 200.0 * g),
        (cover_range(a), cover_range(c), (690.0 + 94.0) * g),
        (decor_range(a), decor_range(c), (130.0 + 94.0) * g),
    ];
    let cell = MorphCell::of(design.pattern());
    let mesh = CellMesh::new(&cell, Mesh::N5B8);
    let rest = mesh.rigid_positions(&cell, &cell.at(cell.rest_s()));
    let face = mesh.pattern.panels.iter().find(|face| face.panel == Panel::A1).unwrap();
    let [o, first, _, second] = face.vertices.map(|v| rest[v]);
    assert!(((first - o).norm() - a).abs() < 1e-12 && ((second - o).norm() - c).abs() < 1e-12);
    let (along_u, along_v) = ((first - o) / a, (second - o) / c);
    let mut weight = 0.0;
    let mut moment = Vector3::zeros();
    for ([u0, u1], [v0, v1], per_area) in layers {
        let layer = per_area * (u1 - u0) * (v1 - v0) * sin;
        weight += layer;
        moment += (o + along_u * (0.5 * (u0 + u1)) + along_v * (0.5 * (v0 + v1))) * layer;
    }
    let patches: Vec<_> =
        layer_patches(&design, &fabricate(&design).unwrap()).into_iter().filter(|p| p.panel == Panel::A1).collect();
    let lumped = nodal_weights(&mesh, &rest, &patches);
    let total: f64 = lumped.iter().sum();
    let lumped_moment: Vector3<f64> = lumped.iter().zip(&rest).map(|(w, x)| x * *w).sum();
    assert!((total - weight).abs() <= HAND_CALC_TOL * weight, "{total} N against {weight} N by hand");
    assert!(
        (lumped_moment - moment).norm() <= HAND_CALC_TOL * moment.norm(),
        "centre {:?} against {:?}",
        lumped_moment / total,
        moment / weight
    );
}

#[test]
fn the_whole_prototype_weighs_what_its_layers_add_up_to_on_either_mesh() {
    let design = large_panels();
    let cell = MorphCell::of(design.pattern());
    let patches = layer_patches(&design, &fabricate(&design).unwrap());
    let by_area: f64 = patches
        .iter()
        .map(|patch| {
            // The outlines are parallelograms in (u, v): |Δu × Δv| · sin of the panel's sector.
            let [p0, p1, _, p3] = [0, 1, 2, 3].map(|k| patch.outline[k]);
            let sector = if matches!(patch.panel, Panel::A1 | Panel::A2) { 60f64 } else { 45f64 }.to_radians();
            let cross = (p1[0] - p0[0]) * (p3[1] - p0[1]) - (p1[1] - p0[1]) * (p3[0] - p0[0]);
            patch.weight_per_area * cross.abs() * sector.sin()
        })
        .sum();
    for scheme in [Mesh::N5B8, Mesh::N4B5] {
        let mesh = CellMesh::new(&cell, scheme);
        let rest = mesh.rigid_positions(&cell, &cell.at(cell.rest_s()));
        let total: f64 = nodal_weights(&mesh, &rest, &patches).iter().sum();
        assert!((total - by_area).abs() <= HAND_CALC_TOL * by_area, "{scheme:?}: {total} against {by_area}");
    }
}

#[test]
fn stiff_panels_under_gravity_match_the_rigid_model_with_its_added_potential() {
    let design = large_panels();
    // The direction is tilted so that every component of the potential is exercised.
    let common = "gravity_direction = [0.3, -0.2, -1.0]\nincrements = 60\n";
    let rigid = simulate(
        &design,
        &scene_for(&design, &format!("effects = [\"fold_hinges\", \"strings\", \"gravity\"]\n{common}")),
        &mut morphcut::simulation::unwatched,
    )
    .unwrap();
    assert_eq!(rigid.kind, ModelKind::Rigid);
    let stiff = simulate(
        &design,
        &scene_for(
            &design,
            &format!(
                "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\", \"gravity\"]\n\
                 bending_ratio = 1e7\npanel_modulus = 1e8\n{common}"
            ),
        ),
        &mut morphcut::simulation::unwatched,
    )
    .unwrap();
    let largest = |pick: &dyn Fn(&morphcut::simulation::Increment) -> f64| {
        rigid.increments.iter().map(|s| pick(s).abs()).fold(0.0, f64::max)
    };
    let gravity_scale = largest(&|s| s.energies[Effect::Gravity]);
    assert!(gravity_scale > 0.0);
    for (r, s) in rigid.increments.iter().zip(&stiff.increments) {
        assert!((r.length - s.length).abs() < 1e-9);
        let gravity = (r.energies[Effect::Gravity] - s.energies[Effect::Gravity]).abs();
        assert!(gravity <= 1e-4 * gravity_scale, "L = {}: gravity {gravity} N*mm apart", r.length);
        assert!((r.force - s.force).abs() <= 0.01 * largest(&|s| s.force), "L = {}: force", r.length);
    }
}

#[test]
fn the_rigid_force_is_the_slope_of_the_energy_with_gravity() {
    let design = Design::default_design();
    for effects in [r#"["strings", "gravity"]"#, r#"["gravity"]"#] {
        // Fine increments (0.005 mm), so that central differences of the energy are accurate
        // to about 1e-6 of the largest force.
        let keys = format!("effects = {effects}\ngravity_direction = [1, 0.5, -2]\nincrements = 4000");
        let increments =
            simulate(&design, &scene_for(&design, &keys), &mut morphcut::simulation::unwatched).unwrap().increments;
        let largest = increments.iter().map(|s| s.force.abs()).fold(0.0, f64::max);
        for pair in increments.windows(3) {
            let slope = (pair[2].energy() - pair[0].energy()) / (pair[2].length - pair[0].length);
            assert!(
                (slope - pair[1].force).abs() <= 1e-4 * largest,
                "{effects} at L = {}: slope {slope} N, force {} N",
                pair[1].length,
                pair[1].force
            );
        }
    }
}

#[test]
fn the_sag_at_rest_grows_with_the_layers_weight() {
    let with_density = |scale: f64| {
        let text =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/templates/large-panels.toml")).unwrap();
        let text = format!(
            "{text}\n[fabrication.areal_density]\nbase = {}\nadhesive = {}\ncover = {}\ndecorative = {}\n",
            200.0 * scale,
            94.0 * scale,
            690.0 * scale,
            130.0 * scale
        );
        let design = Design::from_toml(&text, "large-panels").unwrap();
        let scene = scene_for(
            &design,
            "effects = [\"fold_hinges\", \"strings\", \"panel_bending\", \"panel_stretching\", \"gravity\"]\n\
             bending_ratio = 100\nincrements = 4\nto = 70.0",
        );
        simulate(&design, &scene, &mut morphcut::simulation::unwatched).unwrap().self_weight.unwrap()
    };
    let (light, heavy) = (with_density(1.0), with_density(2.0));
    assert!((heavy.weight / light.weight - 2.0).abs() < 1e-12);
    let (light_sag, heavy_sag) = (light.sag.unwrap(), heavy.sag.unwrap());
    assert!(light_sag > 0.0 && light_sag.is_finite());
    // Small deflections: twice the weight, twice the sag, to the geometric nonlinearity.
    assert!((heavy_sag / light_sag - 2.0).abs() < 0.01, "{light_sag} mm and {heavy_sag} mm");
}

#[test]
fn a_bad_gravity_direction_or_density_names_its_field() {
    let design = Design::default_design();
    let table: SimulationTable = toml::from_str("effects = [\"gravity\"]\ngravity_direction = [0, 0, 0]").unwrap();
    let message = SimulationSpec::from_table(&table, &design).unwrap_err().to_string();
    assert!(message.contains("simulation.gravity_direction") && message.contains("non-zero"), "{message}");
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/templates/prototype.toml")).unwrap();
    let bad = format!("{text}\n[fabrication.areal_density]\ncover = -5\n");
    let problem = Design::from_toml(&bad, "bad").unwrap_err().to_string();
    assert!(problem.contains("fabrication.areal_density.cover") && problem.contains("-5"), "{problem}");
}
