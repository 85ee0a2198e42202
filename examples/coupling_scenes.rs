//! Every shipped scene settled with its rods and with its rods made rigid, at three time steps
//! and three rapier settings: bounded, failed rod steps, what `Rods::step` used, the motors
//! against statics, the bodies that rods alone hold against their weight and a payload on one
//! rod against a shooting, and the cost of a step.
//!
//! `cargo run --release --example coupling_scenes`: every `urdf/*.urdf` (a new scene joins the
//! table), dt = 1/60, 1/240 and 0.1 s, rapier at 4 substeps × 1 sweep (its default), 8 × 4
//! and 32 × 8 (`num_solver_iterations` × `num_internal_pgs_iterations`). Each run holds the
//! motors at the scene's initial targets (a spinner's velocity 0; a ring-down's payload
//! released from the straight rod, as the scene is set up) for `SECONDS` of simulated time.
//! Settled:
//! - motors vs statics: the largest |motor − `UrdfScene::static_joint_effort`| over the
//!   largest static effort ("abs" where every static effort is 0: the difference in N·m);
//! - hanging: for each body that no joint holds (only rods), |Σ the rods' reactions + its own
//!   weight| / weight, the largest;
//! - tip: for a body on one clamped rod, |rod tip − tip by shooting| \[m\] (a Reissner rod of
//!   the `rodchain-reference` crate from the run's own base pose, under the body's weight);
//! - the rigid twin (`settle::rigid_twin`): the same columns where they apply, and the ratio
//!   of the flexible scene's cost per step to it.
//!
//! Options: `--dt S` (repeatable) for other time steps, `--scene FILE` (repeatable) for a
//! subset, `--seconds T` for another settling time.

#[path = "scenes/settle.rs"]
mod settle;

use rodchain::rapier::Rods;
use rodchain::urdf::{load_str, UrdfLoadOptions, UrdfScene};
use settle::{rigid_twin, settle, shipped_scenes, world_with, MotorError, Settled};

/// Simulated time each run settles for \[s\].
const SECONDS: f64 = 5.0;
/// rapier's substeps × sweeps.
const SETTINGS: [(usize, usize); 3] = [(4, 1), (8, 4), (32, 8)];

fn cell(v: Option<f64>) -> String {
    v.map_or("—".into(), |v| format!("{v:.1e}"))
}

fn motors(m: Option<MotorError>) -> String {
    m.map_or("—".into(), |m| {
        if m.relative {
            format!("{:.1e}", m.error)
        } else {
            format!("{:.1e} abs", m.error)
        }
    })
}

fn dt_label(dt: f64) -> String {
    if (1.0 / dt - (1.0 / dt).round()).abs() < 1e-9 && dt < 0.05 {
        format!("1/{:.0}", 1.0 / dt)
    } else {
        format!("{dt}")
    }
}

/// `text` (named `file`) loaded into a world at 1/60 s: its rods and scene.
fn loaded(file: &str, text: &str) -> (Rods, UrdfScene) {
    let mut world = world_with(1.0 / 60.0, 4, 1);
    let mut rods = Rods::new();
    let scene = load_str(
        text,
        file,
        &mut world,
        &mut rods,
        &UrdfLoadOptions::default(),
    )
    .unwrap_or_else(|e| fail(format!("{file}: {e}")));
    (rods, scene)
}

fn fail(message: String) -> ! {
    eprintln!("coupling_scenes: {message}");
    std::process::exit(1)
}

fn main() {
    let (mut steps, mut only, mut seconds) = (Vec::new(), Vec::new(), SECONDS);
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match (a.as_str(), it.next()) {
            ("--dt", Some(v)) => match v.parse::<f64>() {
                Ok(dt) if dt > 0.0 && dt.is_finite() => steps.push(dt),
                _ => {
                    eprintln!("--dt: a positive time step in seconds, got `{v}`");
                    std::process::exit(2);
                }
            },
            ("--scene", Some(v)) => only.push(v.clone()),
            ("--seconds", Some(v)) => match v.parse::<f64>() {
                Ok(s) if s > 0.0 && s.is_finite() => seconds = s,
                _ => {
                    eprintln!("--seconds: a positive simulated time, got `{v}`");
                    std::process::exit(2);
                }
            },
            _ => {
                eprintln!("usage: coupling_scenes [--dt SECONDS]... [--scene FILE.urdf]... [--seconds SIMULATED]");
                std::process::exit(2);
            }
        }
    }
    if steps.is_empty() {
        steps = vec![1.0 / 60.0, 1.0 / 240.0, 0.1];
    }
    let scenes = shipped_scenes().unwrap_or_else(|e| fail(e));
    // untimed runs first (the first scene, with its rods and rigid), so that the table's
    // first row does not pay for a cold process (page faults, the allocator's first growth)
    if let Some((file, text)) = scenes.first() {
        let (rods, scene) = loaded(file, text);
        let rigid = rigid_twin(text, &rods, &scene).unwrap_or_else(|e| fail(e));
        for (t, flexible) in [(text.as_str(), true), (rigid.as_str(), false)] {
            settle(t, file, 1.0 / 60.0, SETTINGS[0], 1.0, flexible).unwrap_or_else(|e| fail(e));
        }
    }
    println!("| scene | dt (s) | substeps × sweeps | bounded, failed rod steps | Rods::step used: substeps × sweeps | motors vs statics | hanging: rods' force vs weight | tip vs shooting (m) | µs per step | rigid: bounded | rigid: motors vs statics | rigid: µs per step | flexible / rigid cost |");
    println!("|---|---|---|---|---|---:|---:|---:|---:|---|---:|---:|---:|");
    for (file, text) in scenes
        .iter()
        .filter(|(f, _)| only.is_empty() || only.contains(f))
    {
        // the rods as loaded, for the rigid twin's inertias
        let (rods, scene) = loaded(file, text);
        let rigid =
            rigid_twin(text, &rods, &scene).unwrap_or_else(|e| fail(format!("{file}: {e}")));
        for &dt in &steps {
            for setting in SETTINGS {
                let run = |t: &str, flexible| {
                    settle(t, file, dt, setting, seconds, flexible)
                        .unwrap_or_else(|e| fail(format!("{file}: {e}")))
                };
                let (f, r): (Settled, Settled) = (run(text, true), run(&rigid, false));
                let yes = |b: bool| if b { "yes" } else { "no" };
                println!(
                    "| {} | {} | {} × {} | {}, {} | {} × {} | {} | {} | {} | {:.0} | {} | {} | {:.0} | {:.2} |",
                    file.trim_end_matches(".urdf"),
                    dt_label(dt),
                    setting.0,
                    setting.1,
                    yes(f.bounded),
                    f.failed,
                    f.used.0,
                    f.used.1,
                    motors(f.motors),
                    cell(f.hanging),
                    cell(f.tip),
                    f.micros,
                    yes(r.bounded),
                    motors(r.motors),
                    r.micros,
                    f.micros / r.micros
                );
            }
        }
    }
}
