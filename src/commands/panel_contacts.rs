//! Where a simulation's panels meet in ways its effects do not model: creases folded flat, held
//! apart only by the fold hinges' contact law, and panels that share no crease passing through
//! each other, held apart by nothing. The summary, the CSV and the viewer page each say so.

use crate::simulation::{SimulationRun, SimulationSpec};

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
}
