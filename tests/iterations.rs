//! Cold Newton iterations of every shipped case (examples/cases, tests/data): each at most
//! its count when the energy-descent solver landed (the counts are deterministic, so any
//! regression shows), and over all of them the median at most 10 and none above 25.
//!
//! Counts: Newton (or energy-descent) iterations of the whole solve, every continuation
//! step, spring stage and stable-branch restart included (`Report::iterations`).
//! The hard cases (`tests/data/hard/`, `tests/hard_cases/`) are not reference cases: they may
//! take a stable-branch search of hundreds of iterations, bounded by the solve's budget.

use std::path::Path;

use rodchain::case::{parse, solve_case, validate};
use rodchain::solve::SolveParams;

/// (case file, the most iterations it may take from the straight rod).
const CASES: [(&str, usize); 19] = [
    ("examples/cases/cantilever-alpha-10.json", 5),
    ("examples/cases/ellipse-stress-allowable.json", 10),
    ("examples/cases/clamped-pose-with-gravity.json", 13),
    ("examples/cases/guide-paper-mechanism.json", 9),
    ("examples/cases/helix-1.5-turns.json", 16),
    ("tests/data/gravity-horizontal-cantilever.json", 2),
    ("tests/data/guide-fixed-guided.json", 9),
    ("tests/data/load-glass-fibre-paper.json", 19),
    ("tests/data/load-planar-alpha-10.json", 5),
    ("tests/data/load-planar-force-only.json", 4),
    ("tests/data/load-spatial-force-and-moment.json", 6),
    ("tests/data/pose-glass-fibre-paper.json", 13),
    ("tests/data/pose-inextensible-elastica-alpha-3.json", 10),
    ("tests/data/pose-one-loop-by-rotation-vector.json", 14),
    // a tolerance run counts every solve it takes: one from the straight rod at n = 8,
    // then each finer n warm from the last one prolonged
    ("tests/data/tolerance-alpha-10-extrapolated.json", 11),
    ("tests/data/tolerance-chooses-segments.json", 18),
    // with obstacles (the contact iteration's count: both stages of docs/contact.md §2, the
    // soft contacts' 5 and 6, then the local compliance's; on the floor the second stage
    // moves the lying part's forces between neighbouring nodes a few at a time)
    ("tests/data/contact-tip-on-wall.json", 6),
    ("tests/data/contact-heavy-rod-on-floor.json", 16),
    // rejected before any solve (unreachable): no iteration
    ("tests/data/pin-unreachable-1.5-length.json", 0),
];

fn iterations(file: &str) -> usize {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{file}: {e}"));
    let case = validate(&parse(&text, file).unwrap_or_else(|e| panic!("{e}")))
        .unwrap_or_else(|e| panic!("{file}: {e}"));
    let outcome = solve_case(&case, &SolveParams::default());
    match &outcome.result {
        Ok(solved) => solved.solution.report.iterations,
        Err(rodchain::solve::SolveError::Unreachable { .. }) => 0,
        Err(e) => panic!("{file}: {e}"),
    }
}

#[test]
fn every_shipped_case_solves_from_cold_within_its_iteration_count() {
    let mut counts = Vec::new();
    for (file, most) in CASES {
        let n = iterations(file);
        assert!(n <= most, "{file}: {n} iterations, at most {most} expected");
        counts.push(n);
    }
    counts.sort_unstable();
    let median = counts[counts.len() / 2];
    let max = counts[counts.len() - 1];
    assert!(median <= 10, "median {median} iterations over {counts:?}");
    assert!(max <= 25, "{max} iterations in one case of {counts:?}");
}

/// Every case file of the two directories is in the table (a new case gets a count).
#[test]
fn the_iteration_table_lists_every_shipped_case() {
    for dir in ["examples/cases", "tests/data"] {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
        for entry in std::fs::read_dir(&root).expect("directory") {
            let name = entry
                .expect("entry")
                .file_name()
                .to_string_lossy()
                .into_owned();
            if !name.ends_with(".json") || name.starts_with("bad-") {
                continue;
            }
            let file = format!("{dir}/{name}");
            assert!(
                CASES.iter().any(|(f, _)| *f == file),
                "{file} has no iteration count in tests/iterations.rs"
            );
        }
    }
}
