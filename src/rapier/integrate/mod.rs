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
//! their springs). A body whose rod ends on another dynamic body keeps its springs too: an
//! arm's link would feel the rod's stiffness explicitly (the shipped arm blew up), and two
//! free bodies stepped together on a rod released bent blew up within three steps (a fault
//! not found yet).

mod terms;

use std::collections::HashMap;

use nalgebra::{DMatrix, DVector, Vector3, Vector6};
use rapier3d::prelude::{PhysicsWorld, RigidBodyHandle};

use super::convert::{na_to_vector, vector_to_na};
use super::link::RodLink;
use terms::{stepped_bodies, terms, Body, Terms};

/// ρ∞, the generalised-α rule's spectral radius at infinite frequency.
const SPECTRAL_RADIUS: f64 = 0.6;

/// Steps the bodies that only rods hold (see the module docs), after the rods' wrenches at
/// the step's start have been applied as user loads. `memory` keeps the rule's
/// accelerations between steps. Returns, for each link in `links`' order, whether its
/// bodies were stepped here (its springs are then not needed).
pub(crate) fn step(
    world: &mut PhysicsWorld,
    links: &[&RodLink],
    memory: &mut HashMap<RigidBodyHandle, Vector6<f64>>,
) -> Vec<bool> {
    let mut flags = vec![false; links.len()];
    let substeps = world.integration_parameters.num_solver_iterations;
    if substeps < 2 {
        memory.clear();
        return flags;
    }
    let g = vector_to_na(world.gravity);
    let mut bodies: Vec<Body> = Vec::new();
    let mut index: HashMap<RigidBodyHandle, usize> = HashMap::new();
    for h in stepped_bodies(world, links) {
        if let Some(body) = world.bodies.get(h).and_then(|b| Body::of(h, b, &g)) {
            index.insert(h, bodies.len());
            bodies.push(body);
        }
    }
    memory.retain(|h, _| index.contains_key(h));
    if bodies.is_empty() {
        return flags;
    }
    let dt = f64::from(world.integration_parameters.dt);
    let all: Vec<Option<Terms>> = links
        .iter()
        .map(|l| terms(world, l, &bodies, &index, dt))
        .collect();
    let size = 6 * bodies.len();
    let (mut stiffness, mut damping) = (DMatrix::zeros(size, size), DMatrix::zeros(size, size));
    let mut known = DVector::<f64>::zeros(size);
    let mut load = DVector::<f64>::zeros(size);
    let mut xi = DVector::<f64>::zeros(size);
    let mut minv = DMatrix::<f64>::zeros(size, size);
    for (j, b) in bodies.iter().enumerate() {
        minv.view_mut((6 * j, 6 * j), (6, 6))
            .copy_from(&b.inverse_mass);
        xi.rows_mut(6 * j, 6).copy_from(&b.twist);
        load.rows_mut(6 * j, 6).copy_from(&b.load);
    }
    for (flag, terms) in flags.iter_mut().zip(&all) {
        let Some(t) = terms else { continue };
        *flag = true;
        // the wrench on end e about its centre of mass: −σ_e T_eᵀ (K δ_rel + C ξ_rel)
        let (e, v_rel) = (
            t.known(),
            t.ends
                .iter()
                .map(|x| x.velocity * x.sign)
                .sum::<Vector6<f64>>(),
        );
        for a in &t.ends {
            let Some(j) = a.slot else { continue };
            let (row_k, row_c) = (
                a.map.transpose() * t.stiffness,
                a.map.transpose() * t.damping,
            );
            for b in &t.ends {
                if let Some(l) = b.slot {
                    let s = a.sign * b.sign;
                    let mut view = stiffness.view_mut((6 * j, 6 * l), (6, 6));
                    view += row_k * b.map * s;
                    let mut view = damping.view_mut((6 * j, 6 * l), (6, 6));
                    view += row_c * b.map * s;
                }
            }
            let mut view = known.rows_mut(6 * j, 6);
            view -= row_k * e * a.sign;
            let mut view = load.rows_mut(6 * j, 6);
            view -= row_c * v_rel * a.sign;
        }
    }
    let rho = SPECTRAL_RADIUS;
    let (alpha_m, alpha_f) = ((2.0 * rho - 1.0) / (rho + 1.0), rho / (rho + 1.0));
    let gamma = 0.5 - alpha_m + alpha_f;
    let beta = 0.25 * (1.0 - alpha_m + alpha_f).powi(2);
    let physical = &minv * &load;
    let mut a_n = physical.clone();
    for (j, b) in bodies.iter().enumerate() {
        if let Some(stored) = memory.get(&b.handle) {
            a_n.rows_mut(6 * j, 6).copy_from(stored);
        }
    }
    let s = &xi * dt + &a_n * ((0.5 - beta) * dt * dt);
    let rhs = &physical
        - &a_n * alpha_m
        - &minv
            * (&stiffness * &s - &known + &damping * &a_n * (dt * (1.0 - gamma)))
            * (1.0 - alpha_f);
    let system = DMatrix::<f64>::identity(size, size) * (1.0 - alpha_m)
        + &minv * (&stiffness * (beta * dt * dt) + &damping * (gamma * dt)) * (1.0 - alpha_f);
    let a = match system.lu().solve(&rhs) {
        Some(a) if a.iter().all(|v| v.is_finite()) => a,
        _ => {
            memory.clear();
            return vec![false; links.len()];
        }
    };
    for (j, b) in bodies.iter().enumerate() {
        memory.insert(b.handle, a.fixed_rows::<6>(6 * j).into_owned());
    }
    let mut delta = &s + &a * (beta * dt * dt);
    let mut end = &xi + (&a_n * (1.0 - gamma) + &a * gamma) * dt;
    for t in all.iter().flatten() {
        if let Some((axis, radius)) = t.path {
            keep_length(t, &bodies, &axis, radius, dt, &mut delta, &mut end);
        }
    }
    hand_over(world, &bodies, &delta, &end, dt, substeps);
    flags
}

