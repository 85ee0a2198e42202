//! The equilibrium problem a rod link poses at the world's poses, and the bodies it names.

use nalgebra::Vector3;
use rapier3d::prelude::{PhysicsWorld, RigidBodyHandle};

use super::convert::{pose_to_na, vector_to_na};
use super::explicit;
use super::link::{Coupling, LinkTip, RodLinkDesc};
use crate::rod::ElementModel;
use crate::solve::{Problem, TipCondition};

/// The bodies a description names, with what they are to the rod (no allocation: it runs
/// every step).
pub(crate) fn bodies_of(
    desc: &RodLinkDesc,
) -> impl Iterator<Item = (RigidBodyHandle, &'static str)> {
    let carried = match desc.tip {
        LinkTip::Guide {
            carried: Some(c), ..
        } => Some((c, "carried")),
        _ => None,
    };
    [
        Some((desc.base.body, "base")),
        desc.tip.body().map(|t| (t, "tip")),
        carried,
    ]
    .into_iter()
    .flatten()
}

/// The problem a link poses at the world's current body poses.
pub(crate) fn problem_of(
    world: &PhysicsWorld,
    link: &RodLinkDesc,
    model: ElementModel,
    segments: usize,
) -> Option<Problem> {
    // an explicit link is solved at the poses half a step ahead (see `explicit`)
    let pose = |h: RigidBodyHandle| {
        world.bodies.get(h).map(|b| match link.coupling {
            Coupling::Explicit => explicit::predicted_pose(world, b),
            Coupling::Implicit => pose_to_na(b.position()),
        })
    };
    let world_from_base = pose(link.base.body)? * link.base.body_from_frame;
    let tip = match &link.tip {
        LinkTip::Free { load, frame } => TipCondition::Load {
            wrench: *load,
            frame: *frame,
        },
        LinkTip::Clamp(a) => TipCondition::Pose(pose(a.body)? * a.body_from_frame),
        LinkTip::Pin(a) => {
            TipCondition::Pin((pose(a.body)? * a.body_from_frame).translation.vector)
        }
        LinkTip::Guide {
            guide,
            total_length,
            ..
        } => TipCondition::Guide {
            world_from_guide: pose(guide.body)? * guide.body_from_frame,
            total_length: *total_length,
        },
    };
    let gravity = if link.weight {
        vector_to_na(world.gravity)
    } else {
        Vector3::zeros()
    };
    Some(Problem {
        rod: link.rod,
        model,
        segments,
        world_from_base,
        gravity,
        tip,
        base: link.base_hold,
    })
}
