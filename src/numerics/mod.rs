//! Scalar numerical methods on a bracket: root finding, one-dimensional minimisation and the
//! bisection of a predicate's boundary.
//!
//! The first two are Brent's classic methods. They only ever evaluate inside the bracket they are given,
//! which matters here because the folding path is an open interval whose ends are singular.
//!
//! # Tolerance
//!
//! Every routine takes an absolute tolerance in the units of its argument and adds a relative
//! part of a few machine epsilons, so a tolerance of 0 asks for full precision; `bisect`'s
//! tolerance is relative, since the values it bisects (band lengths, moduli) span decades.

mod bisect;
#[cfg(test)]
pub(crate) mod finite_difference;
mod minimize;
mod root;
mod sampled;

pub use bisect::bisect;
pub use minimize::minimize;
pub use root::find_root;
pub use sampled::minimize_sampled;
