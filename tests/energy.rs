//! The energy in body coordinates (`docs/solver.md` §2): its gradient, block-tridiagonal
//! Hessian and tip Jacobian are the derivatives of E and of the tip pose along the
//! retraction θ ⊕ (ψ, ε) (central differences), the gradient is the joint residual carried
//! to body coordinates, and the Hessian's inertia is the dense Newton matrix's at equilibria.

use nalgebra::{DMatrix, DVector, Isometry3, Vector3};
use rodchain::rod::{BlockKind, Chain, ElementModel};
use rodchain::solve::oracle::dense_tangent;
use rodchain::solve::oracle::{body_derivatives, potential, retract};
use rodchain::solve::oracle::{LoadState, Loads};

mod common;

use common::{anisotropic_rod as rod, MODELS};

/// A chain of `n` elements at a configuration of large rotations (up to 0.6 rad per joint,
/// planar chains in their plane) and strains of 1e-3, from a fixed pseudo-random sequence.
fn configuration(model: ElementModel, n: usize, seed: u64) -> (Chain, DVector<f64>) {
    let chain = Chain::new(rod(), model, n);
    let mut state = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    let mut next = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    let mut q = DVector::zeros(chain.num_coordinates());
    for b in chain.blocks() {
        for i in 0..b.dim() {
            let scale = match b.kind {
                BlockKind::Prismatic(_) => 1e-3,
                _ => 0.6,
            };
            q[b.start + i] = scale * next();
        }
    }
    (chain, q)
}

/// Conservative loads of the size of the rod's bending stiffness (EI ≈ 0.05 N·m²): a dead
/// tip force, weight, and for a planar chain a couple about y.
fn loads(model: ElementModel) -> Vec<(&'static str, Loads)> {
    let planar = model.is_planar();
    let lateral = |v: Vector3<f64>| {
        if planar {
            Vector3::new(v.x, 0.0, v.z)
        } else {
            v
        }
    };
    let none = Loads {
        mass_per_length: 0.02,
        ..Loads::default()
    };
    let mut out = vec![
        (
            "tip force",
            Loads {
                tip_force: lateral(Vector3::new(0.07, -0.04, -0.05)),
                ..none
            },
        ),
        (
            "weight",
            Loads {
                gravity: lateral(Vector3::new(3.0, 5.0, -9.81)),
                ..none
            },
        ),
    ];
    if planar {
        out.push((
            "couple",
            Loads {
                tip_couple: Vector3::new(0.0, 0.03, 0.0),
                ..none
            },
        ));
    }
    out
}

/// The step sizes: 1e-6 for the axial strain (its stiffness EAδ ≈ 4e4 N is 1e5× the
/// others, so a common step would bury the other coordinates in its rounding), 1e-4 for
/// rotations and shear strains.
fn steps(chain: &Chain) -> DVector<f64> {
    let mut h = DVector::zeros(chain.num_coordinates());
    for b in chain.blocks() {
        for i in 0..b.dim() {
            h[b.start + i] = match b.kind {
                BlockKind::Prismatic(axes) if axes[i] == 2 => 1e-6,
                _ => 1e-4,
            };
        }
    }
    h
}

fn unit(n: usize, i: usize, h: f64) -> DVector<f64> {
    let mut v = DVector::zeros(n);
    v[i] = h;
    v
}

/// Central differences of E(q ⊕ h eᵢ): truncation h²/6·|E'''| ≲ 1e-9·|g|, rounding
/// ε|E|/h ≈ 2e-16·0.1/1e-6 = 2e-11 absolute; the tolerance 1e-7 of the largest entry is
/// 100× above both.
#[test]
fn body_gradient_is_the_derivative_of_the_energy_along_the_retraction() {
    for model in MODELS {
        for (kind, loads) in loads(model) {
            let (chain, q) = configuration(model, 5, 3);
            let d = body_derivatives(&chain, &loads, &q);
            let h = steps(&chain);
            let n = q.len();
            let fd = DVector::from_fn(n, |i, _| {
                let e =
                    |s: f64| potential(&chain, &loads, &retract(&chain, &q, &unit(n, i, s * h[i])));
                (e(1.0) - e(-1.0)) / (2.0 * h[i])
            });
            for i in 0..n {
                let scale = d.gradient.amax();
                let err = (fd[i] - d.gradient[i]).abs() / scale;
                assert!(
                    err < 1e-7,
                    "{model}/{kind}: gradient[{i}] {} vs central difference {} ({err:e})",
                    d.gradient[i],
                    fd[i]
                );
            }
        }
    }
}

