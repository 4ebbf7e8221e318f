//! The bar-and-hinge simulation of one cell with compliant panels (the paper's Fig. 4), and the
//! rigid answer when a scene needs no more.
//!
//! A scene ([`SimulationSpec`], validated from a design's `[simulation]` table) lists the effects to model. [`simulate`] answers
//! with the analytical rigid model unless the panels are compliant; otherwise it assembles only
//! the listed effects' elements ([`BarHingeModel`]) on an N5B8 or N4B5 mesh ([`CellMesh`]) and
//! follows the path under displacement control on L ([`PathFollower`]), jumping where a branch
//! ends or turns unstable, as a real cell does. Every element's gradient and Hessian is tested
//! against central differences of its energy.

mod arc_length;
mod bar;
mod convergence;
mod cover_approach;
mod displacement_loading;
mod dynamics;
mod effects;
mod force_landing;
mod limit_points;
mod line_search;
mod linear_solver;
mod loaded_ends;
mod mesh;
mod model;
mod ordering;
mod panel_crossings;
mod path;
mod pieces;
mod rigid;
mod rotational_spring;
mod run;
mod scene;
mod separated_halves;
mod stiffness;

pub use crate::pattern::{FoldAngle, HingeMatrix, fold_angle, fold_angle_hessian};
pub use bar::{Bar, BarLaw, LinearGreenLagrange};
pub use cover_approach::CoverApproach;
pub use dynamics::{MAX_STEPS_PER_NOMINAL, RELEASE_OVERLOAD, Snap, SnapSample};
pub use effects::{LayerPatch, layer_patches, nodal_weights, sheet_layer_patches};
pub use limit_points::LimitPoint;
pub use mesh::{CellMesh, EdgeKind, MeshEdge, MeshHinge};
pub use model::{Assembled, BarHingeModel, EffectEnergies, SPARSE_FROM_DOFS, positions_of};
pub use path::{Equilibrium, Followed, NoConvergence, PathFollower};
pub use rigid::RigidModel;
pub use rotational_spring::{Hinge, HingeLaw, HingeState, HingeVector, RotationalSpring};
pub use run::{
    DeadLoadSnap, Increment, Jump, LeadIn, MAX_ARC_STEPS_PER_INCREMENT, ModelKind, PathEnd, RowBranch, RowSnap,
    RunProgress, SelfWeight, SimulationError, SimulationRun, Watch, schedule, simulate, unwatched,
};
pub use scene::{DynamicsSpec, SimulationSpec};
pub use stiffness::{BlockPattern, SparseStiffness, Stiffness};
