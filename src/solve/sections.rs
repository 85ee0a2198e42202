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
//! the joint rows use (`LoadState::joint_wrench`, τ_k = K_θ θ_k − ξ′_kᵀ F_k), taken from
//! the solution alone — its joint coordinates (one forward pass), tip wrench, weight (each
//! element's m_e g = weight/n at its joint) and, with obstacles, the contact forces as
//! reported (each at its `rod_point`, distal to the sections before its arc length): one
//! O(N) pass, computed when asked for ([`Solution::sections`]), so that a solve costs
//! nothing more.
//!
//! **Where.** One section at the base (s = 0, the base frame), one at every element's joint
//! (s = (e + ½)δ, the element's centre, frame R_G·exp(φ̂/2): halfway through the element's
//! rotation φ, the frame of the centre of a circular arc through the element) and one at the
//! tip (s = l, the tip frame). An element's weight is lumped at its joint, so the force at a
//! joint takes half of it (the midpoint of the distributed weight, exact for the linear
//! distribution of a uniform rod); it carries no moment about that point. The discrete
//! moments and forces converge to the rod's like 1/n², as the shape does.

use nalgebra::{Isometry3, Matrix3, Point3, Translation3, UnitQuaternion, Vector3};

use super::contact::{ContactForce, ContactSolution};
use super::report::Solution;
use crate::math::so3;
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

fn section(
    s: f64,
    rotation: Matrix3<f64>,
    point: Vector3<f64>,
    f: Vector3<f64>,
    m: Vector3<f64>,
) -> SectionWrench {
    SectionWrench {
        arc_length: s,
        frame: Isometry3::from_parts(
            Translation3::from(point),
            UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(
                rotation,
            )),
        ),
        force: rotation.transpose() * f,
        moment: rotation.transpose() * m,
    }
}

impl Solution {
    /// The internal wrench at every cross-section, base to tip: s = 0, every element's joint
    /// s = (e + ½)δ, and s = l (n + 2 of them; sign convention and frames in
    /// [`SectionWrench`]'s module). For a solution with obstacles, use
    /// [`ContactSolution::sections`], which counts the contact forces.
    pub fn sections(&self) -> Vec<SectionWrench> {
        self.sections_with_contacts(&[])
    }

    /// [`Solution::sections`] with the contact forces `contacts` (W) among the loads: each
    /// is distal to the sections before its arc length.
    pub fn sections_with_contacts(&self, contacts: &[ContactForce]) -> Vec<SectionWrench> {
        let kin = self.chain.forward(&self.state.q);
        let n = kin.joint_frames.len();
        let mut out = Vec::with_capacity(n + 2);
        // W_from_B from the tip: world_from_tip · (base_from_tip)⁻¹
        let wb = self.tip * kin.tip.isometry().inverse();
        let rb = wb.rotation.to_rotation_matrix().into_inner();
        let point = |p: &Vector3<f64>| wb.transform_point(&Point3::from(*p)).coords;
        let delta = self.state.length / n.max(1) as f64;
        // each element's weight m_e g, lumped at its joint
        let w = self.weight.force / n.max(1) as f64;
        let mut order: Vec<&ContactForce> = contacts.iter().collect();
        order.sort_by(|a, b| b.arc_length.total_cmp(&a.arc_length));
        let mut pending = order.into_iter().peekable();
        // the running wrench of the loads beyond the current point q: force f, moment m about q
        let (mut f, mut m) = (self.tip_wrench.force, self.tip_wrench.moment);
        let mut q = self.tip.translation.vector;
        out.push(section(self.state.length, rb * kin.tip.rotation, q, f, m));
        for e in (0..n).rev() {
            let s = (e as f64 + 0.5) * delta;
            while let Some(c) = pending.next_if(|c| c.arc_length > s) {
                m += (c.rod_point - q).cross(&c.force);
                f += c.force;
            }
            let frame = &kin.joint_frames[e];
            let c = point(&frame.position);
            m += (q - c).cross(&f);
            q = c;
            let mid = frame.rotation * so3::exp(&(kin.rotation_vectors[e] * 0.5)).into_inner();
            // half the element's weight is beyond its centre (no moment about it)
            out.push(section(s, rb * mid, c, f + w * 0.5, m));
            f += w;
        }
        // s = 0: what the rest of the rod applies to the support is −(the support's wrench)
        out.push(section(
            0.0,
            rb,
            wb.translation.vector,
            -self.base_wrench.force,
            -self.base_wrench.moment,
        ));
        out.reverse();
        out
    }
}

impl ContactSolution {
    /// The internal wrench at every cross-section with the contact forces among the loads
    /// ([`Solution::sections_with_contacts`]).
    pub fn sections(&self) -> Vec<SectionWrench> {
        self.solution.sections_with_contacts(&self.contacts)
    }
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
