//! The report's per-problem sweep tables.

use std::fmt::Write;

use super::measure::Errors;
use super::report::{e, ms, opt};
use super::sweep::Row;
use super::ProblemResults;

/// The four error cells of a result.
fn errors_cells(errors: &Errors) -> String {
    format!(
        "{} | {} | {} | {}",
        e(errors.headline),
        opt(errors.tip, e),
        e(errors.wrench),
        e(errors.shape)
    )
}

/// One problem's section: its reference, and per model its sweep with the pairs.
pub(crate) fn sweep_section(out: &mut String, p: &ProblemResults) {
    let _ = writeln!(out, "## {}: {}\n", p.name, p.title);
    let _ = writeln!(
        out,
        "Reference: {}. Headline: {}.\n",
        p.reference,
        p.headline.words()
    );
    for s in &p.series {
        let _ = writeln!(out, "**{}**\n", s.model);
        let _ = writeln!(out, "| n | N | iterations | headline | tip | wrench | shape | cold (ms) | warm step (ms) | warm iterations | pair headline | pair tip | pair wrench | pair shape | pair (ms) |");
        let _ = writeln!(
            out,
            "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
        );
        for row in &s.rows {
            let _ = writeln!(out, "| {} |", row_cells(row));
        }
        for (n, why) in &s.failures {
            let _ = writeln!(out, "\nn = {n} did not solve: {why}");
        }
        let _ = writeln!(out);
    }
}

fn row_cells(row: &Row) -> String {
    let pair = row.extrapolated.as_ref().map_or_else(
        || "— | — | — | — | —".to_string(),
        |p| format!("{} | {}", errors_cells(&p.errors), ms(p.seconds)),
    );
    format!(
        "{} | {} | {} | {} | {} | {} | {} | {pair}",
        row.n,
        row.coordinates,
        row.iterations,
        errors_cells(&row.errors),
        ms(row.cold_seconds),
        ms(row.warm_seconds),
        row.warm_iterations
    )
}
