//! The viewer's data for a simulation: the cell's shape at every increment of the loading on the
//! simulation's own triangle mesh (bent and stretched panels as simulated, not the rigid cell),
//! with the listed effects' energies, the reaction force, the energy minima and the jumps.

use super::scene::{
    CELL_LENGTH_AXIS, Frame, Mark, SHEET_LENGTH_AXIS, ViewFace, ViewPath, ViewString, ViewerScene, point, value,
};
use crate::design::Effect;
use crate::export::fold_angle;
use crate::pattern::Panel;
use crate::simulation::{SimulationRun, fold_angle as dihedral_of};
use nalgebra::Point3;

/// What the simulation page shows.
pub struct SimulationViewInput<'a> {
    /// The page's title.
    pub title: String,
    /// Lines of text beside the view.
    pub summary: Vec<String>,
    /// The run.
    pub run: &'a SimulationRun,
    /// The scene's effects, in the order their energies are shown.
    pub effects: &'a [Effect],
    /// Each string segment's rest length W_s (mm), in the pattern's order, when the scene lists
    /// the strings: a sheet's rows may have bands of their own.
    pub string_rest_lengths: Option<Vec<f64>>,
    /// The first increment where panels that share no crease pass through each other, if any:
    /// marked on the path, since no state from there on is physical.
    pub first_crossing: Option<usize>,
}

/// The simulation's viewer data.
pub fn simulation_scene(input: &SimulationViewInput) -> ViewerScene {
    let run = input.run;
    let mesh = &run.mesh;
    let pattern = &mesh.pattern;
    // Each crease's hinge on the mesh: the two triangles across it.
    let crease_hinges: Vec<[usize; 4]> = pattern
        .creases
        .iter()
        .map(|crease| {
            let [a, b] = crease.vertices;
            mesh.crease_hinges()
                .find(|h| h.nodes[1..3] == [a, b] || h.nodes[1..3] == [b, a])
                .expect("every crease is a hinge of the mesh")
                .nodes
        })
        .collect();
    let frames: Vec<Frame> = run
        .increments
        .iter()
        .map(|step| {
            let x = &step.positions;
            Frame {
                s: value(step.length),
                length: value(step.length),
                width: value((x[pattern.strings[0].anchors[0]] - x[pattern.strings[0].anchors[1]]).norm()),
                energy: value(step.energy()),
                force: Some(value(step.force)),
                points: x.iter().map(|p| point(&Point3::from(*p))).collect(),
                folds: crease_hinges
                    .iter()
                    .map(|&[i, j, k, l]| value(fold_angle(dihedral_of(&x[i], &x[j], &x[k], &x[l]).angle)))
                    .collect(),
                stretch: match &input.string_rest_lengths {
                    Some(rest) => pattern
                        .strings
                        .iter()
                        .zip(rest)
                        .map(|(segment, rest)| value((x[segment.anchors[0]] - x[segment.anchors[1]]).norm() / rest))
                        .collect(),
                    None => Vec::new(),
                },
                parts: input.effects.iter().map(|&effect| value(step.energies[effect])).collect(),
            }
        })
        .collect();

    let mut marks = Vec::new();
    for length in run.energy_minima() {
        let at = nearest(&frames, length);
        marks.push(Mark { label: format!("energy minimum near L = {length:.3} mm"), kind: "stable", at });
    }
    let first_minimum = marks.first().map_or(0, |m| m.at);
    let last_minimum = marks.last().map_or(frames.len() - 1, |m| m.at);
    if let Some(top) = (first_minimum..=last_minimum).max_by(|&a, &b| frames[a].energy.total_cmp(&frames[b].energy))
        && top != first_minimum
        && top != last_minimum
    {
        marks.push(Mark { label: "highest energy between the minima".into(), kind: "barrier", at: top });
    }
    for (n, jump) in
        run.increments.iter().enumerate().flat_map(|(n, step)| step.jumps.iter().map(move |jump| (n, jump)))
    {
        let label =
            format!("jump at L = {:.3} mm, force {:.2} N to {:.2} N", jump.length, jump.force_before, jump.force_after);
        marks.push(Mark { label, kind: "jump", at: n });
    }
    if let Some(at) = input.first_crossing {
        let label = format!(
            "panels pass through each other from L = {:.3} mm on: not physical past here",
            run.increments[at].length
        );
        marks.push(Mark { label, kind: "crossing", at });
    }
    marks.sort_by_key(|mark| mark.at);

    let faces = mesh
        .triangles
        .iter()
        .map(|(triangle, panel)| ViewFace {
            vertices: triangle.to_vec(),
            name: panel.name().into(),
            family: u8::from(matches!(panel, Panel::B1 | Panel::B2)),
            cover: None,
            decor: None,
        })
        .collect();
    let strings = match input.string_rest_lengths {
        Some(_) => pattern
            .strings
            .iter()
            .map(|segment| ViewString { name: format!("{} string", segment.pair.name()), anchors: segment.anchors })
            .collect(),
        None => Vec::new(),
    };
    ViewerScene {
        title: input.title.clone(),
        kind: "simulation",
        length_axis: if pattern.cell_vertices.len() > 1 { SHEET_LENGTH_AXIS } else { CELL_LENGTH_AXIS },
        summary: input.summary.clone(),
        faces,
        creases: pattern.creases.iter().map(|c| c.vertices).collect(),
        strings,
        parts: input.effects.iter().map(|effect| effect.name().to_string()).collect(),
        layers: None,
        paths: vec![ViewPath { name: "the scene's loading".into(), frames: (0..frames.len()).collect(), marks }],
        start_path: 0,
        frames,
    }
}

/// The frame whose length is nearest `length`.
fn nearest(frames: &[Frame], length: f64) -> usize {
    (0..frames.len())
        .min_by(|&a, &b| (frames[a].length - length).abs().total_cmp(&(frames[b].length - length).abs()))
        .expect("a run has increments")
}
