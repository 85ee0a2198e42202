//! Helices under a dead tip force and couple (issue 22): the proportional load path from the
//! straight rod folds, so continuation in λ alone stops at its first turning point;
//! pseudo-arclength continuation passes the folds, reports them, and lands on the helix of
//! the closed form.
//!
//! The closed form (Kirchhoff's helix, derived here from the reference crate's helix of a
//! pure couple): a rod clamped along e₃ whose tangent precesses about the unit axis k at the
//! rate w = 2πN/L, t(s) = exp(s w k̂) e₃, has the bending moment EI t × t′ = EI(ω − (t·ω)t)
//! (ω = w k) and, with the twist moment, an internal moment m(s) = EI ω + C t(s) for a
//! constant C. Then m′ = C ω × t, and the balance m′ + t × n = 0 holds with the constant
//! internal force n = C ω. So the tip loads P = C w k (a dead force along the axis,
//! α = PL²/EI = C w L²/EI) and M = m(L) = EI ω + C t(L) = EI ω + C e₃ (N whole turns bring
//! t(L) back to e₃) hold the rod in that helix, whose centreline is the pure couple's of
//! `rodchain_reference::helix::pure_couple` with the moment EI ω (the centreline depends on ω
//! alone): p(s) is that function at length s.

use std::f64::consts::PI;

use nalgebra::Vector3;
use rodchain::rod::ElementModel;
use rodchain::solve::{solve, Problem, Solution, SolveParams};

use super::common::{dead, paper_rod};

/// The dead tip force and couple (W = B components) of the N-turn helix whose axis is
/// tilted by ϑ from the clamp's axis (towards +x), at load parameter α = PL²/EI, and ω.
pub fn helix_load(
    ei: f64,
    l: f64,
    turns: f64,
    tilt: f64,
    alpha: f64,
) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let k = Vector3::new(tilt.sin(), 0.0, tilt.cos());
    let w = 2.0 * PI * turns / l;
    let c = alpha * ei / (l * l * w);
    (k * (c * w), k * (ei * w) + Vector3::z() * c, k * w)
}

/// The largest distance of the solution's centreline from the closed-form helix, and the
/// tip's, over L.
fn off_helix(s: &Solution, ei: f64, gj: f64, omega: Vector3<f64>) -> (f64, f64) {
    let n = s.shape.len() - 1;
    let l = s.chain.length;
    let errors: Vec<f64> = s
        .shape
        .iter()
        .enumerate()
        .skip(1)
        .map(|(i, p)| {
            let at = l * i as f64 / n as f64;
            let exact = super::reference::helix::pure_couple(at, ei, gj, omega * ei)
                .expect("helix")
                .position;
            (p.coords - exact).norm() / l
        })
        .collect();
    (errors.iter().copied().fold(0.0, f64::max), errors[n - 1])
}

/// Solves the helix problem from the straight rod at n elements (thin model).
pub fn helix(
    n: usize,
    turns: f64,
    tilt_degrees: f64,
    alpha: f64,
) -> Result<(Solution, (f64, f64)), String> {
    let rod = paper_rod(1.0, 0.0);
    let (ei, gj) = (rod.bending_stiffness_y(), rod.torsional_stiffness());
    let (force, couple, omega) = helix_load(ei, 1.0, turns, tilt_degrees.to_radians(), alpha);
    let problem = Problem::new(rod, ElementModel::Thin, n, dead(force, couple));
    let s = solve(&problem, &SolveParams::default(), None)
        .map_err(|e| format!("{turns} turns, {tilt_degrees}°, α = {alpha}, n = {n}: {e}"))?;
    let error = off_helix(&s, ei, gj, omega);
    Ok((s, error))
}

