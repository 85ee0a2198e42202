//! The body-coordinate Newton step of a held tip (`system::body`): its bordered matrix
//! against central differences of the residual in body coordinates, and Newton's
//! convergence from a warm start on tensioned S-bends, where the joint-coordinate sweep
//! loses its digits.

use nalgebra::{DMatrix, DVector, Isometry3, Translation3, UnitQuaternion, Vector3, Vector6};

use super::super::energy::{body_gradient, retract};
use super::super::params::SolveParams;
use super::super::problem::{Problem, TipCondition};
use super::super::report::State;
use super::super::setup::system_of;
use super::body::joint_step;
use super::{advance, System, Work};
use crate::rod::{ElementModel, Material, Rod, Section};

/// A glass-fibre rod (E = 56 GPa) of length 0.3 m and radius r held at (d, 0, z): clamped
/// with the base's orientation (an S-bend between parallel clamps), or pinned.
fn held(n: usize, radius: f64, d: f64, z: f64, pin: bool, model: ElementModel) -> Problem {
    let rod = Rod {
        length: 0.3,
        section: Section::circle(radius),
        material: Material {
            youngs_modulus: 56e9,
            shear_modulus: 21.5e9,
            density: 0.0,
        },
    };
    let tip = if pin {
        TipCondition::Pin(Vector3::new(d, 0.0, z))
    } else {
        TipCondition::Pose(Isometry3::from_parts(
            Translation3::new(d, 0.0, z),
            UnitQuaternion::identity(),
        ))
    };
    Problem::new(rod, model, n, tip)
}

/// kL = L√(T/EI) of a state, T the reaction along the tip's tangent.
fn kl(system: &System, x: &State) -> f64 {
    let ev = system.eval(x, 1.0);
    let t = x
        .reaction
        .fixed_rows::<3>(3)
        .dot(&ev.kin.tip.rotation.column(2));
    system.rod.length * (t.max(0.0) / system.reference_bending()).sqrt()
}

/// The residual in body coordinates at q ⊕ ψ with reaction F: (g = Tᵀτ, the constraint
/// rows).
fn body_residual(
    system: &System,
    x: &State,
    psi: &DVector<f64>,
    reaction: &Vector6<f64>,
) -> DVector<f64> {
    let chain = system.chain(x.length);
    let moved = State {
        q: retract(&chain, &x.q, psi),
        reaction: *reaction,
        ..x.clone()
    };
    let ev = system.eval(&moved, 1.0);
    let mut g = DVector::zeros(x.q.len());
    body_gradient(system.model, &moved.q, &ev.tau, &mut g);
    let c = ev.constraint.len();
    DVector::from_fn(g.len() + c, |i, _| {
        if i < g.len() {
            g[i]
        } else {
            ev.constraint[i - g.len()]
        }
    })
}

