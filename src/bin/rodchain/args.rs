//! The command line.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

/// Flexible rods as principal-axes chains, solved to quasi-static equilibrium.
#[derive(Debug, Parser)]
#[command(name = "rodchain", version)]
pub(crate) struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub(crate) command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub(crate) enum Command {
    /// Solve one JSON case and print one JSON result on stdout.
    ///
    /// Exit codes: 0 converged, 2 invalid input, 3 unreachable, 4 diverged, 5 unstable,
    /// 6 no equilibrium (a rod held by its contacts alone slides), 1 internal error (for
    /// example stdout not writable).
    Solve(SolveArgs),
    /// Step a URDF robot with flexible links (the rodchain extension) in a rapier world,
    /// print one record per printed step and a summary of the run on stderr.
    ///
    /// Exit codes: 0 every rod's last solve converged (a rod that failed in some steps and
    /// recovered is reported in its records and the summary), 4 some rod ended failed (or
    /// failed at all, with --fail-fast), 2 invalid input (the URDF file, a --target, a
    /// --ramp or the --trajectory file), 1 the output could not be written.
    #[cfg(feature = "urdf")]
    Simulate(SimulateArgs),
    /// Measure speed against error: sweep n for every element model of the reference
    /// problems (or of CASE.json, against a high-n solve) and write a Markdown report, the
    /// measurements as JSON and SVG plots to --out.
    ///
    /// Exit codes: 0 written, 2 invalid case file, 1 a reference failed or DIR not writable.
    Bench(BenchArgs),
}

/// `rodchain bench`.
#[derive(Debug, Args)]
pub(crate) struct BenchArgs {
    /// A case file (the JSON case format) to sweep instead of the reference problems.
    #[arg(value_name = "CASE.json")]
    pub(crate) case: Option<PathBuf>,
    /// The directory for report.md, results.json and the SVG plots (created if missing).
    #[arg(long, value_name = "DIR")]
    pub(crate) out: PathBuf,
    /// A small sweep (n = 5 to 40, each problem's first model, 3 runs per timing; seconds).
    #[arg(long)]
    pub(crate) quick: bool,
    /// Runs per timing, of which the best is reported [default: 5, or 3 with --quick].
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub(crate) repeats: Option<u64>,
    /// Show the progress bar even when stderr is not a terminal.
    #[arg(long)]
    pub(crate) progress: bool,
}

/// `rodchain solve`.
#[derive(Debug, Args)]
pub(crate) struct SolveArgs {
    /// The case file (the JSON case format), or `-` to read it from stdin.
    pub(crate) case: PathBuf,
    /// Indent the output JSON.
    #[arg(long)]
    pub(crate) pretty: bool,
    /// Also draw the solution into this SVG file: the centreline in two views (x–z, y–z)
    /// coloured by the von Mises stress over `rod.allowable_stress` (or in MPa without
    /// one), with a colour bar and the peak marked. The JSON on stdout is unchanged; a
    /// picture that cannot be written exits 1.
    #[arg(long, value_name = "FILE.svg")]
    pub(crate) svg: Option<PathBuf>,
}

/// The record formats of `rodchain simulate`.
#[cfg(feature = "urdf")]
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum Format {
    /// One header line, then one comma-separated line per record.
    Csv,
    /// One JSON object per line.
    Jsonl,
}

