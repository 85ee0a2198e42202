//! What a rod may touch: the obstacles, the friction between them and the rod, and the
//! radius of the tube the obstacles see.

use nalgebra::Isometry3;

use super::Obstacle;

/// The obstacles of one problem and how the rod meets them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Environment {
    /// The obstacles, in the problem's frame (W for a solve).
    pub obstacles: Vec<Obstacle>,
    /// μ ≥ 0, Coulomb's friction coefficient between the rod and every obstacle (0:
    /// frictionless), unless `obstacle_friction` gives one per obstacle.
    pub friction: f64,
    /// μ_o ≥ 0 per obstacle, in the order of `obstacles` (empty: every obstacle has
    /// `friction`). A rapier rod fills it from each collider's friction coefficient.
    pub obstacle_friction: Vec<f64>,
    /// r \[m\], the tube's radius about the centreline (the section's outer radius, or a
    /// contact radius).
    pub radius: f64,
    /// Whether the rod also touches itself: capsules of `radius` about non-adjacent stretches
    /// of its centreline kept apart (`solve::solve_with_obstacles`, docs/contact.md
    /// "Self-contact"). Off by default.
    pub self_contact: bool,
    /// Whether each contact keeps the whole rod's compliance ε = 10⁻⁶/κ, not one element's
    /// (docs/contact.md §2). Off by default; the rapier coupling's solves and a rod held by
    /// its contacts alone set it (with the element's, their scenes failed steps and their
    /// outer iteration did not converge: docs/contact.md §5, §10).
    pub whole_rod_compliance: bool,
}

impl Environment {
    /// No obstacles.
    pub fn none() -> Self {
        Self::default()
    }

    /// Frictionless obstacles for a tube of `radius`.
    pub fn frictionless(obstacles: Vec<Obstacle>, radius: f64) -> Self {
        Self {
            obstacles,
            friction: 0.0,
            obstacle_friction: Vec::new(),
            radius,
            self_contact: false,
            whole_rod_compliance: false,
        }
    }

    /// The same obstacles with Coulomb friction μ = `friction` against every one.
    pub fn with_friction(mut self, friction: f64) -> Self {
        self.friction = friction;
        self.obstacle_friction.clear();
        self
    }

    /// μ of obstacle `o`: its own when `obstacle_friction` has one per obstacle, else
    /// `friction`.
    pub fn friction_of(&self, o: usize) -> f64 {
        if self.obstacle_friction.len() == self.obstacles.len() {
            self.obstacle_friction[o]
        } else {
            self.friction
        }
    }

    /// Whether any obstacle has friction.
    pub fn has_friction(&self) -> bool {
        (0..self.obstacles.len()).any(|o| self.friction_of(o) != 0.0)
    }

    /// The same environment with the whole rod's contact compliance, or the element's.
    pub fn with_whole_rod_compliance(mut self, on: bool) -> Self {
        self.whole_rod_compliance = on;
        self
    }

    /// The same environment with the rod's contact with itself on or off.
    pub fn with_self_contact(mut self, on: bool) -> Self {
        self.self_contact = on;
        self
    }

    /// Whether there is nothing to touch: no obstacle, and no contact with itself.
    pub fn is_empty(&self) -> bool {
        self.obstacles.is_empty() && !self.self_contact
    }

    /// The same environment seen from another frame (`other_from_this`).
    pub fn transformed(&self, other_from_this: &Isometry3<f64>) -> Self {
        Self {
            obstacles: self
                .obstacles
                .iter()
                .map(|o| o.transformed(other_from_this))
                .collect(),
            ..self.clone()
        }
    }
}