/// At an equilibrium of a tensioned clamp and pin (kL ≈ 20), for every model: the bordered
/// matrix of the body step, \[\[H − P_nᵀG, −(LB)ᵀ\], \[LB, 0\]\] over (ψ, F), is the
/// Jacobian of the body residual (g, e) by central differences. The differences' error is
/// h²·|r‴|/6 + ε|r|/h; with h = 10⁻⁶ on ψ (rad, strain) and h = 10⁻⁶·max|F| on F it is
/// ~10⁻⁹ of the largest entry (the axial EA/δ ~ 10⁷ against bending EI/δ ~ 10): 10⁻⁶ of the
/// largest entry of each row (at least 10⁻⁹ of the whole) leaves a margin and catches any
/// term of the couple's G (μ ~ 10⁻² N·m, |G| ~ |f|·δ ~ 1).
#[test]
#[expect(
    clippy::print_stdout,
    reason = "the measured figures, with --nocapture"
)]
fn the_body_kkt_matrix_is_the_central_difference_jacobian() {
    for model in [
        ElementModel::ThinExtensible,
        ElementModel::Full,
        ElementModel::PlanarExtensible,
    ] {
        for pin in [false, true] {
            let problem = held(24, 1e-3, 0.012, 0.30004, pin, model);
            let params = SolveParams::default();
            let solution = super::super::solve(&problem, &params, None)
                .unwrap_or_else(|e| panic!("{model:?} pin {pin}: {e}"));
            let system = system_of(&problem, &params).expect("a valid problem");
            let x = solution.state.clone();
            let ev = system.eval(&x, 1.0);
            let kkt = system.body_kkt(&x, &ev);
            let map = system.constraint_map(&ev.kin.tip.position);
            let (rows, offset) = system.border_rows();
            let (size, a) = (x.q.len(), rows.len());
            let constraint = map.rows(0, a) * &kkt.twist;
            // analytic: columns ψ then the reaction's held components
            let mut analytic = DMatrix::zeros(size + a, size + a);
            analytic
                .view_mut((0, 0), (size, size))
                .copy_from(&kkt.hessian);
            analytic
                .view_mut((0, size), (size, a))
                .copy_from(&(-constraint.transpose()));
            analytic
                .view_mut((size, 0), (a, size))
                .copy_from(&constraint);
            let all_rows: Vec<usize> = (0..size).chain(rows.iter().map(|r| size + r)).collect();
            let mut numeric = DMatrix::zeros(size + a, size + a);
            let h_f = 1e-6 * x.reaction.amax();
            for k in 0..size + a {
                let (mut psi, mut f) = (DVector::zeros(size), x.reaction);
                let h = if k < size { 1e-6 } else { h_f };
                let mut at = |sign: f64| {
                    if k < size {
                        psi[k] = sign * h;
                    } else {
                        f[offset + rows[k - size]] = x.reaction[offset + rows[k - size]] + sign * h;
                    }
                    body_residual(&system, &x, &psi, &f)
                };
                let (plus, minus) = (at(1.0), at(-1.0));
                for (i, &r) in all_rows.iter().enumerate() {
                    numeric[(i, k)] = (plus[r] - minus[r]) / (2.0 * h);
                }
            }
            let whole = analytic.amax();
            let mut worst: f64 = 0.0;
            for i in 0..size + a {
                let scale = analytic.row(i).amax().max(1e-9 * whole);
                let err = (analytic.row(i) - numeric.row(i)).amax() / scale;
                worst = worst.max(err);
                assert!(
                    err < 1e-6,
                    "{model:?} pin {pin}: row {i} off by {err:.1e} of its largest entry\nanalytic {}\nnumeric {}",
                    analytic.row(i),
                    numeric.row(i)
                );
            }
            println!(
                "{model:?} pin {pin}: kL = {:.1}, |KKT − central differences| ≤ {worst:.1e} of each row",
                kl(&system, &x)
            );
        }
    }
}

/// Newton with full steps from `start`: the scaled residual after each step (the first at
/// the start), with the body step or the sweep; stops below 10⁻¹³, at a failed step or a
/// non-finite residual (then ∞ ends the history).
fn full_newton(system: &System, start: &State, body: bool, steps: usize) -> Vec<f64> {
    let mut x = start.clone();
    let mut ev = system.eval(&x, 1.0);
    let mut history = vec![ev.norm];
    let mut work = Work::default();
    for _ in 0..steps {
        if ev.norm < 1e-13 || !ev.norm.is_finite() {
            break;
        }
        let mut dx = State {
            q: DVector::zeros(x.q.len()),
            ..State::default()
        };
        let ok = if body {
            system.body_step_into(&x, &ev, 1.0, &mut dx)
        } else {
            system
                .sweep_step_into(&x, &ev, 1.0, &mut work, &mut dx)
                .is_ok()
        };
        if !ok {
            history.push(f64::INFINITY);
            break;
        }
        x = advance(&x, &dx, 1.0);
        ev = system.eval(&x, 1.0);
        history.push(if ev.norm.is_finite() {
            ev.norm
        } else {
            f64::INFINITY
        });
    }
    history
}

fn show(h: &[f64]) -> String {
    h.iter()
        .map(|v| format!("{v:.1e}"))
        .collect::<Vec<_>>()
        .join(" → ")
}