/// Second differences of E along pairs of coordinates: truncation h²/12·|E''''| ≲ 1e-9
/// relative, rounding 4ε|E|/(hᵢhⱼ) ≤ 8e-17/1e-12 ≈ 1e-4 absolute on the strain–strain
/// entries (which are ~4e4) and 1e-9 on the rotation ones (~0.1). Each entry is compared
/// with √|HᵢᵢHⱼⱼ|, at 1e-6: 100× above the largest of those.
#[test]
fn body_hessian_is_the_second_derivative_of_the_energy_along_the_retraction() {
    for model in MODELS {
        for (kind, loads) in loads(model) {
            let (chain, q) = configuration(model, 4, 11);
            let d = body_derivatives(&chain, &loads, &q);
            let h = steps(&chain);
            let n = q.len();
            let e = |step: DVector<f64>| potential(&chain, &loads, &retract(&chain, &q, &step));
            for i in 0..n {
                for j in 0..n {
                    let (a, b) = (unit(n, i, h[i]), unit(n, j, h[j]));
                    let fd =
                        (e(&a + &b) - e(&a - &b) - e(&b - &a) + e(-&a - &b)) / (4.0 * h[i] * h[j]);
                    let scale = (d.hessian[(i, i)].abs() * d.hessian[(j, j)].abs())
                        .sqrt()
                        .max(1e-3);
                    let err = (fd - d.hessian[(i, j)]).abs() / scale;
                    assert!(
                        err < 1e-6,
                        "{model}/{kind}: H[{i}][{j}] = {} vs second difference {fd} ({err:e})",
                        d.hessian[(i, j)]
                    );
                }
            }
            // block tridiagonal: bodies more than one apart do not interact
            let dofs = model.dofs();
            for i in 0..n {
                for j in 0..n {
                    if (i / dofs).abs_diff(j / dofs) > 1 {
                        assert_eq!(d.hessian[(i, j)], 0.0, "{model}/{kind}: H[{i}][{j}]");
                    }
                }
            }
        }
    }
}

/// The tip pose's derivative along the retraction: rows 0–2 the rotation log(R_tᵀ R_t(h))/h
/// in the tip frame, rows 3–5 the position; central differences (truncation ~1e-9) at 1e-7.
#[test]
fn tip_jacobian_is_the_derivative_of_the_tip_pose_along_the_retraction() {
    for model in MODELS {
        let (chain, q) = configuration(model, 5, 7);
        let loads = Loads::default();
        let d = body_derivatives(&chain, &loads, &q);
        let h = steps(&chain);
        let n = q.len();
        let tip = |s: &DVector<f64>| chain.forward(&retract(&chain, &q, s)).tip.isometry();
        let t0: Isometry3<f64> = tip(&DVector::zeros(n));
        for i in 0..n {
            let (plus, minus) = (tip(&unit(n, i, h[i])), tip(&unit(n, i, -h[i])));
            let rot = (t0.rotation.inverse() * plus.rotation).scaled_axis()
                - (t0.rotation.inverse() * minus.rotation).scaled_axis();
            let pos = plus.translation.vector - minus.translation.vector;
            let fd =
                nalgebra::Vector6::new(rot.x, rot.y, rot.z, pos.x, pos.y, pos.z) / (2.0 * h[i]);
            let col = d.tip_jacobian.column(i);
            let scale = col.amax().max(1e-3);
            let err = (fd - col).amax() / scale;
            assert!(
                err < 1e-7,
                "{model}: tip Jacobian column {i}: {col:?} vs {fd:?} ({err:e})"
            );
        }
    }
}

