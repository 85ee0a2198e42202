//! Cost of the contact solve per Newton iteration: against n at a fixed number m of active
//! contacts, and against m at a fixed n (`docs/contact.md` §4).
//!
//! The problem: a heavy clamped rod (planar model) sagging onto m small spheres spaced
//! evenly under it (at the middles of m equal stretches), each touching the straight rod:
//! a continuous beam on m supports, every support carrying a force. Each measurement is one
//! `solve_with_obstacles` warm-started from the equilibrium at 80 % of the weight (the same
//! few iterations every time); the table divides the median by the iterations that solve
//! took. `cargo bench --bench contact` measures, then prints the table from this run's
//! medians.

#[path = "support/medians.rs"]
mod medians;

use criterion::{black_box, BenchmarkId, Criterion};
use nalgebra::Vector3;
use rodchain::contact::{Environment, Obstacle};
use rodchain::math::Wrench;
use rodchain::rod::{ElementModel, Material, Rod, Section};
use rodchain::solve::{
    solve_with_obstacles, ContactState, LoadFrame, Problem, SolveParams, TipCondition,
};

/// n at a fixed m.
const SIZES: [usize; 5] = [50, 100, 200, 400, 800];
/// m at that fixed n.
const CONTACTS: [usize; 5] = [1, 2, 4, 8, 16];
/// The m of the n sweep and the n of the m sweep.
const FIXED_M: usize = 4;
const FIXED_N: usize = 200;
/// The rod's radius and the supports' radius \[m\].
const RADIUS: f64 = 0.005;
const SUPPORT: f64 = 0.01;

/// The rod along +z from the origin, its weight along +x; m spheres whose tops touch the
/// straight rod's tube at z = (k − ½)/m, k = 1..m.
fn setup(n: usize, m: usize, weight_fraction: f64) -> (Problem, Environment) {
    let rod = Rod {
        length: 1.0,
        section: Section::circle(RADIUS),
        material: Material {
            youngs_modulus: 70e9,
            shear_modulus: 26e9,
            density: 2700.0,
        },
    };
    let tip = TipCondition::Load {
        wrench: Wrench::new(Vector3::zeros(), Vector3::zeros()),
        frame: LoadFrame::World,
    };
    let mut problem = Problem::new(rod, ElementModel::Planar, n, tip);
    // q = 50 N/m: a tip sag of 0.18 m without the supports (qL⁴/8EI)
    let g = 50.0 / (rod.material.density * rod.section.area);
    problem.gravity = Vector3::new(g * weight_fraction, 0.0, 0.0);
    let obstacles = (1..=m)
        .map(|k| Obstacle::Sphere {
            center: Vector3::new(RADIUS + SUPPORT, 0.0, (k as f64 - 0.5) / m as f64),
            radius: SUPPORT,
        })
        .collect();
    (problem, Environment::frictionless(obstacles, RADIUS))
}

/// The warm start (the equilibrium at 80 % of the weight), and the iterations and active
/// contacts of the full solve from it.
fn warm(n: usize, m: usize) -> (Problem, Environment, ContactState, usize, usize) {
    let params = SolveParams::default();
    let (lighter, env) = setup(n, m, 0.8);
    let start = solve_with_obstacles(&lighter, &env, &params, None)
        .expect("the lighter rod rests on its supports")
        .state;
    let (problem, env) = setup(n, m, 1.0);
    let full = solve_with_obstacles(&problem, &env, &params, Some(&start))
        .expect("the rod rests on its supports");
    let iterations = full.solution.report.iterations.max(1);
    (problem, env, start, iterations, full.contacts.len())
}

fn bench(c: &mut Criterion) -> Vec<(String, usize, usize, usize, usize)> {
    // the iteration is timed: without the stability judgement, which is dense with
    // obstacles (docs/contact.md §2b) and would be most of a warm solve's time
    let params = SolveParams {
        assess_stability: false,
        ..SolveParams::default()
    };
    let mut done = Vec::new();
    for (group_name, values, fixed_is_m) in [
        ("contact_vs_n", SIZES.as_slice(), true),
        ("contact_vs_m", CONTACTS.as_slice(), false),
    ] {
        let mut group = c.benchmark_group(group_name);
        group.sample_size(10);
        for &v in values {
            let (n, m) = if fixed_is_m {
                (v, FIXED_M)
            } else {
                (FIXED_N, v)
            };
            let (problem, env, start, iterations, active) = warm(n, m);
            group.bench_with_input(BenchmarkId::from_parameter(v), &v, |b, _| {
                b.iter(|| solve_with_obstacles(black_box(&problem), &env, &params, Some(&start)))
            });
            done.push((format!("{group_name}/{v}"), n, m, iterations, active));
        }
        group.finish();
    }
    done
}

/// Time per iteration of every case measured in this run.
fn print_table(
    medians: &std::collections::BTreeMap<String, f64>,
    done: &[(String, usize, usize, usize, usize)],
) {
    println!();
    println!("| n | obstacles m | contacts carrying a force | iterations | per iteration |");
    println!("|---:|---:|---:|---:|---:|");
    let mut per = std::collections::BTreeMap::new();
    for (id, n, m, iterations, active) in done {
        let Some(t) = medians.get(id).copied() else {
            continue;
        };
        let t = t / *iterations as f64;
        per.insert(id.clone(), t);
        println!(
            "| {n} | {m} | {active} | {iterations} | {} |",
            medians::format_seconds(t)
        );
    }
    let ratio = |a: String, b: String| per.get(&b).zip(per.get(&a)).map(|(b, a)| b / a);
    let (n0, n1) = (SIZES[0], SIZES[SIZES.len() - 1]);
    if let Some(r) = ratio(format!("contact_vs_n/{n0}"), format!("contact_vs_n/{n1}")) {
        println!();
        println!(
            "per iteration, m = {FIXED_M}: t(n = {n1})/t(n = {n0}) = {r:.1} for a {}× longer chain",
            n1 / n0
        );
    }
    let (m0, m1) = (CONTACTS[0], CONTACTS[CONTACTS.len() - 1]);
    if let Some(r) = ratio(format!("contact_vs_m/{m0}"), format!("contact_vs_m/{m1}")) {
        println!(
            "per iteration, n = {FIXED_N}: t(m = {m1})/t(m = {m0}) = {r:.1} for {}× the obstacles",
            m1 / m0
        );
    }
}

fn main() {
    let run = medians::Run::start();
    let mut c = run.criterion();
    let done = bench(&mut c);
    c.final_summary();
    print_table(&run.medians(), &done);
}
