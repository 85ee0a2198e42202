//! `rodchain bench CASE.json`: the user's own case, swept for every element model it admits,
//! each against its own high-n solve: the Richardson pair (1600, 3200), reached from a
//! 50-element cold solve carried to the finer chains (an O(n⁻⁴) answer about 256 times closer
//! than the sweep's best pair, (400, 800)).

use std::path::Path;

use rodchain::case::{parse, validate, CaseError};
use rodchain::rod::ElementModel;
use rodchain::solve::{extrapolate, prolong, solve, Problem, Solution, TipCondition};

use super::measure::{Exact, Headline};
use super::problems::{BenchProblem, Run, ALL_MODELS};
use super::sweep::params;

/// The pair of the reference.
const REFERENCE: (usize, usize) = (1600, 3200);

/// Why a case cannot be benchmarked.
pub(crate) enum Error {
    /// The file cannot be read, or is not a valid case.
    Input(CaseError),
    /// Its reference solve failed.
    Reference(String),
}

/// The models `problem` admits: planar ones only for a planar case, inextensible ones only
/// where the tip position is free or guided; the case's own model first.
fn models(problem: &Problem) -> Vec<ElementModel> {
    let planar = problem.is_planar(1e-12);
    let held = matches!(problem.tip, TipCondition::Pose(_) | TipCondition::Pin(_));
    let mut out = vec![problem.model];
    out.extend(ALL_MODELS.iter().copied().filter(|m| {
        *m != problem.model && (planar || !m.is_planar()) && (!held || m.is_extensible())
    }));
    out
}

/// The reference answer of `problem`: R(1600, 3200).
fn reference(problem: &Problem) -> Result<Exact, String> {
    let params = params();
    let at = |segments: usize, from: Option<&Solution>| {
        let warm = from.and_then(|s| prolong(&s.state, problem.model, segments));
        let p = Problem {
            segments,
            ..*problem
        };
        solve(&p, &params, warm.as_ref())
            .map_err(|e| format!("{} n = {segments}: {e}", problem.model))
    };
    let start = at(50, None)?;
    let coarse = at(REFERENCE.0, Some(&start))?;
    let fine = at(REFERENCE.1, Some(&coarse))?;
    let e = extrapolate(&coarse, &fine).map_err(|e| e.to_string())?;
    let tip = e.end.unwrap_or(e.tip).translation.vector;
    Ok(Exact {
        tip,
        tip_wrench: e.tip_wrench,
        base_wrench: e.base_wrench,
        shape: e.shape.iter().map(|p| p.coords).collect(),
    })
}

/// The case at `path` as a bench problem.
pub(crate) fn problem(path: &Path) -> Result<BenchProblem, Error> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| {
        Error::Input(CaseError::Read {
            path: name.clone(),
            source,
        })
    })?;
    let case = parse(&text, &name).map_err(Error::Input)?;
    let valid = validate(&case).map_err(Error::Input)?;
    let problem = valid.problem;
    let mut runs = Vec::new();
    let mut skipped = String::new();
    for model in models(&problem) {
        let p = Problem { model, ..problem };
        match reference(&p) {
            Ok(exact) => runs.push(Run { problem: p, exact }),
            // the case's own model must solve; another that does not is left out, and said so
            Err(message) if model == problem.model => return Err(Error::Reference(message)),
            Err(message) => skipped.push_str(&format!("; {model} left out: {message}")),
        }
    }
    let stem = path
        .file_stem()
        .map_or_else(|| "case".into(), |s| s.to_string_lossy().into_owned());
    Ok(BenchProblem {
        title: case.name.clone().unwrap_or_else(|| stem.clone()),
        name: stem,
        reference: format!(
            "a high-n solve of the same model, the Richardson pair {REFERENCE:?} (not an exact answer){skipped}"
        ),
        headline: Headline::of(&problem.tip),
        runs,
    })
}
