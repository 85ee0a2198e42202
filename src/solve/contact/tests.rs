//! The contact iteration's analytic derivatives against central differences.

use nalgebra::{DMatrix, DVector, Vector3};

use super::eval::{evaluate, ContactState};
use super::pairs::pair_rows;
use crate::contact::{Environment, Obstacle};
use crate::math::Wrench;
use crate::rod::{ElementModel, Material, Rod, Section};
use crate::solve::setup::system_of;
use crate::solve::tangent::Tangent;
use crate::solve::{LoadFrame, Problem, SolveParams, TipCondition};

fn system(model: ElementModel) -> super::super::system::System {
    let rod = Rod {
        length: 1.0,
        section: Section::circle(0.005),
        material: Material::ALUMINIUM,
    };
    let tip = TipCondition::Load {
        wrench: Wrench::new(Vector3::new(0.0, 3.0, 0.0), Vector3::new(20.0, 5.0, -3.0)),
        frame: LoadFrame::World,
    };
    let mut p = Problem::new(rod, model, 8, tip);
    p.gravity = Vector3::new(-2.0, 1.0, -9.81);
    system_of(&p, &SolveParams::default()).expect("system")
}

/// A bent configuration near a sphere, a capsule and a plane, with forces on some pairs.
fn state(sys: &super::super::system::System, obstacles: usize) -> ContactState {
    let n = sys.chain(sys.rod.length).num_coordinates();
    let q = DVector::from_fn(n, |i, _| 0.05 * ((i as f64) * 0.7).sin() + 0.02);
    let mut x = ContactState::straight(sys, obstacles);
    x.state.q = q;
    for (k, l) in x.normal_forces.iter_mut().enumerate() {
        *l = if k % 3 == 1 {
            2.0 + k as f64 * 0.1
        } else {
            0.0
        };
    }
    x
}

/// ∂τ̃/∂q at fixed forces by central differences (step 10⁻⁶): the Newton matrix's joint
/// block that `contact::tests` and `banded_tests` check against.
pub(super) fn tau_by_differences(
    sys: &super::super::system::System,
    env: &Environment,
    x: &ContactState,
) -> DMatrix<f64> {
    let (h, n) = (1e-6, x.state.q.len());
    let mut fd = DMatrix::zeros(n, n);
    for c in 0..n {
        let (mut xp, mut xm) = (x.clone(), x.clone());
        xp.state.q[c] += h;
        xm.state.q[c] -= h;
        let tp = evaluate(sys, env, &xp, 1.0).ev.tau;
        let tm = evaluate(sys, env, &xm, 1.0).ev.tau;
        fd.set_column(c, &((tp - tm) / (2.0 * h)));
    }
    fd
}

/// A sphere, a capsule and a plane near the bent chain (also `banded_tests`').
pub(super) fn environment() -> Environment {
    Environment::frictionless(
        vec![
            Obstacle::Sphere {
                center: Vector3::new(0.3, 0.05, 0.5),
                radius: 0.2,
            },
            Obstacle::Capsule {
                a: Vector3::new(0.25, -1.0, 0.8),
                b: Vector3::new(0.35, 1.0, 0.7),
                radius: 0.15,
            },
            Obstacle::Plane {
                point: Vector3::new(0.2, 0.0, 0.0),
                normal: Vector3::new(-1.0, 0.1, 0.0).normalize(),
            },
        ],
        0.005,
    )
}

#[test]
fn the_contact_newton_matrix_matches_central_differences_of_the_residual() {
    // τ̃(θ) with the normal forces λ fixed: ∂τ̃/∂θ = K(loads with the contact forces as dead
    // point loads) − Vᵀ D V. Central differences with h = 1e-6: truncation h²|τ'''| ~ 1e-10,
    // rounding ε|τ|/h ~ 1e-9 relative to the largest entry.
    for model in [ElementModel::Thin, ElementModel::ThinExtensible] {
        let sys = system(model);
        let env = environment();
        let x = state(&sys, env.obstacles.len());
        let ce = evaluate(&sys, &env, &x, 1.0);
        let dofs = sys.model.dofs();
        let mut k = Tangent::new(&ce.ev.stiffness, &ce.ev.kin, &ce.ev.load_state).to_dense();
        let mut sliding = 0;
        // the forces evaluated: those of kept candidates (`evaluate` moves the others')
        let x = ce.state.clone();
        for pair in &ce.pairs {
            let lam = &x.normal_forces[pair.slot];
            if *lam == 0.0 || !pair.kept {
                continue;
            }
            let v = pair_rows(&ce.ev.kin, pair, dofs, false);
            let j = v.rows(0, 3);
            k -= j.transpose() * pair.proximity.hessian * j * *lam;
            if let Some(fss) = pair.sliding {
                sliding += 1;
                let w = v.row(3);
                k += w.transpose() * w * (*lam / fss);
            }
        }
        // the stability judgement's ∇²L (`stable`) is this matrix
        let (lagrangian, rows) =
            super::stable::lagrangian_hessian(&sys, &ce).expect("frictionless");
        assert!((&lagrangian - &k).amax() <= 1e-12 * k.amax());
        assert!(
            rows.nrows() > 0,
            "the contacts with a force are constraint rows"
        );
        assert!(
            sliding > 0,
            "no contact slides along its curve: the w term is untested"
        );
        let fd = tau_by_differences(&sys, &env, &x);
        let err = (&fd - &k).amax() / k.amax();
        assert!(err < 1e-6, "{model}: relative error {err:.2e}");
    }
}

