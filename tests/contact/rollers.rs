//! Local compliance (issue 19, item 4): a heavy rod on 50 equally spaced rigid rollers.
//! Each roller's reaction against the continuous beam on rigid supports, in closed form by
//! the three-moment equation (Clapeyron); with the contact compliance scaled by the whole
//! rod (ε = 10⁻⁶/κ, κ = 3EI/L³) the rollers were 16× softer than one span of rod and the
//! reactions smeared over neighbouring rollers.
//!
//! **The reference.** The rod (EI, weight w per length) is clamped at s = 0 and rests on
//! supports at s_i = i·a, i = 1..N, a = L/N, the last at its free tip. With M_i the bending
//! moment over support i (sagging positive), the three-moment equation for equal spans under
//! a uniform load (Clapeyron; Timoshenko, *Strength of Materials* I, §52):
//!
//! ```text
//! M_{i−1} + 4 M_i + M_{i+1} = −w a²/2              (i = 1..N−1)
//! 2 M_0 + M_1 = −w a²/4                            (the clamp: an imaginary span of length 0)
//! M_N = 0                                          (the tip is free to turn)
//! ```
//!
//! Its solution is M_i = −w a²/12 + A ρ^i + B ρ^(N−i), ρ = √3 − 2 (the root of
//! ρ² + 4ρ + 1 = 0 inside the unit circle; −w a²/12 the particular solution 6M = −w a²/2),
//! A and B from the two end conditions:
//!
//! ```text
//! A ρ^N + B = w a²/12,      A (2 + ρ) + B ρ^(N−1) (1 + 2ρ) = 0.
//! ```
//!
//! Each span is simply supported plus its end moments, so the reaction of support i is its
//! two half-spans' load plus the jumps of the shear the moments add:
//!
//! ```text
//! R_i = w a + (M_{i−1} − 2 M_i + M_{i+1})/a        (i = 1..N−1)
//! R_N = w a/2 + (M_{N−1} − M_N)/a
//! ```
//!
//! (A clamp at a support is a plane of symmetry, so the supports near it carry w a; the free
//! end's neighbours carry 1.0096, 0.964, 1.134 and 0.394 w a.) The rod's deflections here are
//! ~1e-10 m, so beam theory is the rod's small-deflection limit to far below the 1e-2 asked.
//!
//! **What limits it at n.** The chain lumps each element's weight at its centre and bends at
//! its joints (the mid-point rule on ∫M/EI): each span of a = 2ℓ (n = 100) carries two point
//! loads at a/4 and 3a/4 instead of the uniform one, which changes the moments near the free
//! end by O((ℓ/a)²) of w a².

use nalgebra::Vector3;
use rodchain::contact::{Environment, Obstacle};
use rodchain::math::Wrench;
use rodchain::rod::ElementModel;
use rodchain::solve::{
    solve_with_obstacles, ContactSolution, LoadFrame, Problem, SolveParams, TipCondition,
};

use super::support::{rod, RADIUS};

/// Rollers: N of them, at s = i L/N, i = 1..N.
const N: usize = 50;
/// The rollers' radius [m].
const R: f64 = 0.01;

/// The reactions R_1..R_N of the continuous beam (clamped at 0, supports at i·a, the last
/// at the free tip) under w per length, by the three-moment equation (module docs).
fn three_moment_reactions(w: f64, length: f64, supports: usize) -> Vec<f64> {
    let a = length / supports as f64;
    let n = supports as i32;
    let rho = 3f64.sqrt() - 2.0;
    let p = -w * a * a / 12.0;
    // [ρ^N, 1; 2 + ρ, ρ^(N−1)(1 + 2ρ)] (A, B) = (−p, 0)
    let (m11, m12, m21, m22) = (
        rho.powi(n),
        1.0,
        2.0 + rho,
        rho.powi(n - 1) * (1.0 + 2.0 * rho),
    );
    let det = m11 * m22 - m12 * m21;
    let (big_a, big_b) = (-p * m22 / det, p * m21 / det);
    let moment: Vec<f64> = (0..=n)
        .map(|i| p + big_a * rho.powi(i) + big_b * rho.powi(n - i))
        .collect();
    let s = supports;
    let mut out: Vec<f64> = (1..s)
        .map(|i| w * a + (moment[i - 1] - 2.0 * moment[i] + moment[i + 1]) / a)
        .collect();
    out.push(w * a / 2.0 + (moment[s - 1] - moment[s]) / a);
    out
}

