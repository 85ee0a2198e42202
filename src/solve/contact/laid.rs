//! The contact forces a laid start begins with: a rod that starts lying on its obstacles (a
//! rope draped over a cylinder) is far from balanced with no contact force at all, and a
//! semismooth Newton step from λ = 0 sees its barely open contacts as inactive (κg > λ), so
//! that a rope with wL³/EI ≈ 10⁴ falls through its first steps. The start's forces are
//! instead the least-squares balance of its joint rows by the touching candidates' forces,
//!
//!   min_z ‖r₀ + A z‖,   z = (λ_n, λ_t) of every candidate within [`TOUCHING`] of its
//!   obstacle,  A's columns = ∂r/∂z (the joint rows τ̃/k are linear in the forces),
//!
//! r₀ the joint rows with no contact force, solved by SVD (the least-norm z where the
//! forces are indeterminate, as a rope's tangential forces between pins are), then
//! λ_n ← max(λ_n, 0) and λ_t cut to the friction cone ‖λ_t‖ ≤ μλ_n. Newton starts from
//! these with the contacts active.

use nalgebra::{DMatrix, Vector2, Vector3};

use super::super::system::System;
use super::eval::{evaluate, ContactState};
use super::friction::basis;
use crate::contact::Environment;

/// A candidate touches at the start when its gap is within this fraction of the tube's
/// radius (plus 1e-6 L for a centreline rod).
const TOUCHING: f64 = 0.05;

/// `x` with the least-squares contact forces of its touching candidates (see the module).
pub(super) fn with_laid_forces(
    system: &System,
    env: &Environment,
    x: ContactState,
) -> ContactState {
    let x = if env.has_friction() {
        x.with_friction_stored()
    } else {
        x
    };
    let base = evaluate(system, env, &x, 1.0);
    let rows = base.ev.tau.len();
    let reach = TOUCHING * env.radius + 1e-6 * system.rod.length;
    let touching: Vec<_> = base
        .pairs
        .iter()
        .filter(|p| p.kept && p.gap.abs() <= reach)
        .collect();
    if touching.is_empty() {
        return x;
    }
    let friction = env.has_friction();
    let per = if friction { 3 } else { 1 };
    let r0 = base.scaled.rows(0, rows).into_owned();
    let mut a = DMatrix::zeros(rows, per * touching.len());
    // unit forces (normal, then the two tangents) in the scale of a typical contact force
    let unit = (r0.amax() * base.ev.stiffness.amax()).max(1e-300) / system.rod.length;
    for (j, p) in touching.iter().enumerate() {
        let t = basis(&p.proximity.normal);
        for d in 0..per {
            let mut trial = x.clone();
            match d {
                0 => trial.normal_forces[p.slot] = unit,
                _ => trial.friction_forces[p.slot] = t.column(d - 1) * unit,
            }
            let e = evaluate(system, env, &trial, 1.0);
            let column = (e.scaled.rows(0, rows) - &r0) / unit;
            a.set_column(per * j + d, &column);
        }
    }
    let Ok(z) = a.clone().svd(true, true).solve(&(-&r0), 1e-12 * a.amax()) else {
        return x;
    };
    let mut out = x;
    for (j, p) in touching.iter().enumerate() {
        let normal = z[per * j].max(0.0);
        out.normal_forces[p.slot] = normal;
        if friction {
            let t = basis(&p.proximity.normal);
            let mut tangential: Vector3<f64> = t * Vector2::new(z[per * j + 1], z[per * j + 2]);
            let cone = env.friction_of(p.obstacle) * normal;
            if tangential.norm() > cone {
                tangential *= cone / tangential.norm();
            }
            out.friction_forces[p.slot] = tangential;
        }
    }
    out
}
