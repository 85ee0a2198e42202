//! The Markdown report of `rodchain bench`.

use std::fmt::Write;

use super::plots::Figure;
use super::summary::{accuracy_against_cost, cheapest, Range};
use super::{tables, Claim, Results};

/// `x` in a table: three significant digits in scientific notation.
pub(crate) fn e(x: f64) -> String {
    format!("{x:.2e}")
}

/// Seconds as milliseconds.
pub(crate) fn ms(seconds: f64) -> String {
    format!("{:.3}", seconds * 1e3)
}

pub(crate) fn opt(x: Option<f64>, f: impl Fn(f64) -> String) -> String {
    x.map_or_else(|| "—".into(), f)
}

fn slope(x: Option<f64>) -> String {
    opt(x, |s| format!("{s:.2}"))
}

/// The whole report.
pub(crate) fn report(results: &Results) -> String {
    let mut out = String::new();
    header(&mut out, results);
    if let Some(claim) = &results.claim {
        claim_section(&mut out, claim);
    }
    accuracy_against_cost(&mut out, results);
    summary(&mut out, results);
    slopes(&mut out, results);
    tolerance(&mut out, results);
    dense(&mut out, results);
    iteration(&mut out, results);
    for problem in &results.problems {
        tables::sweep_section(&mut out, problem);
    }
    out
}

fn header(out: &mut String, r: &Results) {
    let _ = writeln!(out, "# rodchain bench\n");
    let _ = writeln!(
        out,
        "`{}` — {}; rodchain {}. Every figure below was measured in this one run, so ratios \
         between rows are comparable; absolute times vary from machine to machine and run to \
         run.\n",
        r.command, r.machine, r.version
    );
    let _ = writeln!(
        out,
        "- Timings: the best of k = {} runs (a run over 0.25 s is timed once; the least time, since \
         other work on the machine only adds to it); solver \
         defaults without the stability check (`assess_stability: false`; `rodchain solve` \
         runs it after the solve). *Cold*: from the straight rod. *Warm step*: from the cold \
         solution after a small boundary move (loads and weight ×1.01, a held tip 1e-3·L \
         along x). *Pair*: `solve_richardson`, a cold solve at n and one at 2n started from it.",
        r.repeats
    );
    let _ = writeln!(
        out,
        "- Errors are dimensionless: positions over L (the case's `rod.length`), forces over \
         EI/L², moments over EI/L. The *headline* error is what `tolerance` controls: the tip \
         position for a tip load, the free end beyond a guide, the centreline where the tip \
         is clamped. *Shape*: the largest centreline error at the element boundaries. \
         *Wrench*: the larger of the two end wrenches' errors."
    );
    let _ = writeln!(out, "- n swept: {:?}.", r.segments);
    match &r.user_case {
        Some(case) => {
            let _ = writeln!(
                out,
                "- **Reference: a high-n solve, not an exact answer.** `{case}` has no closed \
                 form here; each model is measured against its own Richardson pair (1600, \
                 3200), whose error is about that of the pair (400, 800) over 256. Errors \
                 below it are not resolved.\n"
            );
        }
        None => {
            let _ = writeln!(
                out,
                "- References: exact answers from the `rodchain-reference` crate, which shares \
                 no code with the solver (each problem names its own below).\n"
            );
        }
    }
    for figure in [Figure::ErrorVsN, Figure::TimeVsN, Figure::ErrorVsTime] {
        let _ = writeln!(out, "![{}]({})\n", figure.file(), figure.file());
    }
}

fn claim_section(out: &mut String, c: &Claim) {
    let _ = writeln!(out, "## Tolerance against plain n = {}\n", c.plain_segments);
    let pair = c.pair.map_or_else(
        || "a plain solve".into(),
        |(a, b)| format!("the pair ({a}, {b})"),
    );
    let _ = writeln!(
        out,
        "{} ({}): `tolerance` {:e} chose {pair}, {} ·L off the exact answer, in {} ms; plain \
         n = {} is {} ·L off in {} ms: **{:.1}× less time** for {}.\n",
        c.problem,
        c.model,
        c.tolerance,
        e(c.tolerance_error),
        ms(c.tolerance_seconds),
        c.plain_segments,
        e(c.plain_error),
        ms(c.plain_seconds),
        c.plain_seconds / c.tolerance_seconds,
        if c.tolerance_error <= c.tolerance {
            "the tolerance met"
        } else {
            "**the tolerance missed**"
        }
    );
}

