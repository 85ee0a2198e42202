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
    /// 1 internal error (for example stdout not writable).
    Solve(SolveArgs),
}

/// `rodchain solve`.
#[derive(Debug, Args)]
pub(crate) struct SolveArgs {
    /// The case file (the JSON case format), or `-` to read it from stdin.
    pub(crate) case: PathBuf,
    /// Indent the output JSON.
    #[arg(long)]
    pub(crate) pretty: bool,
}
