//! A heavy rod lying down onto a frictionless floor: the touchdown point, the clamp's
//! reaction and the floor's forces against the shooting solution of
//! `rodchain_reference::contact::floor` (which its own tests hold to beam theory's
//! a = (72 EI h/q)^{1/4} at small drops), and at a small drop against that formula.

use nalgebra::Vector3;
use rodchain::contact::Obstacle;
use rodchain::rod::ElementModel;
use rodchain::solve::{ContactSolution, LoadFrame, Problem, TipCondition};
use rodchain_reference::contact::floor::{small_deflection, touchdown};

use super::support::{against, rod, RADIUS};
use rodchain::math::Wrench;

/// The rod along +z, its weight q per length along +x, the floor the plane x = h + r.
fn lying(q: f64, h: f64, n: usize) -> ContactSolution {
    let mut r = rod();
    r.material.density = 2700.0;
    let g = q / (r.material.density * r.section.area);
    let tip = TipCondition::Load {
        wrench: Wrench::new(Vector3::zeros(), Vector3::zeros()),
        frame: LoadFrame::World,
    };
    let mut problem = Problem::new(r, ElementModel::Planar, n, tip);
    problem.gravity = Vector3::new(g, 0.0, 0.0);
    let floor = Obstacle::Plane {
        point: Vector3::new(h + RADIUS, 0.0, 0.0),
        normal: -Vector3::x(),
    };
    against(&problem, vec![floor])
}

/// The touchdown estimated from the floor's forces: the first contact carries the point
/// force F_a at a, the rest the distributed q beyond; Σf = F_a + q(L − a) and
/// Σ s f = F_a a + q(L² − a²)/2 give a.
fn touchdown_of(s: &ContactSolution, q: f64) -> (f64, f64) {
    let total: f64 = s.contacts.iter().map(|c| -c.force.x).sum();
    let moment: f64 = s.contacts.iter().map(|c| -c.force.x * c.arc_length).sum();
    // F_a = total − q(L − a); (total − q(L − a)) a + q(L² − a²)/2 = moment
    // ⇔ q a²/2 + (total − qL) a + qL²/2 − moment = 0
    let (a2, b, c) = (0.5 * q, total - q, 0.5 * q - moment);
    // the larger root: the other puts a negative point force at a
    let a = (-b + (b * b - 4.0 * a2 * c).sqrt()) / (2.0 * a2);
    (a, total - q * (1.0 - a))
}

#[test]
fn heavy_rod_on_a_floor_touches_down_where_the_shooting_says_at_n_50() {
    // a drop of 5 cm under q = 1979 N/m: the rod lies on the floor from about mid-span
    let (q, h) = (1979.0, 0.05);
    let exact = touchdown(1.0, rod().bending_stiffness_y(), q, h, 0).expect("reference");
    let s = lying(q, h, 50);
    let (a, fa) = touchdown_of(&s, q);
    // measured: a 1.4e-4·L off, F_a 1.8e-3 off, the clamp's force 5e-4·qL, moment 1.1e-4·qL²
    assert!(
        (a - exact.arc_length).abs() < 3e-4,
        "touchdown {a} vs {}",
        exact.arc_length
    );
    assert!(
        (fa - exact.touchdown_force).abs() < 3e-3 * exact.touchdown_force,
        "{fa}"
    );
    let base = s.solution.base_wrench;
    assert!(
        (base.force.x - exact.base_force).abs() < 1e-3 * q,
        "{base:?}"
    );
    assert!(
        (base.moment.y - exact.base_moment).abs() < 3e-4 * q,
        "{base:?}"
    );
    assert!(
        s.contacts.len() > 20,
        "a distributed contact: {} contacts",
        s.contacts.len()
    );
    // every floor force pushes the rod away from the floor, and no node penetrates it by
    // more than the contact compliance lets the largest force (ελ = 1e-6 λ/κ ≈ 3e-6 m)
    assert!(s
        .contacts
        .iter()
        .all(|c| c.force.x < 0.0 && c.force.y == 0.0));
    for p in &s.solution.shape {
        assert!(p.x <= h + 1e-5, "a node below the floor: {p:?}");
    }
}

#[test]
fn a_small_drop_touches_down_at_the_beam_theory_distance() {
    // h = 1 mm: a = (72 EI h/q)^{1/4} = 0.188 m, beam theory exact to O((h/a)²) ≈ 3e-5;
    // measured 5.3e-4·L off at n = 50 (a spans 9 elements), 1.4e-4 at n = 100
    let (q, h) = (1979.0, 1e-3);
    let (a_beam, ..) = small_deflection(rod().bending_stiffness_y(), q, h);
    let (a, _) = touchdown_of(&lying(q, h, 50), q);
    assert!(
        (a - a_beam).abs() < 8e-4,
        "touchdown {a} vs beam theory {a_beam}"
    );
    let (a, _) = touchdown_of(&lying(q, h, 100), q);
    assert!(
        (a - a_beam).abs() < 3e-4,
        "n = 100: touchdown {a} vs beam theory {a_beam}"
    );
}

#[test]
fn the_touchdown_converges_with_n() {
    let (q, h) = (1979.0, 0.05);
    let exact = touchdown(1.0, rod().bending_stiffness_y(), q, h, 0).expect("reference");
    let errs: Vec<f64> = [25, 50, 100]
        .iter()
        .map(|&n| (touchdown_of(&lying(q, h, n), q).0 - exact.arc_length).abs())
        .collect();
    // measured 2.1e-4, 1.4e-4, 3.0e-5 (·L): the estimate from the discrete floor forces is
    // not monotone in n, but falls by a factor 7 from n = 25 to 100
    assert!(errs[2] < errs[0] / 3.0, "{errs:?}");
}
