//! Explicit coupling, where it is provably stable.
//!
//! With [`Coupling::Explicit`](super::Coupling::Explicit) the rod's end wrenches are the only
//! coupling: evaluated once per step and held over rapier's n substeps. For a spring of
//! stiffness k on a mass m that update is unstable for every k > 0 when the wrench comes
//! from the poses at the start of the step (the map's determinant is 1 + a(n − 1)/(2n),
//! a = k·dt²/m); evaluated at the poses predicted half a step ahead,
//! τ = dt·(n − 1)/(2n), the determinant is 1 and the step is stable for a < 4, with the
//! response accurate for a ≲ 1 (measured: `docs/coupling.md`). So explicit links are
//! solved at predicted poses, and [`Rods::insert`](super::Rods::insert) refuses one whose
//! a, from the rod's stiffest direction on the lightest body it moves, is 1 or more.

use nalgebra::Isometry3;
use rapier3d::prelude::{PhysicsWorld, RigidBody};

use super::convert::pose_to_na;
use super::link::{LinkTip, RodLinkDesc};

/// The largest k·dt²/m (or k_θ·dt²/I) of a link at the world's time step, from the
/// straight rod's end stiffnesses (axial EA/L, lateral 12EI/L³ for a clamp or guide and
/// 3EI/L³ for a pin, rotational 4EI/L and GJ/L for a clamp or guide) on the bodies that
/// the rod alone holds (in series when both are): a body that other joints also hold (a
/// link of a motor-driven multibody) takes the rod's forces through them. 0 for a free end
/// or when no body is held by the rod alone.
pub(crate) fn stiffness_ratio(world: &PhysicsWorld, desc: &RodLinkDesc) -> f64 {
    let rod = &desc.rod;
    let l = rod.length;
    let ei = rod.bending_stiffness_x().max(rod.bending_stiffness_y());
    let (linear, rotational) = match desc.tip {
        LinkTip::Free { .. } => return 0.0,
        LinkTip::Pin(_) => ((rod.axial_stiffness() / l).max(3.0 * ei / l.powi(3)), 0.0),
        LinkTip::Clamp(_) => (
            (rod.axial_stiffness() / l).max(12.0 * ei / l.powi(3)),
            (4.0 * ei / l).max(rod.torsional_stiffness() / l),
        ),
        // the rod slides through a guide: no axial stiffness there
        LinkTip::Guide { .. } => (12.0 * ei / l.powi(3), 4.0 * ei / l),
    };
    let masses: Vec<(f64, f64)> = [Some(desc.base.body), desc.tip.body()]
        .into_iter()
        .flatten()
        .filter(|&h| !super::spring::held_by_joints(world, h))
        .filter_map(|h| world.bodies.get(h))
        .filter(|b| b.is_dynamic())
        .map(|b| {
            let inertia = b.mass_properties().local_mprops.principal_inertia();
            (f64::from(b.mass()), f64::from(inertia.min_element()))
        })
        .collect();
    // two bodies in series: 1/m = 1/m₁ + 1/m₂
    let series = |values: &mut dyn Iterator<Item = f64>| {
        1.0 / values.map(|v| 1.0 / v.max(f64::MIN_POSITIVE)).sum::<f64>()
    };
    if masses.is_empty() {
        return 0.0;
    }
    let mass = series(&mut masses.iter().map(|m| m.0));
    let inertia = series(&mut masses.iter().map(|m| m.1));
    let dt = f64::from(world.integration_parameters.dt);
    dt * dt * (linear / mass).max(rotational / inertia)
}

/// A dynamic body's pose predicted τ = dt·(n − 1)/(2n) ahead from its velocity (n rapier
/// substeps), where an explicit wrench held over the step is stable (see the module docs);
/// a fixed or kinematic body's own pose (its motion is prescribed, not integrated).
pub(crate) fn predicted_pose(world: &PhysicsWorld, body: &RigidBody) -> Isometry3<f64> {
    if !body.is_dynamic() {
        return pose_to_na(body.position());
    }
    let p = &world.integration_parameters;
    let n = p.num_solver_iterations.max(1) as f32;
    let tau = p.dt * (n - 1.0) / (2.0 * n);
    pose_to_na(&body.predict_position_using_velocity(tau))
}
