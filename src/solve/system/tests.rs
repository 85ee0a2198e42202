//! The held tip's Newton step on a stretched S-bend (issue 6): from a nearby tensioned
//! state, Newton with the dense LU converges quadratically once K is regularised by the
//! tip spring (`System::border`); without it K is singular to working precision there.

use nalgebra::{Isometry3, Translation3, UnitQuaternion};

use super::super::newton::{newton, Budget};
use super::super::params::{LinearSolver, SolveParams};
use super::super::problem::{Problem, TipCondition};
use super::super::setup::system_of;
use crate::rod::{ElementModel, Material, Rod, Section};

/// The carriages' S-bend: glass fibre, r = 1 mm, L = 0.3 m, clamps 0.3009 m apart along the
/// axis and 24.6 mm aside (~1130 N, kL = L·√(T/EI) ≈ 48).
fn s_bend(n: usize) -> Problem {
    clamped(n, 0.0246, 0.3009, false)
}

/// The glass-fibre rod held at (d, 0, z): clamped with the base's orientation, or pinned.
fn clamped(n: usize, d: f64, z: f64, pin: bool) -> Problem {
    let rod = Rod {
        length: 0.3,
        section: Section::circle(1e-3),
        material: Material {
            youngs_modulus: 56e9,
            shear_modulus: 21.5e9,
            density: 0.0,
        },
    };
    let tip = if pin {
        TipCondition::Pin(nalgebra::Vector3::new(d, 0.0, z))
    } else {
        TipCondition::Pose(Isometry3::from_parts(
            Translation3::new(d, 0.0, z),
            UnitQuaternion::identity(),
        ))
    };
    Problem::new(rod, ElementModel::ThinExtensible, n, tip)
}

/// The equilibrium (by the solver's own path, `solve::stretch`) is perturbed by 1e-5 rad on
/// every rotation and 1e-7 on every strain; the dense Newton iteration from there must
/// converge in at most 3 iterations, each residual below 10³ times the square of the last
/// (quadratic; measured 1.8e-4 → 4.8e-9 → 4.4e-15 at n = 50). Before the regularisation the
/// second step raised the residual (n = 50: 4.8e-9 → 1.2e7 at full step, and the line
/// search found no decrease).
#[test]
#[expect(
    clippy::print_stdout,
    reason = "the measured figures, with --nocapture"
)]
fn dense_newton_converges_quadratically_on_a_stretched_s_bend() {
    for n in [50, 100] {
        let problem = s_bend(n);
        let mut params = SolveParams {
            linear_solver: LinearSolver::Dense,
            ..SolveParams::default()
        };
        params.tolerance = 1e-13;
        let solution = super::super::solve(&problem, &SolveParams::default(), None)
            .unwrap_or_else(|e| panic!("n = {n}: {e}"));
        let system = system_of(&problem, &params).expect("a valid problem");
        let mut start = solution.state.clone();
        for (j, v) in start.q.iter_mut().enumerate() {
            let size = if j % 4 == 3 { 1e-7 } else { 1e-5 };
            *v += size * (0.7 * j as f64).sin();
        }
        let mut budget = Budget::new(100);
        let run = newton(&system, 1.0, start, &params, &mut budget)
            .unwrap_or_else(|f| panic!("n = {n}: {}", f.reason));
        let h = &run.history;
        println!(
            "n = {n}: residuals {:?}",
            h.iter().map(|v| format!("{v:.1e}")).collect::<Vec<_>>()
        );
        assert!(h[0] > 1e-5, "n = {n}: the start is too near, {h:?}");
        assert!(
            run.iterations <= 3,
            "n = {n}: {} iterations, {h:?}",
            run.iterations
        );
        for w in h.windows(2) {
            assert!(
                w[1] <= 1e3 * w[0] * w[0] || w[1] < 1e-13,
                "n = {n}: not quadratic, {h:?}"
            );
        }
    }
}

/// The tip stiffness from the regularised dense LU, (A K_W⁻¹ Aᵀ)⁻¹ − W, is the plain one,
/// (A K⁻¹ Aᵀ)⁻¹, from the unregularised O(N) sweep, on a clamp and a pin stretched to
/// kL ≈ 12 (T ≈ 70 N, above the threshold of 100·EI/L², where the sweep still keeps ~6
/// digits; measured 1e-12 and 5e-12): a dropped W is off by W/max|K_s| ≈ 3EI/L³ / (EA/L)
/// ≈ 8·10⁻⁶ (measured).
#[test]
#[expect(
    clippy::print_stdout,
    reason = "the measured figures, with --nocapture"
)]
fn the_regularised_tip_stiffness_is_the_plain_one() {
    for pin in [false, true] {
        let problem = clamped(50, 0.003, 0.30012, pin);
        let solution = super::super::solve(&problem, &SolveParams::default(), None)
            .unwrap_or_else(|e| panic!("pin {pin}: {e}"));
        let state = &solution.state;
        let force = state.reaction.fixed_rows::<3>(3).norm();
        let stiffness = |solver| {
            let params = SolveParams {
                linear_solver: solver,
                ..SolveParams::default()
            };
            let system = system_of(&problem, &params).expect("a valid problem");
            (
                system.regularising_weights(state, true),
                system.tip_stiffness(state).expect("a tip stiffness"),
            )
        };
        let (w_dense, dense) = stiffness(LinearSolver::Dense);
        let (w_fast, fast) = stiffness(LinearSolver::Structured);
        let err = (dense - fast).amax() / fast.amax();
        println!(
            "pin {pin}: T = {force:.1} N, W = {:?}, |K_s dense − structured| / max = {err:.1e}",
            w_dense.as_slice()
        );
        assert!(
            w_dense.amax() > 0.0 && w_fast.amax() == 0.0,
            "pin {pin}: {w_dense:?} {w_fast:?}"
        );
        assert!(
            err < 1e-8,
            "pin {pin}: dense {dense:.4e}, structured {fast:.4e}"
        );
    }
}