/// Tensioned S-bends of a glass-fibre rod (r = 0.5 mm, offset 3 mm) at strains that give
/// kL from ~10 to ~100, n = 200: from the equilibrium perturbed by 10⁻⁵ rad on every
/// rotation and 10⁻⁷ on every strain, Newton with the body step converges in at most 4 full
/// steps, each residual below 10³ times the square of the last (quadratic), to 10⁻¹³; the
/// sweep from the same start does not get below 10⁻⁸ in 8 steps once kL ≥ 40 (its error
/// ~e^(2kL)·ε, docs/solver.md §5.3). The lateral force matches the linear tensioned beam
/// between clamped ends at the solution's own tension, F = T·k·d/(kL − 2 tanh(kL/2)), to
/// 3 % (slope d/L = 1 %: the beam's small-slope error ~(d/L)², the chain's (kδ)²/12 ≲ 2 %
/// at kL = 100, n = 200).
#[test]
#[expect(
    clippy::print_stdout,
    reason = "the measured figures, with --nocapture"
)]
fn newton_converges_quadratically_on_tensioned_s_bends_where_the_sweep_does_not() {
    let n = 200;
    let d = 0.003;
    let mut largest: f64 = 0.0;
    for strain in [1e-4, 5e-4, 2e-3, 7.5e-3] {
        let problem = held(
            n,
            5e-4,
            d,
            0.3 * (1.0 + strain),
            false,
            ElementModel::ThinExtensible,
        );
        let params = SolveParams::default();
        let solution = super::super::solve(&problem, &params, None)
            .unwrap_or_else(|e| panic!("strain {strain}: {e}"));
        let system = system_of(&problem, &params).expect("a valid problem");
        let x = solution.state.clone();
        let k_l = kl(&system, &x);
        largest = largest.max(k_l);
        let (ei, l) = (system.reference_bending(), system.rod.length);
        let k = k_l / l;
        let tension = k * k * ei;
        let linear = tension * k * d / (k * l - 2.0 * (0.5 * k * l).tanh());
        let lateral = x.reaction[3].abs();
        let mut start = x.clone();
        for (j, v) in start.q.iter_mut().enumerate() {
            let size = if j % 4 == 3 { 1e-7 } else { 1e-5 };
            *v += size * (0.7 * j as f64).sin();
        }
        let body = full_newton(&system, &start, true, 8);
        let sweep = full_newton(&system, &start, false, 8);
        println!(
            "strain {strain:.1e}: kL = {k_l:5.1}, T = {tension:7.1} N, lateral {lateral:.4} N (linear beam {linear:.4}); body: {}; sweep: {}",
            show(&body),
            show(&sweep)
        );
        assert!(
            (lateral - linear).abs() < 3e-2 * linear,
            "strain {strain}: lateral force {lateral} N, the linear beam's {linear} N"
        );
        assert!(
            body[0] > 1e-5,
            "strain {strain}: the start is too near, {body:?}"
        );
        assert!(
            body.len() <= 5 && *body.last().unwrap_or(&1.0) < 1e-13,
            "strain {strain}: body step {body:?}"
        );
        for w in body.windows(2) {
            assert!(
                w[1] <= 1e3 * w[0] * w[0] || w[1] < 1e-13,
                "strain {strain}: not quadratic, {body:?}"
            );
        }
        if k_l >= 40.0 {
            let best = sweep.iter().copied().fold(f64::INFINITY, f64::min);
            assert!(
                best > 1e-8,
                "strain {strain}: the sweep reached {best:.1e}, {sweep:?}"
            );
        }
    }
    assert!(largest >= 100.0, "the largest kL is {largest}");
}

/// δθ = T δψ is the derivative of the retraction: (q ⊕ hψ − q ⊕ (−hψ))/2h = T ψ to
/// O(h²) (h = 10⁻⁶, |q| ~ 1: ~10⁻¹⁰ with rounding).
#[test]
fn the_joint_step_is_the_retractions_derivative() {
    for model in [
        ElementModel::ThinExtensible,
        ElementModel::Full,
        ElementModel::PlanarExtensible,
    ] {
        let chain = crate::rod::Chain::new(held(6, 1e-3, 0.0, 0.3, false, model).rod, model, 6);
        let size = chain.num_coordinates();
        let q = DVector::from_fn(size, |i, _| 0.8 * (1.3 * i as f64).sin());
        let psi = DVector::from_fn(size, |i, _| (0.9 * i as f64 + 0.2).cos());
        let h = 1e-6;
        let numeric =
            (retract(&chain, &q, &(&psi * h)) - retract(&chain, &q, &(&psi * -h))) / (2.0 * h);
        let mut analytic = DVector::zeros(size);
        joint_step(model, &q, &psi, &mut analytic);
        let err = (numeric - &analytic).amax();
        assert!(err < 1e-8, "{model:?}: off by {err:.1e}");
    }
}

