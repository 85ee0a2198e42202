//! Obstacles as they are (issue 19, item 5): a true cylinder (the shape rapier and URDF
//! colliders have), and a box's edge lying between two nodes (the box as a cuboid and as a
//! triangle mesh), each against the shooting of
//! `rodchain_reference::contact::cylinder` (a cantilever pressed on a circle across its
//! plane: the cylinder's side, or the edge as a circle of radius 0).

use std::sync::Arc;

use nalgebra::{Isometry3, Translation3, Vector3};
use rodchain::contact::{Obstacle, Polyhedron};
use rodchain::solve::ContactSolution;
use rodchain_reference::contact::cylinder::{point_contact, PointContact, Setup};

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
    // theory) is stopped by the edge, which it sees as a circle of radius 0 (the tube's
    // centreline at r from the edge): the shooting with ρ = r. (Pressed harder, at α = 2
    // on an edge at x = 0.15, the search from the straight rod ends through the box's
    // corner, and fails saying so: `inside::a_rod_driven_through_a_corner_…`.)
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
    let pose = Isometry3::from_parts(Translation3::new(0.58, 0.0, 0.31), Default::default());
    let half = Vector3::new(0.5, 0.5, 0.5);
    // the box as it is, and as a triangle mesh (a convex hull's, and a general mesh's
    // whose inside is told by pseudo-normals): the same edge to the rod
    for edge in [
        Obstacle::Cuboid {
            pose,
            half_extents: half,
        },
        box_mesh(pose, half, true),
        box_mesh(pose, half, false),
    ] {
        let kind = edge.kind();
        let s = against(
            &cantilever(Vector3::new(setup.force_x, 0.0, 0.0), 30),
            vec![edge],
        );
        at_the_edge(&s, &exact, &setup, kind);
    }
}

/// The box of frame `pose` and half extents `h` as 12 triangles wound outwards.
fn box_mesh(pose: Isometry3<f64>, h: Vector3<f64>, convex: bool) -> Obstacle {
    let v: Vec<Vector3<f64>> = (0..8)
        .map(|i| {
            Vector3::new(
                if i & 1 == 0 { -h.x } else { h.x },
                if i & 2 == 0 { -h.y } else { h.y },
                if i & 4 == 0 { -h.z } else { h.z },
            )
        })
        .collect();
    let quads = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
    let t = quads
        .iter()
        .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
        .collect();
    Obstacle::Polyhedron {
        pose,
        mesh: Arc::new(Polyhedron::new(v, t, convex).expect("a box")),
        rounding: 0.0,
    }
}

/// The claims of the edge test on one solve.
fn at_the_edge(s: &ContactSolution, exact: &PointContact, setup: &Setup, kind: &str) {
    // Every contact is at the edge (none on a face) and between two nodes, and the force
    // and its place are the shooting's to the discretisation error of n = 30: (50/30)² ×
    // the n = 50 errors of the cylinder test (≤ 2.9e-4) ≈ 8e-4.
    assert!(!s.contacts.is_empty());
    for c in &s.contacts {
        assert!(
            (c.position - Vector3::new(0.08, c.position.y, 0.81)).norm() < 1e-9,
            "{kind}: a contact off the edge: {c:?} of {:?}",
            s.contacts
        );
        let between = (c.arc_length * 30.0).fract();
        assert!(
            between > 0.05 && between < 0.95,
            "{kind}: the edge at s = {} is next to a node",
            c.arc_length
        );
    }
    let e = errors(s, exact, setup);
    assert!(
        e.iter().all(|v| *v < 1e-3),
        "{kind}: {e:?} ({:?})",
        s.contacts
    );
}
