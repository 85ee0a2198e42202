//! What to solve: a rod, its discretisation, its base pose, gravity and a tip condition.
//!
//! Everything a [`Problem`] holds is in the world frame W; the solver works in the base
//! frame B internally (the rod is straight along B's +z when undeformed).

use nalgebra::{Isometry3, Vector3};

pub use super::base::BaseCondition;
use crate::math::Wrench;
use crate::rod::{ElementModel, Rod};

/// Whose axes a tip load's components are fixed in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LoadFrame {
    /// Fixed in the world frame: a dead load.
    World,
    /// Fixed in the tip frame T: a follower load.
    Tip,
}

/// The condition at the rod's tip.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TipCondition {
    /// A load applied at the tip point (the tip is otherwise free) \[CZ18 §3.2\].
    Load {
        /// The load: force \[N\] and moment about the tip point \[N·m\], components in `frame`.
        wrench: Wrench,
        /// Whether the components are fixed in W (dead) or in T (follower).
        frame: LoadFrame,
    },
    /// The tip frame is clamped at this pose (world_from_tip) \[CZ18 §3.3\].
    Pose(Isometry3<f64>),
    /// The tip frame is clamped at `position` (W) with its axes those of the base frame
    /// turned by the rotation vector φ = `rotation_vector` (axis × angle, components in W,
    /// any angle): R_WT = exp(φ̂)·R_WB. The solve turns the tip about φ on its way from the
    /// straight rod, so whole turns count: φ = 2π e_y with the tip back at the base is one
    /// loop, 4π e_y two, and 2π about the rod's axis a full twist (a rotation matrix cannot
    /// say any of these).
    TurnedPose {
        /// The tip point in W \[m\].
        position: Vector3<f64>,
        /// φ \[rad\], components in W.
        rotation_vector: Vector3<f64>,
    },
    /// The tip point is held at this world position, free to rotate (no tip moment).
    Pin(Vector3<f64>),
    /// A frictionless sliding guide \[CZ18 §5\]: at the guide the tip frame equals
    /// `world_from_guide`, the force along the guide's z axis vanishes, and the effective
    /// length l (base to guide, 0 < l ≤ `total_length`) is unknown.
    Guide {
        /// The guide's pose in W; the rod slides along its z axis.
        world_from_guide: Isometry3<f64>,
        /// L₀ \[m\], the rod's total length; the part beyond the guide stays straight.
        total_length: f64,
    },
}

impl TipCondition {
    /// Whether the tip position is prescribed (pose, pin, guide).
    pub fn holds_position(&self) -> bool {
        !matches!(self, TipCondition::Load { .. })
    }

    /// Whether this tip condition, with `gravity` (W), stays in the x–z plane of the base
    /// frame `world_from_base` (deflection along x, rotation about y), for a rod of `length`
    /// \[m\]: the planar models apply. `tol` is relative.
    pub fn is_planar(
        &self,
        world_from_base: &Isometry3<f64>,
        gravity: &Vector3<f64>,
        length: f64,
        tol: f64,
    ) -> bool {
        let b = world_from_base.inverse();
        let small = |x: f64, scale: f64| x.abs() <= tol * scale.max(f64::MIN_POSITIVE);
        let g = b.rotation * gravity;
        if !small(g.y, g.norm()) {
            return false;
        }
        let planar_pose = |pose: &Isometry3<f64>| {
            let local = b * pose;
            let r = local.rotation.to_rotation_matrix();
            let axis_y = r.matrix().column(1).into_owned();
            small(local.translation.vector.y, length) && small(1.0 - axis_y.y, 1.0)
        };
        match self {
            TipCondition::Load { wrench, frame } => {
                let (f, m) = match frame {
                    LoadFrame::World => (b.rotation * wrench.force, b.rotation * wrench.moment),
                    LoadFrame::Tip => (wrench.force, wrench.moment),
                };
                small(f.y, f.norm()) && small(m.x, m.norm()) && small(m.z, m.norm())
            }
            TipCondition::Pose(pose) => planar_pose(pose),
            TipCondition::TurnedPose {
                position,
                rotation_vector,
            } => {
                let phi = b.rotation * rotation_vector;
                let p = b * nalgebra::Point3::from(*position);
                small(p.y, length) && small(phi.x, phi.norm()) && small(phi.z, phi.norm())
            }
            TipCondition::Pin(p) => small((b * nalgebra::Point3::from(*p)).y, length),
            TipCondition::Guide {
                world_from_guide, ..
            } => planar_pose(world_from_guide),
        }
    }
}

/// One quasi-static rod problem.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Problem {
    /// The rod; for a guide, `rod.length` is the starting guess for the effective length.
    pub rod: Rod,
    /// The element model.
    pub model: ElementModel,
    /// n, the number of elements (≥ 1).
    pub segments: usize,
    /// The base frame B in W (world_from_base).
    pub world_from_base: Isometry3<f64>,
    /// Gravitational acceleration in W \[m/s²\]; zero for none. Uses `rod.material.density`.
    pub gravity: Vector3<f64>,
    /// The tip condition.
    pub tip: TipCondition,
    /// The base condition: clamped at `world_from_base` (the default), pinned there, sliding
    /// along a guide, or free ([`BaseCondition`]).
    pub base: BaseCondition,
}

impl Problem {
    /// A problem with the base at the origin of W and no gravity.
    pub fn new(rod: Rod, model: ElementModel, segments: usize, tip: TipCondition) -> Self {
        Self {
            rod,
            model,
            segments,
            world_from_base: Isometry3::identity(),
            gravity: Vector3::zeros(),
            tip,
            base: BaseCondition::Clamp,
        }
    }

    /// Whether every load and target stays in the base frame's x–z plane (deflection along
    /// x, rotation about y), so that the planar models apply. `tol` is relative.
    pub fn is_planar(&self, tol: f64) -> bool {
        let base = match self.base {
            BaseCondition::Guide { axis, .. } => axis.y.abs() <= tol * axis.norm(),
            _ => true,
        };
        base && self
            .tip
            .is_planar(&self.world_from_base, &self.gravity, self.rod.length, tol)
    }

    /// The least element model the problem needs (the case format's `auto`): planar when
    /// [`Problem::is_planar`], thin otherwise, with extension whenever the tip position is
    /// held by a pose or pin (a guide has its free length instead) \[design §3\].
    pub fn auto_model(&self) -> ElementModel {
        let held = matches!(
            self.tip,
            TipCondition::Pose(_) | TipCondition::TurnedPose { .. } | TipCondition::Pin(_)
        );
        ElementModel::least(self.is_planar(1e-12), held)
    }
}
