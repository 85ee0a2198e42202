//! Hard cases (issue 10): each against an independent reference, from a cold start; no
//! equilibrium unstable in 3-D is returned as stable, and failures say why.
//!
//! The references share no code with the solver: the elliptic-integral elastica, the
//! Kirchhoff shooting, the shooting of the guided planar elastica and the finite-element
//! second variation of the Kirchhoff rod (the out-of-plane stability of arcs) of the
//! `rodchain-reference` crate (`reference/`), and closed forms.

use rodchain_reference as reference;

mod common;

#[path = "hard_cases/arcs.rs"]
mod arcs;
#[path = "hard_cases/columns.rs"]
mod columns;
#[path = "hard_cases/estimates.rs"]
mod estimates;
#[path = "hard_cases/guides.rs"]
mod guides;
#[path = "hard_cases/held.rs"]
mod held;
#[path = "hard_cases/helices.rs"]
mod helices;
#[path = "hard_cases/helix_arrivals.rs"]
mod helix_arrivals;
#[path = "hard_cases/large_loads.rs"]
mod large_loads;
#[path = "hard_cases/neutral.rs"]
mod neutral;
#[path = "hard_cases/roll.rs"]
mod roll;
#[path = "hard_cases/shortening.rs"]
mod shortening;
#[path = "hard_cases/snap.rs"]
mod snap;
#[path = "hard_cases/stretched.rs"]
mod stretched;
#[path = "hard_cases/strips.rs"]
mod strips;
#[path = "hard_cases/taut.rs"]
mod taut;
