//! Drives the elbow of `urdf/flexible_arm.urdf` to 3.0 rad, past its 2.5 rad limit, and measures whether the elbow and the forearm's force on the payload settle.
//!
//! `cargo run --release --example joint_limit`: 10 s (as
//! `rodchain simulate urdf/flexible_arm.urdf --target elbow=3.0` runs 600 steps at 1/60) at
//! dt = 1/60 and 1/240 with 32 substeps × 8 sweeps; the figures are over the last second:
//! the means and half the ranges of the elbow angle and of the force's magnitude; over the
//! last 100 steps, half the range of the force's component across the rod's tip tangent
//! (the load-bearing part) and the mean force against the payload's weight. The target is
//! held at the limit (`rodchain::urdf::within_limits`), and, as before it was, set beyond
//! it on rapier's joint. Settled here means a transverse swing below 1e-3 of the payload's
//! weight and the mean force's transverse part within 1e-3 of the weight's; the axial part
//! is compared with the f32 noise EA/L·ulp of the rod's ends' coordinates.

#[path = "scenes/motion.rs"]
mod motion;

use motion::{dt_label, joint_limit};

fn main() {
    println!("| dt (s) | elbow target / limit (rad) | target set | elbow, mean (rad) | elbow swing (rad) | payload force, mean (N) | force swing (N) | swing / weight | last 100 steps: transverse swing / weight | force swing / EA/L·ulp | mean force vs weight: across / axial bias over EA/L·ulp | failed rod steps | settled |");
    println!("|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|");
    for (dt, held) in [
        (1.0 / 60.0, true),
        (1.0 / 240.0, true),
        (1.0 / 60.0, false),
        (1.0 / 240.0, false),
    ] {
        let j = match joint_limit(dt, 32, 8, 10.0, held) {
            Ok(j) => j,
            Err(e) => {
                eprintln!("joint_limit: {e}");
                std::process::exit(2);
            }
        };
        let swing = j.force_swing / j.weight;
        println!(
            "| {} | {:.1} / {:.1} | {} | {:.5} | {:.1e} | {:.4} | {:.2e} | {:.1e} | {:.1e} | {:.2} | {:.1e} / {:.2} | {} | {} |",
            dt_label(j.dt),
            j.target,
            j.limit,
            if held { "held at the limit" } else { "beyond (rapier's joint)" },
            j.elbow,
            j.elbow_swing,
            j.force,
            j.force_swing,
            swing,
            j.transverse_swing / j.weight,
            j.last_swing / j.axial_noise,
            j.weight_error_across,
            j.axial_bias / j.axial_noise,
            j.failed,
            if j.transverse_swing < 1e-3 * j.weight && j.weight_error_across < 1e-3 {
                "yes"
            } else {
                "no"
            },
        );
    }
}
