//! What the step needs of the bodies and the rods: each stepped body's mass, twist and
//! load, each rod's two ends at its tip point, its tangent stiffness and damping, and which
//! bodies can be stepped at all (see the parent module).

use std::collections::HashMap;

use nalgebra::{Matrix3, Matrix6, Point3, Rotation3, SymmetricEigen, Vector3, Vector6};
use rapier3d::prelude::{PhysicsWorld, RigidBody, RigidBodyHandle, RigidBodyType};

use super::super::convert::{pose_to_na, rotation_to_na, vector_to_na};
use super::super::handle::Arena;
use super::super::link::{Coupling, LinkTip, RodLink};
use super::super::spring::held_by_joints;
use super::Work;
use crate::math::so3::hat;

/// A translational stiffness this many times the next one is the rod's axial direction.
const AXIAL_DOMINANCE: f64 = 10.0;

/// T: the twist at a body's centre of mass c → the twist at the point p,
/// \[ω; v_p\] = \[ω; v_c − (p − c)^ ω\]; Tᵀ moves a wrench at p to one about c.
pub(super) fn twist_to_point(arm: &Vector3<f64>) -> Matrix6<f64> {
    let mut t = Matrix6::identity();
    t.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-hat(arm)));
    t
}

fn six(angular: Vector3<f64>, linear: Vector3<f64>) -> Vector6<f64> {
    let mut v = Vector6::zeros();
    v.fixed_rows_mut::<3>(0).copy_from(&angular);
    v.fixed_rows_mut::<3>(3).copy_from(&linear);
    v
}

/// One body that only rods hold.
#[derive(Clone, Debug)]
pub(super) struct Body {
    pub(super) handle: RigidBodyHandle,
    pub(super) com: Vector3<f64>,
    pub(super) twist: Vector6<f64>,
    pub(super) inverse_mass: Matrix6<f64>,
    pub(super) mass: f64,
    pub(super) inertia: Matrix3<f64>,
    pub(super) gravity: Vector3<f64>,
    pub(super) load: Vector6<f64>,
    /// Σ TᵀKT and Σ TᵀCT over the body's rods.
    pub(super) stiffness: Matrix6<f64>,
    pub(super) damping: Matrix6<f64>,
    /// −Σ σ TᵀK e over the body's rods: what the known motion adds to F_{n+1}.
    pub(super) known: Vector6<f64>,
    /// The step's result: Δ and V.
    pub(super) delta: Vector6<f64>,
    pub(super) end: Vector6<f64>,
}

impl Body {
    pub(super) fn of(handle: RigidBodyHandle, b: &RigidBody, g: &Vector3<f64>) -> Option<Self> {
        let props = b.mass_properties().local_mprops;
        let local = props.reconstruct_inverse_inertia_matrix();
        let local = Matrix3::from_column_slice(&local.to_cols_array().map(f64::from));
        let r = rotation_to_na(*b.rotation())
            .to_rotation_matrix()
            .into_inner();
        let inverse_inertia = r * local * r.transpose();
        let inverse_mass = f64::from(props.inv_mass);
        let inertia = inverse_inertia.try_inverse()?;
        if !(inverse_mass > 0.0 && inertia.iter().all(|v| v.is_finite())) {
            return None;
        }
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&inverse_inertia);
        m.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(Matrix3::identity() * inverse_mass));
        let mass = 1.0 / inverse_mass;
        let gravity = g * f64::from(b.gravity_scale());
        // what rapier would apply over the step: the user loads set so far (the rods'
        // wrenches at the step's start, contacts) and gravity
        let load = six(
            vector_to_na(b.user_torque()),
            vector_to_na(b.user_force()) + gravity * mass,
        );
        Some(Self {
            handle,
            com: vector_to_na(b.center_of_mass()),
            twist: six(vector_to_na(b.angvel()), vector_to_na(b.linvel())),
            inverse_mass: m,
            mass,
            inertia,
            gravity,
            load,
            stiffness: Matrix6::zeros(),
            damping: Matrix6::zeros(),
            known: Vector6::zeros(),
            delta: Vector6::zeros(),
            end: Vector6::zeros(),
        })
    }
}

