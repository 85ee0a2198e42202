//! The banded contact step against the bordered one: the same linear system, so the same
//! step to rounding, for every model, tip condition and with friction.

use nalgebra::{DVector, Isometry3, Translation3, UnitQuaternion, Vector3};

use super::banded::{local_rows, set_contact_linear_solver, ContactLinearSolver};
use super::eval::{
    compliance, evaluate, evaluate_with, force_scale, path_compliance, ContactState,
};
use super::pairs::pair_rows;
use super::step::step_with;
use crate::contact::Environment;
use crate::math::Wrench;
use crate::rod::{ElementModel, Material, Rod, Section};
use crate::solve::setup::system_of;
use crate::solve::system::kkt::point_torques;
use crate::solve::{LoadFrame, Problem, SolveParams, TipCondition};

fn system(model: ElementModel, tip: TipCondition) -> super::super::system::System {
    let rod = Rod {
        length: 1.0,
        section: Section::circle(0.005),
        material: Material::ALUMINIUM,
    };
    let mut p = Problem::new(rod, model, 12, tip);
    p.gravity = Vector3::new(-2.0, 1.0, -9.81);
    system_of(&p, &SolveParams::default()).expect("system")
}

fn tips() -> Vec<TipCondition> {
    let pose = Isometry3::from_parts(
        Translation3::new(0.3, 0.05, 0.9),
        UnitQuaternion::from_scaled_axis(Vector3::new(0.1, 0.4, 0.05)),
    );
    vec![
        TipCondition::Load {
            wrench: Wrench::new(Vector3::new(0.0, 3.0, 0.0), Vector3::new(20.0, 5.0, -3.0)),
            frame: LoadFrame::World,
        },
        TipCondition::Pose(pose),
        TipCondition::Pin(Vector3::new(0.3, 0.02, 0.9)),
    ]
}

/// `contact::tests`' sphere, capsule and plane near the bent chain, with friction μ.
fn environment(friction: f64) -> Environment {
    super::tests::environment().with_friction(friction)
}

/// A bent state with forces (normal, and tangential with friction) on some slots.
fn state(sys: &super::super::system::System, obstacles: usize, friction: bool) -> ContactState {
    let n = sys.chain(sys.rod.length).num_coordinates();
    let mut x = ContactState::straight(sys, obstacles);
    x.state.q = DVector::from_fn(n, |i, _| 0.05 * ((i as f64) * 0.7).sin() + 0.02);
    for (k, l) in x.normal_forces.iter_mut().enumerate() {
        *l = if k % 3 == 1 {
            2.0 + k as f64 * 0.1
        } else {
            0.0
        };
    }
    if friction {
        x.friction_forces = (0..x.normal_forces.len())
            .map(|k| Vector3::new(0.1, -0.2, 0.05) * (k % 3) as f64)
            .collect();
    }
    x
}

#[test]
fn local_rows_are_the_pair_rows() {
    // V_c δθ = M_c s_q + V_c,q δθ_q and Σ V_cᵀ f = point_torques: a rewriting of sums of the
    // same products, equal to a few ε of the rows' size
    for model in [ElementModel::Planar, ElementModel::Thin, ElementModel::Full] {
        let sys = system(model, tips().remove(0));
        let env = environment(0.3);
        let ce = evaluate(&sys, &env, &state(&sys, 3, true), 1.0);
        let dofs = sys.model.dofs();
        let n = ce.ev.tau.len();
        let dq = DVector::from_fn(n, |i, _| ((i * 7 % 11) as f64 - 5.0) * 0.01);
        let mut checked = 0;
        let mut torques = DVector::zeros(n);
        let mut forces = Vec::new();
        let rows: Vec<_> = ce
            .pairs
            .iter()
            .map(|p| local_rows(&ce.ev.kin, p, dofs, true).expect("local rows"))
            .collect();
        for (pair, (q, twist, local)) in ce.pairs.iter().zip(&rows) {
            let v = pair_rows(&ce.ev.kin, pair, dofs, true);
            let mut s = nalgebra::Vector6::zeros();
            for j in 0..q * dofs {
                s += ce.ev.kin.columns[j] * dq[j];
            }
            let local_part = local * dq.rows(q * dofs, dofs);
            let banded = twist * s + local_part;
            let dense = &v * &dq;
            let scale = v.amax() * dq.amax() * n as f64;
            assert!(
                (&banded - &dense).amax() <= 1e-14 * scale,
                "{model}: {:?} rows differ by {:.1e}",
                pair.spot,
                (&banded - &dense).amax()
            );
            let f = Vector3::new(0.3, -1.0, 2.0) * (1.0 + pair.slot as f64);
            torques += v.rows(0, 3).transpose() * f;
            forces.push((*q, twist, local, f));
            checked += 1;
        }
        let sum = point_torques(&ce.ev.kin, dofs, &forces);
        assert!((&sum - &torques).amax() <= 1e-13 * torques.amax());
        assert!(checked > 5, "{model}: only {checked} pairs");
    }
}

