//! Contact with rigid obstacles (issue 12), each claim against an independent reference of
//! the `rodchain-reference` crate (elastica, shooting, beam theory) or a finite difference,
//! never against the solver's own earlier output.

mod common;

#[cfg(feature = "rapier")]
#[path = "contact/ball.rs"]
mod ball;
#[path = "contact/cylinder.rs"]
mod cylinder;
#[path = "contact/floor.rs"]
mod floor;
#[path = "contact/friction.rs"]
mod friction;
#[path = "contact/support.rs"]
mod support;
#[path = "contact/wall.rs"]
mod wall;
#[path = "contact/wrap.rs"]
mod wrap;
