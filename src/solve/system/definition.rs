//! The problem in B: what holds the tip, the system of one rod, and its continuation spring.

use nalgebra::{DVector, Matrix3, Vector3, Vector6};

use super::super::loads::Loads;
use super::super::params::LinearSolver;
use super::super::report::State;
use crate::rod::chain::Frame;
use crate::rod::{Chain, ElementModel, Rod};

/// A target pose in B, as rotation and position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Target {
    pub(crate) rotation: Matrix3<f64>,
    pub(crate) position: Vector3<f64>,
    /// φ with R = exp(φ̂), when the target was given with its turns
    /// ([`TipCondition::TurnedPose`](super::super::TipCondition::TurnedPose)); the way from
    /// the straight rod then turns the tip about φ.
    pub(crate) rotation_vector: Option<Vector3<f64>>,
}

/// What holds the tip, in B.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Kind {
    /// Loads only (the tip loads live in `System::loads`).
    Load,
    /// Clamped at a pose.
    Pose(Target),
    /// Point held.
    Pin(Vector3<f64>),
    /// Sliding guide: the rod passes through the guide frame along its z axis.
    Guide {
        /// The guide frame in B.
        target: Target,
        /// L₀, the rod's total length (base to guide and beyond) \[m\].
        total_length: f64,
    },
}

/// One problem in B, ready for Newton's method.
#[derive(Clone, Debug)]
pub(crate) struct System {
    pub(crate) rod: Rod,
    pub(crate) model: ElementModel,
    pub(crate) segments: usize,
    /// Tip loads (load problems) and gravity, in B, at full strength.
    pub(crate) loads: Loads,
    pub(crate) kind: Kind,
    pub(crate) solver: LinearSolver,
}

/// The components of a spatial twist or wrench \[ω; v\] that a chain can move: all six, or
/// (ω_y, v_x, v_z) for a planar chain.
pub(crate) fn active_components(model: ElementModel) -> &'static [usize] {
    if model.is_planar() {
        &[1, 3, 5]
    } else {
        &[0, 1, 2, 3, 4, 5]
    }
}

impl System {
    /// The chain at effective length l.
    pub(crate) fn chain(&self, length: f64) -> Chain {
        Chain {
            rod: self.rod,
            model: self.model,
            segments: self.segments,
            length,
        }
    }

    /// How far apart two configurations are: the largest distance between corresponding
    /// centreline points over the rod length, plus the angle between the tip frames \[rad\]
    /// (see `Frame::distance`). A held tip does not move between branches, its shape does.
    pub(crate) fn configuration_distance(&self, a: &State, b: &State) -> f64 {
        let (ka, kb) = (
            self.chain(a.length).forward(&a.q),
            self.chain(b.length).forward(&b.q),
        );
        self.shape_distance(&ka.shape, &ka.tip, &kb.shape, &kb.tip)
    }

    /// [`System::configuration_distance`] from the two configurations' centrelines and tip
    /// frames.
    pub(crate) fn shape_distance(
        &self,
        shape_a: &[Vector3<f64>],
        tip_a: &Frame,
        shape_b: &[Vector3<f64>],
        tip_b: &Frame,
    ) -> f64 {
        let shape = shape_a
            .iter()
            .zip(shape_b)
            .map(|(p, q)| (p - q).norm())
            .fold(0.0, f64::max)
            / self.rod.length;
        shape + tip_a.distance(tip_b, self.rod.length)
            - (tip_a.position - tip_b.position).norm() / self.rod.length
    }

    /// The straight, unloaded start.
    pub(crate) fn cold_start(&self) -> State {
        let chain = self.chain(self.rod.length);
        State {
            q: DVector::zeros(chain.num_coordinates()),
            reaction: Vector6::zeros(),
            length: self.rod.length,
            boundary: None,
        }
    }

    /// Number of constraint rows.
    pub(super) fn constraint_rows(&self) -> usize {
        match self.kind {
            Kind::Load => 0,
            Kind::Pose(_) => 6,
            Kind::Pin(_) => 3,
            Kind::Guide { .. } => 7,
        }
    }

    pub(super) fn reference_bending(&self) -> f64 {
        self.rod
            .bending_stiffness_x()
            .max(self.rod.bending_stiffness_y())
    }

    /// The continuation spring: a held tip is tied to its target through a compliance
    /// C_s(λ) = (1 − λ)/λ · C₀, C₀ = diag(L/EI ×3, L³/3EI ×3) (so at λ = ½ the spring is as
    /// stiff as the rod), and the constraint e = 0 becomes e + C_s F = 0. At λ = 1 it is the
    /// exact constraint; below, the equilibrium path is that of a rod pulled towards the
    /// target by a spring, which exists all the way (a plain interpolation of the target can
    /// leave the rod's workspace and ask it to stretch).
    pub(crate) fn spring(&self, lambda: f64) -> Vector6<f64> {
        if lambda >= 1.0 {
            return Vector6::zeros();
        }
        let c = (1.0 - lambda) / lambda.max(1e-12);
        let l = self.rod.length;
        let ei = self.reference_bending();
        let (rot, lin) = (l / ei, l * l * l / (3.0 * ei));
        Vector6::new(rot, rot, rot, lin, lin, lin) * c
    }
}
