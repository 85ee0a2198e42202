//! The stable state among obstacles (issue 19, item 2): a rod clamped on a post (a cylinder
//! of radius 0.3 m tangent to the straight rod at its base) and pulled back-down at 30°
//! (the dead tip force 10 EI/L² (sin 30°, 0, −cos 30°), towards the post and back past the
//! base). From the straight rod the load continuation lands on the elastica bent away from
//! the post, against the load's lateral part, touching nothing: an unstable equilibrium,
//! as the plain solver's O(N) count says of the same state without obstacles. With the
//! stability judged among the obstacles (the Hessian of the Lagrangian on the active
//! contacts) the solve seeks the stable branch: the rod wrapped on the post, stable, of
//! lower energy, outside the post everywhere.

use nalgebra::{DVector, Vector3};
use rodchain::contact::{Environment, Obstacle};
use rodchain::solve::{
    solve, solve_with_obstacles, ContactSolution, SolveError, SolveParams, Stability,
};

use super::support::{cantilever, rod, RADIUS};

/// The post's radius [m].
const POST: f64 = 0.3;

fn post() -> Obstacle {
    let rho = POST + RADIUS;
    Obstacle::Capsule {
        a: Vector3::new(rho, -1.0, 0.0),
        b: Vector3::new(rho, 1.0, 0.0),
        radius: POST,
    }
}

fn load() -> Vector3<f64> {
    let a = 30f64.to_radians();
    Vector3::new(a.sin(), 0.0, -a.cos()) * 10.0 * rod().bending_stiffness_y()
}

fn solved(n: usize, params: &SolveParams) -> ContactSolution {
    let env = Environment::frictionless(vec![post()], RADIUS);
    solve_with_obstacles(&cantilever(load(), n), &env, params, None)
        .unwrap_or_else(|e| panic!("the contact solve failed: {e}"))
}

/// The chain's potential E = Σ ½ (EI/δ) θ_j² − F·(x_tip − L e_z) [J] (a planar chain's joint
/// stiffness EI/δ, its dead tip force F; the contact forces do no work at closed gaps).
fn energy(s: &ContactSolution, n: usize) -> f64 {
    let ei = rod().bending_stiffness_y();
    let k = ei * n as f64;
    let q: &DVector<f64> = &s.solution.state.q;
    let tip = s.solution.tip.translation.vector;
    0.5 * k * q.norm_squared() - load().dot(&(tip - Vector3::z()))
}

/// The distance from the post's axis less its radius and the rod's, at every node.
fn clearance(s: &ContactSolution) -> f64 {
    let rho = POST + RADIUS;
    s.solution
        .shape
        .iter()
        .map(|p| (p.x - rho).hypot(p.z) - POST - RADIUS)
        .fold(f64::INFINITY, f64::min)
}

fn negative_count(s: &Stability) -> usize {
    match s {
        Stability::Unstable { negative, .. } => *negative,
        _ => 0,
    }
}

#[test]
fn a_rod_pulled_back_around_a_post_is_found_wrapped_and_stable() {
    check(50);
}

/// The rows of docs/contact.md's table.
pub(crate) fn rows() {
    check(100);
}

fn check(n: usize) {
    // the equilibrium the continuation lands on, judged but not left
    let judged = solved(
        n,
        &SolveParams {
            seek_stable_branch: false,
            ..SolveParams::default()
        },
    );
    let away = judged.solution.tip.translation.vector;
    assert!(
        judged.contacts.is_empty() && away.x < 0.0,
        "{away} {:?}",
        judged.contacts
    );
    let verdict = judged.solution.report.stability.clone();
    assert!(matches!(verdict, Stability::Unstable { .. }), "{verdict:?}");
    // the same state without the post, by the plain solver's O(N) count in body
    // coordinates: unstable too. (That count is in 3-D, a planar chain's out-of-plane
    // modes included; with obstacles a planar chain is judged in its plane: at least as
    // many negative eigenvalues there)
    let plain = solve(
        &cantilever(load(), n),
        &SolveParams {
            seek_stable_branch: false,
            ..SolveParams::default()
        },
        Some(&judged.solution.state),
    );
    let plain_negative = match plain {
        Err(SolveError::Unstable { solution, .. }) => {
            assert!((solution.tip.translation.vector - away).norm() < 1e-9);
            let (in_3d, in_plane) = (
                negative_count(&solution.report.stability),
                negative_count(&verdict),
            );
            assert!(
                in_plane >= 1 && in_3d >= in_plane,
                "{:?} vs {verdict:?}",
                solution.report.stability
            );
            in_3d
        }
        other => panic!("the plain solve at that state: {other:?}"),
    };
    // the solve as it is: the stable branch sought among the obstacles
    let found = solved(n, &SolveParams::default());
    let report = &found.solution.report;
    assert!(report.stable_branch_search);
    assert!(
        matches!(report.stability, Stability::Stable { .. }),
        "{:?}",
        report.stability
    );
    let tip = found.solution.tip.translation.vector;
    assert!(
        tip.x > 0.0 && found.contacts.len() >= 10,
        "{tip} {} contacts",
        found.contacts.len()
    );
    // wrapped from the clamp: the first contacts at the first nodes, all on the post
    assert!(
        found.contacts[0].arc_length <= 2.0 / n as f64,
        "{:?}",
        found.contacts[0]
    );
    // outside to the solver's tolerance (contact::allowed_depth: 1 % of r + 1e-6 L; the
    // compliance leaves ελ = 1e-6 λ/κ, 2.7e-6 m under the wrap's end force here)
    assert!(
        clearance(&found) > -(1e-2 * RADIUS + 1e-6),
        "inside the post by {}",
        -clearance(&found)
    );
    let (e_wrap, e_away) = (energy(&found, n), energy(&judged, n));
    println!(
        "| clamped on a post (R = 0.3 m), pulled back-down at 30°, 10 EI/L² | continuation's answer, then the search | {n} | the plain solver's O(N) verdict of the bent-away state; the energies | bent away: unstable ({} negative in its plane, {plain_negative} in 3-D); wrapped ({} contacts from s = {:.2} m): stable | E = {e_away:.2} J bent away, {e_wrap:.2} J wrapped |",
        negative_count(&verdict),
        found.contacts.len(),
        found.contacts[0].arc_length,
    );
    assert!(
        e_wrap < e_away,
        "the wrap's energy {e_wrap} is not below {e_away}"
    );
}

#[test]
fn far_from_obstacles_the_verdict_is_the_plain_solvers() {
    // a stable cantilever, the post moved out of reach: the dense verdict on ∇²L with no
    // contact is the plain verdict (stable both)
    let far = Obstacle::Sphere {
        center: Vector3::new(5.0, 0.0, 0.0),
        radius: 0.1,
    };
    let env = Environment::frictionless(vec![far], RADIUS);
    let p = cantilever(
        Vector3::new(3.0 * rod().bending_stiffness_y(), 0.0, 0.0),
        40,
    );
    let s = solve_with_obstacles(&p, &env, &SolveParams::default(), None).expect("solve");
    assert!(
        matches!(s.solution.report.stability, Stability::Stable { .. }),
        "{:?}",
        s.solution.report.stability
    );
    assert!(!s.solution.report.stable_branch_search);
}
