//! A guidewire pushed through a 90° bend of a channel (issue 19), shared by
//! `examples/guidewire.rs` (timings) and `tests/contact/guidewire.rs` (its claims).
//!
//! The wire: 20 cm of nitinol-like rod, E = 50 GPa, r = 0.3 mm (EI = 3.2e-4 N·m²),
//! weightless (the channel lies flat: its floor carries the weight out of the plane),
//! frictionless. The channel, in W's x–z plane: a bore of radius 1 mm along +z from
//! z = −0.2 m to z = 0.1 m, then a 90° bend of radius 30 mm (about its centreline) turning
//! to +x, then 0.12 m along +x. Its two walls are rows of obstacles whose surfaces are
//! 1 mm from the channel's centreline: capsules of radius 0.5 mm along the walls (the
//! bend as 16 straight capsules on each side), or along the bend spheres of radius 1 mm
//! 1 mm apart (beads, bumps of 0.13 mm) between the straight capsules.
//!
//! Insertion: the wire's base is clamped on the channel's centreline, along +z, and
//! advanced from z = −0.19 m (its tip 1 cm into the channel, the straight wire clear of
//! both walls) to z = 0 in steps of one element, each solve warm-started from the last
//! equilibrium fed forward through its own shape by the step
//! (`rodchain::solve::ContactState::fed`), a failed step halved: what a hand pushing a
//! wire does.

use nalgebra::{Isometry3, Translation3, Vector3};
use rodchain::contact::{Environment, Obstacle};
use rodchain::math::Wrench;
use rodchain::rod::{ElementModel, Material, Rod, Section};
use rodchain::solve::{
    solve_with_obstacles, ContactSolution, ContactState, LoadFrame, Problem, SolveError,
    SolveParams, TipCondition,
};

/// The wire's length \[m\] and radius \[m\].
pub const LENGTH: f64 = 0.2;
pub const RADIUS: f64 = 3e-4;
/// The channel's bore radius \[m\], its bend's radius \[m\] and where the bend starts (z).
pub const BORE: f64 = 1e-3;
pub const BEND: f64 = 0.03;
pub const BEND_AT: f64 = 0.1;
/// The base's first and last z \[m\].
pub const START: f64 = -0.19;
pub const END: f64 = 0.0;

/// The walls' obstacles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Walls {
    /// Capsules along both walls.
    Capsules,
    /// Capsules along the straight parts, spheres (beads) along the bend.
    Spheres,
}

/// The wire.
pub fn wire() -> Rod {
    let e = 50e9;
    Rod {
        length: LENGTH,
        section: Section::circle(RADIUS),
        material: Material {
            youngs_modulus: e,
            shear_modulus: e / (2.0 * 1.33),
            density: 6450.0,
        },
    }
}

/// The channel's centreline point at angle t ∈ [0, π/2] of the bend, offset by `side`
/// (+ outwards, − inwards) from it.
fn bend_point(t: f64, side: f64) -> Vector3<f64> {
    let rho = BEND + side;
    // the bend's centre at (BEND, 0, BEND_AT); t = 0 on the entry axis
    Vector3::new(BEND - rho * t.cos(), 0.0, BEND_AT + rho * t.sin())
}

/// The channel's walls as obstacles.
pub fn channel(walls: Walls) -> Vec<Obstacle> {
    let mut out = Vec::new();
    let half = std::f64::consts::FRAC_PI_2;
    let exit = 0.12;
    // the walls' capsules, 0.5 mm, on the bore's edge
    let rw = 0.5e-3;
    let capsule = |a: Vector3<f64>, b: Vector3<f64>| Obstacle::Capsule { a, b, radius: rw };
    for side in [-1.0, 1.0] {
        let off = side * (BORE + rw);
        // entry (and, below, the exit, in the order each channel has always listed them)
        out.push(capsule(
            Vector3::new(off, 0.0, -0.2),
            Vector3::new(off, 0.0, BEND_AT),
        ));
        let end = bend_point(half, -off);
        let exit_wall = capsule(end, end + Vector3::new(exit, 0.0, 0.0));
        match walls {
            Walls::Capsules => {
                let k = 16;
                for i in 0..k {
                    let (t0, t1) = (half * i as f64 / k as f64, half * (i + 1) as f64 / k as f64);
                    out.push(capsule(bend_point(t0, -off), bend_point(t1, -off)));
                }
                out.push(exit_wall);
            }
            Walls::Spheres => {
                out.push(exit_wall);
                // beads along the bend, centres BORE + rs from the centreline, 1 mm apart
                let rs = 1e-3;
                let ring = -side * (BORE + rs);
                let arc = (BEND + ring) * half;
                let count = (arc / 1e-3).round().max(1.0) as usize;
                for i in 0..=count {
                    let t = half * i as f64 / count as f64;
                    out.push(Obstacle::Sphere {
                        center: bend_point(t, ring),
                        radius: rs,
                    });
                }
            }
        }
    }
    out
}

/// The wire's problem with its base at z, n planar elements.
pub fn problem(z: f64, n: usize) -> Problem {
    let tip = TipCondition::Load {
        wrench: Wrench::new(Vector3::zeros(), Vector3::zeros()),
        frame: LoadFrame::World,
    };
    let mut p = Problem::new(wire(), ElementModel::Planar, n, tip);
    p.world_from_base = Isometry3::from_parts(Translation3::new(0.0, 0.0, z), Default::default());
    p
}

/// One insertion step's outcome.
pub struct Step {
    /// The base's z \[m\].
    pub base: f64,
    /// The solve.
    pub solution: ContactSolution,
    /// Its wall time \[s\].
    pub seconds: f64,
}

/// The insertion at n elements, from [`START`] to `until` (at most [`END`]): the base
/// advanced by one element ℓ a step, each solve warm-started from the last equilibrium fed
/// forward by the step; a step whose solve fails is halved (down to ℓ/64) and tried again,
/// as a hand feeding a wire slows where it meets resistance. Every converged step's solve,
/// and `Ok` or the failure that stopped it with its base z.
pub fn insert(walls: Walls, n: usize, until: f64) -> (Vec<Step>, Result<(), (f64, SolveError)>) {
    let until = until.min(END);
    let env = Environment::frictionless(channel(walls), RADIUS);
    let params = SolveParams::default();
    let delta = LENGTH / n as f64;
    let mut out: Vec<Step> = Vec::new();
    let mut z = START;
    let mut step = delta;
    let mut warm: Option<ContactState> = None;
    loop {
        let target = (z + step).min(until);
        let t = std::time::Instant::now();
        let (at, start) = match &warm {
            None => (z, None),
            Some(w) => (target, Some(w.fed((target - z) / delta, n))),
        };
        match solve_with_obstacles(&problem(at, n), &env, &params, start.as_ref()) {
            Ok(s) => {
                out.push(Step {
                    base: at,
                    seconds: t.elapsed().as_secs_f64(),
                    solution: s,
                });
                warm = out.last().map(|s| s.solution.state.clone());
                z = at;
                step = (2.0 * step).min(delta);
                if z >= until {
                    return (out, Ok(()));
                }
            }
            Err(e) => {
                if warm.is_none() || step < delta / 64.0 {
                    return (out, Err((at, e)));
                }
                step *= 0.5;
            }
        }
    }
}
