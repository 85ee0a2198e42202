//! `rodchain bench`: the report, its plots and its claims, measured by the built binary in
//! one run: `tolerance` 1e-6·L on the α = 10 cantilever met in less time than plain
//! n = 400, the error estimate within a factor 3 of the true error on every reference
//! problem, and Richardson pairs ahead of plain solves at equal time.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

/// A fresh directory for one test's output.
fn out_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn bench(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rodchain"))
        .arg("bench")
        .args(args)
        .output()
        .expect("rodchain runs")
}

fn results(dir: &Path) -> Value {
    let text = std::fs::read_to_string(dir.join("results.json")).expect("results.json is written");
    serde_json::from_str(&text).expect("results.json is JSON")
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("a number: {v}"))
}

/// The report's files: Markdown naming every figure, JSON, and three SVG documents.
fn check_files(dir: &Path) -> String {
    let report = std::fs::read_to_string(dir.join("report.md")).expect("report.md is written");
    for svg in ["error-vs-n.svg", "time-vs-n.svg", "error-vs-time.svg"] {
        let text = std::fs::read_to_string(dir.join(svg)).expect("the plot is written");
        assert!(
            text.trim_start().starts_with("<svg"),
            "{svg} is an SVG document"
        );
        assert!(
            report.contains(&format!("]({svg})")),
            "the report shows {svg}"
        );
    }
    // summary.md is the README's excerpt: the report's accuracy-against-cost table, verbatim,
    // and one paragraph measured in the same run
    let summary = std::fs::read_to_string(dir.join("summary.md")).expect("summary.md is written");
    let table: Vec<&str> = summary.lines().filter(|l| l.starts_with('|')).collect();
    assert!(table.len() > 2, "{summary}");
    for line in &table {
        assert!(
            report.contains(line),
            "the report has the summary's row {line}"
        );
    }
    assert!(summary.contains("In the same run:"), "{summary}");
    report
}

/// The claims every run makes, on whatever it swept.
fn check_claims(results: &Value) {
    for problem in results["problems"].as_array().expect("problems") {
        let name = &problem["name"];
        for t in problem["tolerance"].as_array().expect("tolerance runs") {
            let ratio = f(&t["ratio"]);
            assert!(
                (1.0 / 3.0..=3.0).contains(&ratio),
                "{name} {}: estimated / true = {ratio} at tolerance {}",
                t["model"],
                t["tolerance"]
            );
        }
        // pairs ahead of plain solves at equal time: no plain solve is both faster and
        // more accurate than a pair
        for series in problem["series"].as_array().expect("series") {
            let rows = series["rows"].as_array().expect("rows");
            for pair in rows.iter().filter_map(|r| r["extrapolated"].as_object()) {
                let (t, e) = (f(&pair["seconds"]), f(&pair["errors"]["headline"]));
                for r in rows {
                    let (tr, er) = (f(&r["cold_seconds"]), f(&r["errors"]["headline"]));
                    assert!(
                        tr > t || er > e,
                        "{name} {}: plain n = {} ({tr:e} s, {er:e}) beats the pair {:?} ({t:e} s, {e:e})",
                        series["model"],
                        r["n"],
                        pair["segments"]
                    );
                }
            }
            // second order: measured slopes −2.00 to −2.10 (rodchain bench, full run)
            let slope = f(&series["slopes"]["error"]);
            assert!(
                (slope + 2.0).abs() < 0.15,
                "{name} {}: error slope {slope}",
                series["model"]
            );
        }
    }
}

#[test]
fn bench_quick_writes_report_and_plots_and_meets_its_claims() {
    let dir = out_dir("bench-quick");
    let out = bench(&["--quick", "--out", dir.to_str().expect("a UTF-8 path")]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report = check_files(&dir);
    assert!(
        report.contains("## Tolerance against plain n = 400"),
        "{report}"
    );
    let r = results(&dir);
    let claim = &r["claim"];
    let (error, seconds, plain) = (
        f(&claim["tolerance_error"]),
        f(&claim["tolerance_seconds"]),
        f(&claim["plain_seconds"]),
    );
    // measured: a (32, 64) pair 1.2e-7·L off in 0.26 ms, plain n = 400 in 5.1 ms (release,
    // docs/figures/bench/report.md)
    assert!(error <= 1e-6, "tolerance 1e-6: error {error:e}");
    assert!(
        seconds < plain,
        "tolerance 1e-6 {seconds:e} s, plain n = 400 {plain:e} s"
    );
    assert_eq!(
        r["problems"].as_array().map(Vec::len),
        Some(8),
        "every reference problem"
    );
    check_claims(&r);
}

#[test]
fn bench_of_a_case_file_measures_against_a_high_n_solve_and_says_so() {
    let dir = out_dir("bench-case");
    let case = format!(
        "{}/tests/data/load-planar-alpha-10.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let out = bench(&[
        &case,
        "--quick",
        "--out",
        dir.to_str().expect("a UTF-8 path"),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report = check_files(&dir);
    assert!(
        report.contains("Reference: a high-n solve, not an exact answer"),
        "{report}"
    );
    assert!(
        report.contains("load-planar-alpha-10"),
        "the report names the case"
    );
    assert!(
        !report.contains("## Tolerance against plain n"),
        "no claim about the references"
    );
    check_claims(&results(&dir));
}

#[test]
fn bench_rejects_an_invalid_case_naming_the_field_and_writes_nothing() {
    let dir = out_dir("bench-invalid");
    let case = format!(
        "{}/tests/data/bad-negative-radius.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let out = bench(&[&case, "--out", dir.to_str().expect("a UTF-8 path")]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("rod.section.circle.radius"), "{stderr}");
    assert!(!dir.exists(), "nothing written");
}

/// The full sweep (about a minute in release, more in the test profile):
/// `cargo test --release --test cli -- --ignored`.
#[test]
#[ignore = "the full sweep takes about a minute; run with --ignored"]
fn bench_full_sweep_meets_its_claims_on_every_model() {
    let dir = out_dir("bench-full");
    let out = bench(&["--out", dir.to_str().expect("a UTF-8 path")]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    check_files(&dir);
    let r = results(&dir);
    let claim = &r["claim"];
    assert!(f(&claim["tolerance_error"]) <= 1e-6);
    assert!(f(&claim["tolerance_seconds"]) < f(&claim["plain_seconds"]));
    check_claims(&r);
    for problem in r["problems"].as_array().expect("problems") {
        for t in problem["tolerance"].as_array().expect("tolerance runs") {
            assert!(
                f(&t["error"]) <= f(&t["tolerance"]),
                "{} {}: tolerance {} missed: {}",
                problem["name"],
                t["model"],
                t["tolerance"],
                t["error"]
            );
        }
    }
}