/// The tip stiffness of a clamp and a pin on the carriages' S-bend (24.6 mm aside, 0.3009 m
/// apart, ~1130 N, kL ≈ 48, n = 50) from the body-coordinate border is the dense oracle's
/// (`LinearSolver::Dense`, K regularised by the tip spring, exact here: its LU has
/// cond ≈ 3·10⁹, so ~10⁻⁶ of max|K_s| at worst), where the sweep's has lost its digits.
#[test]
#[expect(
    clippy::print_stdout,
    reason = "the measured figures, with --nocapture"
)]
fn the_tensioned_tip_stiffness_from_the_body_border_is_the_dense_oracles() {
    for pin in [false, true] {
        let problem = held(50, 1e-3, 0.0246, 0.3009, pin, ElementModel::ThinExtensible);
        let params = SolveParams::default();
        let solution = super::super::solve(&problem, &params, None)
            .unwrap_or_else(|e| panic!("pin {pin}: {e}"));
        let x = solution.state.clone();
        let system = system_of(&problem, &params).expect("a valid problem");
        let dense_params = SolveParams {
            linear_solver: super::super::params::LinearSolver::Dense,
            ..params
        };
        let dense_system = system_of(&problem, &dense_params).expect("a valid problem");
        let dense = dense_system.tip_stiffness(&x).expect("the dense stiffness");
        let body = system.tip_stiffness(&x).expect("the body stiffness");
        let ev = system.eval(&x, 1.0);
        let sweep = system.sweep_tip_stiffness_with(&x, &ev, &mut Work::default());
        let scale = dense.amax();
        let body_error = (body - dense).amax() / scale;
        let sweep_error = sweep.map_or(f64::INFINITY, |s| (s - dense).amax() / scale);
        println!(
            "pin {pin}: kL = {:.1}, |K_s − dense| / max: body {body_error:.1e}, sweep {sweep_error:.1e}",
            kl(&system, &x)
        );
        assert!(
            body_error < 1e-6,
            "pin {pin}: body {body:.4e}, dense {dense:.4e}"
        );
        assert!(
            sweep_error > 1e-3,
            "pin {pin}: the sweep is exact here, {sweep_error:.1e}"
        );
    }
}

/// Under the continuation spring (λ < 1: the rows e + C F, the C L Γ terms of the body
/// step) at a tensioned equilibrium of the exact problem (kL ≈ 11, where the sweep is exact
/// to ~10⁻¹⁰): τ = 0 there, so the two linearisations are the same system and the body
/// step must be the sweep's to the sweep's accuracy (10⁻⁷ of the step; a dropped or
/// mis-signed C L Γ term is an O(1) difference, the spring C F being O(1) of e).
#[test]
#[expect(
    clippy::print_stdout,
    reason = "the measured figures, with --nocapture"
)]
fn under_the_continuation_spring_the_body_step_is_the_sweeps() {
    for pin in [false, true] {
        let problem = held(
            50,
            1e-3,
            0.003,
            0.3 * (1.0 + 3e-4),
            pin,
            ElementModel::ThinExtensible,
        );
        let params = SolveParams::default();
        let solution = super::super::solve(&problem, &params, None)
            .unwrap_or_else(|e| panic!("pin {pin}: {e}"));
        let system = system_of(&problem, &params).expect("a valid problem");
        let x = solution.state.clone();
        for lambda in [0.5, 0.9] {
            let ev = system.eval(&x, lambda);
            let empty = || State {
                q: DVector::zeros(x.q.len()),
                ..State::default()
            };
            let (mut body, mut sweep) = (empty(), empty());
            assert!(
                system.body_step_into(&x, &ev, lambda, &mut body),
                "pin {pin}"
            );
            system
                .sweep_step_into(&x, &ev, lambda, &mut Work::default(), &mut sweep)
                .expect("a sweep step");
            let dq = (&body.q - &sweep.q).norm() / sweep.q.norm();
            let df = (body.reaction - sweep.reaction).norm() / sweep.reaction.norm();
            println!(
                "pin {pin} λ = {lambda}: kL = {:.1}, |δq| = {:.1e}, body − sweep: δq {dq:.1e}, δF {df:.1e}",
                kl(&system, &x),
                sweep.q.norm()
            );
            assert!(
                dq < 1e-7 && df < 1e-7,
                "pin {pin} λ = {lambda}: δq {dq:.1e}, δF {df:.1e}"
            );
        }
    }
}