fn summary(out: &mut String, r: &Results) {
    let targets = [1e-3, 1e-4, 1e-5, 1e-6];
    let _ = writeln!(out, "## Every model: which n for which accuracy\n");
    let _ = writeln!(
        out,
        "The cheapest swept solve whose headline error is at most the target: plain n, or a \
         Richardson pair (n, 2n); time in ms (cold). — : not reached in the sweep.\n"
    );
    let mut head = "| problem | model |".to_string();
    let mut rule = "|---|---|".to_string();
    for t in targets {
        let _ = write!(head, " {t:.0e}: plain n (ms) | {t:.0e}: pair (ms) |");
        rule.push_str("---:|---:|");
    }
    let _ = writeln!(out, "{head}\n{rule}");
    for p in &r.problems {
        for s in &p.series {
            let mut line = format!("| {} | {} |", p.name, s.model);
            for t in targets {
                for pairs in [false, true] {
                    let cell = cheapest(s, t, pairs)
                        .map_or_else(|| "—".into(), |(n, secs)| format!("{n} ({})", ms(secs)));
                    let _ = write!(line, " {cell} |");
                }
            }
            let _ = writeln!(out, "{line}");
        }
    }
    let _ = writeln!(out);
}

fn slopes(out: &mut String, r: &Results) {
    let _ = writeln!(out, "## Fitted slopes (log-log, least squares)\n");
    let _ = writeln!(
        out,
        "Plain error against n over every n swept; pair error against its coarse n over \
         n ≤ 40 (larger pairs reach the floor that the Newton tolerance, 1e-10 of the scaled \
         residual, leaves near 1e-11 to 1e-8·L: see the sweeps); time against n over n ≥ 40. \
         Second order is −2, fourth order −4, O(N) time +1.\n"
    );
    let _ = writeln!(
        out,
        "| problem | model | error | pair error | cold time | warm-step time |"
    );
    let _ = writeln!(out, "|---|---|---:|---:|---:|---:|");
    for p in &r.problems {
        for s in &p.series {
            let sl = &s.slopes;
            let _ = writeln!(
                out,
                "| {} | {} | {} | {} | {} | {} |",
                p.name,
                s.model,
                slope(sl.error),
                slope(sl.extrapolated_error),
                slope(sl.cold_time),
                slope(sl.warm_time)
            );
        }
    }
    let _ = writeln!(out);
}

fn tolerance(out: &mut String, r: &Results) {
    let _ = writeln!(
        out,
        "## `tolerance`: n and extrapolation chosen, estimate against truth\n"
    );
    let _ = writeln!(
        out,
        "`solve_to_tolerance` on every problem and model; *estimated* is the \
         `estimated_error` that `rodchain solve` reports, *true* the headline error against \
         the reference.\n"
    );
    let _ = writeln!(out, "| problem | model | tolerance | extrapolation | n | pair | estimated | true | estimated / true | time (ms) | iterations |");
    let _ = writeln!(out, "|---|---|---:|---|---:|---|---:|---:|---:|---:|---:|");
    for p in &r.problems {
        for t in &p.tolerance {
            let pair = t
                .pair
                .map_or_else(|| "—".into(), |(a, b)| format!("({a}, {b})"));
            let _ = writeln!(
                out,
                "| {} | {} | {:.0e} | {} | {} | {pair} | {} | {} | {:.2} | {} | {} |",
                p.name,
                t.model,
                t.tolerance,
                if t.extrapolation_allowed {
                    "allowed"
                } else {
                    "never"
                },
                t.segments,
                e(t.estimated),
                e(t.error),
                t.ratio,
                ms(t.seconds),
                t.iterations
            );
        }
        for f in &p.tolerance_failures {
            let _ = writeln!(out, "\n{}: {f}", p.name);
        }
    }
    let runs: Vec<_> = r.problems.iter().flat_map(|p| &p.tolerance).collect();
    let worst = runs
        .iter()
        .map(|t| t.ratio.max(1.0 / t.ratio))
        .fold(1.0, f64::max);
    let met = runs.iter().filter(|t| t.error <= t.tolerance).count();
    let _ = writeln!(
        out,
        "\n{} runs, {met} of which met their tolerance; the estimate is within a factor \
         {worst:.2} of the true error in every row.\n",
        runs.len()
    );
}

