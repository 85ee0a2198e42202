//! Central-difference and dense checks of the pieces of energy descent that have no public
//! face: the curvature operator (Woodbury solve and Haynsworth inertia), the continuation
//! spring's energy, gradient and Hessian, and the continuation tangent.

use nalgebra::{DMatrix, DVector, Isometry3, SMatrix, Translation3, UnitQuaternion, Vector3};

use super::super::block_tridiagonal::BlockTridiagonal;
use super::super::energy::{body_gradient, retract_into};
use super::super::newton::{newton, Budget};
use super::super::params::SolveParams;
use super::super::problem::{LoadFrame, Problem, TipCondition};
use super::super::setup::system_of;
use super::curvature::Curvature;
use super::objective::Objective;
use crate::math::Wrench;
use crate::rod::{ElementModel, Material, Rod, Section};

fn rod() -> Rod {
    Rod {
        length: 1.0,
        section: Section::general(3.0e-6, 1.1e-12, 0.8e-12, 1.5e-12),
        material: Material {
            youngs_modulus: 56e9,
            shear_modulus: 21.5e9,
            density: 1900.0,
        },
    }
}

/// A fixed pseudo-random sequence in (−1, 1).
fn sequence(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed;
    move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

/// (B + μM + Aᵀ(1 + μ)WA): Woodbury's solve agrees with the dense one to rounding
/// (cond ~ 1e3 here: 1e-10), and the Haynsworth count says positive definite exactly when
/// the dense eigenvalues do, for an indefinite B at shifts on both sides of the threshold.
#[test]
fn the_curvature_operator_solves_and_counts_as_the_dense_matrix_does() {
    let mut next = sequence(3);
    let blocks = 6;
    let mut b = BlockTridiagonal::<3>::zeros(blocks);
    let mut m = BlockTridiagonal::<3>::zeros(blocks);
    for j in 0..blocks {
        let a = SMatrix::<f64, 3, 3>::from_fn(|_, _| next());
        b.diagonal[j] = (a + a.transpose()) * 0.5 - SMatrix::identity() * 0.5;
        m.diagonal[j] = SMatrix::identity() * 2.0;
        if j > 0 {
            b.lower[j] = SMatrix::from_fn(|_, _| 0.3 * next());
            m.lower[j] = -SMatrix::<f64, 3, 3>::identity() * 0.5;
        }
    }
    let n = blocks * 3;
    let mut h = Curvature::<3>::new(blocks);
    h.tri = b.clone();
    let weights = [3.0, 0.5, 7.0];
    h.set_low_rank(3, n, weights);
    for r in 0..3 {
        h.rows[r] = DVector::from_fn(n, |_, _| next());
    }
    let g = DVector::from_fn(n, |_, _| next());
    for mu in [0.0, 0.2, 0.5, 1.0, 3.0] {
        let mut dense = b.to_dense() + m.to_dense() * mu;
        for (row, w) in h.rows.iter().zip(weights) {
            dense += row * row.transpose() * ((1.0 + mu) * w);
        }
        let lowest = dense.clone().symmetric_eigen().eigenvalues.min();
        let positive = h.factor(mu, &m);
        if lowest.abs() > 1e-6 {
            assert_eq!(positive, lowest > 0.0, "μ = {mu}: λ_min {lowest}");
        }
        if positive {
            let mut x = g.clone();
            h.solve_in_place(&mut x);
            let exact = dense.lu().solve(&g).expect("regular");
            assert!((&x - &exact).amax() < 1e-10 * exact.amax(), "μ = {mu}");
        }
    }
}

/// The continuation spring (shifted by a reaction, on a clamped tip) as a potential: its
/// gradient Tᵀτ is the derivative of the energy along the retraction and its Hessian the
/// second derivative (central differences, h = 1e-4 on rotations and 1e-6 on the axial
/// strain: truncation ~1e-8, rounding ~1e-8 of the entries; tested at 1e-5).
#[test]
fn the_spring_objective_has_the_gradient_and_hessian_of_its_energy() {
    let target = Isometry3::from_parts(
        Translation3::new(0.3, 0.1, 0.8),
        UnitQuaternion::from_scaled_axis(Vector3::new(0.2, 0.6, -0.1)),
    );
    let mut problem = Problem::new(
        rod(),
        ElementModel::ThinExtensible,
        4,
        TipCondition::Pose(target),
    );
    problem.gravity = Vector3::new(1.0, 2.0, -9.81);
    let system = system_of(&problem, &SolveParams::default()).expect("valid");
    let shift = nalgebra::Vector6::new(0.01, -0.02, 0.005, 0.03, -0.01, 0.02);
    let objective = Objective::penalised(&system, 0.3, Some(&shift)).expect("held");
    let mut next = sequence(11);
    let mut x = system.cold_start();
    for i in 0..x.q.len() {
        x.q[i] = if i % 4 == 3 {
            1e-3 * next()
        } else {
            0.4 * next()
        };
    }
    let point = objective.evaluate(&x);
    let n = x.q.len();
    let mut gradient = DVector::zeros(n);
    body_gradient(system.model, &x.q, &point.ev.tau, &mut gradient);
    let mut h = Curvature::<4>::new(4);
    let mut jac = Vec::new();
    objective.hessian::<4>(&point, &x.q, &mut h, &mut jac);
    let mut dense = h.tri.to_dense();
    for (row, w) in h.rows.iter().zip(h.weights) {
        dense += row * row.transpose() * w;
    }
    let steps = DVector::from_fn(n, |i, _| if i % 4 == 3 { 1e-6 } else { 1e-4 });
    let energy = |s: &DVector<f64>| {
        let mut y = x.clone();
        retract_into(system.model, &x.q, s, &mut y.q);
        objective.evaluate(&y).energy
    };
    let unit = |i: usize, h: f64| DVector::from_fn(n, |k, _| if k == i { h } else { 0.0 });
    for i in 0..n {
        let fd = (energy(&unit(i, steps[i])) - energy(&unit(i, -steps[i]))) / (2.0 * steps[i]);
        let err = (fd - gradient[i]).abs() / gradient.amax();
        assert!(err < 1e-6, "gradient[{i}]: {} vs {fd}", gradient[i]);
        for j in 0..n {
            let (a, b) = (unit(i, steps[i]), unit(j, steps[j]));
            let fd = (energy(&(&a + &b)) - energy(&(&a - &b)) - energy(&(&b - &a))
                + energy(&(-&a - &b)))
                / (4.0 * steps[i] * steps[j]);
            let scale = (dense[(i, i)].abs() * dense[(j, j)].abs()).sqrt().max(1e-3);
            let err = (fd - dense[(i, j)]).abs() / scale;
            assert!(
                err < 1e-5,
                "H[{i}][{j}] = {} vs {fd} ({err:e})",
                dense[(i, j)]
            );
        }
    }
}

/// The continuation tangent dx/dλ of a follower load (no potential, so the tangent path is
/// the one used) against central differences of the equilibria at λ ± 1e-4 (each solved to
/// 1e-13: error 1e-9; truncation h²|x'''| ~ 1e-8), tested at 1e-6 of the largest component.
#[test]
fn the_continuation_tangent_is_the_derivative_of_the_equilibrium_path() {
    let ei = rod().bending_stiffness_y();
    let tip = TipCondition::Load {
        wrench: Wrench::new(
            Vector3::new(0.3, 0.0, 0.5) * ei,
            Vector3::new(2.0, -1.0, 0.5) * ei,
        ),
        frame: LoadFrame::Tip,
    };
    let mut problem = Problem::new(rod(), ElementModel::Thin, 6, tip);
    problem.gravity = Vector3::new(0.0, 0.0, -9.81);
    let params = SolveParams {
        tolerance: 1e-13,
        ..SolveParams::default()
    };
    let system = system_of(&problem, &params).expect("valid");
    let mut budget = Budget::new(1000);
    let at = |lambda: f64, start, budget: &mut Budget| {
        newton(&system, lambda, start, &params, budget)
            .expect("converges")
            .state
    };
    let mid = at(0.5, system.cold_start(), &mut budget);
    let tangent = system.tangent(&mid, 0.5).expect("regular");
    let h = 1e-4;
    let plus = at(0.5 + h, mid.clone(), &mut budget);
    let minus = at(0.5 - h, mid.clone(), &mut budget);
    let fd: DMatrix<f64> =
        DMatrix::from_column_slice(mid.q.len(), 1, ((plus.q - minus.q) / (2.0 * h)).as_slice());
    let err = (fd.column(0) - &tangent.q).amax() / tangent.q.amax();
    assert!(
        err < 1e-6,
        "tangent {:?} vs {:?} ({err:e})",
        tangent.q.as_slice(),
        fd.as_slice()
    );
}
