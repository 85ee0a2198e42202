//! `rodchain`: the command line program of the case format (`rodchain solve CASE.json`),
//! of URDF robots with flexible links (`rodchain simulate ROBOT.urdf`), and of speed
//! against error (`rodchain bench --out DIR`).
//!
//! `solve`: stdout carries exactly one JSON object (the result, or `{"status": …,
//! "message": …}`); a failure's message goes to stderr as well.

mod args;
mod bench;
#[cfg(feature = "urdf")]
mod simulate;

use std::io::{Read, Write};
use std::process::ExitCode;

use clap::Parser;
use rodchain::case::{self, CaseError, CaseOutput};
use rodchain::solve::{SolveError, SolveParams};

use args::{Cli, Command, SolveArgs};

/// Why a run did not converge.
enum Failure {
    /// The case was rejected before any solve.
    Input(CaseError),
    /// The solve failed.
    Solve(SolveError),
    /// The result could not be written.
    Output(std::io::Error),
}

/// The one mapping from failures to exit codes.
fn exit_code(failure: Option<&Failure>) -> u8 {
    match failure {
        None => 0,
        Some(Failure::Output(_)) => 1,
        Some(Failure::Input(_)) | Some(Failure::Solve(SolveError::Invalid { .. })) => 2,
        Some(Failure::Solve(SolveError::Unreachable { .. })) => 3,
        Some(Failure::Solve(SolveError::Diverged { .. })) => 4,
        Some(Failure::Solve(SolveError::Unstable { .. })) => 5,
        Some(Failure::Solve(SolveError::NoEquilibrium { .. })) => 6,
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match &cli.command {
        Command::Solve(args) => solve(args),
        #[cfg(feature = "urdf")]
        Command::Simulate(args) => simulate::run(args),
        Command::Bench(args) => bench::run(args),
    }
}

/// `rodchain solve`.
fn solve(args: &SolveArgs) -> ExitCode {
    let (output, failure) = run_solve(args);
    let failure = match write_output(&output, args.pretty) {
        Ok(()) => failure,
        Err(error) => Some(Failure::Output(error)),
    };
    let failure = match (&args.svg, failure) {
        (Some(file), None) => {
            let title = args.case.display().to_string();
            case::section_picture::draw_case(&output, &title, file)
                .err()
                .map(|e| Failure::Output(std::io::Error::other(e)))
        }
        (Some(_), Some(failure)) => {
            eprintln!("rodchain: no picture drawn: the case did not converge");
            Some(failure)
        }
        (None, failure) => failure,
    };
    match &failure {
        Some(Failure::Input(error)) => eprintln!("rodchain: invalid: {error}"),
        Some(Failure::Solve(error)) => eprintln!("rodchain: {}: {error}", error.status()),
        Some(Failure::Output(error)) => eprintln!("rodchain: cannot write the output: {error}"),
        None => {}
    }
    ExitCode::from(exit_code(failure.as_ref()))
}

/// Reads, checks and solves the case; the output object and the failure, if any.
fn run_solve(args: &SolveArgs) -> (CaseOutput, Option<Failure>) {
    let valid = match read_case(args).and_then(|case| case::validate(&case)) {
        Ok(valid) => valid,
        Err(error) => {
            return (
                CaseOutput::invalid(error.to_string()),
                Some(Failure::Input(error)),
            )
        }
    };
    let outcome = case::solve_case(&valid, &SolveParams::default());
    let output = CaseOutput::of(&outcome);
    (output, outcome.result.err().map(Failure::Solve))
}

/// The parsed case from the file, or from stdin for `-`.
fn read_case(args: &SolveArgs) -> Result<case::Case, CaseError> {
    let path = args.case.display().to_string();
    let (text, source) = if path == "-" {
        let mut text = String::new();
        std::io::stdin()
            .read_to_string(&mut text)
            .map_err(|source| CaseError::Read {
                path: "<stdin>".into(),
                source,
            })?;
        (text, "<stdin>".to_string())
    } else {
        let text = std::fs::read_to_string(&args.case).map_err(|source| CaseError::Read {
            path: path.clone(),
            source,
        })?;
        (text, path)
    };
    case::parse(&text, &source)
}

/// Writes `output` as one JSON object and a newline to stdout.
fn write_output(output: &CaseOutput, pretty: bool) -> std::io::Result<()> {
    let mut stdout = std::io::stdout().lock();
    let written = if pretty {
        serde_json::to_writer_pretty(&mut stdout, output)
    } else {
        serde_json::to_writer(&mut stdout, output)
    };
    written.map_err(std::io::Error::from)?;
    writeln!(stdout)?;
    stdout.flush()
}
