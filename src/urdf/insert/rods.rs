//! The rods of a planned robot as rod links of the world, between the rigid links' bodies
//! (step 5 of [`insert`](crate::urdf::insert())), with `model="auto"` resolved from the
//! poses at load in f64 and the world's gravity; a rod whose flexible link has a
//! `<collision>` collides with the world's colliders (`docs/contact.md`). Part of the
//! `insert` layer.

use nalgebra::{Isometry3, Vector3};
use rapier3d::prelude::PhysicsWorld;

use crate::rapier::convert::vector_to_na;
use crate::rapier::{Attachment, LinkError, LinkTip, RodContact, RodLinkDesc, Rods};
use crate::rod::ElementModel;
use crate::solve::TipCondition;
use crate::urdf::plan::{Plan, TipPlan, AXIS_TOLERANCE};
use crate::urdf::scene::UrdfScene;

/// Inserts every planned rod, with `model="auto"` resolved here (see
/// `docs/urdf-extension.md`: planar when the mechanism keeps the rod in a plane, by
/// [`ElementModel::least`]; the rod layer guesses a guide's starting length). The error is
/// the rod's name and the rod layer's reason.
///
/// The tip condition is formed here from the plan's f64 poses, not by the rod layer from
/// the bodies' f32 poses: the planarity tests compare axes to 1e-9, below f32's rounding.
pub(crate) fn insert_rods(
    world: &mut PhysicsWorld,
    rods: &mut Rods,
    plan: &Plan,
    world_from_root: &Isometry3<f64>,
    fixed_root: bool,
    collisions: bool,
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
        // a body held only by rods is not kept in the plane by any joint, and a floating
        // root lets the whole mechanism leave it
        let in_plane = fixed_root && r.end_links().all(|l| !plan.held_by_rods_only.contains(l));
        let gravity = if r.weight { gravity } else { Vector3::zeros() };
        let model = r.model.unwrap_or_else(|| {
            let planar = in_plane
                && scene.planar_axis.as_ref().is_some_and(|a| {
                    let base_y = world_from_base.rotation * Vector3::y();
                    base_y.cross(a).norm() < AXIS_TOLERANCE
                })
                && condition.is_planar(&world_from_base, &gravity, r.rod.length, AXIS_TOLERANCE);
            ElementModel::least(
                planar,
                matches!(condition, TipCondition::Pose(_) | TipCondition::Pin(_)),
            )
        });
        let desc = RodLinkDesc {
            name: r.name.clone(),
            rod: r.rod,
            model: Some(model),
            resolution: r.resolution,
            weight: r.weight,
            base_hold: r.base_hold,
            base: attach(&r.base_link, &r.link_from_base),
            tip,
            coupling: r.coupling,
            damping: r.damping,
            // a flexible link with a <collision> collides with the world (when collisions
            // become colliders at all)
            contact: r
                .contact_radius
                .filter(|_| collisions)
                .map(|radius| RodContact {
                    radius,
                    ..RodContact::for_section(&r.rod.section)
                }),
            stress: r.stress.clone(),
        };
        let handle = rods
            .insert(world, desc)
            .map_err(|source| (r.name.clone(), source))?;
        scene.rods.insert(r.name.clone(), handle);
    }
    Ok(())
}
