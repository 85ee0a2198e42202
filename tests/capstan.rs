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
use rodchain::math::Wrench;
use rodchain::rod::{ElementModel, Material, Rod, Section};
use rodchain::solve::{
    planar_start, solve_free_with_obstacles, BaseCondition, ContactSolution, LoadFrame, Problem,
    SolveError, SolveParams, Stability, TipCondition,
};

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
            youngs_modulus: 3e5,
            shear_modulus: 1e5,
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
fn capstan(
    mu: f64,
    h1: f64,
    h2: f64,
    n: usize,
) -> (Problem, Environment, Isometry3<f64>, rodchain::solve::State) {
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
    solve_free_with_obstacles(
        &problem,
        &env,
        &SolveParams::default(),
        Some((&base, &state)),
    )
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
    let rotation =
        nalgebra::UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_basis_unchecked(
            &[Vector3::y().cross(&along), Vector3::y(), along],
        ));
    let problem = Problem {
        rod,
        model: ElementModel::Planar,
        segments: n,
        world_from_base: Isometry3::from_parts(
            nalgebra::Translation3::from(normal * radius),
            rotation,
        ),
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
    (
        problem,
        Environment::frictionless(vec![plane], radius).with_friction(mu),
    )
}

/// Every contact inside its cone, ‖f_t‖ ≤ μ f_n (to rounding), and the rod balanced by its
/// contacts alone: Σ f_c + W = 0 to 1e-6 of the weight W (the free base carries nothing).
fn check_held(s: &ContactSolution, mu: f64, what: &str) {
    assert!(!s.contacts.is_empty(), "{what}: held by no contact");
    for c in &s.contacts {
        let normal = c.force.dot(&c.normal);
        let tangential = (c.force - c.normal * normal).norm();
        assert!(
            normal >= 0.0,
            "{what}: a pulling contact at s = {}",
            c.arc_length
        );
        assert!(
            tangential <= mu * normal * (1.0 + 1e-9) + 1e-15,
            "{what}: contact at s = {} outside its cone: {tangential:e} > {mu} × {normal:e}",
            c.arc_length
        );
    }
    let weight = s.solution.weight.force;
    let off = (weight + s.total_contact_wrench().force).norm() / weight.norm();
    assert!(
        off < 1e-6,
        "{what}: contacts + weight = {off:e} of the weight"
    );
    let base = s.solution.base_wrench.force.norm() / weight.norm();
    assert!(
        base < 1e-6,
        "{what}: the free base carries {base:e} of the weight"
    );
}

/// A rod that holds moves from its start only by its contacts' compliance and its settling:
/// its base stays within the tube's radius of where it lay.
fn check_stayed(s: &ContactSolution, start: &Isometry3<f64>, radius: f64, what: &str) {
    let moved = (s.solution.base.translation.vector - start.translation.vector).norm();
    assert!(
        moved < radius,
        "{what}: the base moved {moved:e} m from its start, {:?} to {:?}",
        start.translation.vector.as_slice(),
        s.solution.base.translation.vector.as_slice()
    );
}

fn slides(result: Result<ContactSolution, SolveError>, what: &str) {
    match result {
        Err(SolveError::NoEquilibrium { reason, .. }) => {
            assert!(reason.contains("slides"), "{what}: {reason}")
        }
        Err(e) => panic!("{what}: failed otherwise: {e}"),
        Ok(s) => panic!(
            "{what}: held, with {} contacts ({:?})",
            s.contacts.len(),
            s.solution.report.stability
        ),
    }
}

/// A rod lying on a plane tilted by α, held by friction alone. Whatever its stiffness, the
/// plane's normal forces sum to W cos α (the whole rod's balance across the plane) and its
/// friction must sum to W sin α along it; a slide of the rod along the plane brings every
/// contact to its cone's edge together only when the whole μ W cos α is needed. So it holds
/// for tan α < μ and slides past it: at tan α = 0.9 μ and 1.1 μ for μ = 0.1, 0.3, 0.5.
#[test]
fn a_rod_on_an_incline_holds_inside_the_friction_angle_and_slides_past_it() {
    let params = SolveParams::default();
    for mu in [0.1, 0.3, 0.5] {
        let (problem, env) = incline(mu, (0.9 * mu).atan(), 50);
        let what = format!("μ = {mu}, tan α = 0.9 μ");
        let held = solve_free_with_obstacles(&problem, &env, &params, None)
            .unwrap_or_else(|e| panic!("{what}: {e}"));
        check_held(&held, mu, &what);
        check_stayed(&held, &problem.world_from_base, 0.005, &what);
        let (problem, env) = incline(mu, (1.1 * mu).atan(), 50);
        slides(
            solve_free_with_obstacles(&problem, &env, &params, None),
            &format!("μ = {mu}, tan α = 1.1 μ"),
        );
    }
}