/// The gradient in body coordinates is g_ψ = Tᵀτ with T = ∂θ/∂ψ: checked here by carrying a
/// random body step to joint coordinates by central differences of the retraction and
/// comparing gᵀψ with τᵀ(Tψ).
#[test]
fn body_gradient_pairs_with_the_joint_residual_through_the_retraction() {
    for model in MODELS {
        for (kind, loads) in loads(model) {
            let (chain, q) = configuration(model, 6, 5);
            let d = body_derivatives(&chain, &loads, &q);
            let (stiffness, _) = chain.stiffness();
            let kin = chain.forward(&q);
            let state = LoadState::new(&loads, &kin, chain.segment_length());
            let tau = rodchain::solve::oracle::joint_residual(&stiffness, &q, &kin, &state);
            let step = DVector::from_fn(q.len(), |i, _| ((i * 7 % 5) as f64 - 2.0) * 1e-6);
            let dq = (retract(&chain, &q, &step) - retract(&chain, &q, &(-&step))) / 2.0;
            let lhs = d.gradient.dot(&step);
            let rhs = tau.dot(&dq);
            let err = (lhs - rhs).abs() / (d.gradient.abs().dot(&step.abs()));
            assert!(err < 1e-8, "{model}/{kind}: gᵀψ = {lhs:e}, τᵀδθ = {rhs:e}");
        }
    }
}

/// Sylvester: at an equilibrium H_ψ = Tᵀ H_θ T, so the two have the same inertia. The
/// equilibria are the straight rod under an axial tip force and a little weight along the
/// axis: stable below the first Euler load, a saddle with one, two or several buckling
/// modes above it (the two bending axes differ: I_xx = 1.375 I_yy).
#[test]
fn body_hessian_inertia_equals_the_dense_newton_matrix_inertia_at_equilibria() {
    let euler = |chain: &Chain| {
        std::f64::consts::PI.powi(2) * chain.rod.bending_stiffness_y()
            / (4.0 * chain.length.powi(2))
    };
    for model in MODELS {
        for factor in [0.5, 1.5, 5.0, 12.0, 40.0] {
            let chain = Chain::new(rod(), model, 8);
            let loads = Loads {
                tip_force: Vector3::new(0.0, 0.0, -factor * euler(&chain)),
                gravity: Vector3::new(0.0, 0.0, -9.81),
                // weight 0.02 N/m: 6 % of the self-weight buckling load 7.84 EI/L³
                mass_per_length: 0.002,
                ..Loads::default()
            };
            let q = DVector::zeros(chain.num_coordinates());
            let d = body_derivatives(&chain, &loads, &q);
            let dense = dense_inertia(&chain, &loads, &q);
            if factor < 1.0 {
                assert_eq!(dense.0, 0, "{model}: straight below P_cr is stable");
            }
            assert_eq!(
                (d.inertia.negative, d.inertia.positive),
                dense,
                "{model} at {factor}·P_cr (straight)"
            );
        }
    }
}

/// (negative, positive) eigenvalue counts of sym(K) (K = ∂τ/∂θ, the dense oracle).
fn dense_inertia(chain: &Chain, loads: &Loads, q: &DVector<f64>) -> (usize, usize) {
    let (stiffness, _) = chain.stiffness();
    let kin = chain.forward(q);
    let state = LoadState::new(loads, &kin, chain.segment_length());
    let k = dense_tangent(&stiffness, &kin, loads, &state);
    let h: DMatrix<f64> = (&k + k.transpose()) * 0.5;
    let eig = h.symmetric_eigen();
    let scale = eig.eigenvalues.amax();
    let neg = eig
        .eigenvalues
        .iter()
        .filter(|&&v| v < -1e-9 * scale)
        .count();
    let pos = eig
        .eigenvalues
        .iter()
        .filter(|&&v| v > 1e-9 * scale)
        .count();
    (neg, pos)
}

/// Random equilibria, free tips: dead tip forces and weight of random directions and sizes
/// up to α = 30, solved (stable ones found by descent) and the straight columns above as
/// saddles; at each, the body Hessian's LDLᵀ inertia equals the dense Newton matrix's.
#[test]
fn body_hessian_inertia_equals_the_dense_one_at_random_equilibria() {
    use rodchain::solve::{solve, Problem, SolveParams, TipCondition};
    let mut state = 7u64;
    let mut next = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    for model in MODELS {
        for _ in 0..4 {
            let chain = Chain::new(rod(), model, 10);
            let ei = rod().bending_stiffness_y();
            let planar = model.is_planar();
            let mut force =
                Vector3::new(next(), if planar { 0.0 } else { next() }, next()) * 30.0 * ei;
            if force.norm() < 1e-3 {
                force.x = ei;
            }
            let gravity = Vector3::new(next(), if planar { 0.0 } else { next() }, next()) * 9.81;
            let mut problem = Problem::new(
                rod(),
                model,
                10,
                TipCondition::Load {
                    wrench: rodchain::math::Wrench::new(Vector3::zeros(), force),
                    frame: rodchain::solve::LoadFrame::World,
                },
            );
            problem.gravity = gravity;
            let params = SolveParams {
                assess_stability: false,
                ..SolveParams::default()
            };
            let s = solve(&problem, &params, None).expect("solves");
            let loads = Loads {
                tip_force: force,
                gravity,
                mass_per_length: rod().mass_per_length(),
                ..Loads::default()
            };
            let d = body_derivatives(&chain, &loads, &s.state.q);
            let dense = dense_inertia(&chain, &loads, &s.state.q);
            assert_eq!(
                (d.inertia.negative, d.inertia.positive),
                dense,
                "{model}: force {force:?}, gravity {gravity:?}"
            );
        }
    }
}