/// One end of a rod, at the rod's tip point p.
#[derive(Clone, Debug)]
pub(super) struct End {
    /// The body's place among the stepped bodies, `None` for a fixed or kinematic end.
    pub(super) slot: Option<usize>,
    /// σ: +1 for the tip end, −1 for the base end (δ_rel = σ_t δ_t + σ_s δ_s).
    pub(super) sign: f64,
    /// T of the body at p.
    pub(super) map: Matrix6<f64>,
    /// The body's twist at p now.
    pub(super) velocity: Vector6<f64>,
    /// What of its motion over the step is known, as a twist at p: all of it for an end not
    /// stepped here, (hω; hv + (exp(hω̂) − I)(p − c)) at its current velocities; for a
    /// stepped end the second-order remainder of its lever arm's arc, whose first order is TΔ.
    pub(super) motion: Vector6<f64>,
}

/// A rod between stepped bodies (or one stepped body and a fixed or kinematic one).
#[derive(Clone, Debug)]
pub(super) struct Terms {
    pub(super) ends: [End; 2],
    pub(super) stiffness: Matrix6<f64>,
    pub(super) damping: Matrix6<f64>,
    /// The chord direction and the tip path's radius, for a rod far stiffer along its chord.
    pub(super) path: Option<(Vector3<f64>, f64)>,
}

impl Terms {
    /// e = Σ σ m over both ends.
    pub(super) fn known(&self) -> Vector6<f64> {
        self.ends.iter().map(|e| e.motion * e.sign).sum()
    }

    /// ξ_rel = Σ σ T ξ over both ends, at the step's start.
    pub(super) fn relative_velocity(&self) -> Vector6<f64> {
        self.ends.iter().map(|e| e.velocity * e.sign).sum()
    }
}

/// Whether a link can be stepped here: implicit, solved in this step with its tip
/// stiffness, its tip a clamp or a pin on a body.
fn eligible(link: &RodLink) -> bool {
    link.desc.coupling == Coupling::Implicit
        && link.last_error.is_none()
        && matches!(link.desc.tip, LinkTip::Clamp(_) | LinkTip::Pin(_))
        && link.solution().is_some_and(|s| s.tip_stiffness.is_some())
}

/// The bodies of a link's two ends (base, tip), when its tip is on a body.
fn ends(link: &RodLink) -> Option<[RigidBodyHandle; 2]> {
    link.desc.tip.body().map(|t| [link.desc.base.body, t])
}

/// The rod's chord direction and the radius of its tip's path, when its tip stiffness is
/// dominated by the chord: a cantilever's or a guided beam's tip under a lateral
/// displacement u shortens by 0.6·u²/L, a circle of radius L/1.2 to second order.
fn axial_path(
    k: &Matrix6<f64>,
    p: &Vector3<f64>,
    base: Option<Vector3<f64>>,
) -> Option<(Vector3<f64>, f64)> {
    let chord = p - base?;
    let length = chord.norm();
    let block: Matrix3<f64> = k.fixed_view::<3, 3>(3, 3).into_owned();
    let eig = SymmetricEigen::new((block + block.transpose()) * 0.5);
    let mut order = [0usize, 1, 2];
    order.sort_by(|a, b| eig.eigenvalues[*b].total_cmp(&eig.eigenvalues[*a]));
    let axis = eig.eigenvectors.column(order[0]).into_owned();
    let dominant = eig.eigenvalues[order[0]] > AXIAL_DOMINANCE * eig.eigenvalues[order[1]].max(0.0);
    (dominant && length > 0.0 && axis.dot(&chord).abs() > 0.9 * length)
        .then(|| (axis * axis.dot(&chord).signum(), length / 1.2))
}

