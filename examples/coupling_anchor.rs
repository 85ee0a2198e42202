//! Measures where rapier's motor springs can carry a rod's stiffness: two bodies joined by a cantilever tip stiffness, coupled as `Rods` couples them, with the springs anchored at different points.
//!
//! `cargo run --release --example coupling_anchor`: body B at the tip of a rod along +x from
//! body A, either fixed or free (equal to B); the rod is its linear tip stiffness K (6×6, with the 6EI/L² coupling), its wrench
//! −K·δ applied explicitly at the start of each step and D = (1 + σ)·blockdiag(K) carried by
//! re-anchored joint-motor springs at the anchor (`rodchain::rapier::split`); also a short
//! steel rod between 10 kg bodies, axially much stiffer. B starts with a small velocity; a
//! row is bounded when the energy ½|v|²_M + ½δᵀKδ stays below 10⁶ times its start for 2000
//! steps of 1/60 s. The table is the evidence for the anchor rule in
//! docs/coupling.md: anchors off the point where the rows decouple in the bodies' inverse
//! mass blow up.

use nalgebra::{Isometry3, Matrix3, Matrix6, Translation3, UnitQuaternion, Vector3, Vector6};
use rapier3d::prelude::*;
use rodchain::rapier::convert::{na_to_pose, na_to_vector, pose_to_na, vector_to_na};
use rodchain::rapier::split::{split, Anchor};

/// Where the springs go, from the two bodies' centres of mass (A's, B's).
type AnchorRule = fn(&Vector3<f64>, &Vector3<f64>) -> Vector3<f64>;

/// A rod and the bodies at its ends.
#[derive(Clone, Copy)]
struct Setup {
    name: &'static str,
    /// Length, Young's and shear moduli, radius.
    length: f64,
    youngs: f64,
    shear: f64,
    radius: f64,
    /// Mass and rotational inertia of each body.
    mass: f64,
    inertia: f64,
}

const ALUMINIUM: Setup = Setup {
    name: "aluminium 0.4 m, r = 3 mm; 0.2 kg bodies",
    length: 0.4,
    youngs: 70e9,
    shear: 26e9,
    radius: 3e-3,
    mass: 0.2,
    inertia: 1e-4,
};

const STEEL: Setup = Setup {
    name: "steel 0.1 m, r = 2 mm; 10 kg bodies (a 1 cm ball's inertia)",
    length: 0.1,
    youngs: 200e9,
    shear: 80e9,
    radius: 2e-3,
    mass: 10.0,
    inertia: 4e-4,
};

/// The tip stiffness of a cantilever along +x (twist \[ω; v\] at the tip → wrench \[m; f\]).
fn tip_stiffness(s: &Setup) -> Matrix6<f64> {
    let (e, g, r, l) = (s.youngs, s.shear, s.radius, s.length);
    let i = std::f64::consts::PI * r.powi(4) / 4.0;
    let (ei, ea, gj) = (e * i, e * std::f64::consts::PI * r * r, g * 2.0 * i);
    let mut k = Matrix6::zeros();
    k[(0, 0)] = gj / l;
    k[(1, 1)] = 4.0 * ei / l;
    k[(2, 2)] = 4.0 * ei / l;
    k[(3, 3)] = ea / l;
    k[(4, 4)] = 12.0 * ei / l.powi(3);
    k[(5, 5)] = 12.0 * ei / l.powi(3);
    // m_z = 4EI/L θ_z − 6EI/L² v_y, m_y = 4EI/L θ_y + 6EI/L² v_z
    let c = 6.0 * ei / (l * l);
    k[(2, 4)] = -c;
    k[(4, 2)] = -c;
    k[(1, 5)] = c;
    k[(5, 1)] = c;
    k
}

