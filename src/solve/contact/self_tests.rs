//! The rod against itself: the geometry against brute force and its Jacobian against
//! central differences.

use nalgebra::{DVector, Vector3};

use super::pairs::{pair_rows, Spot};
use super::self_pairs::{candidates, closest, pair_of, self_pairs, separation};
use super::self_path::self_crossing;
use crate::math::Wrench;
use crate::rod::{ElementModel, Material, Rod, Section};
use crate::solve::setup::system_of;
use crate::solve::system::System;
use crate::solve::{LoadFrame, Problem, SolveParams, State, TipCondition};

fn system(n: usize) -> System {
    let rod = Rod {
        length: 1.0,
        section: Section::circle(0.01),
        material: Material::ALUMINIUM,
    };
    let tip = TipCondition::Load {
        wrench: Wrench::new(Vector3::zeros(), Vector3::zeros()),
        frame: LoadFrame::World,
    };
    system_of(
        &Problem::new(rod, ElementModel::ThinExtensible, n, tip),
        &SolveParams::default(),
    )
    .expect("system")
}

/// A helix of about 1.3 turns (bend 0.35 rad and twist `twist` per element: curvature κ =
/// 0.35/δ, torsion τ = twist/δ, pitch 2πτ/(κ² + τ²), 2.5 r at twist 0.0117), its second
/// turn beside its first; `wobble` bends it about its other axis too.
fn coil(sys: &System, twist: f64, wobble: f64) -> State {
    let mut state = sys.cold_start();
    let d = sys.model.dofs();
    for e in 0..sys.segments {
        state.q[e * d] = 0.35;
        state.q[e * d + 1] = wobble * (e as f64 * 0.9).sin();
        state.q[e * d + 2] = twist;
    }
    state
}

/// A coil that starts bent out of its turns' plane (0.3 rad per element about y on the first
/// three elements, then 0.4 about x and a twist of 0.04): its first turn's end crosses its
/// start at an angle, so that some pairs touch chord interior to chord interior.
fn lifted_coil(sys: &System) -> State {
    let mut x = sys.cold_start();
    let d = sys.model.dofs();
    for e in 0..sys.segments {
        x.q[e * d] = if e >= 3 { 0.4 } else { 0.0 };
        x.q[e * d + 1] = if e < 3 { 0.3 } else { 0.0 };
        x.q[e * d + 2] = if e < 3 { 0.0 } else { 0.04 };
    }
    x
}

