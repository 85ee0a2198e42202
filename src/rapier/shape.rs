//! A rod link's deformed shape with its material frames and contacts, for drawing a scene.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion};

use super::link::{RodLink, WorldContact};
use crate::rod::chain::Frame;
use crate::solve::SectionWrench;

/// The rod's centreline and material frames at the element boundaries, in W, from its last
/// converged solution: `frames[k]` sits at `points[k]`, its z axis along the rod's tangent
/// there and its x and y the section's principal axes, so that twist shows as the x axes
/// turning along the rod (base first, tip last; n + 1 of each).
#[derive(Clone, Debug, PartialEq)]
pub struct RodShape {
    /// The centreline points (W) \[m\].
    pub points: Vec<Point3<f64>>,
    /// The material frames (world_from_section).
    pub frames: Vec<Isometry3<f64>>,
    /// The internal wrench at every cross-section (s = 0, each element's centre, s = l;
    /// [`SectionWrench::frame`] is where each sits), for drawing its loads.
    pub sections: Vec<SectionWrench>,
    /// The largest von Mises stress of each of `sections` \[Pa\] (empty without a section
    /// shape, [`RodLinkDesc::stress`](super::RodLinkDesc::stress)), for colouring.
    pub von_mises: Vec<f64>,
    /// The contacts with the world's colliders at the same solution: where the rod touches
    /// (`contact.position`, on the collider's surface), the normal out of the collider and
    /// the force on the rod (its reaction −f goes to the collider's body), for drawing them
    /// as arrows. Empty for a rod that touches nothing or does not collide.
    pub contacts: Vec<WorldContact>,
}

impl RodLink {
    /// The rod's shape and material frames at its last converged solution (`None` before
    /// one). The frame of a half-element is constant along it, so the frame at boundary k
    /// is the one that enters element k (the base frame for k = 0) and the tip frame at the
    /// end.
    pub fn shape(&self) -> Option<RodShape> {
        let s = self.solution()?;
        let world_from_base = self.solved_base?;
        let kin = s.chain.forward(&s.state.q);
        let to_world = |f: &Frame| {
            world_from_base
                * Isometry3::from_parts(
                    Translation3::from(f.position),
                    UnitQuaternion::from_rotation_matrix(
                        &nalgebra::Rotation3::from_matrix_unchecked(f.rotation),
                    ),
                )
        };
        let mut frames: Vec<Isometry3<f64>> = kin
            .joint_frames
            .iter()
            .zip(&kin.shape)
            .map(|(g, p)| {
                to_world(&Frame {
                    rotation: g.rotation,
                    position: *p,
                })
            })
            .collect();
        frames.push(to_world(&kin.tip));
        let points = frames
            .iter()
            .map(|f| Point3::from(f.translation.vector))
            .collect();
        let sections = self.sections().unwrap_or_default();
        let von_mises = match &self.desc.stress {
            Some(model) => sections
                .iter()
                .map(|w| model.section_peak(&w.force, &w.moment).von_mises)
                .collect(),
            None => Vec::new(),
        };
        Some(RodShape {
            points,
            frames,
            sections,
            von_mises,
            contacts: self.contacts.clone(),
        })
    }
}
