//! Wrapping (many neighbouring contacts) and contacts that come and go: the iteration
//! converges, the wrapped stretch takes the cylinder's curvature (the closed-form property
//! of a rod wound on a drum: m = EI/ρ along it), and a released rod is the free elastica.

use nalgebra::Vector3;
use rodchain::contact::{Environment, Obstacle};
use rodchain::solve::{solve_with_obstacles, SolveParams};
use rodchain_reference::elastica::cantilever_tip_force;

use super::support::{against, cantilever, rod, RADIUS};

/// A drum of radius 0.295 m (ρ = 0.3 m to the centreline) tangent to the straight rod at
/// its base, on its +x side.
fn drum() -> (Obstacle, f64) {
    let rho = 0.295 + RADIUS;
    (
        Obstacle::Capsule {
            a: Vector3::new(rho, -1.0, 0.0),
            b: Vector3::new(rho, 1.0, 0.0),
            radius: 0.295,
        },
        rho,
    )
}

#[test]
fn a_rod_pulled_onto_a_drum_wraps_with_the_drums_curvature() {
    // a tip force 10 EI/L² towards the drum bends the rod harder than the drum near the
    // clamp: it lies on the drum from the clamp until its own curvature falls below 1/ρ
    let ei = rod().bending_stiffness_y();
    let (drum, rho) = drum();
    let n = 100;
    let s = against(
        &cantilever(Vector3::new(10.0 * ei, 0.0, 0.0), n),
        vec![drum],
    );
    // the wrapped stretch has constant curvature, so no force inside it but at its ends
    // (m = EI/ρ constant: no shear): which of its nodes carry the rest of the chain's
    // discrete force is not a claim, that every node from the clamp to the wrap's last
    // contact lies on the drum is
    let last_node = s.contacts.iter().map(|c| c.element).max().unwrap_or(0);
    let worst = s.solution.shape[..=last_node]
        .iter()
        .map(|p| ((p.coords - Vector3::new(rho, p.y, 0.0)).norm() - rho).abs())
        .fold(0.0, f64::max);
    // measured 5.6e-7 m (the soft compliance 10⁻⁶/κ had held 10 or more contacts pressed
    // into the drum by ελ; the local one leaves 9 at n = 100 from s = 0.01 to 0.14 m)
    assert!(
        last_node >= 10 && worst < 2e-6,
        "the nodes up to {last_node} are {worst:e} m off the drum"
    );
    // on the drum the rod has its curvature: each element wrapped turns by δ/ρ (to
    // O(δ²/ρ²)); away from the wrap's ends
    let delta = 1.0 / n as f64;
    let first = s.contacts.iter().map(|c| c.element).min().unwrap_or(0);
    let last = s.contacts.iter().map(|c| c.element).max().unwrap_or(0);
    assert!(last > first + 8, "wrapped over elements {first}..{last}");
    let q = &s.solution.state.q;
    for e in first + 2..last - 1 {
        let turn = q[e];
        assert!(
            (turn - delta / rho).abs() < 2e-2 * delta / rho,
            "element {e} turns {turn}, the drum {}",
            delta / rho
        );
    }
    // the contact points are on the drum's surface
    for c in &s.contacts {
        let from_axis = c.position - Vector3::new(rho, c.position.y, 0.0);
        assert!((from_axis.norm() - 0.295).abs() < 1e-9, "{c:?}");
    }
}

#[test]
fn contacts_come_and_go_with_the_load() {
    // pressed on the wall, then pulled away from it from the pressed state: the contact
    // goes, and the rod is the free elastica
    let ei = rod().bending_stiffness_y();
    let wall = Obstacle::Plane {
        point: Vector3::new(0.3, 0.0, 0.0),
        normal: -Vector3::x(),
    };
    let env = Environment::frictionless(vec![wall], RADIUS);
    let params = SolveParams::default();
    let pressed = solve_with_obstacles(
        &cantilever(Vector3::new(5.0 * ei, 0.0, 0.0), 50),
        &env,
        &params,
        None,
    )
    .expect("pressed");
    assert_eq!(pressed.contacts.len(), 1);
    let pull = -0.5 * ei;
    let released = solve_with_obstacles(
        &cantilever(Vector3::new(pull, 0.0, 0.0), 50),
        &env,
        &params,
        Some(&pressed.state),
    )
    .expect("released");
    assert!(released.contacts.is_empty(), "{:?}", released.contacts);
    let free = cantilever_tip_force(1.0, ei, pull, 0.0).expect("elastica");
    let tip = released.solution.tip.translation.vector;
    assert!(
        (tip - free.position).norm() < 3e-4,
        "{tip:?} vs {:?}",
        free.position
    );
    // and pressed again from the free state: the wall is found again
    let again = solve_with_obstacles(
        &cantilever(Vector3::new(5.0 * ei, 0.0, 0.0), 50),
        &env,
        &params,
        Some(&released.state),
    )
    .expect("pressed again");
    assert_eq!(again.contacts.len(), 1);
    let d =
        (again.solution.tip.translation.vector - pressed.solution.tip.translation.vector).norm();
    assert!(d < 1e-9, "the same equilibrium from another start: {d:e}");
}
