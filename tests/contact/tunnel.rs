//! No tunnelling along the path (issue 19, item 1): a rod threaded under one cylinder and
//! over another, pushed by a tip load onto the first. The cold solve's load continuation
//! from the straight rod may not carry the rod through the cylinder it presses on: every
//! node stays on its side of each cylinder (the side the straight rod is on), and the
//! answer is the point contact of `rodchain_reference::contact::cylinder` (shooting with
//! the contact location unknown), the second cylinder untouched.

use nalgebra::Vector3;
use rodchain::contact::{Environment, Obstacle};
use rodchain::solve::{solve_with_obstacles, ContactSolution, SolveParams};
use rodchain_reference::contact::cylinder::{point_contact, Setup};

use super::support::{cantilever, rod, RADIUS};

/// The cylinders' radius [m]; the clearance between the straight rod's tube and each.
const R: f64 = 0.05;
const CLEAR: f64 = 0.01;

/// Cylinder 0 on the +x side at z = 0.4 (the rod under it), cylinder 1 on the −x side at
/// z = 0.75 (the rod over it), axes along y.
fn cylinders() -> [(f64, f64); 2] {
    let x = R + RADIUS + CLEAR;
    [(x, 0.4), (-x, 0.75)]
}

fn obstacles() -> Vec<Obstacle> {
    cylinders()
        .iter()
        .map(|&(x, z)| Obstacle::Capsule {
            a: Vector3::new(x, -1.0, z),
            b: Vector3::new(x, 1.0, z),
            radius: R,
        })
        .collect()
}

/// Whether every node alongside cylinder `k` (|z − z_c| ≤ ρ) is on the straight rod's
/// side of its axis: x < x_c for cylinder 0 (the rod under it), x > x_c for cylinder 1.
fn on_its_side(s: &ContactSolution, k: usize) -> bool {
    let (xc, zc) = cylinders()[k];
    let side = if k == 0 { -1.0 } else { 1.0 };
    s.solution
        .shape
        .iter()
        .filter(|p| (p.z - zc).abs() <= R + RADIUS)
        .all(|p| (p.x - xc) * side > 0.0)
}

fn solved(alpha: f64, n: usize) -> ContactSolution {
    let ei = rod().bending_stiffness_y();
    let env = Environment::frictionless(obstacles(), RADIUS);
    solve_with_obstacles(
        &cantilever(Vector3::new(alpha * ei, 0.0, 0.0), n),
        &env,
        &SolveParams::default(),
        None,
    )
    .unwrap_or_else(|e| panic!("the contact solve failed: {e}"))
}

/// The solve against the reference: (force error / P, tip error / L).
fn check(alpha: f64, n: usize) -> (f64, f64) {
    let s = solved(alpha, n);
    assert!(
        on_its_side(&s, 0),
        "carried through cylinder 0: {:?}",
        s.solution.shape
    );
    assert!(
        on_its_side(&s, 1),
        "carried through cylinder 1: {:?}",
        s.solution.shape
    );
    assert!(
        s.contacts.iter().all(|c| c.obstacle == 0),
        "{:?}",
        s.contacts
    );
    let ei = rod().bending_stiffness_y();
    let (xc, zc) = cylinders()[0];
    let setup = Setup {
        length: 1.0,
        ei,
        force_x: alpha * ei,
        center_x: xc,
        center_z: zc,
        rho: R + RADIUS,
    };
    let exact = point_contact(&setup, 0).expect("reference");
    let f = s.total_contact_wrench().force;
    let tip = s.solution.tip.translation.vector;
    let e = (
        (f - exact.force).norm() / setup.force_x,
        (tip - exact.tip.0).norm(),
    );
    println!(
        "| threaded under one cylinder and over another, pushed onto the first | α = {alpha} | {n} | point-contact shooting | on its side of both | force {:.1e}·P, tip {:.1e}·L |",
        e.0, e.1
    );
    e
}

#[test]
fn a_rod_pressed_on_a_cylinder_is_not_carried_through_it() {
    // a point contact's error falls as 1/n² (tests/contact/cylinder.rs); on this small
    // cylinder (R = 0.05 m, 5 elements of 0.01 m across it) measured 2.7e-4·P and 2.7e-5·L
    // at n = 100 (1.2e-3·P at n = 50): 1e-3 is that with a margin of 3
    for alpha in [2.0, 10.0] {
        let (f, tip) = check(alpha, 100);
        assert!(
            f < 1e-3 && tip < 1e-3,
            "α = {alpha}: force {f:e}, tip {tip:e}"
        );
    }
}

/// The rows of docs/contact.md's table.
pub(crate) fn rows() {
    for alpha in [2.0, 5.0, 10.0] {
        check(alpha, 100);
    }
}
