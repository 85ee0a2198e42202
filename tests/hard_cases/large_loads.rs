//! Dead tip forces far beyond the linear range: α = PL²/EI = 900, 1000, 1500.

use nalgebra::Vector3;
use rodchain::rod::ElementModel;
use rodchain::solve::{solve, Problem, SolveParams, Stability};

use super::common::{dead, paper_rod};
use super::reference::elastica::cantilever_tip_force;

/// A perpendicular dead force α = 900, 1000, 1500 on the planar cantilever: the rod aligns
/// with the force after a boundary layer of length ~L/√α near the base, without a loop.
/// The elastica's tip (α = 1000: (0.9815, 0, 0.0447)·L) is matched to the discretisation
/// error, which falls as 1/n² once δ = L/n resolves the boundary layer: at n = 200 and 400
/// within 6·(L/√α)·(δ/(L/√α))² — the measured constant is about 1 — and n = 400 four times
/// closer than n = 200 (within 25 %). Stable in 3-D, from the straight rod.
#[test]
fn very_large_dead_loads_align_the_rod_with_the_force_as_the_elastica_does() {
    let rod = paper_rod(1.0, 0.0);
    let ei = rod.bending_stiffness_y();
    for alpha in [900.0, 1000.0, 1500.0] {
        let exact = cantilever_tip_force(1.0, ei, alpha * ei, 0.0).expect("elastica");
        let mut errors = Vec::new();
        for n in [50, 200, 400] {
            let tip = dead(Vector3::new(alpha * ei, 0.0, 0.0), Vector3::zeros());
            let problem = Problem::new(rod, ElementModel::Planar, n, tip);
            let s = solve(&problem, &SolveParams::default(), None)
                .unwrap_or_else(|e| panic!("α = {alpha}, n = {n}: {e}"));
            assert!(
                matches!(s.report.stability, Stability::Stable { .. }),
                "α = {alpha}, n = {n}: {:?}",
                s.report.stability
            );
            let err = (s.tip.translation.vector - exact.position).norm();
            let layer = 1.0 / f64::sqrt(alpha);
            let bound = 6.0 * layer * (1.0 / n as f64 / layer).powi(2);
            if n > 50 {
                assert!(
                    err < bound,
                    "α = {alpha}, n = {n}: tip error {err:e} > {bound:e}"
                );
            }
            assert!(
                s.report.iterations <= 12,
                "α = {alpha}, n = {n}: {} iterations",
                s.report.iterations
            );
            errors.push(err);
        }
        let ratio = errors[1] / errors[2];
        assert!(
            (3.0..5.0).contains(&ratio),
            "α = {alpha}: error ratio n = 200 / 400 is {ratio} (second order: 4); errors {errors:?}"
        );
    }
}
