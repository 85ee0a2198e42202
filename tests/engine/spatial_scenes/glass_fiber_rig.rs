//! The glass-fibre rig: the arm drives the rod's tip through P1 (bent both ways), P2
//! (twisted) to P3 (the paper's pose) and holds it; the settled wrench at the flange is the
//! pose case's and a Reissner/Kirchhoff rod's, the inextensible chain under that wrench comes
//! back to the pose, and the motors' torques are the virtual work of the arm's loads.

use super::rig::{Rig, AVERAGE_SECONDS, HOLD_SECONDS, LEG_SECONDS, PAPER_PREDICTED};
use super::rig_checks::{joint_torques, pose_distance, relative, tip_poses, tip_wrenches};
use rodchain::math::Wrench;

/// How a run went.
struct Run {
    rig: Rig,
    failed: usize,
    iterations: Vec<usize>,
    /// Each motor's torque averaged over the hold's last [`AVERAGE_SECONDS`] \[N·m\].
    mean_torque: Vec<f64>,
}

/// The path and `hold` seconds at P3, at `hz` steps per second, 32 substeps × `sweeps`.
fn run(hz: f64, sweeps: usize, hold: f64) -> Run {
    let dt = 1.0 / hz;
    let mut rig = Rig::load(dt, sweeps).expect("the rig loads");
    let waypoints = rig.waypoints().expect("the path");
    let steps = ((3.0 * LEG_SECONDS + hold) * hz).round() as usize;
    let last = (AVERAGE_SECONDS * hz).round() as usize;
    let (mut failed, mut iterations, mut mean_torque) = (0, Vec::new(), vec![0.0; 6]);
    for step in 1..=steps {
        let report = rig
            .step_to(&Rig::path(&waypoints, step as f64 * dt))
            .expect("a step");
        failed += report.failed;
        iterations.push(report.max_iterations);
        if step + last > steps {
            for (m, t) in mean_torque.iter_mut().zip(rig.motor_torques(&report)) {
                *m += t / last as f64;
            }
        }
    }
    iterations.sort_unstable();
    Run {
        rig,
        failed,
        iterations,
        mean_torque,
    }
}

fn wrench_named<'a>(all: &'a [super::rig_checks::TipWrench], prefix: &str) -> &'a Wrench {
    &all.iter()
        .find(|w| w.name.starts_with(prefix))
        .unwrap_or_else(|| panic!("no wrench `{prefix}` in {all:?}"))
        .wrench
}