/// Held tips: the solver's verdict (negative eigenvalues of the Hessian reduced to the held
/// directions, by Haynsworth on the bordered matrix) equals the dense count: the joint
/// Hessian sym(K) under the reaction, projected on null(J) (PHP + μ(I − P) with μ above its
/// spectrum), at clamped arcs of ½ and 1½ turns (stable, and unstable out of the plane) and
/// at pins, for the spatial models.
#[test]
fn reduced_inertia_of_held_tips_equals_the_dense_projected_count() {
    use rodchain::solve::oracle::point_velocity_map;
    use rodchain::solve::{solve, Problem, SolveError, SolveParams, Stability, TipCondition};
    let params = SolveParams {
        seek_stable_branch: false,
        ..SolveParams::default()
    };
    let arc = |turns: f64| {
        let th: f64 = 2.0 * std::f64::consts::PI * turns;
        TipCondition::TurnedPose {
            position: Vector3::new((1.0 - th.cos()) / th, 0.0, th.sin() / th),
            rotation_vector: Vector3::new(0.0, th, 0.0),
        }
    };
    let tips = [
        ("arc ½", arc(0.5)),
        ("arc 1½", arc(1.5)),
        ("pin", TipCondition::Pin(Vector3::new(0.3, 0.2, 0.8))),
        ("pin near", TipCondition::Pin(Vector3::new(0.05, 0.0, 0.3))),
    ];
    for model in [ElementModel::ThinExtensible, ElementModel::Full] {
        for (name, tip) in tips {
            let mut r = rod();
            r.material.density = 0.0;
            let s = match solve(&Problem::new(r, model, 12, tip), &params, None) {
                Ok(s) => s,
                Err(SolveError::Unstable { solution, .. }) => *solution,
                Err(e) => panic!("{model} {name}: {e}"),
            };
            let negative = match s.report.stability {
                Stability::Stable { .. } => 0,
                Stability::Unstable { negative, .. } => negative,
                ref other => panic!("{model} {name}: {other:?}"),
            };
            let chain = Chain::new(r, model, 12);
            let (k, _) = chain.stiffness();
            let kin = chain.forward(&s.state.q);
            let mut loads = Loads::default();
            let rows: DMatrix<f64> = if matches!(tip, TipCondition::Pin(_)) {
                loads.tip_force = s.state.reaction.fixed_rows::<3>(3).into();
                let lam = point_velocity_map(&kin.tip.position);
                DMatrix::from_fn(3, k.len(), |i, j| (lam * kin.columns[j])[i])
            } else {
                loads.spatial_wrench = s.state.reaction;
                DMatrix::from_fn(6, k.len(), |i, j| kin.columns[j][i])
            };
            let state = LoadState::new(&loads, &kin, chain.segment_length());
            let kk = dense_tangent(&k, &kin, &loads, &state);
            let h = (&kk + kk.transpose()) * 0.5;
            let n = h.nrows();
            let proj = DMatrix::identity(n, n)
                - rows.transpose()
                    * (&rows * rows.transpose()).try_inverse().expect("rank")
                    * &rows;
            let mu = 10.0 * h.amax() * n as f64;
            let reduced = &proj * &h * &proj + (DMatrix::identity(n, n) - &proj) * mu;
            let eig = reduced.symmetric_eigen().eigenvalues;
            let scale = eig.amax();
            let dense = eig.iter().filter(|&&v| v < -1e-10 * scale).count();
            assert_eq!(
                negative, dense,
                "{model} {name}: solver {negative}, dense {dense}"
            );
            if name == "arc 1½" {
                assert!(negative > 0, "{model}: the 1½-turn arc is unstable");
            }
        }
    }
}