/// "bounded" after 2000 steps, or the step at which the energy passed 10⁶ times its start.
fn run(setup: &Setup, fixed_a: bool, anchor: AnchorRule, substeps: usize, sweeps: usize) -> String {
    let k = tip_stiffness(setup);
    let l = setup.length;
    let mut w = PhysicsWorld {
        gravity: Vector::ZERO,
        ..PhysicsWorld::default()
    };
    w.integration_parameters.num_solver_iterations = substeps;
    w.integration_parameters.num_internal_pgs_iterations = sweeps;
    let props = MassProperties::new(
        Vector::ZERO,
        setup.mass as f32,
        Vector::splat(setup.inertia as f32),
    );
    let a_body = if fixed_a {
        RigidBodyBuilder::fixed()
    } else {
        RigidBodyBuilder::dynamic()
    };
    let a = w.insert_body(a_body.additional_mass_properties(props).can_sleep(false));
    let b = w.insert_body(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(l as f32, 0.0, 0.0))
            .additional_mass_properties(props)
            .can_sleep(false),
    );
    w.bodies[b].set_linvel(Vector::new(0.0, 0.01, 0.01), true);
    w.bodies[b].set_angvel(Vector::new(0.1, 0.0, 0.0), true);
    let joints: Vec<ImpulseJointHandle> = (0..2)
        .map(|_| {
            w.impulse_joints.insert(
                a,
                b,
                GenericJointBuilder::new(JointAxesMask::empty()).build(),
                true,
            )
        })
        .collect();
    let mut e0 = 0.0;
    for step in 0..2000 {
        let (ga, gb) = (
            pose_to_na(w.bodies[a].position()),
            pose_to_na(w.bodies[b].position()),
        );
        let rest = ga * Isometry3::translation(l, 0.0, 0.0);
        let rot = (gb.rotation * rest.rotation.inverse()).scaled_axis();
        let d = gb.translation.vector - rest.translation.vector;
        let delta = Vector6::new(rot.x, rot.y, rot.z, d.x, d.y, d.z);
        let ra = ga.rotation.to_rotation_matrix().into_inner();
        let mut big = Matrix6::zeros();
        big.fixed_view_mut::<3, 3>(0, 0).copy_from(&ra);
        big.fixed_view_mut::<3, 3>(3, 3).copy_from(&ra);
        let kw = big * k * big.transpose();
        let kinetic = |h: RigidBodyHandle| {
            let body = &w.bodies[h];
            0.1 * vector_to_na(body.linvel()).norm_squared()
                + 0.5e-4 * vector_to_na(body.angvel()).norm_squared()
        };
        let energy =
            0.5 * delta.dot(&(kw * delta)) + kinetic(b) + if fixed_a { 0.0 } else { kinetic(a) };
        if step == 0 {
            e0 = energy;
        }
        if energy.is_nan() || energy >= 1e6 * e0 {
            return format!("unbounded at step {step}");
        }
        let wrench = -kw * delta;
        let (f, m) = (
            Vector3::new(wrench[3], wrench[4], wrench[5]),
            Vector3::new(wrench[0], wrench[1], wrench[2]),
        );
        let (pa, pb) = (ga.translation.vector, gb.translation.vector);
        for (h, force, torque) in [(b, f, m), (a, -f, -m - (pb - pa).cross(&f))] {
            let body = &mut w.bodies[h];
            body.reset_forces(true);
            body.reset_torques(true);
            body.add_force(na_to_vector(&force), true);
            body.add_torque(na_to_vector(&torque), true);
        }
        let Some(s) = split(&kw, &pb, Anchor::At(anchor(&pa, &pb)), true) else {
            return "no split".into();
        };
        let frame = |axes: &Matrix3<f64>| {
            Isometry3::from_parts(
                Translation3::from(s.anchor),
                UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(
                    *axes,
                )),
            )
        };
        let rows = [
            (
                joints[0],
                s.angular_axes,
                s.angular,
                [JointAxis::AngX, JointAxis::AngY, JointAxis::AngZ],
            ),
            (
                joints[1],
                s.linear_axes,
                s.linear,
                [JointAxis::LinX, JointAxis::LinY, JointAxis::LinZ],
            ),
        ];
        for (handle, axes, stiffness, names) in rows {
            let f = frame(&axes);
            let Some(joint) = w.impulse_joints.get_mut(handle, true) else {
                continue;
            };
            joint.data.set_local_frame1(na_to_pose(&(ga.inverse() * f)));
            joint.data.set_local_frame2(na_to_pose(&(gb.inverse() * f)));
            for (i, axis) in names.iter().enumerate() {
                if stiffness[i] > 0.0 {
                    joint.data.set_motor_model(*axis, MotorModel::ForceBased);
                    joint
                        .data
                        .set_motor_position(*axis, 0.0, stiffness[i] as f32, 0.0);
                }
            }
        }
        w.step();
    }
    "bounded".into()
}

fn main() {
    let anchors: [(&str, AnchorRule); 4] = [
        ("B's centre of mass (the tip)", |_, b| *b),
        ("1 mm inside the rod from B's centre of mass", |a, b| {
            b + (a - b).normalize() * 1e-3
        }),
        ("the middle (the elastic centre)", |a, b| (a + b) * 0.5),
        ("A's centre of mass (the base)", |a, _| *a),
    ];
    println!("| rod and bodies | A | anchor | 4 substeps × 1 sweep | 32 × 8 |");
    println!("|---|---|---|---|---|");
    for setup in [ALUMINIUM, STEEL] {
        for (fixed, a_name) in [(true, "fixed"), (false, "free, as B")] {
            for (name, rule) in &anchors {
                println!(
                    "| {} | {a_name} | {name} | {} | {} |",
                    setup.name,
                    run(&setup, fixed, *rule, 4, 1),
                    run(&setup, fixed, *rule, 32, 8)
                );
            }
        }
    }
}
