//! The implicit part of the coupling: joint-motor springs between a rod's base and tip
//! bodies that carry the rod's tangent stiffness \[design §9\].
//!
//! Each step the rod's end wrenches W(g_n) are applied explicitly and a positive
//! semidefinite majorant D ⪰ K of the linearisation, −D (g − g_n), implicitly, by
//! ForceBased position motors on generic joints between the two bodies, re-anchored each
//! step so that their frames coincide at the current poses (see `split` for why D ⪰ K
//! makes the step stable for any mass and time step). Three facts about rapier, measured
//! (`docs/coupling.md`), fix where and how the springs go:
//!
//! 1. **The anchor.** rapier solves a joint's motor rows one at a time (projected
//!    Gauss–Seidel, no orthogonalisation for motors). Rows are independent, and each row's
//!    implicit spring exact, only where linear and angular rows decouple in the bodies'
//!    inverse mass: at the point c with Σ_b (c − com_b)^ I_b⁻¹ = 0. For a body held by a
//!    fixed or kinematic base that is the body's centre of mass; for two free bodies of equal
//!    inertia, the middle. Anchored elsewhere (the rod's middle or base with a fixed base, the
//!    tip between two free bodies), the springs blew up within 5 to 71 steps at rapier's
//!    default 4 substeps × 1 sweep (`examples/coupling_anchor.rs`). A body that other joints
//!    also hold (a link of an arm) counts as immovable here: its own inertia is not what its
//!    rows see. When neither body moves freely (both held by joints, or one fixed and the
//!    other held), no point decouples the rows, and the springs go to the rod's elastic
//!    centre (`split::Anchor::ElasticCentre`), where K is nearly block diagonal.
//! 2. **Always D ⪰ K.** The blocks are inflated by 1 + σ, σ the coupling left at the
//!    anchor, wherever the springs go. Without it the stiff coupling of a rod anchored off its
//!    axis is simply dropped: two 0.3 kg arms on revolute motors joined by a taut glass-fibre
//!    rod, anchored at an arm's centre of mass 5 cm off the rod (σ = 0.999), carried about
//!    half the rod's axial stiffness implicitly, and the tension swung between 0 and twice its
//!    static value on alternate steps (`tests/engine/held_ends.rs`, `docs/coupling.md`).
//! 3. **The axial spring turns with the rod.** A joint's linear motors act along axes fixed
//!    in the first body. A rod's axial stiffness (EA/L, often 10⁶ N/m and more) along such
//!    an axis lets its tip swing sideways at constant axial coordinate, which the real rod
//!    can only do by stretching by 0.6·u²/L (the shortening of a bent cantilever or guided
//!    beam under a lateral tip displacement u); the next step's explicit tension then
//!    catapults the bodies. So the stiffest translational direction, when it is far stiffer
//!    than the others and lies along the rod's chord, becomes a distance spring (rapier's
//!    coupled linear axes) from a pivot R = chord/1.2 behind the anchor: its tip path has the
//!    rod's own curvature 1/R to second order.
//! 4. Directions the tip is free in (a pin's rotations, a guide's axis) get no motor: a
//!    zero-stiffness motor would lock the axis.

use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use rapier3d::prelude::{
    GenericJointBuilder, ImpulseJointHandle, JointAxesMask, JointAxis, MotorModel, PhysicsWorld,
    RigidBody, RigidBodyHandle,
};

use super::convert::{na_to_pose, pose_to_na, rotation_to_na, vector_to_na};
use super::link::RodLink;
use super::split::{split, Anchor, SplitStiffness};
use crate::math::so3::hat;

/// The `user_data` of the joints the rods insert, so that they are not taken for joints
/// that hold a body.
pub(crate) const SPRING_TAG: u128 = 0x726f_6463_6861_696e_5f73_7072_696e_6700;

/// Whether a joint's `user_data` marks it as one the rods inserted (a spring, a rider's
/// fixed joint).
pub(crate) fn is_rods_joint(user_data: u128) -> bool {
    user_data == SPRING_TAG || user_data == super::rider::RIDER_TAG
}

/// A translational stiffness this many times the next one is the rod's axial direction.
const AXIAL_DOMINANCE: f64 = 10.0;

