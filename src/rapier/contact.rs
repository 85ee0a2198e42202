//! What a rod touches in a rapier world: the colliders near its tube, as obstacles in W.
//!
//! The query runs on the world's broad phase (the collider boxes of its last step) with a
//! rapier `QueryFilter`: the rod's [`ContactQuery::groups`] against each collider's
//! collision groups, sensors excluded, and the bodies the rod is attached to excluded (a rod
//! does not collide with what holds it). Static, kinematic and dynamic colliders all count.
//! Balls, cuboids, capsules, half-spaces, cylinders, cones, convex polyhedra (round ones
//! too, but the round cuboid) and trimeshes known closed and oriented become the obstacle
//! they are ([`crate::contact::parry::obstacle_of`]); any other convex shape its tangent
//! plane at parry3d's closest points ([`ShapeContact::tangent_plane`], first order,
//! refreshed every query); other non-convex shapes are listed in [`Nearby::unsupported`]
//! and not touched.

use nalgebra::Vector3;
use rapier3d::prelude::{
    CoefficientCombineRule, ColliderHandle, InteractionGroups, PhysicsWorld, QueryFilter,
    QueryFilterFlags, RigidBodyHandle,
};

use super::convert::{na_to_vector, pose_to_na};
use crate::contact::parry::{contacts, obstacle_of, ShapeContact};
use crate::contact::{Obstacle, Tube};

/// How a rod looks for colliders.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactQuery {
    /// The rod's collision groups, tested against each collider's
    /// (`InteractionGroups::all()` by default: the rod meets every collider that accepts it).
    pub groups: InteractionGroups,
    /// How far from the tube a collider still counts \[m\] (default 0: set by the caller
    /// to what the rod may move in a step).
    pub margin: f64,
    /// Bodies whose colliders the rod never touches (those it is attached to).
    pub exclude: Vec<RigidBodyHandle>,
}

impl Default for ContactQuery {
    fn default() -> Self {
        Self {
            groups: InteractionGroups::all(),
            margin: 0.0,
            exclude: Vec::new(),
        }
    }
}

/// One collider near the rod, as an obstacle.
#[derive(Clone, Debug, PartialEq)]
pub struct WorldObstacle {
    /// The collider.
    pub collider: ColliderHandle,
    /// The body it is attached to (none for a collider without a parent).
    pub body: Option<RigidBodyHandle>,
    /// Its shape in W: exact for the kinds of [`obstacle_of`], a tangent plane otherwise.
    pub obstacle: Obstacle,
    /// Whether `obstacle` is the collider's own shape (not a tangent plane).
    pub exact: bool,
    /// The collider's friction coefficient and combine rule.
    pub friction: (f64, CoefficientCombineRule),
}

/// The colliders near a rod.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Nearby {
    /// The colliders as obstacles, in the order the broad phase gave them.
    pub obstacles: Vec<WorldObstacle>,
    /// Non-convex colliders within reach that the rod cannot touch (no distance function,
    /// and a tangent plane would cut through them).
    pub unsupported: Vec<ColliderHandle>,
}

/// The colliders of `world` within `query.margin` of `tube` (in W).
pub fn nearby(world: &PhysicsWorld, tube: &Tube, query: &ContactQuery) -> Nearby {
    let exclude = |_: ColliderHandle, co: &rapier3d::prelude::Collider| {
        co.parent().is_none_or(|b| !query.exclude.contains(&b))
    };
    let filter = QueryFilter {
        flags: QueryFilterFlags::EXCLUDE_SENSORS,
        groups: Some(query.groups),
        predicate: Some(&exclude),
        ..QueryFilter::default()
    };
    let pipeline = world.broad_phase.as_query_pipeline(
        world.narrow_phase.query_dispatcher(),
        &world.bodies,
        &world.colliders,
        filter,
    );
    let reach = tube.bounds.loosened(query.margin);
    let aabb = rapier3d::parry::bounding_volume::Aabb::new(
        na_to_vector(&reach.min),
        na_to_vector(&reach.max),
    );
    let mut out = Nearby::default();
    for (handle, co) in pipeline.intersect_aabb_conservative(aabb) {
        let world_from_shape = pose_to_na(co.position());
        let shape = co.shape();
        let body = co.parent();
        let friction = (f64::from(co.friction()), co.friction_combine_rule());
        if let Some(obstacle) = obstacle_of(shape, &world_from_shape) {
            let exact = true;
            out.obstacles.push(WorldObstacle {
                collider: handle,
                body,
                obstacle,
                exact,
                friction,
            });
            continue;
        }
        if !shape.is_convex() {
            out.unsupported.push(handle);
            continue;
        }
        let nearest: Option<ShapeContact> = contacts(tube, shape, &world_from_shape, query.margin)
            .into_iter()
            .min_by(|a, b| a.distance.total_cmp(&b.distance));
        if let Some(c) = nearest {
            out.obstacles.push(WorldObstacle {
                collider: handle,
                body,
                obstacle: c.tangent_plane(),
                exact: false,
                friction,
            });
        }
    }
    out
}

