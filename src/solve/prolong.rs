//! A solved state carried to a chain of another n (same rod, model and problem), as the
//! warm start of the finer solve in Richardson pairs and tolerance searches.
//!
//! | symbol | identifier |
//! |---|---|
//! | n₁, n₂ (elements of the solved and of the new chain) | `from`, `to` |
//! | κ(s), ε(s) (curvature and strain fields) | the interpolated coordinates |
//! | s_e = (e + ½) l/n (centre of element e) | `centre` |
//!
//! An element's rotation coordinates are its curvature integrated over the element,
//! φ_e ≈ κ(s_e) δ, and its prismatic coordinates are strains, ε_e ≈ ε(s_e) (see
//! [`crate::rod::model`]). The new chain starts from κ and ε interpolated linearly between
//! the solved chain's element centres (held constant beyond the first and the last):
//! φ = κ(s) δ₂, ε = ε(s). That is within O(δ₁²) of the continuum state, so Newton starts
//! inside its quadratic basin and, after a small boundary move or a change of n, converges in
//! a few iterations instead of a continuation from the straight rod. The reaction, the
//! effective length and the boundary the state was solved under belong to the problem, not
//! to the discretisation, and are kept.

use nalgebra::DVector;

use super::report::State;
use crate::rod::{BlockKind, ElementModel};

/// `state`, solved on a chain of `model` elements, carried to a chain of `to` elements of the
/// same model; `None` if the state does not fit the model (its length is not a positive
/// multiple of the coordinates per element) or `to` is zero.
pub fn prolong(state: &State, model: ElementModel, to: usize) -> Option<State> {
    let dofs = model.dofs();
    let from = state.q.len() / dofs;
    if from == 0 || to == 0 || state.q.len() != from * dofs {
        return None;
    }
    // Which coordinates of an element are rotations (scaled with δ) rather than strains.
    let rotation: Vec<bool> = model
        .blocks()
        .iter()
        .flat_map(|b| std::iter::repeat_n(!matches!(b, BlockKind::Prismatic(_)), b.dim()))
        .collect();
    let ratio = from as f64 / to as f64; // δ₂/δ₁
    let last = (from - 1) as f64;
    let mut q = DVector::zeros(to * dofs);
    for j in 0..to {
        // the centre of new element j, counted in solved elements (centre e sits at x = e)
        let centre = ((j as f64 + 0.5) * ratio - 0.5).clamp(0.0, last);
        let e0 = centre.floor() as usize;
        let e1 = (e0 + 1).min(from - 1);
        let t = centre - e0 as f64;
        for (i, &is_rotation) in rotation.iter().enumerate() {
            // κ(s) δ₁ or ε(s), linear between the two nearest centres
            let value = (1.0 - t) * state.q[e0 * dofs + i] + t * state.q[e1 * dofs + i];
            q[j * dofs + i] = if is_rotation { value * ratio } else { value };
        }
    }
    Some(State {
        q,
        reaction: state.reaction,
        length: state.length,
        boundary: state.boundary,
    })
}
