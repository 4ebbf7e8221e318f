//! The `morphcut` command line: parses arguments, calls the library, maps errors to exit codes.

use clap::{Parser, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use morphcut::commands::{self, BuildOptions, TargetKind};
use morphcut::simulation::RunProgress;
use std::io::{IsTerminal, Write};
use std::ops::ControlFlow;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};

/// Set by Ctrl-C during `simulate`: the run stops after the increment it is solving and writes
/// nothing. Once the outputs are being written, they are written whole.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// A file format `build` can write.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Format {
    /// SVG sheets in mm.
    Svg,
    /// DXF sheets (R2000 by default).
    Dxf,
    /// PDF sheets at 1:1, tiled on home paper, and the assembly guide.
    Pdf,
    /// FOLD 1.2 of the assembled cell, for origami tools.
    Fold,
    /// NAME-viewer.html: the cell in 3D along its folding path, in a browser.
    Html,
}

/// Which DXF dialect to write.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
enum DxfVersion {
    /// LWPOLYLINE, $INSUNITS = 4 (mm), $MEASUREMENT = 1.
    #[default]
    R2000,
    /// POLYLINE/VERTEX/SEQEND, for shops that ask for R12.
    R12,
}

/// The paper the guide and the tiled sheets are printed on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
enum Paper {
    /// ISO A4, 210 x 297 mm.
    #[default]
    A4,
    /// US Letter, 8.5 x 11 in.
    Letter,
}

/// How hard the analysis works (see docs/accuracy.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
enum Accuracy {
    /// Fewer samples, looser refinement.
    Fast,
    /// The study's recommendation.
    #[default]
    Default,
    /// Dense samples, refinement to full double precision.
    Exact,
}

/// The design key `tune` adjusts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Adjust {
    /// strings.rest_length (mm).
    #[value(name = "strings.rest_length")]
    RestLength,
    /// strings.modulus (MPa).
    #[value(name = "strings.modulus")]
    Modulus,
    /// strings.area (mm^2).
    #[value(name = "strings.area")]
    Area,
}

impl From<Format> for commands::Format {
    fn from(format: Format) -> Self {
        match format {
            Format::Svg => commands::Format::Svg,
            Format::Dxf => commands::Format::Dxf,
            Format::Pdf => commands::Format::Pdf,
            Format::Fold => commands::Format::Fold,
            Format::Html => commands::Format::Html,
        }
    }
}

impl From<DxfVersion> for commands::DxfVersion {
    fn from(version: DxfVersion) -> Self {
        match version {
            DxfVersion::R2000 => commands::DxfVersion::R2000,
            DxfVersion::R12 => commands::DxfVersion::R12,
        }
    }
}

impl From<Paper> for morphcut::export::guide::Paper {
    fn from(paper: Paper) -> Self {
        match paper {
            Paper::A4 => morphcut::export::guide::Paper::A4,
            Paper::Letter => morphcut::export::guide::Paper::Letter,
        }
    }
}

impl Accuracy {
    fn settings(self) -> morphcut::mechanics::AnalysisSettings {
        match self {
            Accuracy::Fast => commands::Accuracy::Fast,
            Accuracy::Default => commands::Accuracy::Default,
            Accuracy::Exact => commands::Accuracy::Exact,
        }
        .settings()
    }
}

