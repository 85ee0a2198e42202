//! The rod pressing on itself at one point, against an independent planar shooting.
//!
//! The planar rubber rod (L = 1 m, r = 1 cm, EI = 7.854·10⁻³ N·m², the `planar` model)
//! between coaxial clamps (both along +z) slackened to an end distance h: its buckled loop's
//! legs come back towards the axis and, below h ≈ 0.165 L, press on each other at one point
//! (the two stretches of centreline 2r apart there, their tangents parallel).
//!
//! The reference (Kirchhoff's planar equations, `rodchain_reference::contact::integrate`,
//! RK4 on 4000 steps per length): x' = sin θ, z' = cos θ, EI θ' = m,
//! m' = −(n_x cos θ − n_z sin θ), the internal force n constant between the two point forces
//! and jumping by them, n(s⁺) = n(s⁻) − F: P n̂ on the rod at s_a, −P n̂ at s_b. Seven unknowns
//! (n(0), m(0), s_a, s_b, P, the angle ψ of n̂) and seven conditions: the tip clamp
//! (x, z, θ)(L) = (0, h, 0); the contact: |x_a − x_b| = 2r, x_a − x_b ∥ n̂, and
//! (x_a − x_b)·t_a = (x_a − x_b)·t_b = 0 (the closest points of two smooth curves). Solved by
//! Newton's method with a central-difference Jacobian (`rodchain_reference::contact::newton`)
//! from the solver's answer: the equations, not the start, make the reference.

use nalgebra::{DVector, Vector3};
use rodchain::contact::Environment;
use rodchain::rod::ElementModel;
use rodchain::solve::{
    solve, solve_with_obstacles, ContactSolution, ContactState, Problem, SolveParams, TipCondition,
    SELF_CONTACT,
};
use rodchain_reference::contact::{integrate, newton, Planar, STEPS_PER_LENGTH};

use super::self_contact::{rod, R};

fn clamps(h: f64, n: usize) -> Problem {
    let tip = TipCondition::Pose(nalgebra::Isometry3::new(
        Vector3::new(0.0, 0.0, h),
        Vector3::zeros(),
    ));
    Problem::new(rod(), ElementModel::Planar, n, tip)
}

/// The solver's answer at h, slackened from 0.95 L warm (steps of 0.04 L, then 0.002 L).
fn slackened(h: f64, n: usize) -> ContactSolution {
    let env = Environment::frictionless(Vec::new(), R).with_self_contact(true);
    let params = SolveParams::default();
    let first = solve(&clamps(0.95, n), &params, None).expect("the buckled loop");
    let mut warm = ContactState::unloaded(first.state.clone());
    let mut at: f64 = 0.95;
    loop {
        at = if at > 0.2 { at - 0.04 } else { at - 0.002 }.max(h);
        let s = solve_with_obstacles(&clamps(at, n), &env, &params, Some(&warm))
            .unwrap_or_else(|e| panic!("h = {at}: {e}"));
        if at <= h + 1e-12 {
            return s;
        }
        warm = s.state.clone();
    }
}

/// The states at s_a, s_b and `upto` from the unknowns u = (n_x(0), n_z(0), m(0), s_a, s_b,
/// P, ψ).
fn shoot(u: &DVector<f64>, ei: f64, upto: f64) -> (Planar, Planar, Planar) {
    let (n0, m0, sa, sb, p, psi) = ((u[0], u[1]), u[2], u[3], u[4], u[5], u[6]);
    let normal = (psi.cos(), psi.sin());
    let n1 = (n0.0 - p * normal.0, n0.1 - p * normal.1);
    let steps = |a: f64, b: f64| (((b - a) * STEPS_PER_LENGTH as f64).ceil() as usize).max(8);
    let ya = integrate(
        Planar::clamp(m0),
        ei,
        n0,
        (0.0, 0.0),
        (0.0, sa),
        steps(0.0, sa),
        None,
    );
    let yb = integrate(ya, ei, n1, (0.0, 0.0), (sa, sb), steps(sa, sb), None);
    let yl = integrate(yb, ei, n0, (0.0, 0.0), (sb, upto), steps(sb, upto), None);
    (ya, yb, yl)
}