const ANGULAR: [JointAxis; 3] = [JointAxis::AngX, JointAxis::AngY, JointAxis::AngZ];
const LINEAR: [JointAxis; 3] = [JointAxis::LinX, JointAxis::LinY, JointAxis::LinZ];

/// Whether joints other than the rods' own (their springs, a condensed rider's fixed joint)
/// hold a body (an impulse joint, or a place in a multibody).
pub(crate) fn held_by_joints(world: &PhysicsWorld, handle: RigidBodyHandle) -> bool {
    world
        .impulse_joints
        .attached_joints(handle)
        .any(|(_, _, _, j)| !is_rods_joint(j.data.user_data))
        || world.multibody_joints.rigid_body_link(handle).is_some()
}

/// A dynamic body's inverse mass and world inverse inertia tensor, as rapier's rows see
/// it (the free body's, whatever joints also hold it); zero for a fixed or kinematic body.
fn free_inverse_mass(b: &RigidBody) -> (f64, Matrix3<f64>) {
    if !b.is_dynamic() {
        return (0.0, Matrix3::zeros());
    }
    let props = b.mass_properties().local_mprops;
    let local = props.reconstruct_inverse_inertia_matrix();
    let m = Matrix3::from_column_slice(&local.to_cols_array().map(f64::from));
    let r = rotation_to_na(*b.rotation())
        .to_rotation_matrix()
        .into_inner();
    (f64::from(props.inv_mass), r * m * r.transpose())
}

/// A body's world inverse inertia tensor for the anchor rule: zero for a fixed or
/// kinematic body and for one that joints other than the rods' springs also hold.
fn row_inverse_inertia(
    world: &PhysicsWorld,
    handle: RigidBodyHandle,
    b: &RigidBody,
) -> Matrix3<f64> {
    if held_by_joints(world, handle) {
        return Matrix3::zeros();
    }
    free_inverse_mass(b).1
}

/// k·w of the spring rows that carry the rod's load at `anchor` (point 1 of the module
/// docs): along the end force's direction f̂, k = Σ_i k_i (n_i·f̂)² over the translational
/// springs (axes n_i) and w = Σ_b 1/m_b + (r_b × f̂)ᵀ I_b⁻¹ (r_b × f̂), r_b = anchor − com_b;
/// about the end moment's direction at the anchor likewise; the larger, over the free
/// bodies' masses rapier's rows use. A stiff row that carries no load (a slack rod's axial
/// spring) does not count: what rapier leaves unconverged is a part of the load.
fn loaded_row_rate(
    bodies: [&RigidBody; 2],
    split: &SplitStiffness,
    linear: &[f64; 3],
    force: &Vector3<f64>,
    moment: &Vector3<f64>,
) -> f64 {
    let along = |axes: &Matrix3<f64>, k: &[f64; 3], d: &Vector3<f64>| {
        (0..3)
            .map(|i| k[i] * axes.column(i).dot(d).powi(2))
            .sum::<f64>()
    };
    let unit = |v: &Vector3<f64>| v.try_normalize(1e-12).unwrap_or_else(Vector3::zeros);
    let (f, m) = (unit(force), unit(moment));
    let (mut w_linear, mut w_angular) = (0.0, 0.0);
    for b in bodies {
        let (inv_m, inv_i) = free_inverse_mass(b);
        let arm = (split.anchor - vector_to_na(b.center_of_mass())).cross(&f);
        w_linear += inv_m + arm.dot(&(inv_i * arm));
        w_angular += m.dot(&(inv_i * m));
    }
    let k_linear = along(&split.linear_axes, linear, &f);
    let k_angular = along(&split.angular_axes, &split.angular, &m);
    let rate = (k_linear * w_linear).max(k_angular * w_angular);
    if rate.is_finite() {
        rate
    } else {
        0.0
    }
}

