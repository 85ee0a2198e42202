//! Bodies that only rods hold, stepped with the rods' exact tangent stiffness and their
//! own mass (`docs/coupling.md`, "Bodies that only rods hold").
//!
//! A payload on a rod from a wall, a platform on rods from fixed or kinematic supports: no
//! joint of the world holds them, so their motion is the rods' and
//! their own inertia alone. rapier's joint motors cannot carry a rod's coupled 6×6
//! stiffness without inflating it (which slows the modes and dissipates their energy) or
//! leaving its Gauss–Seidel rows coupled (which needs many sweeps). These bodies are stepped
//! here instead, by the generalised-α rule (Chung & Hulbert 1993) on the rods linearised
//! about the current poses, and rapier is handed the result:
//!
//! | symbol | identifier |
//! |---|---|
//! | ξ = \[ω; v\] (a body's twist at its centre of mass, W) | `Body::twist` |
//! | F_n = \[τ; f\]: the rods' wrenches, contacts, user loads, gravity, rod damping at the step's start | `Body::load` |
//! | K, C = τ_d K (the rods' tangent stiffness and damping in the bodies' twists) | `stiffness`, `damping` |
//! | T: a twist at the centre of mass c → the twist at the rod's tip point p | [`twist_to_point`] |
//! | M⁻¹ | `Body::inverse_mass` |
//!
//! With s = hξ + h²(½ − β)a_n, the step solves
//! \[(1 − α_m) I + (1 − α_f) M⁻¹(βh²K + γhC)\] a = M⁻¹\[F_n − (1 − α_f)(K s − e + h(1 − γ) C a_n)\] − α_m a_n,
//! then Δ = s + βh² a, V = ξ + h((1 − γ)a_n + γ a); e is what the rods' other ends (fixed or
//! kinematic) and the lever arms' arcs contribute to the relative motion. With the spectral
//! radius ρ∞ = 0.6 the rule is second order, damps a resolved mode by O((ωh)³) a step (a
//! payload ringing on a cantilever at 60 Hz keeps 0.996 of its amplitude per period) and the
//! directions no step resolves (a rod's axial stiffness on a payload) by 40 % a step. (With
//! ρ∞ = 0.9 a payload released from an S-bent rod, whose rotation rings at ωh ≈ 1, grew
//! until its rod failed.) A rod far stiffer along its
//! chord than across keeps its length: its tip moves on the circle of radius L/1.2 that a
//! bent cantilever's tip follows, not along the linearisation's straight line.
//!
//! rapier's n substeps of symplectic Euler with a held acceleration ā from a start twist ξ₀
//! end at ξ₀ + hā and Δ = hξ₀ + c h²ā, c = (n + 1)/(2n): so ξ₀ = (Δ/h − cV)/(1 − c), and the
//! body gets ξ₀ and the load M ā − m g for the step (n ≥ 2: with one substep the links keep
//! their springs). A body whose rod ends on another dynamic body is not stepped here: an
//! arm's link would feel the rod's stiffness explicitly (the shipped arm blew up), and two
//! free bodies stepped together on a rod released bent blew up within three steps (a fault
//! not found yet). When it is a rider (one rod, clamped, from one other dynamic body) it is
//! condensed into that body (`rider`); otherwise it keeps its springs.

mod terms;

use std::collections::HashMap;

use nalgebra::{Matrix6, Vector3, Vector6};
use rapier3d::prelude::{PhysicsWorld, RigidBodyHandle};

use super::convert::{na_to_vector, vector_to_na};
use super::handle::Arena;
use super::link::RodLink;
use terms::{stepped_bodies, terms, Body, Terms};

/// ρ∞, the generalised-α rule's spectral radius at infinite frequency.
const SPECTRAL_RADIUS: f64 = 0.6;

/// What the step keeps between calls: the rule's accelerations of each stepped body, and
/// buffers, so that a settled step allocates nothing.
#[derive(Clone, Debug, Default)]
pub(crate) struct Work {
    memory: HashMap<RigidBodyHandle, Vector6<f64>>,
    bodies: Vec<Body>,
    index: HashMap<RigidBodyHandle, usize>,
    terms: Vec<Option<Terms>>,
    pub(super) candidates: Vec<RigidBodyHandle>,
    pub(super) excluded: Vec<RigidBodyHandle>,
    /// For each link in the arena's order, whether its bodies were stepped here.
    pub(crate) flags: Vec<bool>,
}