/// At 60 Hz, 32 substeps × 8 sweeps (`rodchain simulate`'s defaults).
#[test]
fn rig_settles_where_the_pose_case_shooting_and_virtual_work_put_it() {
    let r = run(60.0, 8, HOLD_SECONDS);
    assert_eq!(r.failed, 0, "a rod step failed");
    let (max, median) = (
        r.iterations[r.iterations.len() - 1],
        r.iterations[r.iterations.len() / 2],
    );
    assert!(
        max <= 10 && median <= 3,
        "iterations: max {max}, median {median}"
    );
    let rig = &r.rig;
    let all = tip_wrenches(rig, true).expect("the references");
    let scene = wrench_named(&all, "scene");
    let n = rig.rod().segments;
    // the pose case, solved cold at the poses rapier holds now: the same equilibrium (the
    // other wrist solution leaves the rod on another branch, and this fails at 2e0); the
    // bodies' f32 jitter since the scene's last solve moves the wrench by ~1e-6 (measured)
    let same = wrench_named(&all, &format!("solve (thin-extensible, n = {n})"));
    assert!(
        relative(scene, same) < 1e-4,
        "scene {scene:?} against the pose case {same:?}"
    );
    // Reissner's rod (extensible like the chain's thin-extensible model) by shooting. The
    // chain's error falls as 1/n²: |W(n) − W(2n)| = 3.1e-3 at n = 80 (measured), so
    // W(n) is 4.1e-3 off; the Richardson value W(2n) + (W(2n) − W(n))/3 is fourth order.
    let fine = wrench_named(&all, &format!("solve (thin-extensible, n = {})", 2 * n));
    let reissner = wrench_named(&all, "Reissner");
    let kirchhoff = wrench_named(&all, "Kirchhoff");
    let estimate = 4.0 / 3.0 * relative(scene, fine);
    assert!(
        relative(scene, reissner) < 1.5 * estimate && estimate < 1e-2,
        "scene {scene:?} against Reissner {reissner:?} (estimated error {estimate:.2e})"
    );
    let extrapolated = Wrench::new(
        fine.moment + (fine.moment - scene.moment) / 3.0,
        fine.force + (fine.force - scene.force) / 3.0,
    );
    // (measured 2.4e-6: the pair's error is fourth order, the shooting's ~1e-12)
    assert!(
        relative(&extrapolated, reissner) < 5e-5,
        "Richardson {extrapolated:?} against Reissner {reissner:?}"
    );
    // inextensible (the paper's model) against extensible: the axial strain F/EA ~ 3e-6
    // changes the wrench at this pose by 2.4e-4 (measured), far below the chain's n = 80
    // error and the paper's measurement (eq. 23 differs from its prediction by 1e-1)
    assert!(
        relative(kirchhoff, reissner) < 1e-3,
        "{kirchhoff:?} {reissner:?}"
    );
    // the load problem: under the sensor's wrench as a dead load and its weight, the
    // inextensible `thin` chain's tip goes where rapier holds it, to the chain's error (its
    // elastic compliance at n = 80 differs from n = ∞ by ~1e-3, the pose by ~2e-4 L),
    // and so does Kirchhoff's rod
    let length = rig.rod().desc.rod.length;
    let poses = tip_poses(rig).expect("the load problem");
    for p in &poses[1..] {
        let d = pose_distance(&p.pose, &poses[0].pose, length);
        assert!(d < 5e-4, "{}: {d:.2e} from the settled pose", p.name);
    }
    // the arm reached P3, the pose where a weightless Kirchhoff rod carries the paper's F_p
    let axes = rig.world_from_base.rotation.inverse();
    let weightless = tip_wrenches(rig, false).expect("the weightless references");
    let k = wrench_named(&weightless, "Kirchhoff");
    let local = Wrench::new(axes * k.moment, axes * k.force);
    let (m, f) = PAPER_PREDICTED;
    let paper = Wrench::new(m.into(), f.into());
    // P3 is defined by F_p's printed digits, so only the arm's settled pose error (the f32
    // poses, the integral term's remainder: ~1e-5 m at the tip) separates them: 1.1e-4
    assert!(
        relative(&local, &paper) < 1e-3,
        "{local:?} against F_p {paper:?}"
    );
    // the motors: rapier's torque (averaged over the hold's last 2 s: a step's readout
    // jitters by ~10 % of a1's 0.47 N·m) against −Jᵀ·W of the arm's own kinematics within
    // 1 % (measured: 1.0e-3 on a1, 3.1e-4 on a5, below 4e-5 on the others), and the two
    // statics against each other to 1e-5 (rapier's f32 poses against the file's f64 geometry)
    for t in joint_torques(rig, &r.mean_torque).expect("torques") {
        assert!(
            (t.motor - t.virtual_work).abs() < 1e-2 * t.virtual_work.abs(),
            "{}: motor {} N·m against virtual work {} N·m",
            t.joint,
            t.motor,
            t.virtual_work
        );
        assert!(
            (t.statics - t.virtual_work).abs() < 1e-5 * t.virtual_work.abs().max(1.0),
            "{}: statics {} against virtual work {}",
            t.joint,
            t.statics,
            t.virtual_work
        );
    }
}

/// 10⁴ steps at 60 Hz (the path, then P3 held) without a failed rod step.
#[test]
#[ignore = "10⁴ steps: about 20 s"]
fn rig_runs_ten_thousand_steps_without_a_failed_rod_step() {
    let r = run(60.0, 8, 10_000.0 / 60.0 - 3.0 * LEG_SECONDS);
    assert_eq!(r.iterations.len(), 10_000);
    assert_eq!(r.failed, 0, "a rod step failed");
}
