//! `summary.md`: the part of the report the README quotes, written so that it can be pasted
//! (by `scripts/figures`) rather than transcribed: the accuracy-against-cost table and one
//! paragraph of ranges over the whole run.

use std::fmt::Write;

use super::report::{e, ms};
use super::sweep::Series;
use super::Results;

/// The heading of the accuracy-against-cost section in the report.
const ACCURACY_HEADING: &str = "## Accuracy against cost";

/// The README's excerpt of the report.
pub(crate) fn summary(r: &Results) -> String {
    let mut table = String::new();
    accuracy_against_cost(&mut table, r);
    // the README gives the section its own heading
    let mut out = table
        .strip_prefix(ACCURACY_HEADING)
        .unwrap_or(&table)
        .trim_start()
        .to_string();
    let _ = writeln!(out, "{}", in_the_same_run(r));
    out
}

/// One paragraph: the tolerance claim, the tolerance runs, the fitted slopes, warm steps,
/// the cost of an iteration and the dense oracle, each as a range over the run.
fn in_the_same_run(r: &Results) -> String {
    let mut parts = Vec::new();
    if let Some(c) = &r.claim {
        let pair = c.pair.map_or_else(
            || format!("n = {}", c.segments),
            |(a, b)| format!("the pair ({a}, {b})"),
        );
        parts.push(format!(
            "`tolerance` {:e} on the {} chose {pair}, {}·L off the exact answer, in {} ms, \
             where plain n = {} is {}·L off in {} ms ({:.1}× less time).",
            c.tolerance,
            c.problem,
            e(c.tolerance_error),
            ms(c.tolerance_seconds),
            c.plain_segments,
            e(c.plain_error),
            ms(c.plain_seconds),
            c.plain_seconds / c.tolerance_seconds
        ));
    }
    let runs: Vec<_> = r.problems.iter().flat_map(|p| &p.tolerance).collect();
    if !runs.is_empty() {
        let met = runs.iter().filter(|t| t.error <= t.tolerance).count();
        let worst = runs
            .iter()
            .map(|t| t.ratio.max(1.0 / t.ratio))
            .fold(1.0, f64::max);
        parts.push(format!(
            "{met} of {} tolerance runs ({} problems, every model, with and without \
             extrapolation) met their tolerance, and the reported `estimated_error` is within \
             a factor {worst:.2} of the true error in every one.",
            runs.len(),
            r.problems.len()
        ));
    }
    let series: Vec<&Series> = r.problems.iter().flat_map(|p| &p.series).collect();
    let range = |f: &dyn Fn(&Series) -> Option<f64>, keep: &dyn Fn(&Series) -> bool| {
        let mut out = Range::default();
        for s in series.iter().filter(|s| keep(s)) {
            if let Some(x) = f(s) {
                out.add(x);
            }
        }
        (out.lo <= out.hi).then_some(out)
    };
    let span =
        |x: Option<Range>| x.map_or_else(|| "—".into(), |x| format!("{:.2} to {:.2}", x.lo, x.hi));
    let all = |_: &Series| true;
    let full = range(&|s| s.slopes.extrapolated_error, &|s| s.model == "full").map_or_else(
        String::new,
        |x| {
            format!(
                " (the `full` model's {:.2} to {:.2}: its shear joints add an odd term)",
                x.lo, x.hi
            )
        },
    );
    parts.push(format!(
        "Fitted slopes: plain errors {}, Richardson pairs {}{full}, cold-solve time {}.",
        span(range(&|s| s.slopes.error, &all)),
        span(range(&|s| s.slopes.extrapolated_error, &|s| s.model != "full")),
        span(range(&|s| s.slopes.cold_time, &all)),
    ));
    let rows = || series.iter().flat_map(|s| &s.rows);
    let (mut iterations, mut share, mut per) =
        (Range::default(), Range::default(), Range::default());
    for row in rows() {
        iterations.add(row.warm_iterations as f64);
        share.add(100.0 * row.warm_seconds / row.cold_seconds);
        per.add(row.cold_seconds / row.iterations.max(1) as f64 / row.forward_seconds);
    }
    if iterations.lo <= iterations.hi {
        parts.push(format!(
            "A warm step after a small move takes {:.0} to {:.0} Newton iterations, {:.0} % to \
             {:.0} % of the cold solve's time; one iteration of a cold solve costs {:.1} to \
             {:.1} forward-kinematics passes.",
            iterations.lo, iterations.hi, share.lo, share.hi, per.lo, per.hi
        ));
    }
    let dense = r.problems.first().and_then(|p| {
        let s = p.series.first()?;
        let row = s.rows.iter().rfind(|x| x.dense_seconds.is_some())?;
        Some((
            p.name.as_str(),
            s.model,
            row.n,
            row.dense_seconds? / row.cold_seconds,
        ))
    });
    if let Some((problem, model, n, ratio)) = dense {
        parts.push(format!(
            "On {problem} ({model}) at n = {n} the cold solve is {ratio:.0}× faster than with \
             the dense O(N³) oracle."
        ));
    }
    format!("In the same run: {}\n", parts.join(" "))
}

