//! A 20 cm guidewire pushed through a 90° bend of a channel of capsules and of spheres
//! (issue 19; `examples/scenes/guidewire.rs`): the insertion's cost at n = 50, 100, 200, or
//! where it fails.
//!
//! `cargo run --release --example guidewire [-- --n N]`

#[path = "scenes/guidewire.rs"]
mod guidewire;

use guidewire::{insert, Walls, END};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let sizes: Vec<usize> = match args.iter().position(|a| a == "--n") {
        Some(i) => match args.get(i + 1).and_then(|v| v.parse().ok()) {
            Some(n) => vec![n],
            None => {
                eprintln!("guidewire: --n takes a number of elements");
                std::process::exit(2);
            }
        },
        None => vec![50, 100, 200],
    };
    println!("| walls | n | solves | base reached z (m) | total (s) | slowest solve (ms) | iterations | most contacts | outcome |");
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---|");
    for walls in [Walls::Capsules, Walls::Spheres] {
        for &n in &sizes {
            let t = std::time::Instant::now();
            let (steps, outcome) = insert(walls, n, END);
            let total = t.elapsed().as_secs_f64();
            let slowest = steps.iter().map(|s| s.seconds).fold(0.0, f64::max);
            let iterations: usize = steps
                .iter()
                .map(|s| s.solution.solution.report.iterations)
                .sum();
            let most = steps
                .iter()
                .map(|s| s.solution.contacts.len())
                .max()
                .unwrap_or(0);
            let reached = steps.last().map_or(f64::NAN, |s| s.base);
            let outcome = match outcome {
                Ok(()) => "inserted".to_string(),
                Err((z, e)) => {
                    // the warm solve's failure, which the cold path's refusal reports after it
                    let e = e.to_string();
                    let marker = "the warm start's solve failed first: ";
                    let why = e
                        .find(marker)
                        .map_or(e.as_str(), |i| &e[i + marker.len()..]);
                    let short: String = why.chars().take(100).collect();
                    format!("failed at base z = {z:.5}: {}", short.trim_end_matches(')'))
                }
            };
            println!(
                "| {walls:?} | {n} | {} | {reached:.4} | {total:.2} | {:.1} | {iterations} | {most} | {outcome} |",
                steps.len(),
                1e3 * slowest
            );
        }
    }
}
