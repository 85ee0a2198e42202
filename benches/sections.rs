//! What section wrenches and stresses cost against the solve they come from.
//!
//! `cargo bench --bench sections` measures, then prints its table from this run's medians:
//! per n, one forward-kinematics pass of the chain (`Chain::forward`, the cheapest thing a
//! solve does per iteration), `Solution::sections` (one forward pass and one suffix sum of
//! the loads), the peak stress over those sections (`peak_stress`) for a solid circle (72
//! boundary points and the two of each section's largest bending stress) and for a
//! rectangle (9 per side, corners included: 32), and a warm solve (the solution's
//! state as the start, the load 1 % larger: what one engine step pays). A solve computes
//! no section (`solve` never calls `sections`), so it pays nothing for them unless asked.
//! The rod: glass fibre, L = 1 m, r = 1 mm, thin model, a spatial dead tip force and torque
//! (PL²/EI = 3, a 0.01 N·m torque).

#[path = "support/medians.rs"]
mod medians;

use std::time::Duration;

use criterion::{black_box, BenchmarkId};
use nalgebra::Vector3;
use rodchain::math::Wrench;
use rodchain::rod::{ElementModel, Material, Rod, Section, SectionShape, StressModel};
use rodchain::solve::{peak_stress, solve, LoadFrame, Problem, SolveParams, TipCondition};

const SIZES: [usize; 3] = [50, 200, 800];
const STEPS: [&str; 5] = [
    "forward",
    "sections",
    "stress_circle",
    "stress_rectangle",
    "warm_solve",
];

fn problem(n: usize, scale: f64) -> Problem {
    let rod = Rod {
        length: 1.0,
        section: Section::circle(1e-3),
        material: Material {
            youngs_modulus: 56e9,
            shear_modulus: 21.5e9,
            density: 0.0,
        },
    };
    let p = 3.0 * rod.bending_stiffness_y() / (rod.length * rod.length);
    let tip = TipCondition::Load {
        wrench: Wrench::new(
            Vector3::new(0.0, 0.0, 0.01) * scale,
            Vector3::new(p, 0.4 * p, 0.0) * scale,
        ),
        frame: LoadFrame::World,
    };
    Problem::new(rod, ElementModel::Thin, n, tip)
}

fn main() {
    let run = medians::Run::start();
    let mut c = run.criterion();
    let circle = StressModel::new(SectionShape::Circle { radius: 1e-3 }, Some(300e6));
    let rectangle = StressModel::new(
        SectionShape::Rectangle {
            width: 2e-3,
            height: 1e-3,
        },
        Some(300e6),
    );
    let params = SolveParams::default();
    for n in SIZES {
        let base = problem(n, 1.0);
        let solution = solve(&base, &params, None).expect("the cantilever solves");
        let sections = solution.sections();
        let next = problem(n, 1.01);
        let mut group = c.benchmark_group("sections");
        group
            .sample_size(30)
            .warm_up_time(Duration::from_millis(300))
            .measurement_time(Duration::from_secs(1));
        let id = |name: &str| BenchmarkId::new(name, n);
        group.bench_function(id("forward"), |b| {
            b.iter(|| solution.chain.forward(black_box(&solution.state.q)))
        });
        group.bench_function(id("sections"), |b| {
            b.iter(|| black_box(&solution).sections())
        });
        group.bench_function(id("stress_circle"), |b| {
            b.iter(|| peak_stress(black_box(&sections), &circle))
        });
        group.bench_function(id("stress_rectangle"), |b| {
            b.iter(|| peak_stress(black_box(&sections), &rectangle))
        });
        group.bench_function(id("warm_solve"), |b| {
            b.iter(|| solve(black_box(&next), &params, Some(&solution.state)))
        });
        group.finish();
    }
    c.final_summary();
    let medians = run.medians();
    println!();
    println!("| n | forward pass | sections | / forward | peak stress, circle | / forward | peak stress, rectangle | / forward | warm solve | sections + circle stress / warm solve |");
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    let (mut lo, mut hi) = (f64::MAX, 0.0f64);
    for n in SIZES {
        let t: Vec<Option<f64>> = STEPS
            .iter()
            .map(|s| medians.get(&format!("sections/{s}/{n}")).copied())
            .collect();
        let [Some(f), Some(s), Some(sc), Some(sr), Some(w)] = t[..] else {
            continue;
        };
        let fmt = medians::format_seconds;
        println!(
            "| {n} | {} | {} | {:.1}× | {} | {:.1}× | {} | {:.1}× | {} | {:.3} |",
            fmt(f),
            fmt(s),
            s / f,
            fmt(sc),
            sc / f,
            fmt(sr),
            sr / f,
            fmt(w),
            (s + sc) / w
        );
        (lo, hi) = (lo.min(s / f), hi.max(s / f));
    }
    if lo <= hi {
        println!();
        println!(
            "A solve computes no section; asked for, the sections cost {lo:.1}–{hi:.1}× one forward-kinematics pass."
        );
    }
}
