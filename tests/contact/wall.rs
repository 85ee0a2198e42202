//! A cantilever whose tip is stopped by a frictionless wall: the elastica whose reduced tip
//! force P − R reaches the wall (`rodchain_reference::contact::wall`), the wall's reaction
//! R = the difference.

use nalgebra::Vector3;
use rodchain::contact::Obstacle;
use rodchain_reference::contact::wall;

use super::support::{against, cantilever, rod, RADIUS};

/// The wall x = 0.3 m (normal −e_x towards the rod) and a tip force at α = PL²/EI = 5.
fn setup() -> (f64, f64, Obstacle) {
    let ei = rod().bending_stiffness_y();
    let d = 0.3;
    let plane = Obstacle::Plane {
        point: Vector3::new(d, 0.0, 0.0),
        normal: -Vector3::x(),
    };
    (5.0 * ei, d, plane)
}

#[test]
fn tip_stopped_by_a_wall_matches_the_reduced_elastica_at_n_50() {
    let (p, d, plane) = setup();
    let ei = rod().bending_stiffness_y();
    // the centreline stops at d − r
    let exact = wall::frictionless(1.0, ei, p, d - RADIUS).expect("reference");
    assert!(
        exact.reaction > 0.1 * p,
        "the wall must carry load: {exact:?}"
    );
    let s = against(&cantilever(Vector3::new(p, 0.0, 0.0), 50), vec![plane]);
    let tip = s.solution.tip.translation.vector;
    // the contact compliance ε = 1e-6/κ leaves a gap of −ελ ≈ −1.3e-6 m
    assert!((tip.x - (d - RADIUS)).abs() < 1e-5, "tip x {}", tip.x);
    assert!(
        (tip.z - exact.tip.position.z).abs() < 3e-4,
        "tip z {} vs {}",
        tip.z,
        exact.tip.position.z
    );
    assert_eq!(s.contacts.len(), 1, "{:?}", s.contacts);
    let c = s.contacts[0];
    assert_eq!(c.element, 49);
    let force = c.force;
    assert!(
        (force.x + exact.reaction).abs() < 3e-4 * p,
        "wall force {} vs {}",
        force.x,
        -exact.reaction
    );
    assert!(force.y.abs() < 1e-12 && force.z.abs() < 1e-12);
}