fn reference(h: f64, ei: f64, start: DVector<f64>) -> DVector<f64> {
    let residual = |u: &DVector<f64>| {
        let (ya, yb, yl) = shoot(u, ei, 1.0);
        let (dx, dz) = (ya.x - yb.x, ya.z - yb.z);
        let psi = u[6];
        DVector::from_vec(vec![
            yl.x,
            yl.z - h,
            yl.theta,
            dx.hypot(dz) - 2.0 * R,
            dx * psi.sin() - dz * psi.cos(),
            dx * ya.theta.sin() + dz * ya.theta.cos(),
            dx * yb.theta.sin() + dz * yb.theta.cos(),
        ])
    };
    let steps = DVector::from_vec(vec![1e-6, 1e-6, 1e-7, 1e-7, 1e-7, 1e-6, 1e-7]);
    newton(residual, start, &steps, 1e-11, "the self-contact loop").expect("the reference")
}

#[test]
fn a_loop_pressing_on_itself_matches_the_planar_shooting() {
    let ei = rod().bending_stiffness_x().min(rod().bending_stiffness_y());
    let h = 0.15;
    let mut last: Option<[f64; 3]> = None;
    for n in [50, 100] {
        let s = slackened(h, n);
        let own: Vec<_> = s
            .contacts
            .iter()
            .filter(|c| c.obstacle == SELF_CONTACT)
            .collect();
        // the force on the base side (s < L/2), its resultant and where it acts
        let base_side: Vec<_> = own.iter().filter(|c| c.arc_length < 0.5).collect();
        let force: Vector3<f64> = base_side.iter().map(|c| c.force).sum();
        let p = force.norm();
        let sa = base_side
            .iter()
            .map(|c| c.arc_length * c.force.norm())
            .sum::<f64>()
            / p;
        let sb = 1.0 - sa;
        // the clamp's reaction on the rod is −n(0), its moment about the base −m(0) e_y
        let n0 = -s.solution.base_wrench.force;
        let m0 = -s.solution.base_wrench.moment.y;
        let psi = force.z.atan2(force.x);
        let start = DVector::from_vec(vec![n0.x, n0.z, m0, sa, sb, p, psi]);
        let exact = reference(h, ei, start);
        let errors = [
            (p - exact[5]).abs() / exact[5],
            (sa - exact[3]).abs(),
            (m0 - exact[2]).abs() / (exact[5] * 1.0),
        ];
        println!(
            "n = {n}: P {p:.5} N (shooting {:.5}), s_a {sa:.4} m ({:.4}), m(0) {m0:.5} N·m ({:.5}); errors: P {:.1e}, s_a {:.1e} L, m(0) {:.1e} P·L",
            exact[5], exact[3], exact[2], errors[0], errors[1], errors[2]
        );
        // measured: P 8.7e-2 (n = 50), 6.4e-2 (100); s_a 4.5e-3 L; m(0) 4.6e-3, 2.3e-3 P·L.
        // The capsules are about the chords, which cut the bent rod's corners by κδ²/8
        // (~r/10 at n = 50 here), and the contact lands on a node of either leg: the force,
        // decided by the legs' shapes within a few elements of the touch, converges slowly;
        // the clamp moment (the loop as a whole) to first order
        assert!(errors[0] < 0.1, "n = {n}: P off by {:.1e}", errors[0]);
        assert!(
            errors[1] < 2.0 / n as f64,
            "n = {n}: s_a off by {:.1e} L",
            errors[1]
        );
        assert!(
            errors[2] < 1e-2,
            "n = {n}: m(0) off by {:.1e} P·L",
            errors[2]
        );
        if let Some(before) = last {
            assert!(
                errors[0] < before[0] && errors[2] < before[2],
                "{before:?} → {errors:?}"
            );
        }
        last = Some(errors);
    }
}