#[test]
fn the_banded_step_is_the_bordered_step() {
    // the same linear system, two eliminations: the steps agree to the rounding of the
    // worse-conditioned one (the bordered system's Schur complements, cond ~1e6 here with
    // the soft ε = 1e-6/κ compliance of the contact rows): 1e-8 of the step; with the local
    // compliance ε = 1e-6/κ_e, n³ = 1728 times smaller, the conditioning (of a node and its
    // neighbouring curve's end, 2s/ε) n³ times worse: 1e-8·n³
    let models = [
        ElementModel::Planar,
        ElementModel::PlanarExtensible,
        ElementModel::Thin,
        ElementModel::ThinExtensible,
        ElementModel::Full,
    ];
    let mut compared = 0;
    for model in models {
        for tip in tips() {
            for friction in [0.0, 0.3] {
                let sys = system(model, tip);
                let env = environment(friction);
                for eps in [path_compliance(&sys), compliance(&sys, &env)] {
                    let tol = 1e-8 * path_compliance(&sys) / eps;
                    let x = state(&sys, 3, friction > 0.0);
                    let ce = evaluate_with(&sys, &env, &x, 1.0, eps);
                    let x = &ce.state;
                    let kappa = force_scale(&sys);
                    let active: Vec<bool> = ce
                        .pairs
                        .iter()
                        .map(|p| {
                            let l = x.normal_forces[p.slot];
                            p.kept && l - kappa * (p.gap + eps * l) > 0.0
                        })
                        .collect();
                    let slipping = vec![None; ce.pairs.len()];
                    set_contact_linear_solver(ContactLinearSolver::Bordered);
                    let dense = step_with(&sys, x, &ce, 1.0, &active, &slipping);
                    set_contact_linear_solver(ContactLinearSolver::Banded);
                    let banded = step_with(&sys, x, &ce, 1.0, &active, &slipping);
                    set_contact_linear_solver(ContactLinearSolver::Auto);
                    let ((dense, m), (banded, mb)) =
                        (dense.expect("bordered"), banded.expect("banded"));
                    assert_eq!(m, mb);
                    let dq = (&dense.state.q - &banded.state.q).amax() / dense.state.q.amax();
                    let dl = dense
                        .normal_forces
                        .iter()
                        .zip(&banded.normal_forces)
                        .map(|(a, b)| (a - b).abs())
                        .fold(0.0, f64::max)
                        / dense
                            .normal_forces
                            .iter()
                            .map(|a| a.abs())
                            .fold(1e-300, f64::max);
                    let df = (dense.state.reaction - banded.state.reaction).amax()
                        / dense.state.reaction.amax().max(1e-300);
                    let label = format!("{model}, {tip:?}, μ = {friction}, {m} active");
                    let label = format!("{label}, ε = {eps:.1e}");
                    assert!(dq < tol, "{label}: δθ differs by {dq:.1e}");
                    assert!(dl < tol, "{label}: δλ differs by {dl:.1e}");
                    assert!(
                        dense.state.reaction.amax() == 0.0 || df < tol,
                        "{label}: δF differs by {df:.1e}"
                    );
                    compared += usize::from(m > 0);
                }
            }
        }
    }
    assert!(compared >= 20, "only {compared} steps had active pairs");
}

#[test]
fn the_banded_matrix_matches_central_differences_of_the_residual() {
    // Every pair carrying its force and none active: the banded step solves
    // (∂τ̃/∂θ) δθ = −τ̃ − Σ_c V_cᵀ f_c (the forces dropping, δλ = −λ), ∂τ̃/∂θ at fixed
    // forces. With central differences of τ̃ (h = 1e-6: truncation h²|τ'''| ~ 1e-10 and
    // rounding ε|τ|/h ~ 1e-9 of the largest entry, as in the contact tests), the banded
    // step's δθ must satisfy the differenced system to those 1e-9 of the largest entry
    // times the step, and so a relative 1e-5 of the right-hand side (a wrong term of the
    // banded matrix leaves a residual of the order of r itself).
    for model in [
        ElementModel::Planar,
        ElementModel::ThinExtensible,
        ElementModel::Full,
    ] {
        let sys = system(model, tips().remove(0));
        let env = environment(0.0);
        let x = evaluate(&sys, &env, &state(&sys, 3, false), 1.0).state;
        let ce = evaluate(&sys, &env, &x, 1.0);
        let dofs = sys.model.dofs();
        let active = vec![false; ce.pairs.len()];
        let slipping = vec![None; ce.pairs.len()];
        set_contact_linear_solver(ContactLinearSolver::Banded);
        let step = step_with(&sys, &x, &ce, 1.0, &active, &slipping);
        set_contact_linear_solver(ContactLinearSolver::Auto);
        let dq = step.expect("banded step").0.state.q;
        let mut r = -&ce.ev.tau;
        let mut carried = 0;
        for pair in &ce.pairs {
            let f = super::eval::pair_force(&x, pair);
            if f != Vector3::zeros() {
                r -= pair_rows(&ce.ev.kin, pair, dofs, false)
                    .rows(0, 3)
                    .transpose()
                    * f;
                carried += 1;
            }
        }
        assert!(carried >= 5, "{model}: only {carried} pairs carry a force");
        let fd = super::tests::tau_by_differences(&sys, &env, &x);
        let residual = (&fd * &dq - &r).amax();
        let bound = 1e-5 * r.amax();
        assert!(
            residual <= bound,
            "{model}: |∂τ̃/∂θ δθ − r| = {residual:.1e} > {bound:.1e}"
        );
    }
}