/// The test rod with aluminium's density, and its weight per length w [N/m] under g = 9.81.
fn heavy_rod() -> (rodchain::rod::Rod, f64) {
    let mut r = rod();
    r.material.density = 2700.0;
    let w = r.material.density * r.section.area * 9.81;
    (r, w)
}

/// The rod along +z clamped at the origin, its weight along +x, on N rollers (capsules
/// along y touching the straight rod's tube at s_i = i L/N), n planar elements.
fn on_rollers(n: usize) -> (ContactSolution, f64) {
    let (r, w) = heavy_rod();
    let g = 9.81;
    let tip = TipCondition::Load {
        wrench: Wrench::new(Vector3::zeros(), Vector3::zeros()),
        frame: LoadFrame::World,
    };
    let mut problem = Problem::new(r, ElementModel::Planar, n, tip);
    problem.gravity = Vector3::new(g, 0.0, 0.0);
    let rollers = (1..=N)
        .map(|i| {
            let z = i as f64 / N as f64;
            Obstacle::Capsule {
                a: Vector3::new(RADIUS + R, -0.05, z),
                b: Vector3::new(RADIUS + R, 0.05, z),
                radius: R,
            }
        })
        .collect();
    let env = Environment::frictionless(rollers, RADIUS);
    let s = solve_with_obstacles(&problem, &env, &SolveParams::default(), None)
        .unwrap_or_else(|e| panic!("the contact solve failed at n = {n}: {e}"));
    (s, w)
}

/// The reactions R_1..R_N of the chain of n elements itself on rigid supports at the
/// nodes s_i = i L/N, by the flexibility method of linear beam theory: each element bends
/// at its joint at its centre c_j = (j + ½)ℓ by θ_j = M(c_j) ℓ/EI and carries its weight wℓ
/// there (the lumping of `solve::loads`), so a load set's deflection at x is
/// y(x) = Σ_{c_j < x} θ_j (x − c_j) with M(c) = Σ_{s > c} F (s − c), and the reactions make
/// every support's deflection zero: G R = y_w, G_ik the deflection at s_i under a unit force
/// at s_k. What the contact rows with ε → 0 give at this n, to the beam's small deflection:
/// the contact's own error, apart from the discretisation's.
fn chain_on_rigid_supports(w: f64, ei: f64, n: usize, supports: usize) -> Vec<f64> {
    let l = 1.0 / n as f64;
    let centre = |j: usize| (j as f64 + 0.5) * l;
    let at = |i: usize| i as f64 / supports as f64;
    // the deflection at x of the point forces (s, F)
    let deflection = |x: f64, loads: &[(f64, f64)]| -> f64 {
        (0..n)
            .map(centre)
            .take_while(|&c| c < x)
            .map(|c| {
                let m: f64 = loads
                    .iter()
                    .filter(|(s, _)| *s > c)
                    .map(|(s, f)| f * (s - c))
                    .sum();
                m * l / ei * (x - c)
            })
            .sum()
    };
    let weights: Vec<(f64, f64)> = (0..n).map(|j| (centre(j), w * l)).collect();
    let g = nalgebra::DMatrix::from_fn(supports, supports, |i, k| {
        deflection(at(i + 1), &[(at(k + 1), 1.0)])
    });
    let y = nalgebra::DVector::from_fn(supports, |i, _| deflection(at(i + 1), &weights));
    let r = g.lu().solve(&y).expect("the supports hold the chain");
    r.iter().copied().collect()
}

/// Each roller's found reaction (the sum of its contacts' forces, along −x) against the
/// three-moment equation's and against the chain's own on rigid supports: the largest
/// relative error of each and where, the found reactions, and the balance of the weight.
struct Measured {
    beam: (f64, usize),
    chain: (f64, usize),
    found: Vec<f64>,
    balance: f64,
}

fn worst(found: &[f64], exact: &[f64]) -> (f64, usize) {
    found
        .iter()
        .zip(exact)
        .map(|(f, e)| (f / e - 1.0).abs())
        .enumerate()
        .fold(
            (0.0, 0),
            |(b, k), (i, e)| if e > b { (e, i + 1) } else { (b, k) },
        )
}

