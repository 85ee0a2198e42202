//! The tripod: the carriages move by step targets and by ramps, at 60 and 240 Hz; every rod
//! step converges, the platform (held by the rods alone) stays bounded, and where it settles
//! is where three Reissner rods in equilibrium with its weight put it, solved together by
//! shooting (`examples/scenes/tripod.rs`).

use nalgebra::Isometry3;

use super::tripod::{Tripod, LIFTS};

/// The carriages' move \[m\]: lift1 up, lift2 down, lift3 held.
const MOVE: [f64; 3] = [0.03, -0.015, 0.0];
/// The rods' length \[m\].
const LENGTH: f64 = 0.4;

/// Runs `seconds` at `dt` with the move as a step (`ramp` 0) or a ramp of `ramp` seconds;
/// returns the tripod, the failed rod steps, the most Newton iterations in a step and the
/// platform's largest excursion from its start \[m\].
fn run(dt: f64, ramp: f64, seconds: f64) -> (Tripod, usize, usize, f64) {
    // the rods massless to rapier, as this test's bounds were measured: with their mass
    // lumped (`Rods::lump_mass`, 1.2 g on each end of a 0.2 kg platform and 0.3 kg
    // carriages) the 1/240 s step target's whip took 68 Newton iterations in one step
    // (converged; settled 2.4e-6 L from the reference) against 26: issue 17's new coupling
    // is to be measured with it on
    let mut t = Tripod::load_with(crate::simulate_world(dt), false).expect("the tripod loads");
    let start = t.platform().translation.vector;
    let (mut failed, mut most, mut excursion) = (0, 0, 0.0_f64);
    for step in 0..(seconds / dt).round() as usize {
        let s = if ramp > 0.0 {
            (step as f64 * dt / ramp).min(1.0)
        } else {
            1.0
        };
        let report = t.step(&MOVE.map(|m| m * s)).expect("a step");
        failed += report.failed;
        most = most.max(report.max_iterations);
        let p = t.platform().translation.vector;
        excursion = excursion.max(if p.iter().all(|c| c.is_finite()) {
            (p - start).norm()
        } else {
            f64::INFINITY
        });
    }
    (t, failed, most, excursion)
}

fn distance(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
    (
        (a.translation.vector - b.translation.vector).norm(),
        (a.rotation.inverse() * b.rotation).angle(),
    )
}

/// Step targets and 2 s ramps at 60 and 240 Hz. The platform settles (its slowest mode, the
/// rods' bending under the springs' damping, decays with a time constant of ~0.7 s, so 8 s
/// take a 3 cm move below 1e-5 m) at the pose of the independent equilibrium to 1e-4 L in
/// position and 1e-4 rad in rotation (measured 2e-6 to 5e-6 L and 5e-7 to 6e-6 rad at n = 50
/// over the four runs; the chain's
/// 1/n² error on rods bent by ~0.2 rad and the f32 poses, ~1e-7 m, are below that).
#[test]
fn tripod_platform_settles_at_the_rods_shooting_equilibrium_at_60_and_240_hz() {
    for dt in [1.0 / 60.0, 1.0 / 240.0] {
        for ramp in [0.0, 2.0] {
            let what = format!("dt = {dt}, ramp {ramp} s");
            let (t, failed, most, excursion) = run(dt, ramp, 8.0 + ramp);
            assert_eq!(failed, 0, "{what}: a rod step failed");
            // a step target's first steps move the rods' ends far from their last state (the
            // carriage gains 1 cm a step at its 20 N limit): 23 iterations measured at 60 Hz
            assert!(most <= 40, "{what}: {most} Newton iterations in a step");
            // settled 5.4 cm from its start; a step target swings it 12 cm out on the way
            assert!(
                excursion < 0.2,
                "{what}: the platform ran away ({excursion} m)"
            );
            let lifts = t.lifts();
            for (j, (l, m)) in LIFTS.iter().zip(lifts.iter().zip(MOVE)) {
                // the motors' 2e4 N/m under ~3.6 N sit 0.2 mm low
                assert!((l - m).abs() < 5e-4, "{what}: {j} at {l} m for {m} m");
            }
            let (reference, residual) = t.reference().expect("the shooting reference");
            assert!(residual < 1e-9, "{what}: reference residual {residual}");
            let platform = t.platform();
            let (dp, angle) = distance(&platform, &reference);
            assert!(
                dp < 1e-4 * LENGTH && angle < 1e-4,
                "{what}: platform {platform:?} against the reference {reference:?}: {dp:.2e} m, {angle:.2e} rad"
            );
            // the move is spatial: the platform tilted and shifted by much more than that
            let (moved, tilt) = distance(&platform, &Isometry3::translation(0.0, 0.0, 0.489_744));
            assert!(
                moved > 0.02 && tilt > 0.1,
                "{what}: moved {moved} m, tilted {tilt} rad"
            );
            // the rods' reactions balance the weight to the f32 noise of the poses: an ulp of
            // the platform's coordinates times the rods' axial stiffness EA/L (docs/coupling.md)
            let ulp = f64::from(f32::EPSILON) * platform.translation.vector.norm();
            let weight = 9.81
                * t.rods
                    .own_mass(&t.world, t.scene.links["platform"])
                    .expect("platform")
                    .0;
            let f32_bound: f64 = super::tripod::RODS
                .iter()
                .map(|r| {
                    let rod = t.rods.by_name(r).expect("a rod").desc.rod;
                    rod.axial_stiffness() / rod.length * ulp
                })
                .sum::<f64>()
                / weight;
            assert!(
                t.balance() < f32_bound,
                "{what}: balance residual {} (f32 bound {f32_bound})",
                t.balance()
            );
        }
    }
}

/// 10⁴ steps at 60 Hz (the ramp, then held) without a failed rod step.
#[test]
#[ignore = "10⁴ steps: about 10 s"]
fn tripod_runs_ten_thousand_steps_without_a_failed_rod_step() {
    let (_, failed, _, excursion) = run(1.0 / 60.0, 2.0, 10_000.0 / 60.0);
    assert_eq!(failed, 0, "a rod step failed");
    assert!(excursion < 0.2, "the platform ran away ({excursion} m)");
}
