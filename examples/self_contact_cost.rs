//! The cost of self-contact in one Newton step of the contact solve (docs/contact.md,
//! "Self-contact"): the rod of `tests/contact/self_contact.rs` (L = 1 m, r = 1 cm, rubber,
//! thin-extensible) between coaxial clamps 0.15 L apart, its buckled loop's legs through
//! each other in the plain solve's answer (slackened from 0.99 L), at n = 50, 200, 800. One step (the evaluation:
//! pairs, their broad phase and rows; the bordered solve) with self-contact on and off, from
//! that state, the median of 15.
//!
//! `cargo run --release --example self_contact_cost`

use std::time::Instant;

use nalgebra::Vector3;
use rodchain::contact::Environment;
use rodchain::rod::{ElementModel, Material, Rod, Section};
use rodchain::solve::oracle::contact_newton_step;
use rodchain::solve::{solve, ContactState, Problem, SolveError, SolveParams, TipCondition};

fn problem(n: usize, height: f64) -> Problem {
    let rod = Rod {
        length: 1.0,
        section: Section::circle(0.01),
        material: Material {
            youngs_modulus: 1e7,
            shear_modulus: 1e7 / 3.0,
            density: 0.0,
        },
    };
    let tip = TipCondition::TurnedPose {
        position: Vector3::new(0.0, 0.0, height),
        rotation_vector: Vector3::new(1e-3, 0.0, 0.5),
    };
    Problem::new(rod, ElementModel::ThinExtensible, n, tip)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() -> Result<(), SolveError> {
    let params = SolveParams {
        assess_stability: false,
        ..SolveParams::default()
    };
    println!("| n | step, self-contact off | step, self-contact on | active self pairs |");
    println!("|---|---|---|---|");
    for n in [50, 200, 800] {
        // the plain solve slackened from 0.99 L in steps of 0.04 L, each warm from the last
        let mut start = solve(&problem(n, 0.99), &params, None)?.state;
        for k in 1..=21 {
            start = solve(&problem(n, 0.99 - 0.04 * k as f64), &params, Some(&start))?.state;
        }
        let p = problem(n, 0.15);
        let x = ContactState::unloaded(start);
        let mut row = Vec::new();
        let mut active = None;
        for on in [false, true] {
            let env = Environment::frictionless(Vec::new(), 0.01).with_self_contact(on);
            let times: Vec<f64> = (0..15)
                .map(|_| {
                    let t = Instant::now();
                    let a = contact_newton_step(&p, &env, &params, &x);
                    let dt = t.elapsed().as_secs_f64();
                    if on {
                        active = a.ok().flatten();
                    }
                    dt
                })
                .collect();
            row.push(median(times));
        }
        println!(
            "| {n} | {:.2} ms | {:.2} ms | {} |",
            row[0] * 1e3,
            row[1] * 1e3,
            active.map_or("singular".to_string(), |a| a.to_string())
        );
    }
    Ok(())
}
