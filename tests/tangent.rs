//! The Newton matrix: the dense oracle is ∂τ/∂θ (central differences), and the O(N)
//! structured form agrees with the oracle in product and in solve.

use nalgebra::{DMatrix, DVector, Vector3, Vector6};
use proptest::prelude::*;
use rodchain::math::Wrench;
use rodchain::rod::{Chain, ElementModel};
use rodchain::solve::oracle::{dense_solve, dense_tangent};
use rodchain::solve::oracle::{joint_residual, LoadState, Loads, Tangent};

mod common;

use common::{anisotropic_rod as rod, MODELS};

fn residual(chain: &Chain, loads: &Loads, q: &DVector<f64>) -> DVector<f64> {
    let (k, _) = chain.stiffness();
    let kin = chain.forward(q);
    let ls = LoadState::new(loads, &kin, chain.segment_length());
    joint_residual(&k, q, &kin, &ls)
}

fn random_case(seed: &[f64], model: ElementModel, n: usize) -> (Chain, Loads, DVector<f64>) {
    let chain = Chain::new(rod(), model, n);
    let mut it = seed.iter().cycle().copied();
    let mut next = move || it.next().unwrap_or(0.3);
    let dofs = chain.num_coordinates();
    let mut q = DVector::zeros(dofs);
    for b in chain.blocks() {
        for i in 0..b.dim() {
            let scale = match b.kind {
                rodchain::rod::BlockKind::Prismatic(_) => 1e-3,
                _ => 0.6,
            };
            q[b.start + i] = scale * next();
        }
    }
    let v = |a: f64, b: f64, c: f64| Vector3::new(a, b, c);
    let loads = Loads {
        tip_force: v(next(), next(), next()) * 0.05,
        tip_couple: v(next(), next(), next()) * 0.02,
        spatial_wrench: Vector6::new(next(), next(), next(), next(), next(), next()) * 0.03,
        follower: Wrench::new(
            v(next(), next(), next()) * 0.02,
            v(next(), next(), next()) * 0.05,
        ),
        gravity: v(next(), next(), next()) * 9.81,
        mass_per_length: 0.02,
    };
    (chain, loads, q)
}

fn tangents(chain: &Chain, loads: &Loads, q: &DVector<f64>) -> (DMatrix<f64>, Tangent) {
    let (k, _) = chain.stiffness();
    let kin = chain.forward(q);
    let ls = LoadState::new(loads, &kin, chain.segment_length());
    (
        dense_tangent(&k, &kin, loads, &ls),
        Tangent::new(&k, &kin, &ls),
    )
}

/// Each load kind alone, so that no term hides behind a larger one.
fn single_load_kinds(all: &Loads) -> Vec<(&'static str, Loads)> {
    let none = Loads {
        mass_per_length: all.mass_per_length,
        ..Loads::default()
    };
    vec![
        (
            "tip force",
            Loads {
                tip_force: all.tip_force,
                ..none
            },
        ),
        (
            "tip couple",
            Loads {
                tip_couple: all.tip_couple,
                ..none
            },
        ),
        (
            "spatial wrench",
            Loads {
                spatial_wrench: all.spatial_wrench,
                ..none
            },
        ),
        (
            "follower",
            Loads {
                follower: all.follower,
                ..none
            },
        ),
        (
            "gravity",
            Loads {
                gravity: all.gravity,
                ..none
            },
        ),
        ("all", *all),
    ]
}

