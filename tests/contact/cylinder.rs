//! A cantilever pressed at mid-span against a cylinder and against a sphere: point
//! contact at an unknown arc length, against the shooting solution of
//! `rodchain_reference::contact::cylinder` (a sphere centred in the rod's plane touches it
//! as the cylinder across the plane does).

use nalgebra::Vector3;
use rodchain::contact::Obstacle;
use rodchain::solve::ContactSolution;
use rodchain_reference::contact::cylinder::{point_contact, PointContact, Setup};

use super::support::{against, cantilever, rod, RADIUS};

/// α = PL²/EI = 4; the obstacle of radius 0.245 m about (0.3, ·, 0.5), 0.25 m from the
/// centreline's axis: the rod touches it near mid-span.
pub(crate) fn setup() -> (Setup, f64) {
    let ei = rod().bending_stiffness_y();
    let big_r = 0.245;
    (
        Setup {
            length: 1.0,
            ei,
            force_x: 4.0 * ei,
            center_x: 0.3,
            center_z: 0.5,
            rho: big_r + RADIUS,
        },
        big_r,
    )
}

pub(crate) fn cylinder(s: &Setup, big_r: f64) -> Obstacle {
    Obstacle::Capsule {
        a: Vector3::new(s.center_x, -1.0, s.center_z),
        b: Vector3::new(s.center_x, 1.0, s.center_z),
        radius: big_r,
    }
}

/// The errors of a solve against the reference: (contact force, tip, location of the
/// contact force's resultant along the rod, base moment), each over its scale (P, L, L, PL).
pub(crate) fn errors(s: &ContactSolution, exact: &PointContact, setup: &Setup) -> [f64; 4] {
    let total = s.total_contact_wrench();
    let f = total.force;
    let mean_s: f64 = s
        .contacts
        .iter()
        .map(|c| c.arc_length * c.force.norm())
        .sum::<f64>()
        / s.contacts.iter().map(|c| c.force.norm()).sum::<f64>();
    let tip = s.solution.tip.translation.vector;
    [
        (f - exact.force).norm() / setup.force_x,
        (tip - exact.tip.0).norm() / setup.length,
        (mean_s - exact.arc_length).abs() / setup.length,
        (s.solution.base_wrench.moment.y - exact.base_moment).abs()
            / (setup.force_x * setup.length),
    ]
}

#[test]
fn rod_pressed_against_a_cylinder_matches_the_shooting_at_n_50() {
    let (setup, big_r) = setup();
    let exact = point_contact(&setup, 0).expect("reference");
    let s = against(
        &cantilever(Vector3::new(setup.force_x, 0.0, 0.0), 50),
        vec![cylinder(&setup, big_r)],
    );
    let e = errors(&s, &exact, &setup);
    // measured: force 2.9e-4·P, tip 8.5e-5·L, location 8.3e-6·L, base moment 1.1e-4·PL
    assert!(e.iter().all(|v| *v < 5e-4), "{e:?}");
    assert_eq!(s.contacts.len(), 1, "one point contact: {:?}", s.contacts);
}

#[test]
fn rod_pressed_against_a_sphere_matches_the_same_point_contact() {
    let (setup, big_r) = setup();
    let exact = point_contact(&setup, 0).expect("reference");
    let sphere = Obstacle::Sphere {
        center: Vector3::new(setup.center_x, 0.0, setup.center_z),
        radius: big_r,
    };
    let s = against(
        &cantilever(Vector3::new(setup.force_x, 0.0, 0.0), 50),
        vec![sphere],
    );
    let e = errors(&s, &exact, &setup);
    assert!(e.iter().all(|v| *v < 5e-4), "{e:?}");
}

#[test]
fn cylinder_contact_errors_fall_as_one_over_n_squared() {
    // The contact sees the chain's C¹ curve (a quadratic per element), so the contact point
    // and force converge at the chain's own order: measured slopes log2(e(n)/e(2n)) for
    // n = 25, 50, 100 of 2.0 to 2.6 on the tip and the force.
    let (setup, big_r) = setup();
    let exact = point_contact(&setup, 0).expect("reference");
    let errs: Vec<[f64; 4]> = [25, 50, 100]
        .iter()
        .map(|&n| {
            let s = against(
                &cantilever(Vector3::new(setup.force_x, 0.0, 0.0), n),
                vec![cylinder(&setup, big_r)],
            );
            errors(&s, &exact, &setup)
        })
        .collect();
    for w in errs.windows(2) {
        for (name, i) in [("force", 0), ("tip", 1)] {
            let order = (w[0][i] / w[1][i]).log2();
            assert!(order > 1.8, "{name}: order {order:.2} from {errs:?}");
        }
    }
}
