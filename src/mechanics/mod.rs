//! The paper's rigid-origami energy model and what follows from it.
//!
//! [`OgdenLaw`] is the corrected tension-only string law (Eqs. 16–17 with the errata fixed),
//! [`EnergyModel`] evaluates U_T (Eq. 18) and its analytic derivatives along the folding path,
//! [`analyze`] finds the stable states, the barrier and the force extremes, and
//! [`programmability_limits`] finds the longest and the softest band that still snaps.

mod design_model;
mod energy;
mod hinge_stiffness;
pub(crate) mod limits;
mod sheet;
mod stability;
mod stationary;
mod string_law;
mod strings;

pub use design_model::{hinge_stiffness, string_law};
pub use energy::{EnergyModel, EnergyPoint};
pub use hinge_stiffness::{KF_SCALE, hinge_stiffness_eq22};
pub use limits::{Limits, programmability_limits};
pub use sheet::{LoadingBranch, PatternCurve, RowLimit, SheetAnalysis, SheetBarrier, SheetModel, SheetState};
pub use stability::{AnalysisSettings, Barrier, ForceExtreme, Stability, analyze, is_bistable, is_peak_force};
pub use stationary::{Stationary, StationaryKind, stationary_points};
pub use string_law::OgdenLaw;
pub use strings::{Strand, StringSet};
