//! The implicit part of the coupling: joint-motor springs between a rod's base and tip
//! bodies that carry the rod's tangent stiffness \[design §9\].
//!
//! Each step the rod's end wrench W(g_n) is applied explicitly and the block-diagonal part
//! of its linearisation, −K_d (g − g_n), implicitly, by ForceBased position motors (target 0)
//! on two generic joints re-anchored each step to coincide at the current poses: one with
//! angular motors along the eigenvectors of the rotational block K_rr, one with linear motors
//! along those of the translational block K_tt, both at the tip body's centre of mass, where
//! rapier solves motor rows exactly (anchored elsewhere, its PGS rows couple through the
//! body's inertia and do not converge in a step: measured in the notes and here).
//! The coupling block K_rt stays explicit, lagged one step. The split converges as a
//! fixed-point iteration when ρ(K_d⁻¹(K − K_d)) < 1, i.e. when the singular values of
//! K_rr^{-1/2} K_rt K_tt^{-1/2} are below 1 — which holds whenever K is positive definite
//! (for a cantilever tip, √(36/48) = 0.87). Directions the tip is free in (a pin's
//! rotations, a guide's axis) get no motor: a zero-stiffness motor would lock the axis.

use nalgebra::{
    Isometry3, Matrix3, Matrix6, SymmetricEigen, Translation3, UnitQuaternion, Vector3,
};
use rapier3d::prelude::{GenericJointBuilder, JointAxesMask, JointAxis, MotorModel, PhysicsWorld};

use super::convert::{na_to_pose, pose_to_na, vector_to_na};
use super::link::RodLink;
use crate::math::so3::hat;

/// One spring joint: its frame in W and the stiffness along / about its three axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct AxisSprings {
    /// The joint frame in W.
    pub(crate) world_from_frame: Isometry3<f64>,
    /// Stiffness along / about the frame's x, y, z; 0 = no motor.
    pub(crate) stiffness: [f64; 3],
}

/// The rotational and translational springs of a tip stiffness K (W axes, reference point
/// `tip`) moved to the point `com`: K_c = Aᵀ K A, A = [\[I, 0\], \[r̂, I\]], r = com − tip.
pub(crate) fn com_springs(
    k: &Matrix6<f64>,
    tip: &Vector3<f64>,
    com: &Vector3<f64>,
) -> Option<(AxisSprings, AxisSprings)> {
    let mut a = Matrix6::identity();
    a.fixed_view_mut::<3, 3>(3, 0).copy_from(&hat(&(com - tip)));
    let kc = a.transpose() * k * a;
    let block = |offset: usize| -> AxisSprings {
        let m: Matrix3<f64> = kc.fixed_view::<3, 3>(offset, offset).into();
        // directions the rod never pushes along (zero rows: a guide's axis) stay free:
        // project them out of both sides before symmetrising
        let svd = m.svd(true, false);
        let mut keep = Matrix3::identity();
        if let Some(u) = svd.u {
            let smax = svd.singular_values.max();
            for i in 0..3 {
                if svd.singular_values[i] <= 1e-9 * smax {
                    let n = u.column(i).into_owned();
                    keep -= n * n.transpose();
                }
            }
        }
        let m = keep * m * keep;
        let eig = SymmetricEigen::new((m + m.transpose()) * 0.5);
        let mut axes = eig.eigenvectors;
        if axes.determinant() < 0.0 {
            axes.column_mut(2).neg_mut();
        }
        let max = eig.eigenvalues.max();
        let mut stiffness = [0.0; 3];
        for (i, s) in stiffness.iter_mut().enumerate() {
            let v = eig.eigenvalues[i];
            *s = if v.is_finite() && v > 1e-6 * max {
                v
            } else {
                0.0
            };
        }
        let rotation =
            UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(axes));
        AxisSprings {
            world_from_frame: Isometry3::from_parts(Translation3::from(*com), rotation),
            stiffness,
        }
    };
    kc.iter()
        .all(|v| v.is_finite())
        .then(|| (block(0), block(3)))
}

const ANGULAR: [JointAxis; 3] = [JointAxis::AngX, JointAxis::AngY, JointAxis::AngZ];
const LINEAR: [JointAxis; 3] = [JointAxis::LinX, JointAxis::LinY, JointAxis::LinZ];

