//! Rods held by contact and friction alone: a rope over a fixed horizontal cylinder, its
//! base free and its tip unloaded, against the heavy-rope capstan condition.
//!
//! **The reference.** A flexible rope of weight w per length lies over the top half-turn of
//! a cylinder, wrap radius ρ (to the rope's centre), hanging h₁ on its light side and h₂ on
//! its heavy side. At the angle φ from the light edge (φ = 0 at the light side's tangent
//! point, π at the heavy side's), an element ρ dφ of the wrap in equilibrium along its
//! tangent and normal, with tension T, normal force N dφ and friction F dφ (towards the
//! light side, resisting the slide to the heavy one), and its weight wρ dφ pulling down:
//!
//!   dT/dφ = F + wρ cos φ        (tangent: the weight's component along the rope),
//!   N = T − wρ sin φ            (normal: T dφ inwards less the weight's outward part),
//!
//! and at the edge of sliding F = μN, so
//!
//!   dT/dφ = μT + wρ (cos φ − μ sin φ)·… wait: with φ measured so that the weight's normal
//!   component presses the rope on (the top of the wrap, sin φ ≥ 0), N = T + wρ sin φ and
//!   dT/dφ = μT + wρ(cos φ + μ sin φ).
//!
//! Its solution with T(0) = T₁ = wh₁ (the light side's weight below its tangent point) is
//!
//!   T(φ) = e^{μφ} [T₁ + wρ (a e^{−μφ} sin φ − b e^{−μφ} cos φ + b)],
//!   a = (1 − μ²)/(1 + μ²), b = 2μ/(1 + μ²)
//!
//! (differentiate: the bracket's derivative is wρ e^{−μφ}(cos φ + μ sin φ), since
//! d/dφ[e^{−μφ}(a sin φ − b cos φ)] = e^{−μφ}[(a + μb) cos φ + (b − μa) sin φ] and
//! a + μb = 1, b − μa = μ). At φ = π: T(π) = e^{μπ} T₁ + wρ b (e^{μπ} + 1). The heavy side
//! holds while its weight wh₂ ≤ T(π), that is
//!
//!   h₂* = e^{μπ} h₁ + ρ·2μ/(1 + μ²)·(e^{μπ} + 1),
//!
//! the suite's `holding_overhang` (cosseratbench's capstan experiment), the plain capstan
//! ratio e^{μθ} (θ = π) plus the friction the wrap's own weight adds. It assumes a perfectly
//! flexible rope: the rope here has EI/(Tρ²) ≈ 0.02 at the wrap, so its bending moves the
//! limit by about that fraction, inside the 10 % margins of the holding and sliding cases.
//!
//! **The discretisation.** The solver's rope is a chain of n straight elements; over the
//! wrap it is a polygon of ~ πρ/δ sides, δ = L/n, touching at its nodes and joint curves:
//! the friction it can collect over the wrap differs from the integral by O(δ/ρ)² per
//! side's angle Δφ = δ/ρ (a polygon's angle sum is exact, its normal forces T·Δφ are
//! lumped), and by the bending's share.

use nalgebra::{Isometry3, Vector3};
use rodchain::contact::{Environment, Obstacle};
use rodchain::rod::{ElementModel, Material, Rod, Section};
use rodchain::solve::{
    planar_start, solve_free_with_obstacles, BaseCondition, ContactSolution, LoadFrame, Problem,
    SolveError, SolveParams, Stability, TipCondition,
};
use rodchain::math::Wrench;

/// The suite's rope and cylinder (cosseratbench's capstan experiment).
const CYLINDER: f64 = 0.05;
const RADIUS: f64 = 0.001;
const SHORT: f64 = 0.15;
const G: f64 = 9.81;

fn wrap() -> f64 {
    CYLINDER + RADIUS
}

/// h₂*, the longest heavy side that holds (the module's closed form).
fn holding_overhang(mu: f64, short: f64) -> f64 {
    let ratio = (mu * std::f64::consts::PI).exp();
    ratio * short + wrap() * 2.0 * mu / (1.0 + mu * mu) * (ratio + 1.0)
}

fn rope(length: f64) -> Rod {
    Rod::new(
        length,
        Section::circle(RADIUS),
        Material {
            youngs_modulus: std::env::var("E").map(|v| v.parse().unwrap()).unwrap_or(3e5),
            shear_modulus: std::env::var("E").map(|v| v.parse::<f64>().unwrap() / 3.0).unwrap_or(1e5),
            density: 1000.0,
        },
    )
}

/// The rope laid over the cylinder: h₁ hanging at x = −ρ, the half-turn over the top, h₂
/// hanging at x = +ρ (W, z up, the cylinder's axis along y), as a fine polyline.
fn draped(h1: f64, h2: f64) -> Vec<Vector3<f64>> {
    let rho = wrap();
    let mut points = Vec::new();
    let k = 400;
    for i in 0..k {
        points.push(Vector3::new(-rho, 0.0, -h1 + h1 * i as f64 / k as f64));
    }
    let arcs = 2000;
    for i in 0..arcs {
        let phi = std::f64::consts::PI * i as f64 / arcs as f64;
        points.push(Vector3::new(-rho * phi.cos(), 0.0, rho * phi.sin()));
    }
    for i in 0..=k {
        points.push(Vector3::new(rho, 0.0, -h2 * i as f64 / k as f64));
    }
    points
}

