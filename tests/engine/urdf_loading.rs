//! The URDF extension: the shipped robots load as their files say, other URDF tools still
//! read them, bad inputs are rejected with messages that point at the element and
//! attribute, and `rodchain simulate` drives the paper's manipulator.
//!
//! Poses are compared in f64 after rapier's f32 storage: an f32 ulp is 7.5e-9 m at 0.1 m,
//! so 1e-6 m leaves two orders of magnitude of margin and still catches any misplaced
//! frame (the smallest offset in the files is 5 mm).
#![cfg(all(feature = "urdf", feature = "cli"))]

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Point3, Vector3};
use rapier3d::prelude::{PhysicsWorld, RigidBodyHandle, Vector};
use rodchain::rapier::convert::pose_to_na;
use rodchain::rapier::{LinkTip, Rods};
use rodchain::rod::ElementModel;
use rodchain::urdf::{load, load_str, UrdfError, UrdfLoadOptions, UrdfScene};

fn urdf(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("urdf")
        .join(name)
}

/// A world with z-up gravity and 8 substeps × 4 sweeps, fewer than `rodchain simulate`'s
/// default 32 × 8: enough for the one-rod arms stepped here.
fn world() -> PhysicsWorld {
    let mut world = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -9.81),
        ..PhysicsWorld::default()
    };
    world.integration_parameters.num_solver_iterations = 8;
    world.integration_parameters.num_internal_pgs_iterations = 4;
    world
}

