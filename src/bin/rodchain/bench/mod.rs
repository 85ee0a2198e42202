//! `rodchain bench --out DIR [CASE.json]`: speed against error. Sweeps n for every element
//! model of the reference problems (or of the user's case, against a high-n solve), and
//! writes `report.md`, `summary.md` (the README's excerpt), `results.json` and three SVG
//! plots to DIR.
//!
//! One module per step: [`problems`] and [`case`] (what is solved, and its exact answer),
//! [`sweep`] (solving and timing, on [`measure`]'s errors and clocks), [`report`] and
//! [`plots`] and [`tables`] (what is written).

mod case;
mod measure;
mod plots;
mod problems;
mod report;
mod summary;
mod sweep;
mod tables;

use std::io::IsTerminal;
use std::path::Path;
use std::process::ExitCode;

use indicatif::{ProgressBar, ProgressStyle};
use rodchain::case::CaseError;
use rodchain::solve::{solve, solve_to_tolerance_with, Extrapolation, Problem};
use serde::Serialize;

use crate::args::BenchArgs;
use measure::{best_time, errors, Headline, View};
use plots::Figure;
use problems::BenchProblem;
use sweep::{Series, ToleranceRow};

/// n of the default sweep.
const SEGMENTS: [usize; 9] = [5, 10, 20, 40, 80, 100, 200, 400, 800];
/// n of `--quick`.
const QUICK_SEGMENTS: [usize; 4] = [5, 10, 20, 40];
/// Tolerances of the default run.
const TOLERANCES: [f64; 5] = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7];
/// Tolerances of `--quick`.
const QUICK_TOLERANCES: [f64; 2] = [1e-4, 1e-6];

/// Everything one run measured (also written as `results.json`).
#[derive(Serialize)]
pub(crate) struct Results {
    /// The command line, as a user would type it.
    pub(crate) command: String,
    /// The processor and its logical cores.
    pub(crate) machine: String,
    /// rodchain's version.
    pub(crate) version: &'static str,
    /// Runs per timing.
    pub(crate) repeats: usize,
    /// n swept.
    pub(crate) segments: Vec<usize>,
    /// The user's case file, when the sweep is of one.
    pub(crate) user_case: Option<String>,
    /// The tolerance against plain n claim (reference problems only).
    pub(crate) claim: Option<Claim>,
    /// One entry per problem.
    pub(crate) problems: Vec<ProblemResults>,
}

/// One problem's sweeps and tolerance runs.
#[derive(Serialize)]
pub(crate) struct ProblemResults {
    /// The problem's short name.
    pub(crate) name: String,
    /// What it is.
    pub(crate) title: String,
    /// Where its exact answer comes from.
    pub(crate) reference: String,
    /// What the headline error measures.
    pub(crate) headline: Headline,
    /// One sweep per model.
    pub(crate) series: Vec<Series>,
    /// The tolerance runs of every model.
    pub(crate) tolerance: Vec<ToleranceRow>,
    /// Tolerance runs that failed, and why.
    pub(crate) tolerance_failures: Vec<String>,
}

/// `tolerance` 1e-6 on the α = 10 cantilever against plain n = 400, in the same run.
#[derive(Serialize)]
pub(crate) struct Claim {
    /// The problem's title.
    pub(crate) problem: String,
    /// The element model.
    pub(crate) model: &'static str,
    /// The tolerance asked for (a fraction of L).
    pub(crate) tolerance: f64,
    /// `solve_to_tolerance`, best of k \[s\].
    pub(crate) tolerance_seconds: f64,
    /// Its true headline error.
    pub(crate) tolerance_error: f64,
    /// The n it returned.
    pub(crate) segments: usize,
    /// Its pair, when extrapolated.
    pub(crate) pair: Option<(usize, usize)>,
    /// The plain n compared with.
    pub(crate) plain_segments: usize,
    /// Its cold solve, best of k \[s\].
    pub(crate) plain_seconds: f64,
    /// Its true headline error.
    pub(crate) plain_error: f64,
}

/// Why a run wrote nothing.
enum Failure {
    /// The case file is invalid (exit code 2).
    Input(CaseError),
    /// A reference or a claim could not be computed (exit code 1).
    Internal(String),
    /// DIR could not be written (exit code 1).
    Output(String),
}

/// Runs `rodchain bench`.
pub(crate) fn run(args: &BenchArgs) -> ExitCode {
    match bench(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Input(error)) => {
            eprintln!("rodchain: invalid: {error}");
            ExitCode::from(2)
        }
        Err(Failure::Internal(message)) => {
            eprintln!("rodchain: bench failed: {message}");
            ExitCode::from(1)
        }
        Err(Failure::Output(message)) => {
            eprintln!("rodchain: cannot write the report: {message}");
            ExitCode::from(1)
        }
    }
}

