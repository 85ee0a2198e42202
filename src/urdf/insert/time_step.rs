//! The largest time step at which the coupling settles a loaded scene on its statics, checked
//! at load (step 6 of [`insert`](crate::urdf::insert())). Part of the `insert` layer.
//!
//! A body that rods alone hold (dynamic, no joint of the mechanism on it: the arm's payload,
//! the spinner's, the ring-down's, the tripod's platform) is carried by the coupling's
//! linearisation over a step: the rods' wrenches at the step's start and their stiffness
//! (springs or `rapier::integrate`). Its slowest motion on the rods is its translation
//! against their bending, of angular frequency
//!
//! ω = √(k/m), k = Σ_rods 3·E·I_min/L³,
//!
//! (3EI/L³ the tip stiffness of a cantilever whose tip may turn: the softest way a rod holds
//! a body; m the body's mass with the rods' lumps). Settled at 32 substeps × 8 sweeps
//! (`cargo run --release --example large_steps`), the shipped arm's payload and the
//! spinner's keep the statics of dt = 1/60 (their errors within 2.1 and 1.1 times it) at
//! ω·dt = 1.43 and 1.72 (dt = 1/30), and lose them at 2.15 and 2.57 (dt = 0.05: 3.0 and 2.5
//! times, 9 and 65 times at 0.1): a step must resolve that mode, ω·dt ≤ 2 (π steps per
//! period). A scene with a body whose ω·dt exceeds [`RESOLVED_MODE`] is refused at load,
//! naming the largest dt = 2/ω that would do, unless dt ≤ 1/60 s, the step the statics are
//! measured at ([`REFERENCE_STEP`]: a light payload, its ω·dt above 2 there, settles). Scenes without such a body (rods whose ends
//! joints or fixed bodies hold, free tips) are not limited by this rule: the cantilever arm,
//! the contact finger and the wrist settle at dt = 0.1 s on the statics of 1/60.
//!
//! What it misses: the tripod's platform, on three slender rods, is accepted at 0.1 s
//! (ω·dt ≤ 2 there), but its weight balance is 4.4 times that of 1/60 at 0.05 and 12.8 times at 0.1
//! (why is not found; a bound on the rods' axial stiffness, the platform's stiff
//! directions, would refuse it at 1/60, where it settles); the glass-fibre rig's motors
//! read 2.5 and 5 times their 1/60 error at 0.075 and 0.1 (rods between jointed bodies).

use std::collections::HashMap;

use rapier3d::prelude::{PhysicsWorld, RigidBodyHandle};

use crate::rapier::{is_rod_spring, LinkTip, Rods};
use crate::urdf::scene::UrdfScene;

/// The largest ω·dt of a rod-held body's slowest mode on its rods at which the shipped
/// scenes keep the statics of dt = 1/60 (module docs): π steps per period.
pub(crate) const RESOLVED_MODE: f64 = 2.0;

/// The time step the statics of every scene are measured at, 1/60 s: never refused (a light
/// payload's ω·dt exceeds 2 there, and it settles: the arm's 5 g payload in
/// `examples/coupling_envelope.rs`).
pub(crate) const REFERENCE_STEP: f64 = 1.0 / 60.0;

/// A body whose slowest mode on its rods a time step does not resolve.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Unresolved {
    /// The body's link.
    pub link: String,
    /// ω \[rad/s\].
    pub omega: f64,
    /// The largest dt that would work, max([`RESOLVED_MODE`]/ω, [`REFERENCE_STEP`]) \[s\].
    pub largest: f64,
}

/// Whether joints other than the rods' springs hold a body.
fn held_by_joints(world: &PhysicsWorld, h: RigidBodyHandle) -> bool {
    world
        .impulse_joints
        .attached_joints(h)
        .any(|(_, _, _, j)| !is_rod_spring(j))
        || world.multibody_joints.rigid_body_link(h).is_some()
}

/// The rod-held body of this scene whose mode the world's dt resolves least, when dt does
/// not resolve it (ω·dt > [`RESOLVED_MODE`]) and is larger than [`REFERENCE_STEP`].
pub(crate) fn unresolved(
    world: &PhysicsWorld,
    rods: &Rods,
    scene: &UrdfScene,
) -> Option<Unresolved> {
    let dt = f64::from(world.integration_parameters.dt);
    let mut stiffness: HashMap<RigidBodyHandle, f64> = HashMap::new();
    for handle in scene.rods.values() {
        let Some(link) = rods.get(*handle) else {
            continue;
        };
        let r = &link.desc.rod;
        let k =
            3.0 * r.material.youngs_modulus * r.section.ixx.min(r.section.iyy) / r.length.powi(3);
        let tip = match &link.desc.tip {
            LinkTip::Free { .. } => None,
            LinkTip::Clamp(a) | LinkTip::Pin(a) | LinkTip::Guide { guide: a, .. } => Some(a.body),
        };
        for body in [Some(link.desc.base.body), tip].into_iter().flatten() {
            *stiffness.entry(body).or_insert(0.0) += k;
        }
    }
    let mut worst: Option<Unresolved> = None;
    for (body, k) in stiffness {
        let Some(b) = world.bodies.get(body) else {
            continue;
        };
        if !b.is_dynamic() || held_by_joints(world, body) {
            continue;
        }
        let m = f64::from(b.mass());
        let omega = (k / m).sqrt();
        let largest = (RESOLVED_MODE / omega).max(REFERENCE_STEP);
        // dt is the world's f32: 1/60 reads 1.0000001/60
        if !(omega.is_finite() && dt > largest * (1.0 + 1e-6)) {
            continue;
        }
        let link = scene
            .links
            .iter()
            .find(|(_, h)| **h == body)
            .map_or_else(|| format!("{body:?}"), |(name, _)| name.clone());
        if worst.as_ref().is_none_or(|w| omega > w.omega) {
            worst = Some(Unresolved {
                link,
                omega,
                largest,
            });
        }
    }
    worst
}
