//! Section forces and stresses in a rapier world: the builder's section shape and allowable
//! stress, `RodShape`'s sections, the URDF's `allowable_stress` and section shapes, and
//! `rodchain simulate --sections` with its summary of the rods that exceeded their allowable.

use std::process::Command;

use rapier3d::prelude::{PhysicsWorld, RigidBodyBuilder, Vector};
use rodchain::rapier::{RodLinkBuilder, Rods};
use rodchain::rod::{Material, Rod, Section, SectionShape};
use rodchain::solve::LoadFrame;
use rodchain::urdf::{load_str, UrdfLoadOptions};
use rodchain_reference as reference;
use serde_json::Value;

const MANIPULATOR: &str = include_str!("../../urdf/planar_manipulator.urdf");

/// The manipulator's file with `attributes` added to rod_left's `<rodchain:flexible>`.
fn manipulator_with(attributes: &str) -> String {
    let from = r#"<rodchain:flexible link="rod_left""#;
    assert!(MANIPULATOR.contains(from));
    MANIPULATOR.replace(from, &format!("{from} {attributes}"))
}

#[test]
fn a_clamped_tube_reports_its_sections_and_its_utilisation() {
    let mut world = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -9.81),
        ..PhysicsWorld::default()
    };
    let wall = world.insert_body(RigidBodyBuilder::fixed());
    let tube = SectionShape::Tube {
        outer_radius: 3e-3,
        inner_radius: 2e-3,
    };
    let rod = Rod::new(0.3, Section::circle(1e-3), Material::STEEL);
    let builder = RodLinkBuilder::free(rod, wall)
        .load(Vector::new(2.0, 0.0, 0.0), Vector::ZERO, LoadFrame::World)
        .allowable_stress(250e6)
        .section_shape(tube.clone())
        .segments(30);
    let mut rods = Rods::new();
    let handle = rods.insert(&mut world, builder).expect("inserted");
    rods.step(&mut world);
    let link = rods.get(handle).expect("the link");
    // the shape's section replaced the circle; the allowable set before it is kept
    assert_eq!(link.desc.rod.section, tube.section());
    let shape = link.shape().expect("solved");
    assert_eq!((shape.sections.len(), shape.von_mises.len()), (32, 32));
    let s = link.solution().expect("solved");
    let base = &shape.sections[0];
    assert!((base.force + s.base_wrench.force).norm() < 1e-12);
    assert!((base.moment + s.base_wrench.moment).norm() < 1e-12);
    // at the clamp (base frame = W): the weight compresses the rod along z and the load
    // bends it, so σ_vM = |N|/A + |M| r_o/I on the compressed side (no shear there)
    let peak = link.stress().expect("a shape");
    let (a, i) = (tube.section().area, tube.section().ixx);
    let (f, m) = (s.base_wrench.force, s.base_wrench.moment);
    let exact = f.z.abs() / a + m.xy().norm() * 3e-3 / i;
    assert!(m.z.abs() < 1e-12 * m.norm(), "no torsion: {m:?}");
    assert_eq!(peak.section, 0);
    assert!((peak.stress.von_mises - exact).abs() < 1e-9 * exact);
    let u = link.utilisation().expect("an allowable");
    assert!((u - exact / 250e6).abs() < 1e-12, "utilisation {u}");
}