/// The dynamic bodies no joint holds that the eligible links touch, less those that some
/// link touches in a way not stepped here, and less those whose rod ends on another
/// dynamic body (and so on, across rods): a rod between two stepped bodies released from a
/// bent shape was measured to blow up within three steps, so only rods from fixed or
/// kinematic bodies are stepped here for now.
pub(super) fn stepped_bodies(world: &PhysicsWorld, links: &Arena<RodLink>, work: &mut Work) {
    let (candidates, excluded) = (&mut work.candidates, &mut work.excluded);
    candidates.clear();
    excluded.clear();
    for link in links.values() {
        let ok = eligible(link);
        for h in [Some(link.desc.base.body), link.desc.tip.body()]
            .into_iter()
            .flatten()
        {
            let free = world
                .bodies
                .get(h)
                .is_some_and(|b| b.is_dynamic() && !held_by_joints(world, h));
            if !ok {
                excluded.push(h);
            } else if free && !candidates.contains(&h) {
                candidates.push(h);
            }
        }
        if let LinkTip::Guide {
            carried: Some(b), ..
        } = link.desc.tip
        {
            excluded.push(b);
        }
    }
    let dynamic = |h: &RigidBodyHandle| world.bodies.get(*h).is_some_and(|b| b.is_dynamic());
    for [a, b] in links.values().filter_map(ends) {
        for (h, other) in [(a, b), (b, a)] {
            if candidates.contains(&h) && dynamic(&other) && !excluded.contains(&h) {
                excluded.push(h);
            }
        }
    }
    candidates.retain(|h| !excluded.contains(h));
}

/// A link's terms over the step, or `None` when neither end is stepped.
pub(super) fn terms(
    world: &PhysicsWorld,
    link: &RodLink,
    bodies: &[Body],
    index: &HashMap<RigidBodyHandle, usize>,
    dt: f64,
) -> Option<Terms> {
    let [base, tip] = ends(link)?;
    let (ib, it) = (index.get(&base).copied(), index.get(&tip).copied());
    if !eligible(link) || (ib.is_none() && it.is_none()) {
        return None;
    }
    let solution = link.solution()?;
    let k = solution.tip_stiffness?;
    let k = (k + k.transpose()) * 0.5;
    let p = solution.tip.translation.vector;
    let end = |h: RigidBodyHandle, slot: Option<usize>, sign: f64| -> Option<End> {
        let b = world.bodies.get(h)?;
        let (com, w, v) = match slot {
            Some(j) => (
                bodies[j].com,
                bodies[j].twist.fixed_rows::<3>(0).into_owned(),
                bodies[j].twist.fixed_rows::<3>(3).into_owned(),
            ),
            None if b.is_fixed() => (
                vector_to_na(b.center_of_mass()),
                Vector3::zeros(),
                Vector3::zeros(),
            ),
            None => (
                vector_to_na(b.center_of_mass()),
                vector_to_na(b.angvel()),
                vector_to_na(b.linvel()),
            ),
        };
        let arm = p - com;
        let map = twist_to_point(&arm);
        let turned = Rotation3::from_scaled_axis(w * dt) * arm - arm;
        let motion = match slot {
            Some(_) => six(Vector3::zeros(), turned - (w * dt).cross(&arm)),
            // a kinematic body told where to be at the step's end goes there
            None if b.body_type() == RigidBodyType::KinematicPositionBased => {
                let (now, next) = (pose_to_na(b.position()), pose_to_na(b.next_position()));
                let moved = next * now.inverse();
                six(
                    moved.rotation.scaled_axis(),
                    (moved * Point3::from(p)).coords - p,
                )
            }
            None => six(w * dt, v * dt + turned),
        };
        let velocity = match slot {
            None if b.body_type() == RigidBodyType::KinematicPositionBased => motion / dt,
            _ => map * six(w, v),
        };
        Some(End {
            slot,
            sign,
            map,
            velocity,
            motion,
        })
    };
    Some(Terms {
        ends: [end(tip, it, 1.0)?, end(base, ib, -1.0)?],
        stiffness: k,
        damping: k * link.desc.damping,
        path: axial_path(&k, &p, solution.shape.first().map(|q| q.coords)),
    })
}
