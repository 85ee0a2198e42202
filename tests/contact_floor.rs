//! A heavy rod clamped level over a floor: the part lying flat carries its weight
//! uniformly, the lifted part is a heavy beam with zero moment at touch-down; solved with
//! the contact step's banded system (`system::kkt`) and against the linear theory.
//!
//! **The reference.** A rod of weight q per length clamped level at height h above a
//! rigid floor lifts off it over a length a. On the floor it is straight, so its moment is
//! zero there; the lifted part obeys EI y'''' = q (y down from the clamp) with
//! y(0) = y'(0) = 0 and, at touch-down, y(a) = h, y'(a) = 0, y''(a) = 0. Then
//! y = q x⁴/24EI − q a x³/9EI + q a² x²/12EI, so
//!
//!   h = q a⁴/72EI,   M(0) = EI y''(0) = q a²/6,   F(0) = q a − q a/3 = 2qa/3,
//!
//! the shear −EI y'''(a) = −qa/3 being carried by a point force qa/3 at touch-down (the
//! floor's reaction concentrates there: the curvature jumps from q a²/6EI… to 0 with a
//! continuous moment). The floor then carries q(L − a) + qa/3 in all (Wang, "Elastic
//! beams on a rigid floor", the clamped–free case; see also Timoshenko & Gere's
//! lifting-off beam). Small deflection: the slope is at most 4h/(3a)·… ≈ 1.5 h/a, so the
//! linear theory's relative error is O((h/a)²) ≈ 6·10⁻⁶ at h/a = 2.5·10⁻³ here.

#[path = "contact_floor/setup.rs"]
mod setup;

use rodchain::solve::oracle::{set_contact_linear_solver, ContactLinearSolver};
use rodchain::solve::{solve_with_obstacles, SolveParams};
use setup::{setup, LIFTED, WEIGHT};

#[test]
fn a_heavy_rod_on_a_floor_matches_the_lifting_off_beam() {
    set_contact_linear_solver(ContactLinearSolver::Banded);
    let params = SolveParams::default();
    let q = WEIGHT;
    let a = LIFTED;
    let mut errors = Vec::new();
    for n in [100, 200, 400] {
        let (problem, env) = setup(n, 1.0);
        let sol = solve_with_obstacles(&problem, &env, &params, None).expect("rests on the floor");
        let base = sol.solution.base_wrench;
        // the support's force and moment on the rod: up (−x) 2qa/3, and qa²/6 about y
        let force = -base.force.x;
        let moment = base.moment.y.abs();
        let total: f64 = sol.contacts.iter().map(|c| -c.force.x).sum();
        // the point force qa/3 at touch-down: the floor's force on [a − 0.1, a + 0.1] less
        // the 0.1 L lying flat in it
        let touch = sol
            .contacts
            .iter()
            .filter(|c| (c.arc_length - a).abs() <= 0.1)
            .map(|c| -c.force.x)
            .sum::<f64>()
            - 0.1 * q;
        // the flat part carries its weight uniformly: the force per length on [0.7, 0.95]
        let flat: f64 = sol
            .contacts
            .iter()
            .filter(|c| c.arc_length > 0.7 && c.arc_length <= 0.95)
            .map(|c| -c.force.x)
            .sum::<f64>()
            / 0.25;
        let e = (
            (force - 2.0 * q * a / 3.0) / (2.0 * q * a / 3.0),
            (moment - q * a * a / 6.0) / (q * a * a / 6.0),
            (total - q * (1.0 - 2.0 * a / 3.0)) / (q * (1.0 - 2.0 * a / 3.0)),
            (touch - q * a / 3.0) / (q * a / 3.0),
            (flat - q) / q,
        );
        println!(
            "n = {n}: contacts {}, clamp force err {:.2e}, clamp moment err {:.2e}, floor total err {:.2e}, touch-down force err {:.2e}, flat load err {:.2e}, iterations {}",
            sol.contacts.len(),
            e.0,
            e.1,
            e.2,
            e.3,
            e.4,
            sol.solution.report.iterations
        );
        errors.push((n, e));
    }
    set_contact_linear_solver(ContactLinearSolver::Auto);
    // The discrete rod converges to the beam as 1/n² (its chain's second-order error, the
    // touch-down found inside an element by the curve's candidates), the linear theory's own
    // error ~1e-5 (above): measured err·n² ≤ 7.5 at n = 100–400 for the moment, ≤ 2 for the
    // clamp's force, the floor's total and the flat part's load; asserted with a factor ~2
    // of margin, and the first three falling by at least 2.5 per doubling of n (1/n would
    // be 2). The point force is summed over a window whose two ends may each cut half an
    // element's weight qδ/2: (qδ)/(qa/3) = 3δ/a = 6/n at most (measured 3/n), so that one
    // is asserted as err·n ≤ 6. The flat part on a rigid floor (the local compliance of
    // contact.md §2) may carry its weight on every other node (2qδ each: the chain between
    // two joints is straight, its node's force shared with its neighbours' as it comes), so
    // the window [0.7, 0.95] may gain or lose one such force at an end:
    // 2qδ/(0.25 q) = 8/n at most (measured 2.6/n at n = 100, 3e-3/n at 200): err·n ≤ 8.
    let limits = [4.0, 15.0, 4.0, 6.0, 8.0];
    let parts = |e: &(f64, f64, f64, f64, f64)| [e.0, e.1, e.2, e.3, e.4];
    for (n, e) in &errors {
        let nf = *n as f64;
        let mut scaled = parts(e).map(|v| v.abs() * nf * nf);
        scaled[3] /= nf;
        scaled[4] /= nf;
        for (i, (s, l)) in scaled.iter().zip(limits).enumerate() {
            assert!(s <= &l, "n = {n}: quantity {i}: err·n² = {s:.2}");
        }
    }
    for w in errors.windows(2) {
        let (a, b) = (parts(&w[0].1), parts(&w[1].1));
        // the clamp's force and moment and the floor's total
        for i in 0..3 {
            assert!(
                a[i].abs() >= 2.5 * b[i].abs(),
                "quantity {i}: {:.2e} at n = {} → {:.2e} at n = {}",
                a[i],
                w[0].0,
                b[i],
                w[1].0
            );
        }
    }
}

