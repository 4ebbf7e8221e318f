//! Elements of the bar-and-hinge model (issue 6, in progress): each with its energy and its
//! analytic gradient and Hessian, tested against central finite differences.

mod bar;
mod fold_angle;
mod rotational_spring;

pub use bar::{Bar, BarLaw, LinearGreenLagrange};
pub use fold_angle::{FoldAngle, HingeMatrix, fold_angle, fold_angle_hessian};
pub use rotational_spring::{Hinge, HingeState, HingeVector, RotationalSpring};
