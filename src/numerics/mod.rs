//! Scalar numerical methods on a bracket: root finding and one-dimensional minimisation.
//!
//! Both are Brent's classic methods. They only ever evaluate inside the bracket they are given,
//! which matters here because the folding path is an open interval whose ends are singular.
//!
//! # Tolerance
//!
//! Every routine takes an absolute tolerance in the units of its argument and adds a relative
//! part of a few machine epsilons, so a tolerance of 0 asks for full precision.

#[cfg(test)]
pub(crate) mod finite_difference;
mod minimize;
mod root;
mod sampled;

pub use minimize::minimize;
pub use root::find_root;
pub use sampled::minimize_sampled;
