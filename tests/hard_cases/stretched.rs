//! Stretched S-bends: a rod clamped at its base and at a tip pose offset sideways by d and
//! stretched, with the base's orientation (parallel clamps), is a tensioned beam whose
//! bending is a boundary layer of width √(EI/T) at each end. Solved from the straight rod
//! over d/L from 0.01 to 0.3 and strains (of the linear estimate) up to 0.9 %, each within a bounded number of
//! iterations, against the Reissner shooting of the `rodchain-reference` crate (extensible,
//! continuous) and, for small slopes, the linear tensioned beam between clamped ends.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3, Vector6};
use rodchain::rod::ElementModel;
use rodchain::solve::{solve, Problem, SolveParams, Stability, TipCondition};

use super::common::paper_rod;
use super::reference::kirchhoff::{self, RodState, ShootOptions};

/// The linear tensioned beam between clamped ends a chord apart along z and d aside, under
/// tension T (k² = T/EI, h = kL/2, ξ from the middle): w′(ξ) = c·k·(cosh kξ − cosh h) with
/// c = d / (2(sinh h − h cosh h)), lateral end force F = T·k·d / (kL − 2 tanh h).
struct TensionedBeam {
    k: f64,
    c: f64,
    half: f64,
}

impl TensionedBeam {
    fn new(length: f64, ei: f64, tension: f64, d: f64) -> Self {
        let k = (tension / ei).sqrt();
        let h = 0.5 * k * length;
        Self {
            k,
            c: d / (2.0 * (h.sinh() - h * h.cosh())),
            half: 0.5 * length,
        }
    }

    fn slope(&self, xi: f64) -> f64 {
        self.c * self.k * ((self.k * xi).cosh() - (self.k * self.half).cosh())
    }

    /// ∫ (√(1 + w′²) − 1) dξ over the chord (Simpson): the length the S adds to its chord.
    fn excess_length(&self) -> f64 {
        let n = 4000;
        let h = 2.0 * self.half / n as f64;
        let f = |i: usize| {
            let w = self.slope(-self.half + h * i as f64);
            (1.0 + w * w).sqrt() - 1.0
        };
        let inner: f64 = (1..n)
            .map(|i| if i % 2 == 1 { 4.0 * f(i) } else { 2.0 * f(i) })
            .sum();
        (f(0) + inner + f(n)) * h / 3.0
    }
}

/// F = T·k·d / (kL − 2 tanh(kL/2)), the lateral force of the linear tensioned beam.
fn lateral_force(length: f64, ei: f64, tension: f64, d: f64) -> f64 {
    let k = (tension / ei).sqrt();
    let kl = k * length;
    tension * d * k / (kl - 2.0 * (0.5 * kl).tanh())
}

/// The chord z_t for which the tensioned beam of tension EA·e, offset d, has the arc length
/// L(1 + e): z_t = L(1 + e) − excess (the target of strain ≈ e).
fn chord_for_strain(length: f64, ei: f64, ea: f64, d: f64, strain: f64) -> f64 {
    let beam = TensionedBeam::new(length, ei, ea * strain, d);
    length * (1.0 + strain) - beam.excess_length()
}

/// The continuous extensible rod clamped at the base and at (d, 0, z_t) with R = I, by
/// multiple shooting from the straight rod (λ moves the tip from (0, 0, L) to the target).
fn shooting(
    length: f64,
    ei: f64,
    gj: f64,
    ea: f64,
    d: f64,
    z: f64,
) -> kirchhoff::KirchhoffSolution {
    let rod = kirchhoff::Rod::isotropic(length, ei, gj)
        .and_then(|r| r.with_strains(ea, f64::INFINITY, f64::INFINITY))
        .expect("rod");
    let residual = move |lambda: f64, end: &RodState| {
        let rv = super::reference::rotation_vector(&end.rotation);
        Vector6::new(
            (end.position.x - lambda * d) / length,
            end.position.y / length,
            (end.position.z - (length + lambda * (z - length))) / length,
            rv.x,
            rv.y,
            rv.z,
        )
    };
    // linear guess per unit λ: the tensioned beam's end forces, m(0) = ½ p × n
    let tension = ea * ((d * d + z * z).sqrt() / length - 1.0).max(1e-4);
    let f = lateral_force(length, ei, tension, d);
    let n0 = Vector3::new(f, 0.0, tension);
    let m0 = 0.5 * Vector3::new(d, 0.0, z).cross(&n0);
    kirchhoff::shoot(
        &rod,
        &Vector3::zeros(),
        (n0, m0),
        &residual,
        &ShootOptions::default(),
    )
    .unwrap_or_else(|e| panic!("shooting d = {d}, z = {z}: {e}"))
}

