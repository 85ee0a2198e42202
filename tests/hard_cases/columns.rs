//! Columns above the Euler load: the imperfection selects the branch, in every model.

use std::f64::consts::PI;

use nalgebra::Vector3;
use rodchain::rod::ElementModel;
use rodchain::solve::{solve, Problem, SolveParams, Stability};

use super::common::{dead, paper_rod, planar_angle};
use super::reference::elastica::cantilever_tip_force;

/// A cantilever column at 5·P_cr (P_cr = π²EI/4L²) whose dead load leans 10 % towards +x:
/// the natural branch bends towards +x (the elastica of the inclined load, which is the
/// branch connected to the unloaded rod), is stable in 3-D, and is what every model finds.
#[test]
fn an_imperfect_column_buckles_towards_its_imperfection_in_every_model() {
    let rod = paper_rod(1.0, 0.0);
    let ei = rod.bending_stiffness_y();
    let p = 5.0 * PI * PI * ei / 4.0;
    let force = Vector3::new(0.1 * p, 0.0, -p);
    let exact = cantilever_tip_force(1.0, ei, force.x, force.z).expect("elastica");
    for model in [
        ElementModel::Planar,
        ElementModel::PlanarExtensible,
        ElementModel::Thin,
        ElementModel::ThinExtensible,
        ElementModel::Full,
    ] {
        let problem = Problem::new(rod, model, 100, dead(force, Vector3::zeros()));
        let s = solve(&problem, &SolveParams::default(), None)
            .unwrap_or_else(|e| panic!("{model}: {e}"));
        assert!(
            matches!(s.report.stability, Stability::Stable { .. }),
            "{model}: {:?}",
            s.report.stability
        );
        let tip = s.tip.translation.vector;
        assert!(tip.x > 0.0, "{model}: bent towards −x: {tip:?}");
        // n = 100: the discretisation error of the tip ~ 1e-4·L; extension and shear in
        // the extensible models add P/EA ~ 1e-5
        let err = (tip - exact.position).norm();
        assert!(
            err < 5e-4,
            "{model}: tip {tip:?} vs elastica {:?} ({err:e})",
            exact.position
        );
        let angle_err = (planar_angle(&s.tip) - exact.angle).abs();
        assert!(angle_err < 2e-3, "{model}: tip angle off by {angle_err:e}");
    }
}

/// The Euler column at 1.2, 2 and 5·P_cr with lateral imperfections from 1e-6 to 1e-2 of
/// the axial load, in the spatial models: it buckles towards the imperfection onto the
/// elastica of the inclined load, stable (issue 10: these failed with "no stable branch").
#[test]
fn euler_columns_with_small_imperfections_buckle_in_the_spatial_models() {
    let rod = paper_rod(1.0, 0.0);
    let ei = rod.bending_stiffness_y();
    for factor in [1.2, 2.0, 5.0] {
        let p = factor * PI * PI * ei / 4.0;
        for imperfection in [1e-6, 1e-4, 1e-2] {
            let force = Vector3::new(imperfection * p, 0.0, -p);
            let exact = cantilever_tip_force(1.0, ei, force.x, force.z).expect("elastica");
            for model in [ElementModel::Thin, ElementModel::Full] {
                let problem = Problem::new(rod, model, 60, dead(force, Vector3::zeros()));
                let s = solve(&problem, &SolveParams::default(), None).unwrap_or_else(|e| {
                    panic!("{model} at {factor}·P_cr, imperfection {imperfection:e}: {e}")
                });
                let tip = s.tip.translation.vector;
                let err = (tip - exact.position).norm();
                assert!(
                    tip.x > 0.0 && err < 2e-3,
                    "{model} at {factor}·P_cr, imperfection {imperfection:e}: tip {tip:?} vs elastica {:?}",
                    exact.position
                );
                assert!(
                    matches!(s.report.stability, Stability::Stable { .. }),
                    "{model} at {factor}·P_cr: {:?}",
                    s.report.stability
                );
            }
        }
    }
}

/// The perfect column at 5·P_cr with n = 1800 elements (5400 coordinates in the thin
/// model): stability is assessed at every n (no size cap), so the straight saddle is not
/// returned; energy descent leaves it along its negative curvature onto the buckled
/// elastica, whose tip angle θ₀ solves √α = K(sin(θ₀/2)) (either side: the load is exactly
/// axial). Its verdict is `neutral`: the round column's buckled shape turned about the load
/// axis is an equilibrium too (`neutral.rs`).
#[test]
fn a_perfect_column_with_1800_elements_buckles_and_is_assessed() {
    let rod = paper_rod(1.0, 0.0);
    let ei = rod.bending_stiffness_y();
    let alpha = 5.0 * PI * PI / 4.0;
    let k_of = |t: f64| {
        let k = (0.5 * t).sin();
        super::reference::elliptic::complete_agm((1.0 - k * k).sqrt()).0
    };
    let exact = super::reference::brent(|t| k_of(t) - alpha.sqrt(), 1e-6, PI - 1e-6, 1e-14, "θ₀")
        .expect("root");
    for model in [ElementModel::Planar, ElementModel::Thin] {
        let tip = dead(Vector3::new(0.0, 0.0, -alpha * ei), Vector3::zeros());
        let problem = Problem::new(rod, model, 1800, tip);
        let s = solve(&problem, &SolveParams::default(), None)
            .unwrap_or_else(|e| panic!("{model}: {e}"));
        assert!(
            matches!(s.report.stability, Stability::Neutral { .. }),
            "{model}: {:?}",
            s.report.stability
        );
        let angle = (s.tip.rotation * Vector3::z()).z.acos();
        assert!(
            (angle - exact).abs() < 1e-4,
            "{model}: tip angle {angle} vs elastica {exact}"
        );
    }
}
