//! Keeping awake the bodies a joint's motor drives, for the world steps of one
//! [`Rods::step`](super::Rods::step).
//!
//! rapier decides whether a body may sleep at the start of its step, before the solve: a
//! body whose pose moved less than its threshold since the last step gains dt of "still"
//! time, and an island whose bodies have all been still for `time_until_sleep` (0.5 s by
//! default) sleeps without being stepped. With dt ≥ `time_until_sleep` one step at rest is
//! enough, and waking the body (even strongly) before the step does not help: the check
//! that follows finds it still and puts it back to sleep before its motor acts. Measured
//! on `urdf/cantilever_arm.urdf` at dt = 0.5 s, its shoulder ramped from 0 to 0.5 rad over
//! 5 s: the arm slept from the second step at 0.0587 rad whatever its target, and every
//! rod step "converged" on the frozen poses (`tests/engine/large_steps.rs`, `examples/large_steps.rs`).
//!
//! So before the world steps of a [`Rods::step`], every dynamic body of an impulse joint
//! whose motor is driving it (a target that changed in this step or the one before, or a
//! velocity target other than zero) is woken and its sleep thresholds are set to −1 (rapier's
//! "cannot sleep") for those steps; [`restore`] gives the thresholds back afterwards. The
//! step after the targets stop is kept too: rapier's "still" is a drift below 0.05 m/s,
//! and a ramp's end left the arm above 3 mrad short of its rest (its motor's damping force
//! at the ramp's rate), which one more step settles. Then rapier's own rule applies again:
//! the bodies sleep when they have come to rest. The rods' springs are not motors that drive anything and are
//! skipped.

use std::collections::HashMap;

use rapier3d::prelude::{ImpulseJointHandle, PhysicsWorld, RigidBodyHandle};

use super::spring::SPRING_TAG;

/// The motor targets of a joint as last seen, (target position, target velocity) per axis,
/// and the steps since they last changed.
pub(crate) type Targets = ([(f32, f32); 6], usize);

/// A body kept awake, with the sleep thresholds to give back.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Kept {
    body: RigidBodyHandle,
    linear: f32,
    angular: f32,
}

/// Wakes and keeps awake for this step the dynamic bodies of every motorised impulse joint
/// whose targets changed in this step or the one before (as `seen` last recorded them), or
/// whose motor has a velocity target other than 0; records the targets in `seen`. Returns what [`restore`] needs.
pub(crate) fn keep_driven_awake(
    world: &mut PhysicsWorld,
    seen: &mut HashMap<ImpulseJointHandle, Targets>,
) -> Vec<Kept> {
    if seen.len() > world.impulse_joints.len() {
        seen.retain(|h, _| world.impulse_joints.get(*h).is_some());
    }
    let mut driven: Vec<RigidBodyHandle> = Vec::new();
    for (handle, joint) in world.impulse_joints.iter() {
        if joint.data.user_data == SPRING_TAG || joint.data.motor_axes.is_empty() {
            continue;
        }
        let mut targets = [(0.0, 0.0); 6];
        let mut spinning = false;
        for (i, t) in targets.iter_mut().enumerate() {
            if joint.data.motor_axes.bits() & (1 << i) != 0 {
                let m = &joint.data.motors[i];
                *t = (m.target_pos, m.target_vel);
                spinning |= m.target_vel != 0.0 && m.damping != 0.0;
            }
        }
        let quiet = match seen.get(&handle) {
            Some((before, quiet)) if *before == targets => quiet + 1,
            _ => 0,
        };
        seen.insert(handle, (targets, quiet));
        // the step after a change too: a motor's own damping time is far below a large dt,
        // but the body still moves in it, by less than rapier's "still" of 0.05 m/s
        if quiet <= 1 || spinning {
            driven.extend([joint.body1(), joint.body2()]);
        }
    }
    driven.sort_unstable_by_key(|h| h.into_raw_parts());
    driven.dedup();
    let mut kept = Vec::new();
    for body in driven {
        if !world.bodies.get(body).is_some_and(|b| b.is_dynamic()) {
            continue;
        }
        world.wake_up(body, true);
        if let Some(b) = world.bodies.get_mut(body) {
            let a = b.activation_mut();
            kept.push(Kept {
                body,
                linear: a.normalized_linear_threshold,
                angular: a.angular_threshold,
            });
            a.normalized_linear_threshold = -1.0;
            a.angular_threshold = -1.0;
        }
    }
    kept
}

/// Gives the kept bodies their sleep thresholds back.
pub(crate) fn restore(world: &mut PhysicsWorld, kept: &[Kept]) {
    for k in kept {
        if let Some(b) = world.bodies.get_mut(k.body) {
            let a = b.activation_mut();
            a.normalized_linear_threshold = k.linear;
            a.angular_threshold = k.angular;
        }
    }
}