/// The 2- and 3-turn helices tilted 30° and 60° at α = 30–70, from the straight rod within
/// the default budget of 400 iterations (98 to 274 taken; thin, n = 50): the tip within
/// 1e-3·L of the closed form (measured 2.9e-4 to 9.0e-4), but for the 3-turn helix tilted 60° at
/// α = 40–60, whose chain of 50 elements is 1.2e-3 to 1.3e-3·L off, second order (3.0e-4
/// to 3.4e-4 at n = 100): there within 1.5e-3 at n = 50 and 4e-4 at n = 100. The whole
/// centreline is within 2e-3·L at n = 50 and 5e-4·L at n = 100 (the largest distance is
/// mid-rod, up to 1.9e-3 and 4.7e-4). Where continuation in λ alone stops, the path's
/// turning points are reported: an even number (the path leaves λ = 0 and reaches λ = 1
/// rising), each inside (0, 1), and a pair wherever one is (λ's maximum, then its minimum).
/// The 2-turn helix tilted 60° is the path's first arrival up to α = 40; at α = 50–70 it is
/// the second (`helix_arrivals.rs`). With `tolerance` 1e-3 the 3-turn helix tilted 60° at
/// α = 40–60 is within 1e-4·L (`helix_arrivals.rs`).
///
/// Prints the table of `docs/hard-cases.md` ("Helices past folds of the load path").
#[test]
fn helices_under_a_force_and_a_couple_are_reached_past_the_folds_of_the_load_path() {
    println!("| turns | tilt | α | iterations | continuation steps | turning points (λ) | tip error / L, n = 50 | centreline, n = 50 | tip, n = 100 | centreline, n = 100 |");
    println!("|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|");
    for (turns, tilt, alphas) in [
        (2.0, 30.0, &[30.0, 40.0, 50.0, 60.0, 70.0][..]),
        (2.0, 60.0, &[30.0, 40.0][..]),
        (3.0, 30.0, &[30.0, 40.0, 50.0, 60.0, 70.0][..]),
        (3.0, 60.0, &[30.0, 40.0, 50.0, 60.0, 70.0][..]),
    ] {
        for &alpha in alphas {
            let what = format!("{turns} turns, {tilt}°, α = {alpha}");
            let (s, (shape, tip)) = helix(50, turns, tilt, alpha).unwrap_or_else(|e| panic!("{e}"));
            let (_, (shape_100, tip_100)) =
                helix(100, turns, tilt, alpha).unwrap_or_else(|e| panic!("{e}"));
            let turning = &s.report.turning_points;
            println!(
                "| {turns} | {tilt}° | {alpha} | {} | {} | {} | {tip:.1e} | {shape:.1e} | {tip_100:.1e} | {shape_100:.1e} |",
                s.report.iterations,
                s.report.continuation_steps,
                turning
                    .iter()
                    .map(|l| format!("{l:.3}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
            let coarse = turns == 3.0 && tilt == 60.0 && (40.0..=60.0).contains(&alpha);
            let bound = if coarse { 1.5e-3 } else { 1e-3 };
            assert!(
                tip < bound,
                "{what}: the tip {tip:e}·L off the helix at n = 50"
            );
            assert!(
                tip_100 < 4e-4,
                "{what}: the tip {tip_100:e}·L off at n = 100"
            );
            assert!(
                shape < 2e-3 && shape_100 < 5e-4,
                "{what}: the centreline {shape:e}, {shape_100:e}·L off"
            );
            assert!(
                turning.len() % 2 == 0
                    && turning.iter().all(|l| *l > 0.0 && *l < 1.0)
                    && turning.chunks(2).all(|pair| pair[0] >= pair[1]),
                "{what}: turning points {turning:?}"
            );
        }
    }
}

/// The 2-turn helix tilted 30° at α = 50: continuation in λ stops at the first fold
/// (λ ≈ 0.72), so the solve went by arclength, and the fold pair is reported, a maximum of
/// λ then a minimum.
#[test]
fn the_fold_pair_of_a_two_turn_helix_is_reported() {
    let (s, (_, error)) = helix(50, 2.0, 30.0, 50.0).expect("solves");
    assert!(error < 1e-3, "{error:e}");
    let turning = &s.report.turning_points;
    assert_eq!(turning.len(), 2, "{turning:?}");
    assert!(turning[0] > turning[1], "a maximum of λ first: {turning:?}");
}