impl From<Adjust> for commands::Adjust {
    fn from(adjust: Adjust) -> Self {
        match adjust {
            Adjust::RestLength => commands::Adjust::RestLength,
            Adjust::Modulus => commands::Adjust::Modulus,
            Adjust::Area => commands::Adjust::Area,
        }
    }
}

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
    /// Exit codes: 0 bistable, 3 valid but not bistable, 2 invalid design, scene or usage, 1 other.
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
        #[arg(long, value_delimiter = ',', default_value = "svg,dxf,pdf,fold,html")]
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
    /// Draw the energy landscape, force, Poisson's ratio and key frames of the cell (a sheet: its energy and force, a curve per class of branch patterns).
    Plot {
        /// Design file (TOML); the embedded default when omitted.
        design: Option<PathBuf>,
        /// Output picture; the format follows the extension (.svg or .png) [default: morphcut-out/<name>-landscape.svg].
        #[arg(long)]
        out: Option<PathBuf>,
        /// How hard the analysis works (see docs/accuracy.md).
        #[arg(long, value_enum, default_value_t)]
        accuracy: Accuracy,
    },
    /// Write the viewer page alone: the cell (or sheet) in 3D along its folding path, with its
    /// energy and force, for a browser, from disk.
    View {
        /// Design file (TOML), or with --scene a scene; the embedded default when omitted.
        design: Option<PathBuf>,
        /// Simulate the scene (a scene file or a design with a [simulation] table) and show its
        /// frames: the bar-and-hinge shape at every increment, with the effects' energies.
        #[arg(long)]
        scene: bool,
        /// Output page (.html) [default: morphcut-out/<name>-viewer.html].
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
    /// Simulate the cell or sheet with compliant panels (bar-and-hinge), only the effects a
    /// scene lists.
    ///
    /// Writes the energy, each effect's share and the reaction force against L (CSV; on a sheet,
    /// each row's reverted cells), a plot over the analytical curves (SVG), FOLD frames of the
    /// deformed cell or sheet and its viewer page. Ctrl-C stops it, writing nothing.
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
        /// On a sheet: the stable state aimed at, by its reverted rows, from 1 (e.g. 1,3).
        #[arg(long, value_delimiter = ',', value_parser = commands::parse_row)]
        state: Option<Vec<usize>>,
        /// On a sheet: adjust this row's bands (from 1, as on the pieces) instead of every row's.
        #[arg(long, value_parser = commands::parse_row)]
        row: Option<usize>,
        /// Write the tuned design here (comments and key order kept); never over an existing file.
        #[arg(long)]
        out: Option<PathBuf>,
        /// How hard the analysis works (see docs/accuracy.md).
        #[arg(long, value_enum, default_value_t)]
        accuracy: Accuracy,
    },
}

/// Standard output for the commands. A write that fails (a closed pipe, a full disk) does not
/// change what the command does or its exit code: the first failure is kept, and reported on
/// standard error when the command ends, unless it was a closed pipe (`morphcut check | head -1`).
struct Console {
    stdout: std::io::Stdout,
    failure: Option<std::io::Error>,
}

impl Write for Console {
    fn write(&mut self, bytes: &[u8]) -> std::io::Result<usize> {
        if self.failure.is_none()
            && let Err(err) = self.stdout.write_all(bytes)
        {
            self.failure = Some(err);
        }
        Ok(bytes.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        if self.failure.is_none()
            && let Err(err) = self.stdout.flush()
        {
            self.failure = Some(err);
        }
        Ok(())
    }
}

/// Runs `command` with a progress bar on standard error when it is a terminal; quiet when piped.
fn with_progress<T>(command: impl FnOnce(commands::Progress) -> T) -> T {
    let bar = if std::io::stderr().is_terminal() { ProgressBar::new(0) } else { ProgressBar::hidden() };
    let result = command(&|done, total| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    });
    bar.finish_and_clear();
    result
}

/// Runs `simulate` with a progress bar showing the increment and the energy on a terminal, and
/// Ctrl-C stopping it at the next increment.
fn with_simulation_progress<T>(command: impl FnOnce(morphcut::simulation::Watch) -> T) -> T {
    if let Err(err) = ctrlc::set_handler(|| INTERRUPTED.store(true, Ordering::SeqCst)) {
        report(format_args!("morphcut: Ctrl-C will not stop this run cleanly: {err}"));
    }
    let bar = if std::io::stderr().is_terminal() { ProgressBar::new(0) } else { ProgressBar::hidden() };
    if let Ok(style) = ProgressStyle::with_template("{bar:40} increment {pos}/{len}, energy {msg}") {
        bar.set_style(style);
    }
    let result = command(&mut |progress: RunProgress| {
        bar.set_length(progress.total as u64);
        bar.set_position(progress.done as u64);
        bar.set_message(format!("{:.4} N*mm", progress.energy));
        if INTERRUPTED.load(Ordering::SeqCst) { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
    });
    bar.finish_and_clear();
    result
}

/// Writes to standard error, ignoring a stream that cannot take it.
fn report(message: std::fmt::Arguments) {
    let _ = writeln!(std::io::stderr(), "{message}");
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(err) => {
            let _ = err.print();
            return ExitCode::from(u8::try_from(err.exit_code()).unwrap_or(2));
        }
    };
    let mut console = Console { stdout: std::io::stdout(), failure: None };
    let result = run(&cli, &mut console);
    let _ = console.flush();
    if let Some(err) = console.failure.filter(|err| err.kind() != std::io::ErrorKind::BrokenPipe) {
        report(format_args!("morphcut: standard output: {err}"));
    }
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            report(format_args!("morphcut: {err}"));
            ExitCode::from(err.exit_code())
        }
    }
}