#[test]
fn the_manipulators_rods_carry_the_fixed_guided_moment_at_their_clamps() {
    let mut world = PhysicsWorld {
        gravity: Vector::ZERO,
        ..PhysicsWorld::default()
    };
    world.integration_parameters.num_solver_iterations = 32;
    world.integration_parameters.num_internal_pgs_iterations = 32;
    let mut rods = Rods::new();
    let text = manipulator_with(r#"allowable_stress="300e6""#);
    let scene = load_str(
        &text,
        "manipulator",
        &mut world,
        &mut rods,
        &UrdfLoadOptions::default(),
    )
    .expect("loads");
    scene.set_joint_target(&mut world, "q1", 0.3).expect("q1");
    for _ in 0..300 {
        rods.step(&mut world);
    }
    let q1 = scene.joint_position(&world, "q1").expect("q1");
    let (r0, h0) = (0.075, 0.08);
    let (x, z) = (r0 * q1.sin(), h0 - r0 * (1.0 - q1.cos()));
    for name in ["rod_left", "rod_right"] {
        let link = rods.by_name(name).expect("the rod");
        let rod = link.desc.rod;
        let exact = reference::guided::fixed_guided_through(rod.bending_stiffness_y(), x, z)
            .expect("closed form");
        let sigma = exact.moment.abs() * 1e-3 / rod.section.iyy;
        // the rods' stress models are the circles of their <cylinder radius="0.001">
        let peak = link.stress().expect("a shape");
        // n = 50: the chain's 7e-5·l, and the platform's ~1e-4 rad tilt under the rods' load
        let rel = (peak.stress.von_mises - sigma).abs() / sigma;
        assert!(
            rel < 2e-3,
            "{name}: σ_vM {:e}, closed form {sigma:e}",
            peak.stress.von_mises
        );
        let at_an_end = peak.section == 0 || peak.section == link.segments + 1;
        assert!(at_an_end, "{name}: peak at section {}", peak.section);
        let u = link.utilisation();
        match name {
            "rod_left" => {
                assert!(u.is_some_and(|u| (u - peak.stress.von_mises / 300e6).abs() < 1e-12))
            }
            _ => assert_eq!(u, None, "rod_right has no allowable stress"),
        }
    }
}

#[test]
fn urdf_stress_attributes_are_checked_naming_the_attribute() {
    let general = MANIPULATOR.replace(
        r#"model="auto" segments="50" weight="false">
    <rodchain:tip type="guide" link="platform" xyz="0 -0.03 0""#,
        r#"model="auto" segments="50" weight="false" allowable_stress="1e8">
    <rodchain:section area="3.14e-6" ixx="7.85e-13" iyy="7.85e-13" izz="1.57e-12"/>
    <rodchain:tip type="guide" link="platform" xyz="0 -0.03 0""#,
    );
    assert_ne!(general, MANIPULATOR);
    let tube = general.replace(
        r#"area="3.14e-6" ixx="7.85e-13" iyy="7.85e-13" izz="1.57e-12""#,
        r#"radius="0.001" inner_radius="0.002""#,
    );
    for (text, attribute) in [
        (general, "allowable_stress"),
        (tube, "inner_radius"),
        (
            manipulator_with(r#"allowable_stress="-1""#),
            "allowable_stress",
        ),
    ] {
        let (mut world, mut rods) = (PhysicsWorld::default(), Rods::new());
        let options = UrdfLoadOptions::default();
        let Err(error) = load_str(&text, "m.urdf", &mut world, &mut rods, &options) else {
            panic!("accepted: the case of `{attribute}`");
        };
        let error = error.to_string();
        assert!(
            error.contains(attribute),
            "`{error}` does not name `{attribute}`"
        );
    }
}

#[test]
fn simulate_sections_records_and_the_summary_names_the_rod_that_exceeded_its_allowable() {
    let dir = std::env::temp_dir().join(format!("rodchain-stresses-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    // the urdf's meshes are none: the file may live anywhere
    let file = dir.join("manipulator.urdf");
    std::fs::write(&file, manipulator_with(r#"allowable_stress="1000e6""#)).expect("written");
    let out = Command::new(env!("CARGO_BIN_EXE_rodchain"))
        .args(["simulate", file.to_str().expect("UTF-8")])
        .args([
            "--target",
            "q1=0.4",
            "--steps",
            "30",
            "--every",
            "30",
            "--sections",
        ])
        .output()
        .expect("runs");
    let stderr = String::from_utf8(out.stderr).expect("UTF-8");
    // exceeding the allowable is reported, and the exit code stays about convergence
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    let line = stderr
        .lines()
        .find(|l| l.contains("EXCEEDS"))
        .unwrap_or_else(|| panic!("no rod exceeded: {stderr}"));
    assert!(
        line.contains("rod_left") && line.contains("first at step"),
        "{line}"
    );
    assert_eq!(stderr.matches("EXCEEDS").count(), 1, "{stderr}");
    let stdout = String::from_utf8(out.stdout).expect("UTF-8");
    let record: Value =
        serde_json::from_str(stdout.lines().last().expect("a record")).expect("JSON");
    for rod in record["rods"].as_array().expect("rods") {
        assert_eq!(rod["sections"].as_array().map(Vec::len), Some(52), "{rod}");
        assert!(rod["stress"]["max_von_mises"]
            .as_f64()
            .is_some_and(|s| s > 1e9));
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A weightless cantilever built with `shape`, its free tip under a dead moment M about W's
/// x (the section's principal x axis: it bends in the y–z plane, M_x = M at every
/// section), after one step; or the insertion's error.
fn bent_by_a_moment(shape: SectionShape, moment: f64) -> Result<(f64, Option<f64>), String> {
    let mut world = PhysicsWorld {
        gravity: Vector::ZERO,
        ..PhysicsWorld::default()
    };
    let wall = world.insert_body(RigidBodyBuilder::fixed());
    let rod = Rod::new(0.3, Section::circle(1e-3), Material::STEEL);
    let builder = RodLinkBuilder::free(rod, wall)
        .weight(false)
        .load(
            Vector::ZERO,
            Vector::new(moment as f32, 0.0, 0.0),
            LoadFrame::World,
        )
        .section_shape(shape)
        .allowable_stress(300e6)
        .segments(20);
    let mut rods = Rods::new();
    let handle = rods
        .insert(&mut world, builder)
        .map_err(|e| e.to_string())?;
    rods.step(&mut world);
    let link = rods.get(handle).expect("the link");
    let peak = link.stress().expect("a shape");
    Ok((peak.stress.von_mises, link.utilisation()))
}

#[test]
fn the_builder_takes_ellipses_and_general_sections_with_their_points() {
    // pure bending: σ = M y/I_xx, largest at the farthest point from the x axis, at every n
    // (the moment is the load's at every section), so only rounding separates them
    let m = f64::from(0.01f32);
    let (a, b) = (1.2e-3, 0.8e-3);
    let ellipse = SectionShape::Ellipse {
        semi_x: a,
        semi_y: b,
    };
    let ixx = std::f64::consts::PI * a * b.powi(3) / 4.0;
    let (vm, u) = bent_by_a_moment(ellipse, m).expect("inserted");
    let exact = m * b / ixx;
    assert!(
        (vm - exact).abs() < 1e-9 * exact,
        "σ_vM {vm:e}, M b/I {exact:e}"
    );
    assert!(u.is_some_and(|u| (u - exact / 300e6).abs() < 1e-12));
    let section = Section::general(2.5e-6, 4e-13, 6e-13, 5e-13);
    let general = SectionShape::General {
        section,
        points: vec![[1e-3, 0.0], [5e-4, -6e-4], [0.0, 8e-4]],
    };
    let (vm, _) = bent_by_a_moment(general, m).expect("inserted");
    let exact = m * 8e-4 / 4e-13;
    assert!(
        (vm - exact).abs() < 1e-9 * exact,
        "σ_vM {vm:e}, M y/I {exact:e}"
    );
    // a shape the case format would reject is rejected at insertion, naming its parameter
    let flat = SectionShape::Ellipse {
        semi_x: 1e-3,
        semi_y: -1.0,
    };
    let error = bent_by_a_moment(flat, m).expect_err("rejected");
    assert!(error.contains("semi_y"), "{error}");
    let nan = SectionShape::General {
        section,
        points: vec![[f64::NAN, 0.0]],
    };
    let error = bent_by_a_moment(nan, m).expect_err("rejected");
    assert!(error.contains("points"), "{error}");
}
