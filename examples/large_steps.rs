//! Large time steps: every shipped scene settled at dt = 1/60, 1/30, 0.05, 0.075 and 0.1 s
//! (rapier at `simulate`'s 32 substeps × 8 sweeps, 5 s at the initial targets, as
//! `examples/coupling_scenes.rs` does, with the load-time check off), beside what loading it
//! with the check on says: "ok", or refused with the largest dt that would work
//! (`UrdfError::TimeStep`: a body that rods alone hold needs ω·dt ≤ 2, ω = √(Σ 3EI/L³ / m)).
//!
//! `cargo run --release --example large_steps` (`-- SCENE...` for some scenes only). The
//! error columns are those of `coupling_scenes`; "vs 1/60" is the largest ratio of a row's
//! error columns to the same scene's at dt = 1/60. A second table: `urdf/cantilever_arm.urdf`
//! at dt = 0.5 s, its shoulder ramped from 0 to 0.5 rad over 5 s, step by step: the bodies
//! `Rods::step` kept awake (`StepReport::kept_awake`), the angle, and whether the arm sleeps
//! after the step.

#[path = "scenes/settle.rs"]
mod settle;

use rodchain::rapier::Rods;
use rodchain::urdf::{load, load_str, UrdfError, UrdfLoadOptions};
use settle::{settle, shipped_scenes, world_with, Settled};

const STEPS: [f64; 5] = [1.0 / 60.0, 1.0 / 30.0, 0.05, 0.075, 0.1];

fn fail(e: impl std::fmt::Display) -> ! {
    eprintln!("large_steps: {e}");
    std::process::exit(2);
}

fn cell(v: Option<f64>) -> String {
    v.map_or("—".into(), |v| format!("{v:.1e}"))
}

fn errors(s: &Settled) -> [Option<f64>; 3] {
    [s.motors.map(|m| m.error), s.hanging, s.tip]
}

fn main() {
    let only: Vec<String> = std::env::args().skip(1).collect();
    let scenes = shipped_scenes().unwrap_or_else(|e| fail(e));
    println!("| scene | dt (s) | loaded with the check | bounded, failed rod steps | motors vs statics | hanging: rods' force vs weight | tip vs shooting (m) | vs 1/60 |");
    println!("|---|---|---|---|---:|---:|---:|---:|");
    for (file, text) in scenes
        .iter()
        .filter(|(f, _)| only.is_empty() || only.iter().any(|o| f.contains(o.as_str())))
    {
        let mut reference: Option<[Option<f64>; 3]> = None;
        for dt in STEPS {
            let mut world = world_with(dt, 32, 8);
            let verdict = match load_str(
                text,
                file,
                &mut world,
                &mut Rods::new(),
                &UrdfLoadOptions::default(),
            ) {
                Ok(_) => "ok".to_string(),
                Err(UrdfError::TimeStep {
                    link,
                    omega,
                    largest,
                    ..
                }) => {
                    format!(
                        "refused: `{link}` ω·dt = {:.2}; dt ≤ {largest:.4}",
                        omega * dt
                    )
                }
                Err(e) => fail(e),
            };
            let s = settle(text, file, dt, (32, 8), 5.0, true).unwrap_or_else(|e| fail(e));
            let e = errors(&s);
            let base = *reference.get_or_insert(e);
            let ratio = e
                .iter()
                .zip(base)
                .filter_map(|(a, b)| Some(a.as_ref()? / b?))
                .fold(None, |m: Option<f64>, r| Some(m.map_or(r, |m| m.max(r))));
            println!(
                "| {} | {} | {verdict} | {}, {} | {} | {} | {} | {} |",
                file.trim_end_matches(".urdf"),
                if dt < 0.02 {
                    "1/60".to_string()
                } else if (dt - 1.0 / 30.0).abs() < 1e-9 {
                    "1/30".to_string()
                } else {
                    format!("{dt}")
                },
                if s.bounded { "yes" } else { "no" },
                s.failed,
                cell(e[0]),
                cell(e[1]),
                cell(e[2]),
                ratio.map_or("—".into(), |r| format!("{r:.2}")),
            );
        }
    }
    sleeping();
}

/// The cantilever arm at dt = 0.5 s with a ramped shoulder, step by step.
fn sleeping() {
    let dt = 0.5;
    let mut world = world_with(dt, 32, 8);
    let mut rods = Rods::new();
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf/cantilever_arm.urdf");
    let scene =
        load(&path, &mut world, &mut rods, &UrdfLoadOptions::default()).unwrap_or_else(|e| fail(e));
    let arm = scene.links["arm"];
    println!();
    println!("| step | t (s) | shoulder target (rad) | shoulder (rad) | bodies kept awake | arm asleep after the step | failed rod solves |");
    println!("|---:|---:|---:|---:|---:|---|---:|");
    for step in 1..=14 {
        let t = step as f64 * dt;
        let target = 0.5 * (t / 5.0).min(1.0);
        scene
            .set_joint_target(&mut world, "shoulder", target)
            .unwrap_or_else(|e| fail(e));
        let r = rods.step(&mut world);
        let q = scene.joint_position(&world, "shoulder").unwrap_or(f64::NAN);
        println!(
            "| {step} | {t:.1} | {target:.3} | {q:.4} | {} | {} | {} |",
            r.kept_awake,
            if world.bodies[arm].is_sleeping() {
                "yes"
            } else {
                "no"
            },
            r.failed
        );
    }
}
