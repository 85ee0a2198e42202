//! A heavy rod settling on a floor (contacts ≈ n/2): the contact solve's cost against n,
//! with the step's linear system solved by the banded system over the elements
//! (`system::kkt`, O(N) whatever the contacts) and by the bordered sweep
//! (O(N·|S| + |S|³), `docs/contact.md` §3).
//!
//! The rod (planar, aluminium, r = 5 mm, L = 1 m, q = 50 N/m) is clamped level at the
//! origin along +z with its weight along +x, over a floor whose distance h below the
//! clamp is what the small-deflection heavy beam lifting off a floor needs for a lifted
//! length a = L/2: h = qa⁴/(72EI) (`tests/contact_floor.rs`). Each measurement is one
//! `solve_with_obstacles` warm-started from the equilibrium at 80 % of the weight (the
//! touch-down ~6 % of L farther out, so the active set changes on the way).
//! Each step measurement is one Newton step of that solve's first iteration (the evaluation
//! at the warm start and the step's linear solves, its active-set passes included).
//! `cargo bench --bench contact_floor` measures, then prints the table from this run's
//! medians and t(800)/t(50).

#[path = "support/medians.rs"]
mod medians;

#[path = "../tests/contact_floor/setup.rs"]
mod setup;

use std::time::Duration;

use criterion::{black_box, BenchmarkId, Criterion};
use rodchain::contact::Environment;
use rodchain::solve::oracle::{
    contact_newton_step, set_contact_linear_solver, ContactLinearSolver,
};
use rodchain::solve::{solve_with_obstacles, ContactState, Problem, SolveParams};
use setup::setup;

const SIZES: [usize; 5] = [50, 100, 200, 400, 800];
/// The bordered path is timed up to this n (at 800 one solve takes seconds).
const BORDERED_UP_TO: usize = 400;

/// The warm start, and the iterations and contacts of the full solve from it.
fn warm(n: usize) -> (Problem, Environment, ContactState, usize, usize) {
    let params = SolveParams::default();
    set_contact_linear_solver(ContactLinearSolver::Auto);
    let (lighter, env) = setup(n, 0.8);
    let start = solve_with_obstacles(&lighter, &env, &params, None)
        .expect("the lighter rod rests on the floor")
        .state;
    let (problem, env) = setup(n, 1.0);
    let full = solve_with_obstacles(&problem, &env, &params, Some(&start))
        .expect("the rod rests on the floor");
    (
        problem,
        env,
        start,
        full.solution.report.iterations.max(1),
        full.contacts.len(),
    )
}

type Done = Vec<(usize, usize, usize)>;

fn bench(c: &mut Criterion) -> Done {
    let params = SolveParams::default();
    let mut done = Vec::new();
    let mut group = c.benchmark_group("contact_floor");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(2));
    for n in SIZES {
        let (problem, env, start, iterations, contacts) = warm(n);
        for (name, choice) in [
            ("banded", ContactLinearSolver::Banded),
            ("bordered", ContactLinearSolver::Bordered),
        ] {
            if choice == ContactLinearSolver::Bordered && n > BORDERED_UP_TO {
                continue;
            }
            set_contact_linear_solver(choice);
            group.bench_with_input(BenchmarkId::new(name, n), &n, |b, _| {
                b.iter(|| solve_with_obstacles(black_box(&problem), &env, &params, Some(&start)))
            });
        }
        // one Newton step (its active-set passes included) at the warm start
        for (name, choice) in [
            ("banded_step", ContactLinearSolver::Banded),
            ("bordered_step", ContactLinearSolver::Bordered),
        ] {
            if choice == ContactLinearSolver::Bordered && n > BORDERED_UP_TO {
                continue;
            }
            set_contact_linear_solver(choice);
            group.bench_with_input(BenchmarkId::new(name, n), &n, |b, _| {
                b.iter(|| contact_newton_step(black_box(&problem), &env, &params, &start))
            });
        }
        set_contact_linear_solver(ContactLinearSolver::Auto);
        done.push((n, iterations, contacts));
    }
    group.finish();
    done
}

fn print_table(medians: &std::collections::BTreeMap<String, f64>, done: &Done) {
    println!();
    println!(
        "| n | contacts | iterations | banded solve | bordered solve | bordered / banded | banded step | bordered step |"
    );
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|");
    let time = |name: &str, n: usize| medians.get(&format!("contact_floor/{name}/{n}")).copied();
    for &(n, iterations, contacts) in done {
        let (Some(banded), bordered) = (time("banded", n), time("bordered", n)) else {
            continue;
        };
        let (old, ratio) = match bordered {
            Some(t) => (medians::format_seconds(t), format!("{:.1}", t / banded)),
            None => ("not run".to_string(), "—".to_string()),
        };
        let step =
            |name: &str| time(name, n).map_or("not run".to_string(), medians::format_seconds);
        println!(
            "| {n} | {contacts} | {iterations} | {} | {old} | {ratio} | {} | {} |",
            medians::format_seconds(banded),
            step("banded_step"),
            step("bordered_step")
        );
    }
    let (n0, n1) = (SIZES[0], SIZES[SIZES.len() - 1]);
    println!();
    for (name, what) in [("banded", "solve"), ("banded_step", "step")] {
        if let (Some(a), Some(b)) = (time(name, n0), time(name, n1)) {
            println!(
                "banded {what}: t(n = {n1})/t(n = {n0}) = {:.1} for a {}× longer chain",
                b / a,
                n1 / n0
            );
        }
    }
}

fn main() {
    let run = medians::Run::start();
    let mut c = run.criterion();
    let done = bench(&mut c);
    c.final_summary();
    print_table(&run.medians(), &done);
}
