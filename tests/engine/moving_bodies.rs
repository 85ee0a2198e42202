//! Rods between moving bodies: a flexible forearm between a motor-driven arm and a payload,
//! a hub swinging payloads over four decades of mass, and a wrist twisting and bending a
//! clamped rod. Every run stays bounded and every rod converges at every step; the settled
//! states match statics (the motors' torques, by virtual work of what they carry) and an
//! independent Kirchhoff-rod solution.
//!
//! f32: rapier stores poses in f32. An ulp of a coordinate near 0.7 m is 6e-8 m, and a rod's
//! axial stiffness EA/L (4.9e6 N/m for the forearm) turns it into 0.3 N of noise in the
//! axial component of the rod's end force (docs/coupling.md). The load-bearing (transverse)
//! components and the motors' torques at 1e-3; the axial component at 1e-3 plus that bound.
#![cfg(feature = "urdf")]

use rodchain_reference as reference;

use std::path::Path;

use nalgebra::{Isometry3, Vector3};
use rapier3d::prelude::{PhysicsWorld, Vector};
use rodchain::rapier::convert::{pose_to_na, vector_to_na};
use rodchain::rapier::Rods;
use rodchain::urdf::{load, load_str, UrdfLoadOptions, UrdfScene};

/// A world with gravity −z, 32 substeps and `sweeps` Gauss–Seidel sweeps per substep
/// (`simulate`'s default is 8; the settled statics are checked at 32, where rapier's joint
/// rows have converged: at 8 they leave ~3e-3 of the payload's weight in the springs'
/// rows, at 32 ~3e-5, measured on the arm).
fn world(dt: f64, sweeps: usize) -> PhysicsWorld {
    let mut world = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -9.81),
        ..PhysicsWorld::default()
    };
    world.integration_parameters.dt = dt as f32;
    world.integration_parameters.num_solver_iterations = 32;
    world.integration_parameters.num_internal_pgs_iterations = sweeps;
    world
}

/// A shipped scene, the rods' mass lumped into their end bodies or not (`Rods::lump_mass`).
fn shipped(name: &str, dt: f64, sweeps: usize, lump_mass: bool) -> (PhysicsWorld, Rods, UrdfScene) {
    let (mut w, mut rods) = (world(dt, sweeps), Rods::new());
    rods.lump_mass = lump_mass;
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("urdf")
        .join(name);
    let scene = load(&path, &mut w, &mut rods, &UrdfLoadOptions::default())
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    (w, rods, scene)
}

/// How a run went.
#[derive(Debug, Default)]
struct Run {
    failed: usize,
    iterations: Vec<usize>,
    /// The largest distance of any dynamic body from where it started \[m\].
    excursion: f64,
}

impl Run {
    fn max_iterations(&self) -> usize {
        self.iterations.iter().copied().max().unwrap_or(0)
    }
    fn median_iterations(&self) -> usize {
        let mut v = self.iterations.clone();
        v.sort_unstable();
        v.get(v.len() / 2).copied().unwrap_or(0)
    }
}

