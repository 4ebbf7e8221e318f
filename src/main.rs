//! The `morphcut` command line: parses arguments, calls the library, maps errors to exit codes.

use clap::{Parser, Subcommand};
use morphcut::commands::{self, Accuracy, Adjust, BuildOptions, DxfVersion, Format, TargetKind};
use morphcut::export::guide::Paper;
use std::path::PathBuf;
use std::process::ExitCode;

/// From a Morph origami-string design to a checked, snapping prototype.
#[derive(Parser)]
#[command(name = "morphcut", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Check that the cell snaps: stable states, barrier, snap forces and band limits.
    ///
    /// Exit codes: 0 bistable, 3 valid but not bistable, 2 invalid design or usage, 1 other.
    Check {
        /// Design file (TOML); the embedded default (the paper's prototype) when omitted.
        design: Option<PathBuf>,
        /// Print the report as JSON.
        #[arg(long)]
        json: bool,
        /// How hard the analysis works (see docs/accuracy.md).
        #[arg(long, value_enum, default_value_t)]
        accuracy: Accuracy,
    },
    /// Check the cell, then write its layered prototype as laser-cutter files.
    ///
    /// Refuses (exit 3) to write a cell that would not snap, unless --force is given.
    Build {
        /// Design file (TOML); the embedded default (the paper's prototype) when omitted.
        design: Option<PathBuf>,
        /// Output folder [default: morphcut-out/<design name>].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Formats to write, comma-separated.
        #[arg(long, value_delimiter = ',', default_value = "svg,dxf,pdf,fold")]
        format: Vec<Format>,
        /// DXF dialect.
        #[arg(long, value_enum, default_value_t)]
        dxf_version: DxfVersion,
        /// Write the files even if the cell would not snap.
        #[arg(long)]
        force: bool,
        /// Paper size of the assembly guide.
        #[arg(long, value_enum, default_value_t)]
        paper: Paper,
        /// How hard the analysis works (see docs/accuracy.md).
        #[arg(long, value_enum, default_value_t)]
        accuracy: Accuracy,
    },
    /// Draw the energy landscape, force, Poisson's ratio and key frames of the cell.
    Plot {
        /// Design file (TOML); the embedded default when omitted.
        design: Option<PathBuf>,
        /// Output picture; the format follows the extension (.svg) [default: morphcut-out/<name>-landscape.svg].
        #[arg(long)]
        out: Option<PathBuf>,
        /// How hard the analysis works (see docs/accuracy.md).
        #[arg(long, value_enum, default_value_t)]
        accuracy: Accuracy,
    },
    /// Sweep one or two design keys over a grid of full stability analyses, in parallel.
    Sweep {
        /// Design file (TOML); the embedded default when omitted.
        design: Option<PathBuf>,
        /// KEY=FROM:TO:COUNT, e.g. strings.modulus=0.1:20:200; once or twice.
        #[arg(long = "vary", value_parser = commands::parse_axis, required = true)]
        vary: Vec<commands::Axis>,
        /// Output folder [default: morphcut-out/<design name>-sweep].
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Simulate the cell with compliant panels (bar-and-hinge), only the effects a scene lists.
    ///
    /// Writes the energy, each effect's share and the reaction force against L (CSV), a plot
    /// over the analytical curves (SVG) and FOLD frames of the deformed cell.
    Simulate {
        /// Scene: a scene file (design = "...") or a design with a [simulation] table; the
        /// embedded default (Fig. 4 on the paper's prototype) when omitted.
        scene: Option<PathBuf>,
        /// Output folder [default: morphcut-out/<design name>-simulation].
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Find the band length, stiffness or cross-section that gives a target barrier or force.
    ///
    /// Exit codes: 0 target reached, 3 not reachable (the closest value is reported).
    Tune {
        /// Design file (TOML); the embedded default when omitted.
        design: Option<PathBuf>,
        /// barrier=N*mm, reverse_barrier=N*mm or snap_force=N.
        #[arg(long, value_parser = commands::parse_target)]
        target: (TargetKind, f64),
        /// The design key to adjust.
        #[arg(long, value_enum, default_value = "strings.rest_length")]
        adjust: Adjust,
        /// Write the tuned design here (comments and key order kept); never over an existing file.
        #[arg(long)]
        out: Option<PathBuf>,
        /// How hard the analysis works (see docs/accuracy.md).
        #[arg(long, value_enum, default_value_t)]
        accuracy: Accuracy,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Check { design, json, accuracy } => commands::load_design(design.as_deref())
            .and_then(|design| commands::check(&design, *json, &accuracy.settings(), &mut std::io::stdout().lock()))
            .and_then(
                |report| if report.bistable { Ok(()) } else { Err(morphcut::Error::NotBistable(report.verdict)) },
            ),
        Command::Build { design, out, format, dxf_version, force, paper, accuracy } => {
            let options = BuildOptions {
                out: out.clone(),
                formats: format.clone(),
                dxf_version: *dxf_version,
                force: *force,
                paper: *paper,
                accuracy: *accuracy,
            };
            commands::load_design(design.as_deref())
                .and_then(|design| commands::build(&design, &options, &mut std::io::stdout().lock()).map(drop))
        }
        Command::Plot { design, out, accuracy } => commands::load_design(design.as_deref()).and_then(|design| {
            let path = out
                .clone()
                .unwrap_or_else(|| PathBuf::from("morphcut-out").join(format!("{}-landscape.svg", design.name)));
            commands::plot(&design, &path, &accuracy.settings(), &mut std::io::stdout().lock())
        }),
        Command::Sweep { design, vary, out } => {
            commands::load_design_source(design.as_deref()).and_then(|(design, source)| {
                let dir =
                    out.clone().unwrap_or_else(|| PathBuf::from("morphcut-out").join(format!("{}-sweep", design.name)));
                commands::sweep(&design, &source, vary, &dir, &mut std::io::stdout().lock())
            })
        }
        Command::Simulate { scene, out } => commands::load_scene(scene.as_deref()).and_then(|(design, scene)| {
            let dir = out
                .clone()
                .unwrap_or_else(|| PathBuf::from("morphcut-out").join(format!("{}-simulation", design.name)));
            commands::simulate(&design, &scene, &dir, &mut std::io::stdout().lock()).map(drop)
        }),
        Command::Tune { design, target, adjust, out, accuracy } => commands::load_design_source(design.as_deref())
            .and_then(|(design, source)| {
                let (kind, value) = *target;
                let mut stdout = std::io::stdout().lock();
                commands::tune(
                    &design,
                    &source,
                    kind,
                    value,
                    *adjust,
                    out.as_deref(),
                    &accuracy.settings(),
                    &mut stdout,
                )
                .map(drop)
            }),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("morphcut: {err}");
            ExitCode::from(err.exit_code())
        }
    }
}
