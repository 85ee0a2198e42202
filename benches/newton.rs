//! Cost of one Newton iteration: forward kinematics, joint residual, Newton matrix and the
//! linear solve, for the O(N) structured path against the dense O(N³) oracle.
//!
//! `cargo bench --bench newton` measures, then prints the README's "One Newton iteration"
//! table from this run's medians. `rodchain bench` measures whole solves instead: the time
//! per iteration against one forward pass, and the structured path against the dense oracle,
//! in one process.

#[path = "support/medians.rs"]
mod medians;

use criterion::{black_box, BenchmarkId, Criterion};
use nalgebra::{DMatrix, DVector, Vector3};
use rodchain::rod::{Chain, ElementModel, Material, Rod, Section};
use rodchain::solve::oracle::{dense_solve, dense_tangent};
use rodchain::solve::oracle::{joint_residual, LoadState, Loads, Tangent};

/// The chains timed on the structured path.
const SIZES: [usize; 7] = [25, 50, 100, 200, 400, 800, 1600];
/// The chains also timed on the dense oracle (O(N³): the larger ones take seconds each).
const DENSE_SIZES: [usize; 3] = [25, 50, 100];

fn setup(n: usize) -> (Chain, Loads, DVector<f64>) {
    let rod = Rod {
        length: 1.0,
        section: Section::circle(1e-3),
        material: Material {
            youngs_modulus: 56e9,
            shear_modulus: 21.5e9,
            density: 1900.0,
        },
    };
    let chain = Chain::new(rod, ElementModel::Thin, n);
    let q = DVector::from_fn(chain.num_coordinates(), |i, _| {
        0.3 * ((i as f64) * 0.7).sin() / n as f64
    });
    let loads = Loads {
        tip_force: Vector3::new(0.1, 0.05, -0.02),
        tip_couple: Vector3::new(0.0, 0.01, 0.002),
        gravity: Vector3::new(0.0, 0.0, -9.81),
        mass_per_length: rod.mass_per_length(),
        ..Loads::default()
    };
    (chain, loads, q)
}

fn structured_iteration(chain: &Chain, loads: &Loads, q: &DVector<f64>) -> DMatrix<f64> {
    let (k, _) = chain.stiffness();
    let kin = chain.forward(q);
    let ls = LoadState::new(loads, &kin, chain.segment_length());
    let tau = joint_residual(&k, q, &kin, &ls);
    let rhs = DMatrix::from_column_slice(tau.len(), 1, tau.as_slice());
    Tangent::new(&k, &kin, &ls).solve(&rhs).unwrap_or(rhs)
}

fn dense_iteration(chain: &Chain, loads: &Loads, q: &DVector<f64>) -> DMatrix<f64> {
    let (k, _) = chain.stiffness();
    let kin = chain.forward(q);
    let ls = LoadState::new(loads, &kin, chain.segment_length());
    let tau = joint_residual(&k, q, &kin, &ls);
    let rhs = DMatrix::from_column_slice(tau.len(), 1, tau.as_slice());
    dense_solve(&dense_tangent(&k, &kin, loads, &ls), &rhs).unwrap_or(rhs)
}

fn newton_iteration(c: &mut Criterion) {
    let mut group = c.benchmark_group("newton_iteration_structured");
    for n in SIZES {
        let (chain, loads, q) = setup(n);
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| structured_iteration(black_box(&chain), &loads, &q))
        });
    }
    group.finish();
    let mut group = c.benchmark_group("newton_iteration_dense");
    group.sample_size(10);
    for n in DENSE_SIZES {
        let (chain, loads, q) = setup(n);
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| dense_iteration(black_box(&chain), &loads, &q))
        });
    }
    group.finish();
}

/// The structured and dense times of this run as the README's table, with the ratio of the
/// longest to the shortest structured chain.
fn print_table(medians: &std::collections::BTreeMap<String, f64>) {
    let get = |path: &str, n: usize| {
        medians
            .get(&format!("newton_iteration_{path}/{n}"))
            .copied()
    };
    println!();
    println!("| n (elements) | N (coordinates) | structured | dense | dense / structured |");
    println!("|---:|---:|---:|---:|---:|");
    for n in SIZES {
        let Some(s) = get("structured", n) else {
            continue;
        };
        let dense = get("dense", n);
        println!(
            "| {n} | {} | {} | {} | {} |",
            3 * n,
            medians::format_seconds(s),
            dense.map_or(String::new(), medians::format_seconds),
            dense.map_or(String::new(), |d| format!("{:.0}", d / s)),
        );
    }
    let (first, last) = (SIZES[0], SIZES[SIZES.len() - 1]);
    if let (Some(a), Some(b)) = (get("structured", first), get("structured", last)) {
        println!();
        println!(
            "t({last})/t({first}) = {:.0} for a {}× longer chain (a cubic method would give {}).",
            b / a,
            last / first,
            (last / first).pow(3)
        );
    }
}

fn main() {
    let run = medians::Run::start();
    let mut c = run.criterion();
    newton_iteration(&mut c);
    c.final_summary();
    print_table(&run.medians());
}
