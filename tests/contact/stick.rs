//! Friction that sticks on the cold path (issue 19, item 3): a cantilever's tip pushed
//! into the wall x = d at an angle, the load (P, 0, P_z) applied proportionally from the
//! straight rod with friction μ, no warm start. The tip first touches the wall at the load
//! fraction λ* where the free elastica's tip reaches it, at z* (the elastica under λ*·P,
//! `rodchain_reference::elastica`, and Brent's method on λ). From there Coulomb's law holds
//! it at z*: the reference is the clamped–pinned elastica with its tip at (d, z*)
//! (`rodchain_reference::contact::wall::with_friction`), which sticks while the wall's
//! tangential force stays within μ times its normal force all along λ ∈ (λ*, 1], else
//! slips along the wall to where friction is at its limit (then |f_t| = μ f_n).

use nalgebra::Vector3;
use rodchain::contact::{Environment, Obstacle};
use rodchain::solve::{solve_with_obstacles, SolveParams, Stability};
use rodchain_reference::brent;
use rodchain_reference::contact::wall::{self, Friction};
use rodchain_reference::elastica::cantilever_tip_force;

use super::support::{cantilever, rod, RADIUS};

const D: f64 = 0.3;

/// λ* and z*: where the proportionally loaded free tip first reaches the wall.
fn first_touch(ei: f64, p: f64, pz: f64) -> (f64, f64) {
    let wall_x = D - RADIUS;
    let x_of = |l: f64| {
        cantilever_tip_force(1.0, ei, l * p, l * pz)
            .map(|t| t.position.x - wall_x)
            .unwrap_or(f64::NAN)
    };
    let l = brent(x_of, 1e-6, 1.0, 1e-15, "first touch").expect("the tip reaches the wall");
    let tip = cantilever_tip_force(1.0, ei, l * p, l * pz).expect("elastica");
    (l, tip.position.z)
}

/// The reference's verdict with the tip pinned at z* under λ·(P, P_z), and the largest
/// |T|/N over λ ∈ (λ*, 1] (sampled): a stick verdict needs it within μ all along the path.
fn pinned_path(ei: f64, p: f64, pz: f64, mu: f64) -> (Friction, f64) {
    let (l_star, z_star) = first_touch(ei, p, pz);
    let mut worst = 0.0_f64;
    for k in 1..=20 {
        let l = l_star + (1.0 - l_star) * f64::from(k) / 20.0;
        let (w, _) = wall::held_at(1.0, ei, (l * p, l * pz), (D - RADIUS, z_star)).expect("held");
        worst = worst.max(w.1.abs() / -w.0);
    }
    let verdict = wall::with_friction(1.0, ei, (p, pz), D - RADIUS, z_star, mu).expect("reference");
    (verdict, worst)
}