/// Creates or re-anchors a link's two springs from its last solution's tip stiffness.
pub(crate) fn update(world: &mut PhysicsWorld, link: &mut RodLink, damping_ratio: f64) {
    let (Some(solution), Some(tip_body)) = (&link.solution, link.desc.tip.body()) else {
        return;
    };
    let Some(k) = solution.tip_stiffness else {
        return;
    };
    let base_body = link.desc.base.body;
    let (Some(b1), Some(b2)) = (world.bodies.get(base_body), world.bodies.get(tip_body)) else {
        return;
    };
    let com = vector_to_na(b2.center_of_mass());
    let Some((angular, linear)) = com_springs(&k, &solution.tip.translation.vector, &com) else {
        return;
    };
    let (pose1, pose2) = (pose_to_na(b1.position()), pose_to_na(b2.position()));
    let mass = f64::from(b2.mass()).max(f64::MIN_POSITIVE);
    let inertia = f64::from(
        b2.mass_properties()
            .local_mprops
            .principal_inertia()
            .max_element(),
    )
    .max(f64::MIN_POSITIVE);
    while link.spring.len() < 2 {
        let joint = GenericJointBuilder::new(JointAxesMask::empty()).build();
        link.spring.push(
            world
                .impulse_joints
                .insert(base_body, tip_body, joint, true),
        );
    }
    for (index, (springs, axes, m)) in [(angular, ANGULAR, inertia), (linear, LINEAR, mass)]
        .into_iter()
        .enumerate()
    {
        let Some(joint) = world.impulse_joints.get_mut(link.spring[index], true) else {
            continue;
        };
        let data = &mut joint.data;
        data.set_local_frame1(na_to_pose(&(pose1.inverse() * springs.world_from_frame)));
        data.set_local_frame2(na_to_pose(&(pose2.inverse() * springs.world_from_frame)));
        for (i, axis) in axes.iter().enumerate() {
            let k = springs.stiffness[i];
            if k > 0.0 {
                let c = 2.0 * damping_ratio * (k * m).sqrt();
                data.set_motor_model(*axis, MotorModel::ForceBased);
                data.set_motor_position(*axis, 0.0, k as f32, c as f32);
            } else {
                data.motor_axes.remove((*axis).into());
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rod::{ElementModel, Material, Rod, Section};
    use crate::solve::{solve, Problem, SolveParams, TipCondition};

    /// At the tip of a straight clamped rod the blocks are the beam's: 4EI/L and GJ/L
    /// (rotations), 12EI/L³ and EA/L (translations), to the chain's O(1/n²).
    #[test]
    fn straight_clamped_rod_springs_at_the_tip_have_beam_stiffnesses() {
        let rod = Rod {
            length: 0.1,
            section: Section::circle(2e-3),
            material: Material {
                youngs_modulus: 200e9,
                shear_modulus: 80e9,
                density: 0.0,
            },
        };
        let tip = Isometry3::translation(0.0, 0.0, rod.length);
        let params = SolveParams {
            tip_stiffness: true,
            ..SolveParams::default()
        };
        let s = solve(
            &Problem::new(
                rod,
                ElementModel::ThinExtensible,
                40,
                TipCondition::Pose(tip),
            ),
            &params,
            None,
        )
        .unwrap();
        let p = s.tip.translation.vector;
        let (ang, lin) = com_springs(&s.tip_stiffness.unwrap(), &p, &p).unwrap();
        let (l, ei) = (rod.length, rod.bending_stiffness_x());
        let mut got_a = ang.stiffness;
        got_a.sort_by(f64::total_cmp);
        let mut got_l = lin.stiffness;
        got_l.sort_by(f64::total_cmp);
        let mut want_a = [4.0 * ei / l, 4.0 * ei / l, rod.torsional_stiffness() / l];
        want_a.sort_by(f64::total_cmp);
        let want_l = [
            12.0 * ei / l.powi(3),
            12.0 * ei / l.powi(3),
            rod.axial_stiffness() / l,
        ];
        for i in 0..3 {
            // the chain's tip compliance differs from the beam's by O(1/n²) ≈ 1e-3 at n = 40
            assert!(
                (got_a[i] - want_a[i]).abs() < 2e-2 * want_a[i],
                "rotation {i}: {got_a:?} vs {want_a:?}"
            );
            assert!(
                (got_l[i] - want_l[i]).abs() < 2e-2 * want_l[i],
                "translation {i}: {got_l:?} vs {want_l:?}"
            );
        }
    }

    /// A guide leaves the rod free along its axis (the force along it is always zero, though
    /// moving the guide along it changes the lateral force): no linear motor there.
    #[test]
    fn guide_springs_leave_the_guide_axis_free() {
        let rod = Rod {
            length: 0.08,
            section: Section::circle(1e-3),
            material: Material {
                youngs_modulus: 56e9,
                shear_modulus: 21.5e9,
                density: 0.0,
            },
        };
        let guide = Isometry3::translation(0.02, 0.0, 0.078);
        let params = SolveParams {
            tip_stiffness: true,
            ..SolveParams::default()
        };
        let tip = TipCondition::Guide {
            world_from_guide: guide,
            total_length: 0.115,
        };
        let s = solve(
            &Problem::new(rod, ElementModel::Thin, 30, tip),
            &params,
            None,
        )
        .unwrap();
        let p = s.tip.translation.vector;
        let (_, lin) = com_springs(&s.tip_stiffness.unwrap(), &p, &p).unwrap();
        let r = lin.world_from_frame.rotation.to_rotation_matrix();
        let free: Vec<usize> = (0..3).filter(|&i| lin.stiffness[i] == 0.0).collect();
        assert_eq!(free.len(), 1, "{:?}", lin.stiffness);
        let axis = r.matrix().column(free[0]).into_owned();
        assert!(
            axis.z.abs() > 1.0 - 1e-9,
            "free axis {axis:?} is not the guide's z"
        );
    }
}
