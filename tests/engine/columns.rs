//! A rod pushed beyond its Euler load inside a scene: a clamped glass-fibre column whose tip
//! is clamped to a slider that a soft position motor pulls down. A perfect column under a
//! warm Newton step stays straight (an equilibrium, but unstable past 4π²EI/L²); the engine
//! judges a rod's stability whenever it carries more than the least Euler load and takes the
//! stable branch, so the column buckles as a real one does, into the first clamped–clamped
//! elastica.

use rapier3d::prelude::{PhysicsWorld, Vector};
use rodchain::rapier::Rods;
use rodchain::solve::Stability;
use rodchain::urdf::{load_str, UrdfLoadOptions};
use rodchain_reference as reference;

/// The slider's motor: k = 100 N/m towards z = −0.25 m below the straight rod's tip, which
/// would take 25 N = 1.3·P_cr straight.
const COLUMN: &str = r#"<?xml version="1.0"?>
<robot name="column" xmlns:rodchain="https://rodchain.dev/urdf/1">
  <link name="base">
    <inertial><mass value="5"/><inertia ixx="1e-2" ixy="0" ixz="0" iyy="1e-2" iyz="0" izz="1e-2"/></inertial>
  </link>
  <link name="rod">
    <visual><origin xyz="0 0 0.15"/><geometry><cylinder radius="0.001" length="0.3"/></geometry></visual>
  </link>
  <joint name="rodclamp" type="fixed">
    <parent link="base"/><child link="rod"/><origin xyz="0 0 0"/>
  </joint>
  <link name="slider">
    <inertial><mass value="0.2"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>
  </link>
  <joint name="z" type="prismatic">
    <parent link="base"/><child link="slider"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-0.3" upper="0.1" effort="100" velocity="1"/>
  </joint>
  <rodchain:motor joint="z" type="position" stiffness="100" damping="10" target="0"/>
  <rodchain:flexible link="rod" youngs_modulus="56e9" shear_modulus="21.5e9" density="0" weight="false" segments="50">
    <rodchain:tip type="clamp" link="slider"/>
  </rodchain:flexible>
</robot>"#;

/// The first clamped–clamped mode with chord D: four cantilever quarter-waves, modulus k
/// from D/L = 2E(k)/K(k) − 1, compression P = EI(4K(k)/L)² (Frisch-Fay, *Flexible Bars*).
fn clamped_elastica_force(ei: f64, l: f64, chord: f64) -> f64 {
    let complete = |k: f64| reference::elliptic::complete_agm((1.0 - k * k).sqrt());
    let k = reference::brent(
        |k| {
            let (kk, ek) = complete(k);
            2.0 * ek / kk - 1.0 - chord / l
        },
        1e-9,
        0.9,
        1e-15,
        "modulus",
    )
    .expect("the modulus");
    ei * (4.0 * complete(k).0 / l).powi(2)
}

/// The slider pulled down over 3 s, then held: the column buckles (no imperfection in the
/// scene: the engine's stability check does it), settles stable on the elastica — its
/// compression, from the motor law, within 1 % of the clamped elastica's at the chord the
/// slider reached — and the steps that fail are only those at the bifurcation itself, where
/// the straight rod's Newton matrix is singular (at most a handful, none after it).
#[test]
fn a_column_pushed_past_its_euler_load_buckles_onto_the_stable_elastica() {
    let dt = 1.0 / 60.0;
    let mut world = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, 0.0),
        ..PhysicsWorld::default()
    };
    world.integration_parameters.dt = dt as f32;
    world.integration_parameters.num_solver_iterations = 32;
    world.integration_parameters.num_internal_pgs_iterations = 8;
    let mut rods = Rods::new();
    let scene = load_str(
        COLUMN,
        "column.urdf",
        &mut world,
        &mut rods,
        &UrdfLoadOptions::default(),
    )
    .expect("the column loads");
    let (mut failed, mut last_failed) = (0, 0);
    for step in 1..=900 {
        let t = (step - 1) as f64 * dt;
        scene
            .set_joint_target(&mut world, "z", -0.25 * (t / 3.0).min(1.0))
            .expect("the motor");
        let report = rods.step(&mut world);
        if report.failed > 0 {
            failed += 1;
            last_failed = step;
        }
    }
    assert!(failed <= 6, "{failed} failed steps");
    assert!(
        last_failed < 300,
        "a step failed at {last_failed}, after the ramp"
    );
    let link = rods.by_name("rod").expect("the rod");
    let s = link.solution().expect("solved");
    let z = scene.joint_position(&world, "z").expect("the slider");
    let rod = &link.desc.rod;
    let (ei, l) = (rod.bending_stiffness_y(), rod.length);
    let expected = clamped_elastica_force(ei, l, l + z);
    let compression = -s.tip_wrench.force.z;
    assert!(
        (compression - expected).abs() < 1e-2 * expected,
        "compression {compression} N, the elastica at chord {} m: {expected} N",
        l + z
    );
    // the motor law: its force is k·(target − z), what the rod pushes back with
    assert!(
        (100.0 * (-0.25 - z) + compression).abs() < 2e-2 * compression,
        "the motor's {} N against the rod's {compression} N",
        100.0 * (-0.25 - z)
    );
    let bow = s.shape.iter().map(|p| p.x.hypot(p.y)).fold(0.0, f64::max);
    assert!(bow > 0.1 * l, "buckled: the middle is {bow} m off the axis");
    assert!(
        matches!(s.report.stability, Stability::Stable { .. }),
        "{:?}",
        s.report.stability
    );
}
