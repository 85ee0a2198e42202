//! The unknowns of a contact problem (`ContactState`): the chain's state, the candidates'
//! forces and friction's anchors, and the state fed along its own shape (`fed`, the warm
//! start of a rod pushed along itself).

use nalgebra::Vector3;

use super::super::report::State;
use super::super::system::System;

/// The unknowns of a contact problem: the chain's state and the forces of the candidates,
/// two per element and obstacle (the element's distal node, and the closest point on its
/// curve when that lies inside it), with the anchors friction measures slip from.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactState {
    /// The chain's joint coordinates, tip reaction and length.
    pub state: State,
    /// λ_c \[N\], the normal force of each candidate (zero where apart), 2 n m of them,
    /// then, with self-contact, two per element for the rod against itself
    /// (`docs/contact.md` "Self-contact").
    pub normal_forces: Vec<f64>,
    /// λ_t \[N\], the tangential (friction) force of each candidate in B, normal to the
    /// obstacle's normal there (empty: all zero).
    pub friction_forces: Vec<Vector3<f64>>,
    /// The anchor chain in B \[m\]: the nodes and joint centres p₀, c₀, p₁, …, p_n of the
    /// configuration at the end of the last solve (empty: `state`'s own at the start of the
    /// solve). Friction measures the slip of the material point in contact,
    /// s = Tᵀ(x_c − a_c), from where that point was in it (the same curve weights on the
    /// anchor chain's control points, `docs/contact.md` §2a).
    pub anchors: Vec<Vector3<f64>>,
}

impl ContactState {
    /// The straight, unloaded rod touching nothing.
    pub(crate) fn straight(system: &System, obstacles: usize) -> Self {
        Self {
            state: system.cold_start(),
            normal_forces: vec![0.0; 2 * system.segments * obstacles],
            friction_forces: Vec::new(),
            anchors: Vec::new(),
        }
    }

    /// Whether this state fits a system of `segments` elements, `obstacles` obstacles,
    /// `own` self-contact slots (`self_pairs::self_slots`) and `coordinates` joint
    /// coordinates (a warm start must; a state without the self slots is padded with them).
    pub(crate) fn fits(
        &self,
        segments: usize,
        obstacles: usize,
        own: usize,
        coordinates: usize,
    ) -> bool {
        let slots = 2 * segments * obstacles;
        let stored = self.normal_forces.len();
        (stored == 0 || stored == slots || stored == slots + own)
            && self.state.q.len() == coordinates
            && (self.friction_forces.is_empty() || self.friction_forces.len() == stored)
            && (self.anchors.is_empty() || self.anchors.len() == 2 * segments + 1)
    }

    /// The state fed forward through its own shape by `elements` (≥ 0, any fraction) of a
    /// chain of `segments`: element e takes the joint coordinates of the place e − k
    /// (linear between the two elements about it) and the forces of the nearest element,
    /// the first k are straight and free (q = 0, no force), and the anchors are dropped
    /// (the next solve measures slip from where it starts). The warm start of a rod pushed
    /// along itself by k·ℓ, as a wire inserted through a channel by its base: each material
    /// point goes to where the point k·ℓ behind it was (follow the leader) instead of the
    /// whole shape being carried along the base's axis into the walls. For a state of
    /// obstacle slots only (self-contact's slots are not element-major). A state that does
    /// not fit `segments`, or a k that is not finite, is returned as it is.
    pub fn fed(&self, elements: f64, segments: usize) -> Self {
        let (q, slots) = (self.state.q.len(), self.normal_forces.len());
        if segments == 0
            || q % segments != 0
            || slots % (2 * segments) != 0
            || !elements.is_finite()
        {
            return self.clone();
        }
        let (dofs, per) = (q / segments, slots / segments);
        let k = elements.clamp(0.0, segments as f64);
        let mut out = self.clone();
        out.state.q.fill(0.0);
        out.normal_forces.fill(0.0);
        let stored = !self.friction_forces.is_empty();
        if stored {
            out.friction_forces.fill(Vector3::zeros());
        }
        for e in 0..segments {
            let at = e as f64 - k;
            if at < 0.0 {
                continue;
            }
            let (lo, f) = (at.floor() as usize, at - at.floor());
            let hi = (lo + 1).min(segments - 1);
            for d in 0..dofs {
                out.state.q[e * dofs + d] =
                    (1.0 - f) * self.state.q[lo * dofs + d] + f * self.state.q[hi * dofs + d];
            }
            let near = if f < 0.5 { lo } else { hi };
            for j in 0..per {
                out.normal_forces[e * per + j] = self.normal_forces[near * per + j];
                if stored {
                    out.friction_forces[e * per + j] = self.friction_forces[near * per + j];
                }
            }
        }
        out.anchors.clear();
        out
    }

    /// λ_t of slot k (zero when not stored).
    pub(crate) fn friction(&self, k: usize) -> Vector3<f64> {
        self.friction_forces
            .get(k)
            .copied()
            .unwrap_or_else(Vector3::zeros)
    }

    /// The state with every friction force stored (zeros where there were none).
    pub(crate) fn with_friction_stored(mut self) -> Self {
        if self.friction_forces.len() != self.normal_forces.len() {
            self.friction_forces = vec![Vector3::zeros(); self.normal_forces.len()];
        }
        self
    }
}