/// The cheapest swept result with a headline error at or below `target`: (label, seconds).
pub(crate) fn cheapest(series: &Series, target: f64, pairs: bool) -> Option<(String, f64)> {
    series
        .rows
        .iter()
        .filter_map(|r| {
            if pairs {
                let p = r.extrapolated.as_ref()?;
                (p.errors.headline <= target)
                    .then(|| (format!("({}, {})", p.segments.0, p.segments.1), p.seconds))
            } else {
                (r.errors.headline <= target).then(|| (r.n.to_string(), r.cold_seconds))
            }
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

/// The README's table: per problem (its first model), the cheapest plain solve and pair
/// reaching 1e-4 and 1e-6, and what `tolerance` did.
pub(crate) fn accuracy_against_cost(out: &mut String, r: &Results) {
    let targets = [1e-4, 1e-6];
    let _ = writeln!(out, "{ACCURACY_HEADING}\n");
    let _ = writeln!(
        out,
        "Each problem's first model. *plain n*: the cheapest swept cold solve whose headline \
         error is at most the target; *pair*: the cheapest Richardson pair (n, 2n); \
         *tolerance*: what `solve_to_tolerance` (`rodchain solve` with `tolerance`) chose \
         and took. Time in ms; — : not reached in the sweep.\n"
    );
    let mut head = "| problem | model |".to_string();
    let mut rule = "|---|---|".to_string();
    for t in targets {
        let _ = write!(
            head,
            " {t:.0e}: plain n (ms) | {t:.0e}: pair (ms) | {t:.0e}: tolerance (ms) |"
        );
        rule.push_str("---:|---:|---:|");
    }
    let _ = writeln!(out, "{head}\n{rule}");
    for p in &r.problems {
        let Some(s) = p.series.first() else { continue };
        let mut line = format!("| {} | {} |", p.name, s.model);
        for t in targets {
            for pairs in [false, true] {
                let cell = cheapest(s, t, pairs)
                    .map_or_else(|| "—".into(), |(n, secs)| format!("{n} ({})", ms(secs)));
                let _ = write!(line, " {cell} |");
            }
            let run = p
                .tolerance
                .iter()
                .find(|x| x.model == s.model && x.extrapolation_allowed && x.tolerance == t);
            let cell = run.map_or_else(
                || "—".into(),
                |x| {
                    let n = x
                        .pair
                        .map_or_else(|| x.segments.to_string(), |(a, b)| format!("({a}, {b})"));
                    format!("{n} ({})", ms(x.seconds))
                },
            );
            let _ = write!(line, " {cell} |");
        }
        let _ = writeln!(out, "{line}");
    }
    let _ = writeln!(out);
}

/// The smallest and largest of some values.
pub(crate) struct Range {
    /// The smallest.
    pub(crate) lo: f64,
    /// The largest.
    pub(crate) hi: f64,
}

impl Default for Range {
    fn default() -> Self {
        Self {
            lo: f64::INFINITY,
            hi: f64::NEG_INFINITY,
        }
    }
}

impl Range {
    pub(crate) fn add(&mut self, x: f64) {
        self.lo = self.lo.min(x);
        self.hi = self.hi.max(x);
    }
}