#[test]
fn gap_gradients_are_the_normal_through_the_point_jacobian() {
    // ∂g/∂θ = nᵀ J_x (the closest point's own motion along the edge drops out: envelope).
    let sys = system(ElementModel::Thin);
    let env = environment();
    let x = state(&sys, env.obstacles.len());
    let ce = evaluate(&sys, &env, &x, 1.0);
    let n = ce.ev.tau.len();
    let dofs = sys.model.dofs();
    let h = 1e-7;
    let gap_of = |ce: &super::eval::ContactEval, slot: usize| {
        ce.pairs.iter().find(|p| p.slot == slot).map(|p| p.gap)
    };
    let mut curves = 0;
    for (index, pair) in ce.pairs.iter().enumerate() {
        if matches!(pair.spot, super::pairs::Spot::Curve(..)) {
            curves += 1;
        }
        let v = pair_rows(&ce.ev.kin, pair, dofs, false);
        let grad = v.rows(0, 3).transpose() * pair.proximity.normal;
        for c in 0..n {
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp.state.q[c] += h;
            xm.state.q[c] -= h;
            let (Some(gp), Some(gm)) = (
                gap_of(&evaluate(&sys, &env, &xp, 1.0), pair.slot),
                gap_of(&evaluate(&sys, &env, &xm, 1.0), pair.slot),
            ) else {
                panic!("pair {index} vanished under a perturbation of {h}");
            };
            let fd = (gp - gm) / (2.0 * h);
            assert!(
                (fd - grad[c]).abs() < 1e-7,
                "pair {index}, coordinate {c}: {fd} vs {}",
                grad[c]
            );
        }
    }
    assert!(
        curves > 0,
        "no contact on an element's curve: the curve Jacobian is untested"
    );
}