/// Steps the bodies that only rods hold (see the module docs), after the rods' wrenches at
/// the step's start have been applied as user loads; `work.flags` then tells, for each link
/// in `links`' order, whether its bodies were stepped here (its springs are then not
/// needed). Each stepped body's rods end on fixed or kinematic bodies, so each body is its
/// own 6×6 system.
pub(crate) fn step(world: &mut PhysicsWorld, links: &Arena<RodLink>, work: &mut Work) {
    work.flags.clear();
    work.flags.extend(links.values().map(|_| false));
    let substeps = world.integration_parameters.num_solver_iterations;
    if substeps < 2 {
        work.memory.clear();
        return;
    }
    let g = vector_to_na(world.gravity);
    stepped_bodies(world, links, work);
    work.bodies.clear();
    work.index.clear();
    for &h in &work.candidates {
        if let Some(body) = world.bodies.get(h).and_then(|b| Body::of(h, b, &g)) {
            work.index.insert(h, work.bodies.len());
            work.bodies.push(body);
        }
    }
    let index = &work.index;
    work.memory.retain(|h, _| index.contains_key(h));
    if work.bodies.is_empty() {
        return;
    }
    let dt = f64::from(world.integration_parameters.dt);
    work.terms.clear();
    for link in links.values() {
        let t = terms(world, link, &work.bodies, &work.index, dt);
        work.terms.push(t);
    }
    // each body's stiffness, damping, the known motion's force and the damping at the
    // step's start: the wrench on end e about its centre of mass is −σ_e T_eᵀ(K δ_rel + C ξ_rel)
    for (flag, terms) in work.flags.iter_mut().zip(&work.terms) {
        let Some(t) = terms else { continue };
        *flag = true;
        let (e, v_rel) = (t.known(), t.relative_velocity());
        for a in &t.ends {
            let Some(j) = a.slot else { continue };
            let (row_k, row_c) = (
                a.map.transpose() * t.stiffness,
                a.map.transpose() * t.damping,
            );
            let b = &mut work.bodies[j];
            b.stiffness += row_k * a.map;
            b.damping += row_c * a.map;
            b.known -= row_k * e * a.sign;
            b.load -= row_c * v_rel * a.sign;
        }
    }
    let rho = SPECTRAL_RADIUS;
    let (alpha_m, alpha_f) = ((2.0 * rho - 1.0) / (rho + 1.0), rho / (rho + 1.0));
    let gamma = 0.5 - alpha_m + alpha_f;
    let beta = 0.25 * (1.0 - alpha_m + alpha_f).powi(2);
    for b in work.bodies.iter_mut() {
        // (1 − α_m)I + (1 − α_f)M⁻¹(βh²K + γhC) a = M⁻¹[F_n − (1 − α_f)(K s − e + h(1 − γ)C a_n)] − α_m a_n
        let physical = b.inverse_mass * b.load;
        let a_n = work.memory.get(&b.handle).copied().unwrap_or(physical);
        let s = b.twist * dt + a_n * ((0.5 - beta) * dt * dt);
        let rhs = physical
            - a_n * alpha_m
            - b.inverse_mass
                * (b.stiffness * s - b.known + b.damping * a_n * (dt * (1.0 - gamma)))
                * (1.0 - alpha_f);
        let system = Matrix6::identity() * (1.0 - alpha_m)
            + b.inverse_mass
                * (b.stiffness * (beta * dt * dt) + b.damping * (gamma * dt))
                * (1.0 - alpha_f);
        let Some(a) = system
            .lu()
            .solve(&rhs)
            .filter(|a| a.iter().all(|v| v.is_finite()))
        else {
            work.memory.clear();
            work.flags.iter_mut().for_each(|f| *f = false);
            return;
        };
        work.memory.insert(b.handle, a);
        b.delta = s + a * (beta * dt * dt);
        b.end = b.twist + (a_n * (1.0 - gamma) + a * gamma) * dt;
    }
    for t in work.terms.iter().flatten() {
        if let Some((axis, radius)) = t.path {
            keep_length(t, &mut work.bodies, &axis, radius, dt);
        }
    }
    hand_over(world, &work.bodies, dt, substeps);
}

/// The tip of a rod far stiffer along its chord than across moves on a circle of radius
/// R: the relative displacement d (lateral part d⊥) shortens the chord by |d⊥|²/2R and the
/// relative velocity v by d⊥·v⊥/R, taken by the stepped end.
fn keep_length(t: &Terms, bodies: &mut [Body], axis: &Vector3<f64>, radius: f64, dt: f64) {
    let Some(end) = t.ends.iter().find(|e| e.slot.is_some()) else {
        return;
    };
    let Some(j) = end.slot else { return };
    let lateral = |x: Vector3<f64>| x - axis * axis.dot(&x);
    let (known, b) = (t.known(), &bodies[j]);
    let d = lateral(
        (end.map * b.delta * end.sign + known)
            .fixed_rows::<3>(3)
            .into_owned(),
    );
    let v = lateral(
        (end.map * b.end * end.sign + known / dt)
            .fixed_rows::<3>(3)
            .into_owned(),
    );
    let (shift, rate) = (-d.norm_squared() / (2.0 * radius), -d.dot(&v) / radius);
    if !(shift.is_finite() && rate.is_finite()) {
        return;
    }
    let b = &mut bodies[j];
    let mut dl = b.delta.fixed_rows_mut::<3>(3);
    dl += axis * (shift * end.sign);
    let mut vl = b.end.fixed_rows_mut::<3>(3);
    vl += axis * (rate * end.sign);
}

/// Gives each stepped body the start twist ξ₀ and the held load with which rapier's
/// substeps end at (Δ, V) (module docs).
fn hand_over(world: &mut PhysicsWorld, bodies: &[Body], dt: f64, substeps: usize) {
    let c = (substeps as f64 + 1.0) / (2.0 * substeps as f64);
    for b in bodies {
        let start = (b.delta / dt - b.end * c) / (1.0 - c);
        let acceleration = (b.end - start) / dt;
        let torque = b.inertia * acceleration.fixed_rows::<3>(0);
        let force = (acceleration.fixed_rows::<3>(3) - b.gravity) * b.mass;
        if let Some(rb) = world.bodies.get_mut(b.handle) {
            rb.set_angvel(na_to_vector(&start.fixed_rows::<3>(0).into_owned()), true);
            rb.set_linvel(na_to_vector(&start.fixed_rows::<3>(3).into_owned()), true);
            rb.reset_forces(true);
            rb.reset_torques(true);
            rb.add_force(na_to_vector(&force), true);
            rb.add_torque(na_to_vector(&torque), true);
        }
    }
}
