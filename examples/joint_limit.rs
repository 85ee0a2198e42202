//! Drives the elbow of `urdf/flexible_arm.urdf` to 3.0 rad, past its 2.5 rad limit, and measures whether the elbow and the forearm's force on the payload settle.
//!
//! `cargo run --release --example joint_limit`: 10 s (as
//! `rodchain simulate urdf/flexible_arm.urdf --target elbow=3.0` runs 600 steps at 1/60) at
//! dt = 1/60 and 1/240 with 32 substeps × 8 sweeps; the figures are over the last second:
//! the means and half the ranges of the elbow angle and of the force's magnitude. Settled
//! here means a force swing below 1 % of the payload's weight.

#[path = "scenes/motion.rs"]
mod motion;

use motion::{dt_label, joint_limit};

fn main() {
    println!("| dt (s) | elbow target / limit (rad) | elbow, mean (rad) | elbow swing (rad) | payload force, mean (N) | force swing (N) | swing / weight | failed rod steps | settled (swing < 1 % of the weight) |");
    println!("|---|---|---:|---:|---:|---:|---:|---:|---|");
    for dt in [1.0 / 60.0, 1.0 / 240.0] {
        let j = match joint_limit(dt, 32, 8, 10.0) {
            Ok(j) => j,
            Err(e) => {
                eprintln!("joint_limit: {e}");
                std::process::exit(2);
            }
        };
        let swing = j.force_swing / j.weight;
        println!(
            "| {} | {:.1} / {:.1} | {:.5} | {:.1e} | {:.4} | {:.2e} | {:.1e} | {} | {} |",
            dt_label(j.dt),
            j.target,
            j.limit,
            j.elbow,
            j.elbow_swing,
            j.force,
            j.force_swing,
            swing,
            j.failed,
            if swing < 0.01 { "yes" } else { "no" },
        );
    }
}