/// A deterministic pseudo-random number in [−1, 1).
fn noise(k: u64) -> f64 {
    let mut x = k
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    x ^= x >> 33;
    x = x.wrapping_mul(0xff51afd7ed558ccd);
    x ^= x >> 33;
    (x >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

#[test]
fn closest_points_of_two_chords_are_the_brute_force_minimum() {
    // the distance at (s*, t*) against the least of |x_a(s) − x_b(t)| over a 401 × 401 grid:
    // the grid's least is above the true minimum by at most (|u| + |v|)·h/2 (h = 1/400, the
    // distance is (|u| + |v|)-Lipschitz in (s, t)) and never below it
    let mut k = 0;
    let mut point = || {
        k += 3;
        Vector3::new(noise(k), noise(k + 1), noise(k + 2))
    };
    for case in 0..200 {
        let (a0, a1, b0) = (point(), point(), point());
        // every tenth pair parallel, every tenth a point
        let b1 = match case % 10 {
            0 => b0 + (a1 - a0) * 0.7,
            1 => b0,
            _ => point(),
        };
        let (s, t) = closest(&a0, &a1, &b0, &b1);
        assert!((0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&t));
        let at = |s: f64, t: f64| (a0 + (a1 - a0) * s - b0 - (b1 - b0) * t).norm();
        let found = at(s, t);
        let h = 1.0 / 400.0;
        let mut grid = f64::INFINITY;
        for i in 0..=400 {
            for j in 0..=400 {
                grid = grid.min(at(i as f64 * h, j as f64 * h));
            }
        }
        let bound = ((a1 - a0).norm() + (b1 - b0).norm()) * h / 2.0;
        assert!(found <= grid + 1e-12, "case {case}: {found} > grid {grid}");
        assert!(
            found >= grid - bound - 1e-12,
            "case {case}: {found} ≪ grid {grid}"
        );
    }
}

#[test]
fn the_broad_phase_finds_every_overlapping_pair_of_a_brute_force_search() {
    // a random walk of 800 elements folded into a small box: many near pairs
    let n = 800;
    let mut nodes = vec![Vector3::zeros()];
    for e in 0..n {
        let k = 3 * e as u64 + 11;
        let step = Vector3::new(noise(k), noise(k + 1), noise(k + 2)).normalize() * 0.01;
        let next: Vector3<f64> = nodes[e] + step;
        nodes.push(next.map(|c| c.clamp(-0.1, 0.1)));
    }
    let (reach, least) = (0.012, 5);
    let found = candidates(&nodes, reach, least);
    let mut brute = Vec::new();
    for a in 0..n {
        for b in a + least..n {
            let (la, ha) = (nodes[a].inf(&nodes[a + 1]), nodes[a].sup(&nodes[a + 1]));
            let (lb, hb) = (nodes[b].inf(&nodes[b + 1]), nodes[b].sup(&nodes[b + 1]));
            if (0..3).all(|c| la[c] - reach <= hb[c] + reach && lb[c] - reach <= ha[c] + reach) {
                brute.push((a, b));
            }
        }
    }
    assert!(brute.len() > 1000, "{} pairs: too few to test", brute.len());
    assert_eq!(found, brute);
}

#[test]
fn the_separation_rule_excludes_only_neighbours_on_the_sharpest_bend() {
    // a half circle of radius R = 1.05 r (the sharpest bend of a tube of radius r, almost)
    // in m elements: pairs past the separation are ≥ 2R sin(s/2R) ≥ 2r apart (Schur's
    // comparison, s ≥ πr), while pairs inside it do come within 2r
    let r = 0.01;
    let big_r = 1.05 * r;
    let m = 60;
    let angle = std::f64::consts::PI;
    let nodes: Vec<Vector3<f64>> = (0..=m)
        .map(|i| {
            let phi = angle * i as f64 / m as f64;
            Vector3::new(big_r * phi.cos(), big_r * phi.sin(), 0.0)
        })
        .collect();
    let delta = (nodes[1] - nodes[0]).norm();
    let least = separation(r, delta);
    let distance = |a: usize, b: usize| {
        let (s, t) = closest(&nodes[a], &nodes[a + 1], &nodes[b], &nodes[b + 1]);
        (nodes[a] * (1.0 - s) + nodes[a + 1] * s - nodes[b] * (1.0 - t) - nodes[b + 1] * t).norm()
    };
    let mut inside = 0;
    for a in 0..m {
        for b in a + 2..m {
            let d = distance(a, b);
            if b >= a + least {
                // the chords cut the circle by R(1 − cos(Δφ/2)) ≈ Rδ²/8R² : 2e-4 r here
                assert!(d >= 2.0 * r * (1.0 - 1e-3), "({a}, {b}): {d} < 2r");
            } else if d < 2.0 * r {
                inside += 1;
            }
        }
    }
    assert!(inside > 0, "the rule excluded nothing that overlaps");
}

#[test]
fn a_self_pairs_gap_gradient_is_the_normal_through_its_relative_jacobian() {
    // ∂g/∂θ = nᵀ J_y, y = x_a − x_b (the closest points' own motion along their chords
    // drops out: envelope), against central differences of g with the pair's closest
    // points found again at every perturbation; step 1e-6, error O(h²g‴) + O(ε g/h) ≈ 1e-10
    let sys = system(24);
    let x = lifted_coil(&sys);
    let kin = sys.eval(&x, 1.0).kin;
    let r = 0.01;
    let pairs = self_pairs(&kin, r, 0, |_| false);
    assert!(pairs.len() >= 4, "{} self pairs", pairs.len());
    let dofs = sys.model.dofs();
    let h = 1e-6;
    let (mut interior, mut ends) = (0, 0);
    for p in &pairs {
        let Spot::Between {
            a: (a, s),
            b: (b, t),
        } = p.spot
        else {
            panic!("not a self pair");
        };
        assert!(b >= a + 2);
        let inner = |u: f64| u > 1e-9 && u < 1.0 - 1e-9;
        if inner(s) && inner(t) {
            interior += 1;
        } else {
            ends += 1;
        }
        let v = pair_rows(&kin, p, dofs, false);
        let grad = v.rows(0, 3).transpose() * p.proximity.normal;
        let mut worst: f64 = 0.0;
        for c in 0..x.q.len() {
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp.q[c] += h;
            xm.q[c] -= h;
            let gp = pair_of(&sys.eval(&xp, 1.0).kin, a, b, r, 0).gap;
            let gm = pair_of(&sys.eval(&xm, 1.0).kin, a, b, r, 0).gap;
            worst = worst.max(((gp - gm) / (2.0 * h) - grad[c]).abs());
        }
        assert!(worst < 1e-7, "pair ({a}, {b}): {worst:.2e}");
    }
    assert!(
        interior > 0 && ends > 0,
        "{interior} interior, {ends} end pairs"
    );
}

#[test]
fn the_forces_of_a_self_pair_are_equal_and_opposite_on_one_line() {
    let sys = system(24);
    let kin = sys.eval(&coil(&sys, 0.0117, 0.05), 1.0).kin;
    for p in self_pairs(&kin, 0.01, 0, |_| false) {
        let f = p.proximity.normal * 3.0;
        let forces = super::pairs::point_forces(&p, &f);
        let total: Vector3<f64> = forces.iter().map(|(_, _, f)| f).sum();
        let moment: Vector3<f64> = forces.iter().map(|(_, x, f)| x.cross(f)).sum();
        assert!(
            total.norm() < 1e-14 && moment.norm() < 1e-14,
            "{total} {moment}"
        );
    }
}

#[test]
fn a_move_that_carries_the_coil_through_itself_is_refused() {
    // the helix's handedness reversed: the straight move between the two passes its second
    // turn through its first (the pitch goes through zero); a small move does not
    let sys = system(24);
    let before = sys.eval(&coil(&sys, 0.0117, 0.0), 1.0).kin;
    let after = sys.eval(&coil(&sys, -0.0117, 0.0), 1.0).kin;
    let c = self_crossing(&before, &after, 0.01, 1.0).expect("a crossing");
    assert!(c.distance < 0.02, "{c:?}");
    let mut near = coil(&sys, 0.0117, 0.0);
    near.q += DVector::from_element(near.q.len(), 1e-4);
    assert!(self_crossing(&before, &sys.eval(&near, 1.0).kin, 0.01, 1.0).is_none());
    // both helices are apart (their turns 2.5 r apart, gap ≈ r/2)
    for kin in [&before, &after] {
        for p in self_pairs(kin, 0.01, 0, |_| false) {
            assert!(p.gap > 0.0, "{:?}: {}", p.spot, p.gap);
        }
    }
}

#[test]
fn the_newton_matrix_of_self_forces_matches_central_differences_of_the_residual() {
    // τ̃(θ) with the self pairs' forces λ fixed: ∂τ̃/∂θ = K(the forces as dead point loads at
    // their closest points) − λ(J_yᵀ H J_y − Σₖ wₖwₖᵀ/F_k) per pair (the closest points
    // sliding along their chords), as the step and the stability judgement take it.
    // Central differences with h = 1e-6: truncation h²|τ‴| ~ 1e-10, rounding ε|τ|/h ~ 1e-9
    // of the largest entry
    use super::eval::evaluate;
    use super::tests::tau_by_differences;
    use crate::contact::Environment;
    use crate::solve::tangent::Tangent;
    let sys = system(24);
    let env = Environment::frictionless(Vec::new(), 0.01).with_self_contact(true);
    let mut x = super::eval::ContactState::unloaded(lifted_coil(&sys));
    let probe = evaluate(&sys, &env, &x, 1.0);
    x = probe.state.clone();
    let (mut two, mut one) = (0, 0);
    for p in &probe.pairs {
        if let Spot::Between { a, b } = p.spot {
            if b.0 >= a.0 + 6 {
                x.normal_forces[p.slot] = 0.5;
                two += usize::from(p.second_slide.is_some());
                one += usize::from(p.sliding.is_some() && p.second_slide.is_none());
            }
        }
    }
    assert!(
        two > 0 && one > 0,
        "{two} pairs sliding on both chords, {one} on one"
    );
    let ce = evaluate(&sys, &env, &x, 1.0);
    let dofs = sys.model.dofs();
    let mut k = Tangent::new(&ce.ev.stiffness, &ce.ev.kin, &ce.ev.load_state).to_dense();
    for p in &ce.pairs {
        let lam = ce.state.normal_forces[p.slot];
        if lam == 0.0 {
            continue;
        }
        let v = pair_rows(&ce.ev.kin, p, dofs, false);
        let j = v.rows(0, 3);
        k -= j.transpose() * p.proximity.hessian * j * lam;
        if let Some(f) = p.sliding {
            k += v.row(3).transpose() * v.row(3) * (lam / f);
        }
        if let Some((_, f)) = p.second_slide {
            k += v.row(4).transpose() * v.row(4) * (lam / f);
        }
    }
    let (lagrangian, _) = super::stable::lagrangian_hessian(&sys, &ce).expect("frictionless");
    assert!((&lagrangian - &k).amax() <= 1e-12 * k.amax());
    let fd = tau_by_differences(&sys, &env, &ce.state);
    let err = (&fd - &k).amax() / k.amax();
    assert!(err < 1e-6, "relative error {err:.2e}");
}
