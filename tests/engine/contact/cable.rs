//! The cable scene `urdf/cable_on_table.urdf` (run by `examples/cable_on_table.rs`): a 1 m
//! cable (n = 100) lying on a table, lifted and dragged by its gripper with friction. Its
//! weight is carried by the gripper and the table together, the lifted part touches nothing,
//! the lying part rests on the table's top, and while the cable slides after the gripper the
//! table's friction on it is μ times its push (Coulomb's law at the cone's edge).

#[path = "../../../examples/scenes/cable_cycle.rs"]
mod cable_cycle;

use std::path::Path;

use rapier3d::prelude::{PhysicsWorld, Vector};
use rodchain::rapier::Rods;
use rodchain::urdf::{load, UrdfLoadOptions};

use cable_cycle::{targets, CYCLE};

/// The cable's contact radius \[m\] (its `<collision>` cylinder).
const RADIUS: f64 = 0.004;

/// μ of the cable, combined with the table's 0.5 by the rod's rule `Min`.
const FRICTION: f64 = 0.3;

/// What `steps` steps of the gripper's lift-and-drag did.
#[derive(Debug, Default)]
struct Run {
    failed: usize,
    /// |gripper + table − weight| / weight, the largest over the steps.
    imbalance: f64,
    /// The largest |f_x| / f_z of the table's total force while the gripper drags outwards.
    sliding_ratio: Vec<f64>,
    /// The lowest and highest centreline point in contact, less the radius.
    depth: (f64, f64),
    /// Contacts at centreline points more than 1 cm above the table.
    lifted_contacts: usize,
}

fn run(steps: usize) -> Run {
    let mut world = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -9.81),
        ..PhysicsWorld::default()
    };
    world.integration_parameters.num_solver_iterations = 4;
    world.integration_parameters.num_internal_pgs_iterations = 4;
    let mut rods = Rods::new();
    rods.iteration_budget = 160;
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf/cable_on_table.urdf");
    let scene = load(&path, &mut world, &mut rods, &UrdfLoadOptions::default())
        .expect("the shipped scene loads");
    let link = rods
        .handle("cable")
        .and_then(|h| rods.get_mut(h))
        .expect("the cable");
    link.desc.contact.as_mut().expect("it collides").friction = FRICTION;
    let rod = &link.desc.rod;
    let weight = rod.material.density * rod.section.area * rod.length * 9.81;
    let dt = f64::from(world.integration_parameters.dt);
    let mut out = Run {
        depth: (f64::INFINITY, f64::NEG_INFINITY),
        ..Run::default()
    };
    for step in 1..=steps {
        let t = step as f64 * dt;
        let (drag, lift) = targets(t);
        scene
            .set_joint_target(&mut world, "drag", drag)
            .expect("drag");
        scene
            .set_joint_target(&mut world, "lift", lift)
            .expect("lift");
        out.failed += rods.step(&mut world).failed;
        let cable = rods.by_name("cable").expect("the cable");
        let Some(s) = cable.solution() else { continue };
        let mut table = nalgebra::Vector3::zeros();
        for c in &cable.contacts {
            table += c.contact.force;
            let z = c.contact.rod_point.z - RADIUS;
            out.depth = (out.depth.0.min(z), out.depth.1.max(z));
            if c.contact.rod_point.z > 0.01 + RADIUS {
                out.lifted_contacts += 1;
            }
        }
        let up = s.base_wrench.force.z;
        out.imbalance = out.imbalance.max((up + table.z - weight).abs() / weight);
        // dragging out and already lifted: the lying part slides after the gripper
        let phase = (t % CYCLE) / CYCLE;
        if (0.3..0.45).contains(&phase) && table.z > 0.0 {
            out.sliding_ratio.push(table.x.abs() / table.z);
        }
    }
    out
}

/// Lifted and dragged out, the cable's weight goes to the gripper and the table (to 1e-6:
/// the solve's residual), it lies on the table's top to the contact law's compliance, and
/// the lying part slides after the gripper with the table's friction at μ f_n.
#[test]
fn a_cable_dragged_along_a_table_slides_at_coulombs_limit() {
    let r = run(240);
    assert_eq!(r.failed, 0, "{r:?}");
    assert!(r.imbalance < 1e-6, "{r:?}");
    assert!(r.depth.0 > -1e-4 && r.depth.1 < 1e-4, "{r:?}");
    assert_eq!(r.lifted_contacts, 0, "{r:?}");
    assert!(!r.sliding_ratio.is_empty());
    for ratio in &r.sliding_ratio {
        assert!(
            (ratio - FRICTION).abs() < 1e-3 * FRICTION,
            "{ratio} vs {FRICTION}"
        );
    }
}

/// Issue 19's scene: 10⁴ steps (21 cycles, 1.8 min of simulated time) without a failed rod
/// step (about 100 s in release).
#[test]
#[ignore = "10⁴ steps of an n = 100 cable in contact: run with --ignored"]
fn a_cable_dragged_and_lifted_ten_thousand_steps_never_fails() {
    let r = run(10_000);
    assert_eq!(r.failed, 0, "{r:?}");
    assert!(r.imbalance < 1e-6, "{r:?}");
    assert_eq!(r.lifted_contacts, 0, "{r:?}");
}
