//! Rods that collide with the world's colliders (`docs/contact.md` §5).
//!
//! Each update, a colliding rod's tube (from its last solution) asks the world for the
//! colliders near it ([`super::contact::nearby`]), the equilibrium is solved with them as
//! obstacles ([`crate::solve::solve_with_obstacles`]), and each contact force goes back, equal
//! and opposite, to the touched collider's body at the touching point, with the end
//! wrenches. A dynamic obstacle's pose is taken half a step ahead (as explicit coupling
//! takes the ends', `explicit`), so that the force held over rapier's substeps does not
//! pump energy into it.

use nalgebra::{Isometry3, Point3, Vector3};
use rapier3d::prelude::{CoefficientCombineRule, PhysicsWorld, Real, RigidBodyHandle};

use super::contact::{nearby, ContactQuery};
use super::convert::{na_to_vector, pose_to_na, vector_to_na};
use super::explicit;
use super::link::{Pending, RodLink, Surroundings, WorldContact};
use super::problem::bodies_of;
use crate::contact::{Environment, Tube};
use crate::solve::{solve_with_obstacles, ContactState, Problem, SolveError, Solver};

/// The colliders near `link` at this step as obstacles in W (`None` for a rod that does
/// not collide). The tube is the last solution's shape, or the straight rod of `problem`.
pub(crate) fn surroundings(
    world: &PhysicsWorld,
    link: &RodLink,
    problem: &Problem,
) -> Option<Surroundings> {
    let contact = link.desc.contact?;
    let length = link.desc.rod.length;
    let points: Vec<Vector3<f64>> = match link.solution() {
        Some(s) => s.shape.iter().map(|p| p.coords).collect(),
        None => (0..=link.segments)
            .map(|i| {
                let z = length * i as f64 / link.segments.max(1) as f64;
                (problem.world_from_base * Point3::new(0.0, 0.0, z)).coords
            })
            .collect(),
    };
    let tube = Tube::new(points, contact.radius);
    let query = ContactQuery {
        groups: contact.groups,
        margin: contact.reach * length,
        exclude: bodies_of(&link.desc).map(|(h, _)| h).collect(),
    };
    // the whole rod's contact compliance (docs/contact.md §5)
    let mut env =
        Environment::frictionless(Vec::new(), contact.radius).with_whole_rod_compliance(true);
    let mut colliders = Vec::new();
    for o in nearby(world, &tube, &query).obstacles {
        // a moving body's collider half a step ahead
        let obstacle = match o.body.and_then(|b| world.bodies.get(b)) {
            Some(b) if b.is_dynamic() && o.exact => {
                let now = pose_to_na(b.position());
                let ahead = explicit::predicted_pose(world, b);
                o.obstacle.transformed(&(ahead * now.inverse()))
            }
            _ => o.obstacle,
        };
        env.obstacles.push(obstacle);
        // μ of the pair, rapier's way: the rod's and the collider's, by the higher rule
        env.obstacle_friction
            .push(f64::from(CoefficientCombineRule::combine(
                contact.friction as Real,
                o.friction.0 as Real,
                contact.friction_combine_rule,
                o.friction.1,
            )));
        colliders.push((o.collider, o.body));
    }
    Some(Surroundings {
        environment: env,
        colliders,
    })
}

/// The contact solve of a pending problem, `None` when the link does not collide or nothing
/// is near it (then its own [`Solver`] solves, and its contacts are cleared). On success the
/// solution becomes the solver's (the next step's warm start either way), the contacts the
/// link's, with their colliders; the number of Newton iterations is returned.
pub(crate) fn solve(link: &mut RodLink, pending: &Pending) -> Option<Result<usize, SolveError>> {
    let near = match &pending.surroundings {
        Some(near) if !near.environment.is_empty() => near,
        _ => {
            link.contacts.clear();
            link.contact_warm = None;
            return None;
        }
    };
    let warm = warm_for(link, near, &pending.problem.world_from_base);
    let found = solve_with_obstacles(
        &pending.problem,
        &near.environment,
        &pending.params,
        warm.as_ref(),
    );
    Some(found.map(|c| {
        link.contacts = c
            .contacts
            .iter()
            .map(|f| WorldContact {
                collider: near.colliders[f.obstacle].0,
                body: near.colliders[f.obstacle].1,
                contact: *f,
            })
            .collect();
        let handles = near.colliders.iter().map(|(h, _)| *h).collect();
        // kept with its anchors and friction forces in W (the next step's B may have moved)
        let wb = pending.problem.world_from_base;
        let mut state = c.state;
        state.anchors = state
            .anchors
            .iter()
            .map(|a| (wb * Point3::from(*a)).coords)
            .collect();
        state.friction_forces = state
            .friction_forces
            .iter()
            .map(|t| wb.rotation * t)
            .collect();
        link.contact_warm = Some((handles, state));
        let iterations = c.solution.report.iterations;
        link.solver = Solver::with_solution(c.solution);
        iterations
    }))
}