/// `rodchain simulate`.
#[cfg(feature = "urdf")]
#[derive(Debug, Args)]
pub(crate) struct SimulateArgs {
    /// The URDF file (with `<rodchain:flexible>` links).
    pub(crate) file: PathBuf,
    /// Steps to take.
    #[arg(long, default_value_t = 600)]
    pub(crate) steps: usize,
    /// The time step dt (s).
    #[arg(long, default_value_t = 1.0 / 60.0, value_parser = parse_positive)]
    pub(crate) dt: f64,
    /// Substeps per step (rapier's num_solver_iterations). The default is high because the
    /// rods' reactions on light links need it for converged impulse joints (docs/urdf-extension.md).
    #[arg(long, default_value_t = 32, value_parser = clap::value_parser!(u64).range(1..))]
    pub(crate) substeps: u64,
    /// Gauss–Seidel sweeps per substep (rapier's num_internal_pgs_iterations).
    #[arg(long, default_value_t = 8, value_parser = clap::value_parser!(u64).range(1..))]
    pub(crate) pgs: u64,
    /// Gravity in the world frame (m/s²), as gx,gy,gz.
    #[arg(long, default_value = "0,0,-9.81", value_parser = parse_gravity, allow_hyphen_values = true)]
    pub(crate) gravity: [f64; 3],
    /// A motor target, as joint=value (rad or m; rad/s or m/s for a velocity motor);
    /// repeatable.
    #[arg(long = "target", value_parser = parse_target)]
    pub(crate) targets: Vec<(String, f64)>,
    /// A motor target that moves linearly, as joint=value@seconds (from the joint's target
    /// at t = 0 to value at that time) or joint=value@start..end; repeatable (one per joint).
    #[arg(long = "ramp", value_parser = crate::simulate::parse_ramp)]
    pub(crate) ramps: Vec<crate::simulate::Ramp>,
    /// Motor targets from a CSV table: a header `time,joint,…`, then one line per waypoint
    /// (seconds, then one target per joint); linear between waypoints, held outside them.
    #[arg(long)]
    pub(crate) trajectory: Option<PathBuf>,
    /// Stop at the first step in which a rod fails to solve (exit code 4).
    #[arg(long)]
    pub(crate) fail_fast: bool,
    /// Add each rod's deformed shape to its records: the centreline points and the
    /// material frames at the element boundaries (JSON records only).
    #[arg(long)]
    pub(crate) shape: bool,
    /// Add each rod's section forces and stresses to its records: `sections` (the internal
    /// wrench at every cross-section, in its principal frame, with its von Mises stress) and
    /// `stress` (the largest von Mises stress, where, and the utilisation), JSON records
    /// only; and a line per rod with a section shape to the summary: its peak stress over
    /// the run (also printed without this flag for a rod with an `allowable_stress`).
    #[arg(long)]
    pub(crate) sections: bool,
    /// Add each rod's contacts with the world's colliders to its records: the collider (its
    /// URDF link), arc length, point, normal and force on the rod (JSON records only).
    #[arg(long)]
    pub(crate) contacts: bool,
    /// The record format.
    #[arg(long, value_enum, default_value_t = Format::Jsonl)]
    pub(crate) format: Format,
    /// Print every N-th step (the last step is always printed).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    pub(crate) every: u64,
    /// Write the records to this file instead of stdout.
    #[arg(long)]
    pub(crate) output: Option<PathBuf>,
    /// Show progress on stderr: a bar on a terminal (also shown there without this flag when
    /// there are more than 1000 steps), else a line every tenth of the run.
    #[arg(long)]
    pub(crate) progress: bool,
}

/// A positive finite number.
#[cfg(feature = "urdf")]
fn parse_positive(text: &str) -> Result<f64, String> {
    text.trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite() && *v > 0.0)
        .ok_or_else(|| format!("expected a positive number, got `{text}`"))
}

/// `gx,gy,gz` as three finite numbers.
#[cfg(feature = "urdf")]
fn parse_gravity(text: &str) -> Result<[f64; 3], String> {
    let values: Vec<f64> = text
        .split(',')
        .map(|s| {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("`{}` is not a finite number", s.trim()))
        })
        .collect::<Result<_, _>>()?;
    <[f64; 3]>::try_from(values)
        .map_err(|v| format!("expected three numbers gx,gy,gz, got {}", v.len()))
}

/// `joint=value`.
#[cfg(feature = "urdf")]
fn parse_target(text: &str) -> Result<(String, f64), String> {
    let (joint, value) = text
        .split_once('=')
        .ok_or_else(|| format!("expected joint=value, got `{text}`"))?;
    let value: f64 = value
        .trim()
        .parse()
        .ok()
        .filter(|v: &f64| v.is_finite())
        .ok_or_else(|| format!("`{}` is not a finite number", value.trim()))?;
    if joint.trim().is_empty() {
        return Err(format!("expected joint=value, got `{text}`"));
    }
    Ok((joint.trim().to_string(), value))
}