/// The point c where the spring rows decouple in the bodies' inverse mass,
/// Σ_b (c − com_b)^ I_b⁻¹ = 0 (least squares; point 1 of the module docs); `None` when
/// neither body moves freely.
fn anchor_point(
    world: &PhysicsWorld,
    handles: [RigidBodyHandle; 2],
    bodies: [&RigidBody; 2],
) -> Option<Vector3<f64>> {
    let mut p = Matrix3::zeros();
    let mut q = Matrix3::zeros();
    for (h, b) in handles.into_iter().zip(bodies) {
        let inv = row_inverse_inertia(world, h, b);
        p += inv;
        q += hat(&vector_to_na(b.center_of_mass())) * inv;
    }
    let mut g = nalgebra::SMatrix::<f64, 9, 3>::zeros();
    for k in 0..3 {
        let column = hat(&Vector3::ith(k, 1.0)) * p;
        g.column_mut(k).copy_from_slice(column.as_slice());
    }
    let rhs = nalgebra::SVector::<f64, 9>::from_column_slice(q.as_slice());
    let svd = nalgebra::SVD::new(g, true, true);
    let max = svd.singular_values.max();
    if !(max > 0.0 && max.is_finite()) {
        return None;
    }
    svd.solve(&rhs, 1e-9 * max)
        .ok()
        .map(|c| c.into_owned())
        .filter(|c| c.iter().all(|v| v.is_finite()))
}

/// The effective mass and rotational inertia of the two bodies in series at `anchor` (a
/// fixed or kinematic body counts as infinitely heavy), for the springs' damping.
fn series_mass(bodies: [&RigidBody; 2], anchor: &Vector3<f64>) -> (f64, f64) {
    let one = |b: &RigidBody| {
        if !b.is_dynamic() {
            return (f64::INFINITY, f64::INFINITY);
        }
        let m = f64::from(b.mass());
        let i = f64::from(
            b.mass_properties()
                .local_mprops
                .principal_inertia()
                .max_element(),
        );
        (
            m,
            i + m * (vector_to_na(b.center_of_mass()) - anchor).norm_squared(),
        )
    };
    let series = |a: f64, b: f64| {
        let v = if a.is_infinite() {
            b
        } else if b.is_infinite() {
            a
        } else {
            a * b / (a + b)
        };
        if v.is_finite() && v > 0.0 {
            v
        } else {
            f64::MIN_POSITIVE
        }
    };
    let (a, b) = (one(bodies[0]), one(bodies[1]));
    (series(a.0, b.0), series(a.1, b.1))
}

fn frame_at(point: &Vector3<f64>, axes: &Matrix3<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(*point),
        UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(*axes)),
    )
}

