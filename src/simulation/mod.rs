//! Elements of the bar-and-hinge model (issue 6, in progress): each with its energy and its
//! analytic gradient (and Hessian where done), tested against central finite differences.
//!
//! Not yet assembled into a solver; `morphcut simulate` will build on these.

mod bar;
mod fold_angle;

pub use bar::{Bar, BarLaw, LinearGreenLagrange};
pub use fold_angle::{FoldAngle, fold_angle};