/// The rope over the cylinder with friction μ, sides h₁ and h₂, n elements: its problem,
/// obstacles and laid start.
fn capstan(mu: f64, h1: f64, h2: f64, n: usize) -> (Problem, Environment, Isometry3<f64>, rodchain::solve::State) {
    let length = h1 + std::f64::consts::PI * wrap() + h2;
    let problem = Problem {
        rod: rope(length),
        model: ElementModel::Planar,
        segments: n,
        world_from_base: Isometry3::identity(),
        gravity: Vector3::new(0.0, 0.0, -G),
        tip: TipCondition::Load {
            wrench: Wrench::new(Vector3::zeros(), Vector3::zeros()),
            frame: LoadFrame::World,
        },
        base: BaseCondition::Free,
    };
    let cylinder = Obstacle::Capsule {
        a: Vector3::new(0.0, -0.05, 0.0),
        b: Vector3::new(0.0, 0.05, 0.0),
        radius: CYLINDER,
    };
    let env = Environment::frictionless(vec![cylinder], RADIUS).with_friction(mu);
    let (base, state) = planar_start(&problem, &draped(h1, h2)).expect("the laid start");
    let problem = Problem {
        world_from_base: base,
        ..problem
    };
    (problem, env, base, state)
}

fn solve(mu: f64, h1: f64, h2: f64, n: usize) -> Result<ContactSolution, SolveError> {
    let (problem, env, base, state) = capstan(mu, h1, h2, n);
    solve_free_with_obstacles(&problem, &env, &SolveParams::default(), Some((&base, &state)))
}

#[test]
fn explore() {
    let cases: Vec<(f64, f64)> = std::env::var("CASES").map(|v| v.split(',').map(|p| { let mut it = p.split(':').map(|x| x.parse::<f64>().unwrap()); (it.next().unwrap(), it.next().unwrap()) }).collect()).unwrap_or(vec![(0.3, 0.9), (0.3, 1.1)]);
    for (mu, frac) in cases {
        let h2 = if mu == 0.0 { frac * SHORT } else { frac * holding_overhang(mu, SHORT) };
        let t = std::time::Instant::now();
        match solve(mu, SHORT, h2, 100) {
            Ok(s) => {
                let w = s.solution.weight.force;
                let c = s.total_contact_wrench();
                println!(
                    "mu {mu} frac {frac}: converged, {} contacts, iterations {}, balance {:.3e} of weight {:.3e}, stability {:?}, {:?}",
                    s.contacts.len(),
                    s.solution.report.iterations,
                    (w + c.force).norm() / w.norm(),
                    w.norm(),
                    s.solution.report.stability,
                    t.elapsed()
                );
            }
            Err(e) => println!("mu {mu} frac {frac}: {e} {:?}", t.elapsed()),
        }
    }
}

/// A straight rod lying along the line of steepest descent of a plane tilted by α, its base
/// free: `(problem, environment)`.
fn incline(mu: f64, alpha: f64, n: usize) -> (Problem, Environment) {
    let (s, c) = alpha.sin_cos();
    let normal = Vector3::new(-s, 0.0, c);
    let along = Vector3::new(c, 0.0, s);
    let radius = 0.005;
    let rod = Rod::new(
        1.0,
        Section::circle(radius),
        Material {
            youngs_modulus: 1e8,
            shear_modulus: 4e7,
            density: 1000.0,
        },
    );
    let rotation = nalgebra::UnitQuaternion::from_rotation_matrix(
        &nalgebra::Rotation3::from_basis_unchecked(&[Vector3::y().cross(&along), Vector3::y(), along]),
    );
    let problem = Problem {
        rod,
        model: ElementModel::Planar,
        segments: n,
        world_from_base: Isometry3::from_parts(nalgebra::Translation3::from(normal * radius), rotation),
        gravity: Vector3::new(0.0, 0.0, -G),
        tip: TipCondition::Load {
            wrench: Wrench::new(Vector3::zeros(), Vector3::zeros()),
            frame: LoadFrame::World,
        },
        base: BaseCondition::Free,
    };
    let plane = Obstacle::Plane {
        point: Vector3::zeros(),
        normal,
    };
    (problem, Environment::frictionless(vec![plane], radius).with_friction(mu))
}

#[test]
fn explore_incline() {
    for (mu, frac) in [(0.3, 0.9), (0.3, 1.1), (0.0, 0.0)] {
        let alpha = (frac * mu as f64).atan();
        let (problem, env) = incline(mu, alpha, 50);
        let t = std::time::Instant::now();
        match solve_free_with_obstacles(&problem, &env, &SolveParams::default(), None) {
            Ok(s) => {
                let w = s.solution.weight.force;
                let c = s.total_contact_wrench();
                println!(
                    "incline mu {mu} frac {frac}: converged, {} contacts, iterations {}, balance {:.3e} of weight {:.3e}, stability {:?}, {:?}",
                    s.contacts.len(),
                    s.solution.report.iterations,
                    (w + c.force).norm() / w.norm(),
                    w.norm(),
                    s.solution.report.stability,
                    t.elapsed()
                );
            }
            Err(e) => println!("incline mu {mu} frac {frac}: {e} {:?}", t.elapsed()),
        }
    }
}