/// Creates or re-anchors a link's springs from its last solution's tip stiffness. Called
/// only after a successful solve: after a failed one the springs keep their frames, so
/// that they pull the bodies back towards the last good configuration.
pub(crate) fn update(world: &mut PhysicsWorld, link: &mut RodLink, damping_ratio: f64) {
    let (Some(solution), Some(tip_body)) = (link.solution(), link.desc.tip.body()) else {
        return;
    };
    let Some(k) = solution.tip_stiffness else {
        return;
    };
    let base_body = link.desc.base.body;
    let (Some(b1), Some(b2)) = (world.bodies.get(base_body), world.bodies.get(tip_body)) else {
        return;
    };
    let tip = solution.tip.translation.vector;
    // the rod's declared structural damping, C = τK, on each spring row
    let retardation = link.desc.damping;
    // point 1: where the rows decouple in the bodies' inverse mass, else the elastic centre;
    // point 2: inflated to D ⪰ K wherever the springs go
    let decoupling = anchor_point(world, [base_body, tip_body], [b1, b2]);
    let anchor = match decoupling {
        Some(c) => Anchor::At(c),
        None => Anchor::ElasticCentre {
            reach: link.desc.rod.length,
        },
    };
    let Some(split) = split(&k, &tip, anchor, true) else {
        return;
    };
    let (mass, inertia) = series_mass([b1, b2], &split.anchor);
    let (pose1, pose2) = (pose_to_na(b1.position()), pose_to_na(b2.position()));
    let mut linear = split.linear;
    // point 3: the axial direction as a distance spring from a pivot behind the anchor
    let mut order = [0usize, 1, 2];
    order.sort_by(|a, b| linear[*b].total_cmp(&linear[*a]));
    let chord = tip - solution.shape.first().map_or(tip, |p| p.coords);
    let mut axial = None;
    let n = split.linear_axes.column(order[0]).into_owned();
    // the load at the anchor: the tip body's end force, and its moment about the anchor
    let (force, moment) = (
        -solution.tip_wrench.force,
        -solution.tip_wrench.moment + (tip - split.anchor).cross(&-solution.tip_wrench.force),
    );
    link.held_spring_rate = match decoupling {
        Some(_) => 0.0,
        None => loaded_row_rate([b1, b2], &split, &split.linear, &force, &moment),
    };
    if linear[order[0]] > AXIAL_DOMINANCE * linear[order[1]]
        && chord.norm() > 0.0
        && n.dot(&chord).abs() > 0.9 * chord.norm()
    {
        let n = if n.dot(&chord) < 0.0 { -n } else { n };
        let radius = chord.norm() / 1.2;
        axial = Some((split.anchor - n * radius, radius, linear[order[0]]));
        linear[order[0]] = 0.0;
    }
    while link.spring.len() < 3 {
        let mut joint = GenericJointBuilder::new(JointAxesMask::empty()).build();
        joint.user_data = SPRING_TAG;
        link.spring.push(
            world
                .impulse_joints
                .insert(base_body, tip_body, joint, true),
        );
    }
    let set = |world: &mut PhysicsWorld,
               h: ImpulseJointHandle,
               f1: Isometry3<f64>,
               f2: Isometry3<f64>| {
        let Some(joint) = world.impulse_joints.get_mut(h, true) else {
            return false;
        };
        joint
            .data
            .set_local_frame1(na_to_pose(&(pose1.inverse() * f1)));
        joint
            .data
            .set_local_frame2(na_to_pose(&(pose2.inverse() * f2)));
        true
    };
    let rows = [
        (
            link.spring[0],
            ANGULAR,
            split.angular_axes,
            split.angular,
            inertia,
        ),
        (link.spring[1], LINEAR, split.linear_axes, linear, mass),
    ];
    for (handle, axes, frame_axes, stiffness, m) in rows {
        let frame = frame_at(&split.anchor, &frame_axes);
        if !set(world, handle, frame, frame) {
            continue;
        }
        let Some(joint) = world.impulse_joints.get_mut(handle, true) else {
            continue;
        };
        for (i, axis) in axes.iter().enumerate() {
            set_motor(
                &mut joint.data,
                *axis,
                0.0,
                stiffness[i],
                2.0 * damping_ratio * (stiffness[i] * m).sqrt() + retardation * stiffness[i],
            );
        }
    }
    let handle = link.spring[2];
    match axial {
        Some((pivot, radius, k)) => {
            let identity = Matrix3::identity();
            set(
                world,
                handle,
                frame_at(&pivot, &identity),
                frame_at(&split.anchor, &identity),
            );
            if let Some(joint) = world.impulse_joints.get_mut(handle, true) {
                joint.data.coupled_axes = JointAxesMask::LIN_AXES;
                let c = 2.0 * damping_ratio * (k * mass).sqrt() + retardation * k;
                set_motor(&mut joint.data, JointAxis::LinX, radius, k, c);
            }
        }
        None => {
            if let Some(joint) = world.impulse_joints.get_mut(handle, true) {
                joint.data.motor_axes.remove(JointAxesMask::LIN_X);
            }
        }
    }
}

/// Turns a link's springs off (its bodies are stepped by `integrate`): no motor on any
/// axis, so that the joints constrain nothing.
pub(crate) fn release(world: &mut PhysicsWorld, link: &mut RodLink) {
    link.held_spring_rate = 0.0;
    for h in &link.spring {
        if let Some(joint) = world.impulse_joints.get_mut(*h, false) {
            if !joint.data.motor_axes.is_empty() || !joint.data.coupled_axes.is_empty() {
                joint.data.motor_axes = JointAxesMask::empty();
                joint.data.coupled_axes = JointAxesMask::empty();
            }
        }
    }
}

/// A ForceBased position motor of stiffness k and damping c about or along `axis`, or no
/// motor at all when k is not positive (a zero-stiffness motor would lock the axis).
fn set_motor(
    data: &mut rapier3d::prelude::GenericJoint,
    axis: JointAxis,
    target: f64,
    k: f64,
    c: f64,
) {
    if k > 0.0 && k.is_finite() {
        data.set_motor_model(axis, MotorModel::ForceBased);
        data.set_motor_position(axis, target as f32, k as f32, c as f32);
    } else {
        data.motor_axes.remove(axis.into());
    }
}