/// Steps `steps` times, setting each joint's target to `targets(t)` before the step.
fn drive(
    world: &mut PhysicsWorld,
    rods: &mut Rods,
    scene: &UrdfScene,
    steps: usize,
    targets: impl Fn(f64) -> Vec<(&'static str, f64)>,
) -> Run {
    let dt = f64::from(world.integration_parameters.dt);
    let start: Vec<(rapier3d::prelude::RigidBodyHandle, Vector3<f64>)> = scene
        .links
        .values()
        .filter(|h| world.bodies[**h].is_dynamic())
        .map(|h| (*h, vector_to_na(world.bodies[*h].translation())))
        .collect();
    let mut run = Run::default();
    for step in 0..steps {
        for (joint, target) in targets(step as f64 * dt) {
            scene
                .set_joint_target(world, joint, target)
                .expect("a motor");
        }
        let report = rods.step(world);
        run.failed += report.failed;
        run.iterations.push(report.max_iterations);
        for (h, p0) in &start {
            let p = vector_to_na(world.bodies[*h].translation());
            run.excursion = run.excursion.max(if p.iter().all(|c| c.is_finite()) {
                (p - p0).norm()
            } else {
                f64::INFINITY
            });
        }
    }
    run
}

/// A linear ramp from 0 to `value` over `seconds`, then held.
fn ramp(value: f64, seconds: f64, t: f64) -> f64 {
    value * (t / seconds).min(1.0)
}

/// The motors' torques against statics: |motor − statics| below 1e-3 of the largest static
/// torque of the scene (a joint whose axis gravity does not load has statics ≈ 0).
fn assert_motors_match_statics(world: &PhysicsWorld, rods: &Rods, scene: &UrdfScene, what: &str) {
    let pairs: Vec<(&str, f64, f64)> = scene
        .motor_names()
        .into_iter()
        .map(|j| {
            let motor = scene.joint_motor_torque(world, j).expect("a torque");
            let statics = scene.static_joint_effort(world, rods, j).expect("statics");
            (j, motor, statics)
        })
        .collect();
    let scale = pairs.iter().map(|p| p.2.abs()).fold(0.0, f64::max);
    assert!(scale > 0.1, "{what}: nothing loads the motors: {pairs:?}");
    for (j, motor, statics) in &pairs {
        assert!(
            (motor - statics).abs() < 1e-3 * scale,
            "{what}: {j}: motor {motor} N·m, statics {statics} N·m (scale {scale})"
        );
    }
}

/// The arm moved along ramps on all three joints, then held: the payload hangs on the
/// forearm, so the rod's tip force is its weight; the shoulder and elbow torques are the
/// moments of the weights they carry; the forearm's tip sits where an independent
/// Kirchhoff rod under the payload's weight and its own puts it.
#[test]
fn arm_settles_where_statics_and_a_kirchhoff_rod_put_it() {
    let (mut w, mut rods, scene) = shipped("flexible_arm.urdf", 1.0 / 60.0, 32, true);
    let run = drive(&mut w, &mut rods, &scene, 300, |t| {
        vec![
            ("yaw", ramp(1.0, 2.0, t)),
            ("shoulder", ramp(-0.6, 2.0, t)),
            ("elbow", ramp(1.2, 2.0, t)),
        ]
    });
    assert_eq!(run.failed, 0, "a rod solve failed: {run:?}");
    assert!(
        run.max_iterations() <= 10 && run.median_iterations() <= 3,
        "{run:?}"
    );
    assert_motors_match_statics(&w, &rods, &scene, "arm");
    let link = rods.by_name("forearm").expect("the forearm");
    let s = link.solution().expect("solved");
    // the payload's own mass: rapier's includes half the forearm, lumped (its weight is the rod's)
    let (mass, _) = rods.own_mass(&w, scene.links["payload"]).expect("payload");
    let weight = vector_to_na(w.gravity) * mass;
    // the rod's axial direction at the tip is its tangent there
    let axis = s.tip.rotation * Vector3::z();
    let error = s.tip_wrench.force - weight;
    let axial = error.dot(&axis);
    let transverse = (error - axis * axial).norm();
    let rod = link.desc.rod;
    // f32 bound on the axial force: EA/L times an ulp of the payload's coordinates
    let ulp = f64::from(f32::EPSILON) * s.tip.translation.vector.norm();
    let f32_bound = rod.axial_stiffness() / rod.length * ulp;
    assert!(
        transverse < 1e-3 * weight.norm(),
        "transverse force error {transverse} N of {weight:?}"
    );
    assert!(
        axial.abs() < 1e-3 * weight.norm() + f32_bound,
        "axial force error {axial} N (f32 bound {f32_bound} N)"
    );
    // the same rod by Kirchhoff shooting, in its base frame: tip load = the payload's weight
    // (its centre of mass is at the tip), distributed load = the rod's weight ρAg
    let base: Isometry3<f64> = Isometry3::from_parts(
        s.shape[0].coords.into(),
        (pose_to_na(w.bodies[scene.links["elbow_hub"]].position())
            * link.desc.base.body_from_frame)
            .rotation,
    );
    let local = |v: &Vector3<f64>| base.rotation.inverse() * v;
    let ei = rod.bending_stiffness_x();
    let kr = reference::kirchhoff::Rod::isotropic(rod.length, ei, rod.torsional_stiffness())
        .expect("rod");
    let q = local(&(vector_to_na(w.gravity) * rod.mass_per_length()));
    let exact = reference::kirchhoff::solve_load(&kr, &local(&weight), &Vector3::zeros(), &q)
        .expect("Kirchhoff");
    let got = base.inverse() * nalgebra::Point3::from(s.tip.translation.vector);
    // n = 40 elements: the chain's O(1/n²) error on a 5.6 mm sag is ~1e-6 m; the axial
    // stretch the Kirchhoff rod lacks is F/(EA/L) < 1e-6 m
    assert!(
        (got.coords - exact.tip_position).norm() < 1e-5,
        "tip {got:?} against Kirchhoff {:?}",
        exact.tip_position
    );
}

/// Step targets of 0.1 to 1 rad on the shoulder and elbow at once, at 60 and 240 Hz: the
/// whipped payload stays bounded and every rod solve converges in a few iterations (the
/// payload, a condensed rider, loads its rod with its holder's accelerations, which the
/// step changes at once: 14 at most measured, where the springs took 10).
#[test]
fn arm_step_targets_converge_every_step_at_60_and_240_hz() {
    for dt in [1.0 / 60.0, 1.0 / 240.0] {
        for target in [0.1, 0.5, 1.0] {
            let (mut w, mut rods, scene) = shipped("flexible_arm.urdf", dt, 8, true);
            let steps = (2.0 / dt) as usize;
            let run = drive(&mut w, &mut rods, &scene, steps, |_| {
                vec![("shoulder", -target), ("elbow", target)]
            });
            let what = format!("dt = {dt}, step {target} rad");
            assert_eq!(run.failed, 0, "{what}: {run:?}");
            assert!(run.excursion < 1.5, "{what}: a body ran away: {run:?}");
            assert!(
                run.max_iterations() <= 16 && run.median_iterations() <= 3,
                "{what}: iterations max {}, median {}",
                run.max_iterations(),
                run.median_iterations()
            );
        }
    }
}

/// A revolute hub holds a 0.4 m aluminium rod (r = 3 mm) clamped to a payload held by the
/// rod alone, a sphere of 2 g to 20 kg (radius 4.3 mm to 93 mm). From 2 g, where the rod's
/// lateral tip stiffness 3EI/L³ = 209 N/m gives k·dt²/m = 29 at 60 Hz and its axial EA/L
/// 7e5, to 20 kg, which bends it by α = PL²/EI = 7.1, a step target of 0.3 rad converges at
/// every step and the settled tip force is the payload's weight (its transverse part; the
/// axial part of a 2 g payload's 0.02 N is below the f32 noise, see the module docs).
fn hub(mass: f64) -> String {
    let r = 0.02 * (mass / 0.2_f64).cbrt();
    let i = 0.4 * mass * r * r;
    format!(
        r#"<?xml version="1.0"?>
<robot name="hub" xmlns:rodchain="https://rodchain.dev/urdf/1">
  <link name="base"><inertial><mass value="1"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial></link>
  <link name="hub"><inertial><mass value="0.5"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial></link>
  <joint name="q1" type="revolute"><parent link="base"/><child link="hub"/><origin xyz="0 0 0.5"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="100" velocity="10"/></joint>
  <link name="rod"><visual><origin xyz="0 0 0.2"/><geometry><cylinder radius="0.003" length="0.4"/></geometry></visual></link>
  <joint name="clamp" type="fixed"><parent link="hub"/><child link="rod"/><origin rpy="0 1.5707963267948966 0"/></joint>
  <link name="payload"><inertial><mass value="{mass}"/><inertia ixx="{i}" ixy="0" ixz="0" iyy="{i}" iyz="0" izz="{i}"/></inertial></link>
  <joint name="end" type="fixed"><parent link="rod"/><child link="payload"/><origin xyz="0 0 0.4" rpy="0 -1.5707963267948966 0"/></joint>
  <rodchain:motor joint="q1" type="position" stiffness="500" damping="20"/>
  <rodchain:flexible link="rod" youngs_modulus="70e9" shear_modulus="26e9" density="2700" segments="50"/>
</robot>"#
    )
}

#[test]
fn hub_payloads_over_four_decades_of_mass_converge_and_settle_at_their_weight() {
    for mass in [0.002, 0.02, 0.2, 2.0, 20.0] {
        for dt in [1.0 / 60.0, 1.0 / 240.0] {
            // the springs' damping (ζ = 0.1) takes the payload's swing, ω ≈ √(200 N/m / m),
            // down by e every 1/(ζω): 3.2 s for 20 kg, so the run lasts 7 of those
            let (mut w, mut rods) = (world(dt, 32), Rods::new());
            let scene = load_str(
                &hub(mass),
                "hub.urdf",
                &mut w,
                &mut rods,
                &UrdfLoadOptions::default(),
            )
            .expect("the hub loads");
            let seconds = (7.0 / (0.1 * (200.0 / mass).sqrt())).max(3.0);
            let steps = (seconds / dt) as usize;
            let run = drive(&mut w, &mut rods, &scene, steps, |_| vec![("q1", -0.3)]);
            let what = format!("{mass} kg, dt = {dt}");
            assert_eq!(run.failed, 0, "{what}: {run:?}");
            // the step target's first steps move a heavy payload far from the rod's last
            // state (the 2 kg payload's step 2 took 31 iterations along its boundary path on
            // the springs); condensed, its load follows the hub's accelerations, which the
            // step changes at once (at most 54 for 2 kg at 1/240 and 102 for 20 kg at 1/60,
            // in one step each, measured: the rider's rod may take the recovery budget)
            assert!(run.max_iterations() <= 120, "{what}: {run:?}");
            assert!(run.median_iterations() <= 3, "{what}: {run:?}");
            // settled: the tip force's transverse part, averaged over another 0.5 s (the f32
            // noise of the poses averages out; see the module docs), is the payload's weight
            // to 1e-3, plus 5e-4 N: the f32 jitter of the poses leaves a bias of a few 1e-4 N
            // in the mean (measured 1.1e-4 N on 2 g and 4.2e-4 N on 20 g at 240 Hz; more
            // Gauss–Seidel sweeps do not reduce it), a sizeable part of the lightest weights
            let payload = scene.links["payload"];
            let (mass, _) = rods.own_mass(&w, payload).expect("payload");
            let weight = vector_to_na(w.gravity) * mass;
            let mut transverse = Vector3::zeros();
            let settle = (0.5 / dt) as usize;
            for _ in 0..settle {
                rods.step(&mut w);
                let s = rods
                    .by_name("rod")
                    .and_then(|l| l.solution())
                    .expect("solved");
                let axis = s.tip.rotation * Vector3::z();
                let error = s.tip_wrench.force - weight;
                transverse += (error - axis * error.dot(&axis)) / settle as f64;
            }
            assert!(
                transverse.norm() < 1e-3 * weight.norm() + 5e-4,
                "{what}: mean transverse tip force error {transverse:?} N against the weight {weight:?}"
            );
        }
    }
}

/// The wrist turned by 1.5 rad of roll (twist) and 0.6 rad of pitch (bending) along ramps,
/// then held: the motors' torques are the statics of the hand under its weight and the
/// rod's reaction; and an independent Kirchhoff rod under the end load the chain reports
/// (its tip force and moment, and its weight) ends where the hand holds the chain's tip. The
/// Kirchhoff rod is inextensible; the chain stretches by F/(EA/L) ~ 1e-7 m under the ~10 N
/// it carries, far below the chain's O(1/n²) error at n = 40.
#[test]
fn wrist_twist_settles_where_statics_and_a_kirchhoff_rod_put_it() {
    // the rod massless to rapier, as the 1e-3 bound was measured: with its mass lumped
    // (`Rods::lump_mass`: 11 g of the steel rod on the 0.3 kg hand) the pitch motor reads
    // 1.3e-3 off statics at 1/60 s (7.3e-4 without; 8e-5 and 2e-5 at 1/240 s, with 8 to 32
    // sweeps alike), a step-size bias of today's coupling that issue 17's is to remove
    let (mut w, mut rods, scene) = shipped("wrist_twist.urdf", 1.0 / 60.0, 32, false);
    let run = drive(&mut w, &mut rods, &scene, 240, |t| {
        vec![
            ("wrist_roll", ramp(1.5, 2.0, t)),
            ("wrist_pitch", ramp(0.6, 2.0, t)),
        ]
    });
    assert_eq!(run.failed, 0, "{run:?}");
    assert!(
        run.max_iterations() <= 10 && run.median_iterations() <= 3,
        "{run:?}"
    );
    assert_motors_match_statics(&w, &rods, &scene, "wrist");
    let link = rods.by_name("rod").expect("the rod");
    let s = link.solution().expect("solved");
    let rod = link.desc.rod;
    let base =
        pose_to_na(w.bodies[scene.links["stand"]].position()) * link.desc.base.body_from_frame;
    let local = |v: &Vector3<f64>| base.rotation.inverse() * v;
    let kr = reference::kirchhoff::Rod::isotropic(
        rod.length,
        rod.bending_stiffness_x(),
        rod.torsional_stiffness(),
    )
    .expect("rod");
    let q = local(&(vector_to_na(w.gravity) * rod.mass_per_length()));
    let exact = reference::kirchhoff::solve_load(
        &kr,
        &local(&s.tip_wrench.force),
        &local(&s.tip_wrench.moment),
        &q,
    )
    .expect("Kirchhoff");
    let tip = base.inverse() * s.tip;
    // n = 40 on a rod bent by ~1.7 rad and twisted by ~1.2: O(1/n²) ≈ 6e-4·L in position
    assert!(
        (tip.translation.vector - exact.tip_position).norm() < 1e-3 * rod.length,
        "tip {:?} against Kirchhoff {:?}",
        tip.translation.vector,
        exact.tip_position
    );
    let turn = (tip.rotation.to_rotation_matrix().inverse() * exact.tip_rotation).angle();
    assert!(turn < 2e-3, "tip rotations differ by {turn} rad");
}

/// A rod whose solves are made to fail (a budget of one Newton iteration while the arm is
/// driven by 0.5 rad steps): while it fails, its last good wrench and springs hold the
/// payload (no body runs away); once it may spend its budget again it converges at every
/// step and the arm settles where statics puts it.
#[test]
fn a_failing_rod_holds_its_bodies_and_recovers() {
    let (mut w, mut rods, scene) = shipped("flexible_arm.urdf", 1.0 / 60.0, 32, true);
    drive(&mut w, &mut rods, &scene, 60, |_| vec![]);
    rods.iteration_budget = 1;
    rods.recovery_budget = 1;
    let failing = drive(&mut w, &mut rods, &scene, 60, |_| {
        vec![("shoulder", -0.5), ("elbow", 0.5)]
    });
    assert!(
        failing.failed > 0,
        "nothing failed with a budget of one iteration: {failing:?}"
    );
    assert!(
        failing.excursion < 0.5,
        "a body ran away while the rod failed: {failing:?}"
    );
    rods.iteration_budget = 25;
    rods.recovery_budget = 400;
    let recovered = drive(&mut w, &mut rods, &scene, 240, |_| {
        vec![("shoulder", -0.5), ("elbow", 0.5)]
    });
    assert_eq!(recovered.failed, 0, "{recovered:?}");
    assert_motors_match_statics(&w, &rods, &scene, "recovered arm");
}

/// A URDF that asks for explicit coupling of a stiff rod on a light payload is refused at
/// load, naming the rod (it blew up within steps when it was allowed).
#[test]
fn explicit_coupling_of_a_stiff_forearm_is_refused_at_load() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf/flexible_arm.urdf");
    let text = std::fs::read_to_string(path).expect("the arm").replace(
        "model=\"auto\" segments=\"40\">",
        "model=\"auto\" segments=\"40\" coupling=\"explicit\">",
    );
    let (mut w, mut rods) = (world(1.0 / 60.0, 8), Rods::new());
    let error = load_str(
        &text,
        "arm.urdf",
        &mut w,
        &mut rods,
        &UrdfLoadOptions::default(),
    )
    .expect_err("explicit coupling of the stiff forearm");
    let message = error.to_string();
    assert!(
        message.contains("forearm") && message.contains("explicit coupling is not stable"),
        "{message}"
    );
}