fn dense(out: &mut String, r: &Results) {
    let _ = writeln!(out, "## Structured O(N) against the dense O(N³) oracle\n");
    let _ = writeln!(
        out,
        "The same cold solve with `LinearSolver::Structured` (best of k) and `LinearSolver::Dense` \
         (one run), up to the n where a dense solve takes over 0.25 s.\n"
    );
    let _ = writeln!(
        out,
        "| problem | model | n | N | structured (ms) | dense (ms) | dense / structured |"
    );
    let _ = writeln!(out, "|---|---|---:|---:|---:|---:|---:|");
    for p in &r.problems {
        for s in &p.series {
            for row in s.rows.iter().filter(|r| r.dense_seconds.is_some()) {
                let d = row.dense_seconds.unwrap_or(f64::NAN);
                let _ = writeln!(
                    out,
                    "| {} | {} | {} | {} | {} | {} | {:.1} |",
                    p.name,
                    s.model,
                    row.n,
                    row.coordinates,
                    ms(row.cold_seconds),
                    ms(d),
                    d / row.cold_seconds
                );
            }
        }
    }
    let _ = writeln!(out);
}

fn iteration(out: &mut String, r: &Results) {
    let _ = writeln!(
        out,
        "## One Newton iteration against one forward-kinematics pass\n"
    );
    let _ = writeln!(
        out,
        "Per model, on the first problem that has it: the cold solve's time over its \
         iterations (line-search evaluations included) against one `Chain::forward` at the \
         solution (batched, best of 5).\n"
    );
    let _ = writeln!(out, "| problem | model | n | N | iterations | per iteration (µs) | forward pass (µs) | iteration / forward |");
    let _ = writeln!(out, "|---|---|---:|---:|---:|---:|---:|---:|");
    let mut seen: Vec<&str> = Vec::new();
    let mut ratios = Range::default();
    for p in &r.problems {
        for s in &p.series {
            if seen.contains(&s.model) {
                continue;
            }
            seen.push(s.model);
            for row in &s.rows {
                let per = row.cold_seconds / row.iterations.max(1) as f64;
                ratios.add(per / row.forward_seconds);
                let _ = writeln!(
                    out,
                    "| {} | {} | {} | {} | {} | {:.1} | {:.2} | {:.1} |",
                    p.name,
                    s.model,
                    row.n,
                    row.coordinates,
                    row.iterations,
                    per * 1e6,
                    row.forward_seconds * 1e6,
                    per / row.forward_seconds
                );
            }
        }
    }
    let rows = r
        .problems
        .iter()
        .flat_map(|p| &p.series)
        .flat_map(|s| &s.rows);
    let (mut iterations, mut share) = (Range::default(), Range::default());
    for row in rows {
        iterations.add(row.warm_iterations as f64);
        share.add(100.0 * row.warm_seconds / row.cold_seconds);
    }
    let _ = writeln!(
        out,
        "\nOne iteration costs {:.1} to {:.1} forward passes in this table. Warm steps after \
         the small move, on every problem and model: {:.0} to {:.0} Newton iterations, \
         {:.0} % to {:.0} % of the cold solve's time.\n",
        ratios.lo, ratios.hi, iterations.lo, iterations.hi, share.lo, share.hi
    );
}
