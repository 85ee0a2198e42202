//! Coulomb friction at the wall: a cantilever's tip pressed on the wall x = d (frictionless
//! first, so that it rests where the reduced elastica puts it), then pushed along the wall
//! by a warm-started second solve. The reference (`rodchain_reference::contact::wall::
//! with_friction`) holds the tip at its anchor by the elastica with a pinned tip: it sticks
//! when the wall's tangential force is within μ times its normal force, else it slips along
//! the wall to where friction is at its limit.

use nalgebra::Vector3;
use rodchain::contact::{Environment, Obstacle};
use rodchain::solve::{solve_with_obstacles, ContactSolution, SolveParams};
use rodchain_reference::contact::wall::{self, Friction};

use super::support::{cantilever, rod, RADIUS};

const D: f64 = 0.3;

fn wall_plane() -> Obstacle {
    Obstacle::Plane {
        point: Vector3::new(D, 0.0, 0.0),
        normal: -Vector3::x(),
    }
}

/// The tip pressed on the wall by P e_x (frictionless), then the load (P, 0, P_z) with
/// friction μ, warm-started there, at n elements.
fn two_stage(p: f64, pz: f64, mu: f64, n: usize) -> (ContactSolution, ContactSolution) {
    let params = SolveParams::default();
    let env = Environment::frictionless(vec![wall_plane()], RADIUS);
    let first = solve_with_obstacles(
        &cantilever(Vector3::new(p, 0.0, 0.0), n),
        &env,
        &params,
        None,
    )
    .unwrap_or_else(|e| panic!("the pressing solve failed: {e}"));
    let env = env.with_friction(mu);
    let second = solve_with_obstacles(
        &cantilever(Vector3::new(p, 0.0, pz), n),
        &env,
        &params,
        Some(&first.state),
    )
    .unwrap_or_else(|e| panic!("the pushed solve failed: {e}"));
    (first, second)
}

/// Checks the pushed solve against the reference; returns whether it stuck.
fn check(p_alpha: f64, pz_alpha: f64, mu: f64) -> bool {
    let ei = rod().bending_stiffness_y();
    let (p, pz) = (p_alpha * ei, pz_alpha * ei);
    let (first, second) = two_stage(p, pz, mu, 50);
    let z0 = first.solution.tip.translation.vector.z;
    // the reference's path: the frictionless elastica's touching point is the anchor
    let pressed = wall::frictionless(1.0, ei, p, D - RADIUS).expect("reference");
    assert!(
        (z0 - pressed.tip.position.z).abs() < 1e-4,
        "pressed to z = {z0} vs {}",
        pressed.tip.position.z
    );
    let exact = wall::with_friction(1.0, ei, (p, pz), D - RADIUS, pressed.tip.position.z, mu)
        .expect("reference");
    let tip = second.solution.tip.translation.vector;
    assert_eq!(second.contacts.len(), 1, "{:?}", second.contacts);
    let f = second.contacts[0].force;
    let (wx, wz) = exact.wall_force();
    let scale = p.hypot(pz);
    assert!(
        (f.x - wx).abs() < 5e-4 * scale && (f.z - wz).abs() < 5e-4 * scale,
        "wall force ({}, {}) vs ({wx}, {wz})",
        f.x,
        f.z
    );
    assert!((tip.x - (D - RADIUS)).abs() < 1e-5, "tip x {}", tip.x);
    // Coulomb's cone
    assert!(f.z.abs() <= mu * -f.x * (1.0 + 1e-9) + 1e-9, "{f:?}");
    match exact {
        Friction::Stick { .. } => {
            // it stays where it touched (the compliance ε lets it creep by ελ_t)
            assert!(
                (tip.z - z0).abs() < 2e-6,
                "a sticking tip moved: {} → {}",
                z0,
                tip.z
            );
            true
        }
        Friction::Slip { tip_z, .. } => {
            // the figure the README quotes (L = 1 m): `-- --nocapture` prints it
            println!(
                "slipped tip {:.1e}·L from the pinned elastica's slip point",
                (tip.z - tip_z).abs()
            );
            assert!(
                (tip.z - tip_z).abs() < 3e-4,
                "slipped to {} vs {tip_z}",
                tip.z
            );
            assert!(
                (f.z.abs() - mu * -f.x).abs() < 1e-6 * scale,
                "not at the cone's edge: {f:?}"
            );
            false
        }
    }
}

#[test]
fn a_tip_pushed_along_a_wall_sticks_within_the_cone_at_n_50() {
    assert!(check(5.0, 0.5, 0.5));
}

#[test]
fn a_tip_pushed_harder_slips_to_the_cones_edge_at_n_50() {
    assert!(!check(5.0, 2.0, 0.2));
    // pulled the other way, it slips the other way
    assert!(!check(5.0, -1.0, 0.1));
}

#[test]
fn zero_friction_is_the_frictionless_solve() {
    let ei = rod().bending_stiffness_y();
    let (p, pz) = (5.0 * ei, 1.0 * ei);
    let (_, with_zero) = two_stage(p, pz, 0.0, 50);
    let params = SolveParams::default();
    let env = Environment::frictionless(vec![wall_plane()], RADIUS);
    let cold = solve_with_obstacles(
        &cantilever(Vector3::new(p, 0.0, pz), 50),
        &env,
        &params,
        None,
    )
    .expect("frictionless");
    let (a, b) = (
        with_zero.solution.tip.translation.vector,
        cold.solution.tip.translation.vector,
    );
    assert!((a - b).norm() < 1e-9, "{a} vs {b}");
    let fa = with_zero.contacts[0].force;
    assert!((fa - cold.contacts[0].force).norm() < 1e-7 * p, "{fa}");
    assert!(
        fa.z.abs() < 1e-9 * p,
        "a frictionless wall pushes along its normal: {fa}"
    );
}

#[test]
fn statics_balances_with_the_friction_forces() {
    // base + tip + weight + Σ contact forces = 0, moments about the base point, with a
    // sticking and a slipping contact (the weight is zero for this rod)
    let ei = rod().bending_stiffness_y();
    for (pz, mu) in [(0.5, 0.5), (2.0, 0.2)] {
        let (p, pz) = (5.0 * ei, pz * ei);
        let (_, s) = two_stage(p, pz, mu, 50);
        assert!(
            s.contacts[0].force.z.abs() > 0.05 * p,
            "friction must carry load"
        );
        let tip_f = Vector3::new(p, 0.0, pz);
        let tip_x = s.solution.tip.translation.vector;
        let c = s.total_contact_wrench();
        let base = s.solution.base_wrench;
        let f = base.force + tip_f + c.force;
        let m = base.moment + tip_x.cross(&tip_f) + c.moment;
        assert!(f.norm() < 1e-9 * p, "forces {f}");
        assert!(m.norm() < 1e-9 * p, "moments {m}");
    }
}