fn load_file(name: &str) -> (PhysicsWorld, Rods, UrdfScene) {
    let (mut world, mut rods) = (world(), Rods::new());
    let scene = load(
        &urdf(name),
        &mut world,
        &mut rods,
        &UrdfLoadOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{name} does not load: {e}"));
    (world, rods, scene)
}

fn pose(world: &PhysicsWorld, body: RigidBodyHandle) -> Isometry3<f64> {
    pose_to_na(world.bodies[body].position())
}

fn assert_near(got: &Vector3<f64>, want: &Vector3<f64>, tol: f64, what: &str) {
    assert!(
        (got - want).norm() < tol,
        "{what}: got {got:?}, want {want:?} (tolerance {tol:e})"
    );
}

fn sorted(keys: impl Iterator<Item = String>) -> Vec<String> {
    let mut v: Vec<String> = keys.collect();
    v.sort();
    v
}

#[test]
fn the_manipulator_names_every_link_joint_rod_and_motor() {
    let (_, _, scene) = load_file("planar_manipulator.urdf");
    let links = [
        "base",
        "carriage",
        "crank1",
        "crank2",
        "end_effector",
        "platform",
    ];
    assert_eq!(sorted(scene.links.keys().cloned()), links);
    // the rods' clamps and the end effector's floating joint are removed; `close` is the loop
    assert_eq!(
        sorted(scene.joints.keys().cloned()),
        ["close", "feed", "p1", "q1", "q2"]
    );
    assert_eq!(
        sorted(scene.rods.keys().cloned()),
        ["rod_left", "rod_right"]
    );
    assert_eq!(sorted(scene.motors.keys().cloned()), ["feed", "q1"]);
}

#[test]
fn rod_base_frames_sit_at_the_clamps_and_the_guide_is_h0_above_at_q1_zero() {
    let (world, rods, _) = load_file("planar_manipulator.urdf");
    for (name, y) in [("rod_left", 0.02), ("rod_right", -0.02)] {
        let desc = &rods.by_name(name).expect("the rod is inserted").desc;
        let base = pose(&world, desc.base.body) * desc.base.body_from_frame;
        assert_near(
            &base.translation.vector,
            &Vector3::new(0.0, y, 0.0),
            1e-6,
            name,
        );
        assert!(
            base.rotation.angle() < 1e-6,
            "{name}: the rod runs along world z"
        );
        let LinkTip::Guide {
            guide,
            total_length,
            ..
        } = desc.tip
        else {
            panic!("{name}: the tip is a guide");
        };
        assert_eq!(total_length, 0.115);
        // relative to the clamp: x = r0 sin q1 = 0, z = h0 − r0 (1 − cos q1) = h0 = 0.08
        let world_from_guide = pose(&world, guide.body) * guide.body_from_frame;
        let want = Vector3::new(0.0, y, 0.08);
        assert_near(&world_from_guide.translation.vector, &want, 1e-6, name);
    }
}

#[test]
fn the_platform_is_dynamic_the_base_fixed_and_the_end_effector_kinematic() {
    let (world, _, scene) = load_file("planar_manipulator.urdf");
    let body = |n: &str| &world.bodies[scene.links[n]];
    assert!(body("platform").is_dynamic());
    assert!(body("crank2").is_dynamic());
    assert!(body("base").is_fixed());
    assert!(body("end_effector").is_kinematic());
}

#[test]
fn crank_and_platform_poses_satisfy_the_loop_closure_at_load() {
    let (world, _, scene) = load_file("planar_manipulator.urdf");
    let crank2 = pose(&world, scene.links["crank2"]);
    let platform = pose(&world, scene.links["platform"]);
    // crank2's tip and the platform point 0.03 m along +x from p1 are the same point
    let crank_tip = crank2 * Point3::new(0.0, 0.0, 0.075);
    let platform_point = platform * Point3::new(0.03, 0.0, 0.0);
    assert_near(
        &crank_tip.coords,
        &platform_point.coords,
        1e-6,
        "loop point",
    );
    assert_near(
        &crank_tip.coords,
        &Vector3::new(0.03, 0.05, 0.08),
        1e-6,
        "crank2 tip",
    );
    let joint = world
        .impulse_joints
        .get(scene.joints["close"])
        .expect("the loop joint");
    let frame1 = crank2 * pose_to_na(&joint.data.local_frame1);
    let frame2 = platform * pose_to_na(&joint.data.local_frame2);
    assert_near(
        &frame1.translation.vector,
        &frame2.translation.vector,
        1e-6,
        "loop frames",
    );
    assert!(frame1.rotation.angle_to(&frame2.rotation) < 1e-6);
    let angle = scene
        .joint_position(&world, "close")
        .expect("a revolute loop joint");
    assert!(
        angle.abs() < 1e-6,
        "the loop joint starts at 0, got {angle}"
    );
}

#[test]
fn the_manipulator_is_planar_about_y_so_auto_gives_the_rods_the_planar_model() {
    let (_, rods, scene) = load_file("planar_manipulator.urdf");
    let a = scene
        .planar_axis
        .expect("every revolute axis is y, the feed is along z");
    assert!(a.cross(&Vector3::y()).norm() < 1e-9, "plane normal {a:?}");
    for (_, link) in rods.iter() {
        assert_eq!(link.model, ElementModel::Planar, "{}", link.desc.name);
        assert_eq!(link.segments, 50);
        assert!(!link.desc.weight);
    }
}

#[test]
fn urdf_rs_reads_the_files_and_drops_the_extension() {
    for name in ["planar_manipulator.urdf", "cantilever_arm.urdf"] {
        let text = std::fs::read_to_string(urdf(name)).expect("the file is readable");
        let robot = rapier3d_urdf::urdf_rs::read_from_string(&text)
            .unwrap_or_else(|e| panic!("urdf-rs rejects {name}: {e}"));
        assert!(robot.links.iter().any(|l| l.name == "base"), "{name}");
    }
    let text = std::fs::read_to_string(urdf("planar_manipulator.urdf")).expect("readable");
    let robot = rapier3d_urdf::urdf_rs::read_from_string(&text).expect("urdf-rs reads it");
    // flexible links are ordinary URDF links to other tools
    assert_eq!(robot.links.len(), 8);
    assert_eq!(robot.joints.len(), 7);
}

/// A small robot: `base` with a revolute `shoulder` to `arm`, a flexible `rod` clamped on
/// the arm by `clamp`, and `payload` hanging from the rod's end by `end`.
fn arm_urdf(flexible: &str, clamp_type: &str, rod_geometry: &str) -> String {
    format!(
        r#"<?xml version="1.0"?>
<robot name="arm" xmlns:rodchain="https://rodchain.dev/urdf/1">
  <link name="base"><inertial><mass value="1"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial></link>
  <link name="arm"><inertial><origin xyz="0.1 0 0"/><mass value="1"/><inertia ixx="1e-2" ixy="0" ixz="0" iyy="1e-2" iyz="0" izz="1e-2"/></inertial></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="10" velocity="1"/></joint>
  <link name="rod">{rod_geometry}</link>
  <joint name="clamp" type="{clamp_type}"><parent link="arm"/><child link="rod"/><origin xyz="0.2 0 0" rpy="0 1.5707963267948966 0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <link name="payload"><inertial><mass value="0.05"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="end" type="fixed"><parent link="rod"/><child link="payload"/><origin xyz="0 0 0.15" rpy="0.1 0 0"/></joint>
  <rodchain:motor joint="shoulder" stiffness="100" damping="2"/>
  {flexible}
</robot>"#
    )
}

const CYLINDER: &str =
    r#"<visual><geometry><cylinder radius="0.001" length="0.15"/></geometry></visual>"#;

fn load_text(text: &str) -> Result<(PhysicsWorld, Rods, UrdfScene), UrdfError> {
    let (mut world, mut rods) = (world(), Rods::new());
    let scene = load_str(
        text,
        "bad.urdf",
        &mut world,
        &mut rods,
        &UrdfLoadOptions::default(),
    )?;
    Ok((world, rods, scene))
}

#[test]
fn a_flexible_links_child_becomes_a_dynamic_body_clamped_at_the_rods_straight_end() {
    let flexible = r#"<rodchain:flexible link="rod" youngs_modulus="200e9" shear_modulus="80e9" weight="false"/>"#;
    let (mut world, mut rods, scene) =
        load_text(&arm_urdf(flexible, "fixed", CYLINDER)).unwrap_or_else(|e| panic!("{e}"));
    let payload = scene.links["payload"];
    assert!(
        world.bodies[payload].is_dynamic(),
        "the orphaned child is dynamic"
    );
    // world_from_payload = world_from_arm · arm_from_rod · rod_from_payload, all at load
    let arm = pose(&world, scene.links["arm"]);
    let want =
        arm * Isometry3::new(
            Vector3::new(0.2, 0.0, 0.0),
            Vector3::new(0.0, std::f64::consts::FRAC_PI_2, 0.0),
        ) * Isometry3::new(Vector3::new(0.0, 0.0, 0.15), Vector3::new(0.1, 0.0, 0.0));
    let got = pose(&world, payload);
    assert_near(
        &got.translation.vector,
        &want.translation.vector,
        1e-6,
        "payload",
    );
    assert!(got.rotation.angle_to(&want.rotation) < 1e-6);
    // the default tip clamps the payload where the straight rod ends: no load at load time
    let desc = rods.by_name("rod").expect("the rod").desc.clone();
    let LinkTip::Clamp(tip) = desc.tip else {
        panic!("the default tip is a clamp")
    };
    let base = pose(&world, desc.base.body) * desc.base.body_from_frame;
    let straight_end = base * Isometry3::translation(0.0, 0.0, 0.15);
    let clamp = got * tip.body_from_frame;
    assert_near(
        &clamp.translation.vector,
        &straight_end.translation.vector,
        1e-6,
        "tip frame",
    );
    assert!(clamp.rotation.angle_to(&straight_end.rotation) < 1e-6);
    // the arm is planar, but the payload is held by the rod alone: nothing keeps it in the
    // plane (a planar rod would leave it free to turn and drift out of it), so `auto` is
    // spatial
    assert_eq!(
        rods.by_name("rod").map(|l| l.model),
        Some(ElementModel::ThinExtensible)
    );
    let arm_from_end = arm.inverse() * straight_end;
    for _ in 0..90 {
        let report = rods.step(&mut world);
        assert_eq!(report.failed, 0, "the clamped rod solves every step");
    }
    // The payload hangs on the rod's end, its centre of mass at the end: relative to the arm
    // the end sinks by the cantilever's P L³ / 3EI = 0.4905 · 0.15³ / (3 · 0.15708) =
    // 3.513 mm (the arm tilts by ~0.01 rad on its motor, which changes that by 1e-4).
    // In the straight end's frame (the rod's base frame moved along z) x is the arm's −z.
    let arm = pose(&world, scene.links["arm"]);
    let end = arm_from_end.inverse() * arm.inverse() * pose(&world, payload) * tip.body_from_frame;
    let sag = end.translation.vector.x;
    assert!(
        (sag - 3.513e-3).abs() < 0.01 * 3.513e-3,
        "the end sank by {sag} m"
    );
    assert!(
        end.translation.vector.y.abs() < 1e-6,
        "the rod stays in its plane"
    );
}

#[test]
fn targets_of_unknown_or_unmotorised_joints_are_refused_listing_the_motors() {
    let (mut world, _, scene) = load_file("planar_manipulator.urdf");
    for joint in ["q2", "q9"] {
        match scene.set_joint_target(&mut world, joint, 0.1) {
            Err(e @ UrdfError::Joint { .. }) => {
                assert!(e.to_string().contains("`feed` and `q1`"), "{e}");
            }
            other => panic!("{joint}: expected a joint error, got {other:?}"),
        }
    }
}

#[test]
fn joint_position_reads_angles_near_pi_without_acos_noise() {
    let (mut world, _, scene) = load_file("cantilever_arm.urdf");
    let arm = scene.links["arm"];
    let base = pose(&world, scene.links["base"]);
    for angle in [1e-4, 0.5, 3.1, -3.1] {
        // place the arm at `angle` about the shoulder axis (y, through (0, 0, 0.1))
        let rotated = base
            * Isometry3::translation(0.0, 0.0, 0.1)
            * Isometry3::rotation(Vector3::new(0.0, angle, 0.0));
        world.bodies[arm].set_position(rodchain::rapier::convert::na_to_pose(&rotated), false);
        let got = scene
            .joint_position(&world, "shoulder")
            .expect("a revolute joint");
        // f32 storage of the quaternion: ~6e-8 per component, so 1e-6 rad is ample
        assert!((got - angle).abs() < 1e-6, "set {angle}, read {got}");
    }
}

/// The shoulder motor holds the arm against gravity and the forearm's loads: at rest its
/// torque on the arm balances the arm's weight and the rod's base reaction about the
/// shoulder axis.
#[test]
fn the_motor_torque_is_the_torque_on_the_child_about_the_joint_axis() {
    let (mut world, mut rods, scene) = load_file("cantilever_arm.urdf");
    scene
        .set_joint_target(&mut world, "shoulder", -0.5)
        .expect("a motorised joint");
    for _ in 0..120 {
        rods.step(&mut world);
    }
    let shoulder = pose(&world, scene.links["base"]) * Point3::new(0.0, 0.0, 0.1);
    let arm = pose(&world, scene.links["arm"]);
    let gravity = Vector3::new(0.0, 0.0, -9.81);
    let com = arm * Point3::new(0.15, 0.0, 0.0);
    let mut torque: Vector3<f64> = (com - shoulder).cross(&(0.5 * gravity));
    let s = rods
        .by_name("forearm")
        .and_then(|l| l.solution().cloned())
        .expect("solved");
    // the rod's wrench on the arm is minus the base's wrench on the rod, at the base point
    let base_point = s.shape[0];
    torque += (base_point - shoulder).cross(&-s.base_wrench.force) - s.base_wrench.moment;
    let want = -torque.y;
    let got = scene
        .joint_motor_torque(&world, "shoulder")
        .expect("a motor");
    // the arm is at rest after 2 s; the two agree to 4e-7 (measured), f32 leaves ~1e-7
    assert!(
        (got - want).abs() < 1e-5 * want.abs(),
        "motor {got}, statics {want}"
    );
    assert!(
        got < 0.0,
        "lifting against gravity about +y takes a negative torque"
    );
}

/// Bad inputs, each rejected with a message naming the file, element and attribute.
#[path = "urdf_loading/errors.rs"]
mod errors;
/// `rodchain simulate` on the shipped robots.
#[path = "urdf_loading/simulate.rs"]
mod simulate;

/// `damping` on `<rodchain:flexible>` is the rod's Kelvin–Voigt retardation time τ (s): it
/// reaches the link as read (default 0: no dissipation), and a negative one is refused with
/// a message that names the attribute.
#[test]
fn the_rods_declared_damping_is_read_and_a_negative_one_refused() {
    let flexible = |extra: &str| {
        format!(
            r#"<rodchain:flexible link="rod" youngs_modulus="200e9" shear_modulus="80e9" weight="false" {extra}/>"#
        )
    };
    let damping = |text: &str| {
        let (_, rods, scene) = load_text(text).unwrap_or_else(|e| panic!("{e}"));
        rods.get(scene.rods["rod"]).expect("the rod").desc.damping
    };
    assert_eq!(damping(&arm_urdf(&flexible(""), "fixed", CYLINDER)), 0.0);
    assert_eq!(
        damping(&arm_urdf(&flexible(r#"damping="0.02""#), "fixed", CYLINDER)),
        0.02
    );
    let error = load_text(&arm_urdf(&flexible(r#"damping="-1""#), "fixed", CYLINDER))
        .err()
        .expect("a negative damping is refused")
        .to_string();
    assert!(error.contains("damping"), "{error}");
}
