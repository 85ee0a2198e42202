//! Obstacles as they are (issue 19, item 5): a true cylinder (the shape rapier and URDF
//! colliders have), and a box's edge lying between two nodes, each against the shooting of
//! `rodchain_reference::contact::cylinder` (a cantilever pressed on a circle across its
//! plane: the cylinder's side, or the edge as a circle of radius 0).

use nalgebra::{Isometry3, Translation3, Vector3};
use rodchain::contact::Obstacle;
use rodchain_reference::contact::cylinder::{point_contact, Setup};

use super::cylinder::{errors, setup};
use super::support::{against, cantilever, rod, RADIUS};

#[test]
fn a_true_cylinder_is_met_as_the_capsule_of_its_side_matches_the_shooting_at_n_50() {
    // the cylinder of the capsule test, axis along y, long enough that its rims are far
    let (setup, big_r) = setup();
    let exact = point_contact(&setup, 0).expect("reference");
    let cylinder = Obstacle::Cylinder {
        pose: Isometry3::from_parts(
            Translation3::new(setup.center_x, 0.0, setup.center_z),
            Default::default(),
        ),
        half_height: 1.0,
        radius: big_r,
        rounding: 0.0,
    };
    let s = against(
        &cantilever(Vector3::new(setup.force_x, 0.0, 0.0), 50),
        vec![cylinder],
    );
    let e = errors(&s, &exact, &setup);
    // the capsule's test holds 5e-4 (measured force 2.9e-4·P, tip 8.5e-5·L): the same
    // surface where the rod touches it, so the same discretisation error
    assert!(e.iter().all(|v| *v < 5e-4), "{e:?}");
    assert_eq!(s.contacts.len(), 1, "one point contact: {:?}", s.contacts);
}

#[test]
fn a_box_edge_between_two_nodes_is_found_at_n_30() {
    // The edge along y at x = 0.08, z = 0.81; the box behind it (x ≥ 0.08, z ≤ 0.81). The
    // cantilever pushed towards +x at α = PL²/EI = 0.5 (x ≈ 0.12 there unhindered, by beam
    // theory) is stopped by the edge, which it sees
    // as a circle of radius 0 (the tube's centreline at r from the edge): the shooting with
    // ρ = r. (Nearer mid-span the rod leaves the edge sloping back and lies on the face
    // below it instead: no edge contact.)
    let ei = rod().bending_stiffness_y();
    let setup = Setup {
        length: 1.0,
        ei,
        force_x: 0.5 * ei,
        center_x: 0.08,
        center_z: 0.81,
        rho: RADIUS,
    };
    let exact = point_contact(&setup, 0).expect("reference");
    let edge = Obstacle::Cuboid {
        pose: Isometry3::from_parts(Translation3::new(0.58, 0.0, 0.31), Default::default()),
        half_extents: Vector3::new(0.5, 0.5, 0.5),
    };
    let s = against(
        &cantilever(Vector3::new(setup.force_x, 0.0, 0.0), 30),
        vec![edge],
    );
    // Every contact is at the edge (none on a face) and between two nodes, and the force
    // and its place are the shooting's to the discretisation error of n = 30: (50/30)² ×
    // the n = 50 errors of the cylinder test (≤ 2.9e-4) ≈ 8e-4.
    assert!(!s.contacts.is_empty());
    for c in &s.contacts {
        assert!(
            (c.position - Vector3::new(0.08, c.position.y, 0.81)).norm() < 1e-9,
            "a contact off the edge: {c:?} of {:#?}",
            s.contacts
        );
        let between = (c.arc_length * 30.0).fract();
        assert!(
            between > 0.05 && between < 0.95,
            "the edge at s = {} is next to a node",
            c.arc_length
        );
    }
    let e = errors(&s, &exact, &setup);
    assert!(e.iter().all(|v| *v < 1e-3), "{e:?} ({:?})", s.contacts);
}
