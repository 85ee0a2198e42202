//! Contact with rigid obstacles (issue 12), each claim against an independent reference of
//! the `rodchain-reference` crate (elastica, shooting, beam theory) or a finite difference,
//! never against the solver's own earlier output. The contacts in rapier are engine tests
//! (`tests/engine/contact/`).

mod common;

#[path = "contact/cylinder.rs"]
mod cylinder;
#[path = "contact/floor.rs"]
mod floor;
#[path = "contact/friction.rs"]
mod friction;
#[path = "contact/guidewire.rs"]
mod guidewire;
#[path = "contact/inside.rs"]
mod inside;
#[path = "contact/post.rs"]
mod post;
#[path = "contact/rollers.rs"]
mod rollers;
#[path = "contact/self_contact.rs"]
mod self_contact;
#[path = "contact/self_loop.rs"]
mod self_loop;
#[path = "contact/shapes.rs"]
mod shapes;
#[path = "contact/stick.rs"]
mod stick;
#[path = "contact/support.rs"]
mod support;
#[path = "contact/table.rs"]
mod table;
#[path = "contact/tunnel.rs"]
mod tunnel;
#[path = "contact/wall.rs"]
mod wall;
#[path = "contact/wrap.rs"]
mod wrap;