fn run(cli: &Cli, console: &mut Console) -> Result<(), morphcut::Error> {
    match &cli.command {
        Command::Check { design, json, accuracy } => commands::load_design(design.as_deref())
            .and_then(|design| commands::check(&design, *json, &accuracy.settings(), console))
            .and_then(|report| {
                if report.snaps() {
                    Ok(())
                } else if report.bistable {
                    Err(morphcut::Error::NotBistable("as built, the cell does not snap (see the report)".into()))
                } else {
                    Err(morphcut::Error::NotBistable(report.verdict))
                }
            }),
        Command::Build { design, out, format, dxf_version, force, paper, accuracy } => {
            let options = BuildOptions {
                out: out.clone(),
                formats: format.iter().map(|&f| f.into()).collect(),
                dxf_version: (*dxf_version).into(),
                force: *force,
                paper: (*paper).into(),
                settings: accuracy.settings(),
            };
            commands::load_design(design.as_deref())
                .and_then(|design| commands::build(&design, &options, console).map(drop))
        }
        Command::Plot { design, out, accuracy } => commands::load_design(design.as_deref()).and_then(|design| {
            let path = out
                .clone()
                .unwrap_or_else(|| PathBuf::from("morphcut-out").join(format!("{}-landscape.svg", design.name())));
            commands::plot(&design, &path, &accuracy.settings(), console)
        }),
        Command::View { design, scene: true, out, .. } => {
            commands::load_scene(design.as_deref()).and_then(|(design, scene)| {
                let path = out.clone().unwrap_or_else(|| {
                    PathBuf::from("morphcut-out").join(format!("{}-simulation-viewer.html", design.name()))
                });
                commands::view_simulation(&design, &scene, &path, console)
            })
        }
        Command::View { design, scene: false, out, accuracy } => {
            commands::load_design(design.as_deref()).and_then(|design| {
                let path = out
                    .clone()
                    .unwrap_or_else(|| PathBuf::from("morphcut-out").join(format!("{}-viewer.html", design.name())));
                commands::view(&design, &path, &accuracy.settings(), console)
            })
        }
        Command::Sweep { design, vary, out } => {
            commands::load_design_source(design.as_deref()).and_then(|(design, source)| {
                let dir = out
                    .clone()
                    .unwrap_or_else(|| PathBuf::from("morphcut-out").join(format!("{}-sweep", design.name())));
                with_progress(|progress| commands::sweep(&design, &source, vary, &dir, progress, console))
            })
        }
        Command::Simulate { scene, out } => commands::load_scene(scene.as_deref()).and_then(|(design, scene)| {
            let dir = out
                .clone()
                .unwrap_or_else(|| PathBuf::from("morphcut-out").join(format!("{}-simulation", design.name())));
            with_simulation_progress(|watch| commands::simulate(&design, &scene, &dir, watch, console)).map(drop)
        }),
        Command::Tune { design, target, adjust, state, row, out, accuracy } => {
            commands::load_design_source(design.as_deref()).and_then(|(design, source)| {
                let (kind, target) = *target;
                let request =
                    commands::TuneRequest { kind, target, adjust: (*adjust).into(), row: *row, state: state.clone() };
                commands::tune(&design, &source, &request, out.as_deref(), &accuracy.settings(), console).map(drop)
            })
        }
    }
}
