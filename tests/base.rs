//! Rods whose base is not clamped: pinned, guided, free (`BaseCondition`), against
//! independent references (the pinned–pinned elastica's elliptic integrals, a heavy
//! elastica shooting, the reversed clamped problem).

mod common;

#[path = "base/cables.rs"]
mod cables;

#[path = "base/pinned.rs"]
mod pinned;

#[path = "base/ends.rs"]
mod ends;

#[path = "base/case.rs"]
mod case;
