//! A 20 cm guidewire pushed through a 90° bend of a channel of capsules and of spheres
//! (issue 19; `examples/scenes/guidewire.rs`): the insertion's cost at n = 50, 100, 200.
//!
//! `cargo run --release --example guidewire`

#[path = "scenes/guidewire.rs"]
mod guidewire;

use guidewire::{insert, Walls, END};

fn main() {
    println!("| walls | n | base steps | total (s) | slowest step (ms) | iterations | most contacts | tip (x, z) m |");
    println!("|---|---:|---:|---:|---:|---:|---:|---|");
    for walls in [Walls::Capsules, Walls::Spheres] {
        for n in std::env::var("GW_N")
            .ok()
            .map_or(vec![50, 100, 200], |v| vec![v.parse().unwrap()])
        {
            let t = std::time::Instant::now();
            match insert(walls, n, END) {
                Ok(steps) => {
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
                    let tip = steps
                        .last()
                        .map(|s| s.solution.solution.tip.translation.vector);
                    let tip = tip.map_or(String::new(), |p| format!("({:.4}, {:.4})", p.x, p.z));
                    println!(
                        "| {walls:?} | {n} | {} to z = {last:.4} | {total:.3} | {:.1} | {iterations} | {most} | {tip} |",
                        steps.len(),
                        1e3 * slowest
                    );
                }
                Err((z, e)) => {
                    println!(
                        "| {walls:?} | {n} | failed at base z = {z:.4} after {:.1} s: {e} |",
                        t.elapsed().as_secs_f64()
                    );
                }
            }
        }
    }
}