/// Central differences of τ, compared on the load-dependent part K − K_θ (K_θ is linear and
/// would dominate max|K|). Step h = 1e-5 for rotations, 1e-6 for strains (|q| ~ 1e-3):
/// truncation h²/6·|τ'''| ≲ 1e-10·|K_load|, rounding ε·|K_θ q|/h ≲ 1e-16·40/1e-6 = 4e-9 against
/// |K_load| ~ 1e-2: the tolerance 2e-6 relative to max|K − K_θ| is 100× above both.
#[test]
fn dense_tangent_is_the_derivative_of_the_residual_for_every_model_and_load() {
    let seed = [
        0.3, -0.7, 0.45, 0.12, -0.33, 0.81, -0.52, 0.27, 0.66, -0.18, 0.94, -0.41, 0.05,
    ];
    for model in MODELS {
        let (chain, all, q) = random_case(&seed, model, 4);
        for (kind, loads) in single_load_kinds(&all) {
            let (k_dense, _) = tangents(&chain, &loads, &q);
            let (stiffness, _) = chain.stiffness();
            let n = q.len();
            let mut fd = DMatrix::zeros(n, n);
            for j in 0..n {
                let h = if q[j].abs() < 0.01 { 1e-6 } else { 1e-5 };
                let mut qp = q.clone();
                qp[j] += h;
                let mut qm = q.clone();
                qm[j] -= h;
                let col =
                    (residual(&chain, &loads, &qp) - residual(&chain, &loads, &qm)) / (2.0 * h);
                fd.set_column(j, &col);
            }
            let k_load = &k_dense - DMatrix::from_diagonal(&stiffness);
            // A planar chain under a couple has K = K_θ exactly: compare at the 1e-2 scale then.
            let scale = k_load.amax().max(1e-2);
            let err = (&fd - &k_dense).amax() / scale;
            assert!(
                err < 2e-6,
                "{model}/{kind}: dense K differs from ∂τ/∂θ by {err:e} of max|K − K_θ| = {scale:e}"
            );
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    /// Both forms are assembled from the same wrenches but by different formulas; the solve
    /// is exact in exact arithmetic, so agreement is at rounding level (cond(K)·ε ≲ 1e-11).
    #[test]
    fn structured_solve_matches_dense_oracle(seed in proptest::collection::vec(-1.0f64..1.0, 24), m in 0usize..5, n in 1usize..9) {
        let model = MODELS[m];
        let (chain, loads, q) = random_case(&seed, model, n);
        let (k_dense, tangent) = tangents(&chain, &loads, &q);
        let size = q.len();
        let x = DVector::from_fn(size, |i, _| seed[i % seed.len()] + 0.1);
        let y_dense = &k_dense * &x;
        let y_fast = tangent.apply(&x);
        let rel = (&y_dense - &y_fast).amax() / y_dense.amax();
        prop_assert!(rel < 1e-11, "{}: K x differs by {:e}", model, rel);
        let rhs = DMatrix::from_fn(size, 3, |i, j| seed[(i + 7 * j) % seed.len()]);
        let sol_dense = dense_solve(&k_dense, &rhs).unwrap();
        let sol_fast = tangent.solve(&rhs).unwrap();
        let rel = (&sol_dense - &sol_fast).amax() / sol_dense.amax();
        prop_assert!(rel < 1e-9, "{}: solve differs by {:e}", model, rel);
    }
}

/// The stretched S-bend (glass fibre, r = 1 mm, L = 0.3 m, clamps 0.3009 m apart along the
/// axis and 24.6 mm aside, ~1130 N of tension: T·L²/EI ≈ 2·10³, 48 boundary-layer widths
/// √(EI/T) in L), where the held tip's Newton iteration stalled: the Newton matrix is
/// ∂τ/∂θ there too, at n = 20, 50 and 100, with the clamp's reaction as the dead spatial
/// wrench it is in the residual. Steps h = 1e-6 for rotations, 1e-8 for strains (~1e-3):
/// truncation h²/6·|τ'''| and rounding ε·|τ|/h are both below 1e-9 of max|K|; measured
/// 2e-11 to 5e-10, so 1e-7 is a test that a dropped term of relative size 1e-7 fails.
#[test]
fn dense_tangent_is_the_derivative_of_the_residual_on_a_stretched_s_bend() {
    use nalgebra::{Isometry3, Translation3, UnitQuaternion};
    use rodchain::rod::BlockKind;
    use rodchain::solve::{solve, Problem, SolveParams, TipCondition};
    let tip = TipCondition::Pose(Isometry3::from_parts(
        Translation3::new(0.0246, 0.0, 0.3009),
        UnitQuaternion::identity(),
    ));
    for n in [20, 50, 100] {
        let problem = Problem::new(
            common::paper_rod(0.3, 0.0),
            ElementModel::ThinExtensible,
            n,
            tip,
        );
        let s = solve(&problem, &SolveParams::default(), None)
            .unwrap_or_else(|e| panic!("n = {n}: {e}"));
        let (chain, q) = (s.chain, s.state.q.clone());
        let tension = s.state.reaction[5];
        assert!(tension > 1000.0, "n = {n}: tension {tension} N");
        // the base is B = W: the reaction is the spatial wrench about B's origin on the tip
        let loads = Loads {
            spatial_wrench: s.state.reaction,
            ..Loads::default()
        };
        let (k_dense, tangent) = tangents(&chain, &loads, &q);
        let size = q.len();
        let mut fd = DMatrix::zeros(size, size);
        let mut strain = vec![false; size];
        for b in chain.blocks() {
            if let BlockKind::Prismatic(_) = b.kind {
                (b.start..b.start + b.dim()).for_each(|i| strain[i] = true);
            }
        }
        for j in 0..size {
            let h = if strain[j] { 1e-8 } else { 1e-6 };
            let mut qp = q.clone();
            qp[j] += h;
            let mut qm = q.clone();
            qm[j] -= h;
            let col = (residual(&chain, &loads, &qp) - residual(&chain, &loads, &qm)) / (2.0 * h);
            fd.set_column(j, &col);
        }
        let scale = k_dense.amax();
        let err = (&fd - &k_dense).amax() / scale;
        let structured = (tangent.to_dense() - &k_dense).amax() / scale;
        println!("n = {n}: T = {tension:.1} N, max|K − FD|/max|K| = {err:.1e}, structured {structured:.1e}");
        assert!(
            err < 1e-7,
            "n = {n}: dense K differs from ∂τ/∂θ by {err:e} of max|K| = {scale:e}"
        );
        assert!(
            structured < 1e-12,
            "n = {n}: the generators differ from the dense K by {structured:e}"
        );
    }
}
