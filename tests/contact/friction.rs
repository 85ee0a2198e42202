//! Coulomb friction is not in the contact iteration yet: a solve asked for it is refused,
//! the error naming `friction`, rather than answered frictionless (`docs/contact.md` §7).

use nalgebra::Vector3;
use rodchain::contact::{Environment, Obstacle};
use rodchain::solve::{solve_with_obstacles, SolveError, SolveParams};

use super::support::{cantilever, RADIUS};

#[test]
fn a_solve_with_friction_is_refused_naming_the_field() {
    // the tip pressed on a plane: the case that would stick or slip
    let problem = cantilever(Vector3::new(5.0, 0.0, 0.0), 50);
    let floor = Obstacle::Plane {
        point: Vector3::new(0.02 + RADIUS, 0.0, 0.0),
        normal: -Vector3::x(),
    };
    let mut env = Environment::frictionless(vec![floor], RADIUS);
    env.friction = 0.3;
    match solve_with_obstacles(&problem, &env, &SolveParams::default(), None) {
        Err(SolveError::Invalid { field, message }) => {
            assert_eq!(field, "friction");
            assert!(message.contains("not solved yet"), "{message}");
        }
        other => panic!("friction must be refused, got {other:?}"),
    }
    // and μ = 0 is the frictionless solve
    env.friction = 0.0;
    assert!(solve_with_obstacles(&problem, &env, &SolveParams::default(), None).is_ok());
}