#[test]
fn the_bordered_step_with_friction_is_the_newton_step_of_the_residual() {
    // The step δx solves J δx = −F (J the generalised Jacobian of the whole residual:
    // joints with the normal and friction forces, complementarity, Coulomb rows). Away
    // from the kinks of min and of the projection, F is smooth along δx, so central
    // differences (F(x + hδx) − F(x − hδx))/2h must equal −F, row by row. A plane, so
    // that n and T are constant (the turning of T with the normal is not in the matrix).
    for model in [ElementModel::Thin, ElementModel::ThinExtensible] {
        let sys = system(model);
        let mut x = state(&sys, 1);
        x.normal_forces.iter_mut().for_each(|l| *l = 0.0);
        // the last three elements straight: no candidate inside their curves
        let dofs = sys.model.dofs();
        for j in 5 * dofs..x.state.q.len() {
            x.state.q[j] = 0.0;
        }
        let kin = sys.eval(&x.state, 1.0).kin;
        let tip = kin.shape[8];
        // the plane along the last elements' chord, the rest of the rod on its outer side
        let d = (tip - kin.shape[6]).normalize();
        let w = kin.shape[0] - tip;
        let n_plane = (w - d * d.dot(&w)).normalize();
        let plane = Obstacle::Plane {
            point: tip - n_plane * (0.005 + 0.006),
            normal: n_plane,
        };
        let env = Environment::frictionless(vec![plane], 0.005).with_friction(0.3);
        let t = super::friction::basis(&n_plane);
        // forces on the last three nodes (slots 2(e − 1) with one obstacle), the anchors
        // behind their points by a small slip (stick) or a large one (slip)
        x.friction_forces = vec![Vector3::zeros(); x.normal_forces.len()];
        x.anchors = super::eval::anchor_points(&kin);
        for (e, lam, slip) in [(6, 3.0, 4e-3), (7, 4.0, 5e-2), (8, 5.0, 1e-3)] {
            let k = 2 * (e - 1);
            x.normal_forces[k] = lam;
            x.friction_forces[k] = t * nalgebra::Vector2::new(0.2, -0.1);
            x.anchors[2 * e] = kin.shape[e] - t * nalgebra::Vector2::new(slip, 0.5 * slip);
        }
        // with the soft compliance of the way there and the local one of the answer
        // (contact.md §2): the step h along δx scaled with ε, the forces' steps ~ g/ε
        let soft = super::eval::path_compliance(&sys);
        for eps in [soft, super::eval::compliance(&sys, &env)] {
            let ce = super::eval::evaluate_with(&sys, &env, &x, 1.0, eps);
            assert!(ce
                .pairs
                .iter()
                .all(|p| matches!(p.spot, super::pairs::Spot::Node(_))
                    || x.normal_forces[p.slot] == 0.0));
            let regimes: Vec<bool> = ce
                .friction
                .iter()
                .zip(&ce.pairs)
                .filter(|(_, p)| x.normal_forces[p.slot] != 0.0)
                .filter_map(|(f, _)| f.map(|f| f.law.sticks))
                .collect();
            assert!(
                regimes.contains(&true) && regimes.contains(&false),
                "want both stick and slip: {regimes:?}"
            );
            // the active set of the generalised Jacobian, {λ − κĝ > 0}
            let kappa = super::eval::force_scale(&sys);
            let set: Vec<bool> = ce
                .pairs
                .iter()
                .map(|p| {
                    let lam = ce.state.normal_forces[p.slot];
                    p.kept && lam - kappa * (p.gap + eps * lam) > 0.0
                })
                .collect();
            let (dx, active) =
                super::step::step_with(&sys, &ce.state, &ce, 1.0, &set, &vec![None; set.len()])
                    .expect("step");
            assert!(active >= 2, "{active} active pairs");
            let h = 1e-6 * eps / soft;
            let along = |a: f64| {
                let mut y = ce.state.clone();
                y.state.q += &dx.state.q * a;
                for k in 0..y.normal_forces.len() {
                    y.normal_forces[k] += a * dx.normal_forces[k];
                    y.friction_forces[k] += dx.friction(k) * a;
                }
                super::eval::evaluate_with(&sys, &env, &y, 1.0, eps).scaled
            };
            let fd = (along(h) - along(-h)) / (2.0 * h);
            let err = (&fd + &ce.scaled).amax() / ce.scaled.amax();
            assert!(
                err < 1e-5,
                "{model}, ε = {eps:.1e}: relative error {err:.2e}"
            );
        }
    }
}

#[test]
fn only_candidates_clear_of_their_obstacle_are_skipped() {
    // the pair search skips an element clear of an obstacle (a bound from one query): every
    // pair it keeps is the full search's, and every pair it skips has g > 0 (so, carrying no
    // force, it is inactive and its row reads 0); a far sphere makes some skipped
    use super::pairs::pairs;
    let sys = system(ElementModel::Thin);
    let mut env = environment();
    env.obstacles.push(Obstacle::Sphere {
        center: Vector3::new(3.0, -2.0, 0.5),
        radius: 0.5,
    });
    let x = state(&sys, env.obstacles.len() + 1);
    let ev = sys.eval(&x.state, 1.0);
    // and a plane through node 4: a pair with g = −r there
    env.obstacles.push(Obstacle::Plane {
        point: ev.kin.shape[4],
        normal: Vector3::x(),
    });
    let full = pairs(&ev.kin, &env.obstacles, env.radius, 1.0, |_, _| true);
    let culled = pairs(&ev.kin, &env.obstacles, env.radius, 1.0, |_, _| false);
    let held = pairs(&ev.kin, &env.obstacles, env.radius, 1.0, |e, o| {
        e == 3 && o == 3
    });
    assert!(culled.len() < full.len() && held.len() > culled.len());
    for p in &full {
        match culled.iter().find(|c| c.slot == p.slot) {
            Some(c) => {
                assert_eq!(c.gap, p.gap);
                assert_eq!(c.point, p.point);
                assert_eq!(c.kept, p.kept, "slot {}", p.slot);
            }
            None => assert!(p.gap > 0.0, "slot {} skipped at g = {}", p.slot, p.gap),
        }
    }
    // the far sphere's pairs are all skipped, the touching ones all kept
    assert!(culled.iter().all(|p| p.obstacle != 3));
    let touching: Vec<usize> = full
        .iter()
        .filter(|p| p.gap <= 0.0)
        .map(|p| p.slot)
        .collect();
    assert!(touching.iter().any(|&s| s % 5 == 4));
    assert!(touching.iter().all(|s| culled.iter().any(|c| c.slot == *s)));
}