fn measured(n: usize) -> Measured {
    let (s, w) = on_rollers(n);
    let mut found = vec![0.0; N];
    for c in &s.contacts {
        found[c.obstacle] -= c.force.x;
    }
    let beam = three_moment_reactions(w, 1.0, N);
    let chain = chain_on_rigid_supports(w, rod().bending_stiffness_y(), n, N);
    // statics: base + weight + Σ contacts = 0 along x (the weight w L = w, L = 1 m)
    let balance = (s.solution.base_wrench.force.x + w - found.iter().sum::<f64>()).abs() / w;
    Measured {
        beam: worst(&found, &beam),
        chain: worst(&found, &chain),
        found,
        balance,
    }
}

/// Richardson's extrapolation of the reactions at n and 2n (errors O(ℓ²)) against the
/// three-moment equation: the largest relative error and where.
fn extrapolated(n: usize) -> (f64, usize) {
    let (a, b) = (measured(n), measured(2 * n));
    let (_, w) = heavy_rod();
    let r: Vec<f64> = a
        .found
        .iter()
        .zip(&b.found)
        .map(|(x, y)| (4.0 * y - x) / 3.0)
        .collect();
    worst(&r, &three_moment_reactions(w, 1.0, N))
}

#[test]
fn the_closed_form_is_the_three_moment_equations_solution() {
    // the recurrence's residual, and the propped cantilever (N = 1: R = 3wL/8) and the
    // reactions' sum with the clamp's (w a/2 − (M_1 − M_0)/a = w a/2 + 0 by symmetry)
    let r1 = three_moment_reactions(1.0, 1.0, 1);
    assert!((r1[0] - 0.375).abs() < 1e-15, "{r1:?}");
    let r = three_moment_reactions(1.0, 1.0, N);
    let a = 1.0 / N as f64;
    let total: f64 = r.iter().sum::<f64>() + a / 2.0;
    assert!((total - 1.0).abs() < 1e-12, "{total}");
    assert!((r[0] / a - 1.0).abs() < 1e-12 && (r[N - 1] / a - 0.394_337_567).abs() < 1e-8);
}

#[test]
fn fifty_rollers_carry_the_rigid_support_reactions() {
    // the contact's own error: against the chain on rigid supports (ε → 0) at the same n,
    // measured 5.7e-7 at n = 100 (ε = 10⁻⁶/κ_e leaves a gap of 1e-6 of one element's
    // deflection under the force); the compliance scaled by the whole rod was 27 % off
    let m = measured(100);
    assert!(
        m.chain.0 < 1e-4,
        "roller {} off the rigid-support chain by {:.2e}",
        m.chain.1,
        m.chain.0
    );
    assert!(m.balance < 1e-9, "the weight is carried to {:e}", m.balance);
    // against the continuous beam: the lumping of the weight and the joints' mid-point
    // bending are O(ℓ²) (measured 15.5 %, 3.7 % at n = 100, 200 at the tip's roller, the
    // chain's own rigid-support answer to 1e-6), so Richardson's extrapolation of n = 100
    // and 200 is the beam's to O(ℓ⁴): measured 2.5e-3, asserted within 1 % (n = 400 alone: 9.2e-3)
    let (e, at) = extrapolated(100);
    assert!(
        e < 1e-2,
        "roller {at} off the three-moment equation by {e:.2e}"
    );
}

/// The rows of docs/contact.md's table.
pub(crate) fn rows() {
    for n in [100, 200] {
        let m = measured(n);
        println!(
            "| heavy rod on {N} equally spaced rollers (R = 1 cm), clamped, tip on the last | its weight | {n} | the chain on rigid supports (flexibility method); the three-moment equation | every roller carrying | each reaction {:.1e} off the rigid chain's (roller {}); {:.1e} off the continuous beam's (roller {}: the chain's O(ℓ²)) |",
            m.chain.0, m.chain.1, m.beam.0, m.beam.1
        );
    }
    let (e, at) = extrapolated(100);
    println!(
        "| the same, Richardson of n = 100 and 200 | its weight | 100, 200 | three-moment equation (rigid supports) | every roller carrying | each reaction {e:.1e} off the continuous beam's (roller {at}) |"
    );
}

/// The errors at n = 100, 200 and 400 printed (`cargo test --test contact rollers_print --
/// --ignored --nocapture`).
#[test]
#[ignore]
fn rollers_print() {
    for n in [100, 200, 400] {
        let m = measured(n);
        println!(
            "n = {n}: against the chain on rigid supports {:.3e} (roller {}), the beam {:.3e} (roller {}), balance {:.1e}",
            m.chain.0, m.chain.1, m.beam.0, m.beam.1, m.balance
        );
    }
    println!("Richardson 100/200: {:?}", extrapolated(100));
}
