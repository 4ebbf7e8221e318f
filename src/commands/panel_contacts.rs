//! Where a simulation's panels meet in ways its effects do not model: creases folded flat, held
//! apart only by the fold hinges' contact law, and panels that share no crease passing through
//! each other, held apart by nothing. The summary, the CSV and the viewer page each say so.

use crate::pattern::{CellPanel, Tessellation};
use crate::simulation::{SimulationRun, SimulationSpec};

/// Pairs of crossing panels named; beyond, they are counted.
const NAMED_CROSSINGS: usize = 3;

/// Per increment, the panels that meet where the scene's effects hold them apart only by a
/// contact law, or not at all.
pub(super) struct PanelContacts {
    /// Creases folded flat ([`SimulationRun::creases_folded_flat`]).
    pub folded_flat: Vec<usize>,
    /// Pairs of triangles of panels that share no crease crossing each other
    /// ([`SimulationRun::panel_crossings`]).
    pub crossings: Vec<usize>,
    /// The pairs of panels that cross at the first increment where any do, each once, in the
    /// pattern's order; empty where none ever do.
    pub first_crossing: Vec<[usize; 2]>,
}

impl PanelContacts {
    /// Those of `run`, creases counting as folded flat within the `scene`'s contact angle.
    pub fn of(run: &SimulationRun, scene: &SimulationSpec) -> PanelContacts {
        let pairs = run.panel_crossings();
        let mut first_crossing = pairs.iter().find(|pairs| !pairs.is_empty()).cloned().unwrap_or_default();
        first_crossing.sort_unstable();
        first_crossing.dedup();
        PanelContacts {
            folded_flat: run.creases_folded_flat(scene.contact_angle),
            crossings: pairs.iter().map(Vec::len).collect(),
            first_crossing,
        }
    }

    /// The pairs of panels of `pattern` that cross first, by their labels on the cut pieces:
    /// "R2C3 A2 and R3C2 A1, …", at most [`NAMED_CROSSINGS`] and then how many more.
    pub fn first_crossing_named(&self, pattern: &Tessellation) -> String {
        let sheet = pattern.shape != [1, 1];
        let label = |k: usize| {
            let face = &pattern.panels[k];
            CellPanel { cell: face.cell, panel: face.panel }.label(sheet)
        };
        let first = &self.first_crossing;
        let mut named: Vec<String> =
            first.iter().take(NAMED_CROSSINGS).map(|&[p, q]| format!("{} and {}", label(p), label(q))).collect();
        if first.len() > NAMED_CROSSINGS {
            named.push(format!("{} more pairs", first.len() - NAMED_CROSSINGS));
        }
        named.join(", ")
    }
}
