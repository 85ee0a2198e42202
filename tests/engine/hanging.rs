//! A heavy rod hanging between two grippers by ball joints: `RodLinkBuilder::pin` with a
//! pinned base, against the heavy-elastica shooting of `rodchain-reference`.

use rapier3d::prelude::{PhysicsWorld, Pose, RigidBodyBuilder, RigidBodyHandle, Vector};
use rodchain::math::Wrench;
use rodchain::rapier::{RodHandle, RodLinkBuilder, Rods};
use rodchain::rod::{ElementModel, Material, Rod, Section};
use rodchain_reference::kirchhoff::{Rod as KRod, ShootOptions};
use rodchain_reference::pinned::{hanging_between_pins, HangingRod};

/// The catenary rod of these tests: L = 1 m, r = 1 cm, ρ = 1000 kg/m³, E = 1 MPa.
fn catenary_rod() -> Rod {
    Rod::new(
        1.0,
        Section::circle(0.01),
        Material {
            youngs_modulus: 1e6,
            shear_modulus: 1e6 / 3.0,
            density: 1000.0,
        },
    )
}

/// The rod on ball joints from body `a` (its base, leaving along +x turned 0.5 rad down: the
/// pin's first guess) to body `b`, at n elements.
fn hang(
    w: &mut PhysicsWorld,
    a: RigidBodyHandle,
    b: RigidBodyHandle,
    n: usize,
) -> (Rods, RodHandle) {
    let along_x = Pose::from_parts(
        Vector::ZERO,
        rapier3d::prelude::Rotation::from_scaled_axis(Vector::new(
            0.0,
            std::f32::consts::FRAC_PI_2 + 0.5,
            0.0,
        )),
    );
    let mut rods = Rods::new();
    let h = rods
        .insert(
            w,
            RodLinkBuilder::pin(catenary_rod(), a, b)
                .pinned_base()
                .base_frame(along_x)
                .tip_frame(Pose::IDENTITY)
                .model(ElementModel::ThinExtensible)
                .segments(n),
        )
        .expect("inserts");
    (rods, h)
}

/// The heavy elastica between pins `span` apart (chord along z, gravity along −x in the
/// reference's frame), for the catenary rod under g.
fn heavy_elastica(span: f64, g: f64) -> HangingRod {
    let rod = catenary_rod();
    let (ei, ea) = (
        rod.bending_stiffness_y(),
        rod.material.youngs_modulus * rod.section.area,
    );
    let krod = KRod::isotropic(1.0, ei, rod.torsional_stiffness())
        .and_then(|r| r.with_strains(ea, f64::INFINITY, f64::INFINITY))
        .expect("rod");
    hanging_between_pins(
        &krod,
        rod.mass_per_length() * g,
        span,
        2,
        &ShootOptions::default(),
    )
    .expect("shooting")
}

/// One `Rods::step`, which must not fail (the link's error in the message).
fn step_converged(rods: &mut Rods, w: &mut PhysicsWorld, h: RodHandle, step: usize) {
    let report = rods.step(w);
    assert_eq!(
        report.failed,
        0,
        "step {step}: {:?}",
        rods.get(h).and_then(|l| l.last_error.clone())
    );
}

/// The settled link between pins `span` apart at n elements: no moment at its base pin, and
/// the heavy elastica's sag to the discretisation error at n = 40 (1.2e-3 of L). The base
/// reaction, the rod's weight and the reference, for the caller's further checks.
fn hangs_as_the_heavy_elastica(
    rods: &Rods,
    h: RodHandle,
    span: f64,
    g: f64,
    n: usize,
) -> (Wrench, f64, HangingRod) {
    let rod = catenary_rod();
    let link = rods.get(h).expect("link");
    let s = link.solution().expect("solved");
    let weight = rod.mass_per_length() * g * rod.length;
    let base = link.base_reaction().expect("base");
    assert!(base.moment.norm() < 1e-8 * weight, "{base:?}");
    let exact = heavy_elastica(span, g);
    let sag = s.shape[n / 2].z - exact.centreline[1].x;
    assert!(sag.abs() < 1.2e-3, "sag error {sag:e}");
    (base, weight, exact)
}

/// The catenary rod (L = 1 m, r = 1 cm, ρ = 1000 kg/m³, E = 1 MPa) on ball
/// joints at two fixed grippers 0.9 m apart, gravity −z: every step converges, the rod puts
/// no moment on either gripper, the grippers carry its weight (to f32 gravity), and its
/// sag and pin forces are the heavy elastica's (reference frame: chord along z, gravity
/// along −x, mapped to chord x, up z) to the discretisation error at n = 40 (the solver's
/// 1/n² constant ≈ 1.9, `tests/base/pinned.rs`: 1.2e-3 of L or of wL).
#[test]
fn a_heavy_rod_on_two_ball_joints_hangs_as_the_heavy_elastica() {
    let g = 9.81;
    let mut w = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -g as f32),
        ..PhysicsWorld::default()
    };
    let span = 0.9;
    let a = w.insert_body(RigidBodyBuilder::fixed());
    let b =
        w.insert_body(RigidBodyBuilder::fixed().translation(Vector::new(span as f32, 0.0, 0.0)));
    let n = 40;
    let (mut rods, h) = hang(&mut w, a, b, n);
    for step in 0..20 {
        step_converged(&mut rods, &mut w, h, step);
    }
    let (base, weight, exact) = hangs_as_the_heavy_elastica(&rods, h, span, g, n);
    let tip = rods.get(h).and_then(|l| l.tip_reaction()).expect("tip");
    assert!(tip.moment.norm() < 1e-8 * weight, "{tip:?}");
    assert!(
        ((base.force + tip.force).z + weight).abs() < 1e-6 * weight,
        "{base:?} {tip:?}"
    );
    // the support's force on the rod, reference (x up, z chord) to world (z up, x chord)
    let f = exact.base_force;
    let support = -base.force;
    let force = ((support.x - f.z).powi(2) + (support.z - f.x).powi(2)).sqrt() / weight;
    assert!(force < 1.2e-3, "base force {support:?} against {f:?}");
}