/// The point of `obstacle` a contact at the node `x` (W) presses on: the closest surface
/// point, where the reaction goes back to the collider's body.
pub fn contact_point(obstacle: &Obstacle, x: &Vector3<f64>) -> Vector3<f64> {
    obstacle.proximity(x).closest
}

#[cfg(test)]
mod tests {
    use super::*;
    use rapier3d::prelude::{ColliderBuilder, Group, RigidBodyBuilder, Vector};

    fn straight_tube() -> Tube {
        let points = (0..=10)
            .map(|i| Vector3::new(0.0, 0.0, 0.1 * f64::from(i)))
            .collect();
        Tube::new(points, 0.01)
    }

    /// A world with a fixed ball, a dynamic box, a kinematic cylinder, a far ball and a
    /// ball in another collision group, stepped once so that the broad phase knows them.
    fn world() -> (PhysicsWorld, Vec<ColliderHandle>) {
        let mut w = PhysicsWorld::default();
        let fixed = w.insert_body(RigidBodyBuilder::fixed());
        let ball = w.insert_collider(
            ColliderBuilder::ball(0.1).translation(Vector::new(0.12, 0.0, 0.5)),
            Some(fixed),
        );
        let (_, boxed) = w.insert(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(-0.2, 0.0, 0.8))
                .gravity_scale(0.0),
            ColliderBuilder::cuboid(0.15, 0.1, 0.1),
        );
        let (_, cylinder) = w.insert(
            RigidBodyBuilder::kinematic_position_based().translation(Vector::new(0.0, 0.1, 0.3)),
            ColliderBuilder::cylinder(0.05, 0.08),
        );
        let (_, far) = w.insert(
            RigidBodyBuilder::fixed().translation(Vector::new(3.0, 0.0, 0.0)),
            ColliderBuilder::ball(0.1),
        );
        let other_group = w.insert_collider(
            ColliderBuilder::ball(0.1)
                .translation(Vector::new(-0.12, 0.0, 0.2))
                .collision_groups(InteractionGroups::new(
                    Group::GROUP_2,
                    Group::GROUP_2,
                    Default::default(),
                )),
            Some(fixed),
        );
        w.step();
        (w, vec![ball, boxed, cylinder, far, other_group])
    }

    #[test]
    fn the_query_finds_near_colliders_of_every_body_type_in_the_rods_groups() {
        let (w, handles) = world();
        let query = ContactQuery {
            groups: InteractionGroups::new(Group::GROUP_1, Group::GROUP_1, Default::default()),
            margin: 0.05,
            ..ContactQuery::default()
        };
        let near = nearby(&w, &straight_tube(), &query);
        let found: Vec<ColliderHandle> = near.obstacles.iter().map(|o| o.collider).collect();
        for (h, what) in handles
            .iter()
            .zip(["fixed ball", "dynamic box", "kinematic cylinder"])
        {
            assert!(found.contains(h), "{what} not found: {near:?}");
        }
        assert!(!found.contains(&handles[3]), "the far ball is out of reach");
        assert!(
            !found.contains(&handles[4]),
            "the other group is filtered out"
        );
        let of = |h: ColliderHandle| near.obstacles.iter().find(|o| o.collider == h);
        assert!(of(handles[0]).is_some_and(|o| o.exact));
        assert!(of(handles[1]).is_some_and(|o| o.exact));
        // the cylinder is met as it is (its axis is along y, so its flat end at y = 0.05
        // faces the rod: gap 0.05 − r)
        let plane = of(handles[2]).expect("cylinder");
        assert!(plane.exact);
        assert!(matches!(plane.obstacle, Obstacle::Cylinder { .. }));
        let gap = plane
            .obstacle
            .proximity(&Vector3::new(0.0, 0.0, 0.3))
            .distance
            - 0.01;
        assert!((gap - 0.04).abs() < 1e-5, "cylinder gap {gap}");
        // the ball's obstacle is the ball, in W
        let ball = &of(handles[0]).expect("ball").obstacle;
        let g = ball.proximity(&Vector3::new(0.0, 0.0, 0.5)).distance;
        assert!((g - 0.02).abs() < 1e-6, "ball gap {g}");
        // with all groups, the other-group ball is found too
        let all = nearby(
            &w,
            &straight_tube(),
            &ContactQuery {
                margin: 0.05,
                ..Default::default()
            },
        );
        assert!(all.obstacles.iter().any(|o| o.collider == handles[4]));
    }

    #[test]
    fn the_bodies_holding_the_rod_are_excluded() {
        let (w, handles) = world();
        let parent = w.colliders[handles[0]]
            .parent()
            .expect("the ball has a body");
        let query = ContactQuery {
            margin: 0.05,
            exclude: vec![parent],
            ..ContactQuery::default()
        };
        let near = nearby(&w, &straight_tube(), &query);
        assert!(near.obstacles.iter().all(|o| o.body != Some(parent)));
        assert!(near.obstacles.iter().any(|o| o.collider == handles[1]));
    }
}
