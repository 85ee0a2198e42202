//! The heavy rod clamped level over a floor, shared by `tests/contact_floor.rs` (against the
//! lifting-off beam) and `benches/contact_floor.rs` (its cost against n): a planar aluminium
//! rod, r = 5 mm, L = 1 m, q = 50 N/m, clamped level at the origin along +z with its weight
//! along +x, over a floor at x = h + r, h = q a⁴/72EI for the lifted length a = `LIFTED`.

use nalgebra::Vector3;
use rodchain::contact::{Environment, Obstacle};
use rodchain::math::Wrench;
use rodchain::rod::{ElementModel, Material, Rod, Section};
use rodchain::solve::{LoadFrame, Problem, TipCondition};

/// The rod's (and the contacts') radius \[m\].
pub const RADIUS: f64 = 0.005;
/// q \[N/m\].
pub const WEIGHT: f64 = 50.0;
/// The lifted length a of the linear theory \[m\].
pub const LIFTED: f64 = 0.5;

pub fn rod() -> Rod {
    Rod {
        length: 1.0,
        section: Section::circle(RADIUS),
        material: Material {
            youngs_modulus: 70e9,
            shear_modulus: 26e9,
            density: 2700.0,
        },
    }
}

pub fn ei() -> f64 {
    let r = rod();
    r.material.youngs_modulus * r.section.iyy
}

/// The problem at n with its weight q·`fraction`, and the floor.
pub fn setup(n: usize, fraction: f64) -> (Problem, Environment) {
    let rod = rod();
    let tip = TipCondition::Load {
        wrench: Wrench::new(Vector3::zeros(), Vector3::zeros()),
        frame: LoadFrame::World,
    };
    let mut problem = Problem::new(rod, ElementModel::Planar, n, tip);
    let g = WEIGHT / (rod.material.density * rod.section.area);
    problem.gravity = Vector3::new(g * fraction, 0.0, 0.0);
    let h = WEIGHT * LIFTED.powi(4) / (72.0 * ei());
    let floor = Obstacle::Plane {
        point: Vector3::new(h + RADIUS, 0.0, 0.0),
        normal: Vector3::new(-1.0, 0.0, 0.0),
    };
    (problem, Environment::frictionless(vec![floor], RADIUS))
}