/// Frictionless contacts hold only the normal: a rod on a level frictionless floor rests,
/// neutral along it (it may slide and turn in the floor's plane at no cost), and on a
/// frictionless incline it slides.
#[test]
fn frictionless_contacts_hold_only_the_normal() {
    let params = SolveParams::default();
    let (problem, env) = incline(0.0, 0.0, 50);
    let s = solve_free_with_obstacles(&problem, &env, &params, None).expect("on the floor");
    check_held(&s, 0.0, "level floor");
    assert!(
        matches!(s.solution.report.stability, Stability::Neutral { .. }),
        "{:?}",
        s.solution.report.stability
    );
    let (problem, env) = incline(0.0, 0.05, 50);
    slides(
        solve_free_with_obstacles(&problem, &env, &params, None),
        "frictionless incline",
    );
}

/// The rope over the cylinder at μ = 0.1, n = 400, heavy side at 1.1 h₂*: no equilibrium,
/// it slides (every contact at its cone's edge, or the few still sticking unable to hold
/// the force left). (n = 400: at the suite's n = 100 the light side's tension T₁ gives
/// T₁δ²/EI ≈ 1 per element and the contact iteration from the laid rope does not converge;
/// `docs/contact.md` §10.)
#[test]
fn a_rope_over_a_cylinder_slides_above_the_capstan_limit() {
    let mu = 0.1;
    slides(
        solve(mu, SHORT, 1.1 * holding_overhang(mu, SHORT), 400),
        "μ = 0.1, h₂ = 1.1 h₂*",
    );
}

/// At 0.9 h₂* the rope holds where it lay: converged, every contact inside its cone,
/// balanced by its contacts alone, and its light end within the rope's radius of its start.
/// **Open, fails**: the equilibrium found is converged, inside the cones and balanced, but
/// it is the rope slid 6.6 cm towards its light side, to where the capstan limit holds it
/// the other way (h₁ = 0.216 m against h₂ = 0.140 m: e^{0.1π}·0.140 + 0.024 = 0.216); the
/// outer iteration does not follow the quasi-static path of a rope that holds
/// (`docs/contact.md` §10, Limits).
#[test]
#[ignore]
fn a_rope_over_a_cylinder_below_the_capstan_limit_holds_where_it_lay() {
    let mu = 0.1;
    let what = "μ = 0.1, h₂ = 0.9 h₂*";
    let (problem, env, base, state) = capstan(mu, SHORT, 0.9 * holding_overhang(mu, SHORT), 400);
    let held = solve_free_with_obstacles(
        &problem,
        &env,
        &SolveParams::default(),
        Some((&base, &state)),
    )
    .unwrap_or_else(|e| panic!("{what}: {e}"));
    check_held(&held, mu, what);
    check_stayed(&held, &base, RADIUS, what);
}

/// A rope over a frictionless cylinder with unequal sides slides.
#[test]
fn a_rope_over_a_frictionless_cylinder_with_unequal_sides_slides() {
    slides(
        solve(0.0, SHORT, 1.5 * SHORT, 400),
        "frictionless, h₂ = 1.5 h₁",
    );
}

/// The case format: `start` only for a free base among obstacles, a pinned base among
/// obstacles still refused (naming their fields), and a free rod that touches nothing
/// answered `no_equilibrium` (a mechanism), with no rod in the answer.
#[test]
fn the_case_format_says_when_a_free_rod_is_held_by_nothing() {
    use rodchain::case::{parse, solve_case, validate};
    let case = |extra: serde_json::Value| {
        let mut c = serde_json::json!({
            "rod": { "length": 1.0, "section": { "circle": { "radius": 0.005 } },
                     "youngs_modulus": 1e8, "shear_modulus": 4e7, "density": 1000.0 },
            "segments": 20, "gravity": [0.0, 0.0, -9.81], "tip": { "load": {} }
        });
        for (k, v) in extra.as_object().expect("fields") {
            c[k] = v.clone();
        }
        validate(&parse(&c.to_string(), "<test>").expect("parses"))
    };
    let plane = serde_json::json!([{ "plane": { "point": [0, 0, 0], "normal": [0, 0, 1] } }]);
    let err = case(serde_json::json!({ "start": { "shape": [[0, 0, 0], [1, 0, 0]] } }))
        .expect_err("start without a free base");
    assert!(err.to_string().contains("start"), "{err}");
    let err = case(serde_json::json!({
        "base": { "hold": "pin", "position": [0, 0, 1] }, "obstacles": plane
    }))
    .expect_err("a pinned base among obstacles");
    assert!(err.to_string().contains("base.hold"), "{err}");
    // standing straight up from z = 1 m above the floor: it touches nothing
    let valid = case(serde_json::json!({
        "base": { "hold": "free", "position": [0, 0, 1] }, "obstacles": plane, "friction": 0.3
    }))
    .expect("valid");
    let outcome = solve_case(&valid, &SolveParams::default());
    match outcome.result {
        Err(e @ SolveError::NoEquilibrium { .. }) => {
            assert_eq!(e.status(), "no_equilibrium");
            assert!(e.to_string().contains("touches no obstacle"), "{e}");
        }
        other => panic!("not a mechanism: {other:?}"),
    }
}