/// The sweep: every S-bend converges cold, stable, within 60 iterations; its tip force and
/// moment match the shooting of the continuous rod; for d/L ≤ 0.03 its lateral force
/// matches the linear tensioned beam at its own tension.
#[test]
fn stretched_s_bends_converge_cold_against_the_tensioned_beam_and_the_shooting() {
    let n = 100;
    let rod = paper_rod(0.3, 0.0);
    let (l, ei, gj, ea) = (
        rod.length,
        rod.bending_stiffness_y(),
        rod.torsional_stiffness(),
        rod.axial_stiffness(),
    );
    let mut rows = Vec::new();
    for offset in [0.01, 0.03, 0.1, 0.3] {
        // at d/L = 0.3 the slopes lengthen the S far beyond the linear estimate (0.1 % asks
        // 410 N, not 176): 0.9 % there asks more than the 1 % strain a target may
        // (SolveParams::max_axial_strain), and the reference's load continuation does not
        // reach 0.6 %
        let strains: &[f64] = if offset < 0.2 {
            &[0.001, 0.003, 0.009]
        } else {
            &[0.001, 0.003]
        };
        for &strain in strains {
            let d = offset * l;
            let z = chord_for_strain(l, ei, ea, d, strain);
            let tip = TipCondition::Pose(Isometry3::from_parts(
                Translation3::new(d, 0.0, z),
                UnitQuaternion::identity(),
            ));
            let problem = Problem::new(rod, ElementModel::ThinExtensible, n, tip);
            let s = solve(&problem, &SolveParams::default(), None)
                .unwrap_or_else(|e| panic!("d/L = {offset}, strain {strain}: {e}"));
            let reference = shooting(l, ei, gj, ea, d, z);
            let (f, m) = (s.tip_wrench.force, s.tip_wrench.moment);
            let (rf, rm) = (reference.tip_force, reference.tip_moment);
            let force_error = (f - rf).norm() / rf.norm();
            let lateral_error = (f.x - rf.x).abs() / rf.x.abs();
            let moment_error = (m.y - rm.y).abs() / rm.y.abs();
            let linear = lateral_force(l, ei, f.z, d);
            let linear_error = (f.x.abs() - linear).abs() / linear;
            println!(
                "d/L {offset:5} strain {strain:5}: {:3} iterations, T = {:7.1} N (shooting {:7.1}), F_x = {:7.3} N (shooting {:7.3}, linear {:7.3}), M_y {:8.4} (shooting {:8.4}); errors: force {force_error:.1e}, lateral {lateral_error:.1e}, moment {moment_error:.1e}, linear {linear_error:.1e}",
                s.report.iterations, f.z, rf.z, f.x, rf.x, linear, m.y, rm.y
            );
            rows.push((offset, strain, s.report.iterations));
            assert!(
                matches!(s.report.stability, Stability::Stable { .. }),
                "d/L = {offset}, strain {strain}: {:?}",
                s.report.stability
            );
            assert!(
                s.report.iterations <= 60,
                "d/L = {offset}, strain {strain}: {} iterations",
                s.report.iterations
            );
            assert!(
                force_error < 2e-2 && lateral_error < 2e-2 && moment_error < 6e-2,
                "d/L = {offset}, strain {strain}: force {f:?} against {rf:?}, moment {m:?} against {rm:?}"
            );
            if offset <= 0.03 {
                assert!(
                    linear_error < 2e-2,
                    "d/L = {offset}, strain {strain}: lateral force {} N, the linear tensioned beam's {linear} N",
                    f.x
                );
            }
        }
    }
    println!("{rows:?}");
}