/// The last contact state carried to this step's colliders: each collider's normal and
/// friction forces move to its new place in the list (a collider not seen before starts at
/// zero force); a rod that touched nothing last starts from its last solution with every
/// force zero. The anchor chain (the last equilibrium's nodes and joint centres) and the
/// friction forces were kept in W and are expressed in this step's base frame
/// `world_from_base`: an anchor stays where it was in W (a collider that moved does not
/// carry it along).
pub(crate) fn warm_for(
    link: &RodLink,
    now: &Surroundings,
    world_from_base: &Isometry3<f64>,
) -> Option<ContactState> {
    let elements = link.segments;
    let m_new = now.colliders.len();
    let slots = 2 * elements * m_new;
    let mut forces = vec![0.0; slots];
    let Some((before, state)) = link.contact_warm.as_ref() else {
        return link.solution().map(|s| ContactState {
            state: s.state.clone(),
            normal_forces: forces,
            friction_forces: Vec::new(),
            anchors: Vec::new(),
        });
    };
    let base_from_world = world_from_base.inverse();
    let mut friction = vec![Vector3::zeros(); slots];
    let m_old = before.len();
    for (j, (c, _)) in now.colliders.iter().enumerate() {
        let Some(i) = before.iter().position(|b| b == c) else {
            continue;
        };
        for e in 0..elements {
            for part in 0..2 {
                let old = e * 2 * m_old + part * m_old + i;
                let new = e * 2 * m_new + part * m_new + j;
                if let Some(f) = state.normal_forces.get(old) {
                    forces[new] = *f;
                }
                if let Some(t) = state.friction_forces.get(old) {
                    friction[new] = base_from_world.rotation * t;
                }
            }
        }
    }
    // the anchor chain, kept in W, in this step's B
    let anchors = state
        .anchors
        .iter()
        .map(|a| (base_from_world * Point3::from(*a)).coords)
        .collect();
    Some(ContactState {
        state: state.state.clone(),
        normal_forces: forces,
        friction_forces: friction,
        anchors,
    })
}

/// Adds each contact's reaction, −f at the touching point, to the touched dynamic bodies.
pub(crate) fn apply(world: &mut PhysicsWorld, contacts: &[WorldContact]) {
    for c in contacts {
        let Some(b) = c.body.and_then(|h| world.bodies.get_mut(h)) else {
            continue;
        };
        let f = -c.contact.force;
        if !b.is_dynamic() || !f.iter().all(|v| v.is_finite()) {
            continue;
        }
        let com = vector_to_na(b.center_of_mass());
        let torque = (c.contact.position - com).cross(&f);
        b.add_force(na_to_vector(&f), true);
        b.add_torque(na_to_vector(&torque), true);
    }
}

/// Clears the forces the last contacts put on their bodies (at the start of an update, so
/// that a body the rod no longer touches does not keep its reaction; the bodies touched
/// again are reset and given theirs with the ends' wrenches).
pub(crate) fn release(world: &mut PhysicsWorld, contacts: &[WorldContact]) {
    for h in touched(contacts) {
        if let Some(b) = world.bodies.get_mut(h) {
            b.reset_forces(true);
            b.reset_torques(true);
        }
    }
}

/// The bodies a link's contacts touched (their forces are reset with the ends' each update).
pub(crate) fn touched(contacts: &[WorldContact]) -> impl Iterator<Item = RigidBodyHandle> + '_ {
    contacts.iter().filter_map(|c| c.body)
}
