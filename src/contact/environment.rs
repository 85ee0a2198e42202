//! What a rod may touch: the obstacles, the friction between them and the rod, and the
//! radius of the tube the obstacles see.

use nalgebra::Isometry3;

use super::Obstacle;

/// The obstacles of one problem and how the rod meets them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Environment {
    /// The obstacles, in the problem's frame (W for a solve).
    pub obstacles: Vec<Obstacle>,
    /// μ ≥ 0, Coulomb's friction coefficient (0: frictionless).
    pub friction: f64,
    /// r \[m\], the tube's radius about the centreline (the section's outer radius, or a
    /// contact radius).
    pub radius: f64,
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
            radius,
        }
    }

    /// Whether there is nothing to touch.
    pub fn is_empty(&self) -> bool {
        self.obstacles.is_empty()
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