/// The carriages' clamps as a `rodchain solve` problem (the pose the scene's step target
/// reached: 0.3 m apart along the axis, 24.6 mm aside, parallel), from the straight rod with
/// and without the rod's weight: before `solve::stretch` the weightless one diverged after
/// 400 iterations and the heavy one took 256; now each takes at most 40. Checked against
/// the linear tensioned beam at the solution's own tension (small slopes: 2 %).
#[test]
fn the_carriages_clamps_solve_cold_in_a_bounded_number_of_iterations() {
    let rod = paper_rod(0.3, 1900.0);
    let d = 0.024_604_427;
    let tip = TipCondition::Pose(Isometry3::from_parts(
        Translation3::new(d, 0.0, 0.3),
        UnitQuaternion::identity(),
    ));
    let ei = rod.bending_stiffness_y();
    for gravity in [Vector3::zeros(), Vector3::new(0.0, 0.0, -9.81)] {
        let mut problem = Problem::new(rod, ElementModel::ThinExtensible, 50, tip);
        problem.gravity = gravity;
        let s = solve(&problem, &SolveParams::default(), None)
            .unwrap_or_else(|e| panic!("gravity {gravity:?}: {e}"));
        let (lateral, tension) = (s.tip_wrench.force.x, s.tip_wrench.force.z);
        let linear = lateral_force(0.3, ei, tension, d);
        println!(
            "carriages' clamps, gravity {:?}: {} iterations, T = {tension:.1} N, F_x = {lateral:.3} N (linear beam {linear:.3})",
            gravity.z, s.report.iterations
        );
        assert!(
            s.report.iterations <= 40,
            "gravity {gravity:?}: {} iterations",
            s.report.iterations
        );
        assert!(
            (lateral - linear).abs() < 2e-2 * linear,
            "gravity {gravity:?}: lateral force {lateral} N, the linear beam's {linear} N"
        );
    }
}

/// `rodchain simulate` of the carriages (`args`): the summary's failure line, and the last
/// step record.
fn simulate_carriages(args: &[&str]) -> (String, serde_json::Value) {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/limits/carriages.urdf"
    );
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rodchain"))
        .args(["simulate", file, "--steps", "600"])
        .args(args)
        .output()
        .expect("the rodchain binary runs");
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    println!("{args:?}: {stderr}");
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let last: serde_json::Value = stdout
        .lines()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
        .rfind(|v| v.get("step").is_some())
        .expect("a step record");
    (stderr, last)
}

/// `rodchain simulate` of the carriages with the step target that failed in 513 of 600 rod
/// steps with the joint-coordinate sweep alone (10 with the method of multipliers that
/// the body-coordinate Newton step replaced): every step converges, and the settled rod's
/// lateral force balances the motors' springs, k·(target − q) on each carriage (statics;
/// rapier's f32 poses: 1e-3 relative). The 2 s ramp to 0.08 m (344 failed steps with the
/// sweep alone, 13 with the multipliers) converges at every step too.
#[test]
fn the_carriages_after_a_step_target_converge_at_every_step() {
    let (stderr, last) = simulate_carriages(&["--target", "jb=0.05", "--target", "ja=-0.03"]);
    assert!(stderr.contains("converged at every step"), "{stderr}");
    let force = last["rods"][0]["tip_force"][0].as_f64().expect("tip force");
    let joint = |name: &str| {
        last["joints"]
            .as_array()
            .and_then(|j| j.iter().find(|j| j["name"] == name))
            .and_then(|j| j["position"].as_f64())
            .expect("joint position")
    };
    let (qa, qb) = (joint("ja"), joint("jb"));
    let k = 2000.0;
    for (spring, what) in [(k * (0.05 - qb), "B"), (k * (qa + 0.03), "A")] {
        assert!(
            (force.abs() - spring.abs()).abs() < 1e-3 * spring.abs(),
            "carriage {what}: the rod's lateral force {force} N, the motor's spring {spring} N"
        );
    }
    let (stderr, _) = simulate_carriages(&["--ramp", "jb=0.08@2"]);
    assert!(stderr.contains("converged at every step"), "{stderr}");
}