/// A rod on a shelf bracket, its base pinned by `<rodchain:base type="pin"/>`.
fn bracket(base: &str) -> String {
    format!(
        r#"<?xml version="1.0"?>
<robot name="bracket" xmlns:rodchain="https://rodchain.dev/urdf/1">
  <link name="bracket"><inertial><mass value="1"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial></link>
  <link name="rod"><visual><geometry><cylinder radius="0.001" length="0.3"/></geometry></visual></link>
  <joint name="mount" type="fixed"><parent link="bracket"/><child link="rod"/><origin xyz="0 0 1" rpy="0 1.5707963267948966 0"/></joint>
  <rodchain:flexible link="rod" youngs_modulus="200e9" shear_modulus="80e9" density="7850" segments="20">
    {base}<rodchain:tip type="free"/>
  </rodchain:flexible>
</robot>"#
    )
}

/// `<rodchain:base type="pin">` reaches the link: the rod, mounted level, hangs from its
/// pin straight down (its tip L below the pin, exactly for the straight hanging rod) and
/// puts no moment on the bracket; an unknown type, and a guide's attribute on a pin, are
/// refused naming the attribute.
#[test]
fn a_urdf_pinned_base_lets_the_rod_hang_from_its_bracket() {
    use rodchain::solve::BaseCondition;
    use rodchain::urdf::{load_str, UrdfLoadOptions};
    let load = |text: &str| {
        let mut world = PhysicsWorld {
            gravity: Vector::new(0.0, 0.0, -9.81),
            ..PhysicsWorld::default()
        };
        let mut rods = Rods::new();
        load_str(
            text,
            "bracket.urdf",
            &mut world,
            &mut rods,
            &UrdfLoadOptions::default(),
        )
        .map(|scene| (world, rods, scene))
    };
    let (mut world, mut rods, scene) =
        load(&bracket(r#"<rodchain:base type="pin"/>"#)).unwrap_or_else(|e| panic!("{e}"));
    let h = scene.rods["rod"];
    assert_eq!(rods.get(h).expect("rod").desc.base_hold, BaseCondition::Pin);
    for _ in 0..5 {
        assert_eq!(rods.step(&mut world).failed, 0);
    }
    let link = rods.get(h).expect("rod");
    let s = link.solution().expect("solved");
    let drop = s.shape[0] - s.tip.translation.vector;
    assert!(
        (drop.coords - nalgebra::Vector3::new(0.0, 0.0, 0.3)).norm() < 1e-6,
        "{drop:?}"
    );
    assert!(link.base_reaction().expect("base").moment.norm() < 1e-9);
    for (base, attribute) in [
        (r#"<rodchain:base type="ball"/>"#, "type"),
        (r#"<rodchain:base type="pin" axis="1 0 0"/>"#, "axis"),
    ] {
        let error = load(&bracket(base)).err().expect("refused").to_string();
        assert!(error.contains(attribute), "{base}: {error}");
    }
}

/// The same rod between two kinematic grippers that move for `steps` steps at 60 Hz (the
/// right one swings its span between 0.8 and 0.95 m and lifts by up to 5 cm, period 2 s,
/// then both come back to rest 0.9 m apart): every step converges, and once back at rest
/// for 2 s the rod hangs as the heavy elastica again (the tolerances of the fixed test).
fn moving_grippers(steps: usize) {
    let g = 9.81;
    let dt = 1.0 / 60.0;
    let mut w = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -g as f32),
        ..PhysicsWorld::default()
    };
    w.integration_parameters.dt = dt as f32;
    let span = 0.9;
    let a = w.insert_body(RigidBodyBuilder::kinematic_position_based());
    let b = w.insert_body(
        RigidBodyBuilder::kinematic_position_based().translation(Vector::new(
            span as f32,
            0.0,
            0.0,
        )),
    );
    let n = 40;
    let (mut rods, h) = hang(&mut w, a, b, n);
    let rest = 120;
    for step in 0..steps + rest {
        let t = (step + 1) as f64 * dt;
        let (x, z) = if step < steps {
            let phase = std::f64::consts::TAU * t / 2.0;
            let fade = (std::f64::consts::PI * step as f64 / steps as f64).sin();
            (
                span + 0.075 * fade * phase.sin() - 0.025 * fade,
                0.05 * fade * phase.cos().abs(),
            )
        } else {
            (span, 0.0)
        };
        if let Some(body) = w.bodies.get_mut(b) {
            body.set_next_kinematic_translation(Vector::new(x as f32, 0.0, z as f32));
        }
        step_converged(&mut rods, &mut w, h, step);
    }
    hangs_as_the_heavy_elastica(&rods, h, span, g, n);
}

/// [`moving_grippers`] for 10 s of motion.
#[test]
fn a_heavy_rod_between_moving_grippers_on_ball_joints_stays_converged() {
    moving_grippers(600);
}

/// [`moving_grippers`] for 10⁴ steps (about 2.8 min of motion).
#[test]
#[ignore = "10⁴ steps: about 20 s"]
fn a_heavy_rod_between_moving_grippers_runs_ten_thousand_steps_without_a_failed_step() {
    moving_grippers(10_000);
}