/// The tip of a rod far stiffer along its chord than across moves on a circle of radius
/// R: the relative displacement d (lateral part d⊥) shortens the chord by |d⊥|²/2R and the
/// relative velocity v by d⊥·v⊥/R, shared by the stepped ends in proportion to their
/// inverse masses.
fn keep_length(
    t: &Terms,
    bodies: &[Body],
    axis: &Vector3<f64>,
    radius: f64,
    dt: f64,
    delta: &mut DVector<f64>,
    end: &mut DVector<f64>,
) {
    let lateral = |x: Vector3<f64>| x - axis * axis.dot(&x);
    let d = lateral(t.relative(delta, t.known()).fixed_rows::<3>(3).into_owned());
    let v = lateral(
        t.relative(end, t.known() / dt)
            .fixed_rows::<3>(3)
            .into_owned(),
    );
    let (shift, rate) = (-d.norm_squared() / (2.0 * radius), -d.dot(&v) / radius);
    let stepped: Vec<(usize, f64)> = t
        .ends
        .iter()
        .filter_map(|e| e.slot.map(|j| (j, e.sign)))
        .collect();
    let total: f64 = stepped
        .iter()
        .map(|(j, _)| bodies[*j].inverse_mass[(3, 3)])
        .sum();
    if !(total > 0.0 && shift.is_finite() && rate.is_finite()) {
        return;
    }
    for (j, sign) in stepped {
        let share = bodies[j].inverse_mass[(3, 3)] / total * sign;
        let mut dl = delta.fixed_rows_mut::<3>(6 * j + 3);
        dl += axis * (shift * share);
        let mut vl = end.fixed_rows_mut::<3>(6 * j + 3);
        vl += axis * (rate * share);
    }
}

/// Gives each stepped body the start twist ξ₀ and the held load with which rapier's
/// substeps end at (Δ, V) (module docs).
fn hand_over(
    world: &mut PhysicsWorld,
    bodies: &[Body],
    delta: &DVector<f64>,
    end: &DVector<f64>,
    dt: f64,
    substeps: usize,
) {
    let c = (substeps as f64 + 1.0) / (2.0 * substeps as f64);
    for (j, b) in bodies.iter().enumerate() {
        let d = delta.fixed_rows::<6>(6 * j).into_owned();
        let v = end.fixed_rows::<6>(6 * j).into_owned();
        let start = (d / dt - v * c) / (1.0 - c);
        let acceleration = (v - start) / dt;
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