fn bench(args: &BenchArgs) -> Result<(), Failure> {
    let repeats = args
        .repeats
        .map_or(if args.quick { 3 } else { 5 }, |k| k as usize);
    let segments: Vec<usize> = if args.quick {
        QUICK_SEGMENTS.to_vec()
    } else {
        SEGMENTS.to_vec()
    };
    let tolerances: &[f64] = if args.quick {
        &QUICK_TOLERANCES
    } else {
        &TOLERANCES
    };
    let mut problems = match &args.case {
        Some(path) => vec![case::problem(path).map_err(|e| match e {
            case::Error::Input(e) => Failure::Input(e),
            case::Error::Reference(m) => Failure::Internal(m),
        })?],
        None => problems::reference_problems().map_err(Failure::Internal)?,
    };
    if args.quick {
        for p in &mut problems {
            p.runs.truncate(1);
        }
    }
    let cells: usize = problems
        .iter()
        .map(|p| p.runs.len() * (segments.len() + 2 * tolerances.len()))
        .sum();
    let bar = progress(cells as u64, args.progress);
    let claim = match &args.case {
        None => Some(claim(&problems, repeats).map_err(Failure::Internal)?),
        Some(_) => None,
    };
    let results: Vec<ProblemResults> = problems
        .iter()
        .map(|p| measure_problem(p, &segments, tolerances, repeats, &bar))
        .collect();
    bar.finish_and_clear();
    let results = Results {
        command: command(args),
        machine: machine(),
        version: env!("CARGO_PKG_VERSION"),
        repeats,
        segments,
        user_case: args.case.as_ref().map(|p| p.display().to_string()),
        claim,
        problems: results,
    };
    write(&args.out, &results)
}

fn measure_problem(
    p: &BenchProblem,
    segments: &[usize],
    tolerances: &[f64],
    repeats: usize,
    bar: &ProgressBar,
) -> ProblemResults {
    bar.set_prefix(p.name.clone());
    let mut series = Vec::new();
    let mut tolerance = Vec::new();
    let mut tolerance_failures = Vec::new();
    for run in &p.runs {
        series.push(sweep::sweep(
            &run.problem,
            &run.exact,
            segments,
            repeats,
            bar,
        ));
        let (rows, failures) =
            sweep::tolerances(&run.problem, &run.exact, tolerances, repeats, bar);
        tolerance.extend(rows);
        tolerance_failures.extend(failures);
    }
    ProblemResults {
        name: p.name.clone(),
        title: p.title.clone(),
        reference: p.reference.clone(),
        headline: p.headline,
        series,
        tolerance,
        tolerance_failures,
    }
}

/// The claim: `tolerance` 1e-6 on the α = 10 cantilever (planar) against plain n = 400.
fn claim(problems: &[BenchProblem], repeats: usize) -> Result<Claim, String> {
    let p = problems
        .iter()
        .find(|p| p.name == "cantilever-a10")
        .ok_or("the α = 10 cantilever is missing")?;
    let run = &p.runs[0];
    let params = sweep::params();
    let plain_problem = Problem {
        segments: 400,
        ..run.problem
    };
    let (plain_seconds, plain) = best_time(repeats, || solve(&plain_problem, &params, None));
    let plain = plain.map_err(|e| format!("plain n = 400: {e}"))?;
    let (tolerance_seconds, result) = best_time(repeats, || {
        solve_to_tolerance_with(&run.problem, 1e-6, &params, Extrapolation::Allowed)
    });
    let (solution, resolution) = result.map_err(|e| format!("tolerance 1e-6: {e}"))?;
    let view = resolution
        .extrapolated
        .as_ref()
        .map_or_else(|| View::plain(&solution), View::extrapolated);
    Ok(Claim {
        problem: p.title.clone(),
        model: run.problem.model.name(),
        tolerance: 1e-6,
        tolerance_seconds,
        tolerance_error: errors(&view, &run.exact, &run.problem).headline,
        segments: resolution.segments,
        pair: resolution.extrapolated.as_ref().map(|e| e.segments),
        plain_segments: 400,
        plain_seconds,
        plain_error: errors(&View::plain(&plain), &run.exact, &plain_problem).headline,
    })
}

fn progress(cells: u64, forced: bool) -> ProgressBar {
    let bar = if forced || std::io::stderr().is_terminal() {
        ProgressBar::new(cells)
    } else {
        ProgressBar::hidden()
    };
    if let Ok(style) = ProgressStyle::with_template(
        "{bar:40} {pos}/{len} solves·n, {elapsed} ({eta} left) {prefix} {msg}",
    ) {
        bar.set_style(style);
    }
    bar
}

/// The command as typed (options that change the run, in a fixed order).
fn command(args: &BenchArgs) -> String {
    let mut words = vec!["rodchain bench".to_string()];
    if let Some(case) = &args.case {
        words.push(case.display().to_string());
    }
    if args.quick {
        words.push("--quick".into());
    }
    if let Some(k) = args.repeats {
        words.push(format!("--repeats {k}"));
    }
    words.push(format!("--out {}", args.out.display()));
    words.join(" ")
}

/// The processor's name (Linux) and the logical cores.
fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|text| {
            text.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|s| s.trim().to_string())
        })
        .unwrap_or_else(|| "an unknown processor".into());
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    format!("{cpu}, {cores} logical cores")
}

/// Renders everything, then writes DIR/{report.md, results.json, *.svg}.
fn write(dir: &Path, results: &Results) -> Result<(), Failure> {
    let mut files = vec![
        ("report.md".to_string(), report::report(results)),
        ("summary.md".to_string(), summary::summary(results)),
        (
            "results.json".to_string(),
            serde_json::to_string_pretty(results).map_err(|e| Failure::Internal(e.to_string()))?,
        ),
    ];
    for figure in [Figure::ErrorVsN, Figure::TimeVsN, Figure::ErrorVsTime] {
        let svg = plots::render(figure, &results.problems).map_err(Failure::Internal)?;
        files.push((figure.file().to_string(), svg));
    }
    let output =
        |e: std::io::Error, what: &Path| Failure::Output(format!("`{}`: {e}", what.display()));
    std::fs::create_dir_all(dir).map_err(|e| output(e, dir))?;
    for (name, text) in files {
        let path = dir.join(name);
        std::fs::write(&path, text).map_err(|e| output(e, &path))?;
    }
    eprintln!("rodchain: wrote {}", dir.join("report.md").display());
    Ok(())
}
