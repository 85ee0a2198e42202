//! Rods colliding with a rapier world's colliders (`docs/contact.md` §5).

/// A ball resting on a horizontal cantilever against the loaded elastica; its reaction
/// gone once it is lifted off.
mod ball;
/// The cable scene `urdf/cable_on_table.urdf`: lifted and dragged with friction.
mod cable;
/// `rodchain simulate --contacts`: the finger's contacts with the table in its records.
mod records;
/// The contact scene `urdf/contact_finger.urdf`: 10⁴ steps, and which rods collide.
mod scene;
/// A heavy rod lowered onto a cylinder collider, settled as on a capsule of its radius.
mod shapes;
