//! The internal wrench every cross-section carries at an equilibrium, in the section's
//! principal frame, from statics in O(N).
//!
//! **Sign convention** (Antman's n(s), m(s) of a Cosserat rod): the wrench a section at arc
//! length s carries is the one the material beyond it, (s, l], applies to the material
//! before it, \[0, s\]. At equilibrium that is the sum of every external load distal to the
//! section moved to the section's centreline point p(s):
//!
//! ```text
//! n(s) = f_tip + Σ_{loads at s' > s} f,      m(s) = m_tip + (p_tip − p(s)) × f_tip + Σ (x − p(s)) × f
//! ```
//!
//! (Antman, *Nonlinear Problems of Elasticity*, 2nd ed. 2005, §8.2: n′ + f = 0,
//! m′ + p′ × n + l = 0). Its components in the section's principal frame (d₁, d₂, d₃) are
//! `force = [V_x, V_y, N]` (N > 0 in tension) and `moment = [M_x, M_y, T]`, so that the
//! constitutive law reads M_x = EI_xx κ_x, M_y = EI_yy κ_y, T = GJ κ_z with κ the rate of
//! rotation of the section per unit arc length. The sums are the loads' suffix sums that
//! the joint rows use (`LoadState::joint_wrench`, τ_k = K_θ θ_k − ξ′_kᵀ F_k): one O(N) pass.
//!
//! **Where.** One section at the base (s = 0, the base frame), one at every element's joint
//! (s = (e + ½)δ, the element's centre, frame R_G·exp(φ̂/2): halfway through the element's
//! rotation φ, the frame of the centre of a circular arc through the element) and one at the
//! tip (s = l, the tip frame). An element's weight is lumped at its joint, so the force at a
//! joint takes half of it (the midpoint of the distributed weight, exact for the linear
//! distribution of a uniform rod); it carries no moment about that point. The discrete
//! moments and forces converge to the rod's like 1/n², as the shape does.

use nalgebra::{Isometry3, Matrix3, Point3, Translation3, UnitQuaternion, Vector3, Vector6};

use crate::math::{so3, Wrench};
use crate::rod::chain::Kinematics;
use crate::rod::stress::{StressModel, StressPeak};

/// The internal wrench at one cross-section (see the module's sign convention).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SectionWrench {
    /// s \[m\], the arc length from the base (reference length; for a guide, of the
    /// effective length l).
    pub arc_length: f64,
    /// The section's frame in W (world_from_section): origin on the centreline, z along the
    /// tangent, x and y the principal axes.
    pub frame: Isometry3<f64>,
    /// \[V_x, V_y, N\] \[N\]: the shear forces and the axial force (tension positive), in the
    /// section's frame.
    pub force: Vector3<f64>,
    /// \[M_x, M_y, T\] \[N·m\]: the bending moments and the torque, in the section's frame.
    pub moment: Vector3<f64>,
}

/// What the sections of an equilibrium are summed from, in B.
pub(crate) struct Statics<'a> {
    /// The chain's kinematics.
    pub(crate) kin: &'a Kinematics,
    /// Per element e: the spatial wrench about B's origin of every load distal to e's joint
    /// except the tip's (the distal weight, and the contact forces when there are any).
    pub(crate) joint_loads: &'a [Vector6<f64>],
    /// The tip wrench about B's origin.
    pub(crate) tip: Vector6<f64>,
    /// Half one element's weight \[N\].
    pub(crate) half_weight: Vector3<f64>,
    /// l \[m\].
    pub(crate) length: f64,
}

/// The section wrenches of an equilibrium, base to tip, into `out` (n + 2 of them; no
/// allocation when `out` has the room). `world_from_base` takes the results to W, where
/// `base_wrench` (the support's wrench on the rod at the base point) and `tip_wrench` (the
/// outside's at the tip point) are.
pub(crate) fn section_wrenches(
    world_from_base: &Isometry3<f64>,
    statics: &Statics<'_>,
    base_wrench: &Wrench,
    tip_wrench: &Wrench,
    out: &mut Vec<SectionWrench>,
) {
    let Statics {
        kin,
        joint_loads,
        tip,
        half_weight,
        length,
    } = statics;
    let length = *length;
    out.clear();
    let rb = world_from_base.rotation.to_rotation_matrix().into_inner();
    let n = kin.joint_frames.len();
    let delta = length / n.max(1) as f64;
    let section =
        |s: f64, r_world: Matrix3<f64>, p_world: Vector3<f64>, f: Vector3<f64>, m| SectionWrench {
            arc_length: s,
            frame: Isometry3::from_parts(
                Translation3::from(p_world),
                UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(
                    r_world,
                )),
            ),
            force: r_world.transpose() * f,
            moment: r_world.transpose() * m,
        };
    let point = |p: Vector3<f64>| world_from_base.transform_point(&Point3::from(p)).coords;
    // s = 0: what the rest of the rod applies to the support is −(the support's wrench)
    let base_point = world_from_base.translation.vector;
    out.push(section(
        0.0,
        rb,
        base_point,
        -base_wrench.force,
        -base_wrench.moment,
    ));
    for (e, frame) in kin.joint_frames.iter().enumerate() {
        let total = tip + joint_loads[e];
        let w = Wrench::from_vector(&total);
        let p = frame.position;
        let moment = w.moment_about(&p);
        let force = w.force + *half_weight;
        let mid = frame.rotation * so3::exp(&(kin.rotation_vectors[e] * 0.5)).into_inner();
        out.push(section(
            (e as f64 + 0.5) * delta,
            rb * mid,
            point(p),
            rb * force,
            rb * moment,
        ));
    }
    out.push(section(
        length,
        rb * kin.tip.rotation,
        point(kin.tip.position),
        tip_wrench.force,
        tip_wrench.moment,
    ));
}

/// The largest von Mises stress over `sections` for the section `model`: at which section,
/// which point, and its utilisation (`None` for no sections).
pub fn peak_stress(sections: &[SectionWrench], model: &StressModel) -> Option<StressPeak> {
    let mut best: Option<StressPeak> = None;
    for (i, s) in sections.iter().enumerate() {
        let stress = model.section_peak(&s.force, &s.moment);
        if best.is_none_or(|b| stress.von_mises > b.stress.von_mises) {
            best = Some(StressPeak {
                section: i,
                arc_length: s.arc_length,
                stress,
                utilisation: model.utilisation(stress.von_mises),
            });
        }
    }
    best
}
