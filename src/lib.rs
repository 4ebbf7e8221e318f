//! morphcut: from a Morph origami-string design to a checked, snapping prototype.
//!
//! The design file flows one way through the crate:
//!
//! 1. [`design`] parses and validates the TOML file into a typed [`design::Design`];
//! 2. [`pattern`] builds the Morph cell geometry and its one-degree-of-freedom folding path;
//! 3. [`mechanics`] evaluates the paper's rigid energy model (hinges plus tension-only Ogden
//!    strings) and finds the stable states, the barrier, the snap forces and the limits;
//! 4. [`report`] turns the analysis into the human and JSON output of `morphcut check`.
//!
//! # Units
//!
//! Lengths are millimetres, forces newtons, moduli MPa (N/mm²) and energies N·mm, everywhere.
//! Angles are radians inside the code; files people edit and reports people read use degrees,
//! converted only in [`units`].

#![forbid(unsafe_code)]

pub mod commands;
pub mod design;
pub mod error;
pub mod export;
pub(crate) mod geometry;
pub mod layers;
pub mod mechanics;
pub(crate) mod numerics;
pub mod pattern;
pub mod report;
pub(crate) mod safe_fs;
pub mod simulation;
pub(crate) mod units;

pub use error::Error;
