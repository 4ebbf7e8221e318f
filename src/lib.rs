//! morphcut: from a Morph origami-string design to a checked, snapping prototype.
//!
//! The design file flows one way through the crate, each layer using only those before it
//! (`ARCHITECTURE.md` lists them, and a test keeps the code to it):
//!
//! 1. [`design`] parses and validates the TOML file into a typed [`design::Design`];
//! 2. [`pattern`] builds the Morph cell's geometry, its folding path and a sheet's tessellation;
//! 3. [`mechanics`] evaluates the paper's rigid energy model (hinges plus tension-only Ogden
//!    strings) and finds the stable states, the barrier, the snap forces and the limits, of a
//!    cell and of each pattern of a sheet's rows;
//! 4. [`layers`] turns the design into the pieces of the layered prototype, laid out on laser
//!    sheets;
//! 5. [`simulation`] runs the bar-and-hinge model of the cell or sheet, only the effects a scene
//!    lists;
//! 6. [`report`] turns the analysis into the human and JSON output of `morphcut check`;
//! 7. [`export`] writes every file (SVG, DXF, PDF, FOLD, CSV, HTML) into the output folder;
//! 8. [`commands`] is one function per command, which `main.rs` calls.
//!
//! # Units
//!
//! Lengths are millimetres, forces newtons, moduli MPa (N/mm²) and energies N·mm, everywhere.
//! Angles are radians inside the code; files people edit and reports people read use degrees,
//! converted only in [`units`].
//!
//! These docs are for the engineers of the code: build them with
//! `cargo doc --document-private-items`, which `.ci/run` checks for broken links.

#![forbid(unsafe_code)]
// Public items name the private ones they rest on; the docs are built with them (above).
#![allow(rustdoc::private_intra_doc_links)]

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
