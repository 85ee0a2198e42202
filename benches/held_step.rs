//! One Newton step of a held tip in tension, in body coordinates (block LDLᵀ bordered by the
//! tip's rows) against the joint-coordinate sweep, at n = 50 to 1600.
//!
//! `cargo bench --bench held_step` measures, then prints its table from this run's medians:
//! per n and tension (kL = L√(T/EI)) the time of one step of each (the system's set-up and
//! one evaluation included, the same for both, no factorisation reused), then the scaled
//! residual after one full step of each. The state is a clamped S-bend's equilibrium (glass
//! fibre, L = 0.3 m, r = 1 mm, 3 mm offset) turned by 10⁻⁵ rad at every joint.

#[path = "support/medians.rs"]
mod medians;

use std::time::Duration;

use criterion::{black_box, BenchmarkId};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use rodchain::rod::{ElementModel, Material, Rod, Section};
use rodchain::solve::oracle::{held_tip_residual, held_tip_step};
use rodchain::solve::{solve, Problem, SolveParams, State, TipCondition};

const SIZES: [usize; 6] = [50, 100, 200, 400, 800, 1600];
/// The clamps' distance along the axis over L − 1: kL ≈ 10 (where the sweep is still
/// exact) and ≈ 50 (where it is not).
const STRAINS: [f64; 2] = [3e-4, 7e-3];

fn case(n: usize, strain: f64) -> (Problem, State, f64) {
    let rod = Rod {
        length: 0.3,
        section: Section::circle(1e-3),
        material: Material {
            youngs_modulus: 56e9,
            shear_modulus: 21.5e9,
            density: 0.0,
        },
    };
    let tip = TipCondition::Pose(Isometry3::from_parts(
        Translation3::new(0.003, 0.0, 0.3 * (1.0 + strain)),
        UnitQuaternion::identity(),
    ));
    let problem = Problem::new(rod, ElementModel::ThinExtensible, n, tip);
    let solution = solve(&problem, &SolveParams::default(), None).expect("the S-bend solves");
    let tension = solution.tip_wrench.force.z.abs();
    let kl = rod.length * (tension / rod.bending_stiffness_y()).sqrt();
    let mut state = solution.state;
    for (j, v) in state.q.iter_mut().enumerate() {
        if j % 4 != 3 {
            *v += 1e-5 * (0.7 * j as f64).sin();
        }
    }
    (problem, state, kl)
}

fn id(path: &str, strain: f64) -> String {
    format!("held_step_{path}_strain_{strain:e}")
}

/// The tensions of the accuracy table (kL ≈ 6, 10, 15, 25, 50).
const ACCURACY_STRAINS: [f64; 5] = [1.5e-4, 3.3e-4, 6.75e-4, 1.8e-3, 7e-3];

/// The scaled residual after one full step of each path from the perturbed equilibrium.
fn accuracy_table() {
    println!();
    println!("| n | kL | residual at the start | after the body step | after the sweep step |");
    println!("|---:|---:|---:|---:|---:|");
    for strain in ACCURACY_STRAINS {
        for n in [50, 200, 800] {
            let (problem, state, kl) = case(n, strain);
            let before = held_tip_residual(&problem, &state).unwrap_or(f64::NAN);
            let after = |body: bool| {
                held_tip_step(&problem, &state, body)
                    .map(|dx| {
                        let mut x = state.clone();
                        x.q += &dx.q;
                        x.reaction += dx.reaction;
                        x
                    })
                    .and_then(|x| held_tip_residual(&problem, &x))
                    .map_or("failed".to_string(), |r| format!("{r:.1e}"))
            };
            println!(
                "| {n} | {kl:.0} | {before:.1e} | {} | {} |",
                after(true),
                after(false)
            );
        }
    }
}

fn main() {
    let run = medians::Run::start();
    let mut c = run.criterion();
    let mut rows = Vec::new();
    for strain in STRAINS {
        for n in SIZES {
            let (problem, state, kl) = case(n, strain);
            rows.push((strain, n, kl));
            for (path, is_body) in [("body", true), ("sweep", false)] {
                let mut group = c.benchmark_group(id(path, strain));
                group
                    .sample_size(20)
                    .warm_up_time(Duration::from_millis(300))
                    .measurement_time(Duration::from_secs(1));
                group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
                    b.iter(|| held_tip_step(black_box(&problem), &state, is_body))
                });
                group.finish();
            }
        }
    }
    c.final_summary();
    let medians = run.medians();
    println!();
    println!("| n | kL | body step | sweep step | body / sweep |");
    println!("|---:|---:|---:|---:|---:|");
    for (strain, n, kl) in rows {
        let get = |path: &str| medians.get(&format!("{}/{n}", id(path, strain))).copied();
        let (Some(b), Some(s)) = (get("body"), get("sweep")) else {
            continue;
        };
        println!(
            "| {n} | {kl:.0} | {} | {} | {:.2} |",
            medians::format_seconds(b),
            medians::format_seconds(s),
            b / s
        );
    }
    accuracy_table();
}
