//! Self-check of the reference solutions: every one against at least one *different*
//! method — elliptic integrals against published values, the AGM and quadrature; the
//! elliptic-integral elastica, the helix and the circle against the numerical Kirchhoff
//! shooting solver; the fixed–guided closed form against a Kirchhoff solve with guided end
//! conditions; and everything against textbook limits. Measured agreements are printed with
//! `cargo test -p rodchain-reference -- --nocapture`.

mod closed_forms;
mod elastica;
mod elliptic;
mod kirchhoff;
mod reissner;
mod second_variation;

/// Rod length (m) of the checks: not 1, so that a missing factor of L shows.
pub(crate) const L: f64 = 0.7;
/// Bending stiffness EI (N·m²).
pub(crate) const EI: f64 = 3.2;
/// Torsional stiffness GJ (N·m²).
pub(crate) const GJ: f64 = 2.4;

/// |a − b| / |b|.
pub(crate) fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}
