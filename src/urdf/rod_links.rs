//! The rods of a planned robot as rod links of the world, between the rigid links' bodies.

use nalgebra::{Isometry3, Vector3};
use rapier3d::prelude::PhysicsWorld;

use super::plan::{Plan, TipPlan};
use super::scene::UrdfScene;
use super::tree::AXIS_TOLERANCE;
use crate::rapier::convert::vector_to_na;
use crate::rapier::{Attachment, LinkError, LinkTip, RodLinkDesc, Rods};
use crate::rod::ElementModel;
use crate::solve::{Problem, TipCondition};

/// Inserts every planned rod (model `auto` resolved by [`auto_model`], a guide's effective
/// length guessed from the load poses). The error is the rod's name and the rod layer's reason.
pub(crate) fn insert_rods(
    world: &mut PhysicsWorld,
    rods: &mut Rods,
    plan: &Plan,
    world_from_root: &Isometry3<f64>,
    fixed_root: bool,
    scene: &mut UrdfScene,
) -> Result<(), (String, LinkError)> {
    let world_from = |link: &str| plan.world_from(world_from_root, link);
    let gravity = vector_to_na(world.gravity);
    for r in &plan.rods {
        let world_from_base = world_from(&r.base_link) * r.link_from_base;
        let attach = |link: &str, frame: &Isometry3<f64>| Attachment {
            body: scene.links[link],
            body_from_frame: *frame,
        };
        let world_of = |link: &str, frame: &Isometry3<f64>| world_from(link) * frame;
        let (tip, condition) = match &r.tip {
            TipPlan::Free { load, frame } => (
                LinkTip::Free {
                    load: *load,
                    frame: *frame,
                },
                TipCondition::Load {
                    wrench: *load,
                    frame: *frame,
                },
            ),
            TipPlan::Clamp {
                link,
                link_from_frame,
            } => (
                LinkTip::Clamp(attach(link, link_from_frame)),
                TipCondition::Pose(world_of(link, link_from_frame)),
            ),
            TipPlan::Pin {
                link,
                link_from_frame,
            } => (
                LinkTip::Pin(attach(link, link_from_frame)),
                TipCondition::Pin(world_of(link, link_from_frame).translation.vector),
            ),
            TipPlan::Guide {
                link,
                link_from_frame,
                total_length,
                carried,
            } => (
                LinkTip::Guide {
                    guide: attach(link, link_from_frame),
                    total_length: *total_length,
                    carried: carried.as_ref().map(|c| scene.links[c]),
                },
                TipCondition::Guide {
                    world_from_guide: world_of(link, link_from_frame),
                    total_length: *total_length,
                },
            ),
        };
        let mut rod = r.rod;
        if let TipCondition::Guide {
            world_from_guide,
            total_length,
        } = &condition
        {
            // the effective length's starting guess: the base-to-guide distance at load
            let d =
                (world_from_guide.translation.vector - world_from_base.translation.vector).norm();
            rod.length = if d > 0.0 {
                d.min(*total_length)
            } else {
                *total_length
            };
        }
        let problem = Problem {
            rod,
            model: ElementModel::Thin,
            segments: 1,
            world_from_base,
            gravity: if r.weight { gravity } else { Vector3::zeros() },
            tip: condition,
        };
        // a body held only by rods is not kept in the plane by any joint, and a floating
        // root lets the whole mechanism leave it
        let in_plane = fixed_root
            && std::iter::once(r.base_link.as_str())
                .chain(r.tip.held().map(|(l, _)| l))
                .all(|l| !plan.held_by_rods_only.contains(l));
        let planar_axis = scene.planar_axis.filter(|_| in_plane);
        let model = r
            .model
            .unwrap_or_else(|| auto_model(&problem, planar_axis.as_ref()));
        let desc = RodLinkDesc {
            name: r.name.clone(),
            rod,
            model: Some(model),
            resolution: r.resolution,
            weight: r.weight,
            base: attach(&r.base_link, &r.link_from_base),
            tip,
            coupling: r.coupling,
        };
        let handle = rods
            .insert(world, desc)
            .map_err(|source| (r.name.clone(), source))?;
        scene.rods.insert(r.name.clone(), handle);
    }
    Ok(())
}

/// `model="auto"`: planar models when the rigid mechanism is planar about a (with a fixed
/// root, and both the rod's base and tip links tied to the root by joints, not held by
/// rods alone), the rod's base y axis is parallel to a and the rod's problem at load is
/// planar (its tip in the base's x–z plane, loads and weight in it), so that it stays
/// planar as the mechanism moves; the spatial models otherwise. Extensible when the tip position is held (clamp,
/// pin), as [`Problem::auto_model`] chooses. The choice is made here, once, so that a
/// spatial mechanism that happens to be planar at load does not get a planar rod.
fn auto_model(problem: &Problem, planar_axis: Option<&Vector3<f64>>) -> ElementModel {
    let base_y = problem.world_from_base.rotation * Vector3::y();
    let planar = planar_axis.is_some_and(|a| base_y.cross(a).norm() < AXIS_TOLERANCE)
        && problem.is_planar(AXIS_TOLERANCE);
    let extensible = matches!(problem.tip, TipCondition::Pose(_) | TipCondition::Pin(_));
    match (planar, extensible) {
        (true, false) => ElementModel::Planar,
        (true, true) => ElementModel::PlanarExtensible,
        (false, false) => ElementModel::Thin,
        (false, true) => ElementModel::ThinExtensible,
    }
}