/// The cold solve at n elements against the reference; returns whether it stuck.
fn check(p_alpha: f64, pz_alpha: f64, mu: f64, n: usize) -> bool {
    let ei = rod().bending_stiffness_y();
    let (p, pz) = (p_alpha * ei, pz_alpha * ei);
    let env = Environment::frictionless(
        vec![Obstacle::Plane {
            point: Vector3::new(D, 0.0, 0.0),
            normal: -Vector3::x(),
        }],
        RADIUS,
    )
    .with_friction(mu);
    let got = solve_with_obstacles(
        &cantilever(Vector3::new(p, 0.0, pz), n),
        &env,
        &SolveParams::default(),
        None,
    )
    .unwrap_or_else(|e| panic!("the cold solve failed: {e}"));
    let (exact, worst) = pinned_path(ei, p, pz, mu);
    let (_, z_star) = first_touch(ei, p, pz);
    assert_eq!(got.contacts.len(), 1, "{:?}", got.contacts);
    let f = got.contacts[0].force;
    let tip = got.solution.tip.translation.vector;
    let (wx, wz) = exact.wall_force();
    let scale = p.hypot(pz);
    // the row of docs/contact.md's table (tests/contact/table.rs)
    println!(
        "| tip pushed into a wall, cold, μ = {mu} | P = ({p_alpha}, {pz_alpha}) EI/L² | {n} | pinned elastica at the first touch ({}) | {} | wall force {:.1e}·‖P‖, tip z {:.1e}·L |",
        if matches!(exact, Friction::Stick { .. }) { "sticks: ‖T‖/N = " } else { "slips: ‖T‖/N > μ: " }.to_string() + &format!("{worst:.2}"),
        if matches!(exact, Friction::Stick { .. }) { "stick" } else { "slip, at the cone's edge" },
        (f.x - wx).hypot(f.z - wz) / scale,
        (tip.z - match exact { Friction::Stick { .. } => z_star, Friction::Slip { tip_z, .. } => tip_z }).abs(),
    );
    // the tip's place is the discretisation's, O(1/n²): 1.1e-5 L at n = 50, 2.4e-6 L at
    // n = 100 (1e-4 L leaves an order of magnitude). The sticking wall force's error is the
    // contact compliance's, not n's: the tip goes ε λ_n = 1e-6 λ_n/κ ≈ 1.3e-6 m into the
    // wall and the pinned rod's chord is stiff (≈ 5e4 N/m here), 3.8e-4·|P| at n = 50 and
    // 100 alike; 5e-4·|P| is that bound, as for the warm-started stick of friction.rs
    assert!(
        (f.x - wx).abs() < 5e-4 * scale && (f.z - wz).abs() < 5e-4 * scale,
        "wall force ({}, {}) vs ({wx}, {wz}) N",
        f.x,
        f.z
    );
    assert!((tip.x - (D - RADIUS)).abs() < 1e-5, "tip x {}", tip.x);
    assert!(
        f.z.abs() <= mu * -f.x * (1.0 + 1e-9) + 1e-9,
        "outside the cone: {f:?}"
    );
    match exact {
        Friction::Stick { .. } => {
            // pinned by friction (its three rows held, docs/contact.md §2b): the clamped–pinned
            // elastica under a force mostly across it, far below the clamped–pinned Euler
            // load 20.19 EI/L² along its chord, is stable
            assert!(
                matches!(got.solution.report.stability, Stability::Stable { .. }),
                "{:?}",
                got.solution.report.stability
            );
            assert!(
                worst <= mu,
                "the pinned path leaves the cone ({worst} > {mu}): not a stick case"
            );
            assert!(
                (tip.z - z_star).abs() < 1e-4,
                "a sticking tip at z = {} vs its touch {z_star}",
                tip.z
            );
            true
        }
        Friction::Slip { tip_z, .. } => {
            // slipping friction is not conservative: no verdict
            assert!(
                matches!(got.solution.report.stability, Stability::NotAssessed(_)),
                "{:?}",
                got.solution.report.stability
            );
            assert!(
                (tip.z - tip_z).abs() < 1e-4,
                "slipped to z = {} vs {tip_z}",
                tip.z
            );
            assert!(
                (f.z.abs() - mu * -f.x).abs() < 1e-6 * scale,
                "a slipping tip not at the cone's edge: {f:?}"
            );
            false
        }
    }
}

#[test]
fn a_tip_pushed_into_a_wall_inside_the_cone_sticks_where_it_touched() {
    assert!(check(5.0, 1.0, 0.5, 50));
    assert!(check(5.0, -1.0, 1.0, 50));
}

#[test]
fn a_tip_pushed_into_a_wall_outside_the_cone_slips_to_its_edge() {
    assert!(!check(5.0, 1.0, 0.1, 50));
}

/// The rows of docs/contact.md's table: μ = 0.1 … 1 at n = 100.
pub(crate) fn rows() {
    for (pz, mu) in [(1.0, 0.1), (1.0, 0.3), (-1.0, 1.0), (2.0, 1.0)] {
        check(5.0, pz, mu, 100);
    }
}