#[test]
fn from_a_warm_start_the_banded_step_converges_quadratically() {
    // the rod at 80 % of its weight, then the full weight: once the active set is the
    // solution's, each residual is at most C·(previous)² (Newton's local convergence)
    let params = SolveParams::default();
    for n in [50, 200] {
        set_contact_linear_solver(ContactLinearSolver::Banded);
        let (lighter, env) = setup(n, 0.8);
        let start = solve_with_obstacles(&lighter, &env, &params, None)
            .expect("lighter")
            .state;
        let (problem, env) = setup(n, 1.0);
        let sol = solve_with_obstacles(&problem, &env, &params, Some(&start)).expect("full");
        set_contact_linear_solver(ContactLinearSolver::Bordered);
        let old = solve_with_obstacles(&problem, &env, &params, Some(&start)).expect("bordered");
        set_contact_linear_solver(ContactLinearSolver::Auto);
        let h = &sol.solution.report.residual_history;
        let show = |v: &[f64]| {
            v.iter()
                .map(|r| format!("{r:.1e}"))
                .collect::<Vec<_>>()
                .join(" → ")
        };
        println!(
            "n = {n}: banded residuals {}; bordered {}",
            show(h),
            show(&old.solution.report.residual_history)
        );
        // the same steps: the same iterations and the same answer as the bordered sweep
        assert_eq!(
            sol.solution.report.iterations,
            old.solution.report.iterations
        );
        let dq = (&sol.solution.state.q - &old.solution.state.q).amax();
        assert!(dq < 1e-9, "n = {n}: the two answers differ by {dq:.1e} rad");
        // the steps in between move the touch-down by a contact at a time (the active set
        // changes: linear decrease); once it is the solution's the step is Newton's, the
        // last residual ≤ 10·(the one before)². The iteration converges with the soft
        // contacts first, then with the local compliance (contact.md §2) from there: the
        // residual jumps where the compliance changes (a rise), and the claim is of the
        // first stage, which holds the steps of the active set's search
        let k = (1..h.len())
            .find(|&i| h[i] > 1e3 * h[i - 1])
            .unwrap_or(h.len());
        assert!(k >= 2 && h.len() - k <= 3, "n = {n}: {h:?}");
        assert!(
            h[k - 1] <= 10.0 * h[k - 2] * h[k - 2],
            "n = {n}: {:.1e} → {:.1e} is not quadratic",
            h[k - 2],
            h[k - 1]
        );
    }
}
