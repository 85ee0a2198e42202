//! Times whole solves, in one run so that the ratios compare: the α = 20 planar cantilever
//! from cold with its stability assessed, the thin α = 2 cantilever from n = 100 to 1600
//! (stability assessed at every n), planar against spatial chains, and warm solves of a
//! settled problem. `cargo run --release --example solve_timing`.
//!
//! Each figure is the median of repeated solves (the machine is shared: medians, and ratios
//! within one run, are what to compare).

use std::time::Instant;

use nalgebra::{Isometry3, Vector3};
use rodchain::math::Wrench;
use rodchain::rod::{ElementModel, Material, Rod, Section};
use rodchain::solve::{
    solve, LoadFrame, Problem, Solution, SolveParams, Solver, Stability, State, TipCondition,
};

fn rod() -> Rod {
    Rod {
        length: 1.0,
        section: Section::circle(1e-3),
        material: Material {
            youngs_modulus: 56e9,
            shear_modulus: 21.5e9,
            density: 0.0,
        },
    }
}

fn dead(force: Vector3<f64>) -> TipCondition {
    TipCondition::Load {
        wrench: Wrench::new(Vector3::zeros(), force),
        frame: LoadFrame::World,
    }
}

/// The median wall time [s] of `reps` solves, and the last solution.
fn time(
    problem: &Problem,
    params: &SolveParams,
    warm: Option<&State>,
    reps: usize,
) -> (f64, Solution) {
    let mut times = Vec::with_capacity(reps);
    let mut last = None;
    for _ in 0..reps {
        let start = Instant::now();
        let s = solve(problem, params, warm).expect("solves");
        times.push(start.elapsed().as_secs_f64());
        last = Some(s);
    }
    times.sort_by(f64::total_cmp);
    (times[reps / 2], last.expect("at least one solve"))
}

fn assessed(s: &Solution) -> bool {
    !matches!(s.report.stability, Stability::NotAssessed(_))
}

#[allow(
    clippy::print_stdout,
    reason = "an example that prints its measurements"
)]
fn main() {
    let ei = rod().bending_stiffness_y();
    let params = SolveParams::default();

    let alpha20 = Problem::new(
        rod(),
        ElementModel::Planar,
        50,
        dead(Vector3::new(20.0 * ei, 0.0, 0.0)),
    );
    let (t, s) = time(&alpha20, &params, None, 400);
    println!("| α = 20 planar cantilever, n = 50, cold | time (ms) | iterations | assessed |");
    println!("|---|---:|---:|---|");
    println!(
        "| stability assessed | {:.3} | {} | {} |",
        t * 1e3,
        s.report.iterations,
        assessed(&s)
    );
    let off = SolveParams {
        assess_stability: false,
        ..params
    };
    let (t_off, _) = time(&alpha20, &off, None, 400);
    println!("| stability off | {:.3} | | |", t_off * 1e3);

    println!();
    println!("| n (thin, α = 2, cold, stability assessed) | time (ms) | t(n)/t(100) | iterations | assessed |");
    println!("|---:|---:|---:|---:|---|");
    let mut base = 0.0;
    for n in [100, 200, 400, 800, 1600] {
        let p = Problem::new(
            rod(),
            ElementModel::Thin,
            n,
            dead(Vector3::new(2.0 * ei, 0.0, 0.0)),
        );
        let reps = if n >= 800 { 7 } else { 25 };
        let (t, s) = time(&p, &params, None, reps);
        if n == 100 {
            base = t;
        }
        println!(
            "| {n} | {:.3} | {:.1} | {} | {} |",
            t * 1e3,
            t / base,
            s.report.iterations,
            assessed(&s)
        );
    }

    println!();
    println!("| model (α = 10 cantilever, n = 50, cold, stability off) | time (ms) | iterations | time per iteration (µs) |");
    println!("|---|---:|---:|---:|");
    for model in [ElementModel::Planar, ElementModel::Thin, ElementModel::Full] {
        let p = Problem::new(rod(), model, 50, dead(Vector3::new(10.0 * ei, 0.0, 0.0)));
        let (t, s) = time(&p, &off, None, 200);
        println!(
            "| {model} | {:.3} | {} | {:.1} |",
            t * 1e3,
            s.report.iterations,
            t * 1e6 / s.report.iterations as f64
        );
    }

    println!();
    println!("| warm solve of a settled problem (n = 50) | time (µs) | iterations |");
    println!("|---|---:|---:|");
    let load = Problem::new(
        rod(),
        ElementModel::Thin,
        50,
        dead(Vector3::new(3.0 * ei, 0.0, 0.0)),
    );
    let settled = solve(&load, &off, None).expect("load");
    let (t, s) = time(&load, &off, Some(&settled.state), 2000);
    println!(
        "| free tip, thin | {:.1} | {} |",
        t * 1e6,
        s.report.iterations
    );
    let clamp = Problem::new(
        rod(),
        ElementModel::ThinExtensible,
        50,
        TipCondition::Pose(Isometry3::from(settled.tip)),
    );
    let stiff = SolveParams {
        tip_stiffness: true,
        ..off
    };
    let held = solve(&clamp, &stiff, None).expect("clamp");
    let (t, s) = time(&clamp, &stiff, Some(&held.state), 2000);
    println!(
        "| clamped tip, thin-extensible, with its tip stiffness | {:.1} | {} |",
        t * 1e6,
        s.report.iterations
    );
    // the same through a Solver: the kept equilibrium confirmed by one evaluation in place
    for (name, problem, params) in [
        ("free tip, thin, `Solver`", &load, &off),
        ("clamped tip, thin-extensible, `Solver`", &clamp, &off),
        (
            "clamped tip, thin-extensible, with its tip stiffness, `Solver`",
            &clamp,
            &stiff,
        ),
    ] {
        let mut solver = Solver::new();
        solver.solve(problem, params).expect("cold");
        let mut times = Vec::with_capacity(2000);
        for _ in 0..2000 {
            let start = Instant::now();
            let iterations = solver
                .solve(problem, params)
                .expect("settled")
                .report
                .iterations;
            times.push(start.elapsed().as_secs_f64());
            assert_eq!(iterations, 0);
        }
        times.sort_by(f64::total_cmp);
        println!("| {name} | {:.1} | 0 |", times[1000] * 1e6);
    }
}
