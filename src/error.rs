//! The crate's error type and the exit code each kind of error maps to.

use crate::design::DesignError;
use std::path::PathBuf;

/// Everything that can stop a morphcut command.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The design file is invalid.
    #[error("{path}: {source}")]
    Design {
        /// Where the design came from (a path, or `"<embedded default>"`).
        path: String,
        /// What is wrong with it.
        source: DesignError,
    },
    /// The scene (a scene file, or a design's `[simulation]` table) is invalid.
    #[error("{path}: {}", source.headed("scene"))]
    Scene {
        /// Where the scene came from (a path, or `"<embedded default scene>"`).
        path: String,
        /// What is wrong with it.
        source: DesignError,
    },
    /// The analysis gave a number that is not finite: the design lies outside what morphcut
    /// models, and nothing is reported as if it were an answer.
    #[error(
        "{path}: the analysis gives a non-finite {what}; this design lies outside the range morphcut can model (see the README's design table)"
    )]
    NonFinite {
        /// Where the design came from.
        path: String,
        /// The dotted path of the number in the report.
        what: String,
    },
    /// The design is valid but the cell would not snap.
    #[error("{0}")]
    NotBistable(String),
    /// `tune` cannot reach its target; the message gives the closest value.
    #[error("{0}")]
    TargetUnreachable(String),
    /// The design cannot be fabricated as specified (a fabrication key to change).
    #[error("{0}")]
    Fabrication(#[from] crate::layers::FabricationError),
    /// The bar-and-hinge solver could not follow the loading.
    #[error("{0}")]
    Simulation(#[from] crate::simulation::SimulationError),
    /// The command line asks for something morphcut cannot do (the message names the option).
    #[error("{0}")]
    Usage(String),
    /// The output folder cannot take this output.
    #[error("{0}")]
    Output(String),
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
}

impl Error {
    /// The process exit code: 2 for an invalid design, scene or usage, 3 for a valid design that does
    /// not snap, or whose `tune` target cannot be reached, 130 for a run stopped by Ctrl-C (as a
    /// shell reports SIGINT), 1 for anything else.
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Design { .. }
            | Error::Scene { .. }
            | Error::Fabrication(_)
            | Error::Usage(_)
            | Error::NonFinite { .. } => 2,
            Error::NotBistable(_) | Error::TargetUnreachable(_) => 3,
            Error::Simulation(crate::simulation::SimulationError::Interrupted { .. }) => 130,
            Error::Io { .. } | Error::Output(_) | Error::Simulation(_) => 1,
        }
    }
}
