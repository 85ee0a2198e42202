//! Shared set-ups of the contact tests.

use nalgebra::Vector3;
use rodchain::contact::{Environment, Obstacle};
use rodchain::math::Wrench;
use rodchain::rod::{ElementModel, Material, Rod, Section};
use rodchain::solve::{
    solve_with_obstacles, ContactSolution, LoadFrame, Problem, SolveParams, TipCondition,
};

/// The tube radius of the test rod [m].
pub const RADIUS: f64 = 0.005;

/// An aluminium rod of length 1 m and radius 5 mm (EI = 34.4 N·m²), weightless.
pub fn rod() -> Rod {
    Rod {
        length: 1.0,
        section: Section::circle(RADIUS),
        material: Material {
            density: 0.0,
            ..Material::ALUMINIUM
        },
    }
}

/// A cantilever along +z under the dead tip force `force` (W), with n planar elements.
pub fn cantilever(force: Vector3<f64>, n: usize) -> Problem {
    let tip = TipCondition::Load {
        wrench: Wrench::new(Vector3::zeros(), force),
        frame: LoadFrame::World,
    };
    Problem::new(rod(), ElementModel::Planar, n, tip)
}

/// Solves `problem` against frictionless `obstacles` with the tube radius [`RADIUS`].
pub fn against(problem: &Problem, obstacles: Vec<Obstacle>) -> ContactSolution {
    let env = Environment::frictionless(obstacles, RADIUS);
    solve_with_obstacles(problem, &env, &SolveParams::default(), None)
        .unwrap_or_else(|e| panic!("the contact solve failed: {e}"))
}