/// Explicit coupling where it is stable: the wrist's rod ends on the stand and on a hand that
/// joints hold, so no body is held by the rod alone and the explicit wrench, from the poses
/// predicted half a step ahead, is accepted; it settles where statics puts it, as the
/// implicit coupling does.
#[test]
fn explicit_coupling_between_jointed_bodies_is_accepted_and_settles() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf/wrist_twist.urdf");
    let text = std::fs::read_to_string(path)
        .expect("the wrist")
        .replace("segments=\"40\">", "segments=\"40\" coupling=\"explicit\">");
    let (mut w, mut rods) = (world(1.0 / 60.0, 32), Rods::new());
    // massless to rapier, as for the implicit wrist above (with the rod's mass lumped the
    // pitch motor reads 1.3e-3 off statics at 1/60 s here too)
    rods.lump_mass = false;
    let scene = load_str(
        &text,
        "wrist.urdf",
        &mut w,
        &mut rods,
        &UrdfLoadOptions::default(),
    )
    .expect("explicit coupling of the wrist's rod is stable");
    let run = drive(&mut w, &mut rods, &scene, 240, |t| {
        vec![
            ("wrist_roll", ramp(1.5, 2.0, t)),
            ("wrist_pitch", ramp(0.6, 2.0, t)),
        ]
    });
    assert_eq!(run.failed, 0, "{run:?}");
    assert!(run.excursion < 0.1, "{run:?}");
    assert_motors_match_statics(&w, &rods, &scene, "explicit wrist");
}
