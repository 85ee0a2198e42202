//! Moving the chain by a step in body coordinates, and its potential energy
//! (`docs/solver.md` §1.1, §2.1).
//!
//! A step (ψ, ε) turns every body on the right, R_e → R_e exp(ψ̂_e), and adds to its
//! strains. Joint e's new rotation vector is then log(exp(−ψ̂_{e−1}) exp(φ̂_e) exp(ψ̂_e))
//! (ψ₋₁ = 0: the base does not turn), taken on the branch nearest the old φ_e so that a joint
//! turned past π keeps its winding; a planar joint's angle is θ_e + ψ_e − ψ_{e−1}.

use std::f64::consts::PI;

use nalgebra::{DVector, UnitQuaternion, Vector3};

use super::super::loads::Loads;
use crate::rod::chain::Kinematics;
use crate::rod::{Chain, ElementModel};

/// The rotation vector of `q` nearest `reference` among all of its rotation vectors
/// (|φ| + 2πk along the same axis, k ∈ ℤ).
pub(crate) fn log_near(q: &UnitQuaternion<f64>, reference: &Vector3<f64>) -> Vector3<f64> {
    let phi = q.scaled_axis();
    let angle = phi.norm();
    if reference.norm() < 0.5 * PI || angle == 0.0 {
        return phi;
    }
    let axis = phi / angle;
    let k = ((axis.dot(reference) - angle) / (2.0 * PI)).round();
    axis * (angle + 2.0 * PI * k)
}

/// q ⊕ step: the joint coordinates after turning every body by the step's ψ and adding its
/// strains, into `out`.
pub(crate) fn retract_into(
    model: ElementModel,
    q: &DVector<f64>,
    step: &DVector<f64>,
    out: &mut DVector<f64>,
) {
    let d = model.dofs();
    let n = q.len() / d;
    out.copy_from(q);
    *out += step;
    if model.is_planar() {
        for e in 1..n {
            out[e * d] -= step[(e - 1) * d];
        }
        return;
    }
    let v = |x: &DVector<f64>, e: usize| Vector3::new(x[e * d], x[e * d + 1], x[e * d + 2]);
    let mut before = UnitQuaternion::identity();
    for e in 0..n {
        let phi = v(q, e);
        let after = UnitQuaternion::from_scaled_axis(v(step, e));
        let turned = before.inverse() * UnitQuaternion::from_scaled_axis(phi) * after;
        let new = log_near(&turned, &phi);
        out.fixed_rows_mut::<3>(e * d).copy_from(&new);
        before = after;
    }
}

/// The potential energy at the kinematics `kin` of q: ½ Σ k q² minus the work of the dead
/// tip force (the force parts of `loads.tip_force` and `loads.spatial_wrench`) from the
/// straight rod, of the weights, and, for a planar chain, of a tip couple about y
/// (M_y times the tip angle). Follower loads and spatial couples have no potential and are
/// left out.
pub(crate) fn potential_energy(
    chain: &Chain,
    kin: &Kinematics,
    stiffness: &DVector<f64>,
    q: &DVector<f64>,
    loads: &Loads,
) -> f64 {
    let elastic = 0.5
        * stiffness
            .iter()
            .zip(q.iter())
            .map(|(k, x)| k * x * x)
            .sum::<f64>();
    let force = loads.tip_force + loads.spatial_wrench.fixed_rows::<3>(3);
    let straight = Vector3::new(0.0, 0.0, chain.length);
    let mut work = force.dot(&(kin.tip.position - straight));
    let weight = loads.gravity * loads.mass_per_length * chain.segment_length();
    if weight != Vector3::zeros() {
        for (i, frame) in kin.joint_frames.iter().enumerate() {
            let straight = (i as f64 + 0.5) * chain.segment_length();
            work += weight.dot(&(frame.position - Vector3::new(0.0, 0.0, straight)));
        }
    }
    if chain.model.is_planar() {
        let d = chain.model.dofs();
        let angle: f64 = (0..chain.segments).map(|e| q[e * d]).sum();
        work += loads.tip_couple.y * angle;
    }
    elastic - work
}
